//! A results folder: `experiment.toml` (the identity of what it holds), `runs.csv` (one row per finished
//! run, appended whole and flushed as runs finish, sorted when a sweep ends), `coverage.csv` (each run's
//! coverage over time, kept the same way), and the summaries.

use crate::experiment::Experiment;
use crate::record::{coverage_from_fields, RunKey, RunRecord, Schema};
use crate::summary::{summarise, to_csv, to_markdown, SummaryRow};
use std::collections::{BTreeMap, HashMap};
use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The file in a results folder that names the experiment its runs belong to.
pub const IDENTITY_FILE: &str = "experiment.toml";
/// The file of runs.
pub const RUNS_FILE: &str = "runs.csv";
/// The file of each run's coverage over time.
pub const COVERAGE_FILE: &str = "coverage.csv";

/// Why a results folder cannot be used.
#[derive(Debug, Error)]
pub enum StoreError {
    /// Reading or writing failed.
    #[error("{path}: {error}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The failure (its text is part of this error's, so it is not a separate source).
        error: io::Error,
    },
    /// The folder holds results of another experiment.
    #[error(
        "{dir} holds results of a different experiment (its {IDENTITY_FILE} differs); \
         choose another --out folder, or remove that one"
    )]
    Different {
        /// The folder.
        dir: PathBuf,
    },
    /// A folder given to `merge` holds another experiment than the first one given.
    #[error(
        "{dir} holds results of a different experiment than {first} (their {IDENTITY_FILE} differ): \
         merge takes the folders of one experiment, such as its shards"
    )]
    NotMergeable {
        /// The folder.
        dir: PathBuf,
        /// The first folder given, whose experiment is merged.
        first: PathBuf,
    },
    /// A results folder without its identity file.
    #[error("{dir} is not a results folder: it has no {IDENTITY_FILE}")]
    NotResults {
        /// The folder.
        dir: PathBuf,
    },
    /// Another process holds the folder (it is running into it).
    #[error(
        "{dir} is in use: {holder} is running into it; wait for it to end, or choose another --out folder"
    )]
    Locked {
        /// The folder.
        dir: PathBuf,
        /// Who holds it: `process N` as its lock file says, or `another process`.
        holder: String,
    },
    /// A folder asked to hold another part of the run set than it does.
    #[error(
        "{dir} holds {held} of its experiment, not {asked}: give each shard its own --out folder"
    )]
    OtherShard {
        /// The folder.
        dir: PathBuf,
        /// What it holds (`shard K/N`, or the whole run set).
        held: String,
        /// What it was asked to hold.
        asked: String,
    },
    /// A shard marker that does not name a shard.
    #[error("{path}: {reason}")]
    BadShard {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The folders given to `merge` do not hold the whole run set.
    #[error(
        "the folders hold {held} of the experiment's {total} runs ({detail}); give the missing \
         shards' folders, or --partial to merge what there is"
    )]
    Incomplete {
        /// The runs the folders hold.
        held: usize,
        /// The runs of the experiment.
        total: usize,
        /// Which shards fall short, or the first run missing.
        detail: String,
    },
    /// Shards given to `merge` of run sets of different numbers of trials (their runs are not one
    /// set's).
    #[error(
        "the folders are shards of run sets of different trials ({said}): sweep every shard with the \
         same --trials"
    )]
    MixedTrials {
        /// Each shard folder and what it holds.
        said: String,
    },
    /// A malformed runs.csv.
    #[error("{path}, line {line}: {reason}")]
    BadRow {
        /// The file.
        path: PathBuf,
        /// The line, from 1.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// Two folders disagree about one run.
    #[error("{key:?} has different results in {first} and {second}")]
    Conflict {
        /// The run.
        key: Box<RunKey>,
        /// One folder.
        first: PathBuf,
        /// The other.
        second: PathBuf,
    },
}

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> StoreError + '_ {
    move |error| StoreError::Io {
        path: path.to_path_buf(),
        error,
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so that readers
/// and crashes see either the old file or the new one, never half of one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file path"))?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_data()))
        .and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Removes the temporary files of writes that a killed process left half done in a results folder
/// (`.NAME.tmpPID`, see [`write_atomic`]); the files they were to replace are whole.
fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let stale = name.starts_with('.')
            && name
                .rsplit_once(".tmp")
                .is_some_and(|(_, pid)| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()));
        if stale {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// The file whose advisory lock a process holds while it writes into a results folder; it names the
/// process. The operating system releases the lock when the process ends, however it ends.
pub const LOCK_FILE: &str = ".swarmex.lock";

/// A results folder held by this process until it is dropped.
#[derive(Debug)]
pub struct FolderLock {
    _file: File,
}

impl FolderLock {
    /// Takes the lock of the folder `dir` (which exists), or says who holds it.
    pub fn take(dir: &Path) -> Result<FolderLock, StoreError> {
        use fs4::fs_std::FileExt;
        let path = dir.join(LOCK_FILE);
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(io_err(&path))?;
        if !file.try_lock_exclusive().map_err(io_err(&path))? {
            let mut holder = String::new();
            let _ = io::Read::read_to_string(&mut file, &mut holder);
            let holder = match holder.trim().parse::<u32>() {
                Ok(pid) => format!("process {pid}"),
                Err(_) => "another process".to_string(),
            };
            return Err(StoreError::Locked {
                dir: dir.into(),
                holder,
            });
        }
        let named = file
            .set_len(0)
            .and_then(|()| io::Seek::seek(&mut file, io::SeekFrom::Start(0)))
            .and_then(|_| write!(file, "{}", std::process::id()))
            .and_then(|()| file.flush());
        named.map_err(io_err(&path))?;
        Ok(FolderLock { _file: file })
    }
}

/// An open results folder that new runs are appended to.
pub struct Store {
    dir: PathBuf,
    schema: Schema,
    _lock: FolderLock,
    runs: File,
    coverage: File,
}

impl Store {
    /// Opens (creating if needed) the results folder `dir` for `experiment`, and returns it with the runs
    /// it already holds, each with its coverage where `coverage.csv` has it. Refuses a folder that holds
    /// another experiment, without touching it. A last row cut short by a crash is dropped from the file.
    pub fn open(
        dir: &Path,
        experiment: &Experiment,
    ) -> Result<(Store, Vec<RunRecord>), StoreError> {
        let id_path = dir.join(IDENTITY_FILE);
        let runs_path = dir.join(RUNS_FILE);
        // A folder of another experiment is refused untouched; this one is locked before anything in it
        // is read for good or written (and its identity read again under the lock, in case another
        // process made the folder meanwhile).
        let identity_is = |id_path: &Path| match std::fs::read_to_string(id_path) {
            Ok(existing) if experiment.same_as(&existing) => Ok(true),
            Ok(_) => Err(StoreError::Different { dir: dir.into() }),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(false),
            Err(e) => Err(io_err(id_path)(e)),
        };
        if !identity_is(&id_path)? && runs_path.exists() {
            return Err(StoreError::NotResults { dir: dir.into() });
        }
        std::fs::create_dir_all(dir).map_err(io_err(dir))?;
        let lock = FolderLock::take(dir)?;
        if !identity_is(&id_path)? {
            if runs_path.exists() {
                return Err(StoreError::NotResults { dir: dir.into() });
            }
            let identity = experiment.identity_file();
            write_atomic(&id_path, identity.as_bytes()).map_err(io_err(&id_path))?;
        }
        remove_stale_temporaries(dir);
        let schema = Schema::of(experiment);
        let mut records = if runs_path.exists() {
            read_runs(&runs_path, &schema, true)?
        } else {
            let text = csv_line(&schema.header());
            write_atomic(&runs_path, text.as_bytes()).map_err(io_err(&runs_path))?;
            Vec::new()
        };
        let coverage_path = dir.join(COVERAGE_FILE);
        if coverage_path.exists() {
            attach_coverage(&mut records, read_coverage(&coverage_path, &schema, true)?);
        } else {
            let text = csv_line(&schema.coverage_header());
            write_atomic(&coverage_path, text.as_bytes()).map_err(io_err(&coverage_path))?;
        }
        let append = |path: &Path| {
            OpenOptions::new()
                .append(true)
                .open(path)
                .map_err(io_err(path))
        };
        Ok((
            Store {
                dir: dir.into(),
                schema,
                _lock: lock,
                runs: append(&runs_path)?,
                coverage: append(&coverage_path)?,
            },
            records,
        ))
    }

    /// Closes the folder's files and returns its lock, for what is still to be written into it.
    pub fn into_lock(self) -> FolderLock {
        self._lock
    }

    /// Returns the folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Returns the columns of its rows.
    pub fn schema(&self) -> &Schema {
        &self.schema
    }

    /// Appends one finished run: its coverage line, then its runs line, each whole in one write,
    /// flushed. (A run counts as done once its runs line is there; a coverage line without one is
    /// ignored, and replaced when the run is run again.)
    pub fn append(&mut self, record: &RunRecord) -> Result<(), StoreError> {
        for (file, name, line) in [
            (&mut self.coverage, COVERAGE_FILE, record.coverage_fields()),
            (&mut self.runs, RUNS_FILE, record.fields()),
        ] {
            let path = self.dir.join(name);
            let text = csv_line(&line);
            if name == RUNS_FILE && crate::crash::armed("runs-row-torn") {
                let _ = file.write_all(&text.as_bytes()[..text.len() / 2]);
                let _ = file.flush();
                crate::crash::halt("runs-row-torn");
            }
            // A failed write (a full disk) is undone, so that the file keeps whole rows only.
            let before = file.metadata().map_err(io_err(&path))?.len();
            if let Err(e) = file.write_all(text.as_bytes()).and_then(|()| file.flush()) {
                let _ = file.set_len(before);
                return Err(io_err(&path)(e));
            }
        }
        Ok(())
    }
}

/// Gives each record the coverage recorded for its run, if any.
fn attach_coverage(records: &mut [RunRecord], mut coverage: HashMap<RunKey, Vec<u64>>) {
    for r in records {
        if let Some(steps) = coverage.remove(&r.key()) {
            r.percent_steps = steps;
        }
    }
}

/// Reads a `coverage.csv` with the columns of `schema` into each run's percent steps (a later row of a
/// run replaces an earlier one). With `repair`, a last line cut short is removed from the file; without,
/// it is an error.
pub fn read_coverage(
    path: &Path,
    schema: &Schema,
    repair: bool,
) -> Result<HashMap<RunKey, Vec<u64>>, StoreError> {
    let cut = if repair {
        CutRow::Repair
    } else {
        CutRow::Refuse
    };
    let rows = read_rows(path, &schema.coverage_header(), cut)?;
    let mut out = HashMap::new();
    for (line, fields) in rows {
        let fields: Vec<&str> = fields.iter().map(String::as_str).collect();
        let (key, steps) =
            coverage_from_fields(&fields, schema).map_err(|reason| StoreError::BadRow {
                path: path.into(),
                line,
                reason,
            })?;
        out.insert(key, steps);
    }
    Ok(out)
}

/// Rewrites `dir/runs.csv` with `records` sorted into the experiment's run order, atomically, so that the
/// same experiment gives the same file whatever order the runs finished in.
pub fn write_sorted(
    dir: &Path,
    experiment: &Experiment,
    records: &[RunRecord],
) -> Result<(), StoreError> {
    let sorted = sort(experiment, records);
    let schema = Schema::of(experiment);
    let mut coverage = csv_line(&schema.coverage_header());
    for r in sorted.iter().filter(|r| !r.percent_steps.is_empty()) {
        coverage.push_str(&csv_line(&r.coverage_fields()));
    }
    let path = dir.join(COVERAGE_FILE);
    write_atomic(&path, coverage.as_bytes()).map_err(io_err(&path))?;
    crate::crash::point("sorted-rewrite");
    let mut text = csv_line(&schema.header());
    for r in sorted {
        text.push_str(&csv_line(&r.fields()));
    }
    let path = dir.join(RUNS_FILE);
    write_atomic(&path, text.as_bytes()).map_err(io_err(&path))
}

/// Returns the records in the experiment's run order: map, strategy, swept values, team size, trial.
pub fn sort<'a>(experiment: &Experiment, records: &'a [RunRecord]) -> Vec<&'a RunRecord> {
    let position =
        |list: &[String], x: &str| list.iter().position(|m| m == x).unwrap_or(usize::MAX);
    let strategies: Vec<String> = (0..experiment.strategies.len())
        .map(|s| crate::record::strategy_name(experiment, s))
        .collect();
    let values: Vec<Vec<String>> = experiment
        .swept
        .iter()
        .enumerate()
        .map(|(k, s)| {
            (0..s.values.len())
                .map(|v| experiment.value_text(k, v))
                .collect()
        })
        .collect();
    let mut sorted: Vec<&RunRecord> = records.iter().collect();
    sorted.sort_by_key(|r| {
        (
            position(&experiment.maps, &r.environment),
            position(&strategies, &r.strategy),
            r.values
                .iter()
                .zip(&values)
                .map(|(v, list)| position(list, v))
                .collect::<Vec<_>>(),
            experiment.robots.iter().position(|&n| n == r.robots),
            r.trial,
        )
    });
    sorted
}

