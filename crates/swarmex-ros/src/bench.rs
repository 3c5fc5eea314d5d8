//! How long the coordinator takes from a map message to goals, for `swarmex bench --ros`.
//!
//! The workload: a large map, its left half known as the truth has it and its right half unknown (one
//! long frontier), robots spread over the known half's free cells, one message of it as a SLAM node
//! would publish it. Timed: the message read into the planning map (thresholds, the footprint), and the
//! planning of every robot until its goal is out.

use crate::coordinator::{Command, Coordinator};
use crate::frames::Pose2;
use crate::msgs::*;
use crate::occupancy::{OccupancyMap, PlanningMap};
use crate::params::Params;
use ros2_client::builtin_interfaces::Time;
use std::time::{Duration, Instant};
use swarmex_grid::{Grid, Terrain};

/// One timing: the fastest of a few repetitions.
#[derive(Clone, Copy, Debug)]
pub struct Latency {
    /// The message read into the planning map.
    pub read: Duration,
    /// From the message to the goals: reading and planning.
    pub total: Duration,
    /// Goals sent.
    pub goals: usize,
}

/// The workload's message: `truth` (row 0 at the origin) at `resolution`, its right half unknown.
pub fn half_known(truth: &Grid<Terrain>, resolution: f64) -> OccupancyGrid {
    let w = truth.width();
    let data = (0..truth.len())
        .map(|c| match (c % w < w / 2, truth[c]) {
            (false, _) => -1,
            (true, Terrain::Free) => 0,
            (true, Terrain::Obstacle) => 100,
        })
        .collect();
    OccupancyGrid {
        header: Header::now("map"),
        info: MapMetaData {
            map_load_time: Time::now(),
            resolution: resolution as f32,
            width: w as u32,
            height: truth.height() as u32,
            origin: Pose {
                position: Point::default(),
                orientation: Quaternion::from_yaw(0.0),
            },
        },
        data,
    }
}

/// `robots` free cells of the known half, spread evenly through it.
fn spread(truth: &Grid<Terrain>, robots: usize) -> Vec<usize> {
    let w = truth.width();
    let free: Vec<usize> = (0..truth.len())
        .filter(|&c| c % w < w / 2 && truth[c] == Terrain::Free)
        .collect();
    (0..robots).map(|i| free[i * free.len() / robots]).collect()
}

/// Times the coordinator on the workload: the best of `reps`.
pub fn map_to_goals(
    truth: &Grid<Terrain>,
    resolution: f64,
    robots: usize,
    downsample: usize,
    config: &swarmex_sim::Config,
    reps: u32,
) -> Latency {
    let msg = half_known(truth, resolution);
    let names: Vec<String> = (1..=robots).map(|i| format!("robot{i}")).collect();
    let mut params = Params::new(names.clone());
    params.reading.robot_radius = 0.1;
    params.reading.downsample = downsample;
    let cells = spread(truth, robots);
    let tf = TfMessage {
        transforms: cells
            .iter()
            .zip(&names)
            .map(|(&c, ns)| {
                let (x, y) = truth.xy(c);
                let at = Pose2 {
                    x: (x as f64 + 0.5) * resolution,
                    y: (y as f64 + 0.5) * resolution,
                    yaw: 0.0,
                };
                TransformStamped::planar("map", &format!("{ns}/base_link"), Time::now(), at)
            })
            .collect(),
    };
    let mut best = Latency {
        read: Duration::MAX,
        total: Duration::MAX,
        goals: 0,
    };
    for _ in 0..reps.max(1) {
        let started = Instant::now();
        let map = OccupancyMap::from_message(&msg, u64::MAX).expect("the workload's map is valid");
        let _ = PlanningMap::read(&map, &params.reading);
        best.read = best.read.min(started.elapsed());

        let mut coordinator = Coordinator::new(params.clone(), config.clone());
        coordinator.on_tf(None, &tf);
        let started = Instant::now();
        coordinator.on_map(None, &msg);
        let out = coordinator.tick(0.0);
        let total = started.elapsed();
        if total < best.total {
            best.total = total;
            best.goals = out
                .iter()
                .filter(|c| matches!(c, Command::Navigate { .. }))
                .count();
        }
    }
    best
}
