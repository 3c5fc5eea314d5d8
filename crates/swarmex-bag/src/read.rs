//! Reading a rosbag2 recording, message by message without loading it whole: MCAP (the `mcap` crate's
//! streaming reader) or SQLite `.db3` (rusqlite, by time). A bag is a file, or rosbag2's folder (its
//! `metadata.yaml` beside one or more storage files, read in name order).

use crate::BagError;
use mcap::records::Record;
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use std::collections::{BTreeMap, HashMap};
use std::io::Read;
use std::path::{Path, PathBuf};

/// How a bag's file stores messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Storage {
    /// MCAP.
    Mcap,
    /// SQLite (rosbag2's `sqlite3` storage).
    Sqlite,
}

impl Storage {
    /// The storage of a file, by its first bytes.
    fn sniff(path: &Path) -> Result<Storage, BagError> {
        let mut head = [0u8; 16];
        let n = std::fs::File::open(path)
            .and_then(|mut f| f.read(&mut head))
            .map_err(|e| BagError::io(path, e))?;
        if head[..n].starts_with(b"\x89MCAP0\r\n") {
            Ok(Storage::Mcap)
        } else if head[..n].starts_with(b"SQLite format 3\0") {
            Ok(Storage::Sqlite)
        } else {
            Err(BagError::NotABag {
                path: path.to_path_buf(),
                why: "it starts with neither MCAP's magic nor SQLite's header".into(),
            })
        }
    }
}

/// A topic as the bag lists it, and how many messages it holds.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TopicInfo {
    /// Its name.
    pub name: String,
    /// Its type, as `nav_msgs/msg/OccupancyGrid`.
    pub type_name: String,
    /// Its serialisation (`cdr`).
    pub encoding: String,
    /// Messages read.
    pub count: u64,
}

/// One message as stored.
#[derive(Clone, Copy, Debug)]
pub struct RawMessage<'a> {
    /// Its topic.
    pub topic: &'a str,
    /// Its type.
    pub type_name: &'a str,
    /// Its serialisation.
    pub encoding: &'a str,
    /// When it was recorded, nanoseconds.
    pub time_ns: u64,
    /// Its bytes.
    pub data: &'a [u8],
}

/// A recording on disk.
#[derive(Clone, Debug)]
pub struct Bag {
    /// What was named.
    pub path: PathBuf,
    /// Its storage files, in order, and their storage.
    pub files: Vec<(PathBuf, Storage)>,
}

impl Bag {
    /// Opens a bag: a `.mcap` or `.db3` file, or a rosbag2 folder.
    pub fn open(path: &Path) -> Result<Bag, BagError> {
        let meta = std::fs::metadata(path).map_err(|e| BagError::io(path, e))?;
        let mut files = Vec::new();
        if meta.is_dir() {
            let mut names: Vec<PathBuf> = std::fs::read_dir(path)
                .map_err(|e| BagError::io(path, e))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    matches!(
                        p.extension().and_then(|e| e.to_str()),
                        Some("mcap") | Some("db3")
                    )
                })
                .collect();
            names.sort();
            if names.is_empty() {
                return Err(BagError::NotABag {
                    path: path.to_path_buf(),
                    why: "the folder holds no .mcap or .db3 file".into(),
                });
            }
            for f in names {
                let storage = Storage::sniff(&f)?;
                files.push((f, storage));
            }
        } else {
            files.push((path.to_path_buf(), Storage::sniff(path)?));
        }
        Ok(Bag {
            path: path.to_path_buf(),
            files,
        })
    }

    /// Calls `each` with every message in recorded order (file by file); returns every topic seen with
    /// its count. `each` may stop the reading with an error.
    pub fn read(
        &self,
        mut each: impl FnMut(RawMessage) -> Result<(), BagError>,
    ) -> Result<Vec<TopicInfo>, BagError> {
        let mut topics: BTreeMap<String, TopicInfo> = BTreeMap::new();
        for (file, storage) in &self.files {
            match storage {
                Storage::Mcap => read_mcap(file, &mut topics, &mut each)?,
                Storage::Sqlite => read_sqlite(file, &mut topics, &mut each)?,
            }
        }
        Ok(topics.into_values().collect())
    }
}

fn count(topics: &mut BTreeMap<String, TopicInfo>, topic: &str, type_name: &str, encoding: &str) {
    topics
        .entry(topic.to_string())
        .or_insert_with(|| TopicInfo {
            name: topic.to_string(),
            type_name: type_name.to_string(),
            encoding: encoding.to_string(),
            count: 0,
        })
        .count += 1;
}

