//! Stage 1 when the robots do not all plan from one shared map: with own maps (SPEC 11) each group of
//! robots that share plans from its map and its records of the others; with failures (SPEC 12) the
//! failed robots stay, and the others plan without them (detected: their cells known obstacles) or
//! with them (undetected: still robots, in the Others-Map).
//!
//! A group is a component of the links with relaying (`comm_hops = "multi"`) and links of unlimited
//! bandwidth: its robots hold one map and one set of records after the exchange, so it plans once.
//! Otherwise each robot plans with the robots it shares with (its direct links with `comm_hops = 1`, its
//! component with relaying), from its own map, and keeps its own plan. A base station is no robot: it
//! is in no team. A record older than `record_ttl` steps stands for no robot; the ages of the records
//! that do are counted for the report.
//!
//! Each such planning is a [`Task`], and one group's planning (`group.rs`) reads the world and the
//! network and writes only its own [`Outcome`], applied in the order of the tasks. A strategy whose
//! plans depend on the view alone ([`Needs::independent_plans`]) lets the tasks of a step run at once on
//! rayon's threads, each worker with its scratch and a strategy of its own; the plans are the same on
//! any number of threads.

mod group;

use crate::comm::Network;
use crate::config::{Hops, RunConfig};
use crate::motion::MotionRules;
use crate::strategy::{Needs, Plan, Strategy};
use crate::world::World;
use group::{Group, Outcome, Rules, Task};
use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::sync::Mutex;

/// Grids smaller than this plan their groups one after another: their plans take microseconds, less
/// than handing them to other threads costs.
const PARALLEL_CELLS: usize = 256 * 256;

/// Planning by groups: the tasks of a step, the scratch that plans them, and what they said.
pub(crate) struct GroupPlanner {
    rules: Rules,
    /// By robot: the margin of the part its planning starts with, from the part that was enough the
    /// last time. It decides only how much is swept.
    part_margin: Vec<usize>,
    tasks: Vec<Task>,
    /// The scratch of planning one after another, with the run's strategy.
    serial: Group,
    /// With a strategy whose plans depend on the view alone: the run's settings, to build one
    /// strategy a worker, and the workers, made as threads ask for them.
    spares: Option<RunConfig>,
    workers: Vec<Mutex<(Group, Box<dyn Strategy>)>>,
    /// The robots planned since the last [`GroupPlanner::take_waits`], each with whether it now waits
    /// on robots it does not share with.
    waits: Vec<(usize, bool)>,
    /// The ages of the records planned with since the last [`GroupPlanner::take_record_ages`]: their
    /// sum and number.
    ages: (u64, u64),
}

impl GroupPlanner {
    /// Returns the planner of a run with `config`'s strategy (its [`Needs`]: how far windows reach
    /// beyond what a group knows, the teams it plans on parts of windows, whether groups may plan at
    /// once); with `homing`, robots with nothing to explore head for the base.
    pub fn new(config: &RunConfig, homing: bool) -> Self {
        let needs: Needs = config.strategy.info().needs;
        GroupPlanner {
            rules: Rules {
                margin: needs.view_margin.map(|m| m.max(1)),
                homing,
                in_part: needs.plans_in_part,
            },
            part_margin: Vec::new(),
            tasks: Vec::new(),
            serial: Group::default(),
            spares: needs.independent_plans.then(|| config.clone()),
            workers: Vec::new(),
            waits: Vec::new(),
            ages: (0, 0),
        }
    }

