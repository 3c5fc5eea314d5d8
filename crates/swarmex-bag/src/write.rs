//! Writing an MCAP bag as rosbag2 does: schemas `ros2msg`, channels `cdr`, log times in nanoseconds.

use crate::{cdr, defs, BagError};
use serde::Serialize;
use std::collections::{BTreeMap, HashMap};
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use swarmex_ros::msgs::Typed;

/// An MCAP bag being written, into `<path>.part` until `finish` renames it: a bag cut short is never
/// left under its name.
pub struct BagWriter {
    path: PathBuf,
    part: PathBuf,
    out: mcap::Writer<BufWriter<std::fs::File>>,
    channels: HashMap<String, u16>,
    sequence: u32,
}

impl BagWriter {
    /// Creates (or replaces) the file.
    pub fn create(path: &Path) -> Result<BagWriter, BagError> {
        let mut part = path.as_os_str().to_owned();
        part.push(".part");
        let part = PathBuf::from(part);
        let file = std::fs::File::create(&part).map_err(|e| BagError::io(&part, e))?;
        let out = mcap::WriteOptions::new()
            .profile("ros2")
            .library("swarmex")
            .create(BufWriter::new(file))
            .map_err(|e| BagError::Write {
                path: path.to_path_buf(),
                why: e.to_string(),
            })?;
        Ok(BagWriter {
            path: path.to_path_buf(),
            part,
            out,
            channels: HashMap::new(),
            sequence: 0,
        })
    }

    fn failed(&self, e: mcap::McapError) -> BagError {
        BagError::Write {
            path: self.path.clone(),
            why: e.to_string(),
        }
    }

    /// Writes one message on `topic` at `time_ns`.
    pub fn write<T: Typed + Serialize>(
        &mut self,
        topic: &str,
        time_ns: u64,
        msg: &T,
    ) -> Result<(), BagError> {
        let type_name = format!("{}/msg/{}", T::PACKAGE, T::NAME);
        self.write_raw(topic, &type_name, time_ns, &cdr::encode(msg))
    }

    /// Writes a message already encoded (as CDR with its header).
    pub fn write_raw(
        &mut self,
        topic: &str,
        type_name: &str,
        time_ns: u64,
        data: &[u8],
    ) -> Result<(), BagError> {
        let channel = match self.channels.get(topic) {
            Some(&c) => c,
            None => {
                let text = defs::definition(type_name).unwrap_or_default();
                let schema = self
                    .out
                    .add_schema(type_name, "ros2msg", text.as_bytes())
                    .map_err(|e| self.failed(e))?;
                let c = self
                    .out
                    .add_channel(schema, topic, "cdr", &BTreeMap::new())
                    .map_err(|e| self.failed(e))?;
                self.channels.insert(topic.to_string(), c);
                c
            }
        };
        self.sequence += 1;
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: time_ns,
            publish_time: time_ns,
        };
        self.out
            .write_to_known_channel(&header, data)
            .map_err(|e| self.failed(e))
    }

    /// Ends the file (its summary and index).
    pub fn finish(mut self) -> Result<(), BagError> {
        self.out.finish().map_err(|e| self.failed(e))?;
        drop(self.out);
        std::fs::rename(&self.part, &self.path).map_err(|e| BagError::io(&self.path, e))
    }
}
