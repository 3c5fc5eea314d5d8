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
//! A group plans on a window of the grid: the rectangle of the cells its map knows and of the robots it
//! plans with, grown by a margin. Outside the known cells everything is unknown, so passable, and any
//! path between two cells of the window can be pulled into it (clamp every cell of the path to the
//! window: steps stay steps, none grows, a diagonal step that changes is no longer diagonal, and the
//! clamped cells land on the margin, which is unknown). Distances between cells of the window are then
//! those of the whole grid, and every cell a strategy may head for (an unknown cell next to a known one,
//! a frontier cell) lies in it; row-major order is kept, so ties break as on the whole grid. The
//! potential field remembers cells from plan to plan, so it plans on the whole grid.

use crate::comm::{Bounds, Heard, Network};
use crate::config::Hops;
use crate::detour::Detours;
use crate::motion::MotionRules;
use crate::strategy::{OpenSides, OwnSensing, Plan, Strategy, TeamView};
use crate::window::Window;
use crate::world::World;
use rand::RngCore;
use swarmex_grid::{Grid, Knowledge};

/// How far beyond its robots a small team's first part of its window reaches, until its planning
/// says how far it needs. Each part that is not enough is followed by one `PART_GROWTH` times wider,
/// then the whole window.
const FIRST_PART: usize = 48;
/// See [`FIRST_PART`].
const PART_GROWTH: usize = 4;

/// The scratch of planning by groups: one group's window, robots and plans at a time.
pub(crate) struct GroupPlanner {
    /// How far windows reach beyond what a group knows; `None` for the whole grid.
    margin: Option<usize>,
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
    /// With `end = "base-knows"`: robots with nothing to explore walk to the base.
    homing: bool,
    /// The largest team the strategy may plan on a part of its window ([`Strategy::plan_in_part`]).
    in_part: usize,
    /// By robot: the margin of the part its team's planning starts with (`usize::MAX`: the whole
    /// window), from the part that was enough the last time. It decides only how much is swept.
    part_margin: Vec<usize>,
    /// The robots planned since the last [`GroupPlanner::take_waits`], each with whether it now waits
    /// on robots it does not share with.
    waits: Vec<(usize, bool)>,
    /// The ages of the records planned with since the last [`GroupPlanner::take_record_ages`]: their
    /// sum and number.
    ages: (u64, u64),
}

