//! The sections of a configuration, each with its defaults (`Default`). Their fields are flattened into
//! one level of keys, each described by its entry in [`super::OPTIONS`]: a section is how the code groups
//! options, not how users name them.

use super::{
    BaseCell, Connectivity, CoverageCells, Criterion, EndRule, FailureList, Hops, Kernel, Length,
    LengthIn, Limit, PathRule, Selection, SensorShape, SharePositions, StartMode, WallRule,
    WaterRule,
};
use swarmex_grid::Corners;

/// Communication and own maps (SPEC 11); the defaults are the paper's shared map.
#[derive(Clone, Debug, PartialEq)]
pub struct CommConfig<L = Length> {
    /// Robots within this Euclidean distance of each other (cell centres) are linked: cells, metres with
    /// a unit, or `"inf"`. Default `inf`: one shared map, the paper's model.
    pub range: L,
    /// Whether a ground-truth obstacle strictly between two robots' centres cuts their link. Default
    /// false.
    pub line_of_sight: bool,
    /// `"multi"` (a component of the links shares, relaying) or 1 (only direct links). Default `multi`.
    pub hops: Hops,
    /// `"in-range"` (positions travel with the maps) or `"global"` (every robot knows every working
    /// robot's cell every step). Default `in-range`.
    pub share_positions: SharePositions,
    /// Records older than this many steps stand for no robot in planning. Default 20 (chosen by
    /// measurement: the README's communication section).
    pub record_ttl: Limit,
    /// The chance that a link fails in a step, from its own seeded stream. Default 0.
    pub loss: f64,
    /// The cells a link carries a step in each direction. Default `inf`: a component merges its maps.
    pub bandwidth: Limit,
    /// A base station's cell. Default none.
    pub base: Option<BaseCell>,
    /// What ends a run as complete: the team's maps or the base's. Default `team-knows`.
    pub end: EndRule,
}

impl<L: LengthIn> CommConfig<L> {
    /// Returns true when the robots keep their own maps: a finite range, line of sight, a lossy or
    /// narrow link, or a base station.
    pub fn is_limited(&self) -> bool {
        !self.range.is_infinite()
            || self.line_of_sight
            || self.loss > 0.0
            || self.bandwidth != Limit::Unlimited
            || self.base.is_some()
    }
}

/// Robot failures (SPEC 12); by default none.
#[derive(Clone, Debug, PartialEq)]
pub struct FailureConfig {
    /// Failures at given steps, `"ROBOT@STEP,..."`. Default none.
    pub failures: FailureList,
    /// The chance that a working robot fails in a step, from its own seeded stream. Default 0.
    pub failure_rate: f64,
    /// Whether the robots sharing with a robot learn at once that it failed. Default true.
    pub failure_detection: bool,
}

impl FailureConfig {
    /// Returns true when robots may fail in a run.
    pub fn any(&self) -> bool {
        !self.failures.is_empty() || self.failure_rate > 0.0
    }
}

/// The parameters of the competitor strategies.
#[derive(Clone, Debug, PartialEq)]
pub struct StrategyParams<L = Length> {
    /// Frontier strategies: the smallest cluster of frontier cells that counts. Default 1.
    pub min_frontier_size: usize,
    /// `burgard`: the weight of path cost against utility. Default 1.0.
    pub burgard_beta: f64,
    /// `potential-field`'s parameters.
    pub potential_field: PotentialFieldConfig<L>,
    /// `mmpf`'s and `ebench-cost`'s parameters (Explore-Bench's).
    pub mmpf: MmpfConfig,
}

/// The parameters of Explore-Bench's planners, `mmpf` and `ebench-cost`, with its defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct MmpfConfig {
    /// Two frontier cells closer than this (Manhattan) join one cluster. Default 3.
    pub cluster_distance: u32,
    /// The attraction gain of a cluster: its pull on a cell is `gain x size / distance`. Default 1.
    pub attract: f64,
    /// The penalty on a cell the robot's descent has already passed, per pass, times the number of
    /// times the descent was stuck plus one. Default 5.
    pub revisit_penalty: f64,
    /// The longest descent, in iterations. Default 3000.
    pub max_iterations: u32,
}

