//! `swarmex._swarmex`: the Rust side of the Python package. Every rule of the model is the Rust
//! libraries'; this module only turns Python values into configurations, maps and arrays and back.
//! The Python side (`swarmex/__init__.py`) gives the documented API.

mod chunks;
mod vector;

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyModule;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use swarmex_dt::Dist;
use swarmex_grid::{Grid, Knowledge, Terrain, NEIGHBOURS};
use swarmex_lab::document::{MapSize, RunDocument};
use swarmex_lab::prepare::{self, MapNameError, PrepareError};
use swarmex_lab::runner::RunMap;
use swarmex_lab::trace::{Keep, RunTrace};
use swarmex_lab::{load_map, LoadError};
use swarmex_maps::{MapCell, MapError};
use swarmex_sim::strategy::{Plan, Strategy, TeamView};
use swarmex_sim::{Config, RunConfig, Simulation, World};

/// The cell codes of every array: unknown, free, obstacle.
const UNKNOWN: u8 = 0;
const FREE: u8 = 1;
const OBSTACLE: u8 = 2;

/// Raises the Python exception `kind` of `swarmex.errors` with `message`.
fn error(py: Python<'_>, kind: &str, message: impl ToString) -> PyErr {
    match py
        .import("swarmex.errors")
        .and_then(|m| m.getattr(kind))
        .and_then(|cls| cls.call1((message.to_string(),)))
    {
        Ok(instance) => PyErr::from_value(instance),
        Err(e) => e,
    }
}

fn value_error(message: impl ToString) -> PyErr {
    Python::attach(|py| error(py, "SwarmexValueError", message))
}

fn load_error(e: LoadError) -> PyErr {
    let not_found = matches!(&e, LoadError::File(MapError::Io { source, .. })
        if source.kind() == std::io::ErrorKind::NotFound);
    Python::attach(|py| {
        if not_found {
            error(py, "SwarmexFileNotFoundError", &e)
        } else {
            error(py, "SwarmexValueError", &e)
        }
    })
}

/// A configuration from `KEY=VALUE` pairs, each read as `--set` reads it.
fn config_of(pairs: &[(String, String)]) -> PyResult<Config> {
    let mut config = Config::default();
    for (key, value) in pairs {
        config.set(key, value).map_err(value_error)?;
    }
    Ok(config)
}

/// The map name a configuration holds for `env` (a shipped map or a recipe) or a map file `path`,
/// as the command line's `--env` and `--map` set it.
fn map_name(env: Option<&str>, path: Option<&str>) -> PyResult<Option<String>> {
    match (env, path) {
        (Some(_), Some(_)) => Err(value_error("give env or map, not both")),
        (Some(env), None) => match prepare::shipped_or_generated(env) {
            Ok(name) => Ok(Some(name)),
            Err(e @ MapNameError::NotNamed) => Err(value_error(format!(
                "env {env:?}: {e}; for a map file use map="
            ))),
            Err(e) => Err(value_error(format!("env {env:?}: {e}"))),
        },
        (None, Some(path)) => Ok(Some(prepare::file_map_name(path))),
        (None, None) => Ok(None),
    }
}

fn prepare_error(e: PrepareError) -> PyErr {
    match e {
        PrepareError::Load(e) => load_error(e),
        other => value_error(other),
    }
}

/// The run's settings and map: the map named in the configuration, or `cells` given.
fn prepare(
    mut config: Config,
    name: Option<String>,
    cells: Option<RunMap>,
) -> PyResult<(RunConfig, RunMap)> {
    if let Some(name) = name {
        config.map = name;
    }
    settings_and_map(&config, cells).map_err(|e| match e {
        Loading::Map(e) => load_error(e),
        Loading::Settings(e) => prepare_error(e),
    })
}

/// Why a run's map or settings cannot be had.
enum Loading {
    Map(LoadError),
    Settings(PrepareError),
}

impl std::fmt::Display for Loading {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Loading::Map(e) => e.fmt(f),
            Loading::Settings(e) => e.fmt(f),
        }
    }
}

