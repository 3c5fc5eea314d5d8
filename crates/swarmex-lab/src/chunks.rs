//! A sweep through an executor of the caller's (Python's `concurrent.futures`, Dask): the caller opens
//! the results folder ([`ChunkedSweep`]), hands chunks of the runs it lacks to workers, each of which
//! runs its chunk ([`run_chunk`]) and sends the rows back as text, and the caller appends the rows as
//! they arrive, so that the folder resumes exactly as after `swarmex sweep`. Rows are checked on the
//! way in: a row of another experiment, or of a run the folder already holds, is refused or skipped,
//! never written twice.

use crate::load::map_key;
use crate::record::{coverage_from_fields, RunKey, RunRecord, Schema};
use crate::runner;
use crate::store::{self, FolderLock, Store, StoreError};
use crate::sweep::{load_maps_of, SweepError};
use crate::{Experiment, RunSpec};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use thiserror::Error;

/// The rows of one chunk, as a worker sends them: the identity of the experiment it ran (to refuse
/// rows of another), and each run's `runs.csv` and `coverage.csv` fields.
#[derive(Clone, Debug, PartialEq)]
pub struct ChunkRows {
    /// The experiment's identity ([`Experiment::identity`]) with its number of trials.
    pub identity: String,
    /// Each run's fields: its `runs.csv` row, its `coverage.csv` row.
    pub rows: Vec<(Vec<String>, Vec<String>)>,
}

/// Why rows that came back cannot be taken.
#[derive(Debug, Error)]
pub enum ChunkError {
    /// The rows are of another experiment (another identity, or runs not in this run set).
    #[error("a worker returned rows of another experiment ({0}); none of its rows were written")]
    OtherExperiment(String),
    /// A row does not read.
    #[error("a worker returned a malformed row ({0}); none of its rows were written")]
    BadRow(String),
    /// The folder cannot take the rows.
    #[error(transparent)]
    Store(#[from] StoreError),
}

/// Returns the identity a chunk's rows carry: the experiment's, and its trials.
fn identity_of(experiment: &Experiment) -> String {
    format!(
        "{}\ntrials = {}\n",
        experiment.identity(),
        experiment.trials
    )
}

/// Runs the runs `indices` (places in `experiment.runs()`) on one thread, maps relative to `base`, and
/// returns their rows in the order of `indices`.
pub fn run_chunk(
    experiment: &Experiment,
    base: &Path,
    indices: &[usize],
) -> Result<ChunkRows, SweepError> {
    let all = experiment.runs();
    let mut runs: Vec<RunSpec> = Vec::with_capacity(indices.len());
    for &i in indices {
        let spec = all.get(i).ok_or_else(|| {
            SweepError::Chunk(format!(
                "run {i} is not in the run set, which has {} runs",
                all.len()
            ))
        })?;
        runs.push(spec.clone());
    }
    let (maps, index) = load_maps_of(&runs, base)?;
    let schema = Schema::of(experiment);
    let records = Mutex::new(Vec::with_capacity(runs.len()));
    runner::execute(
        experiment,
        &schema,
        &maps,
        |spec| index[&map_key(&spec.config)],
        &runs,
        1,
        |record, _| {
            records.lock().expect("no panics").push(record);
            true
        },
    )?;
    let mut records = records.into_inner().expect("no panics");
    let place: HashMap<RunKey, usize> = runs
        .iter()
        .enumerate()
        .map(|(k, r)| (RunKey::of(experiment, r), k))
        .collect();
    records.sort_by_key(|r| place[&r.key()]);
    Ok(ChunkRows {
        identity: identity_of(experiment),
        rows: records
            .iter()
            .map(|r| (r.fields(), r.coverage_fields()))
            .collect(),
    })
}

/// A results folder being filled by rows from elsewhere: held (locked) from [`ChunkedSweep::open`] to
/// [`ChunkedSweep::finish`].
pub struct ChunkedSweep {
    experiment: Experiment,
    dir: PathBuf,
    store: Store,
    schema: Schema,
    /// The runs the folder lacked when opened: their places in the run set, by key.
    pending: HashMap<RunKey, usize>,
    records: Vec<RunRecord>,
    /// The keys the folder holds.
    held: HashSet<RunKey>,
    total: usize,
}

impl ChunkedSweep {
    /// Opens (creating) the results folder `dir` of `experiment`, as `swarmex sweep` does.
    pub fn open(experiment: &Experiment, dir: &Path) -> Result<ChunkedSweep, SweepError> {
        let (store, existing) = Store::open(dir, experiment)?;
        crate::shards::mark(dir, None, true)?;
        let held: HashSet<RunKey> = existing.iter().map(RunRecord::key).collect();
        let runs = experiment.runs();
        let pending = runs
            .iter()
            .enumerate()
            .map(|(i, r)| (RunKey::of(experiment, r), i))
            .filter(|(k, _)| !held.contains(k))
            .collect();
        Ok(ChunkedSweep {
            schema: store.schema().clone(),
            experiment: experiment.clone(),
            dir: dir.into(),
            store,
            pending,
            records: existing,
            held,
            total: runs.len(),
        })
    }

