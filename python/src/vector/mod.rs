//! Many action-stepped simulations stepped in one call (`swarmex.gym.VectorExplorationEnv` and
//! `swarmex.pettingzoo.VectorParallelExplorationEnv`): each environment on rayon's threads, its
//! observation written straight into its part of one NumPy buffer per field, buffers this side owns and
//! Python reads as views. An environment is a pure function of its seed and its actions, so the results
//! do not depend on the thread count.

mod family;
mod observe;

use crate::{config_of, map_name, map_of, prepare, value_error, want_moves, Actions};
use family::MapSource;
use numpy::{PyArray, PyArrayDyn, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use observe::{Channels, Observer, Slots};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::path::Path;
use std::sync::{Arc, Mutex};
use swarmex_sim::Simulation;

pub(crate) use family::SPLITS;

/// One environment: its simulation, the moves it is stepped by, and what it knew and paid so far.
struct Env {
    /// The map's name (a family's or folder's member).
    name: String,
    sim: Simulation,
    wanted: Arc<Mutex<Vec<Option<usize>>>>,
    known: usize,
    energies: Vec<f64>,
}

/// What every environment shares: where its maps come from, how it is observed, the episode limit.
struct Setup {
    maps: MapSource,
    observer: Observer,
    max_steps: u64,
    /// Whether the options fix the start placement's seed (else each environment's seed gives it).
    fixed_starts: bool,
}

impl Setup {
    fn start(&self, seed: u64) -> Result<Env, String> {
        let drawn = self.maps.draw(seed)?;
        let mut settings = drawn.settings.into_owned();
        settings.seed = seed;
        if !self.fixed_starts {
            settings.start_seed = Some(seed);
        }
        let wanted = Arc::new(Mutex::new(vec![None; settings.robots]));
        let strategy = Box::new(Actions {
            wanted: Arc::clone(&wanted),
        });
        let map = drawn.map;
        let sim = Simulation::with_strategy_on_map(
            map.truth.clone(),
            map.unmapped.clone(),
            &settings,
            strategy,
        )
        .map_err(|e| e.to_string())?;
        let known = sim.world().known_cells();
        let energies = sim.energies();
        Ok(Env {
            name: drawn.name,
            sim,
            wanted,
            known,
            energies,
        })
    }
}

/// Steps one environment by `moves`: the cells it gained, the energy each robot paid, and whether it
/// ended.
fn step_env(env: &mut Env, moves: &[u8], max_steps: u64, paid: &mut [f64]) -> Stepped {
    want_moves(env.sim.world(), moves, &env.wanted);
    if env.sim.end().is_none() {
        env.sim.step();
    }
    let known = env.sim.world().known_cells();
    let energies = env.sim.energies();
    for ((out, now), before) in paid.iter_mut().zip(&energies).zip(&env.energies) {
        *out = now - before;
    }
    let stepped = Stepped {
        gained: known - env.known,
        terminated: env.sim.end().is_some(),
        truncated: env.sim.end().is_none() && env.sim.world().steps >= max_steps,
    };
    env.known = known;
    env.energies = energies;
    stepped
}

/// What one environment's step gave: the cells newly known and whether it ended.
#[derive(Clone, Copy, Default)]
struct Stepped {
    gained: usize,
    terminated: bool,
    truncated: bool,
}

/// The arrays a step writes, one row per environment: the observation's fields (a channel not asked
/// for has none) and the step's outcome.
struct Buffers {
    map: Py<PyArrayDyn<u8>>,
    positions: Py<PyArrayDyn<i64>>,
    frontier: Option<Py<PyArrayDyn<u8>>>,
    self_map: Option<Py<PyArrayDyn<f32>>>,
    others_map: Option<Py<PyArrayDyn<f32>>>,
    /// Cells each environment's step made known.
    gained: Py<PyArrayDyn<i64>>,
    /// Energy each robot paid in the step (environments x robots).
    paid: Py<PyArrayDyn<f64>>,
    terminated: Py<PyArrayDyn<bool>>,
    truncated: Py<PyArrayDyn<bool>>,
}

impl Buffers {
    fn new(
        py: Python<'_>,
        n: usize,
        robots: usize,
        grid: (usize, usize),
        view: Option<usize>,
        channels: Channels,
    ) -> Buffers {
        let (h, w) = grid;
        let map_shape = match view {
            None => vec![n, h, w],
            Some(r) => vec![n, robots, 2 * r + 1, 2 * r + 1],
        };
        let robot_shape = match view {
            None => vec![n, robots, h, w],
            Some(r) => vec![n, robots, 2 * r + 1, 2 * r + 1],
        };
        fn zeros<T: numpy::Element>(py: Python<'_>, shape: &[usize]) -> Py<PyArrayDyn<T>> {
            PyArray::zeros(py, shape, false).unbind()
        }
        Buffers {
            map: zeros(py, &map_shape),
            positions: zeros(py, &[n, robots, 2]),
            frontier: channels.frontier.then(|| zeros(py, &map_shape)),
            self_map: channels.self_map.then(|| zeros(py, &robot_shape)),
            others_map: channels.others_map.then(|| zeros(py, &robot_shape)),
            gained: zeros(py, &[n]),
            paid: zeros(py, &[n, robots]),
            terminated: zeros(py, &[n]),
            truncated: zeros(py, &[n]),
        }
    }
}

/// A buffer cut into one part per environment, or empty parts for a channel not asked for.
fn parts<T>(buffer: Option<&mut [T]>, n: usize) -> Vec<&mut [T]> {
    match buffer {
        Some(b) => {
            let each = b.len() / n;
            b.chunks_mut(each).collect()
        }
        None => (0..n).map(|_| <&mut [T]>::default()).collect(),
    }
}

/// Many environments, stepped by actions together.
#[pyclass(module = "swarmex._swarmex", unsendable)]
pub struct VectorSims {
    setup: Setup,
    envs: Vec<Env>,
    buffers: Buffers,
    pool: rayon::ThreadPool,
}

#[pymethods]
impl VectorSims {
    /// `num_envs` environments of the map named by `env` / `map` (or `cells`, or a `folder` of maps),
    /// each started from its seed of `seeds`, observed whole or in windows of radius `view` with the
    /// named `channels`, stepped on `threads` threads (0: one per core).
    #[new]
    #[pyo3(signature = (pairs, seeds, env=None, map=None, cells=None, folder=None, view=None, channels=Vec::new(), max_steps=2000, threads=0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        pairs: Vec<(String, String)>,
        seeds: Vec<u64>,
        env: Option<&str>,
        map: Option<&str>,
        cells: Option<PyReadonlyArray2<'_, u8>>,
        folder: Option<&str>,
        view: Option<usize>,
        channels: Vec<String>,
        max_steps: u64,
        threads: usize,
    ) -> PyResult<Self> {
        if seeds.is_empty() {
            return Err(value_error(
                "num_envs = 0: expected at least one environment",
            ));
        }
        let channels = Channels::parse(&channels).map_err(value_error)?;
        let mut config = config_of(&pairs)?;
        config.schedule.replan_every = 1;
        let family = match env {
            Some(name) => MapSource::family(&config, name, seeds[0]).map_err(value_error)?,
            None => None,
        };
        let maps = match (folder, family) {
            (Some(dir), _) => MapSource::folder(&config, Path::new(dir)).map_err(value_error)?,
            (None, Some(family)) => family,
            (None, None) => {
                let given = cells.map(|c| map_of(&c)).transpose()?;
                let (settings, map) = prepare(config.clone(), map_name(env, map)?, given)?;
                MapSource::One(settings, map)
            }
        };
        let (settings, first) = maps.first();
        let grid = (first.truth.height(), first.truth.width());
        let buffers = Buffers::new(py, seeds.len(), settings.robots, grid, view, channels);
        let setup = Setup {
            maps,
            observer: Observer { view, channels },
            max_steps,
            fixed_starts: pairs.iter().any(|(k, _)| k == "start_seed"),
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(value_error)?;
        let envs = pool.install(|| {
            seeds
                .par_iter()
                .map(|&s| setup.start(s))
                .collect::<Result<Vec<_>, _>>()
        });
        let envs = envs.map_err(value_error)?;
        Ok(VectorSims {
            setup,
            envs,
            buffers,
            pool,
        })
    }

    /// The map's height and width.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        let (_, map) = self.setup.maps.first();
        (map.truth.height(), map.truth.width())
    }

    /// The arrays every step writes, by name: `map`, `positions`, the channels asked for, `gained`,
    /// `paid`, `terminated`, `truncated`.
    fn buffers<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let b = &self.buffers;
        let out = PyDict::new(py);
        out.set_item("map", b.map.bind(py))?;
        out.set_item("positions", b.positions.bind(py))?;
        if let Some(a) = &b.frontier {
            out.set_item("frontier", a.bind(py))?;
        }
        if let Some(a) = &b.self_map {
            out.set_item("self_map", a.bind(py))?;
        }
        if let Some(a) = &b.others_map {
            out.set_item("others_map", a.bind(py))?;
        }
        out.set_item("gained", b.gained.bind(py))?;
        out.set_item("paid", b.paid.bind(py))?;
        out.set_item("terminated", b.terminated.bind(py))?;
        out.set_item("truncated", b.truncated.bind(py))?;
        Ok(out)
    }

    /// Restarts every environment from its seed of `seeds`, and writes the observations.
    fn reset(&mut self, py: Python<'_>, seeds: PyReadonlyArray1<'_, u64>) -> PyResult<()> {
        let n = self.envs.len();
        let seeds = seeds.as_slice()?;
        if seeds.len() != n {
            return Err(value_error(format!(
                "{} seeds for {n} environments, expected one each",
                seeds.len()
            )));
        }
        self.run(py, None, &vec![true; n], seeds)
    }

    /// One step of every environment: `actions` (environments x robots, 0 stays, 1 to 8 the
    /// neighbours); environments flagged in `restart` are restarted from their seed in `seeds` instead
    /// (their action unused; their outcome no gain, no energy, no end).
    fn step(
        &mut self,
        py: Python<'_>,
        actions: PyReadonlyArray2<'_, i64>,
        restart: PyReadonlyArray1<'_, bool>,
        seeds: PyReadonlyArray1<'_, u64>,
    ) -> PyResult<()> {
        let n = self.envs.len();
        let (restart, seeds) = (restart.as_slice()?, seeds.as_slice()?);
        if restart.len() != n || seeds.len() != n {
            return Err(value_error("one restart flag and one seed an environment"));
        }
        let robots = self.setup.maps.first().0.robots;
        let actions = actions.as_array();
        if actions.shape() != [n, robots] {
            return Err(value_error(format!(
                "actions of shape {:?}: expected ({n}, {robots}), one move a robot of each environment",
                actions.shape()
            )));
        }
        if let Some(bad) = actions.iter().find(|&&a| !(0..=8).contains(&a)) {
            return Err(value_error(format!("move {bad}: expected 0 (stay) to 8")));
        }
        let moves: Vec<u8> = actions.iter().map(|&a| a as u8).collect();
        self.run(py, Some(&moves), restart, seeds)
    }

    /// Each environment's known share of R and B.
    fn known_fractions(&self) -> Vec<f64> {
        self.envs
            .iter()
            .map(|e| e.sim.world().goal.known_fraction())
            .collect()
    }

    /// Each environment's map: its name (for a family or folder, the member its episode drew).
    fn maps(&self) -> Vec<String> {
        self.envs.iter().map(|e| e.name.clone()).collect()
    }

    /// Each environment's steps so far.
    fn steps(&self) -> Vec<u64> {
        self.envs.iter().map(|e| e.sim.world().steps).collect()
    }
}