/// The map `config` names (or `cells` given) and the settings resolved on it.
fn settings_and_map(
    config: &Config,
    cells: Option<RunMap>,
) -> Result<(RunConfig, RunMap), Loading> {
    let map = match cells {
        Some(given) => given,
        None => load_map(config, Path::new(""))
            .map_err(Loading::Map)?
            .run_map(),
    };
    let settings =
        prepare::settings(config, &map.truth, map.resolution).map_err(Loading::Settings)?;
    Ok((settings, map))
}

/// A map from an array of cell codes (free 1; obstacle 2; unknown 0 counts as obstacle, outside the
/// world, as map files' unknown cells do).
fn map_of(array: &PyReadonlyArray2<'_, u8>) -> PyResult<RunMap> {
    let truth = truth_of(array)?;
    let unknown: Vec<bool> = array.as_array().iter().map(|&v| v == UNKNOWN).collect();
    let unmapped = unknown
        .contains(&true)
        .then(|| Grid::from_vec(truth.width(), truth.height(), unknown).expect("w x h cells"));
    Ok(RunMap {
        truth,
        resolution: None,
        unmapped,
    })
}

/// A grid of terrain from an array of cell codes (free 1; obstacle 2; unknown 0 counts as obstacle,
/// outside the world, as map files' unknown cells do).
fn truth_of(array: &PyReadonlyArray2<'_, u8>) -> PyResult<Grid<Terrain>> {
    let view = array.as_array();
    let (h, w) = view.dim();
    if w == 0 || h == 0 {
        return Err(value_error("the map array is empty: expected H x W cells"));
    }
    let mut cells = Vec::with_capacity(w * h);
    for (i, &v) in view.iter().enumerate() {
        cells.push(match v {
            FREE => Terrain::Free,
            OBSTACLE | UNKNOWN => Terrain::Obstacle,
            other => {
                return Err(value_error(format!(
                    "map array cell ({}, {}) is {other}: expected 0 (unknown), 1 (free) or 2 (obstacle)",
                    i % w,
                    i / w
                )))
            }
        });
    }
    Ok(Grid::from_vec(w, h, cells).expect("w x h cells"))
}

/// Runs to the end and returns the document `swarmex run --json` prints, as JSON text.
#[pyfunction]
#[pyo3(signature = (pairs, env=None, map=None, cells=None))]
fn run_json(
    py: Python<'_>,
    pairs: Vec<(String, String)>,
    env: Option<&str>,
    map: Option<&str>,
    cells: Option<PyReadonlyArray2<'_, u8>>,
) -> PyResult<String> {
    let config = config_of(&pairs)?;
    let given = cells.map(|c| map_of(&c)).transpose()?;
    let (settings, map) = prepare(config, map_name(env, map)?, given)?;
    let (width, height) = (map.truth.width(), map.truth.height());
    let mut sim = map.simulation(&settings).map_err(value_error)?;
    let mut trace = RunTrace::new(Keep::default());
    trace.note(sim.world());
    while sim.end().is_none() {
        sim.step();
        trace.note(sim.world());
        // Ctrl-C stops a long run within a few steps.
        if sim.world().steps.is_multiple_of(64) {
            py.check_signals()?;
        }
    }
    let report = sim.report();
    let doc = RunDocument {
        report: &report,
        map: MapSize { width, height },
        coverage: trace.coverage(),
    };
    serde_json::to_string(&doc).map_err(value_error)
}

/// A map's cells (H x W codes), resolution and origin.
type MapParts<'py> = (Bound<'py, PyArray2<u8>>, Option<f64>, Option<[f64; 3]>);

/// Reads a map file (any format swarmex reads) resampled as the option `pairs` say: its cells as an H x W
/// array of codes (0 unknown, 1 free, 2 obstacle), its resolution and its origin.
#[pyfunction]
fn load_map_cells<'py>(
    py: Python<'py>,
    path: &str,
    pairs: Vec<(String, String)>,
) -> PyResult<MapParts<'py>> {
    let mut config = config_of(&pairs)?;
    config.map = map_name(None, Some(path))?.expect("a path");
    if !Path::new(path).exists() {
        return Err(error(
            py,
            "SwarmexFileNotFoundError",
            format!("cannot read map file {path}: No such file or directory (os error 2)"),
        ));
    }
    let loaded = load_map(&config, Path::new("")).map_err(load_error)?;
    let cells = &loaded.map.cells;
    let codes: Vec<u8> = cells
        .cells()
        .iter()
        .map(|c| match c {
            MapCell::Free => FREE,
            MapCell::Obstacle => OBSTACLE,
            MapCell::Unknown => UNKNOWN,
        })
        .collect();
    let array = PyArray1::from_vec(py, codes).reshape([cells.height(), cells.width()])?;
    Ok((array, loaded.map.resolution, loaded.map.origin))
}