    /// The places in the run set of the runs the folder lacks, in run-set order.
    pub fn pending(&self) -> Vec<usize> {
        let mut places: Vec<usize> = self.pending.values().copied().collect();
        places.sort_unstable();
        places
    }

    /// How many runs the experiment has.
    pub fn total(&self) -> usize {
        self.total
    }

    /// Checks a chunk's rows and appends those of runs the folder lacks; returns how many it appended
    /// (rows of runs already held, say from a chunk run twice after a worker died, are skipped). Rows of
    /// another experiment or that do not read are refused whole: nothing of the chunk is written.
    pub fn accept(&mut self, chunk: &ChunkRows) -> Result<usize, ChunkError> {
        if chunk.identity != identity_of(&self.experiment) {
            return Err(ChunkError::OtherExperiment(
                "its identity differs from this folder's".into(),
            ));
        }
        let mut fresh = Vec::new();
        for (runs, coverage) in &chunk.rows {
            let fields: Vec<&str> = runs.iter().map(String::as_str).collect();
            let mut record = RunRecord::from_fields(&fields, &self.schema)
                .map_err(|e| ChunkError::BadRow(format!("runs.csv: {e}")))?;
            let fields: Vec<&str> = coverage.iter().map(String::as_str).collect();
            let (key, steps) = coverage_from_fields(&fields, &self.schema)
                .map_err(|e| ChunkError::BadRow(format!("coverage.csv: {e}")))?;
            if key != record.key() {
                return Err(ChunkError::BadRow(
                    "its coverage row is another run's".into(),
                ));
            }
            record.percent_steps = steps;
            let known =
                self.pending.contains_key(&record.key()) || self.held.contains(&record.key());
            if !known {
                return Err(ChunkError::OtherExperiment(format!(
                    "{}, {}, {} robots, trial {} is not one of its runs",
                    record.environment, record.strategy, record.robots, record.trial
                )));
            }
            fresh.push(record);
        }
        let mut appended = 0;
        for record in fresh {
            let key = record.key();
            if self.held.contains(&key) {
                continue;
            }
            self.store.append(&record)?;
            self.pending.remove(&key);
            self.held.insert(key);
            self.records.push(record);
            appended += 1;
        }
        Ok(appended)
    }

    /// Rewrites `runs.csv` sorted and writes the summaries, as the end of `swarmex sweep` does, once
    /// every run is in; returns the folder's rows and its lock. With runs still missing, says how many.
    pub fn finish(self) -> Result<(Vec<RunRecord>, FolderLock), SweepError> {
        if !self.pending.is_empty() {
            return Err(SweepError::Chunk(format!(
                "{} of the experiment's {} runs never came back",
                self.pending.len(),
                self.total
            )));
        }
        store::write_sorted(&self.dir, &self.experiment, &self.records)?;
        store::write_summaries(&self.dir, &self.experiment, &self.records)?;
        Ok((self.records, self.store.into_lock()))
    }
}
