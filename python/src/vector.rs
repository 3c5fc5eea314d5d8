//! Many action-stepped simulations of one map stepped in one call (`swarmex.gym.VectorExplorationEnv`):
//! each environment on rayon's threads, its observation written straight into its part of one NumPy
//! buffer per field. An environment is a pure function of its seed and its actions, so the results do
//! not depend on the thread count.

use crate::{config_of, map_name, map_of, prepare, value_error, Actions, FREE, OBSTACLE, UNKNOWN};
use numpy::{PyReadonlyArray2, PyReadwriteArray1, PyReadwriteArrayDyn};
use pyo3::prelude::*;
use rayon::prelude::*;
use std::sync::{Arc, Mutex};
use swarmex_grid::{Knowledge, NEIGHBOURS};
use swarmex_lab::runner::RunMap;
use swarmex_sim::{RunConfig, Simulation};

/// One environment: its simulation, the moves it is stepped by, and what it knew and paid so far.
struct Env {
    sim: Simulation,
    wanted: Arc<Mutex<Vec<Option<usize>>>>,
    known: usize,
    energy: f64,
}

/// What every environment shares: the map, the settings, the observation's shape, the episode limit.
struct Setup {
    settings: RunConfig,
    map: RunMap,
    view: Option<usize>,
    max_steps: u64,
    /// Whether the options fix the start placement's seed (else each environment's seed gives it).
    fixed_starts: bool,
}

impl Setup {
    fn start(&self, seed: u64) -> Result<Env, String> {
        let mut settings = self.settings.clone();
        settings.seed = seed;
        if !self.fixed_starts {
            settings.start_seed = Some(seed);
        }
        let wanted = Arc::new(Mutex::new(vec![None; settings.robots]));
        let strategy = Box::new(Actions {
            wanted: Arc::clone(&wanted),
        });
        let sim = Simulation::with_strategy_on_map(
            self.map.truth.clone(),
            self.map.unmapped.clone(),
            &settings,
            strategy,
        )
        .map_err(|e| e.to_string())?;
        let known = sim.world().known_cells();
        let energy = sim.energies().iter().sum();
        Ok(Env {
            sim,
            wanted,
            known,
            energy,
        })
    }

    /// Writes the environment's observation: the map (whole, or a window around each robot) and the
    /// robots' cells.
    fn observe(&self, env: &Env, map: &mut [u8], positions: &mut [i64]) {
        let world = env.sim.world();
        let known = &world.known;
        let code = |k: Knowledge| match k {
            Knowledge::Unknown => UNKNOWN,
            Knowledge::Free => FREE,
            Knowledge::Obstacle => OBSTACLE,
        };
        let (w, h) = (known.width() as i64, known.height() as i64);
        match self.view {
            None => {
                for (out, &k) in map.iter_mut().zip(known.cells()) {
                    *out = code(k);
                }
            }
            Some(r) => {
                let side = 2 * r + 1;
                for (i, &cell) in world.positions.iter().enumerate() {
                    let (cx, cy) = (known.xy(cell).0 as i64, known.xy(cell).1 as i64);
                    let window = &mut map[i * side * side..(i + 1) * side * side];
                    for (row, line) in window.chunks_mut(side).enumerate() {
                        let y = cy + row as i64 - r as i64;
                        for (col, out) in line.iter_mut().enumerate() {
                            let x = cx + col as i64 - r as i64;
                            *out = if x < 0 || y < 0 || x >= w || y >= h {
                                OBSTACLE
                            } else {
                                code(known[(y * w + x) as usize])
                            };
                        }
                    }
                }
            }
        }
        for (i, &cell) in world.positions.iter().enumerate() {
            let (x, y) = known.xy(cell);
            positions[2 * i] = x as i64;
            positions[2 * i + 1] = y as i64;
        }
    }
}

/// What one environment's step gave: its reward's parts and whether it ended.
#[derive(Clone, Copy, Default)]
struct Stepped {
    gained: usize,
    paid: f64,
    terminated: bool,
    truncated: bool,
}

/// Many environments of one map, stepped by actions together.
#[pyclass(module = "swarmex._swarmex", unsendable)]
pub struct VectorSims {
    setup: Setup,
    envs: Vec<Env>,
    pool: rayon::ThreadPool,
}

