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
use group::{Group, Outcome, Rules, Said, Task};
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
    tasks: Vec<Task>,
    /// The tasks' teams, one after another.
    members: Vec<usize>,
    /// The scratch of planning one after another, with the run's strategy.
    serial: Group,
    /// With a strategy whose plans depend on the view alone: the run's settings, to build one
    /// strategy a worker, and the workers, made as threads ask for them.
    spares: Option<RunConfig>,
    workers: Vec<Mutex<(Group, Box<dyn Strategy>)>>,
    /// The waits and record ages since they were last taken, and the part margins.
    said: Said,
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
            tasks: Vec::new(),
            members: Vec::new(),
            serial: Group::default(),
            spares: needs.independent_plans.then(|| config.clone()),
            workers: Vec::new(),
            said: Said::default(),
        }
    }

    /// Returns the robots planned since the last call, each with whether it now waits on robots it
    /// does not share with (its strategy left it without a target while it plans with such robots).
    pub fn take_waits(&mut self) -> std::vec::Drain<'_, (usize, bool)> {
        self.said.waits.drain(..)
    }

    /// Returns the ages of the records planned with since the last call (their sum and number).
    pub fn take_record_ages(&mut self) -> (u64, u64) {
        std::mem::take(&mut self.said.ages)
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
        self.said.part_margin.resize(n, group::FIRST_PART);
        let Some(net) = &world.comm else {
            // One shared map, the whole grid: the working robots plan together.
            self.members.clear();
            self.members.extend((0..n).filter(|&i| working[i]));
            let serial = &mut self.serial;
            serial.plan_shared(world, detection, &self.members, motion, strategy, rng);
            serial.out.deliver(plans, &mut self.said, &mut serial.spare);
            return;
        };
        self.list_tasks(net, &working);
        let context = group::Context {
            members: &self.members,
            world,
            net,
            rules: self.rules,
            motion,
            detection,
        };
        let threads = rayon::current_num_threads();
        let parallel = self.spares.is_some()
            && threads > 1
            && self.tasks.len() > 1
            && world.truth.len() >= PARALLEL_CELLS;
        if !parallel {
            let serial = &mut self.serial;
            for task in &self.tasks {
                let margin = self.said.part_margin[task.key()];
                serial.plan_task(&context, task, margin, strategy, rng);
                serial.out.deliver(plans, &mut self.said, &mut serial.spare);
            }
            return;
        }
        let config = self.spares.as_ref().expect("checked");
        while self.workers.len() < threads {
            let strategy = crate::strategy::from_config(config);
            self.workers.push(Mutex::new((Group::default(), strategy)));
        }
        let (workers, margins) = (&self.workers, &self.said.part_margin);
        let outcomes: Vec<Outcome> = self
            .tasks
            .par_iter()
            .map(|task| {
                let me = rayon::current_thread_index().unwrap_or(0) % workers.len();
                let mut worker = workers[me].lock().unwrap_or_else(|e| e.into_inner());
                let (group, strategy) = &mut *worker;
                // The strategy draws nothing from it: its plans depend on the view alone.
                let mut rng = ChaCha8Rng::seed_from_u64(0);
                let margin = margins[task.key()];
                group.plan_task(&context, task, margin, &mut **strategy, &mut rng);
                std::mem::take(&mut group.out)
            })
            .collect();
        for mut out in outcomes {
            out.deliver(plans, &mut self.said, &mut self.serial.spare);
        }
    }

    /// Lists the step's tasks: one a group that plans once, else one a working robot, with the robots
    /// it shares with.
    fn list_tasks(&mut self, net: &Network, working: &[bool]) {
        let n = working.len();
        self.tasks.clear();
        self.members.clear();
        let groups = net.links.groups();
        if net.component_shares_map() {
            for group in &groups {
                let from = self.members.len();
                self.members
                    .extend(group.iter().copied().filter(|&i| i < n));
                if let Some(&observer) = self.members.get(from) {
                    self.tasks.push(Task {
                        team: from..self.members.len(),
                        observer,
                        keep: None,
                    });
                }
            }
            return;
        }
        for i in (0..n).filter(|&i| working[i]) {
            let from = self.members.len();
            self.members.push(i);
            // The robots it shares with (the base, numbered after the robots, is none).
            match net.hops() {
                Hops::One => {
                    let linked = net.links.neighbours[i].iter().copied();
                    self.members.extend(linked.filter(|&k| k < n));
                }
                Hops::Multi => {
                    let c = net.links.component[i];
                    let group = groups.iter().find(|g| Some(g[0]) == c);
                    let others = group.into_iter().flatten().copied();
                    self.members.extend(others.filter(|&k| k != i && k < n));
                }
            }
            self.members[from..].sort_unstable();
            self.tasks.push(Task {
                team: from..self.members.len(),
                observer: i,
                keep: Some(i),
            });
        }
    }
}
