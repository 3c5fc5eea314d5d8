//! The configuration of a run: every option of the model, with its documented default, in sections.
//!
//! A run is fully determined by its map and its [`Config`]. Layers apply in order: defaults, a TOML file
//! ([`Config::from_toml`]), then `KEY=VALUE` overrides ([`Config::set`]). Every key is a flat name
//! (`sensor_range`, `stay_cost`, ...) whatever section holds it ([`KEYS`]).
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

mod failures;
mod kinds;
mod length;
mod sections;

pub use failures::{Failure, FailureList};
pub use kinds::{
    Connectivity, Criterion, Hops, Kernel, Selection, SensorShape, SharePositions, StartMode,
    StrategyKind, WaterRule,
};
pub use length::{Cells, Length, LengthIn};
pub use sections::{
    CommConfig, FailureConfig, MapReading, MmpfConfig, MotionConfig, PotentialFieldConfig,
    ScheduleConfig, SensorConfig, StartConfig, StrategyParams, TangJarvisConfig,
};

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Every option of a run, lengths of type `L`: [`Length`] as given ([`Config`]), or [`Cells`] once
/// resolved ([`RunConfig`]). Field docs give the defaults; `Config::default()` holds them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    default,
    bound(
        serialize = "L: Serialize + LengthIn",
        deserialize = "L: Deserialize<'de> + LengthIn"
    )
)]
pub struct Config<L = Length> {
    /// The map: a shipped map ([`crate::envs::BUILTIN_MAPS`]), a generated one named by its recipe
    /// (`maze?seed=3&corridor=2`, [`crate::envs::Recipe`]), or a file path (prefix `./` to load a file
    /// named like one of those). Default `random`.
    pub map: String,
    /// Number of robots. Default 4.
    pub robots: usize,
    /// Base seed of every random choice (start placement, congestion, conflict order). Default 0.
    pub seed: u64,
    /// Seed of the start placement alone, so that runs with different seeds can share their starts.
    /// Default (absent): `seed`.
    pub start_seed: Option<u64>,
    /// The exploration strategy: `tang-jarvis`, `nearest-frontier`, `minpos`, `burgard`, `hungarian`,
    /// `voronoi-frontier`, `potential-field`, `random-walk`, `mmpf` or `ebench-cost`. Default
    /// `tang-jarvis`.
    pub strategy: StrategyKind,
    /// The competitor strategies' parameters.
    #[serde(flatten)]
    pub strategies: StrategyParams<L>,
    /// The range sensor (SPEC 3).
    #[serde(flatten)]
    pub sensor: SensorConfig<L>,
    /// Moves, their costs, and congestion (SPEC 4 and 6).
    #[serde(flatten)]
    pub motion: MotionConfig,
    /// The Tang-Jarvis planner's options (SPEC 5).
    #[serde(flatten)]
    pub tang_jarvis: TangJarvisConfig,
    /// How often robots plan, and when a run ends incomplete.
    #[serde(flatten)]
    pub schedule: ScheduleConfig,
    /// Where the robots start (SPEC 9).
    #[serde(flatten)]
    pub start: StartConfig<L>,
    /// How a map file is read and resampled.
    #[serde(flatten)]
    pub reading: MapReading,
    /// Communication and own maps (SPEC 11).
    #[serde(flatten)]
    pub comm: CommConfig<L>,
    /// Robot failures (SPEC 12).
    #[serde(flatten)]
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
            seed: 0,
            start_seed: None,
            strategy: StrategyKind::TangJarvis,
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

/// The keys a configuration accepts, in the order a configuration writes them.
pub const KEYS: &[&str] = &[
    "map",
    "robots",
    "seed",
    "start_seed",
    "strategy",
    "min_frontier_size",
    "burgard_beta",
    "pf_range",
    "pf_obstacle_gain",
    "pf_robot_gain",
    "pf_memory",
    "mmpf_cluster_distance",
    "mmpf_attract",
    "mmpf_revisit_penalty",
    "mmpf_max_iterations",
    "sensor_range",
    "line_of_sight",
    "sensor_shape",
    "motion",
    "corner_cutting",
    "move_cost",
    "stay_cost",
    "congestion",
    "congestion_distance",
    "robots_share_cells",
    "criterion",
    "selection",
    "tie_epsilon",
    "kernel",
    "replan_every",
    "max_steps",
    "stall_steps",
    "stop_coverage",
    "check",
    "start",
    "cluster_radius",
    "starts",
    "downsample",
    "cell_size",
    "water",
    "occupied_thresh",
    "free_thresh",
    "negate",
    "max_cells",
    "comm_range",
    "comm_line_of_sight",
    "comm_hops",
    "share_positions",
    "failures",
    "failure_rate",
    "failure_detection",
];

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
    #[error("unknown key {key:?}{}; the keys are: {}", crate::suggest::hint(key, KEYS.iter().copied()), KEYS.join(", "))]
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
        expected: &'static str,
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
        let table: toml::Table = toml::from_str(text).map_err(|e| toml_error(&e, KEYS))?;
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
        if !KEYS.contains(&key) {
            return Err(ConfigError::UnknownKey { key: key.into() });
        }
        let mut table = toml::Table::try_from(&*self).expect("a Config always serialises");
        table.insert(key.into(), value);
        let bad = |reason: String| ConfigError::BadValue {
            key: key.into(),
            value: shown.into(),
            reason,
        };
        let updated: Config = table.try_into().map_err(|e: toml::de::Error| {
            let message = e.message().trim().to_string();
            // serde names the values of an enumeration: suggest the closest to a mistyped one.
            let hint = message
                .split_once(", expected one of ")
                .map(|(_, names)| {
                    let names: Vec<&str> = names.split(", ").map(|n| n.trim_matches('`')).collect();
                    crate::suggest::hint(shown.trim(), names)
                })
                .unwrap_or_default();
            bad(format!("{message}{hint}"))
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

    /// Checks every value against its range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        fn check(
            ok: bool,
            key: &'static str,
            value: impl ToString,
            expected: &'static str,
        ) -> Result<(), ConfigError> {
            if ok {
                Ok(())
            } else {
                Err(ConfigError::OutOfRange {
                    key,
                    value: value.to_string(),
                    expected,
                })
            }
        }
        let finite_nonneg = |v: f64| v.is_finite() && v >= 0.0;
        let pf = &self.strategies.potential_field;
        let (motion, reading) = (&self.motion, &self.reading);
        check(self.robots >= 1, "robots", self.robots, "at least 1")?;
        check(
            self.robots <= MAX_ROBOTS,
            "robots",
            self.robots,
            "at most 1048576 (a robot takes about 2 KB)",
        )?;
        for (key, length) in [
            ("sensor_range", self.sensor.range),
            ("pf_range", pf.range),
            ("cluster_radius", self.start.cluster_radius),
        ] {
            check(
                finite_nonneg(length.value()),
                key,
                length,
                "a finite length >= 0",
            )?;
        }
        for (key, number) in [
            ("pf_obstacle_gain", pf.obstacle_gain),
            ("pf_robot_gain", pf.robot_gain),
            ("move_cost", motion.move_cost),
            ("stay_cost", motion.stay_cost),
            ("tie_epsilon", self.tang_jarvis.tie_epsilon),
            ("mmpf_attract", self.strategies.mmpf.attract),
            ("mmpf_revisit_penalty", self.strategies.mmpf.revisit_penalty),
        ] {
            check(finite_nonneg(number), key, number, "a finite number >= 0")?;
        }
        let mmpf = &self.strategies.mmpf;
        check(
            mmpf.attract > 0.0,
            "mmpf_attract",
            mmpf.attract,
            "a finite number > 0",
        )?;
        check(
            (1..=1000).contains(&mmpf.cluster_distance),
            "mmpf_cluster_distance",
            mmpf.cluster_distance,
            "a whole number of cells from 1 to 1000",
        )?;
        check(
            (1..=10_000_000).contains(&mmpf.max_iterations),
            "mmpf_max_iterations",
            mmpf.max_iterations,
            "a whole number from 1 to 10000000",
        )?;
        check(
            reading.downsample >= 1,
            "downsample",
            reading.downsample,
            "at least 1",
        )?;
        if let Some(size) = reading.cell_size {
            check(
                size.is_finite() && size > 0.0,
                "cell_size",
                size,
                "metres, a number > 0",
            )?;
            check(
                reading.downsample == 1,
                "downsample",
                reading.downsample,
                "1 when cell_size is given (give one of the two)",
            )?;
        }
        for (key, t) in [
            ("occupied_thresh", reading.occupied_thresh),
            ("free_thresh", reading.free_thresh),
        ] {
            if let Some(t) = t {
                check((0.0..=1.0).contains(&t), key, t, "a number in [0, 1]")?;
            }
        }
        check(
            reading.max_cells >= 1,
            "max_cells",
            reading.max_cells,
            "at least 1",
        )?;
        let schedule = &self.schedule;
        check(
            schedule.replan_every >= 1,
            "replan_every",
            schedule.replan_every,
            "at least 1",
        )?;
        check(schedule.max_steps != Some(0), "max_steps", 0, "at least 1")?;
        check(
            schedule.stop_coverage > 0.0 && schedule.stop_coverage <= 1.0,
            "stop_coverage",
            schedule.stop_coverage,
            "a share of R and B in (0, 1]",
        )?;
        check(
            schedule.stall_steps != Some(0),
            "stall_steps",
            0,
            "at least 1",
        )?;
        let range = self.comm.range.value();
        check(
            !range.is_nan() && range >= 0.0,
            "comm_range",
            self.comm.range,
            "a length >= 0 (cells, metres like \"5m\") or \"inf\"",
        )?;
        let rate = self.failure.failure_rate;
        check(
            (0.0..=1.0).contains(&rate),
            "failure_rate",
            rate,
            "a probability in [0, 1]",
        )?;
        check(
            !self.comm.is_limited() || self.robots <= MAX_OWN_MAP_ROBOTS,
            "robots",
            self.robots,
            "at most 8192 when robots keep their own maps (comm_range or comm_line_of_sight)",
        )?;
        check(
            !self.map.is_empty(),
            "map",
            "\"\"",
            "a shipped map, a recipe or a file path",
        )?;
        Ok(())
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
    /// and the step and stall limits and the start seed filled in.
    pub fn resolve(&self, cells: usize, resolution: Option<f64>) -> Result<RunConfig, ConfigError> {
        self.validate()?;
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
                           comm_line_of_sight: a bit a cell a robot, 4 GiB in all)",
            });
        }
        let convert = |key: &'static str, l: Length| {
            l.in_cells(resolution).ok_or(ConfigError::OutOfRange {
                key,
                value: l.to_string(),
                expected: "a number of cells: this map has no resolution, so metres mean nothing",
            })
        };
        let pf = &self.strategies.potential_field;
        let schedule = &self.schedule;
        Ok(RunConfig {
            map: self.map.clone(),
            robots: self.robots,
            seed: self.seed,
            start_seed: Some(self.start_seed.unwrap_or(self.seed)),
            strategy: self.strategy,
            strategies: StrategyParams {
                min_frontier_size: self.strategies.min_frontier_size,
                burgard_beta: self.strategies.burgard_beta,
                potential_field: PotentialFieldConfig {
                    range: convert("pf_range", pf.range)?,
                    obstacle_gain: pf.obstacle_gain,
                    robot_gain: pf.robot_gain,
                    memory: pf.memory,
                },
                mmpf: self.strategies.mmpf.clone(),
            },
            sensor: SensorConfig {
                range: convert("sensor_range", self.sensor.range)?,
                line_of_sight: self.sensor.line_of_sight,
                sensor_shape: self.sensor.sensor_shape,
            },
            motion: self.motion.clone(),
            tang_jarvis: self.tang_jarvis,
            schedule: ScheduleConfig {
                replan_every: schedule.replan_every,
                max_steps: Some(schedule.max_steps.unwrap_or(20 * cells as u64)),
                stall_steps: Some(schedule.stall_steps.unwrap_or(2 * cells as u64)),
                stop_coverage: schedule.stop_coverage,
                check: schedule.check,
            },
            start: StartConfig {
                mode: self.start.mode,
                cluster_radius: convert("cluster_radius", self.start.cluster_radius)?,
                starts: self.start.starts.clone(),
            },
            reading: self.reading.clone(),
            comm: CommConfig {
                range: convert("comm_range", self.comm.range)?,
                line_of_sight: self.comm.line_of_sight,
                hops: self.comm.hops,
                share_positions: self.comm.share_positions,
            },
            failure: self.failure.clone(),
        })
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
