//! Many action-stepped simulations of one map stepped in one call (`swarmex.gym.VectorExplorationEnv`):
//! each environment on rayon's threads, its observation written straight into its part of one NumPy
//! buffer per field. An environment is a pure function of its seed and its actions, so the results do
//! not depend on the thread count.

use crate::{
    config_of, knowledge_code, map_name, map_of, prepare, settings_and_map, value_error,
    want_moves, Actions, OBSTACLE,
};
use numpy::{PyReadonlyArray2, PyReadwriteArray1, PyReadwriteArrayDyn};
use pyo3::prelude::*;
use rayon::prelude::*;
use std::path::Path;
use std::sync::{Arc, Mutex};
use swarmex_lab::runner::RunMap;
use swarmex_sim::Config;
use swarmex_sim::{RunConfig, Simulation};

/// One environment: its simulation, the moves it is stepped by, and what it knew and paid so far.
struct Env {
    /// The map's name (a family's member).
    name: String,
    sim: Simulation,
    wanted: Arc<Mutex<Vec<Option<usize>>>>,
    known: usize,
    energy: f64,
}

/// What every environment shares: the map (or the family it draws one from each episode), the settings,
/// the observation's shape, the episode limit.
struct Setup {
    settings: RunConfig,
    map: RunMap,
    /// With a family of maps: the options before a map resolves them, and the family.
    family: Option<(Config, Family)>,
    /// With a folder of maps: each map's name, settings and cells, one drawn each episode.
    folder: Vec<(String, RunConfig, RunMap)>,
    view: Option<usize>,
    max_steps: u64,
    /// Whether the options fix the start placement's seed (else each environment's seed gives it).
    fixed_starts: bool,
}

