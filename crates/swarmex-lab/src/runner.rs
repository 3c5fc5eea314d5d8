//! Running a set of runs in parallel.

use crate::experiment::{Experiment, RunSpec};
use crate::record::{RunRecord, Schema};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use swarmex_grid::{Grid, Terrain};
use swarmex_sim::config::RunConfig;
use swarmex_sim::{SimError, Simulation, StageTimes};

/// A run that could not start.
#[derive(Debug, thiserror::Error)]
#[error("{map}, {robots} robots, trial {trial}: {source}")]
pub struct RunError {
    /// The map's name.
    pub map: String,
    /// Team size.
    pub robots: usize,
    /// Trial.
    pub trial: usize,
    /// Why.
    #[source]
    pub source: Box<SimError>,
}

/// A map ready to run on: its ground truth, and its resolution (metres per cell) where it has one.
#[derive(Clone, Debug)]
pub struct RunMap {
    /// The ground truth.
    pub truth: Grid<Terrain>,
    /// Metres per cell, for lengths given in metres.
    pub resolution: Option<f64>,
    /// The cells the map itself marks unknown (obstacles of the truth), where it marks any.
    pub unmapped: Option<Grid<bool>>,
}

impl RunMap {
    /// Builds the simulation of a run's settings on this map.
    pub fn simulation(&self, settings: &RunConfig) -> Result<Simulation, SimError> {
        match &self.unmapped {
            Some(unmapped) => Simulation::on_map(self.truth.clone(), unmapped.clone(), settings),
            None => Simulation::from_settings(self.truth.clone(), settings),
        }
    }
}

/// Runs `runs` (of `experiment`, rows with the columns of `schema`) on `threads` threads, run `r` on `maps[map_of(r)]`, and hands each
/// finished run's record, with the wall time of its pipeline stages, to `done`, in the order they finish
/// (runs start in a fixed shuffled order).
/// Each run is a pure function of its spec, so results do not depend on the thread count. Stops at the
/// first run that cannot start, and starts no more runs once `done` returns false (the runs under way
/// finish).
pub fn execute(
    experiment: &Experiment,
    schema: &Schema,
    maps: &[RunMap],
    map_of: impl Fn(&RunSpec) -> usize + Sync,
    runs: &[RunSpec],
    threads: usize,
    done: impl Fn(RunRecord, StageTimes) -> bool + Sync,
) -> Result<(), RunError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    // A fixed shuffle of the run set: every map and team size is met early, so that the time per run
    // seen so far foretells the rest (the run set itself is ordered by map and team size). Results do not
    // depend on the order.
    let mut order: Vec<&RunSpec> = runs.iter().collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(0x0053_5741_524d_4558));
    pool.install(|| {
        let stopped = std::sync::atomic::AtomicBool::new(false);
        order.par_iter().with_max_len(1).try_for_each(|&spec| {
            if stopped.load(std::sync::atomic::Ordering::Relaxed) {
                return Ok(());
            }
            let failed = |source: SimError| RunError {
                map: experiment.maps[spec.map].clone(),
                robots: spec.robots,
                trial: spec.trial,
                source: Box::new(source),
            };
            let map = &maps[map_of(spec)];
            let settings = spec
                .config
                .resolve(map.truth.len(), map.resolution)
                .map_err(|e| failed(e.into()))?;
            let mut sim = map.simulation(&settings).map_err(failed)?;
            let report = sim.run();
            if !done(
                RunRecord::new(experiment, schema, spec, &report),
                sim.stage_times(),
            ) {
                stopped.store(true, std::sync::atomic::Ordering::Relaxed);
            }
            Ok(())
        })
    })
}