/// Reads a `runs.csv` with the columns of `schema`. With `repair`, a last line without its newline (a
/// row cut short by a crash) is removed from the file; without, it is an error.
pub fn read_runs(path: &Path, schema: &Schema, repair: bool) -> Result<Vec<RunRecord>, StoreError> {
    let cut = if repair {
        CutRow::Repair
    } else {
        CutRow::Refuse
    };
    records_of(path, schema, read_rows(path, &schema.header(), cut)?)
}

/// Reads a `runs.csv` as far as its last whole row, leaving the file as it is (another process may be
/// appending to it).
pub fn read_runs_so_far(path: &Path, schema: &Schema) -> Result<Vec<RunRecord>, StoreError> {
    records_of(
        path,
        schema,
        read_rows(path, &schema.header(), CutRow::Skip)?,
    )
}

/// What reading a CSV file does with a last line without its newline (a row cut short by a crash, or
/// being written).
#[derive(Clone, Copy, PartialEq, Eq)]
enum CutRow {
    /// An error.
    Refuse,
    /// Removed from the file.
    Repair,
    /// Read past, the file left alone.
    Skip,
}

/// The records of `runs.csv` rows read from `path`.
fn records_of(
    path: &Path,
    schema: &Schema,
    rows: Vec<(usize, Vec<String>)>,
) -> Result<Vec<RunRecord>, StoreError> {
    rows.into_iter()
        .map(|(line, fields)| {
            let fields: Vec<&str> = fields.iter().map(String::as_str).collect();
            RunRecord::from_fields(&fields, schema).map_err(|reason| StoreError::BadRow {
                path: path.into(),
                line,
                reason,
            })
        })
        .collect()
}