impl Setup {
    fn start(&self, seed: u64) -> Result<Env, String> {
        let drawn;
        let mut name = self.settings.map.clone();
        let (mut settings, map) = match &self.family {
            None if !self.folder.is_empty() => {
                let (n, settings, map) =
                    &self.folder[(mix(seed, 0) % self.folder.len() as u64) as usize];
                name = n.clone();
                (settings.clone(), map)
            }
            None => (self.settings.clone(), &self.map),
            Some((config, family)) => {
                name = family.pick(seed);
                drawn = load_episode(config, &name)?;
                let (w, h) = (drawn.1.truth.width(), drawn.1.truth.height());
                let (w0, h0) = (self.map.truth.width(), self.map.truth.height());
                if (w, h) != (w0, h0) {
                    return Err(format!(
                        "map {name} is {w} x {h}, the environments' maps {w0} x {h0}: a family's maps must share one size"
                    ));
                }
                (drawn.0.clone(), &drawn.1)
            }
        };
        settings.seed = seed;
        if !self.fixed_starts {
            settings.start_seed = Some(seed);
        }
        let wanted = Arc::new(Mutex::new(vec![None; settings.robots]));
        let strategy = Box::new(Actions {
            wanted: Arc::clone(&wanted),
        });
        let sim = Simulation::with_strategy_on_map(
            map.truth.clone(),
            map.unmapped.clone(),
            &settings,
            strategy,
        )
        .map_err(|e| e.to_string())?;
        let known = sim.world().known_cells();
        let energy = sim.energies().iter().sum();
        Ok(Env {
            name,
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
        let (w, h) = (known.width() as i64, known.height() as i64);
        match self.view {
            None => {
                for (out, &k) in map.iter_mut().zip(known.cells()) {
                    *out = knowledge_code(k);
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
                                knowledge_code(known[(y * w + x) as usize])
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
    #[pyo3(signature = (pairs, seeds, env=None, map=None, cells=None, folder=None, view=None, max_steps=2000, threads=0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        pairs: Vec<(String, String)>,
        seeds: Vec<u64>,
        env: Option<&str>,
        map: Option<&str>,
        cells: Option<PyReadonlyArray2<'_, u8>>,
        folder: Option<&str>,
        view: Option<usize>,
        max_steps: u64,
        threads: usize,
    ) -> PyResult<Self> {
        if seeds.is_empty() {
            return Err(value_error(
                "num_envs = 0: expected at least one environment",
            ));
        }
        let mut config = config_of(&pairs)?;
        config.schedule.replan_every = 1;
        let family = env
            .map(Family::parse)
            .transpose()
            .map_err(value_error)?
            .flatten();
        let folder = match folder {
            Some(dir) => load_folder(&config, Path::new(dir)).map_err(value_error)?,
            None => Vec::new(),
        };
        let (settings, map) = match (&family, folder.first()) {
            (_, Some((_, settings, map))) => (settings.clone(), map.clone()),
            (Some(f), None) => load_episode(&config, &f.pick(seeds[0])).map_err(value_error)?,
            (None, None) => {
                let given = cells.map(|c| map_of(&c)).transpose()?;
                prepare(config.clone(), map_name(env, map)?, given)?
            }
        };
        let setup = Setup {
            settings,
            map,
            family: family.map(|f| (config, f)),
            folder,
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

    /// Each environment's map: its name (for a family, the member its episode drew).
    fn maps(&self) -> Vec<String> {
        self.envs.iter().map(|e| e.name.clone()).collect()
    }

    /// Each environment's steps so far.
    fn steps(&self) -> Vec<u64> {
        self.envs.iter().map(|e| e.sim.world().steps).collect()
    }
}

/// Steps one environment by `moves`: what it gained and paid, and whether it ended.
fn step_env(env: &mut Env, moves: &[u8], max_steps: u64) -> Stepped {
    want_moves(env.sim.world(), moves, &env.wanted);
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

/// The settings and map of one episode's map, `name` (a recipe).
fn load_episode(config: &Config, name: &str) -> Result<(RunConfig, RunMap), String> {
    let mut config = config.clone();
    config.map = name.to_string();
    settings_and_map(&config, None).map_err(|e| format!("map {name}: {e}"))
}

/// Every map file of the folder `dir` (`.map`, `.yaml`/`.yml`, `.pgm`, `.png`, `.txt`; a `.pgm` or `.png`
/// beside a `.yaml` of its name is that map's image), in name order, each with its settings; all of one
/// size, so that observations keep their shape.
fn load_folder(config: &Config, dir: &Path) -> Result<Vec<(String, RunConfig, RunMap)>, String> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("map folder {}: {e}", dir.display()))?;
    let mut files: Vec<std::path::PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && swarmex_maps::Format::from_extension(p).is_some())
        .collect();
    files.sort();
    let yaml = |p: &std::path::PathBuf| {
        ["yaml", "yml"]
            .iter()
            .any(|ext| p.with_extension(ext).is_file())
    };
    files.retain(|p| {
        let image = matches!(
            swarmex_maps::Format::from_extension(p),
            Some(swarmex_maps::Format::Pgm | swarmex_maps::Format::Png)
        );
        !(image && yaml(p))
    });
    if files.is_empty() {
        return Err(format!(
            "map folder {}: no map files in it (expected .map, .yaml, .pgm, .png, .txt or .ascii)",
            dir.display()
        ));
    }
    let mut maps: Vec<(String, RunConfig, RunMap)> = Vec::with_capacity(files.len());
    for path in files {
        let name = path.display().to_string();
        let (settings, map) = load_episode(config, &name)?;
        if let Some((first, _, m)) = maps.first() {
            let (w0, h0) = (m.truth.width(), m.truth.height());
            let (w, h) = (map.truth.width(), map.truth.height());
            if (w, h) != (w0, h0) {
                return Err(format!(
                    "map folder {}: {name} is {w} x {h}, {first} {w0} x {h0}: its maps must share one size",
                    dir.display()
                ));
            }
        }
        maps.push((name, settings, map));
    }
    Ok(maps)
}

/// The frozen splits of a family's seeds, so that studies train, tune and test on the same maps.
pub const SPLITS: [(&str, u64, u64); 3] = [
    ("train", 0, 99_999),
    ("val", 100_000, 100_999),
    ("test", 101_000, 101_999),
];

/// A family of generated maps: a recipe whose parameters may be ranges (`maze?seed=0..9999&corridor=1..3`)
/// or whose seeds are a named split (`maze?split=test`); each episode draws one member from its seed.
struct Family {
    recipe: String,
    params: Vec<(String, Pick)>,
}

/// One parameter of a family: a value, or a whole-number range drawn from.
enum Pick {
    Value(String),
    Range(u64, u64),
}

impl Family {
    /// Reads a family from a recipe name; `None` when no parameter is a range or a split (one map).
    fn parse(name: &str) -> Result<Option<Family>, String> {
        let Some((recipe, query)) = name.split_once('?') else {
            return Ok(None);
        };
        let mut params = Vec::new();
        let mut drawn = false;
        for pair in query.split('&') {
            let (key, value) = pair
                .split_once('=')
                .ok_or_else(|| format!("{name}: {pair:?}: expected KEY=VALUE"))?;
            if key == "split" {
                let (_, lo, hi) = SPLITS.iter().find(|(s, _, _)| *s == value).ok_or_else(|| {
                    format!("{name}: split {value:?}: expected train, val or test")
                })?;
                if params.iter().any(|(k, _): &(String, Pick)| k == "seed") {
                    return Err(format!("{name}: give seed or split, not both"));
                }
                params.push(("seed".to_string(), Pick::Range(*lo, *hi)));
                drawn = true;
                continue;
            }
            if key == "seed" && params.iter().any(|(k, _)| k == "seed") {
                return Err(format!("{name}: give seed or split, not both"));
            }
            match value.split_once("..") {
                Some((lo, hi)) => {
                    let bad = || {
                        format!(
                            "{name}: {key}={value}: expected a range LO..HI of whole numbers with LO <= HI"
                        )
                    };
                    let lo: u64 = lo.trim().parse().map_err(|_| bad())?;
                    let hi: u64 = hi.trim().parse().map_err(|_| bad())?;
                    if lo > hi {
                        return Err(bad());
                    }
                    params.push((key.to_string(), Pick::Range(lo, hi)));
                    drawn = true;
                }
                None => params.push((key.to_string(), Pick::Value(value.to_string()))),
            }
        }
        if !drawn {
            return Ok(None);
        }
        let family = Family {
            recipe: recipe.to_string(),
            params,
        };
        // Every member must be a recipe: check the first.
        swarmex_lab::prepare::shipped_or_generated(&family.pick(0))
            .map_err(|e| format!("{name}: {e}"))?;
        Ok(Some(family))
    }

    /// The member an episode of seed `seed` draws: each ranged parameter from its own hash of the seed.
    fn pick(&self, seed: u64) -> String {
        let query: Vec<String> = self
            .params
            .iter()
            .enumerate()
            .map(|(i, (key, pick))| match pick {
                Pick::Value(v) => format!("{key}={v}"),
                Pick::Range(lo, hi) => {
                    let span = hi - lo + 1;
                    format!("{key}={}", lo + mix(seed, i as u64) % span)
                }
            })
            .collect();
        format!("{}?{}", self.recipe, query.join("&"))
    }
}

/// SplitMix64 of a seed and a parameter's place: the same draw on every machine.
fn mix(seed: u64, salt: u64) -> u64 {
    let mut z = seed
        .wrapping_add(salt.wrapping_mul(0xA076_1D64_78BD_642F))
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
