//! The workloads of `swarmex bench`, and their timing: the distance transform per cell on grids of every
//! size and kind, one planning step of a large team with either kernel, and a whole run.
//!
//! Every workload is seeded, so two runs of the bench time the same work. Times are wall-clock minima
//! over repetitions (the least disturbed run), taken with [`std::time::Instant`].

use crate::prepare::MomentPlanner;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};
use swarmex_dt::{DistanceTransform, Field, Mask};
use swarmex_grid::{Components, Corners, Grid, Knowledge, Terrain};
use swarmex_sim::config::{StartConfig, TangJarvisConfig};
use swarmex_sim::envs::Recipe;
use swarmex_sim::{Config, Kernel, Report, SimError, Simulation, StartMode};

/// The kinds of grid the DT is timed on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridKind {
    /// No obstacle but the border.
    Empty,
    /// 20% of the cells obstacles, uniformly at random, the cells cut off from the largest region walled.
    Random,
    /// The paper's maze generator at the given size.
    Maze,
}

impl GridKind {
    /// Every kind, in table order.
    pub const ALL: [GridKind; 3] = [GridKind::Empty, GridKind::Random, GridKind::Maze];

    /// Returns the kind's name in the table.
    pub fn name(self) -> &'static str {
        match self {
            GridKind::Empty => "empty",
            GridKind::Random => "random",
            GridKind::Maze => "maze",
        }
    }
}

/// Returns a `side` x `side` ground truth of `kind`, seeded.
pub fn bench_grid(kind: GridKind, side: usize) -> Grid<Terrain> {
    match kind {
        // The maze the DT figures were first measured on: swarmex's first Maze (`maze-loops`).
        GridKind::Empty | GridKind::Maze => {
            let shape = match kind {
                GridKind::Maze => "maze?seed=1&corridor=1-3&loops=0.08",
                _ => "empty?seed=1",
            };
            format!("{shape}&width={side}&height={side}")
                .parse::<Recipe>()
                .and_then(|r| r.generate())
                .expect("the bench grids fit every bench size")
        }
        GridKind::Random => {
            let mut rng = ChaCha8Rng::seed_from_u64(7);
            let mut g = Grid::new(side, side, Terrain::Free);
            for c in g.cells_mut() {
                if rng.random_bool(0.2) {
                    *c = Terrain::Obstacle;
                }
            }
            let components = Components::new(&g, Corners::Round);
            let main = components.largest();
            for i in 0..g.len() {
                if components.label(i) != main {
                    g[i] = Terrain::Obstacle;
                }
            }
            g
        }
    }
}

/// Returns the free cell nearest the centre of `g` (by index from the centre onwards, then before).
pub fn central_free_cell(g: &Grid<Terrain>) -> usize {
    let mid = g.index(g.width() / 2, g.height() / 2);
    (mid..g.len())
        .chain(0..mid)
        .find(|&i| g[i] == Terrain::Free)
        .expect("a free cell")
}

/// One timed DT.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtTiming {
    /// Cells of the grid (width x height).
    pub cells: usize,
    /// Cells the wave settled.
    pub settled: usize,
    /// The fastest sweep.
    pub best: Duration,
    /// Repetitions.
    pub reps: u32,
}

impl DtTiming {
    /// Returns nanoseconds per grid cell of the fastest sweep.
    pub fn ns_per_cell(&self) -> f64 {
        self.best.as_secs_f64() * 1e9 / self.cells as f64
    }
}

/// Times the single-source DT from the central free cell of `truth` (all free cells open, as unknown
/// cells are for planning), the mask built once: the sweep alone, the best of at least `reps`
/// repetitions and of as many as fit in `budget`.
pub fn time_dt(truth: &Grid<Terrain>, reps: u32, budget: Duration) -> DtTiming {
    let known = truth.map(|t| match t {
        Terrain::Free => Knowledge::Unknown,
        Terrain::Obstacle => Knowledge::Obstacle,
    });
    let mut mask = Mask::new();
    mask.build(&known, Corners::Round);
    let source = mask.node(central_free_cell(truth));
    let mut dt = DistanceTransform::new();
    let mut out = Field::new();
    dt.run(&mask, &[source], &mut out); // warm up: buffers sized, pages touched
    let settled = (0..truth.len())
        .filter(|&c| out.at(&mask, c).is_reachable())
        .count();
    let started = Instant::now();
    let mut best = Duration::MAX;
    let mut done = 0;
    while done < reps || (started.elapsed() < budget && done < 1000) {
        let t = Instant::now();
        dt.run(&mask, &[source], &mut out);
        best = best.min(t.elapsed());
        done += 1;
    }
    DtTiming {
        cells: truth.len(),
        settled,
        best,
        reps: done,
    }
}

