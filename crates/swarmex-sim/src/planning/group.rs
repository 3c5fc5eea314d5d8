//! One group's planning: the robots it plans with, its window and map, and its strategy's plans.
//!
//! A group plans on a window of the grid: the rectangle of the cells its map knows and of the robots it
//! plans with, grown by a margin. Outside the known cells everything is unknown, so passable, and any
//! path between two cells of the window can be pulled into it (clamp every cell of the path to the
//! window: steps stay steps, none grows, a diagonal step that changes is no longer diagonal, and the
//! clamped cells land on the margin, which is unknown). Distances between cells of the window are then
//! those of the whole grid, and every cell a strategy may head for (an unknown cell next to a known one,
//! a frontier cell) lies in it; row-major order is kept, so ties break as on the whole grid. The
//! potential field remembers cells from plan to plan, so it plans on the whole grid.

use crate::comm::{Bounds, Heard, Network};
use crate::detour::Detours;
use crate::motion::MotionRules;
use crate::strategy::{OpenSides, OwnSensing, Plan, Strategy, TeamView};
use crate::window::Window;
use crate::world::World;
use rand::RngCore;
use std::ops::Range;
use swarmex_grid::{Grid, Knowledge};

/// How far beyond its robots a small team's first part of its window reaches, until its planning
/// says how far it needs. Each part that is not enough is followed by one `PART_GROWTH` times wider,
/// then the whole window.
pub(super) const FIRST_PART: usize = 48;
/// See [`FIRST_PART`].
const PART_GROWTH: usize = 4;

/// What the strategy asks of planning by groups.
#[derive(Clone, Copy, Debug)]
pub(super) struct Rules {
    /// How far windows reach beyond what a group knows; `None` for the whole grid.
    pub margin: Option<usize>,
    /// With `end = "base-knows"`: robots with nothing to explore walk to the base.
    pub homing: bool,
    /// The largest team the strategy may plan on a part of its window ([`Strategy::plan_in_part`]).
    pub in_part: usize,
}

/// What every task of a step reads.
pub(super) struct Context<'a> {
    /// The teams of the step's tasks, one after another.
    pub members: &'a [usize],
    pub world: &'a World,
    pub net: &'a Network,
    pub rules: Rules,
    pub motion: MotionRules,
    pub detection: bool,
}

/// One planning of a step: its team (a range of the step's list of members, sorted), the robot whose
/// map and records it plans from, and the one robot whose plan it keeps (`None`: the whole team's).
pub(super) struct Task {
    pub team: Range<usize>,
    pub observer: usize,
    pub keep: Option<usize>,
}

impl Task {
    /// The robot whose part margin the task reads and writes: one a task in a step.
    pub fn key(&self) -> usize {
        self.keep.unwrap_or(self.observer)
    }
}

/// What one task says: its robots' plans (by robot), whether each planned robot now waits on robots
/// it does not share with, the ages of the records it planned with (sum and number), and the part
/// margin its key robot starts with next time.
#[derive(Default)]
pub(super) struct Outcome {
    pub plans: Vec<(usize, Plan)>,
    pub waits: Vec<(usize, bool)>,
    pub ages: (u64, u64),
    pub margin: Option<(usize, usize)>,
}

/// What the tasks said, gathered in task order: the waits and record ages for the report, and each
/// robot's part margin (see [`Task::key`]).
#[derive(Default)]
pub(super) struct Said {
    pub waits: Vec<(usize, bool)>,
    pub ages: (u64, u64),
    pub part_margin: Vec<usize>,
}

impl Outcome {
    /// Writes the outcome's plans into `plans` (the plans they replace into `spare`, to be reused) and
    /// the rest into `said`, leaving it empty.
    pub fn deliver(&mut self, plans: &mut [Plan], said: &mut Said, spare: &mut Vec<Plan>) {
        for (id, mut plan) in self.plans.drain(..) {
            std::mem::swap(&mut plans[id], &mut plan);
            spare.push(plan);
        }
        said.waits.append(&mut self.waits);
        said.ages.0 += self.ages.0;
        said.ages.1 += self.ages.1;
        if let Some((robot, margin)) = self.margin.take() {
            said.part_margin[robot] = margin;
        }
        self.ages = (0, 0);
    }
}