#[pymethods]
impl VectorSims {
    /// `num_envs` environments of the map named by `env` / `map` (or `cells`), each started from its
    /// seed of `seeds`, stepped on `threads` threads (0: one per core).
    #[new]
    #[pyo3(signature = (pairs, seeds, env=None, map=None, cells=None, view=None, max_steps=2000, threads=0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        pairs: Vec<(String, String)>,
        seeds: Vec<u64>,
        env: Option<&str>,
        map: Option<&str>,
        cells: Option<PyReadonlyArray2<'_, u8>>,
        view: Option<usize>,
        max_steps: u64,
        threads: usize,
    ) -> PyResult<Self> {
        if seeds.is_empty() {
            return Err(value_error(
                "num_envs = 0: expected at least one environment",
            ));
        }
        let config = config_of(&pairs)?;
        let given = cells.map(|c| map_of(&c)).transpose()?;
        let (mut settings, map) = prepare(config, map_name(env, map)?, given)?;
        settings.schedule.replan_every = 1;
        let setup = Setup {
            settings,
            map,
            view,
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
        Ok(VectorSims { setup, envs, pool })
    }

    /// The map's height and width.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.setup.map.truth.height(), self.setup.map.truth.width())
    }

    /// Restarts the environments `which` from `seeds` (one each), and writes every environment's
    /// observation into `map` and `positions`.
    fn reset(
        &mut self,
        which: Vec<usize>,
        seeds: Vec<u64>,
        map: PyReadwriteArrayDyn<'_, u8>,
        positions: PyReadwriteArrayDyn<'_, i64>,
    ) -> PyResult<()> {
        let setup = &self.setup;
        for (&i, &seed) in which.iter().zip(&seeds) {
            let env = self
                .envs
                .get_mut(i)
                .ok_or_else(|| value_error("no such environment"))?;
            *env = setup.start(seed).map_err(value_error)?;
        }
        let (mut map, mut positions) = (map, positions);
        let n = self.envs.len();
        let (maps, cells) = buffers(&mut map, &mut positions, n)?;
        let (map_len, pos_len) = (maps.len() / n, cells.len() / n);
        let (envs, pool) = (&mut self.envs, &self.pool);
        pool.install(|| {
            envs.par_iter_mut()
                .zip(maps.par_chunks_mut(map_len))
                .zip(cells.par_chunks_mut(pos_len))
                .for_each(|((env, m), p)| setup.observe(&*env, m, p));
        });
        Ok(())
    }

    /// One step of every environment: `actions` (environments x robots, 0 stays, 1 to 8 the
    /// neighbours); environments flagged in `restart` are restarted from their seed in `seeds` instead
    /// (their action unused). Writes observations into `map` and `positions`, the reward's parts into
    /// `gained` and `paid`, and the ends into `terminated` and `truncated`.
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        py: Python<'_>,
        actions: PyReadonlyArray2<'_, i64>,
        restart: Vec<bool>,
        seeds: Vec<u64>,
        map: PyReadwriteArrayDyn<'_, u8>,
        positions: PyReadwriteArrayDyn<'_, i64>,
        gained: PyReadwriteArray1<'_, i64>,
        paid: PyReadwriteArray1<'_, f64>,
        terminated: PyReadwriteArray1<'_, bool>,
        truncated: PyReadwriteArray1<'_, bool>,
    ) -> PyResult<()> {
        let n = self.envs.len();
        if restart.len() != n || seeds.len() != n {
            return Err(value_error("one restart flag and one seed an environment"));
        }
        let robots = self.setup.settings.robots;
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
        let (mut map, mut positions) = (map, positions);
        let (maps, cells) = buffers(&mut map, &mut positions, n)?;
        let (map_len, pos_len) = (maps.len() / n, cells.len() / n);
        let mut out = vec![Stepped::default(); n];
        let setup = &self.setup;
        let (envs, pool) = (&mut self.envs, &self.pool);
        let failed: Option<String> = py.detach(|| {
            pool.install(|| {
                envs.par_iter_mut()
                    .zip(moves.par_chunks(robots))
                    .zip(maps.par_chunks_mut(map_len))
                    .zip(cells.par_chunks_mut(pos_len))
                    .zip(out.par_iter_mut())
                    .enumerate()
                    .map(|(i, ((((env, moves), m), p), o))| {
                        if restart[i] {
                            *env = setup.start(seeds[i])?;
                        } else {
                            *o = step_env(env, moves, setup.max_steps);
                        }
                        setup.observe(env, m, p);
                        Ok::<(), String>(())
                    })
                    .find_map_first(|r| r.err())
            })
        });
        if let Some(e) = failed {
            return Err(value_error(e));
        }
        let (mut gained, mut paid) = (gained, paid);
        let (mut terminated, mut truncated) = (terminated, truncated);
        let (g, p) = (gained.as_slice_mut()?, paid.as_slice_mut()?);
        let (te, tr) = (terminated.as_slice_mut()?, truncated.as_slice_mut()?);
        for (i, o) in out.iter().enumerate() {
            g[i] = o.gained as i64;
            p[i] = o.paid;
            te[i] = o.terminated;
            tr[i] = o.truncated;
        }
        Ok(())
    }

    /// Each environment's known share of R and B.
    fn known_fractions(&self) -> Vec<f64> {
        self.envs
            .iter()
            .map(|e| e.sim.world().goal.known_fraction())
            .collect()
    }

    /// Each environment's steps so far.
    fn steps(&self) -> Vec<u64> {
        self.envs.iter().map(|e| e.sim.world().steps).collect()
    }
}

/// Steps one environment by `moves`: what it gained and paid, and whether it ended.
fn step_env(env: &mut Env, moves: &[u8], max_steps: u64) -> Stepped {
    {
        let world = env.sim.world();
        let mut wanted = env.wanted.lock().expect("not poisoned");
        for (i, &m) in moves.iter().enumerate() {
            wanted[i] = match m {
                1..=8 => {
                    let (dx, dy) = NEIGHBOURS[m as usize - 1];
                    world.truth.offset(world.positions[i], dx, dy)
                }
                _ => None,
            };
        }
    }
    if env.sim.end().is_none() {
        env.sim.step();
    }
    let known = env.sim.world().known_cells();
    let energy: f64 = env.sim.energies().iter().sum();
    let stepped = Stepped {
        gained: known - env.known,
        paid: energy - env.energy,
        terminated: env.sim.end().is_some(),
        truncated: env.sim.end().is_none() && env.sim.world().steps >= max_steps,
    };
    env.known = known;
    env.energy = energy;
    stepped
}

/// The two observation buffers as slices, checked to hold `n` environments' worth each.
fn buffers<'a>(
    map: &'a mut PyReadwriteArrayDyn<'_, u8>,
    positions: &'a mut PyReadwriteArrayDyn<'_, i64>,
    n: usize,
) -> PyResult<(&'a mut [u8], &'a mut [i64])> {
    let map = map.as_slice_mut()?;
    let positions = positions.as_slice_mut()?;
    if map.len() % n != 0 || positions.len() % n != 0 || map.is_empty() {
        return Err(value_error(
            "the observation buffers do not hold every environment",
        ));
    }
    Ok((map, positions))
}
