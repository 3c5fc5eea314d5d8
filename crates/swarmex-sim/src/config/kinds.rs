//! The named values of the configuration: criteria, selections, kernels, start modes, motion, sensor
//! shapes, and the strategy a run names ([`StrategyKind`], one of [`crate::strategy::STRATEGIES`]).
//!
//! Each is read and written as its name, and lists its names ([`Choice`]) for the option table, the
//! documentation and the viewer's menus.

use crate::strategy::{StrategyInfo, STRATEGIES};
use serde::{Deserialize, Serialize};

/// A value of the configuration chosen from a fixed list of names.
pub trait Choice: Sized + Copy + 'static {
    /// Returns the name the configuration writes for this value.
    fn name(self) -> &'static str;
    /// Returns every value's name, in the order the documentation lists them.
    fn names() -> Vec<&'static str>;
}

/// Defines a choice read and written as its names (kebab-case words): the enum, [`Choice`], `Display`,
/// `FromStr` and serde, so that a name is written once. A name that is not one of them is refused as
/// serde refuses an unknown variant ("unknown variant `x`, expected one of `a`, `b`").
macro_rules! choice {
    ($(#[$meta:meta])* pub enum $name:ident { $($(#[$vmeta:meta])* $variant:ident = $text:literal,)+ }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $name {
            $($(#[$vmeta])* $variant,)+
        }

        impl $name {
            /// Every value, in the order the documentation lists them.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];
        }

        impl Choice for $name {
            fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }
            fn names() -> Vec<&'static str> {
                vec![$($text),+]
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $name {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                $name::ALL
                    .iter()
                    .copied()
                    .find(|v| v.name() == s)
                    .ok_or_else(|| unknown_name(s, &<$name as Choice>::names()))
            }
        }

        impl Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let text = String::deserialize(d)?;
                text.parse().map_err(serde::de::Error::custom)
            }
        }

        impl super::fields::AsNumber for $name {}
    };
}

/// serde's words for a name that is none of `names`.
fn unknown_name(s: &str, names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    let expected = match quoted.as_slice() {
        [one] => format!("expected {one}"),
        [a, b] => format!("expected {a} or {b}"),
        _ => format!("expected one of {}", quoted.join(", ")),
    };
    format!("unknown variant `{s}`, {expected}")
}

choice! {
    /// What a robot does when no unknown cell is nearer to it than to every other robot (SPEC 5).
    pub enum Criterion {
        /// Conserve energy: stay in place (the paper's setting for all its results).
        Energy = "energy",
        /// Finish sooner: head for the nearest reachable unknown cell anyway.
        Time = "time",
    }
}

choice! {
    /// Which of a robot's candidate cells the Tang-Jarvis planner picks (SPEC 5).
    pub enum Selection {
        /// The candidate with the largest O - S, the paper's objective.
        MaxGap = "max-gap",
        /// The nearest candidate, the other reading of the paper's "move to the closest one".
        NearestOwn = "nearest-own",
    }
}

choice! {
    /// How robots are placed at the start (SPEC 9).
    pub enum StartMode {
        /// Within `cluster_radius` of a random centre in the largest free component.
        Cluster = "cluster",
        /// Anywhere in the largest free component.
        Uniform = "uniform",
        /// At the cells listed in `starts`.
        Fixed = "fixed",
    }
}

choice! {
    /// How the Tang-Jarvis planner computes each cell's nearest robots.
    pub enum Kernel {
        /// One two-label sweep for the whole team, O(N) per step.
        TwoLabel = "two-label",
        /// One Self-Map per robot, O(nN) per step: the direct reading, kept as the reference.
        PerRobot = "per-robot",
    }
}

choice! {
    /// What ground robots make of MovingAI's water cells (`W`).
    pub enum WaterRule {
        /// Water is an obstacle (the benchmark's rule for ground units).
        Obstacle = "obstacle",
        /// Water is free.
        Free = "free",
    }
}

choice! {
    /// How far robots' positions travel (SPEC 11).
    pub enum SharePositions {
        /// Positions travel with the maps, over the links.
        InRange = "in-range",
        /// Every robot learns every working robot's cell every step (a tracking system).
        Global = "global",
    }
}

choice! {
    /// What ends a run as complete (SPEC 8 and 11).
    pub enum EndRule {
        /// The union of the working robots' maps covers R and B (SPEC 8).
        TeamKnows = "team-knows",
        /// The base station's map covers R and B (SPEC 11, with a `base`).
        BaseKnows = "base-knows",
    }
}

choice! {
    /// Which cells a run must know (SPEC 8), for its coverage and its end.
    pub enum CoverageCells {
        /// R and B: the free cells reachable from the starts and the obstacles beside them (the
        /// default).
        Goal = "goal",
        /// Every cell the map does not mark unknown, with a run done once more than `stop_coverage`
        /// of them is known: Explore-Bench's measure (`total_cell_size`, and its `> 0.98`).
        Mapped = "mapped",
    }
}

choice! {
    /// What an obstacle on a line of sight hides (the disc and the square sensors).
    pub enum WallRule {
        /// Everything behind it: a cell is sensed when no obstacle lies strictly between (SPEC 3).
        First = "first",
        /// Everything behind it but more obstacles: an obstacle is sensed when its line runs only
        /// through obstacles from the first one on, so a wall seen at a grazing angle is seen whole.
        Surface = "surface",
    }
}

choice! {
    /// How a robot walks to its target.
    pub enum PathRule {
        /// Along its strategy's path on the known map (the default).
        Known = "known",
        /// Along Explore-Bench's A* path on the ground truth, searched at every planning moment.
        ExploreBench = "explore-bench",
    }
}

