//! rosbag2 recordings for swarmex: read (MCAP and SQLite `.db3`, message by message), written (MCAP,
//! from a swarmex run), followed as a [`Recording`] (the map with its updates, TF, odometry), diagnosed
//! ([`diagnose`]: every frontier region and why it is or is not a target) and scored against a ground
//! truth ([`score`]).
//!
//! Messages are decoded from CDR ([`cdr`], the `cdr-encoding` crate) into the message structs the ROS
//! node uses (`swarmex_ros::msgs`).
#![forbid(unsafe_code)]

pub mod bench;
pub mod cdr;
pub mod defs;
pub mod diagnose;
pub mod read;
pub mod record;
pub mod recording;
pub mod score;
pub mod write;

pub use read::{Bag, RawMessage, Storage, TopicInfo};
pub use recording::{Event, Reading, Recording};
pub use write::BagWriter;

use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a bag could not be read or written.
#[derive(Debug, Error)]
pub enum BagError {
    /// The file system said no.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Not a bag at all.
    #[error("{path}: not a rosbag2 recording: {why}")]
    NotABag {
        /// The file.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// A bag that ends early or holds records that do not parse.
    #[error("{path}: truncated or corrupt: {why}")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// A message of a needed topic that cannot be used.
    #[error("topic {topic}, message at {time_ns} ns: {why}")]
    Message {
        /// Its topic.
        topic: String,
        /// Its time.
        time_ns: u64,
        /// What is wrong.
        why: String,
    },
    /// No message on the map topic.
    #[error(
        "{path}: no nav_msgs/msg/OccupancyGrid on {topic}; the bag has {}",
        list(topics)
    )]
    NoMap {
        /// The bag.
        path: PathBuf,
        /// The topic looked for.
        topic: String,
        /// What the bag has.
        topics: Vec<TopicInfo>,
    },
    /// A robot whose pose the recording does not give.
    #[error("robot {robot}: no pose in {frame}: {why}")]
    NoPose {
        /// The robot.
        robot: String,
        /// The global frame.
        frame: String,
        /// What TF and odometry lack.
        why: String,
    },
    /// Writing failed.
    #[error("{path}: cannot write: {why}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        why: String,
    },
}

fn list(topics: &[TopicInfo]) -> String {
    if topics.is_empty() {
        return "no messages".into();
    }
    topics
        .iter()
        .map(|t| format!("{} ({}, {} messages)", t.name, t.type_name, t.count))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Follows a bag from its start: every message applied to `recording`, then `each` called with the
/// event; `each` returns false to stop, and so does a message later than `until` seconds from the
/// start (not applied). A bag with no map message is an error naming the topics it has.
pub fn follow(
    bag: &Bag,
    recording: &mut Recording,
    until: Option<f64>,
    mut each: impl FnMut(&Recording, Event) -> Result<bool, BagError>,
) -> Result<Vec<TopicInfo>, BagError> {
    let mut stopped = false;
    let topics = bag.read(|msg| {
        if stopped {
            return Ok(());
        }
        if let (Some(until), Some(start)) = (until, recording.start_ns) {
            if (msg.time_ns.saturating_sub(start)) as f64 / 1e9 > until {
                stopped = true;
                return Ok(());
            }
        }
        let event = recording.apply(&msg)?;
        if !each(recording, event)? {
            stopped = true;
        }
        Ok(())
    })?;
    if recording.maps == 0 {
        return Err(BagError::NoMap {
            path: bag.path.clone(),
            topic: recording.reading.map_topic.clone(),
            topics,
        });
    }
    Ok(topics)
}

impl BagError {
    fn io(path: &Path, source: std::io::Error) -> BagError {
        BagError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
