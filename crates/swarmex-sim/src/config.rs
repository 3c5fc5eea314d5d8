//! The one configuration struct: every option of the model, with its documented default.
//!
//! A run is fully determined by its map and its [`Config`]; every run records the `Config` it used (with
//! [`Config::resolved`] filling in the map-dependent defaults). Layers apply in order: defaults, a TOML file
//! ([`Config::from_toml`]), then `KEY=VALUE` overrides ([`Config::set`]).

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// What a robot does when no unknown cell is nearer to it than to every other robot (SPEC 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Criterion {
    /// Conserve energy: stay in place (the paper's setting for all its results).
    Energy,
    /// Finish sooner: head for the nearest reachable unknown cell anyway.
    Time,
}

/// Which of a robot's candidate cells the Tang-Jarvis planner picks (SPEC 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Selection {
    /// The candidate with the largest O - S, the paper's objective.
    MaxGap,
    /// The nearest candidate, the other reading of the paper's "move to the closest one".
    NearestOwn,
}

/// How robots are placed at the start (SPEC 9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StartMode {
    /// Within `cluster_radius` of a random centre in the largest free component.
    Cluster,
    /// Anywhere in the largest free component.
    Uniform,
    /// At the cells listed in `starts`.
    Fixed,
}

/// The exploration strategy that plans the robots' moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StrategyKind {
    /// Tang & Jarvis 2003: Self-Map and Others-Map distance transforms.
    TangJarvis,
    /// Yamauchi 1998: every robot to its nearest frontier cell, uncoordinated.
    NearestFrontier,
    /// Bautin et al. 2012: the frontier where the robot ranks best among its teammates.
    Minpos,
    /// Burgard et al. 2005: greedy assignment with utility reduced around assigned targets.
    Burgard,
    /// Optimal assignment of robots to frontier clusters (Kuhn-Munkres).
    Hungarian,
    /// nav2d's multi-wavefront planner: the nearest frontier in the robot's own region.
    VoronoiFrontier,
    /// Howard et al. 2002: repulsion from obstacles and robots, attraction to the nearest frontier.
    PotentialField,
    /// A seeded random legal move each step: the lower bound.
    RandomWalk,
}

impl StrategyKind {
    /// Every strategy, in the order `compare` lists them.
    pub const ALL: [StrategyKind; 8] = [
        StrategyKind::TangJarvis,
        StrategyKind::NearestFrontier,
        StrategyKind::Minpos,
        StrategyKind::Burgard,
        StrategyKind::Hungarian,
        StrategyKind::VoronoiFrontier,
        StrategyKind::PotentialField,
        StrategyKind::RandomWalk,
    ];

    /// Returns the strategy's command-line name (`tang-jarvis`, ...).
    pub fn name(self) -> &'static str {
        match self {
            StrategyKind::TangJarvis => "tang-jarvis",
            StrategyKind::NearestFrontier => "nearest-frontier",
            StrategyKind::Minpos => "minpos",
            StrategyKind::Burgard => "burgard",
            StrategyKind::Hungarian => "hungarian",
            StrategyKind::VoronoiFrontier => "voronoi-frontier",
            StrategyKind::PotentialField => "potential-field",
            StrategyKind::RandomWalk => "random-walk",
        }
    }
}

impl std::fmt::Display for StrategyKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for StrategyKind {
    type Err = String;

    /// Reads a command-line name; the error lists every name.
    fn from_str(s: &str) -> Result<Self, String> {
        StrategyKind::ALL
            .into_iter()
            .find(|k| k.name() == s.trim())
            .ok_or_else(|| {
                let names: Vec<&str> = StrategyKind::ALL.iter().map(|k| k.name()).collect();
                format!(
                    "unknown strategy {s:?}{}; the strategies are: {}",
                    crate::suggest::hint(s.trim(), names.iter().copied()),
                    names.join(", ")
                )
            })
    }
}

/// How the Tang-Jarvis planner computes each cell's nearest robots.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kernel {
    /// One two-label sweep for the whole team, O(N) per step.
    TwoLabel,
    /// One Self-Map per robot, O(nN) per step: the direct reading, kept as the reference.
    PerRobot,
}

/// What ground robots make of MovingAI's water cells (`W`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WaterRule {
    /// Water is an obstacle (the benchmark's rule for ground units).
    Obstacle,
    /// Water is free.
    Free,
}