choice! {
    /// The shape of the range sensor's window (SPEC 3).
    pub enum SensorShape {
        /// Every cell within Euclidean range (the default).
        Disc = "disc",
        /// Every cell within Chebyshev range: the square window Explore-Bench scans.
        Square = "square",
        /// Explore-Bench's scan itself: its window, its rays from the window's border, walls seen whole
        /// at grazing angles, the 3 x 3 around the robot.
        ExploreBench = "explore-bench",
    }
}

/// The exploration strategy a configuration names: one of [`STRATEGIES`], read and written as its name.
#[derive(Clone, Copy)]
pub struct StrategyKind(&'static StrategyInfo);

impl StrategyKind {
    /// The paper's planner, Tang & Jarvis 2003 (the default).
    pub const TANG_JARVIS: StrategyKind = StrategyKind(&crate::strategy::tang_jarvis::INFO);

    /// Returns every strategy, in the order `compare` lists them.
    pub fn all() -> impl Iterator<Item = StrategyKind> {
        STRATEGIES.iter().map(|&info| StrategyKind(info))
    }

    /// Returns the strategy of this command-line name, if there is one.
    pub fn named(name: &str) -> Option<StrategyKind> {
        StrategyKind::all().find(|k| k.name() == name)
    }

    /// Returns the strategy's command-line name (`tang-jarvis`, ...).
    pub fn name(self) -> &'static str {
        self.0.name
    }

    /// Returns what the strategy declares about itself: how it is built, its parameters, what it needs.
    pub fn info(self) -> &'static StrategyInfo {
        self.0
    }
}

impl Choice for StrategyKind {
    fn name(self) -> &'static str {
        self.0.name
    }
    fn names() -> Vec<&'static str> {
        STRATEGIES.iter().map(|s| s.name).collect()
    }
}

impl PartialEq for StrategyKind {
    fn eq(&self, other: &Self) -> bool {
        self.0.name == other.0.name
    }
}

impl Eq for StrategyKind {}

impl std::hash::Hash for StrategyKind {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.0.name.hash(state);
    }
}

impl std::fmt::Debug for StrategyKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "StrategyKind({:?})", self.0.name)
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
        StrategyKind::all()
            .find(|k| k.name() == s.trim())
            .ok_or_else(|| {
                let names = StrategyKind::names();
                format!(
                    "unknown strategy {s:?}{}; the strategies are: {}",
                    crate::suggest::hint(s.trim(), names.iter().copied()),
                    names.join(", ")
                )
            })
    }
}

impl Serialize for StrategyKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for StrategyKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        StrategyKind::all()
            .find(|k| k.name() == text)
            .ok_or_else(|| serde::de::Error::custom(unknown_name(&text, &StrategyKind::names())))
    }
}

impl super::fields::AsNumber for StrategyKind {}

/// Which robots share maps and positions over the links (SPEC 11). Written `"multi"` and `1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hops {
    /// The robots of one connected component of the links share, as a relay network (`"multi"`).
    Multi,
    /// Only directly linked robots share (`1`).
    One,
}

impl Choice for Hops {
    fn name(self) -> &'static str {
        match self {
            Hops::Multi => "multi",
            Hops::One => "1",
        }
    }
    fn names() -> Vec<&'static str> {
        vec!["multi", "1"]
    }
}

impl super::fields::AsNumber for Hops {}

impl Serialize for Hops {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Hops::Multi => s.serialize_str("multi"),
            Hops::One => s.serialize_i64(1),
        }
    }
}

impl<'de> Deserialize<'de> for Hops {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        const EXPECTED: &str = "\"multi\" or 1";
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Hops;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(EXPECTED)
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Hops, E> {
                match v {
                    1 => Ok(Hops::One),
                    _ => Err(E::custom(format!("{v}: expected {EXPECTED}"))),
                }
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Hops, E> {
                self.visit_i64(v.min(i64::MAX as u64) as i64)
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Hops, E> {
                Err(E::custom(format!("{v}: expected {EXPECTED}")))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Hops, E> {
                match v.trim() {
                    "multi" => Ok(Hops::Multi),
                    "1" => Ok(Hops::One),
                    other => Err(E::custom(format!("{other:?}: expected {EXPECTED}"))),
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// Which neighbours a robot may move to, and which the distance transforms and paths step between.
/// Written `"8"` and `"4"`; the numbers 8 and 4 read as well.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Connectivity {
    /// The eight neighbours, diagonals at cost sqrt(2) (`"8"`, the default).
    #[default]
    Eight,
    /// The four orthogonal neighbours (`"4"`, Explore-Bench's grid).
    Four,
}

impl Choice for Connectivity {
    fn name(self) -> &'static str {
        match self {
            Connectivity::Eight => "8",
            Connectivity::Four => "4",
        }
    }
    fn names() -> Vec<&'static str> {
        vec!["8", "4"]
    }
}

impl super::fields::AsNumber for Connectivity {}

impl Serialize for Connectivity {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Connectivity {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        const EXPECTED: &str = "\"8\" or \"4\"";
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Connectivity;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(EXPECTED)
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Connectivity, E> {
                self.visit_str(&v.to_string())
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Connectivity, E> {
                self.visit_str(&v.to_string())
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Connectivity, E> {
                Err(E::custom(format!("{v}: expected {EXPECTED}")))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Connectivity, E> {
                match v.trim() {
                    "8" => Ok(Connectivity::Eight),
                    "4" => Ok(Connectivity::Four),
                    other => Err(E::custom(format!("{other:?}: expected {EXPECTED}"))),
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}
