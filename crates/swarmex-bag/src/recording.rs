//! A recording as it unfolds: the map (its last message with the updates since), the TF tree and each
//! robot's odometry, brought up to date message by message, and each robot's pose read from them.

use crate::read::RawMessage;
use crate::{cdr, BagError};
use std::collections::BTreeMap;
use swarmex_ros::frames::{FrameTree, Pose2};
use swarmex_ros::msgs::{OccupancyGrid, OccupancyGridUpdate, Odometry, TfMessage};
use swarmex_ros::occupancy::OccupancyMap;

/// The types a recording is read for.
pub const MAP_TYPE: &str = "nav_msgs/msg/OccupancyGrid";
/// Map updates.
pub const UPDATE_TYPE: &str = "map_msgs/msg/OccupancyGridUpdate";
/// TF.
pub const TF_TYPE: &str = "tf2_msgs/msg/TFMessage";
/// Odometry.
pub const ODOM_TYPE: &str = "nav_msgs/msg/Odometry";

/// What a message was to the recording.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Event {
    /// A whole map.
    Map,
    /// An update of the map.
    Update,
    /// Transforms.
    Tf,
    /// A robot's odometry.
    Odometry,
    /// Not read (another topic).
    Other,
}

/// How a recording is read.
#[derive(Clone, Debug)]
pub struct Reading {
    /// The map's topic (its updates on `<topic>_updates`).
    pub map_topic: String,
    /// The global frame.
    pub global_frame: String,
    /// Each robot's base frame under its namespace.
    pub base_frame: String,
    /// The largest map taken.
    pub max_cells: u64,
}

impl Default for Reading {
    fn default() -> Self {
        Reading {
            map_topic: "/map".into(),
            global_frame: "map".into(),
            base_frame: "base_link".into(),
            max_cells: 64_000_000,
        }
    }
}

/// The recording's state at the latest message applied.
#[derive(Debug)]
pub struct Recording {
    /// How it is read.
    pub reading: Reading,
    /// The map as of now.
    pub map: Option<OccupancyMap>,
    /// Transforms as of now.
    pub frames: FrameTree,
    /// Each namespace's last odometry: the robot's pose in the odometry's frame, and that frame.
    pub odometry: BTreeMap<String, (Pose2, String)>,
    /// The time of the latest message, nanoseconds.
    pub now_ns: u64,
    /// The time of the first message.
    pub start_ns: Option<u64>,
    /// Map messages and updates applied.
    pub maps: u64,
    /// The rectangle the latest update changed (x, y, width, height), or none after a whole map.
    pub changed: Option<(usize, usize, usize, usize)>,
    /// Messages that could not be used (transforms refused, updates outside the map), in words.
    pub notes: Vec<String>,
}

/// The namespace of a topic: `/robot1/tf` -> `robot1`.
fn namespace_of(topic: &str) -> Option<&str> {
    let t = topic.trim_start_matches('/');
    let (ns, _) = t.rsplit_once('/')?;
    Some(ns)
}

impl Recording {
    /// An empty recording read as `reading` says.
    pub fn new(reading: Reading) -> Recording {
        Recording {
            reading,
            map: None,
            frames: FrameTree::default(),
            odometry: BTreeMap::new(),
            now_ns: 0,
            start_ns: None,
            maps: 0,
            changed: None,
            notes: Vec::new(),
        }
    }

    /// Seconds since the first message.
    pub fn seconds(&self) -> f64 {
        (self.now_ns - self.start_ns.unwrap_or(self.now_ns)) as f64 / 1e9
    }

