//! The simulation: a [`World`], a [`Strategy`], and the step pipeline that advances them.

use crate::audit::{self, Audit, Violation};
use crate::comm::{Network, OwnMaps};
use crate::config::{Config, CoverageCells, EndRule, Failure, RunConfig, SensorShape};
use crate::course::Courses;
use crate::end::End;
use crate::footprint::Footprints;
use crate::goal::Goal;
use crate::motion::{MotionRules, Resolver};
use crate::paths::Walk;
use crate::pipeline::Pipeline;
use crate::planning::GroupPlanner;
use crate::report::{self, Report};
use crate::sensor::{Heading, TeamSensors};
use crate::start::{self, StartError};
use crate::strategy::{self, Explanation, Plan, Strategy, TeamView};
use crate::streams::{failure_draw, rng_for, Stream};
use crate::window::Window;
use crate::world::{Coverage, RobotStats, World};
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};
use swarmex_grid::{Grid, Knowledge, Terrain};

/// The most robot-cells (robots and base times map cells) a run with a finite `comm_bandwidth` keeps
/// learning steps for.
const MAX_BANDWIDTH_CELLS: usize = 1 << 28;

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

/// A running exploration: the world, its strategy and its random streams.
///
/// [`Simulation::step`] runs SPEC 7's stages in order: plan, resolve, move, charge, sense, check.
pub struct Simulation {
    world: World,
    config: RunConfig,
    strategy: Box<dyn Strategy>,
    /// Each robot's plan and how far along it it is.
    courses: Courses,
    pipeline: Pipeline,
    motion_rng: ChaCha8Rng,
    strategy_rng: ChaCha8Rng,
    max_steps: u64,
    stall_steps: u64,
    /// Whether robots may fail: listed failures or a rate.
    failing: bool,
    end: Option<End>,
    times: StageTimes,
    /// With `check = true`, the checker of every step, and what it found.
    audit: Option<Audit>,
    violation: Option<Violation>,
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
    /// Stage 5 and the rest: the step counter, the end test and, with `check = true`, the audit.
    pub rest: Duration,
}

impl std::ops::AddAssign for StageTimes {
    fn add_assign(&mut self, other: StageTimes) {
        self.plan += other.plan;
        self.motion += other.motion;
        self.sense += other.sense;
        self.rest += other.rest;
    }
}