/// Reads the rows of a CSV file whose first line must be `expected`, each with its line number. With
/// `repair`, a last line without its newline is removed from the file; without, it is an error.
fn read_rows(
    path: &Path,
    expected: &[String],
    cut: CutRow,
) -> Result<Vec<(usize, Vec<String>)>, StoreError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    let complete_len = text.rfind('\n').map_or(0, |i| i + 1);
    if complete_len < text.len() {
        match cut {
            CutRow::Refuse => {
                return Err(StoreError::BadRow {
                    path: path.into(),
                    line: text.lines().count(),
                    reason: "the last row is cut short".into(),
                })
            }
            CutRow::Repair => {
                let file = OpenOptions::new()
                    .write(true)
                    .open(path)
                    .map_err(io_err(path))?;
                file.set_len(complete_len as u64).map_err(io_err(path))?;
            }
            CutRow::Skip => {}
        }
    }
    let text = &text[..complete_len];
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut rows = Vec::new();
    for (i, row) in reader.records().enumerate() {
        let line = i + 1;
        let bad = |reason: String| StoreError::BadRow {
            path: path.into(),
            line,
            reason,
        };
        let row = row.map_err(|e| bad(e.to_string()))?;
        let fields: Vec<String> = row.iter().map(str::to_string).collect();
        if i == 0 {
            if fields != expected {
                return Err(bad(format!(
                    "the header does not match this experiment: expected {}",
                    expected.join(",")
                )));
            }
            continue;
        }
        rows.push((line, fields));
    }
    Ok(rows)
}