/// Returns `truth` with every cell made a `k` x `k` block: a larger map of the same shape.
pub fn upscale(truth: &Grid<Terrain>, k: usize) -> Grid<Terrain> {
    let (w, h) = (truth.width() * k, truth.height() * k);
    let mut out = Grid::new(w, h, Terrain::Free);
    for y in 0..h {
        for x in 0..w {
            let i = out.index(x, y);
            out[i] = truth[truth.index(x / k, y / k)];
        }
    }
    out
}

/// MovingAI's den520d (256 x 257, in `maps/real/`, compiled in).
const DEN520D: &str = include_str!("../../../maps/real/den520d.map");

/// MovingAI's warehouse-10-20-10-2-1 (161 x 63, in `maps/real/`, compiled in).
const WAREHOUSE: &str = include_str!("../../../maps/real/warehouse-10-20-10-2-1.map");

/// A bundled MovingAI map's ground truth.
fn bundled(text: &str) -> Grid<Terrain> {
    swarmex_maps::parse(
        text.as_bytes(),
        swarmex_maps::Format::MovingAi,
        &Default::default(),
    )
    .expect("the bundled maps are valid (checked by the tests)")
    .truth()
}

/// Returns the large map of the planner and whole-run benchmarks: MovingAI's den520d upscaled 4 x,
/// 1024 x 1028 cells.
pub fn den520d_x4() -> Grid<Terrain> {
    upscale(&bundled(DEN520D), 4)
}

/// MovingAI's den520d upscaled `k` x.
pub fn den520d(k: usize) -> Grid<Terrain> {
    upscale(&bundled(DEN520D), k)
}

/// MovingAI's warehouse-10-20-10-2-1 upscaled `k` x.
pub fn warehouse(k: usize) -> Grid<Terrain> {
    upscale(&bundled(WAREHOUSE), k)
}

/// The configuration of the planner benchmarks: `robots` Tang-Jarvis robots placed uniformly at random
/// (seed 1) over the largest free region, with `kernel`.
pub fn team_config(robots: usize, kernel: Kernel) -> Config {
    let defaults = Config::default();
    Config {
        robots,
        tang_jarvis: TangJarvisConfig {
            kernel,
            ..defaults.tang_jarvis
        },
        start: StartConfig {
            mode: StartMode::Uniform,
            ..defaults.start.clone()
        },
        seed: 1,
        ..defaults
    }
}

/// Times one Tang-Jarvis planning step of `robots` robots on `truth` at the start of a run (after the
/// first sensing), the best of `reps` after one warm-up step; returns it with the number of robots that
/// got a target.
pub fn time_plan(
    truth: &Grid<Terrain>,
    robots: usize,
    kernel: Kernel,
    reps: u32,
) -> Result<(Duration, usize), SimError> {
    let config = team_config(robots, kernel).resolve(truth.len(), None)?;
    let sim = Simulation::from_settings(truth.clone(), &config)?;
    let w = sim.world();
    let mut planner = MomentPlanner::new(&config);
    let mut plans = Vec::new();
    planner.plan_into(&w.known, &w.positions, &mut plans);
    let mut best = Duration::MAX;
    for _ in 0..reps.max(1) {
        let t = Instant::now();
        planner.plan_into(&w.known, &w.positions, &mut plans);
        best = best.min(t.elapsed());
    }
    let with_target = plans.iter().filter(|p| p.target.is_some()).count();
    Ok((best, with_target))
}