/// A length: a number of cells, or metres on a map that has a resolution.
///
/// In TOML and `--set`, a number is cells (`sensor_range = 5`) and a string with the unit `m` is metres
/// (`sensor_range = "1.5m"`); `"5 cells"` is also cells.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Length {
    /// A number of cells.
    Cells(f64),
    /// Metres: converted to cells with the map's resolution before a run.
    Metres(f64),
}

impl Length {
    /// Returns the number of cells, or `None` for metres (see [`Config::in_cells`]).
    pub fn cells(self) -> Option<f64> {
        match self {
            Length::Cells(c) => Some(c),
            Length::Metres(_) => None,
        }
    }

    fn value(self) -> f64 {
        match self {
            Length::Cells(v) | Length::Metres(v) => v,
        }
    }
}

impl std::fmt::Display for Length {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Length::Cells(c) => write!(f, "{c}"),
            Length::Metres(m) => write!(f, "{m}m"),
        }
    }
}

impl std::str::FromStr for Length {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let t = s.trim();
        let expected = || format!("{s:?}: expected a number of cells, or metres like \"1.5m\"");
        let number = |v: &str| v.trim().parse::<f64>().map_err(|_| expected());
        if let Some(v) = t.strip_suffix("cells").or_else(|| t.strip_suffix("cell")) {
            Ok(Length::Cells(number(v)?))
        } else if let Some(v) = t.strip_suffix('m') {
            Ok(Length::Metres(number(v)?))
        } else {
            Ok(Length::Cells(number(t)?))
        }
    }
}

impl Serialize for Length {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Length::Cells(c) => s.serialize_f64(*c),
            Length::Metres(_) => s.serialize_str(&self.to_string()),
        }
    }
}