/// An experiment from its TOML text, or from JSON text (a dict from Python) turned into TOML.
fn experiment_of(text: &str, json: bool, named: &str) -> PyResult<swarmex_lab::Experiment> {
    let toml_text = if json {
        let value: serde_json::Value = serde_json::from_str(text).map_err(value_error)?;
        let table: toml::Value = serde_json::from_value(value)
            .map_err(|e| value_error(format!("experiment {named}: {e}")))?;
        toml::to_string(&table).map_err(|e| value_error(format!("experiment {named}: {e}")))?
    } else {
        text.to_string()
    };
    swarmex_lab::Experiment::from_toml(&toml_text)
        .map_err(|e| value_error(format!("experiment file {named}: {e}")))
}

/// Runs an experiment (TOML text, or JSON text with `json`) into the results folder `out`, map files
/// relative to `base`, resuming what the folder holds; writes `runs.csv` and `summary.csv` and returns
/// the folder.
#[pyfunction]
#[pyo3(signature = (text, json, named, base, out=None, threads=None))]
fn sweep_rows(
    py: Python<'_>,
    text: &str,
    json: bool,
    named: &str,
    base: &str,
    out: Option<&str>,
    threads: Option<usize>,
) -> PyResult<String> {
    let experiment = experiment_of(text, json, named)?;
    let dir = match out {
        Some(out) => std::path::PathBuf::from(out),
        None => Path::new("results").join(&experiment.name),
    };
    let threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    // The sweep runs on a thread of its own while this one looks for signals (Ctrl-C) every 50 ms: a
    // signal stops it (the runs under way finish and are kept, so the folder resumes) and is raised.
    let stop = AtomicBool::new(false);
    let mut raised: Option<PyErr> = None;
    let outcome = py.detach(|| {
        std::thread::scope(|scope| {
            let worker = scope.spawn(|| {
                let plan = swarmex_lab::sweep::SweepPlan {
                    shard: None,
                    threads,
                    stop: &stop,
                };
                swarmex_lab::sweep::run(&experiment, Path::new(base), &dir, plan, |_, _| {}, || {})
            });
            while !worker.is_finished() {
                std::thread::sleep(std::time::Duration::from_millis(50));
                if raised.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        stop.store(true, Ordering::Relaxed);
                        raised = Some(e);
                    }
                }
            }
            worker.join().expect("the sweep does not panic")
        })
    });
    if let Some(e) = raised {
        return Err(e);
    }
    let done = outcome.map_err(|e| match e {
        swarmex_lab::sweep::SweepError::Map(e) => load_error(e),
        other => value_error(other),
    })?;
    swarmex_lab::store::write_summaries(&dir, &experiment, &done.records).map_err(value_error)?;
    Ok(dir.display().to_string())
}

/// Each robot's wanted move, set from Python, for a simulation stepped by actions (the learning
/// environments): a strategy that plans exactly those moves, which then go through SPEC 6's rules.
struct Actions {
    wanted: Arc<Mutex<Vec<Option<usize>>>>,
}

impl Strategy for Actions {
    fn plan(&mut self, _view: &TeamView<'_>, _rng: &mut dyn rand::RngCore, plans: &mut [Plan]) {
        let wanted = self.wanted.lock().expect("not poisoned");
        for (plan, want) in plans.iter_mut().zip(wanted.iter()) {
            match want {
                Some(cell) => {
                    plan.target = Some(*cell);
                    plan.path.clear();
                    plan.path.push(*cell);
                    plan.fallback = false;
                }
                None => plan.stay(false),
            }
        }
    }
}

