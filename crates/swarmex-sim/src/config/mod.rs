//! The configuration of a run: every option of the model, with its documented default, in sections.
//!
//! A run is fully determined by its map and its [`Config`]. Layers apply in order: defaults, a TOML file
//! ([`Config::from_toml`]), then `KEY=VALUE` overrides ([`Config::set`]). Every key is a flat name
//! (`sensor_range`, `stay_cost`, ...) whatever section holds it; [`OPTIONS`] is the table of keys, which
//! everything that reads, checks, writes or documents a key goes by.
//!
//! Lengths may be given in metres on maps with a resolution. [`Config::resolve`] turns a configuration
//! and its map into the run's settings ([`RunConfig`]): every length in [`Cells`] and every default that
//! depends on the map filled in. The simulator and the strategies take only that form, which each run
//! also records.
//!
//! ```
//! use swarmex_sim::Config;
//! let mut config = Config::default();
//! config.set("sensor_range", "\"2m\"").unwrap();
//! let run = config.resolve(2500, Some(0.25)).unwrap();
//! assert_eq!(run.sensor.range.0, 8.0);
//! assert!(config.resolve(2500, None).unwrap_err().to_string().contains("sensor_range"));
//! ```

mod comm_values;
mod failures;
pub(crate) mod fields;
mod kinds;
mod length;
pub mod options;
mod sections;
mod table;
mod team;

pub use comm_values::{BaseCell, Limit};
pub use failures::{Failure, FailureList};
pub use kinds::{
    Choice, Connectivity, CoverageCells, Criterion, EndRule, Hops, Kernel, PathRule, Selection,
    SensorShape, SharePositions, StartMode, StrategyKind, WallRule, WaterRule,
};
pub use length::{Cells, Length, LengthIn};
pub use options::{
    markdown_table, option, DefaultIs, Group, Kind, OptionSpec, Range, Section, Written, OPTIONS,
};
pub use sections::{
    CommConfig, FailureConfig, MapReading, MmpfConfig, MotionConfig, PotentialFieldConfig,
    ScheduleConfig, SensorConfig, StartConfig, StrategyParams, TangJarvisConfig,
};
pub use team::{KindSettings, RobotKind, Team, MAX_RADIUS, MAX_SPEED};

use serde::ser::{Serialize, SerializeMap, Serializer};
use thiserror::Error;

/// Every option of a run, lengths of type `L`: [`Length`] as given ([`Config`]), or [`Cells`] once
/// resolved ([`RunConfig`]). `Config::default()` holds the defaults; [`OPTIONS`] describes every key.
/// It writes (serde) as one flat table of keys, in [`OPTIONS`]' order.
#[derive(Clone, Debug, PartialEq)]
pub struct Config<L = Length> {
    /// The map: a shipped map ([`crate::envs::BUILTIN_MAPS`]), a generated one named by its recipe
    /// (`maze?seed=3&corridor=2`, [`crate::envs::Recipe`]), or a file path (prefix `./` to load a file
    /// named like one of those).
    pub map: String,
    /// Number of robots.
    pub robots: usize,
    /// The team as kinds of robots (SPEC 13); empty: every robot as the top-level options say.
    pub team: Team,
    /// Base seed of every random choice (start placement, congestion, conflict order).
    pub seed: u64,
    /// Seed of the start placement alone, so that runs with different seeds can share their starts
    /// (absent: `seed`).
    pub start_seed: Option<u64>,
    /// The exploration strategy.
    pub strategy: StrategyKind,
    /// The strategies' parameters.
    pub strategies: StrategyParams<L>,
    /// The range sensor (SPEC 3).
    pub sensor: SensorConfig<L>,
    /// Moves, their costs, and congestion (SPEC 4 and 6).
    pub motion: MotionConfig,
    /// The Tang-Jarvis planner's options (SPEC 5).
    pub tang_jarvis: TangJarvisConfig,
    /// How often robots plan, and when a run ends incomplete.
    pub schedule: ScheduleConfig,
    /// Where the robots start (SPEC 9).
    pub start: StartConfig<L>,
    /// How a map file is read and resampled.
    pub reading: MapReading,
    /// Communication and own maps (SPEC 11).
    pub comm: CommConfig<L>,
    /// Robot failures (SPEC 12).
    pub failure: FailureConfig,
}

/// A run's settings: a configuration with every length in cells and the defaults that depend on the map
/// filled in ([`Config::resolve`]). What the simulator and the strategies take, and what a run records.
pub type RunConfig = Config<Cells>;

