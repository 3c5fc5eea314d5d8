//! The simulation: a [`World`], a [`Strategy`], and the step pipeline that advances them.

use crate::config::{Config, RunConfig};
use crate::goal::Goal;
use crate::motion::{MotionRules, Resolver};
use crate::sensor::Sensor;
use crate::start::{self, StartError};
use crate::strategy::{self, Plan, Strategy, TeamView};
use crate::streams::{rng_for, Stream};
use crate::world::{Coverage, RobotStats, World};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::time::{Duration, Instant};
use swarmex_grid::{Grid, Knowledge, Terrain};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum End {
    /// Every cell of R and B is known (SPEC 8).
    Complete,
    /// `max_steps` steps were taken first.
    MaxSteps,
    /// No robot moved for `stall_steps` steps.
    Stall,
}

impl End {
    /// Returns the reason an incomplete run stopped, as `max-steps` or `stall`; `None` when complete.
    pub fn reason(self) -> Option<&'static str> {
        match self {
            End::Complete => None,
            End::MaxSteps => Some("max-steps"),
            End::Stall => Some("stall"),
        }
    }
}

/// Why a simulation cannot start.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The configuration is out of range.
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    /// The robots cannot be placed.
    #[error(transparent)]
    Start(#[from] StartError),
}

/// One robot's share of a [`Report`].
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct RobotReport {
    /// Start cell `[x, y]`.
    pub start: [usize; 2],
    /// Final cell `[x, y]`.
    pub end: [usize; 2],
    /// Steps in which it moved.
    pub moves: u64,
    /// Steps in which it stayed.
    pub stays: u64,
    /// Energy it paid.
    pub energy: f64,
}

/// The outcome of a run.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Report {
    /// True when the exploration finished (SPEC 8).
    pub complete: bool,
    /// Why an incomplete run stopped (`max-steps` or `stall`), `None` when complete.
    pub reason: Option<&'static str>,
    /// Steps taken: the time T of a complete run.
    pub steps: u64,
    /// Energy paid by all robots: the energy E.
    pub energy: f64,
    /// Moves of all robots.
    pub moves: u64,
    /// Stays of all robots.
    pub stays: u64,
    /// Known cells at the end (free and obstacle).
    pub explored_cells: usize,
    /// Cells of R and B, the cells a complete exploration must know.
    pub goal_cells: usize,
    /// Cells of R and B still unknown at the end.
    pub goal_unknown: usize,
    /// Steps until half of R and B was known (`None` if never).
    pub t50: Option<u64>,
    /// Steps until 90% of R and B was known (`None` if never).
    pub t90: Option<u64>,
    /// Share of the sensed cells that two or more robots sensed.
    pub overlap: f64,
    /// Coverage over time: entry p is the first step at which at least p% of R and B was known, for
    /// p = 0, 1, ... up to the highest whole percent reached (101 entries when complete).
    pub percent_steps: Vec<u64>,
    /// Each robot, robot 0 first.
    pub robots: Vec<RobotReport>,
    /// Every configuration value used, map-dependent defaults filled in.
    pub config: RunConfig,
}

/// The step pipeline's scratch: buffers reused across steps, no world state.
struct Pipeline {
    sensor: Sensor,
    resolver: Resolver,
    rules: MotionRules,
    plans: Vec<Plan>,
    /// Index of each robot's next cell on its current path.
    cursor: Vec<usize>,
    /// Steps since the last plan.
    since_plan: u32,
    wanted: Vec<usize>,
    next: Vec<usize>,
    moved: Vec<bool>,
}

/// A running exploration: the world, its strategy and its random streams.
///
/// [`Simulation::step`] runs SPEC 7's stages in order: plan, resolve, move, charge, sense, check.
pub struct Simulation {
    world: World,
    config: RunConfig,
    strategy: Box<dyn Strategy>,
    pipeline: Pipeline,
    motion_rng: ChaCha8Rng,
    strategy_rng: ChaCha8Rng,
    max_steps: u64,
    stall_steps: u64,
    end: Option<End>,
    times: StageTimes,
}

/// Wall time spent in each stage of the step pipeline (numbered as in SPEC 7), for profiling. Never
/// part of a report: it is the only thing about a run that is not determined by its configuration.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Stage 1: planning (the strategy).
    pub plan: Duration,
    /// Stages 2 and 3: congestion and conflicts, moves, energy.
    pub motion: Duration,
    /// Stage 4: sensing and the shared map's update.
    pub sense: Duration,
    /// Stage 5: the step counter and the end check.
    pub check: Duration,
}

impl std::ops::AddAssign for StageTimes {
    fn add_assign(&mut self, other: StageTimes) {
        self.plan += other.plan;
        self.motion += other.motion;
        self.sense += other.sense;
        self.check += other.check;
    }
}

impl StageTimes {
    /// Returns the total.
    pub fn total(&self) -> Duration {
        self.plan + self.motion + self.sense + self.check
    }

