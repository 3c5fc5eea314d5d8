//! Teams of kinds (SPEC 13, `team`): the team as a list of kinds with counts, each with what differs
//! from the top-level options; and [`KindSettings`], a kind with every value filled in.

use super::{Config, ConfigError, Length, LengthIn, RunConfig};
use serde::{Deserialize, Serialize};

/// One kind of robot: how many of it, and what of it differs from the top-level options.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotKind {
    /// Its name, as reports, `runs.csv` and legends give it (default `kind 1`, `kind 2`, ...).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// How many robots are of it; at most one kind leaves it out and takes the rest of `robots`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
    /// Its sensor's range (cells, or metres as `"1.5m"`); default `sensor_range`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor_range: Option<Length>,
    /// Its field of view in degrees; default `sensor_fov`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor_fov: Option<f64>,
    /// Its sensor's beams; default `sensor_beams`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor_beams: Option<u32>,
    /// Moves a step, whole cells; default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<u32>,
    /// Its footprint's radius in cells; default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Energy of a move; default `move_cost`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub move_cost: Option<f64>,
    /// Energy of a step without a move; default `stay_cost`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stay_cost: Option<f64>,
}

/// The team as kinds (`team`); empty (the default): every robot the same, as the top-level options
/// say.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Team(pub Vec<RobotKind>);

/// The fastest speed a kind may have.
pub const MAX_SPEED: u32 = 64;

/// The largest footprint radius, in cells.
pub const MAX_RADIUS: f64 = 64.0;

/// A kind with every value filled in: what the simulator takes of it.
#[derive(Clone, Debug, PartialEq)]
pub struct KindSettings {
    /// Its name.
    pub name: String,
    /// Its robots.
    pub count: usize,
    /// Its sensor's range in cells.
    pub sensor_range: f64,
    /// Its field of view in degrees.
    pub sensor_fov: f64,
    /// Its sensor's beams, if it has beams.
    pub sensor_beams: Option<u32>,
    /// Moves a step.
    pub speed: u32,
    /// Footprint radius in cells.
    pub radius: f64,
    /// Energy of a move.
    pub move_cost: f64,
    /// Energy of a step without a move.
    pub stay_cost: f64,
}

impl Team {
    /// Returns true for the default: every robot the same.
    pub fn is_uniform(&self) -> bool {
        self.0.is_empty()
    }

    /// Returns the team as `runs.csv` and legends name it: each kind's name and count, `scout 1 +
    /// carrier 3` (empty for the default team).
    pub fn label(&self, robots: usize) -> String {
        let counts = self.counts(robots).unwrap_or_default();
        self.0
            .iter()
            .enumerate()
            .zip(counts)
            .map(|((i, k), n)| format!("{} {n}", kind_name(k, i)))
            .collect::<Vec<_>>()
            .join(" + ")
    }

    /// Returns the team as `runs.csv` names it, whatever the team size: each kind's name with its
    /// count (none for the kind that takes the rest), `scout 1 + carrier`.
    pub fn name(&self) -> String {
        let kinds = self.0.iter().enumerate();
        kinds
            .map(|(i, k)| match k.count {
                Some(n) => format!("{} {n}", kind_name(k, i)),
                None => kind_name(k, i),
            })
            .collect::<Vec<_>>()
            .join(" + ")
    }

    /// Returns each kind's count in a team of `robots`, or why they do not add up to it.
    pub fn counts(&self, robots: usize) -> Result<Vec<usize>, String> {
        let given: usize = self.0.iter().filter_map(|k| k.count).sum();
        let rest = self.0.iter().filter(|k| k.count.is_none()).count();
        match rest {
            0 if given != robots => Err(format!(
                "the kinds' counts add up to {given}, but robots = {robots} (make them add up, or leave \
                 one kind's count out for it to take the rest)"
            )),
            1 if given > robots => Err(format!(
                "the kinds' counts add up to {given}, more than robots = {robots}"
            )),
            0 | 1 => Ok(self
                .0
                .iter()
                .map(|k| k.count.unwrap_or(robots - given))
                .collect()),
            _ => Err(format!(
                "{rest} kinds leave their count out; at most one may (it takes the rest of robots)"
            )),
        }
    }
}

/// A kind's name: its own, or `kind N` (from 1).
fn kind_name(kind: &RobotKind, index: usize) -> String {
    kind.name
        .clone()
        .unwrap_or_else(|| format!("kind {}", index + 1))
}

