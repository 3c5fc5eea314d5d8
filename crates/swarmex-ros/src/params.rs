//! The coordinator's parameters: what it reads, how it reads it, and how it drives the robots.

use crate::frames::Pose2;
use crate::occupancy::Reading;

/// What the coordinator does with each robot's target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Sends it as a `NavigateToPose` goal on `<ns>/navigate_to_pose` and follows the goal.
    Drive,
    /// Publishes it as a `PoseStamped` on `<ns>/exploration_goal`; the robot drives itself.
    Advise,
}

/// Where the map comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum MapSource {
    /// One merged map on this topic (with its updates on `<topic>_updates`).
    Merged(String),
    /// A map a robot on `<ns>/map`, each placed in the global frame by its robot's start pose (the pose
    /// of `<ns>/map` in the global frame, as multirobot_map_merge's `init_pose`).
    PerRobot(Vec<Pose2>),
}

/// Everything the coordinator is told.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// The robots' namespaces, in the order the strategy numbers them.
    pub robots: Vec<String>,
    /// Drive or advise.
    pub mode: Mode,
    /// Where the map comes from.
    pub maps: MapSource,
    /// The frame goals and the merged map are in (REP 105: `map`).
    pub global_frame: String,
    /// Each robot's base frame, under its namespace: `<ns>/<base_frame>`.
    pub base_frame: String,
    /// How the map is read.
    pub reading: Reading,
    /// A map of more cells than this is refused (logged), before it is read.
    pub max_cells: u64,
    /// Seconds between replannings at most (a goal's end replans at once).
    pub planner_period: f64,
    /// Seconds a robot may make no progress toward its goal (drive) before the goal is cancelled and
    /// blacklisted.
    pub progress_timeout: f64,
    /// Metres a robot must move to count as progress.
    pub progress_distance: f64,
    /// Metres around an aborted or timed-out goal that its robot no longer targets.
    pub blacklist_radius: f64,
    /// Seconds a blacklisting lasts (infinite: for the whole run).
    pub blacklist_time: f64,
    /// Seconds a robot may go without a pose before it is planned without (logged once).
    pub pose_timeout: f64,
    /// When exploration ends, send every robot back to where it was first seen.
    pub return_to_init: bool,
}

impl Params {
    /// The defaults, for these robots: drive, one merged map on `map`, map_server's thresholds, a 0.1 m
    /// radius, replanning at most once a second, 30 s without progress.
    pub fn new(robots: Vec<String>) -> Params {
        Params {
            robots,
            mode: Mode::Drive,
            maps: MapSource::Merged("map".into()),
            global_frame: "map".into(),
            base_frame: "base_link".into(),
            reading: Reading {
                thresholds: Default::default(),
                downsample: 1,
                robot_radius: 0.1,
            },
            max_cells: 64_000_000,
            planner_period: 1.0,
            progress_timeout: 30.0,
            progress_distance: 0.1,
            blacklist_radius: 0.5,
            blacklist_time: f64::INFINITY,
            pose_timeout: 5.0,
            return_to_init: false,
        }
    }

    /// The frame of robot `i`'s base: `<ns>/<base_frame>`.
    pub fn base_of(&self, i: usize) -> String {
        format!("{}/{}", self.robots[i], self.base_frame)
    }
}