    /// Returns "planning 91.0%, motion 1.2%, sensing 2.3%, the rest 5.5%" style shares of the total.
    pub fn shares(&self) -> String {
        let t = self.total().as_secs_f64().max(1e-12);
        let pct = |d: Duration| 100.0 * d.as_secs_f64() / t;
        format!(
            "planning {:.1}%, motion {:.1}%, sensing {:.1}%, the rest {:.1}%",
            pct(self.plan),
            pct(self.motion),
            pct(self.sense),
            pct(self.check)
        )
    }
}

impl Simulation {
    /// Places the robots on `truth` as `config` says, senses once (time 0), and returns the simulation
    /// ready for its first step, with the strategy `config` names. Lengths must be in cells (`truth` has
    /// no resolution): for a map with one, resolve the configuration first ([`Config::resolve`]) and use
    /// [`Simulation::from_settings`].
    pub fn new(truth: Grid<Terrain>, config: &Config) -> Result<Self, SimError> {
        let settings = config.resolve(truth.len(), None)?;
        Self::from_settings(truth, &settings)
    }

    /// Like [`Simulation::new`], from a run's settings.
    pub fn from_settings(truth: Grid<Terrain>, settings: &RunConfig) -> Result<Self, SimError> {
        let strategy = strategy::from_config(settings);
        Self::with_strategy(truth, settings, strategy)
    }

    /// Like [`Simulation::from_settings`], with a strategy of the caller's.
    pub fn with_strategy(
        truth: Grid<Terrain>,
        config: &RunConfig,
        strategy: Box<dyn Strategy>,
    ) -> Result<Self, SimError> {
        let starts = start::place(&truth, config)?;
        let n = starts.len();
        let mut known = truth.same_size(Knowledge::Unknown);
        for &s in &starts {
            known[s] = Knowledge::Free;
        }
        let motion = &config.motion;
        let goal = Goal::new(&truth, &known, &starts, motion.corners());
        let cells = truth.len();
        let world = World {
            truth,
            known,
            robots: starts
                .iter()
                .map(|&start| RobotStats {
                    start,
                    moves: 0,
                    stays: 0,
                })
                .collect(),
            positions: starts,
            steps: 0,
            idle_steps: 0,
            goal,
            coverage: Coverage::new(cells),
        };
        let pipeline = Pipeline {
            sensor: Sensor::new(config.sensor.range.0, config.sensor.line_of_sight),
            resolver: Resolver::new(),
            rules: MotionRules {
                congestion: motion.congestion,
                congestion_distance: motion.congestion_distance,
                corners: motion.corners(),
            },
            plans: vec![Plan::default(); n],
            cursor: vec![0; n],
            since_plan: 0,
            wanted: Vec::with_capacity(n),
            next: Vec::with_capacity(n),
            moved: Vec::with_capacity(n),
        };
        let mut sim = Simulation {
            world,
            config: config.clone(),
            strategy,
            pipeline,
            motion_rng: rng_for(config.seed, Stream::Motion),
            strategy_rng: rng_for(config.seed, Stream::Strategy),
            max_steps: config.max_steps(),
            stall_steps: config.stall_steps(),
            end: None,
            times: StageTimes::default(),
        };
        sim.pipeline.sense_all(&mut sim.world);
        sim.world.note_progress();
        sim.end = sim.check();
        Ok(sim)
    }

    /// Returns the world as it is now.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Returns the run's settings: the configuration with its lengths in cells and the map-dependent
    /// defaults filled in.
    pub fn config(&self) -> &RunConfig {
        &self.config
    }

    /// Returns the plans of the last planning moment, one per robot.
    pub fn plans(&self) -> &[Plan] {
        &self.pipeline.plans
    }

    /// Returns how the run ended, or `None` while it goes on.
    pub fn end(&self) -> Option<End> {
        self.end
    }

    /// Advances one step (SPEC 7) unless the run has ended, and returns how it ended, if it has.
    pub fn step(&mut self) -> Option<End> {
        if self.end.is_some() {
            return self.end;
        }
        let p = &mut self.pipeline;
        let w = &mut self.world;
        let t0 = Instant::now();
        // 1. Every robot plans from the same snapshot.
        p.plan(
            w,
            &mut *self.strategy,
            &mut self.strategy_rng,
            self.config.schedule.replan_every,
        );
        let t1 = Instant::now();
        // 2. Congestion and conflicts are resolved; moves are applied.
        p.resolve(w, &mut self.motion_rng);
        let moved = p.apply_moves(w);
        // 3. Energy is charged.
        p.charge(w);
        let t2 = Instant::now();
        // 4. The robots that moved sense (the others see what they saw); the shared map is updated.
        p.sense_movers(w);
        let t3 = Instant::now();
        // 5. The step counter advances; the end is checked.
        w.steps += 1;
        w.idle_steps = if moved { 0 } else { w.idle_steps + 1 };
        w.note_progress();
        self.end = self.check();
        let t4 = Instant::now();
        let times = &mut self.times;
        times.plan += t1 - t0;
        times.motion += t2 - t1;
        times.sense += t3 - t2;
        times.check += t4 - t3;
        self.end
    }

    /// Returns the wall time spent so far in each stage of the step pipeline.
    pub fn stage_times(&self) -> StageTimes {
        self.times
    }

