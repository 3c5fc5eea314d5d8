//! Running an experiment into its results folder, as every front end does (`swarmex sweep`,
//! `reproduce`, `compare`, and Python's `sweep`): its maps loaded once each, before the folder is
//! touched; the runs the folder lacks run in parallel, each row appended as it finishes (a killed sweep
//! resumes); then `runs.csv` rewritten sorted.

use crate::load::{load_map, map_key, LoadError};
use crate::record::{RunKey, RunRecord};
use crate::runner::{self, RunError, RunMap};
use crate::shards::{self, Marker, Shard};
use crate::store::{self, Store, StoreError};
use crate::{Experiment, RunSpec};
use std::collections::hash_map::Entry;
use std::collections::{HashMap, HashSet};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Instant;
use swarmex_sim::StageTimes;
use thiserror::Error;

/// Why a sweep stopped.
#[derive(Debug, Error)]
pub enum SweepError {
    /// A map of the experiment does not load.
    #[error(transparent)]
    Map(#[from] LoadError),
    /// The results folder cannot be used or written.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A run cannot start.
    #[error(transparent)]
    Run(#[from] RunError),
    /// A chunk of runs sent elsewhere cannot be run, or did not all come back.
    #[error("{0}")]
    Chunk(String),
    /// The caller asked it to stop: the runs finished so far are in the folder, which resumes.
    #[error("interrupted after {ran} runs; the folder keeps them and resumes")]
    Interrupted {
        /// The runs finished (and recorded) before it stopped.
        ran: usize,
    },
}

/// What a sweep ran and found.
#[derive(Debug)]
pub struct SweepOutcome {
    /// The folder's lock, held while the outcome lives, so that what is written from it (summaries,
    /// charts) is this process's alone.
    pub lock: crate::store::FolderLock,
    /// Every row of the results folder: those it held, then those just run.
    pub records: Vec<RunRecord>,
    /// How many runs the experiment (or its shard) has.
    pub total: usize,
    /// How many of them the folder already held.
    pub existing: usize,
    /// How many ran now.
    pub ran: usize,
    /// Wall time of the runs, in seconds.
    pub seconds: f64,
    /// Time in each pipeline stage, over the runs that ran.
    pub stages: StageTimes,
}

/// Loads each distinct map of `experiment` once (relative paths from `base`): the maps, and for each
/// run the map it takes.
pub fn load_maps(
    experiment: &Experiment,
    base: &Path,
) -> Result<(Vec<RunMap>, HashMap<String, usize>), LoadError> {
    load_maps_of(&experiment.runs(), base)
}

/// Loads each distinct map of `runs` once, as [`load_maps`] does for a whole run set.
pub fn load_maps_of(
    runs: &[RunSpec],
    base: &Path,
) -> Result<(Vec<RunMap>, HashMap<String, usize>), LoadError> {
    let mut index: HashMap<String, usize> = HashMap::new();
    let mut maps = Vec::new();
    for spec in runs {
        if let Entry::Vacant(slot) = index.entry(map_key(&spec.config)) {
            slot.insert(maps.len());
            maps.push(load_map(&spec.config, base)?.run_map());
        }
    }
    Ok((maps, index))
}

/// Which part of an experiment's run set a sweep runs, on how many threads, and when it stops.
#[derive(Clone, Copy, Debug)]
pub struct SweepPlan<'a> {
    /// One shard of the run set, or the whole.
    pub shard: Option<Shard>,
    /// Worker threads (at least 1).
    pub threads: usize,
    /// Once set, no run starts and the runs under way finish and are recorded; the sweep then returns
    /// [`SweepError::Interrupted`].
    pub stop: &'a AtomicBool,
}

/// Runs what `experiment` (or the plan's shard) still lacks in the results folder `dir`, map files
/// relative to `base`; `started(total, existing)` is told the run set before any run, `one_done()`
/// after each. Rewrites `runs.csv` sorted at the end.
pub fn run(
    experiment: &Experiment,
    base: &Path,
    dir: &Path,
    plan: SweepPlan<'_>,
    started: impl FnOnce(usize, usize),
    one_done: impl Fn() + Sync,
) -> Result<SweepOutcome, SweepError> {
    let SweepPlan {
        shard,
        threads,
        stop,
    } = plan;
    let (maps, index) = load_maps(experiment, base)?;
    let map_of = |spec: &RunSpec| index[&map_key(&spec.config)];
    let (store, existing) = Store::open(dir, experiment)?;
    let done: HashSet<_> = existing.iter().map(RunRecord::key).collect();
    let mut runs = experiment.runs();
    if let Some(s) = shard {
        runs = s.runs(runs);
    }
    // A shard's folder says so, and holds that shard alone.
    let keys: HashSet<_> = runs.iter().map(|r| RunKey::of(experiment, r)).collect();
    let fit = existing.iter().all(|r| keys.contains(&r.key()));
    let marker = shard.map(|shard| Marker {
        shard,
        trials: experiment.trials,
    });
    shards::mark(dir, marker, fit)?;
    let total = runs.len();
    runs.retain(|spec| !done.contains(&RunKey::of(experiment, spec)));
    started(total, total - runs.len());
    let schema = store.schema().clone();
    let store = Mutex::new(store);
    let fresh = Mutex::new(Vec::with_capacity(runs.len()));
    let failure: Mutex<Option<StoreError>> = Mutex::new(None);
    let stages = Mutex::new(StageTimes::default());
    let clock = Instant::now();
    let result = runner::execute(
        experiment,
        &schema,
        &maps,
        map_of,
        &runs,
        threads.max(1),
        |record, spent| {
            *stages.lock().expect("no panics") += spent;
            if let Err(e) = store
                .lock()
                .expect("no panics while holding the lock")
                .append(&record)
            {
                // The folder cannot take more (a full disk): no more runs start.
                failure.lock().expect("no panics").get_or_insert(e);
                return false;
            }
            fresh.lock().expect("no panics").push(record);
            one_done();
            !stop.load(Ordering::Relaxed)
        },
    );
    let seconds = clock.elapsed().as_secs_f64();
    result?;
    if let Some(e) = failure.into_inner().expect("no panics") {
        return Err(e.into());
    }
    let fresh = fresh.into_inner().expect("no panics");
    if stop.load(Ordering::Relaxed) && fresh.len() < runs.len() {
        return Err(SweepError::Interrupted { ran: fresh.len() });
    }
    let mut records = existing;
    records.extend(fresh);
    store::write_sorted(dir, experiment, &records)?;
    let lock = store.into_inner().expect("no panics").into_lock();
    Ok(SweepOutcome {
        lock,
        records,
        total,
        existing: total - runs.len(),
        ran: runs.len(),
        seconds,
        stages: stages.into_inner().expect("no panics"),
    })
}