impl Default for MmpfConfig {
    fn default() -> Self {
        MmpfConfig {
            cluster_distance: 3,
            attract: 1.0,
            revisit_penalty: 5.0,
            max_iterations: 3000,
        }
    }
}

/// The parameters of the `potential-field` strategy.
#[derive(Clone, Debug, PartialEq)]
pub struct PotentialFieldConfig<L = Length> {
    /// How far obstacles and robots repel (Euclidean): cells, or metres with a unit. Default 3 (cells).
    pub range: L,
    /// The repulsion gain of a known obstacle cell, in units of the frontier's attraction. Default 1.0.
    pub obstacle_gain: f64,
    /// The repulsion gain of another robot, in units of the attraction. Default 1.0.
    pub robot_gain: f64,
    /// How many of its last cells a robot avoids stepping back onto. Default 8.
    pub memory: usize,
}

/// The range sensor (SPEC 3).
#[derive(Clone, Debug, PartialEq)]
pub struct SensorConfig<L = Length> {
    /// Range between cell centres: cells, or metres with a unit (`"1.5m"`) on a map with a resolution.
    /// Default 5 (cells).
    pub range: L,
    /// Whether ground-truth obstacles block the sensor (Bresenham line). Default true.
    pub line_of_sight: bool,
    /// The window the sensor covers: `disc` (Euclidean range) or `square` (Chebyshev range,
    /// Explore-Bench's scan). Default `disc`.
    pub sensor_shape: SensorShape,
    /// What an obstacle on a line of sight hides: `first` (all behind it) or `surface` (all but the
    /// obstacles behind it, from the first on). Default `first`.
    pub sensor_walls: WallRule,
    /// The field of view in degrees, (0, 360], centred on the robot's heading (SPEC 13). Default 360.
    pub sensor_fov: f64,
    /// A ray-cast sensor of this many beams over the field of view (SPEC 13); `None` (the default):
    /// every cell in range by SPEC 3's line rule.
    pub sensor_beams: Option<u32>,
    /// The chance, in [0, 1), that a beam returns nothing. Default 0.
    pub beam_dropout: f64,
    /// Whether every robot senses all around once at time 0, as a robot that turns in place before it
    /// sets off. Default false.
    pub scan_on_start: bool,
}

/// Moves, their costs, and congestion.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionConfig {
    /// `"8"`: moves, distance transforms and paths to the eight neighbours; `"4"`: to the four
    /// orthogonal ones (Explore-Bench's grid). Default `"8"`.
    pub motion: Connectivity,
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
    /// Whether robots may stand in one cell and pass through each other (Explore-Bench's robots do):
    /// no conflicts between moves, and no robot's cell closed to the others' paths. Default false.
    pub robots_share_cells: bool,
    /// How a robot walks to its target: `known` (its strategy's path on the known map) or
    /// `explore-bench` (Explore-Bench's A* on the ground truth). Default `known`.
    pub paths: PathRule,
}

impl MotionConfig {
    /// The corner rule robots move by, from `motion` and `corner_cutting`.
    pub fn corners(&self) -> Corners {
        match self.motion {
            Connectivity::Four => Corners::NoDiagonals,
            Connectivity::Eight => Corners::cutting(self.corner_cutting),
        }
    }
}

/// The Tang-Jarvis planner's options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangJarvisConfig {
    /// What a robot with no candidate does: `energy` (stay) or `time` (nearest unknown). Default `energy`.
    pub criterion: Criterion,
    /// Which candidate the planner takes: `max-gap` or `nearest-own`. Default `max-gap`.
    pub selection: Selection,
    /// Two O - S gaps within this many cells of each other are a tie. Default 1e-9.
    pub tie_epsilon: f64,
    /// How the planner computes each cell's nearest robots: `two-label` or `per-robot` (same results).
    /// Default `two-label`.
    pub kernel: Kernel,
}