/// Sets each robot's wanted cell from its move (0 stays, 1 to 8 the neighbours in swarmex's order;
/// already checked to be at most 8), for the [`Actions`] strategy to plan.
fn want_moves(world: &World, moves: &[u8], wanted: &Mutex<Vec<Option<usize>>>) {
    let mut w = wanted.lock().expect("not poisoned");
    for (i, &m) in moves.iter().enumerate() {
        w[i] = match m {
            1..=8 => {
                let (dx, dy) = NEIGHBOURS[m as usize - 1];
                world.truth.offset(world.positions[i], dx, dy)
            }
            _ => None,
        };
    }
}

/// The code of a cell of a map: 0 unknown, 1 free, 2 obstacle.
fn knowledge_code(k: Knowledge) -> u8 {
    match k {
        Knowledge::Unknown => UNKNOWN,
        Knowledge::Free => FREE,
        Knowledge::Obstacle => OBSTACLE,
    }
}

/// A running exploration, stepped by its strategy or by actions.
#[pyclass(module = "swarmex._swarmex", unsendable)]
struct Sim {
    sim: Simulation,
    actions: Option<Arc<Mutex<Vec<Option<usize>>>>>,
}

fn grid_array<'py, T: Copy>(
    py: Python<'py>,
    grid: &Grid<T>,
    code: impl Fn(T) -> u8,
) -> PyResult<Bound<'py, PyArray2<u8>>> {
    let codes: Vec<u8> = grid.cells().iter().map(|&c| code(c)).collect();
    PyArray1::from_vec(py, codes).reshape([grid.height(), grid.width()])
}

fn dist_array<'py>(py: Python<'py>, grid: &Grid<Dist>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let values: Vec<f64> = grid
        .cells()
        .iter()
        .map(|d| d.to_cells().unwrap_or(f64::INFINITY))
        .collect();
    PyArray1::from_vec(py, values).reshape([grid.height(), grid.width()])
}

#[pymethods]
impl Sim {
    /// Starts a simulation: the map named by `env` / `map` (or the configuration's), or the cells of
    /// `cells`; with `actions`, stepped by `step_actions` instead of its strategy.
    #[new]
    #[pyo3(signature = (pairs, env=None, map=None, cells=None, actions=false))]
    fn new(
        pairs: Vec<(String, String)>,
        env: Option<&str>,
        map: Option<&str>,
        cells: Option<PyReadonlyArray2<'_, u8>>,
        actions: bool,
    ) -> PyResult<Self> {
        let config = config_of(&pairs)?;
        let given = cells.map(|c| map_of(&c)).transpose()?;
        let (mut settings, map) = prepare(config, map_name(env, map)?, given)?;
        if actions {
            settings.schedule.replan_every = 1;
            let wanted = Arc::new(Mutex::new(vec![None; settings.robots]));
            let strategy = Box::new(Actions {
                wanted: Arc::clone(&wanted),
            });
            let sim =
                Simulation::with_strategy_on_map(map.truth, map.unmapped, &settings, strategy)
                    .map_err(value_error)?;
            Ok(Sim {
                sim,
                actions: Some(wanted),
            })
        } else {
            let sim = map.simulation(&settings).map_err(value_error)?;
            Ok(Sim { sim, actions: None })
        }
    }

    /// One step; returns true when the run has ended.
    fn step(&mut self) -> bool {
        if self.sim.end().is_none() {
            self.sim.step();
        }
        self.sim.end().is_some()
    }

    /// One step with each robot's move: 0 to stay, 1 to 8 the neighbours in swarmex's order (N, W, E,
    /// S, NW, NE, SW, SE as (dx, dy)); returns true when the run has ended.
    fn step_actions(&mut self, moves: Vec<u8>) -> PyResult<bool> {
        let Some(wanted) = &self.actions else {
            return Err(value_error(
                "this simulation plans by its strategy: start it with actions to step it by moves",
            ));
        };
        let world = self.sim.world();
        if moves.len() != world.positions.len() {
            return Err(value_error(format!(
                "{} moves for {} robots: expected one a robot",
                moves.len(),
                world.positions.len()
            )));
        }
        if let Some((i, other)) = moves.iter().enumerate().find(|(_, &m)| m > 8) {
            return Err(value_error(format!(
                "move {other} for robot {i}: expected 0 (stay) to 8"
            )));
        }
        want_moves(self.sim.world(), &moves, wanted);
        Ok(self.step())
    }