    /// Returns the robots planned since the last call, each with whether it now waits on robots it
    /// does not share with (its strategy left it without a target while it plans with such robots).
    pub fn take_waits(&mut self) -> std::vec::Drain<'_, (usize, bool)> {
        self.waits.drain(..)
    }

    /// Returns the ages of the records planned with since the last call (their sum and number).
    pub fn take_record_ages(&mut self) -> (u64, u64) {
        std::mem::take(&mut self.ages)
    }

    /// Writes every robot's plan into `plans`: failed robots stay, the others plan by groups.
    pub fn plan(
        &mut self,
        world: &World,
        detection: bool,
        motion: MotionRules,
        strategy: &mut dyn Strategy,
        rng: &mut dyn RngCore,
        plans: &mut [Plan],
    ) {
        let n = world.positions.len();
        let working = world.working();
        for (plan, _) in plans.iter_mut().zip(&working).filter(|(_, &w)| !w) {
            plan.stay(false);
        }
        self.part_margin.resize(n, group::FIRST_PART);
        let Some(net) = &world.comm else {
            // One shared map, the whole grid: the working robots plan together.
            let team = (0..n).filter(|&i| working[i]).collect();
            let out = self
                .serial
                .plan_shared(world, detection, team, motion, strategy, rng);
            self.apply(out, plans);
            return;
        };
        self.list_tasks(net, &working);
        let context = group::Context {
            world,
            net,
            rules: self.rules,
            motion,
            detection,
        };
        let margins = &self.part_margin;
        let threads = rayon::current_num_threads();
        let parallel = self.spares.is_some()
            && threads > 1
            && self.tasks.len() > 1
            && world.truth.len() >= PARALLEL_CELLS;
        let outcomes: Vec<Outcome> = if parallel {
            let config = self.spares.as_ref().expect("checked");
            while self.workers.len() < threads {
                let strategy = crate::strategy::from_config(config);
                self.workers.push(Mutex::new((Group::default(), strategy)));
            }
            let workers = &self.workers;
            self.tasks
                .par_iter()
                .map(|task| {
                    let me = rayon::current_thread_index().unwrap_or(0) % workers.len();
                    let mut worker = workers[me].lock().unwrap_or_else(|e| e.into_inner());
                    let (group, strategy) = &mut *worker;
                    // The strategy draws nothing from it: its plans depend on the view alone.
                    let mut rng = ChaCha8Rng::seed_from_u64(0);
                    let margin = margins[task.key()];
                    group.plan_task(&context, task, margin, &mut **strategy, &mut rng)
                })
                .collect()
        } else {
            let serial = &mut self.serial;
            self.tasks
                .iter()
                .map(|task| {
                    let margin = margins[task.key()];
                    serial.plan_task(&context, task, margin, strategy, rng)
                })
                .collect()
        };
        for out in outcomes {
            self.apply(out, plans);
        }
    }

    /// Lists the step's tasks: one a group that plans once, else one a working robot, with the robots
    /// it shares with.
    fn list_tasks(&mut self, net: &Network, working: &[bool]) {
        let n = working.len();
        self.tasks.clear();
        let groups = net.links.groups();
        if net.component_shares_map() {
            for group in &groups {
                let team: Vec<usize> = group.iter().copied().filter(|&i| i < n).collect();
                if let Some(&observer) = team.first() {
                    self.tasks.push(Task {
                        team,
                        observer,
                        keep: None,
                    });
                }
            }
            return;
        }
        for i in (0..n).filter(|&i| working[i]) {
            let mut team = vec![i];
            match net.hops() {
                Hops::One => team.extend(&net.links.neighbours[i]),
                Hops::Multi => {
                    let c = net.links.component[i];
                    let group = groups.iter().find(|g| Some(g[0]) == c);
                    team.extend(group.into_iter().flatten().filter(|&&k| k != i));
                }
            }
            team.retain(|&k| k < n);
            team.sort_unstable();
            self.tasks.push(Task {
                team,
                observer: i,
                keep: Some(i),
            });
        }
    }

    /// Takes one task's plans, waits, record ages and part margin.
    fn apply(&mut self, out: Outcome, plans: &mut [Plan]) {
        for (id, plan) in out.plans {
            plans[id] = plan;
        }
        self.waits.extend(out.waits);
        self.ages.0 += out.ages.0;
        self.ages.1 += out.ages.1;
        if let Some((robot, margin)) = out.margin {
            self.part_margin[robot] = margin;
        }
    }
}