impl VectorSims {
    /// Restarts the environments flagged in `restart`, steps the others by `moves` (environments x
    /// robots; none: leaves them as they are), and writes every environment's observation and outcome
    /// into the buffers.
    fn run(
        &mut self,
        py: Python<'_>,
        moves: Option<&[u8]>,
        restart: &[bool],
        seeds: &[u64],
    ) -> PyResult<()> {
        let n = self.envs.len();
        let b = &self.buffers;
        let mut map = b.map.bind(py).readwrite();
        let mut positions = b.positions.bind(py).readwrite();
        let mut frontier = b.frontier.as_ref().map(|a| a.bind(py).readwrite());
        let mut self_map = b.self_map.as_ref().map(|a| a.bind(py).readwrite());
        let mut others_map = b.others_map.as_ref().map(|a| a.bind(py).readwrite());
        let mut paid = b.paid.bind(py).readwrite();
        let slots: Vec<Slots<'_>> = parts(Some(map.as_slice_mut()?), n)
            .into_iter()
            .zip(parts(Some(positions.as_slice_mut()?), n))
            .zip(parts(
                frontier.as_mut().map(|a| a.as_slice_mut()).transpose()?,
                n,
            ))
            .zip(parts(
                self_map.as_mut().map(|a| a.as_slice_mut()).transpose()?,
                n,
            ))
            .zip(parts(
                others_map.as_mut().map(|a| a.as_slice_mut()).transpose()?,
                n,
            ))
            .map(
                |((((map, positions), frontier), self_map), others_map)| Slots {
                    map,
                    positions,
                    frontier,
                    self_map,
                    others_map,
                },
            )
            .collect();
        let paid_parts = parts(Some(paid.as_slice_mut()?), n);
        let mut out = vec![Stepped::default(); n];
        let robots = self.setup.maps.first().0.robots;
        let setup = &self.setup;
        let (envs, pool) = (&mut self.envs, &self.pool);
        let failed: Option<String> = py.detach(|| {
            pool.install(|| {
                envs.par_iter_mut()
                    .zip(slots)
                    .zip(paid_parts)
                    .zip(out.par_iter_mut())
                    .enumerate()
                    .map(|(i, (((env, slots), paid), o))| {
                        paid.fill(0.0);
                        if restart[i] {
                            *env = setup.start(seeds[i])?;
                        } else if let Some(moves) = moves {
                            let mine = &moves[i * robots..(i + 1) * robots];
                            *o = step_env(env, mine, setup.max_steps, paid);
                        }
                        setup.observer.observe(&env.sim, slots);
                        Ok::<(), String>(())
                    })
                    .find_map_first(|r| r.err())
            })
        });
        if let Some(e) = failed {
            return Err(value_error(e));
        }
        let mut gained = b.gained.bind(py).readwrite();
        let mut terminated = b.terminated.bind(py).readwrite();
        let mut truncated = b.truncated.bind(py).readwrite();
        let (g, te) = (gained.as_slice_mut()?, terminated.as_slice_mut()?);
        let tr = truncated.as_slice_mut()?;
        for (i, o) in out.iter().enumerate() {
            g[i] = o.gained as i64;
            te[i] = o.terminated;
            tr[i] = o.truncated;
        }
        Ok(())
    }
}