/// Runs `robots` Tang-Jarvis robots (see [`team_config`]) on `truth` to the end and returns the wall
/// time and the report.
pub fn time_run(
    truth: &Grid<Terrain>,
    robots: usize,
    kernel: Kernel,
) -> Result<(Duration, Report), SimError> {
    let config = team_config(robots, kernel);
    let t = Instant::now();
    let mut sim = Simulation::new(truth.clone(), &config)?;
    let report = sim.run();
    Ok((t.elapsed(), report))
}

/// The robots-as-they-are workload (SPEC 13): `robots` Tang-Jarvis robots placed uniformly on `truth`
/// (seed 1) with the options `pairs` (`KEY=VALUE` as `--set` takes them), stepped up to `steps` steps.
/// Returns the stages' wall times and the steps taken.
pub fn time_robots_as_they_are(
    truth: &Grid<Terrain>,
    robots: usize,
    pairs: &[&str],
    steps: u64,
) -> Result<(swarmex_sim::StageTimes, u64), SimError> {
    let mut config = team_config(robots, Kernel::TwoLabel);
    for pair in pairs {
        config.set_pair(pair).map_err(SimError::Config)?;
    }
    let mut sim = Simulation::new(truth.clone(), &config)?;
    let mut taken = 0;
    while taken < steps && sim.step().is_none() {
        taken += 1;
    }
    Ok((sim.stage_times(), taken.max(1)))
}

/// What a stretch of steps cost: wall time per step, the steps taken, and the mean number of groups that
/// planned (components of the links; 1 under the shared map).
#[derive(Clone, Copy, Debug)]
pub struct StepCost {
    /// Wall time per step.
    pub per_step: Duration,
    /// Steps taken.
    pub steps: u64,
    /// Mean number of components of the links over the steps (1 under the shared map).
    pub groups: f64,
}

/// Returns the number of link components of a simulation now (1 under the shared map).
fn components(sim: &Simulation) -> usize {
    sim.world()
        .comm
        .as_ref()
        .map_or(1, |net| net.links.groups().len())
}

/// Runs `config` on `truth` from the start for at most `max_steps` steps (or to the end) and returns
/// the cost per step. The workload of the communication benchmarks: the same team with and without own
/// maps.
pub fn time_steps(
    truth: &Grid<Terrain>,
    config: &Config,
    max_steps: u64,
) -> Result<StepCost, SimError> {
    let mut sim = Simulation::new(truth.clone(), config)?;
    let (mut steps, mut groups) = (0u64, 0usize);
    let t = Instant::now();
    while steps < max_steps && sim.step().is_none() {
        steps += 1;
        groups += components(&sim);
    }
    if sim.end().is_some() {
        steps += 1;
    }
    let steps = steps.max(1);
    Ok(StepCost {
        per_step: t.elapsed() / steps as u32,
        steps,
        groups: groups as f64 / steps as f64,
    })
}

/// The paper-map workload of the communication benchmark: `robots` Tang-Jarvis robots from the default
/// cluster start, trial seeds `0..trials`, with `comm` set (`None`: the shared map), run to the end.
/// Returns the cost per step over all the runs.
pub fn time_comm_study(
    truth: &Grid<Terrain>,
    robots: usize,
    comm: Option<&str>,
    trials: u64,
) -> Result<StepCost, SimError> {
    let (mut total, mut steps, mut groups) = (Duration::ZERO, 0u64, 0.0);
    for seed in 0..trials {
        let mut config = Config {
            robots,
            seed,
            ..Config::default()
        };
        if let Some(range) = comm {
            config.set("comm_range", range).map_err(SimError::Config)?;
        }
        let cost = time_steps(truth, &config, u64::MAX)?;
        total += cost.per_step * cost.steps as u32;
        steps += cost.steps;
        groups += cost.groups * cost.steps as f64;
    }
    Ok(StepCost {
        per_step: total / steps.max(1) as u32,
        steps,
        groups: groups / steps.max(1) as f64,
    })
}

/// One stretch of a long run from its start: how many steps, how long they took, the mean number of
/// link components, and whether the run had ended.
#[derive(Clone, Copy, Debug)]
pub struct Stretch {
    /// Steps from the start.
    pub steps: u64,
    /// Wall time from the start.
    pub elapsed: Duration,
    /// The mean number of link components over those steps.
    pub groups: f64,
    /// Whether the run ended within them (complete or not).
    pub ended: bool,
}