/// The scratch of one group's planning: its window, map, robots and plans, kept between tasks.
pub(super) struct Group {
    /// The group's window: its map's cells are the window's.
    window: Window,
    known: Grid<Knowledge>,
    /// The group's robots (the team, then the others) as global cells, and what the group knows of
    /// the others: working (a robot) or failed (an obstacle).
    robots: Vec<(usize, usize, Heard)>,
    positions: Vec<usize>,
    ids: Vec<usize>,
    plans: Vec<Plan>,
    team: Vec<usize>,
    in_team: Vec<bool>,
    taken: Vec<bool>,
    /// With own maps: the detours from the strategy's plans (a wait that ages; heading home).
    detours: Detours,
    /// What the last task said, and plans to reuse.
    pub out: Outcome,
    pub spare: Vec<Plan>,
}

impl Default for Group {
    fn default() -> Self {
        Group {
            window: Window::whole(1, 1),
            known: Grid::new(1, 1, Knowledge::Unknown),
            robots: Vec::new(),
            positions: Vec::new(),
            ids: Vec::new(),
            plans: Vec::new(),
            team: Vec::new(),
            in_team: Vec::new(),
            taken: Vec::new(),
            detours: Detours::default(),
            out: Outcome::default(),
            spare: Vec::new(),
        }
    }
}

impl Group {
    /// Plans `task` into [`Group::out`], its key robot's first part `margin` cells beyond its robots.
    pub fn plan_task(
        &mut self,
        cx: &Context<'_>,
        task: &Task,
        margin: usize,
        strategy: &mut dyn Strategy,
        rng: &mut dyn RngCore,
    ) {
        self.start(cx.world, &cx.members[task.team.clone()]);
        self.gather(cx.world, Some((cx.net, task.observer)), cx.detection);
        self.plan_group(cx, task, margin, strategy, rng);
    }

    /// Plans the working robots `team` together from the shared map into [`Group::out`], on the whole
    /// grid (failures without own maps).
    pub fn plan_shared(
        &mut self,
        world: &World,
        detection: bool,
        team: &[usize],
        motion: MotionRules,
        strategy: &mut dyn Strategy,
        rng: &mut dyn RngCore,
    ) {
        self.start(world, team);
        self.gather(world, None, detection);
        self.window = Window::whole(world.truth.width(), world.truth.height());
        self.known.clone_from(&world.known);
        let rules = Rules {
            margin: None,
            homing: false,
            in_part: 0,
        };
        self.run(world, None, rules, strategy, rng, motion, None, None);
    }

    /// Sets the team, and sizes the marks to the world.
    fn start(&mut self, world: &World, team: &[usize]) {
        self.team.clear();
        self.team.extend_from_slice(team);
        self.in_team.resize(world.positions.len(), false);
        self.taken.resize(world.truth.len(), false);
    }

    /// Plans the gathered group of `task`: a small team first on parts of its window around the
    /// robots it plans with, starting `margin` cells beyond them, while the strategy can tell that a
    /// part gives the plans of the whole window; else on the whole window.
    fn plan_group(
        &mut self,
        cx: &Context<'_>,
        task: &Task,
        mut margin: usize,
        strategy: &mut dyn Strategy,
        rng: &mut dyn RngCore,
    ) {
        let (world, net, observer) = (cx.world, cx.net, task.observer);
        let whole = self.window_bounds(world, net, observer, cx.rules);
        if self.team.len() <= cx.rules.in_part {
            let mut around = Bounds::EMPTY;
            for &(_, cell, _) in &self.robots {
                let (x, y) = world.truth.xy(cell);
                around.include(x, y);
            }
            for _ in 0..2 {
                let part = around.grown(margin, whole);
                if part == whole {
                    break;
                }
                let open = OpenSides {
                    west: part.x0 > whole.x0,
                    north: part.y0 > whole.y0,
                    east: part.x1 < whole.x1,
                    south: part.y1 < whole.y1,
                };
                self.set_window(world, net, observer, part);
                let planned = self.run(
                    world,
                    Some(net),
                    cx.rules,
                    strategy,
                    rng,
                    cx.motion,
                    task.keep,
                    Some(open),
                );
                if planned {
                    // Enough: start a little narrower next time.
                    let next = (margin - margin / 8).max(FIRST_PART);
                    self.out.margin = Some((task.key(), next));
                    return;
                }
                margin = margin.saturating_mul(PART_GROWTH);
            }
            // The whole window was needed: try a part half as wide next time.
            self.out.margin = Some((task.key(), (margin / 2).max(FIRST_PART)));
        }
        self.set_window(world, net, observer, whole);
        let (rules, motion) = (cx.rules, cx.motion);
        self.run(
            world,
            Some(net),
            rules,
            strategy,
            rng,
            motion,
            task.keep,
            None,
        );
    }