    /// Runs to the end and returns the report.
    pub fn run(&mut self) -> Report {
        self.run_observed(|_| {})
    }

    /// Runs to the end, calling `observe` with the world after the first sensing and after every step,
    /// and returns the report.
    pub fn run_observed(&mut self, mut observe: impl FnMut(&World)) -> Report {
        observe(&self.world);
        while self.end.is_none() {
            self.step();
            observe(&self.world);
        }
        self.report()
    }

    /// Returns the report of the run so far.
    pub fn report(&self) -> Report {
        let w = &self.world;
        let (mc, sc) = (self.config.motion.move_cost, self.config.motion.stay_cost);
        let robots: Vec<RobotReport> = w
            .robots
            .iter()
            .zip(&w.positions)
            .map(|(r, &pos)| {
                let (sx, sy) = w.truth.xy(r.start);
                let (ex, ey) = w.truth.xy(pos);
                RobotReport {
                    start: [sx, sy],
                    end: [ex, ey],
                    moves: r.moves,
                    stays: r.stays,
                    energy: r.energy(mc, sc),
                }
            })
            .collect();
        let end = self.end;
        Report {
            complete: end == Some(End::Complete),
            reason: end.and_then(End::reason),
            steps: w.steps,
            energy: robots.iter().map(|r| r.energy).sum(),
            moves: robots.iter().map(|r| r.moves).sum(),
            stays: robots.iter().map(|r| r.stays).sum(),
            explored_cells: w.known_cells(),
            goal_cells: w.goal.total(),
            goal_unknown: w.goal.remaining(),
            t50: w.coverage.t50,
            t90: w.coverage.t90,
            overlap: w.coverage.overlap(),
            percent_steps: w.coverage.percent_steps.clone(),
            robots,
            config: self.config.clone(),
        }
    }

    /// SPEC 8: complete, or out of steps, or stalled.
    fn check(&self) -> Option<End> {
        let w = &self.world;
        if w.goal.is_complete() {
            Some(End::Complete)
        } else if w.steps >= self.max_steps {
            Some(End::MaxSteps)
        } else if w.idle_steps >= self.stall_steps {
            Some(End::Stall)
        } else {
            None
        }
    }
}

impl Pipeline {
    /// Stage 1: every robot plans from the same snapshot (re-planning every `replan_every` steps), and
    /// says which cell it wants next.
    fn plan(
        &mut self,
        world: &World,
        strategy: &mut dyn Strategy,
        rng: &mut ChaCha8Rng,
        replan_every: u32,
    ) {
        if self.since_plan == 0 || self.since_plan >= replan_every {
            let view = TeamView {
                known: &world.known,
                positions: &world.positions,
                corners: self.rules.corners,
            };
            strategy.plan(&view, rng, &mut self.plans);
            self.cursor.fill(0);
            self.since_plan = 0;
        }
        self.since_plan += 1;
        self.wanted.clear();
        self.wanted.extend(
            world
                .positions
                .iter()
                .zip(&self.plans)
                .zip(&self.cursor)
                .map(|((&pos, plan), &k)| plan.path.get(k).copied().unwrap_or(pos)),
        );
    }

    /// Stage 2, first half: congestion and conflicts decide which wanted moves happen.
    fn resolve(&mut self, world: &World, rng: &mut ChaCha8Rng) {
        self.resolver.resolve(
            &world.truth,
            &world.positions,
            &self.wanted,
            self.rules,
            rng,
            &mut self.next,
        );
    }

    /// Stage 2, second half: moves are applied; returns true when any robot moved.
    fn apply_moves(&mut self, world: &mut World) -> bool {
        self.moved.clear();
        for (i, (pos, &next)) in world.positions.iter_mut().zip(&self.next).enumerate() {
            let moved = *pos != next;
            if moved {
                *pos = next;
                self.cursor[i] += 1;
            }
            self.moved.push(moved);
        }
        self.moved.contains(&true)
    }

    /// Stage 3: every robot pays for its step, moved or not.
    fn charge(&self, world: &mut World) {
        for (r, &moved) in world.robots.iter_mut().zip(&self.moved) {
            if moved {
                r.moves += 1;
            } else {
                r.stays += 1;
            }
        }
    }

    /// Stage 4: the robots that moved sense; the shared map is updated. (A robot that stayed would sense
    /// only what it already sensed from the same cell: the ground truth does not change.)
    fn sense_movers(&self, world: &mut World) {
        for r in 0..world.positions.len() {
            if self.moved[r] {
                self.sense(world, r);
            }
        }
    }

    /// Every robot senses (time 0).
    fn sense_all(&self, world: &mut World) {
        for r in 0..world.positions.len() {
            self.sense(world, r);
        }
    }

    fn sense(&self, world: &mut World, r: usize) {
        let World {
            truth,
            known,
            positions,
            goal,
            coverage,
            ..
        } = world;
        self.sensor.sense(truth, known, positions[r], |c, new| {
            if new {
                goal.record(c);
            }
            coverage.record(r, c);
        });
    }
}