impl<L: LengthIn> Default for Config<L> {
    fn default() -> Self {
        Config {
            map: "random".into(),
            robots: 4,
            team: Team::default(),
            seed: 0,
            start_seed: None,
            strategy: StrategyKind::TANG_JARVIS,
            strategies: StrategyParams::default(),
            sensor: SensorConfig::default(),
            motion: MotionConfig::default(),
            tang_jarvis: TangJarvisConfig::default(),
            schedule: ScheduleConfig::default(),
            start: StartConfig::default(),
            reading: MapReading::default(),
            comm: CommConfig::default(),
            failure: FailureConfig::default(),
        }
    }
}

/// The largest team a run takes.
pub const MAX_ROBOTS: usize = 1 << 20;
/// The largest team whose robots keep their own maps (SPEC 11): each holds a record of every other.
pub const MAX_OWN_MAP_ROBOTS: usize = 8192;
/// With own maps, robots x cells may be at most this many bits (4 GiB of maps).
pub const MAX_OWN_MAP_BITS: u64 = 1 << 35;

impl Serialize for Config {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        write_options(s, |o| {
            (o.written == Written::Always || !(o.field.is_default)(self))
                .then(|| (o.field.given)(self))
        })
    }
}

impl Serialize for RunConfig {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        write_options(s, |o| {
            (o.written == Written::Always || !(o.field.is_default_resolved)(self))
                .then(|| (o.field.resolved)(self))
        })
    }
}

/// Writes a configuration as one flat map, in [`OPTIONS`]' order: each key `value` gives a value for.
fn write_options<'a, S: Serializer>(
    s: S,
    value: impl Fn(&OptionSpec) -> Option<&'a dyn erased_serde::Serialize>,
) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(None)?;
    for option in OPTIONS {
        if let Some(v) = value(option) {
            map.serialize_entry(option.key, v)?;
        }
    }
    map.end()
}

/// Returns every key, in the order a configuration writes them.
pub fn keys() -> Vec<&'static str> {
    options::keys().collect()
}

/// Why a configuration is not acceptable.
#[derive(Debug, Error)]
pub enum ConfigError {
    /// The TOML text does not parse (the message gives line and column, and for a mistyped key the
    /// closest one).
    #[error("{0}")]
    Toml(String),
    /// A key of a TOML file, with what is wrong with it.
    #[error("line {line}: {error}")]
    AtLine {
        /// The line of the key, from 1.
        line: usize,
        /// What is wrong.
        error: Box<ConfigError>,
    },
    /// A `KEY=VALUE` override is not of that form.
    #[error("expected KEY=VALUE, got {0:?}")]
    NotKeyValue(String),
    /// An override names a key that does not exist.
    #[error("unknown key {key:?}{}; the keys are: {}", crate::suggest::hint(key, options::keys()), keys().join(", "))]
    UnknownKey {
        /// The key given.
        key: String,
    },
    /// An override's value does not fit its key.
    #[error("{key} = {value}: {reason}")]
    BadValue {
        /// The key given.
        key: String,
        /// The value given.
        value: String,
        /// What was expected.
        reason: String,
    },
    /// A value is out of its range.
    #[error("{key} = {value}: expected {expected}")]
    OutOfRange {
        /// The offending key.
        key: &'static str,
        /// The value, as written.
        value: String,
        /// The accepted range.
        expected: String,
    },
}

/// A TOML error's message, with the closest of `keys` when it is about an unknown field.
pub fn toml_error(e: &toml::de::Error, keys: &[&str]) -> ConfigError {
    let message = e.to_string();
    let hint = e
        .message()
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split('`').next())
        .map(|field| crate::suggest::hint(field, keys.iter().copied()))
        .unwrap_or_default();
    if hint.is_empty() {
        ConfigError::Toml(message)
    } else {
        ConfigError::Toml(format!("{}{hint}", message.trim_end()))
    }
}

/// A value's error in a user's words: what serde says of Rust's types (`invalid value: integer `-3`,
/// expected usize`) becomes what the key takes (`expected a whole number, at least 1`).
fn plain_words(option: &OptionSpec, message: &str) -> String {
    const RUST_TYPES: [&str; 6] = ["usize", "u64", "u32", "u8", "f64", "a boolean"];
    let names_a_type = message
        .rsplit_once("expected ")
        .is_some_and(|(_, wanted)| RUST_TYPES.contains(&wanted.trim()));
    if !names_a_type {
        return message.to_string();
    }
    let what = match option.kind {
        Kind::Whole => "a whole number",
        Kind::Number => "a number",
        Kind::Flag => "true or false",
        _ => return message.to_string(),
    };
    match (option.expected(), option.kind) {
        // The range's words name the kind (`a finite number >= 0`) or only the bound (`at least 1`).
        (Some(range), _) if range.starts_with("a ") => format!("expected {range}"),
        (Some(range), _) => format!("expected {what}, {range}"),
        (None, Kind::Whole) => format!("expected {what}, 0 or more"),
        (None, _) => format!("expected {what}"),
    }
}

