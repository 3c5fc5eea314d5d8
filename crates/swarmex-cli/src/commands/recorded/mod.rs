//! Recorded runs: `swarmex replay` (what each strategy would have chosen, moment by moment), `swarmex
//! diagnose` (why exploration stops on the recorded map) and `swarmex score` (against a ground truth).

mod diagnose;
mod replay;
mod score;

pub use diagnose::{diagnose, DiagnoseArgs};
pub use replay::{replay, ReplayArgs};
pub use score::{score, ScoreArgs};

use crate::input::bad;
use anyhow::Result;
use std::path::PathBuf;
use swarmex_bag::{Bag, BagError, Reading, Recording};
use swarmex_ros::frames::Pose2;
use swarmex_ros::occupancy::Thresholds;

/// Which recording, and how it is read.
#[derive(clap::Args)]
pub struct Source {
    /// The recording: a rosbag2 folder, or its .mcap or .db3 file.
    #[arg(value_name = "BAG")]
    pub(super) bag: PathBuf,
    /// The map's topic (its updates on <topic>_updates).
    #[arg(long, value_name = "TOPIC", default_value = "/map")]
    pub(super) map_topic: String,
    /// The frame of the map and of the robots' poses.
    #[arg(long, value_name = "FRAME", default_value = "map")]
    pub(super) global_frame: String,
    /// Each robot's base frame, under its namespace.
    #[arg(long, value_name = "FRAME", default_value = "base_link")]
    pub(super) base_frame: String,
    /// The robots' namespaces (comma-separated) [default: every <ns>/<base-frame> in TF and every
    /// odometry].
    #[arg(long = "robot", value_name = "NS,...", value_delimiter = ',')]
    pub(super) robots: Vec<String>,
}

impl Source {
    pub(super) fn open(&self) -> Result<(Bag, Recording)> {
        let bag = Bag::open(&self.bag).map_err(bad)?;
        let topic = format!("/{}", self.map_topic.trim_start_matches('/'));
        let recording = Recording::new(Reading {
            map_topic: topic,
            global_frame: self.global_frame.trim_matches('/').to_string(),
            base_frame: self.base_frame.trim_matches('/').to_string(),
            ..Reading::default()
        });
        Ok((bag, recording))
    }

    /// The robots of the moment and their poses: the given namespaces, else those the recording names.
    pub(super) fn poses(&self, rec: &Recording) -> Result<Vec<(String, Pose2)>, BagError> {
        let names = if self.robots.is_empty() {
            rec.robots()
        } else {
            self.robots.clone()
        };
        names
            .into_iter()
            .map(|ns| {
                rec.pose(&ns)
                    .map(|p| (ns.clone(), p))
                    .map_err(|why| BagError::NoPose {
                        robot: ns,
                        frame: rec.reading.global_frame.clone(),
                        why,
                    })
            })
            .collect()
    }
}

/// How the recorded map is read for planning.
#[derive(clap::Args)]
pub struct MapFlags {
    /// An occupancy below this (0-1) is free.
    #[arg(long, value_name = "P", default_value_t = 0.196)]
    pub(super) free_thresh: f64,
    /// An occupancy above this (0-1) is an obstacle.
    #[arg(long, value_name = "P", default_value_t = 0.65)]
    pub(super) occupied_thresh: f64,
    /// The robots' radius in metres: obstacles grow by it.
    #[arg(long, value_name = "METRES", default_value_t = 0.0)]
    pub(super) robot_radius: f64,
}

impl MapFlags {
    pub(super) fn thresholds(&self) -> Result<Thresholds> {
        let ok = |v: f64| (0.0..=1.0).contains(&v);
        if !ok(self.free_thresh)
            || !ok(self.occupied_thresh)
            || self.free_thresh > self.occupied_thresh
        {
            return Err(bad(format!(
                "--free-thresh {} --occupied-thresh {}: expected occupancies from 0 to 1, free <= occupied",
                self.free_thresh, self.occupied_thresh
            )));
        }
        if !(self.robot_radius >= 0.0 && self.robot_radius.is_finite()) {
            return Err(bad(format!(
                "--robot-radius {}: expected metres, 0 or more",
                self.robot_radius
            )));
        }
        Ok(Thresholds {
            free: self.free_thresh,
            occupied: self.occupied_thresh,
        })
    }
}