/// How often robots plan, and when a run ends incomplete.
#[derive(Clone, Debug, PartialEq)]
pub struct ScheduleConfig {
    /// Robots re-plan every this many steps and follow their last path in between. Default 1.
    pub replan_every: u32,
    /// The run ends incomplete after this many steps. Default (absent) 20 * W * H.
    pub max_steps: Option<u64>,
    /// The run ends incomplete when no robot moved for this many steps. Default (absent) 2 * W * H.
    pub stall_steps: Option<u64>,
    /// The run ends, complete, once this share of R and B is known. Default 1 (all of it, SPEC 8).
    pub stop_coverage: f64,
    /// Which cells the run must know: `goal` (R and B) or `mapped` (Explore-Bench's: every cell the map
    /// does not mark unknown). Default `goal`.
    pub coverage_cells: CoverageCells,
    /// Verify after every step what SPEC promises, and end the run at the first rule broken
    /// (`check-failed`, with the report's `violation`). Changes nothing else. Default false.
    pub check: bool,
    /// The seconds one step stands for (SPEC 13), on a map with a cell size: reports then give times
    /// in seconds beside steps. Default none.
    pub step_seconds: Option<f64>,
}

/// Where the robots start.
#[derive(Clone, Debug, PartialEq)]
pub struct StartConfig<L = Length> {
    /// Start placement: `cluster`, `uniform` or `fixed`. Default `cluster`.
    pub mode: StartMode,
    /// Radius (Euclidean) of the start cluster around its centre: cells, or metres with a unit.
    /// Default 3 (cells).
    pub cluster_radius: L,
    /// The start cells `[x, y]` for `start = "fixed"`, one per robot. Default empty.
    pub starts: Vec<[usize; 2]>,
}

/// How a map file is read and resampled.
#[derive(Clone, Debug, PartialEq)]
pub struct MapReading {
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

impl<L: LengthIn> Default for CommConfig<L> {
    fn default() -> Self {
        CommConfig {
            range: L::cells(f64::INFINITY),
            line_of_sight: false,
            hops: Hops::Multi,
            share_positions: SharePositions::InRange,
            record_ttl: Limit::Finite(20),
            loss: 0.0,
            bandwidth: Limit::Unlimited,
            base: None,
            end: EndRule::TeamKnows,
        }
    }
}

impl Default for FailureConfig {
    fn default() -> Self {
        FailureConfig {
            failures: FailureList::default(),
            failure_rate: 0.0,
            failure_detection: true,
        }
    }
}

impl<L: LengthIn> Default for StrategyParams<L> {
    fn default() -> Self {
        StrategyParams {
            min_frontier_size: 1,
            burgard_beta: 1.0,
            potential_field: PotentialFieldConfig::default(),
            mmpf: MmpfConfig::default(),
        }
    }
}

impl<L: LengthIn> Default for PotentialFieldConfig<L> {
    fn default() -> Self {
        PotentialFieldConfig {
            range: L::cells(3.0),
            obstacle_gain: 1.0,
            robot_gain: 1.0,
            memory: 8,
        }
    }
}

impl<L: LengthIn> Default for SensorConfig<L> {
    fn default() -> Self {
        SensorConfig {
            range: L::cells(5.0),
            line_of_sight: true,
            sensor_shape: SensorShape::Disc,
            sensor_walls: WallRule::First,
            sensor_fov: 360.0,
            sensor_beams: None,
            beam_dropout: 0.0,
            scan_on_start: false,
        }
    }
}

impl Default for MotionConfig {
    fn default() -> Self {
        MotionConfig {
            motion: Connectivity::Eight,
            corner_cutting: false,
            move_cost: 1.0,
            stay_cost: 0.3,
            congestion: true,
            congestion_distance: 1,
            robots_share_cells: false,
            paths: PathRule::Known,
        }
    }
}

impl Default for TangJarvisConfig {
    fn default() -> Self {
        TangJarvisConfig {
            criterion: Criterion::Energy,
            selection: Selection::MaxGap,
            tie_epsilon: 1e-9,
            kernel: Kernel::TwoLabel,
        }
    }
}

impl Default for ScheduleConfig {
    fn default() -> Self {
        ScheduleConfig {
            replan_every: 1,
            max_steps: None,
            stall_steps: None,
            stop_coverage: 1.0,
            coverage_cells: CoverageCells::Goal,
            check: false,
            step_seconds: None,
        }
    }
}

impl<L: LengthIn> Default for StartConfig<L> {
    fn default() -> Self {
        StartConfig {
            mode: StartMode::Cluster,
            cluster_radius: L::cells(3.0),
            starts: Vec::new(),
        }
    }
}

impl Default for MapReading {
    fn default() -> Self {
        MapReading {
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