/// Merges the runs of several folders of one experiment, with their coverage; a run recorded in two
/// folders must have the same results in both.
pub fn merge(dirs: &[PathBuf], experiment: &Experiment) -> Result<Vec<RunRecord>, StoreError> {
    let schema = Schema::of(experiment);
    let mut all: BTreeMap<RunKey, (RunRecord, PathBuf)> = BTreeMap::new();
    for dir in dirs {
        let identity = std::fs::read_to_string(dir.join(IDENTITY_FILE)).map_err(|e| {
            if e.kind() == io::ErrorKind::NotFound {
                StoreError::NotResults { dir: dir.clone() }
            } else {
                io_err(&dir.join(IDENTITY_FILE))(e)
            }
        })?;
        if !experiment.same_as(&identity) {
            return Err(StoreError::NotMergeable {
                dir: dir.clone(),
                first: dirs[0].clone(),
            });
        }
        let mut records = read_runs(&dir.join(RUNS_FILE), &schema, false)?;
        let coverage_path = dir.join(COVERAGE_FILE);
        if coverage_path.exists() {
            attach_coverage(&mut records, read_coverage(&coverage_path, &schema, false)?);
        }
        for r in records {
            let key = r.key();
            let outcome = |r: &RunRecord| RunRecord {
                percent_steps: Vec::new(),
                ..r.clone()
            };
            if let Some((earlier, from)) = all.get_mut(&key) {
                if outcome(earlier) != outcome(&r) {
                    return Err(StoreError::Conflict {
                        key: Box::new(key),
                        first: from.clone(),
                        second: dir.clone(),
                    });
                }
                // A folder without coverage (from an older swarmex) gives way to one with it.
                if earlier.percent_steps.is_empty() {
                    earlier.percent_steps = r.percent_steps;
                }
            } else {
                all.insert(key, (r, dir.clone()));
            }
        }
    }
    Ok(all.into_values().map(|(r, _)| r).collect())
}

/// One CSV line, quoted where needed, ending in LF.
fn csv_line(fields: &[String]) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.write_record(fields).expect("writing to memory");
    String::from_utf8(w.into_inner().expect("writing to memory")).expect("fields are text")
}

/// Finishes a results folder: writes its `summary.csv` and `summary.md` (each atomically) from the runs
/// recorded, as every front end that sweeps does (the command line adds its charts). Returns the
/// summary rows.
pub fn write_summaries(
    dir: &Path,
    experiment: &Experiment,
    records: &[RunRecord],
) -> Result<Vec<SummaryRow>, StoreError> {
    let rows = summarise(experiment, records);
    let path = dir.join("summary.csv");
    write_atomic(&path, to_csv(experiment, &rows).as_bytes()).map_err(io_err(&path))?;
    crate::crash::point("summary-rewrite");
    let md = format!(
        "# {}\n\n{}\n{}",
        experiment.name,
        experiment.description,
        to_markdown(experiment, &rows)
    );
    let path = dir.join("summary.md");
    write_atomic(&path, md.as_bytes()).map_err(io_err(&path))?;
    Ok(rows)
}