impl<'de> Deserialize<'de> for Length {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Length;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number of cells, or metres like \"1.5m\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Length, E> {
                Ok(Length::Cells(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Length, E> {
                Ok(Length::Cells(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Length, E> {
                Ok(Length::Cells(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Length, E> {
                v.parse().map_err(E::custom)
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// Every option of a run. Field docs give the defaults; `Config::default()` holds them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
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
    /// `voronoi-frontier`, `potential-field` or `random-walk`. Default `tang-jarvis`.
    pub strategy: StrategyKind,
    /// Frontier strategies: the smallest cluster of frontier cells that counts. Default 1.
    pub min_frontier_size: usize,
    /// `burgard`: the weight of path cost against utility. Default 1.0.
    pub burgard_beta: f64,
    /// `potential-field`: how far obstacles and robots repel (Euclidean): cells, or metres with a unit.
    /// Default 3 (cells).
    pub pf_range: Length,
    /// `potential-field`: the repulsion gain of a known obstacle cell, in units of the frontier's
    /// attraction. Default 1.0.
    pub pf_obstacle_gain: f64,
    /// `potential-field`: the repulsion gain of another robot, in units of the attraction. Default 1.0.
    pub pf_robot_gain: f64,
    /// `potential-field`: how many of its last cells a robot avoids stepping back onto. Default 8.
    pub pf_memory: usize,
    /// Sensor range between cell centres (SPEC 3): cells, or metres with a unit (`"1.5m"`) on a map
    /// with a resolution. Default 5 (cells).
    pub sensor_range: Length,
    /// Whether ground-truth obstacles block the sensor (Bresenham line). Default true.
    pub line_of_sight: bool,
    /// Whether a diagonal move may pass an obstacle at its corner. Default false (the MovingAI rule).
    pub corner_cutting: bool,
    /// Energy a robot pays for a step in which it moves (diagonal or not). Default 1.0.
    pub move_cost: f64,
    /// Energy a robot pays for a step in which it stays. Default 0.3.
    pub stay_cost: f64,
    /// Whether robots that are too close disperse one at a time (SPEC 6). Default true.
    pub congestion: bool,
    /// Chebyshev distance at or below which two robots are too close. Default 1.
    pub congestion_distance: u32,
    /// What a robot with no candidate does: `energy` (stay) or `time` (nearest unknown). Default `energy`.
    pub criterion: Criterion,
    /// Which candidate the planner takes: `max-gap` or `nearest-own`. Default `max-gap`.
    pub selection: Selection,
    /// Two O - S gaps within this many cells of each other are a tie. Default 1e-9.
    pub tie_epsilon: f64,
    /// How the planner computes each cell's nearest robots: `two-label` or `per-robot` (same results).
    /// Default `two-label`.
    pub kernel: Kernel,
    /// Robots re-plan every this many steps and follow their last path in between. Default 1.
    pub replan_every: u32,
    /// The run ends incomplete after this many steps. Default (absent) 20 * W * H.
    pub max_steps: Option<u64>,
    /// The run ends incomplete when no robot moved for this many steps. Default (absent) 2 * W * H.
    pub stall_steps: Option<u64>,
    /// Start placement: `cluster`, `uniform` or `fixed`. Default `cluster`.
    pub start: StartMode,
    /// Radius (Euclidean) of the start cluster around its centre: cells, or metres with a unit.
    /// Default 3 (cells).
    pub cluster_radius: Length,
    /// The start cells `[x, y]` for `start = "fixed"`, one per robot. Default empty.
    pub starts: Vec<[usize; 2]>,
    /// Make every `downsample` x `downsample` block of map pixels one cell (an obstacle if any pixel is
    /// one, else unknown-in-the-map if any is, else free). Default 1 (the map as it is).
    pub downsample: u32,
    /// Instead of `downsample`: the size of a cell in metres, on a map with a resolution; the factor is
    /// cell_size / resolution, rounded. Default (absent): none.
    pub cell_size: Option<f64>,
    /// MovingAI water (`W`): `obstacle` or `free`. Default `obstacle`.
    pub water: WaterRule,
    /// Occupied threshold for map images, overriding the YAML's. Default (absent): the YAML's, or
    /// map_server's 0.65 for a bare image.
    pub occupied_thresh: Option<f64>,
    /// Free threshold for map images, overriding the YAML's. Default (absent): the YAML's, or 0.196.
    pub free_thresh: Option<f64>,
    /// Whether dark pixels are free in map images, overriding the YAML's. Default (absent): the
    /// YAML's, or false.
    pub negate: Option<bool>,
    /// Refuse maps of more cells than this (checked before the map is read into memory).
    /// Default 67108864 (64 Mi).
    pub max_cells: u64,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            map: "random".into(),
            robots: 4,
            seed: 0,
            start_seed: None,
            strategy: StrategyKind::TangJarvis,
            min_frontier_size: 1,
            burgard_beta: 1.0,
            pf_range: Length::Cells(3.0),
            pf_obstacle_gain: 1.0,
            pf_robot_gain: 1.0,
            pf_memory: 8,
            sensor_range: Length::Cells(5.0),
            line_of_sight: true,
            corner_cutting: false,
            move_cost: 1.0,
            stay_cost: 0.3,
            congestion: true,
            congestion_distance: 1,
            criterion: Criterion::Energy,
            selection: Selection::MaxGap,
            tie_epsilon: 1e-9,
            kernel: Kernel::TwoLabel,
            replan_every: 1,
            max_steps: None,
            stall_steps: None,
            start: StartMode::Cluster,
            cluster_radius: Length::Cells(3.0),
            starts: Vec::new(),
            downsample: 1,
            cell_size: None,
            water: WaterRule::Obstacle,
            occupied_thresh: None,
            free_thresh: None,
            negate: None,
            max_cells: 64 << 20,
        }
    }
}

/// The keys a configuration accepts, in declaration order.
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
    "sensor_range",
    "line_of_sight",
    "corner_cutting",
    "move_cost",
    "stay_cost",
    "congestion",
    "congestion_distance",
    "criterion",
    "selection",
    "tie_epsilon",
    "kernel",
    "replan_every",
    "max_steps",
    "stall_steps",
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
];

/// Why a configuration is not acceptable.
#[derive(Debug, Error)]
pub enum ConfigError {
    /// The TOML text does not parse or does not fit the struct (the message gives line and column, and
    /// for a mistyped key the closest one).
    #[error("{0}")]
    Toml(String),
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

impl Config {
    /// Reads a configuration from TOML text; absent keys keep their defaults, unknown keys are an error.
    pub fn from_toml(text: &str) -> Result<Config, ConfigError> {
        let config: Config = toml::from_str(text).map_err(|e| toml_error(&e, KEYS))?;
        config.validate()?;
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
        check(self.robots >= 1, "robots", self.robots, "at least 1")?;
        check(
            self.robots <= 1 << 24,
            "robots",
            self.robots,
            "at most 16777216",
        )?;
        check(
            finite_nonneg(self.sensor_range.value()),
            "sensor_range",
            self.sensor_range,
            "a finite length >= 0",
        )?;
        check(
            finite_nonneg(self.pf_range.value()),
            "pf_range",
            self.pf_range,
            "a finite length >= 0",
        )?;
        for (key, gain) in [
            ("pf_obstacle_gain", self.pf_obstacle_gain),
            ("pf_robot_gain", self.pf_robot_gain),
        ] {
            check(finite_nonneg(gain), key, gain, "a finite number >= 0")?;
        }
        check(
            finite_nonneg(self.move_cost),
            "move_cost",
            self.move_cost,
            "a finite number >= 0",
        )?;
        check(
            finite_nonneg(self.stay_cost),
            "stay_cost",
            self.stay_cost,
            "a finite number >= 0",
        )?;
        check(
            finite_nonneg(self.tie_epsilon),
            "tie_epsilon",
            self.tie_epsilon,
            "a finite number >= 0",
        )?;
        check(
            finite_nonneg(self.cluster_radius.value()),
            "cluster_radius",
            self.cluster_radius,
            "a finite length >= 0",
        )?;
        check(
            self.downsample >= 1,
            "downsample",
            self.downsample,
            "at least 1",
        )?;
        if let Some(size) = self.cell_size {
            check(
                size.is_finite() && size > 0.0,
                "cell_size",
                size,
                "metres, a number > 0",
            )?;
            check(
                self.downsample == 1,
                "downsample",
                self.downsample,
                "1 when cell_size is given (give one of the two)",
            )?;
        }
        for (key, t) in [
            ("occupied_thresh", self.occupied_thresh),
            ("free_thresh", self.free_thresh),
        ] {
            if let Some(t) = t {
                check((0.0..=1.0).contains(&t), key, t, "a number in [0, 1]")?;
            }
        }
        check(
            self.max_cells >= 1,
            "max_cells",
            self.max_cells,
            "at least 1",
        )?;
        check(
            self.replan_every >= 1,
            "replan_every",
            self.replan_every,
            "at least 1",
        )?;
        check(self.max_steps != Some(0), "max_steps", 0, "at least 1")?;
        check(self.stall_steps != Some(0), "stall_steps", 0, "at least 1")?;
        check(
            !self.map.is_empty(),
            "map",
            "\"\"",
            "a shipped map, a recipe or a file path",
        )?;
        Ok(())
    }

    /// Returns a copy with every length in cells, converting metres with the map's `resolution` (metres
    /// per cell); an error names the key when a length is in metres and the map has no resolution.
    pub fn in_cells(&self, resolution: Option<f64>) -> Result<Config, ConfigError> {
        let convert = |key: &'static str, l: Length| match (l, resolution) {
            (Length::Cells(_), _) => Ok(l),
            (Length::Metres(m), Some(r)) => Ok(Length::Cells(m / r)),
            (Length::Metres(_), None) => Err(ConfigError::OutOfRange {
                key,
                value: l.to_string(),
                expected: "a number of cells: this map has no resolution, so metres mean nothing",
            }),
        };
        Ok(Config {
            sensor_range: convert("sensor_range", self.sensor_range)?,
            cluster_radius: convert("cluster_radius", self.cluster_radius)?,
            pf_range: convert("pf_range", self.pf_range)?,
            ..self.clone()
        })
    }

    /// Returns the step limit on a map of `cells` cells: `max_steps`, or 20 * cells when absent.
    pub fn max_steps_for(&self, cells: usize) -> u64 {
        self.max_steps.unwrap_or(20 * cells as u64)
    }

    /// Returns the stall limit on a map of `cells` cells: `stall_steps`, or 2 * cells when absent.
    pub fn stall_steps_for(&self, cells: usize) -> u64 {
        self.stall_steps.unwrap_or(2 * cells as u64)
    }

    /// Returns the seed of the start placement: `start_seed`, or `seed` when absent.
    pub fn start_seed(&self) -> u64 {
        self.start_seed.unwrap_or(self.seed)
    }

    /// Returns a copy with the defaults that depend on the map or on other values filled in, as a run
    /// records it.
    pub fn resolved(&self, cells: usize) -> Config {
        Config {
            max_steps: Some(self.max_steps_for(cells)),
            stall_steps: Some(self.stall_steps_for(cells)),
            start_seed: Some(self.start_seed()),
            ..self.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strategy_names_round_trip_through_serde_and_from_str() {
        for kind in StrategyKind::ALL {
            let via_serde: StrategyKind =
                toml::Value::String(kind.name().into()).try_into().unwrap();
            assert_eq!(via_serde, kind);
            assert_eq!(kind.name().parse::<StrategyKind>(), Ok(kind));
        }
        let err = "frontier".parse::<StrategyKind>().unwrap_err();
        assert!(
            err.contains("\"frontier\"") && err.contains("potential-field"),
            "{err}"
        );
    }

    #[test]
    fn keys_match_the_struct() {
        // Every optional key set, so that each appears in the table.
        let full = Config {
            cell_size: Some(0.5),
            occupied_thresh: Some(0.6),
            free_thresh: Some(0.2),
            negate: Some(true),
            ..Config::default().resolved(100)
        };
        let table = toml::Table::try_from(&full).unwrap();
        let names: Vec<&str> = table.keys().map(String::as_str).collect();
        let mut sorted_keys = KEYS.to_vec();
        sorted_keys.sort();
        let mut sorted_names = names.clone();
        sorted_names.sort();
        assert_eq!(sorted_names, sorted_keys);
    }

    #[test]
    fn toml_layers_over_defaults() {
        let c = Config::from_toml("robots = 7\ncriterion = \"time\"\nstarts = [[1, 2]]\n").unwrap();
        assert_eq!(c.robots, 7);
        assert_eq!(c.criterion, Criterion::Time);
        assert_eq!(c.starts, vec![[1, 2]]);
        assert_eq!(c.stay_cost, 0.3);
    }

    #[test]
    fn toml_errors_name_the_line() {
        let e = Config::from_toml("robots = 3\nsensor_rang = 4\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2"), "{e}");
        assert!(e.contains("sensor_rang"), "{e}");
        assert!(e.contains("(did you mean \"sensor_range\"?)"), "{e}");
        let mut c = Config::default();
        let e = c.set_pair("sensor_rnage=4").unwrap_err().to_string();
        assert!(
            e.starts_with(
                "unknown key \"sensor_rnage\" (did you mean \"sensor_range\"?); the keys are"
            ),
            "{e}"
        );
        let e = Config::from_toml("criterion = \"fast\"\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("fast"), "{e}");
    }

    #[test]
    fn set_parses_toml_values_and_bare_words() {
        let mut c = Config::default();
        c.set_pair("sensor_range=7.5").unwrap();
        c.set_pair("criterion=time").unwrap();
        c.set_pair("line_of_sight=false").unwrap();
        c.set_pair("max_steps=100").unwrap();
        c.set_pair("starts=[[3,4],[5,6]]").unwrap();
        c.set_pair("map=maps/x.txt").unwrap();
        assert_eq!(c.sensor_range, Length::Cells(7.5));
        assert_eq!(c.criterion, Criterion::Time);
        assert!(!c.line_of_sight);
        assert_eq!(c.max_steps, Some(100));
        assert_eq!(c.starts, vec![[3, 4], [5, 6]]);
        assert_eq!(c.map, "maps/x.txt");
        // Integers are accepted where floats are expected.
        c.set_pair("move_cost=2").unwrap();
        assert_eq!(c.move_cost, 2.0);
    }

    #[test]
    fn set_rejects_what_does_not_fit() {
        let mut c = Config::default();
        let before = c.clone();
        assert!(matches!(
            c.set_pair("robots"),
            Err(ConfigError::NotKeyValue(_))
        ));
        assert!(matches!(
            c.set_pair("robot=3"),
            Err(ConfigError::UnknownKey { .. })
        ));
        let e = c.set_pair("criterion=fast").unwrap_err().to_string();
        assert!(e.contains("criterion = fast"), "{e}");
        assert!(e.contains("energy"), "{e}");
        assert!(matches!(
            c.set_pair("robots=0"),
            Err(ConfigError::OutOfRange { .. })
        ));
        assert!(matches!(
            c.set_pair("robots=-2"),
            Err(ConfigError::BadValue { .. })
        ));
        assert!(matches!(
            c.set_pair("stay_cost=-1"),
            Err(ConfigError::OutOfRange { .. })
        ));
        assert!(matches!(
            c.set_pair("replan_every=0"),
            Err(ConfigError::OutOfRange { .. })
        ));
        assert_eq!(c, before, "a rejected override leaves the config unchanged");
    }
}