impl GroupPlanner {
    /// Returns a planner whose windows reach `margin` cells beyond what a group knows (at least 1), or
    /// cover the whole grid (`None`); with `homing`, robots with nothing to explore head for the base.
    pub fn new(margin: Option<usize>, homing: bool, in_part: usize) -> Self {
        GroupPlanner {
            margin: margin.map(|m| m.max(1)),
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
            homing,
            in_part,
            part_margin: Vec::new(),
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
        rules: MotionRules,
        strategy: &mut dyn Strategy,
        rng: &mut dyn RngCore,
        plans: &mut [Plan],
    ) {
        let n = world.positions.len();
        let working = world.working();
        for (plan, _) in plans.iter_mut().zip(&working).filter(|(_, &w)| !w) {
            plan.stay(false);
        }
        self.in_team.resize(n, false);
        self.taken.resize(world.truth.len(), false);
        let Some(net) = &world.comm else {
            // One shared map, the whole grid: the working robots plan together.
            self.team.clear();
            self.team.extend((0..n).filter(|&i| working[i]));
            self.gather(world, None, detection);
            self.window = Window::whole(world.truth.width(), world.truth.height());
            self.known.clone_from(&world.known);
            self.run(world, None, strategy, rng, rules, plans, None, None);
            return;
        };
        let groups = net.links.groups();
        if net.component_shares_map() {
            for group in &groups {
                self.team.clear();
                self.team.extend(group.iter().filter(|&&i| i < n));
                let Some(&observer) = self.team.first() else {
                    continue;
                };
                self.gather(world, Some((net, observer)), detection);
                self.plan_group(world, net, observer, strategy, rng, rules, plans, None);
            }
            return;
        }
        for i in (0..n).filter(|&i| working[i]) {
            self.team.clear();
            self.team.push(i);
            match net.hops() {
                Hops::One => self.team.extend(&net.links.neighbours[i]),
                Hops::Multi => {
                    let c = net.links.component[i];
                    let group = groups.iter().find(|g| Some(g[0]) == c);
                    self.team
                        .extend(group.into_iter().flatten().filter(|&&k| k != i));
                }
            }
            self.team.retain(|&k| k < n);
            self.team.sort_unstable();
            self.gather(world, Some((net, i)), detection);
            self.plan_group(world, net, i, strategy, rng, rules, plans, Some(i));
        }
    }

    /// Plans the gathered group from robot `observer`'s map (only robot `keep`'s plan, when given): a
    /// small team first on parts of its window around the robots it plans with, while the strategy can
    /// tell that a part gives the plans of the whole window; else on the whole window.
    #[allow(clippy::too_many_arguments)]
    fn plan_group(
        &mut self,
        world: &World,
        net: &Network,
        observer: usize,
        strategy: &mut dyn Strategy,
        rng: &mut dyn RngCore,
        rules: MotionRules,
        plans: &mut [Plan],
        keep: Option<usize>,
    ) {
        let whole = self.window_bounds(world, net, observer);
        if self.team.len() <= self.in_part {
            let mut around = Bounds::EMPTY;
            for &(_, cell, _) in &self.robots {
                let (x, y) = world.truth.xy(cell);
                around.include(x, y);
            }
            let first = self.team[0];
            self.part_margin.resize(world.positions.len(), FIRST_PART);
            let mut margin = self.part_margin[first];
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
                if self.run(
                    world,
                    Some(net),
                    strategy,
                    rng,
                    rules,
                    plans,
                    keep,
                    Some(open),
                ) {
                    // Enough: start a little narrower next time.
                    self.part_margin[first] = (margin - margin / 8).max(FIRST_PART);
                    return;
                }
                margin = margin.saturating_mul(PART_GROWTH);
            }
            // The whole window was needed: try a part half as wide next time.
            self.part_margin[first] = (margin / 2).max(FIRST_PART);
        }
        self.set_window(world, net, observer, whole);
        self.run(world, Some(net), strategy, rng, rules, plans, keep, None);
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
                    self.ages.0 += age;
                    self.ages.1 += 1;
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
    fn window_bounds(&self, world: &World, net: &Network, observer: usize) -> Bounds {
        let truth = &world.truth;
        let mut b = net.maps.bounds(observer);
        for &(_, cell, _) in &self.robots {
            let (x, y) = truth.xy(cell);
            b.include(x, y);
        }
        if let (true, Some((_, cell))) = (self.homing, net.base()) {
            let (x, y) = truth.xy(cell);
            b.include(x, y);
        }
        let m = self.margin.unwrap_or(usize::MAX / 2);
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

    /// Plans the gathered group in its window and moves its plans, in grid cells, into `plans` (only
    /// robot `keep`'s, when given). With `part` (the window is a part of the group's, which goes on
    /// beyond those sides) returns false, writing nothing, when the strategy cannot tell that the part
    /// gives the plans of the whole or a detour would need the whole; else true.
    #[allow(clippy::too_many_arguments)]
    fn run(
        &mut self,
        world: &World,
        net: Option<&Network>,
        strategy: &mut dyn Strategy,
        rng: &mut dyn RngCore,
        rules: MotionRules,
        plans: &mut [Plan],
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
            corners: rules.corners,
            robots_share_cells: rules.share_cells,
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
            let base = net.base().filter(|_| self.homing);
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
                    self.waits.push((id, others && plans[k].target.is_none()));
                }
            }
        }
        for (k, &id) in self.team.iter().enumerate() {
            if keep.is_none_or(|i| i == id) {
                let plan = &mut self.plans[k];
                plan.target = plan.target.map(|c| window.global(c));
                plan.path.iter_mut().for_each(|c| *c = window.global(*c));
                std::mem::swap(&mut plans[id], plan);
            }
        }
        true
    }
}