    /// Lists the group's robots: the team at their cells, then the others it knows of at their
    /// recorded cells (one robot a cell; a record on a teammate's cell is stale). `records` is `None`
    /// under the shared map, where every robot is known where it is, and a failure to all with
    /// detection, to none without.
    fn gather(&mut self, world: &World, records: Option<(&Network, usize)>, detection: bool) {
        self.robots.clear();
        for &i in &self.team {
            self.in_team[i] = true;
            self.taken[world.positions[i]] = true;
            self.robots.push((i, world.positions[i], Heard::Working));
        }
        for k in 0..world.positions.len() {
            if self.in_team[k] {
                continue;
            }
            // The cell, what is known of the robot, and a record's age (none under the shared map).
            let (cell, heard, age) = match records {
                Some((net, observer)) => {
                    let r = net.records.get(observer, k);
                    let age = world.steps.saturating_sub(r.step);
                    if r.heard == Heard::Working && !net.record_ttl().allows(age) {
                        // Too old: it stands for no robot.
                        continue;
                    }
                    (r.cell, r.heard, Some(age))
                }
                None if world.robots[k].failed.is_some() && detection => {
                    (world.positions[k], Heard::Failed, None)
                }
                None => (world.positions[k], Heard::Working, None),
            };
            if heard != Heard::Never && !self.taken[cell] {
                self.taken[cell] = true;
                self.robots.push((k, cell, heard));
                if let (Heard::Working, Some(age)) = (heard, age) {
                    self.out.ages.0 += age;
                    self.out.ages.1 += 1;
                }
            }
        }
        for &(k, cell, _) in &self.robots {
            self.in_team[k] = false;
            self.taken[cell] = false;
        }
    }

    /// Returns the group's window: robot `observer`'s known cells and the group's robots (and the base,
    /// for robots that may head home), grown by the margin.
    fn window_bounds(&self, world: &World, net: &Network, observer: usize, rules: Rules) -> Bounds {
        let truth = &world.truth;
        let mut b = net.maps.bounds(observer);
        for &(_, cell, _) in &self.robots {
            let (x, y) = truth.xy(cell);
            b.include(x, y);
        }
        if let (true, Some((_, cell))) = (rules.homing, net.base()) {
            let (x, y) = truth.xy(cell);
            b.include(x, y);
        }
        let m = rules.margin.unwrap_or(usize::MAX / 2);
        let grid = Bounds {
            x0: 0,
            y0: 0,
            x1: truth.width() - 1,
            y1: truth.height() - 1,
        };
        b.grown(m, grid)
    }

    /// Makes `bounds` the group's window, and its map robot `observer`'s own map there.
    fn set_window(&mut self, world: &World, net: &Network, observer: usize, bounds: Bounds) {
        let truth = &world.truth;
        self.window = Window::of(bounds, truth.width());
        let (w, h) = self.window.size();
        if self.known.width() != w || self.known.height() != h {
            self.known = Grid::new(w, h, Knowledge::Unknown);
        }
        net.maps
            .expand_window(observer, truth, bounds, &mut self.known);
    }

