//! The named values of the configuration: strategies, criteria, selections, kernels, start modes.

use serde::{Deserialize, Serialize};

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
    /// Explore-Bench's multi-robot potential field: frontier clusters pull by size over path distance.
    Mmpf,
    /// Explore-Bench's cost method: the nearest frontier-cluster centre by 4-connected search.
    EbenchCost,
}

impl StrategyKind {
    /// Every strategy, in the order `compare` lists them.
    pub const ALL: [StrategyKind; 10] = [
        StrategyKind::TangJarvis,
        StrategyKind::NearestFrontier,
        StrategyKind::Minpos,
        StrategyKind::Burgard,
        StrategyKind::Hungarian,
        StrategyKind::VoronoiFrontier,
        StrategyKind::PotentialField,
        StrategyKind::RandomWalk,
        StrategyKind::Mmpf,
        StrategyKind::EbenchCost,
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
            StrategyKind::Mmpf => "mmpf",
            StrategyKind::EbenchCost => "ebench-cost",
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

/// Which robots share maps and positions over the links (SPEC 11).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hops {
    /// The robots of one connected component of the links share, as a relay network (`"multi"`).
    Multi,
    /// Only directly linked robots share (`1`).
    One,
}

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

/// How far robots' positions travel (SPEC 11).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SharePositions {
    /// Positions travel with the maps, over the links.
    InRange,
    /// Every robot learns every working robot's cell every step (a tracking system).
    Global,
}

/// Which neighbours a robot may move to, and which the distance transforms and paths step between.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Connectivity {
    /// The eight neighbours, diagonals at cost sqrt(2) (`"8"`, the default).
    #[default]
    Eight,
    /// The four orthogonal neighbours (`"4"`, Explore-Bench's grid).
    Four,
}

impl Connectivity {
    /// Returns true for the default, 8-connected moves.
    pub fn is_eight(&self) -> bool {
        *self == Connectivity::Eight
    }
}

impl Serialize for Connectivity {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(match self {
            Connectivity::Eight => "8",
            Connectivity::Four => "4",
        })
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

/// The shape of the range sensor's window (SPEC 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SensorShape {
    /// Every cell within Euclidean range (the default).
    #[default]
    Disc,
    /// Every cell within Chebyshev range: the square window Explore-Bench scans.
    Square,
}