    /// Steps to the end without returning to Python between steps (the benchmark's baseline); returns
    /// the steps taken.
    fn run_native(&mut self, py: Python<'_>) -> PyResult<u64> {
        while self.sim.end().is_none() {
            self.sim.step();
            if self.sim.world().steps.is_multiple_of(1024) {
                py.check_signals()?;
            }
        }
        Ok(self.sim.world().steps)
    }

    /// Whether the run has ended.
    #[getter]
    fn done(&self) -> bool {
        self.sim.end().is_some()
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.sim.world().steps
    }

    /// Known cells of the shared map (free or obstacle).
    #[getter]
    fn known_cells(&self) -> usize {
        self.sim.world().known_cells()
    }

    /// The known share of R and B.
    #[getter]
    fn known_fraction(&self) -> f64 {
        self.sim.world().goal.known_fraction()
    }

    /// The shared map, H x W codes (0 unknown, 1 free, 2 obstacle): a new array each call.
    fn knowledge<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u8>>> {
        grid_array(py, &self.sim.world().known, knowledge_code)
    }

    /// The ground truth, H x W codes (1 free, 2 obstacle): a new array each call.
    fn truth<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<u8>>> {
        grid_array(py, &self.sim.world().truth, |t| match t {
            Terrain::Free => FREE,
            Terrain::Obstacle => OBSTACLE,
        })
    }

    /// Each robot's cell as (x, y).
    fn positions(&self) -> Vec<(usize, usize)> {
        let w = self.sim.world();
        w.positions.iter().map(|&c| w.truth.xy(c)).collect()
    }

    /// Each robot's target as (x, y), or None.
    fn targets(&self) -> Vec<Option<(usize, usize)>> {
        let (w, courses) = (self.sim.world(), self.sim.courses());
        (0..courses.len())
            .map(|r| courses.target(r).map(|c| w.truth.xy(c)))
            .collect()
    }

    /// Each robot's path still ahead of it, from its next step to its target, as (x, y) cells.
    fn paths(&self) -> Vec<Vec<(usize, usize)>> {
        let (w, courses) = (self.sim.world(), self.sim.courses());
        (0..courses.len())
            .map(|r| {
                courses
                    .remaining(r)
                    .iter()
                    .map(|&c| w.truth.xy(c))
                    .collect()
            })
            .collect()
    }

    /// Each robot's energy so far.
    fn energy(&self) -> Vec<f64> {
        self.sim.energies()
    }

    /// The report so far, as JSON text (`run --json`'s fields without the map and coverage).
    fn report_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.sim.report()).map_err(value_error)
    }

    /// Robot `i`'s Self-Map, Others-Map and candidate cells, as the paper's figures draw them (cells;
    /// unreachable as inf).
    #[allow(clippy::type_complexity)]
    fn explain<'py>(
        &self,
        py: Python<'py>,
        i: usize,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
        Vec<(usize, usize)>,
    )> {
        let w = self.sim.world();
        let e = self.sim.explain(i).ok_or_else(|| {
            value_error(format!(
                "robot {i}: the team has robots 0 to {}",
                w.positions.len() - 1
            ))
        })?;
        let candidates = e.candidates.iter().map(|&c| w.truth.xy(c)).collect();
        Ok((
            dist_array(py, &e.self_map)?,
            dist_array(py, &e.others_map)?,
            candidates,
        ))
    }
}

/// The native half of the `swarmex` package.
#[pymodule]
fn _swarmex(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(run_json, m)?)?;
    m.add_function(wrap_pyfunction!(load_map_cells, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_rows, m)?)?;
    m.add_function(wrap_pyfunction!(chunks::run_chunk, m)?)?;
    m.add_class::<chunks::ChunkedSweep>()?;
    m.add_class::<vector::VectorSims>()?;
    m.add("MAP_SPLITS", vector::SPLITS.to_vec())?;
    m.add_class::<Sim>()?;
    Ok(())
}