    /// Plans the gathered group in its window and moves its plans, in grid cells, into the outcome
    /// (only robot `keep`'s, when given). With `part` (the window is a part of the group's, which goes on
    /// beyond those sides) returns false, writing nothing, when the strategy cannot tell that the part
    /// gives the plans of the whole or a detour would need the whole; else true.
    #[allow(clippy::too_many_arguments)]
    fn run(
        &mut self,
        world: &World,
        net: Option<&Network>,
        rules: Rules,
        strategy: &mut dyn Strategy,
        rng: &mut dyn RngCore,
        motion: MotionRules,
        keep: Option<usize>,
        part: Option<OpenSides>,
    ) -> bool {
        let team = self.team.len();
        if team == 0 {
            return true;
        }
        let window = self.window;
        self.positions.clear();
        self.ids.clear();
        for &(k, cell, heard) in &self.robots {
            let l = window.local(cell);
            if heard == Heard::Failed {
                self.known[l] = Knowledge::Obstacle;
            } else {
                // A robot stands there, so the cell is free.
                self.known[l] = Knowledge::Free;
                self.positions.push(l);
                self.ids.push(k);
            }
        }
        if self.plans.len() < team {
            self.plans.resize_with(team, Plan::default);
        }
        let view = TeamView {
            known: &self.known,
            positions: &self.positions,
            ids: &self.ids,
            corners: motion.corners,
            robots_share_cells: motion.share_cells,
            window,
            closed: None,
            own_sensing: world
                .coverage
                .own
                .as_ref()
                .map(|maps| OwnSensing { maps, window }),
        };
        match part {
            Some(open) => {
                if !strategy.plan_in_part(&view, rng, &mut self.plans[..team], open) {
                    return false;
                }
            }
            None => strategy.plan(&view, rng, &mut self.plans[..team]),
        }
        if let Some(net) = net {
            let plans = &mut self.plans[..team];
            // Robots beyond the team that stand for robots: those the team may wait on.
            let others = self.positions.len() > team;
            let ttl = net.record_ttl().finite();
            let planned = |id: usize| keep.is_none_or(|i| i == id);
            let waits_out = |id: usize, plan: &Plan| {
                let waited = net.waiting_since(id).map(|s| world.steps.saturating_sub(s));
                planned(id)
                    && plan.target.is_none()
                    && others
                    && ttl.is_some_and(|t| waited.is_some_and(|w| w >= t))
            };
            let base = net.base().filter(|_| rules.homing);
            let heads_home = |k: usize, id: usize, plan: &Plan| {
                base.is_some_and(|(node, cell)| {
                    let linked = match net.component_shares_map() {
                        true => net.links.component[id] == net.links.component[node],
                        false => net.links.neighbours[id].contains(&node),
                    };
                    let idle = plan.target.is_none() && window.global(view.positions[k]) != cell;
                    planned(id) && idle && !linked
                })
            };
            // A detour sweeps the whole window: on a part, plan on the whole instead.
            let detour = self
                .team
                .iter()
                .enumerate()
                .any(|(k, &id)| waits_out(id, &plans[k]) || heads_home(k, id, &plans[k]));
            if part.is_some() && detour {
                return false;
            }
            self.detours.new_view();
            for (k, &id) in self.team.iter().enumerate() {
                if waits_out(id, &plans[k]) {
                    let known = view.known;
                    self.detours
                        .head_for(&view, k, &mut plans[k], |c| known[c].is_unknown());
                }
            }
            if let Some((_, cell)) = base {
                let home = window.local(cell);
                for (k, &id) in self.team.iter().enumerate() {
                    if heads_home(k, id, &plans[k]) {
                        self.detours
                            .head_for(&view, k, &mut plans[k], |c| c == home);
                    }
                }
            }
            for (k, &id) in self.team.iter().enumerate() {
                if keep.is_none_or(|i| i == id) {
                    let waits = others && plans[k].target.is_none();
                    self.out.waits.push((id, waits));
                }
            }
        }
        for (k, &id) in self.team.iter().enumerate() {
            if keep.is_none_or(|i| i == id) {
                let plan = &mut self.plans[k];
                plan.target = plan.target.map(|c| window.global(c));
                plan.path.iter_mut().for_each(|c| *c = window.global(*c));
                let spare = self.spare.pop().unwrap_or_default();
                self.out.plans.push((id, std::mem::replace(plan, spare)));
            }
        }
        true
    }
}