fn read_mcap(
    path: &Path,
    topics: &mut BTreeMap<String, TopicInfo>,
    each: &mut impl FnMut(RawMessage) -> Result<(), BagError>,
) -> Result<(), BagError> {
    let corrupt = |why: String| BagError::Corrupt {
        path: path.to_path_buf(),
        why,
    };
    let mut file = std::fs::File::open(path).map_err(|e| BagError::io(path, e))?;
    // A corrupt length must not make the reader allocate without bound: no record is longer than the
    // file, or than 64 times the file once decompressed (maps compress well), within 256 MiB to 4 GiB.
    let size = file.metadata().map_err(|e| BagError::io(path, e))?.len();
    let limit = size.saturating_mul(64).clamp(256 << 20, 4 << 30);
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default().with_record_length_limit(limit as usize),
    );
    let mut schemas: HashMap<u16, String> = HashMap::new();
    let mut channels: HashMap<u16, (String, String, String)> = HashMap::new();
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| corrupt(e.to_string()))? {
            LinearReadEvent::ReadRequest(need) => {
                let written = file
                    .read(reader.insert(need))
                    .map_err(|e| BagError::io(path, e))?;
                reader.notify_read(written);
            }
            LinearReadEvent::Record { opcode, data } => {
                match mcap::parse_record(opcode, data).map_err(|e| corrupt(e.to_string()))? {
                    Record::Schema { header, .. } => {
                        schemas.insert(header.id, header.name);
                    }
                    Record::Channel(c) => {
                        let type_name = schemas.get(&c.schema_id).cloned().unwrap_or_default();
                        channels.insert(c.id, (c.topic, type_name, c.message_encoding));
                    }
                    Record::Message { header, data } => {
                        let Some((topic, type_name, encoding)) = channels.get(&header.channel_id)
                        else {
                            return Err(corrupt(format!(
                                "a message on channel {} before that channel's record",
                                header.channel_id
                            )));
                        };
                        count(topics, topic, type_name, encoding);
                        each(RawMessage {
                            topic,
                            type_name,
                            encoding,
                            time_ns: header.log_time,
                            data: &data,
                        })?;
                    }
                    _ => {}
                }
            }
        }
    }
    Ok(())
}

fn read_sqlite(
    path: &Path,
    topics: &mut BTreeMap<String, TopicInfo>,
    each: &mut impl FnMut(RawMessage) -> Result<(), BagError>,
) -> Result<(), BagError> {
    let failed = |e: rusqlite::Error| BagError::Corrupt {
        path: path.to_path_buf(),
        why: e.to_string(),
    };
    let db =
        rusqlite::Connection::open_with_flags(path, rusqlite::OpenFlags::SQLITE_OPEN_READ_ONLY)
            .map_err(failed)?;
    let mut listed: HashMap<i64, (String, String, String)> = HashMap::new();
    {
        let mut q = db
            .prepare("SELECT id, name, type, serialization_format FROM topics")
            .map_err(failed)?;
        let rows = q
            .query_map([], |r| {
                Ok((r.get::<_, i64>(0)?, r.get(1)?, r.get(2)?, r.get(3)?))
            })
            .map_err(failed)?;
        for row in rows {
            let (id, name, type_name, encoding) = row.map_err(failed)?;
            listed.insert(id, (name, type_name, encoding));
        }
    }
    let mut q = db
        .prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id")
        .map_err(failed)?;
    let mut rows = q.query([]).map_err(failed)?;
    while let Some(row) = rows.next().map_err(failed)? {
        let topic_id: i64 = row.get(0).map_err(failed)?;
        let time: i64 = row.get(1).map_err(failed)?;
        let data = row
            .get_ref(2)
            .map_err(failed)?
            .as_blob()
            .map_err(|e| BagError::Corrupt {
                path: path.to_path_buf(),
                why: format!("a message's data is not bytes: {e}"),
            })?;
        let Some((topic, type_name, encoding)) = listed.get(&topic_id) else {
            return Err(BagError::Corrupt {
                path: path.to_path_buf(),
                why: format!("a message of topic id {topic_id}, which the topics table lacks"),
            });
        };
        count(topics, topic, type_name, encoding);
        each(RawMessage {
            topic,
            type_name,
            encoding,
            time_ns: time.max(0) as u64,
            data,
        })?;
    }
    Ok(())
}