impl StageTimes {
    /// Returns the total.
    pub fn total(&self) -> Duration {
        self.plan + self.motion + self.sense + self.rest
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
            pct(self.rest)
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

    /// Like [`Simulation::from_settings`], on a map that marks some of its cells unknown (true in
    /// `unmapped`, a grid of the truth's size; the truth holds them as obstacles): Explore-Bench's scan
    /// neither stops at them nor knows them, and they are no part of B.
    pub fn on_map(
        truth: Grid<Terrain>,
        unmapped: Grid<bool>,
        settings: &RunConfig,
    ) -> Result<Self, SimError> {
        let strategy = strategy::from_config(settings);
        Self::with_strategy_on_map(truth, Some(unmapped), settings, strategy)
    }

    /// Like [`Simulation::from_settings`], with a strategy of the caller's.
    pub fn with_strategy(
        truth: Grid<Terrain>,
        config: &RunConfig,
        strategy: Box<dyn Strategy>,
    ) -> Result<Self, SimError> {
        Self::with_strategy_on_map(truth, None, config, strategy)
    }

    /// Like [`Simulation::with_strategy`], on a map that may mark some of its cells unknown (see
    /// [`Simulation::on_map`]).
    pub fn with_strategy_on_map(
        truth: Grid<Terrain>,
        unmapped: Option<Grid<bool>>,
        config: &RunConfig,
        strategy: Box<dyn Strategy>,
    ) -> Result<Self, SimError> {
        let kinds = config.kinds();
        let kind_of = config.kind_of_robots();
        let radii: Vec<f64> = kind_of.iter().map(|&k| kinds[k].radius).collect();
        let footprints = Footprints::new(&truth, &radii);
        let starts = match &footprints {
            None => start::place(&truth, config)?,
            Some(f) => place_with_footprints(&truth, f, config)?,
        };
        let n = starts.len();
        let mut known = truth.same_size(Knowledge::Unknown);
        for &s in &starts {
            known[s] = Knowledge::Free;
        }
        let motion = &config.motion;
        let base = start::base_cell(&truth, config)?;
        if config.comm.bandwidth.finite().is_some()
            && (n + 1).saturating_mul(truth.len()) > MAX_BANDWIDTH_CELLS
        {
            return Err(SimError::Config(crate::config::ConfigError::OutOfRange {
                key: "comm_bandwidth",
                value: config.comm.bandwidth.to_string(),
                expected: format!(
                    "\"inf\" for {n} robots on a map of {} cells: a finite bandwidth keeps the step each \
                     robot learnt each cell, at most {MAX_BANDWIDTH_CELLS} robot-cells (1 GiB)",
                    truth.len()
                ),
            }));
        }
        // The disc and the square take the map's unknown cells as the obstacles the truth holds:
        // sensed, and part of B.
        let unsensed = unmapped
            .clone()
            .filter(|_| config.sensor.sensor_shape == SensorShape::ExploreBench);
        let goal = match (config.schedule.coverage_cells, &footprints) {
            (CoverageCells::Goal, None) => {
                Goal::new(&truth, &known, &starts, motion.corners(), unsensed.as_ref())
            }
            (CoverageCells::Goal, Some(f)) => {
                Goal::of_cells(f.goal_cells(&truth, &starts, motion.corners()), &known)
            }
            (CoverageCells::Mapped, _) => Goal::mapped(&known, unmapped.as_ref()),
        };
        let (cells, truth_width, truth_height) = (truth.len(), truth.width(), truth.height());
        let world = World {
            truth,
            known,
            robots: starts
                .iter()
                .map(|&start| RobotStats {
                    start,
                    moves: 0,
                    stays: 0,
                    failed: None,
                })
                .collect(),
            headings: vec![Heading::default(); n],
            positions: starts,
            steps: 0,
            idle_steps: 0,
            goal,
            coverage: Coverage::with_own(
                cells,
                Coverage::keeps_own(n, cells, config.strategy.info().needs.own_sensing)
                    .then(|| OwnMaps::new(n, truth_width, cells)),
            ),
            comm: config
                .comm
                .is_limited()
                .then(|| Network::new(&config.comm, config.seed, n, base, truth_width, cells)),
            failures: Vec::new(),
        };
        let mut sensors = TeamSensors::for_run(config, truth_width, truth_height);
        if let Some(unsensed) = unsensed {
            sensors = sensors.with_unmapped(unsensed);
        }
        let kinds = config.kinds();
        let speeds: Vec<u32> = config
            .kind_of_robots()
            .iter()
            .map(|&k| kinds[k].speed)
            .collect();
        let pipeline = Pipeline {
            sensors,
            max_speed: speeds.iter().copied().max().unwrap_or(1),
            speeds,
            moves_made: vec![0; n],
            footprints,
            scan_on_start: config.sensor.scan_on_start,
            resolver: Resolver::new(),
            rules: MotionRules {
                congestion: motion.congestion,
                congestion_distance: motion.congestion_distance,
                corners: motion.corners(),
                share_cells: motion.robots_share_cells,
            },
            walk: Walk::new(config.motion.paths, cells),
            wanted: Vec::with_capacity(n),
            next: Vec::with_capacity(n),
            moved: Vec::with_capacity(n),
            ids: TeamView::identity(n),
            groups: GroupPlanner::new(config, config.comm.end == EndRule::BaseKnows),
        };
        let mut sim = Simulation {
            world,
            config: config.clone(),
            strategy,
            courses: Courses::new(n),
            pipeline,
            motion_rng: rng_for(config.seed, Stream::Motion),
            strategy_rng: rng_for(config.seed, Stream::Strategy),
            max_steps: config.max_steps(),
            stall_steps: config.stall_steps(),
            failing: config.failure.any(),
            end: None,
            times: StageTimes::default(),
            audit: Audit::new(config),
            violation: None,
        };
        sim.pipeline.sense_all(&mut sim.world);
        sim.pipeline.exchange(&mut sim.world, 0);
        sim.world.note_progress();
        sim.end = sim.end_test();
        if sim.audit.is_some() {
            sim.failed_check(audit::state(&sim.world));
        }
        Ok(sim)
    }

    /// Returns the world as it is now.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Returns what a picture draws of each robot's sensor now (SPEC 13's field of view and beams);
    /// empty when every robot sees all around without beams.
    pub fn sensor_views(&self) -> Vec<Option<crate::sensor::SensorView>> {
        self.pipeline.sensors.views(&self.world)
    }

    /// Returns each robot's energy so far, at its kind's costs.
    pub fn energies(&self) -> Vec<f64> {
        let (kinds, kind_of) = (self.config.kinds(), self.config.kind_of_robots());
        let robots = self.world.robots.iter().zip(kind_of);
        robots
            .map(|(r, k)| r.energy(kinds[k].move_cost, kinds[k].stay_cost))
            .collect()
    }

    /// Returns the run's settings: the configuration with its lengths in cells and the map-dependent
    /// defaults filled in.
    pub fn config(&self) -> &RunConfig {
        &self.config
    }

    /// Returns the plans of the last planning moment, one per robot, their paths whole (what is still
    /// ahead of each robot is its course's [`Courses::remaining`]).
    pub fn plans(&self) -> &[Plan] {
        self.courses.plans()
    }

    /// Returns the robots' courses: each robot's target and the path still ahead of it.
    pub fn courses(&self) -> &Courses {
        &self.courses
    }

    /// Returns robot `robot`'s Self-Map, Others-Map and candidate cells on the shared map now, as the
    /// paper's figures draw them (every other robot's cell closed, SPEC 5), or `None` for a robot the team
    /// does not have.
    pub fn explain(&self, robot: usize) -> Option<Explanation> {
        let w = &self.world;
        if robot >= w.positions.len() {
            return None;
        }
        let view = TeamView {
            known: &w.known,
            positions: &w.positions,
            ids: &self.pipeline.ids,
            corners: self.pipeline.rules.corners,
            robots_share_cells: false,
            window: Window::whole(w.known.width(), w.known.height()),
            closed: None,
            own_sensing: None,
        };
        Some(strategy::explain(&view, robot))
    }

    /// With `check = true`: the rule of SPEC a step broke, which ended the run (`check-failed`).
    pub fn violation(&self) -> Option<&Violation> {
        self.violation.as_ref()
    }

    /// Ends the run on a violation found by the checker.
    fn failed_check(&mut self, found: Result<(), Violation>) {
        if let Err(v) = found {
            self.violation = Some(v);
            self.end = Some(End::CheckFailed);
        }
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
        let t0 = Instant::now();
        if let Some(a) = &mut self.audit {
            a.before(&self.world);
        }
        // 1. The robots that fail in this step stop (SPEC 12); every other robot plans.
        if self.failing && self.fail_robots() {
            self.end = Some(End::AllFailed);
            return self.end;
        }
        let p = &mut self.pipeline;
        let w = &mut self.world;
        let courses = &mut self.courses;
        p.plan(
            w,
            courses,
            &mut *self.strategy,
            &mut self.strategy_rng,
            &self.config,
        );
        if let Some(net) = &mut w.comm {
            let (sum, count) = p.groups.take_record_ages();
            net.note_record_ages(sum, count);
            for (r, waits) in p.groups.take_waits() {
                net.note_wait(r, waits, w.steps);
            }
        }
        let t1 = Instant::now();
        // 2. Congestion and conflicts are resolved; moves are applied. 4. The robots that moved sense
        //    (the others see what they saw); the shared map is updated. A team with robots faster
        //    than a cell a step does both once a sub-step (SPEC 13), its fastest robots' moves last.
        let (mut moved, mut sensing) = (false, Duration::ZERO);
        for sub in 0..p.max_speed {
            if sub > 0 {
                p.want(w, courses, sub);
            }
            p.hold_wide_robots(w);
            p.resolve(w, &mut self.motion_rng);
            moved |= p.apply_moves(w, courses);
            let t = Instant::now();
            p.sense_movers(w);
            p.touch_obstacles(w);
            sensing += t.elapsed();
        }
        // 3. Energy is charged.
        p.charge(w);
        let t2 = Instant::now();
        // 4. With own maps, the robots that share exchange maps and positions.
        p.exchange(w, w.steps + 1);
        let t3 = Instant::now();
        // 5. The step counter advances; the end is checked.
        w.steps += 1;
        w.idle_steps = if moved { 0 } else { w.idle_steps + 1 };
        w.note_progress();
        self.end = self.end_test();
        // 6. With `check = true`, the step is held to SPEC's rules (`audit`).
        if let Some(a) = &self.audit {
            let (plans, planned) = (self.courses.plans(), self.courses.just_planned());
            let found = a.after(&self.world, plans, planned, &self.config);
            self.failed_check(found);
        }
        let t4 = Instant::now();
        let times = &mut self.times;
        times.plan += t1 - t0;
        times.motion += (t2 - t1).saturating_sub(sensing);
        times.sense += t3 - t2 + sensing;
        times.rest += t4 - t3;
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
        let mut report = report::build(&self.world, &self.config, self.end, self.failing);
        report.violation = self.violation.as_ref().map(|v| v.to_string());
        report
    }

    /// The failures at the start of the next step (SPEC 12): the robots listed for it and those the
    /// rate fails stop for good; R and B are recomputed from the working robots (failed cells are
    /// obstacles) and, with own maps, so is the union of their maps. Returns true when every robot has
    /// failed.
    fn fail_robots(&mut self) -> bool {
        let w = &mut self.world;
        let step = w.steps + 1;
        let failure = &self.config.failure;
        let mut any = false;
        for r in 0..w.positions.len() {
            if w.robots[r].failed.is_some() {
                continue;
            }
            let listed = failure
                .failures
                .0
                .iter()
                .any(|f| f.robot == r && f.step == step);
            let drawn = failure.failure_rate > 0.0
                && failure_draw(self.config.seed, r, step) < failure.failure_rate;
            if listed || drawn {
                w.robots[r].failed = Some(step);
                w.failures.push(Failure { robot: r, step });
                if let (Some(net), true) = (&mut w.comm, failure.failure_detection) {
                    net.detect_failure(r, w.positions[r], step);
                }
                any = true;
            }
        }
        if !any {
            return false;
        }
        let working = w.working();
        if !working.contains(&true) {
            return true;
        }
        if let Some(net) = &mut w.comm {
            net.relink(&working);
            net.union_known(&w.truth, &working, &mut w.known);
        }
        let mut truth = w.truth.clone();
        let mut alive = Vec::new();
        for (r, &pos) in w.positions.iter().enumerate() {
            if working[r] {
                alive.push(pos);
            } else {
                truth[pos] = Terrain::Obstacle;
            }
        }
        w.goal = match self.config.schedule.coverage_cells {
            CoverageCells::Goal => Goal::new(
                &truth,
                &w.known,
                &alive,
                self.config.motion.corners(),
                self.pipeline.sensors.unmapped(),
            ),
            // Every mapped cell stays to be known, whoever failed.
            CoverageCells::Mapped => w.goal.recounted(&w.known),
        };
        if let Some(net) = &mut w.comm {
            net.set_goal(&w.goal, w.truth.len(), &working, w.steps);
        }
        false
    }

    /// SPEC 8: complete (all of R and B known, or `stop_coverage` of it; with `end = "base-knows"`, all
    /// of it known to the base), or out of steps, or stalled.
    fn end_test(&self) -> Option<End> {
        let w = &self.world;
        let complete = match self.config.comm.end {
            EndRule::TeamKnows => w.goal.is_complete(),
            EndRule::BaseKnows => w.comm.as_ref().is_some_and(Network::base_knows_all),
        };
        if complete {
            Some(End::Complete)
        } else if self.config.comm.end == EndRule::TeamKnows
            && w.goal.reaches(self.config.schedule.stop_coverage)
        {
            Some(End::Coverage)
        } else if w.steps >= self.max_steps {
            Some(End::MaxSteps)
        } else if w.idle_steps >= self.stall_steps {
            Some(End::Stall)
        } else {
            None
        }
    }
}

/// Places the starts of a team with footprints: on the cells its widest robot fits (the truth with
/// the cells its radius closes taken as obstacles), fixed starts each checked against its own robot.
fn place_with_footprints(
    truth: &Grid<Terrain>,
    footprints: &Footprints,
    config: &RunConfig,
) -> Result<Vec<usize>, StartError> {
    let widest = footprints.radius(footprints.spaces.len() - 1);
    if config.start.mode == crate::config::StartMode::Fixed {
        let starts = start::place(truth, config)?;
        for (index, &c) in starts.iter().enumerate() {
            if footprints.of(index).is_some_and(|s| !s.fits(c)) {
                let (x, y) = truth.xy(c);
                let radius = footprints.of_robot[index].map_or(0.0, |s| footprints.radius(s));
                return Err(StartError::FixedNoRoom {
                    index,
                    cell: [x, y],
                    radius,
                });
            }
        }
        return Ok(starts);
    }
    let room = footprints.start_truth();
    if room.cells().iter().all(|&t| t != Terrain::Free) {
        return Err(StartError::NoRoom { radius: widest });
    }
    start::place(room, config)
}