    /// Applies one message. A message of a needed topic that is not CDR, or not of the type the topic
    /// must have, or that does not decode, is an error.
    pub fn apply(&mut self, msg: &RawMessage) -> Result<Event, BagError> {
        self.start_ns.get_or_insert(msg.time_ns);
        self.now_ns = self.now_ns.max(msg.time_ns);
        let updates = format!("{}_updates", self.reading.map_topic);
        let kind = if msg.topic == self.reading.map_topic {
            Some((Event::Map, MAP_TYPE))
        } else if msg.topic == updates {
            Some((Event::Update, UPDATE_TYPE))
        } else if msg.type_name == TF_TYPE {
            Some((Event::Tf, TF_TYPE))
        } else if msg.type_name == ODOM_TYPE {
            Some((Event::Odometry, ODOM_TYPE))
        } else {
            None
        };
        let Some((event, expected)) = kind else {
            return Ok(Event::Other);
        };
        let bad = |why: String| BagError::Message {
            topic: msg.topic.to_string(),
            time_ns: msg.time_ns,
            why,
        };
        if msg.type_name != expected {
            return Err(bad(format!("type {}, expected {expected}", msg.type_name)));
        }
        if msg.encoding != "cdr" {
            return Err(bad(format!("encoding {:?}, expected cdr", msg.encoding)));
        }
        match event {
            Event::Map => {
                let grid: OccupancyGrid = cdr::decode(msg.data).map_err(bad)?;
                let map = OccupancyMap::from_message(&grid, self.reading.max_cells)
                    .map_err(|e| bad(e.to_string()))?;
                self.map = Some(map);
                self.maps += 1;
                self.changed = None;
            }
            Event::Update => {
                let update: OccupancyGridUpdate = cdr::decode(msg.data).map_err(bad)?;
                match self.map.as_mut() {
                    Some(map) => match map.apply(&update) {
                        Ok(()) => {
                            self.maps += 1;
                            self.changed = Some((
                                update.x as usize,
                                update.y as usize,
                                update.width as usize,
                                update.height as usize,
                            ));
                        }
                        Err(e) => self.notes.push(format!("{}: {e}", msg.topic)),
                    },
                    None => self
                        .notes
                        .push(format!("{}: an update before any map", msg.topic)),
                }
            }
            Event::Tf => {
                let tf: TfMessage = cdr::decode(msg.data).map_err(bad)?;
                let prefix = namespace_of(msg.topic);
                let global = self.reading.global_frame.clone();
                for t in &tf.transforms {
                    if let Err(e) = self.frames.insert(t, prefix, Some(&global)) {
                        self.notes.push(format!("{}: {e}", msg.topic));
                    }
                }
            }
            Event::Odometry => {
                let odom: Odometry = cdr::decode(msg.data).map_err(bad)?;
                let child = swarmex_ros::frames::frame_name(&odom.child_frame_id);
                let ns = child
                    .rsplit_once('/')
                    .map(|(ns, _)| ns.to_string())
                    .or_else(|| namespace_of(msg.topic).map(str::to_string))
                    .unwrap_or_default();
                let p = &odom.pose.pose;
                let pose = Pose2 {
                    x: p.position.x,
                    y: p.position.y,
                    yaw: p.orientation.yaw(),
                };
                let frame = swarmex_ros::frames::frame_name(&odom.header.frame_id);
                let frame = if frame.contains('/') || ns.is_empty() {
                    frame.to_string()
                } else {
                    format!("{ns}/{frame}")
                };
                self.odometry.insert(ns, (pose, frame));
            }
            Event::Other => {}
        }
        Ok(event)
    }

    /// The robots the recording names: the namespaces of `<ns>/<base_frame>` frames and of odometry.
    pub fn robots(&self) -> Vec<String> {
        let suffix = format!("/{}", self.reading.base_frame);
        let mut found: Vec<String> = self
            .frames
            .frames()
            .filter_map(|f| f.strip_suffix(&suffix).map(str::to_string))
            .chain(self.odometry.keys().filter(|k| !k.is_empty()).cloned())
            .collect();
        found.sort();
        found.dedup();
        found
    }

    /// Robot `ns`'s pose in the global frame: from TF, else from its odometry placed by TF.
    pub fn pose(&self, ns: &str) -> Result<Pose2, String> {
        let global = &self.reading.global_frame;
        let base = format!("{ns}/{}", self.reading.base_frame);
        match self.frames.pose_in(&base, global) {
            Ok(p) => Ok(p),
            Err(tf) => match self.odometry.get(ns) {
                Some((pose, frame)) if frame == global => Ok(*pose),
                Some((pose, frame)) => self
                    .frames
                    .pose_in(frame, global)
                    .map(|f| f.compose(pose))
                    .map_err(|e| format!("{tf}; its odometry is in {frame}: {e}")),
                None => Err(tf.to_string()),
            },
        }
    }
}
