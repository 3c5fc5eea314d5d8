//! One way to prepare a run and to plan one moment, for every front end (the command line, the server,
//! Python, the fuzzer): what the user named (a shipped map, a recipe, a map file) read into a map, the
//! configuration resolved on it, the simulation built, every failure one [`PrepareError`] naming the map;
//! and one moment planned as `swarmex plan` plans it.

use crate::load::{load_map, shipped_names, LoadError};
use crate::runner::RunMap;
use std::path::Path;
use swarmex_grid::{Grid, Knowledge, Terrain};
use swarmex_maps::Map;
use swarmex_sim::envs::NamedMap;
use swarmex_sim::strategy::{self, Strategy};
use swarmex_sim::{
    rng_for, Config, ConfigError, Plan, RunConfig, SimError, Simulation, Stream, TeamView,
};
use thiserror::Error;

/// Why a run cannot be prepared.
#[derive(Debug, Error)]
pub enum PrepareError {
    /// The map does not load.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The configuration does not hold on this map (a length in metres without a resolution, more
    /// robots than free cells, ...).
    #[error("map {map}: {error}")]
    Settings {
        /// The map's name.
        map: String,
        /// What does not hold.
        error: ConfigError,
    },
    /// The simulation cannot start (the robots cannot be placed).
    #[error("map {map}{resampled}: {error}")]
    Start {
        /// The map's name.
        map: String,
        /// The map's size after resampling, when it was (` (3 x 3 cells after downsample 16)`), else
        /// nothing.
        resampled: String,
        /// Why.
        error: SimError,
    },
}

/// Returns the name under which a configuration reads the file at `path` as a file, never as a
/// shipped map or a recipe (`maze` becomes `./maze`).
pub fn file_map_name(path: &str) -> String {
    match NamedMap::parse(path) {
        Ok(None) => path.to_string(),
        _ => format!("./{path}"),
    }
}

/// Why a name is not a shipped map or a recipe.
#[derive(Debug, Error)]
pub enum MapNameError {
    /// It names neither (a front end adds how it names map files).
    #[error(
        "expected a shipped map ({}) or a recipe such as maze?seed=3&corridor=2",
        shipped_names()
    )]
    NotNamed,
    /// It is a recipe that does not read.
    #[error("{0}")]
    Recipe(String),
}

/// Checks the name of a shipped map or a recipe and returns it as a configuration writes it.
pub fn shipped_or_generated(name: &str) -> Result<String, MapNameError> {
    match NamedMap::parse(name) {
        Ok(Some(map)) => Ok(map.name()),
        Ok(None) => Err(MapNameError::NotNamed),
        Err(e) => Err(MapNameError::Recipe(e.to_string())),
    }
}

/// A run ready to step, and the map it was prepared from.
pub struct PreparedRun {
    /// The simulation at step 0 (its world holds the ground truth).
    pub sim: Simulation,
    /// The map as read and resampled (its unknown cells kept; resolution and origin).
    pub map: Map,
    /// How many cells the map itself marked unknown (outside the world).
    pub unknown: usize,
    /// The downsampling factor applied.
    pub factor: usize,
}

/// Prepares the run `config` describes: loads its map (relative paths from `base`), resolves the
/// configuration on it and builds the simulation.
pub fn prepare(config: &Config, base: &Path) -> Result<PreparedRun, PrepareError> {
    let loaded = load_map(config, base)?;
    let (width, height, factor) = (loaded.truth.width(), loaded.truth.height(), loaded.factor);
    let sim = simulation(config, &loaded.run_map()).map_err(|e| match e {
        PrepareError::Start { map, error, .. } if factor > 1 => PrepareError::Start {
            map,
            resampled: format!(" ({width} x {height} cells after downsample {factor})"),
            error,
        },
        other => other,
    })?;
    Ok(PreparedRun {
        sim,
        map: loaded.map,
        unknown: loaded.unknown,
        factor: loaded.factor,
    })
}

/// Resolves `config` on a map the caller has and builds the simulation.
pub fn simulation(config: &Config, map: &RunMap) -> Result<Simulation, PrepareError> {
    let settings = settings(config, &map.truth, map.resolution)?;
    map.simulation(&settings)
        .map_err(|error| PrepareError::Start {
            map: config.map.clone(),
            resampled: String::new(),
            error,
        })
}

/// Resolves `config` on a ground truth (`resolution`: metres a cell, if known): the run's settings.
pub fn settings(
    config: &Config,
    truth: &Grid<Terrain>,
    resolution: Option<f64>,
) -> Result<RunConfig, PrepareError> {
    config
        .resolve(truth.len(), resolution)
        .map_err(|error| PrepareError::Settings {
            map: config.map.clone(),
            error,
        })
}

/// A strategy planning single moments as `swarmex plan` does: the whole team on one known map, robot 0
/// first, from the run's strategy stream. Reused, it keeps the strategy's memory and stream going, as a
/// run does from plan to plan.
pub struct MomentPlanner {
    strategy: Box<dyn Strategy>,
    rng: rand_chacha::ChaCha8Rng,
    settings: RunConfig,
}

impl MomentPlanner {
    /// A planner of the strategy `settings` name.
    pub fn new(settings: &RunConfig) -> MomentPlanner {
        MomentPlanner {
            strategy: strategy::from_config(settings),
            rng: rng_for(settings.seed, Stream::Strategy),
            settings: settings.clone(),
        }
    }

    /// Plans the robots at `positions` (cell indices of `known`) into `plans`, one a robot.
    pub fn plan_into(
        &mut self,
        known: &Grid<Knowledge>,
        positions: &[usize],
        plans: &mut Vec<Plan>,
    ) {
        let view = TeamView {
            known,
            positions,
            ids: &TeamView::identity(positions.len()),
            corners: self.settings.motion.corners(),
            robots_share_cells: self.settings.motion.robots_share_cells,
            window: swarmex_sim::window::Window::whole(known.width(), known.height()),
            closed: None,
            own_sensing: None,
        };
        plans.clear();
        plans.resize(positions.len(), Plan::default());
        self.strategy.plan(&view, &mut self.rng, plans);
    }
}

/// Plans one moment: each robot's plan, as `swarmex plan` prints it.
pub fn plan_once(settings: &RunConfig, known: &Grid<Knowledge>, positions: &[usize]) -> Vec<Plan> {
    let mut plans = Vec::new();
    MomentPlanner::new(settings).plan_into(known, positions, &mut plans);
    plans
}