impl Stretch {
    /// Returns the steps per second over the stretch.
    pub fn steps_per_second(&self) -> f64 {
        self.steps as f64 / self.elapsed.as_secs_f64().max(1e-12)
    }
}

/// Returns how many threads a run started here plans its groups on (those of rayon's pool: one per
/// core, or `RAYON_NUM_THREADS`).
pub fn planning_threads() -> usize {
    rayon::current_num_threads()
}

/// The large workload of the communication benchmark: `robots` Tang-Jarvis robots placed uniformly on
/// `truth` (seed 1) with `comm_range` set, stepped from the start up to each of `marks` (ascending; a
/// run that ends sooner stops there, and `u64::MAX` runs to the end). Returns one stretch a mark and
/// the run's report.
pub fn time_comm_large(
    truth: &Grid<Terrain>,
    robots: usize,
    comm_range: &str,
    marks: &[u64],
) -> Result<(Vec<Stretch>, swarmex_sim::Report), SimError> {
    let mut config = team_config(robots, Kernel::TwoLabel);
    config
        .set("comm_range", comm_range)
        .map_err(SimError::Config)?;
    let mut sim = Simulation::new(truth.clone(), &config)?;
    let (mut steps, mut groups, mut ended) = (0u64, 0usize, false);
    let mut stretches = Vec::new();
    let t = Instant::now();
    for &mark in marks {
        while steps < mark && !ended {
            ended = sim.step().is_some();
            steps += 1;
            groups += components(&sim);
        }
        stretches.push(Stretch {
            steps,
            elapsed: t.elapsed(),
            groups: groups as f64 / steps.max(1) as f64,
            ended,
        });
    }
    Ok((stretches, sim.report()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_have_their_size_and_kind() {
        for kind in GridKind::ALL {
            let g = bench_grid(kind, 64);
            assert_eq!((g.width(), g.height()), (64, 64));
            let obstacles = g
                .cells()
                .iter()
                .filter(|&&t| t == Terrain::Obstacle)
                .count();
            match kind {
                GridKind::Empty => assert_eq!(obstacles, 4 * 63),
                GridKind::Random => assert!(obstacles > 64 * 64 / 6, "{obstacles}"),
                GridKind::Maze => assert!(obstacles > 64 * 64 / 4, "{obstacles}"),
            }
        }
    }

    #[test]
    fn the_dt_settles_the_whole_free_region() {
        for kind in GridKind::ALL {
            let g = bench_grid(kind, 40);
            let t = time_dt(&g, 2, Duration::ZERO);
            let free = Components::new(&g, Corners::Round);
            let region = free.label(central_free_cell(&g));
            let reachable = (0..g.len()).filter(|&i| free.label(i) == region).count();
            assert_eq!(t.settled, reachable, "{kind:?}");
            assert!(t.reps >= 2 && t.ns_per_cell() > 0.0);
        }
    }

    #[test]
    fn the_large_map_is_den520d_upscaled() {
        let g = den520d_x4();
        assert_eq!((g.width(), g.height()), (1024, 1028));
        let free = g.cells().iter().filter(|&&t| t == Terrain::Free).count();
        assert!(free > 100_000, "{free}");
    }

    #[test]
    fn upscaling_keeps_the_shape() {
        let g = swarmex_grid::ascii::parse("#.\n..\n").unwrap();
        let big = upscale(&g, 3);
        assert_eq!((big.width(), big.height()), (6, 6));
        assert_eq!(big[big.index(2, 2)], Terrain::Obstacle);
        assert_eq!(big[big.index(3, 2)], Terrain::Free);
    }

    #[test]
    fn both_kernels_plan_the_same_step() {
        let map = bench_grid(GridKind::Random, 80);
        let a = time_plan(&map, 12, Kernel::TwoLabel, 1).unwrap().1;
        let b = time_plan(&map, 12, Kernel::PerRobot, 1).unwrap().1;
        assert_eq!(a, b);
        assert!(a > 0);
    }
}