impl RunConfig {
    /// Returns the team's kinds with every value filled in from the top-level options (one kind of
    /// every robot for the default team).
    pub fn kinds(&self) -> Vec<KindSettings> {
        let top = |k: &RobotKind, i: usize, count: usize| KindSettings {
            name: kind_name(k, i),
            count,
            sensor_range: k.sensor_range.map_or(self.sensor.range.0, |l| l.value()),
            sensor_fov: k.sensor_fov.unwrap_or(self.sensor.sensor_fov),
            sensor_beams: k.sensor_beams.or(self.sensor.sensor_beams),
            speed: k.speed.unwrap_or(1),
            radius: k.radius.unwrap_or(0.0),
            move_cost: k.move_cost.unwrap_or(self.motion.move_cost),
            stay_cost: k.stay_cost.unwrap_or(self.motion.stay_cost),
        };
        if self.team.is_uniform() {
            return vec![top(&RobotKind::default(), 0, self.robots)];
        }
        let counts = self.team.counts(self.robots).unwrap_or_default();
        self.team
            .0
            .iter()
            .zip(counts)
            .enumerate()
            .map(|(i, (k, n))| top(k, i, n))
            .collect()
    }

    /// Returns, for a team of kinds, each robot's kind and the kinds' names, as reports and pictures
    /// name them; `None` for the default team.
    pub fn named_kinds(&self) -> Option<(Vec<usize>, Vec<String>)> {
        let names = self.kinds().into_iter().map(|k| k.name).collect();
        (!self.team.is_uniform()).then(|| (self.kind_of_robots(), names))
    }

    /// Returns each robot's kind (an index into [`Config::kinds`]), robot 0 first: the kinds in the
    /// list's order.
    pub fn kind_of_robots(&self) -> Vec<usize> {
        self.kinds()
            .iter()
            .enumerate()
            .flat_map(|(i, k)| std::iter::repeat_n(i, k.count))
            .collect()
    }
}

impl<L: LengthIn> Config<L> {
    /// Checks the team: its counts add up to `robots`, and each kind's values are in their ranges.
    pub(super) fn check_team(&self) -> Result<(), ConfigError> {
        if self.team.is_uniform() {
            return Ok(());
        }
        let bad = |reason: String| ConfigError::BadValue {
            key: "team".into(),
            value: toml::Value::try_from(&self.team)
                .map(|v| v.to_string())
                .unwrap_or_default(),
            reason,
        };
        self.team.counts(self.robots).map_err(bad)?;
        for (i, k) in self.team.0.iter().enumerate() {
            let which = match &k.name {
                Some(name) => format!("{name} (kind {})", i + 1),
                None => format!("kind {}", i + 1),
            };
            let at = |key: &str, value: String, expected: &str| {
                bad(format!("{which}: {key} = {value}: expected {expected}"))
            };
            if k.count == Some(0) {
                return Err(at("count", "0".into(), "a whole number from 1 up"));
            }
            if let Some(s) = k.speed.filter(|s| !(1..=MAX_SPEED).contains(s)) {
                return Err(at("speed", s.to_string(), "a whole number from 1 to 64"));
            }
            if let Some(r) = k.radius.filter(|r| !(0.0..=MAX_RADIUS).contains(r)) {
                return Err(at(
                    "radius",
                    r.to_string(),
                    "a number of cells from 0 to 64",
                ));
            }
            if let Some(f) = k.sensor_fov.filter(|f| !(*f > 0.0 && *f <= 360.0)) {
                return Err(at(
                    "sensor_fov",
                    f.to_string(),
                    "a number of degrees in (0, 360]",
                ));
            }
            if let Some(b) = k.sensor_beams.filter(|b| !(1..=1_000_000).contains(b)) {
                return Err(at(
                    "sensor_beams",
                    b.to_string(),
                    "a whole number from 1 to 1000000",
                ));
            }
            if let Some(l) = k
                .sensor_range
                .filter(|l| !(l.value() >= 0.0 && l.value().is_finite()))
            {
                return Err(at("sensor_range", l.to_string(), "a finite length >= 0"));
            }
            for (key, cost) in [("move_cost", k.move_cost), ("stay_cost", k.stay_cost)] {
                if let Some(c) = cost.filter(|c| !(*c >= 0.0 && c.is_finite())) {
                    return Err(at(key, c.to_string(), "a finite number >= 0"));
                }
            }
        }
        Ok(())
    }
}

impl Team {
    /// Returns the team with every kind's range in cells, or `None` when one is in metres and there is
    /// no resolution.
    pub(super) fn in_cells(&self, resolution: Option<f64>) -> Option<Team> {
        let mut team = self.clone();
        for k in &mut team.0 {
            if let Some(l) = k.sensor_range {
                k.sensor_range = Some(Length::Cells(l.in_cells(resolution)?.0));
            }
        }
        Some(team)
    }
}