/// The line (from 1) where `key` is set in TOML `text`, or 1 when it cannot be told.
fn line_of(text: &str, key: &str) -> usize {
    text.lines()
        .position(|l| {
            l.trim_start()
                .strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map_or(1, |i| i + 1)
}

impl Config {
    /// Reads a configuration from TOML text; absent keys keep their defaults, unknown keys and bad
    /// values are an error naming their line.
    pub fn from_toml(text: &str) -> Result<Config, ConfigError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| toml_error(&e, &keys()))?;
        let mut config = Config::default();
        for (key, value) in table {
            let shown = value.to_string();
            config
                .set_value(&key, value, &shown)
                .map_err(|error| ConfigError::AtLine {
                    line: line_of(text, &key),
                    error: Box::new(error),
                })?;
        }
        Ok(config)
    }

    /// Applies one `KEY=VALUE` override. VALUE is read as a TOML value (`5`, `true`, `[[1, 2]]`, `"x"`);
    /// anything that is not valid TOML is taken as a plain string, so `criterion=time` works unquoted.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(value.into()));
        self.set_value(key, parsed, value)
    }

    /// Sets `key` to a TOML value, checked like every other value; `shown` is how the value is named in an
    /// error. A rejected value leaves the configuration unchanged.
    pub fn set_value(
        &mut self,
        key: &str,
        value: toml::Value,
        shown: &str,
    ) -> Result<(), ConfigError> {
        let option = option(key).ok_or_else(|| ConfigError::UnknownKey { key: key.into() })?;
        let mut updated = self.clone();
        (option.field.set)(&mut updated, value).map_err(|e| {
            let message = plain_words(option, e.message().trim());
            // The names of a choice: suggest the closest to a mistyped one.
            let hint = match option.kind {
                Kind::Choice(names) if message.starts_with("unknown variant") => {
                    crate::suggest::hint(shown.trim(), names())
                }
                _ => String::new(),
            };
            ConfigError::BadValue {
                key: key.into(),
                value: shown.into(),
                reason: format!("{message}{hint}"),
            }
        })?;
        updated.validate()?;
        *self = updated;
        Ok(())
    }

    /// Applies a `KEY=VALUE` string, as given to `--set`.
    pub fn set_pair(&mut self, pair: &str) -> Result<(), ConfigError> {
        let (key, value) = pair
            .split_once('=')
            .ok_or_else(|| ConfigError::NotKeyValue(pair.into()))?;
        self.set(key.trim(), value.trim())
    }

    /// Checks every value against its range ([`OptionSpec::range`]), then the rules between keys and the
    /// limits.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for option in OPTIONS {
            if let (Some(expected), Some(value)) = (option.expected(), (option.field.number)(self))
            {
                if !option.accepts(value) {
                    return Err(ConfigError::OutOfRange {
                        key: option.key,
                        value: (option.field.shown)(self),
                        expected,
                    });
                }
            }
        }
        let rule = |ok: bool, key: &'static str, value: String, expected: &str| {
            if ok {
                Ok(())
            } else {
                Err(ConfigError::OutOfRange {
                    key,
                    value,
                    expected: expected.into(),
                })
            }
        };
        rule(
            self.robots <= MAX_ROBOTS,
            "robots",
            self.robots.to_string(),
            "at most 1048576 (a robot takes about 2 KB)",
        )?;
        if self.reading.cell_size.is_some() {
            rule(
                self.reading.downsample == 1,
                "downsample",
                self.reading.downsample.to_string(),
                "1 when cell_size is given (give one of the two)",
            )?;
        }
        rule(
            !self.comm.is_limited() || self.robots <= MAX_OWN_MAP_ROBOTS,
            "robots",
            self.robots.to_string(),
            "at most 8192 when robots keep their own maps (comm_range or comm_line_of_sight)",
        )?;
        rule(
            self.comm.end != EndRule::BaseKnows || self.comm.base.is_some(),
            "end",
            format!("\"{}\"", self.comm.end),
            "\"team-knows\" without a base (give `base = \"x,y\"` for \"base-knows\")",
        )?;
        self.check_team()?;
        let wide = self
            .team
            .0
            .iter()
            .any(|k| k.radius.is_some_and(|r| r > 0.0));
        rule(
            !wide || (!self.comm.is_limited() && !self.failure.any()),
            "team",
            "a kind with a radius".into(),
            "no kind with a radius above 0 with own maps or failures (footprints take the shared map and a \
             team that works throughout)",
        )?;
        let sensor = &self.sensor;
        // What the top level or some kind of the team asks of the sensor.
        let kinds = &self.team.0;
        let beams = sensor
            .sensor_beams
            .or_else(|| kinds.iter().find_map(|k| k.sensor_beams));
        let narrow = sensor.sensor_fov < 360.0
            || kinds
                .iter()
                .any(|k| k.sensor_fov.is_some_and(|f| f < 360.0));
        rule(
            !(narrow || beams.is_some()) || sensor.sensor_shape != SensorShape::ExploreBench,
            "sensor_shape",
            format!("\"{}\"", sensor.sensor_shape),
            "\"disc\" or \"square\" with sensor_fov or sensor_beams (Explore-Bench's scan is all around)",
        )?;
        if let Some(beams) = beams {
            rule(
                sensor.sensor_shape == SensorShape::Disc,
                "sensor_shape",
                format!("\"{}\"", sensor.sensor_shape),
                &format!("\"disc\" with sensor_beams = {beams} (a beam reaches sensor_range from the robot)"),
            )?;
            rule(
                sensor.sensor_walls == WallRule::First,
                "sensor_walls",
                format!("\"{}\"", sensor.sensor_walls),
                &format!(
                    "\"first\" with sensor_beams = {beams} (a beam stops at the first obstacle)"
                ),
            )?;
        }
        rule(
            sensor.beam_dropout == 0.0 || beams.is_some(),
            "beam_dropout",
            sensor.beam_dropout.to_string(),
            "0 without sensor_beams (give sensor_beams for a sensor whose beams drop out)",
        )?;
        rule(
            !self.map.is_empty(),
            "map",
            "\"\"".into(),
            "a shipped map, a recipe or a file path",
        )
    }

    /// Checks that `failures` names only robots of a team of `robots` (robot numbers from 0). A run
    /// checks its own team when its settings are made ([`Config::resolve`]); an experiment checks its
    /// smallest team before any run.
    pub fn check_failures(&self, robots: usize) -> Result<(), ConfigError> {
        match self.failure.failures.0.iter().find(|f| f.robot >= robots) {
            Some(f) => Err(ConfigError::BadValue {
                key: "failures".into(),
                value: format!("\"{}\"", self.failure.failures),
                reason: format!(
                    "robot {} fails at step {}, but a team of {robots} has robots 0 to {}",
                    f.robot,
                    f.step,
                    robots.saturating_sub(1)
                ),
            }),
            None => Ok(()),
        }
    }

    /// Returns the run's settings on a map of `cells` cells with `resolution` metres per cell: every
    /// length in cells (an error names the key of a length in metres on a map without a resolution),
    /// and the defaults that depend on the map or on other keys filled in ([`DefaultIs::Resolved`]).
    pub fn resolve(&self, cells: usize, resolution: Option<f64>) -> Result<RunConfig, ConfigError> {
        self.validate()?;
        if let (Some(seconds), None) = (self.schedule.step_seconds, resolution) {
            return Err(ConfigError::OutOfRange {
                key: "step_seconds",
                value: seconds.to_string(),
                expected:
                    "a map with a cell size (a ROS map's resolution, or cell_size): a step's \
                           seconds go with the metres of the cell a robot crosses in it"
                        .into(),
            });
        }
        self.check_failures(self.robots)?;
        // Own maps take a bit a cell a robot: refused before any is allocated when they would pass
        // MAX_OWN_MAP_BITS.
        if self.comm.is_limited()
            && (self.robots as u64).saturating_mul(cells as u64) > MAX_OWN_MAP_BITS
        {
            return Err(ConfigError::OutOfRange {
                key: "robots",
                value: format!("{} on a map of {cells} cells", self.robots),
                expected:
                    "robots x cells at most 2^35 when robots keep their own maps (comm_range or \
                           comm_line_of_sight: a bit a cell a robot, 4 GiB in all)"
                        .into(),
            });
        }
        let mut run = RunConfig::default();
        for option in OPTIONS {
            if !(option.field.resolve)(self, &mut run, resolution) {
                return Err(ConfigError::OutOfRange {
                    key: option.key,
                    value: (option.field.shown)(self),
                    expected:
                        "a number of cells: this map has no resolution, so metres mean nothing"
                            .into(),
                });
            }
        }
        for option in OPTIONS {
            if let DefaultIs::Resolved { fill, .. } = option.default {
                fill(&mut run, cells);
            }
        }
        Ok(run)
    }
}

impl RunConfig {
    /// The seed of the start placement.
    pub fn start_seed(&self) -> u64 {
        self.start_seed.unwrap_or(self.seed)
    }

    /// The step at which the run ends incomplete.
    pub fn max_steps(&self) -> u64 {
        self.schedule.max_steps.unwrap_or(u64::MAX)
    }

    /// How many steps without a move end the run incomplete.
    pub fn stall_steps(&self) -> u64 {
        self.schedule.stall_steps.unwrap_or(u64::MAX)
    }
}

#[cfg(test)]
mod tests;
