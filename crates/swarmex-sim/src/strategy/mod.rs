//! Exploration strategies: the plug-ins that decide where every robot goes.
//!
//! A [`Strategy`] plans for a team at once from a [`TeamView`] (a map and the cells of the robots on it),
//! writing one [`Plan`] per robot of the team. Under the paper's shared map the team is every robot; with
//! own maps (SPEC 11) it is a group that shares, and the view also holds the other robots it has records
//! of: sources of the Others-Map and obstacles, without plans. Decentralised strategies such as [`TangJarvis`] loop over the
//! robots; assignment and auction methods use the joint view. Each strategy owns its scratch buffers.

mod burgard;
mod ebench;
mod ebench_cost;
mod frontier;
mod hungarian;
mod minpos;
mod mmpf;
mod nearest_frontier;
mod potential_field;
mod random_walk;
pub(crate) mod tang_jarvis;
mod voronoi;

/// Every strategy, in the order `compare` and the documentation list them. Adding a strategy: its
/// module, with its [`StrategyInfo`], and a line here.
pub static STRATEGIES: &[&StrategyInfo] = &[
    &tang_jarvis::INFO,
    &nearest_frontier::INFO,
    &minpos::INFO,
    &burgard::INFO,
    &hungarian::INFO,
    &voronoi::INFO,
    &potential_field::INFO,
    &random_walk::INFO,
    &mmpf::INFO,
    &ebench_cost::INFO,
];

pub use burgard::Burgard;
pub use ebench_cost::EbenchCost;
pub use frontier::frontier_cell;
pub(crate) use frontier::Fields;
pub use hungarian::Hungarian;
pub use minpos::MinPos;
pub use mmpf::Mmpf;
pub use nearest_frontier::NearestFrontier;
pub use potential_field::{PotentialField, PotentialFieldParams};
pub use random_walk::RandomWalk;
pub use tang_jarvis::{explain, Explanation, TangJarvis};
pub use voronoi::VoronoiFrontier;

use crate::audit::reference::ReferencePlan;
use crate::comm::OwnMaps;
use crate::config::RunConfig;
use crate::window::Window;
use rand::RngCore;
use swarmex_dt::{Mask, Node};
use swarmex_grid::{Corners, Grid, Knowledge};

/// What a strategy sees when it plans: one map snapshot and the cells of the robots on it.
///
/// The first robots of `positions`, one for each plan the strategy is given, are the team it plans for;
/// any after them are other robots the team knows of (at the cells it last heard of): they take part in
/// the DTs as robots do (sources of the Others-Map, blocked cells) but get no plan. Under the shared map
/// the team is every robot, robot 0 first, and there are no others.
#[derive(Clone, Copy, Debug)]
pub struct TeamView<'a> {
    /// The map the team plans from: the shared map, or the group's own.
    pub known: &'a Grid<Knowledge>,
    /// Each robot's cell index: the team first, then the others.
    pub positions: &'a [usize],
    /// Each robot's number in the whole team, in the same order (for strategies that remember per
    /// robot).
    pub ids: &'a [usize],
    /// The corner rule robots move by.
    pub corners: Corners,
    /// Whether robots may share cells (`robots_share_cells`): then no robot's cell is closed to the
    /// others' distance transforms and paths.
    pub robots_share_cells: bool,
    /// The part of the grid `known` covers: the whole grid, or a group's window (SPEC 11).
    pub window: Window,
    /// The cells the robots' configuration spaces close (SPEC 13's footprints: within a robot's radius
    /// of a known obstacle); `None` when every robot has radius 0.
    pub closed: Option<Closed<'a>>,
    /// The cells each robot sensed itself, when the run keeps them (Explore-Bench's per-robot maps).
    pub own_sensing: Option<OwnSensing<'a>>,
}

/// The configuration spaces of a team with footprints (SPEC 13): each space's closed cells, and each
/// robot's space. A closed cell that is known, no robot of that space is planned through; an unknown
/// one stays a target (a robot senses it from beside it).
#[derive(Clone, Copy, Debug)]
pub struct Closed<'a> {
    /// Each space's closed cells.
    pub cells: &'a [Grid<bool>],
    /// Each robot's space (an index into `cells`), `None` for a robot of radius 0.
    pub of_robot: &'a [Option<usize>],
}

impl<'a> Closed<'a> {
    /// The space every robot of the view shares (`Some(None)`: radius 0), or `None` when they differ.
    pub fn shared(&self) -> Option<Option<usize>> {
        let first = *self.of_robot.first()?;
        self.of_robot.iter().all(|&s| s == first).then_some(first)
    }

    /// Returns true when robot `robot`'s space closes cell `cell` of the view's map `known` to its paths
    /// (a known cell its radius does not fit).
    pub fn closes(&self, robot: usize, cell: usize, known: &Grid<Knowledge>) -> bool {
        let space = self.of_robot.get(robot).copied().flatten();
        space.is_some_and(|s| self.cells[s][cell] && !known[cell].is_unknown())
    }

    /// The spaces of the view's robots, each once, radius 0 first.
    pub fn spaces(&self) -> Vec<Option<usize>> {
        let mut spaces = self.of_robot.to_vec();
        spaces.sort();
        spaces.dedup();
        spaces
    }

    /// Builds into `mask` the map of `view` (every robot's cell blocked, into `robots`) with the known
    /// cells space `space` closes blocked too.
    pub fn mask(
        &self,
        view: &TeamView<'_>,
        space: Option<usize>,
        mask: &mut Mask,
        robots: &mut Vec<Node>,
    ) {
        team_mask(
            &TeamView {
                closed: None,
                ..*view
            },
            mask,
            robots,
        );
        if let Some(cells) = space.map(|s| &self.cells[s]) {
            let known = view.known;
            for c in (0..cells.len()).filter(|&c| cells[c] && !known[c].is_unknown()) {
                mask.block(c);
            }
        }
    }
}

/// Robot `i`'s mask: its own space's, with robots on several `spaces`, else the team's.
pub(crate) fn robot_mask<'m>(spaces: Option<&'m SpaceMasks>, team: &'m Mask, i: usize) -> &'m Mask {
    spaces.map_or(team, |s| s.of(i))
}

/// The masks of a team whose robots plan on different configuration spaces: one a space, and each
/// robot's.
#[derive(Default)]
pub(crate) struct SpaceMasks {
    masks: Vec<Mask>,
    /// Each robot's mask, an index into `masks`.
    of_robot: Vec<usize>,
    scratch: Vec<Node>,
}

impl SpaceMasks {
    /// Builds a mask for each space of `closed` on `view`.
    pub fn build(&mut self, view: &TeamView<'_>, closed: Closed<'_>) {
        let spaces = closed.spaces();
        self.masks.resize_with(spaces.len(), Mask::new);
        for (mask, &space) in self.masks.iter_mut().zip(&spaces) {
            closed.mask(view, space, mask, &mut self.scratch);
        }
        self.of_robot.clear();
        self.of_robot.extend(
            closed
                .of_robot
                .iter()
                .map(|s| spaces.iter().position(|t| t == s).expect("listed")),
        );
    }

    /// Robot `i`'s mask.
    pub fn of(&self, i: usize) -> &Mask {
        &self.masks[self.of_robot[i]]
    }

    /// The number of spaces (masks).
    pub fn count(&self) -> usize {
        self.masks.len()
    }

    /// Space `m`'s mask.
    pub fn mask(&self, m: usize) -> &Mask {
        &self.masks[m]
    }

    /// Robot `i`'s space (an index below [`SpaceMasks::count`]).
    pub fn space_of(&self, i: usize) -> usize {
        self.of_robot[i]
    }
}

/// The cells each robot sensed itself (not those it was told of), seen through a view whose map may be
/// a window of the grid.
#[derive(Clone, Copy, Debug)]
pub struct OwnSensing<'a> {
    /// Each robot's sensed cells, in grid cells.
    pub maps: &'a OwnMaps,
    /// The part of the grid the view's map covers.
    pub window: Window,
}

impl OwnSensing<'_> {
    /// Returns true when robot `id` (its number in the whole team) sensed the view's cell `cell`.
    pub fn sensed(&self, id: usize, cell: usize) -> bool {
        self.maps.knows(id, self.window.global(cell))
    }
}

impl TeamView<'_> {
    /// Returns true when robot `robot` may not be planned onto cell `cell`: its configuration space
    /// closes it (SPEC 13's footprints).
    pub fn closed_to(&self, robot: usize, cell: usize) -> bool {
        self.closed
            .is_some_and(|c| c.closes(robot, cell, self.known))
    }

    /// The robots' configuration spaces when they do not all share one: then each robot plans on its
    /// own ([`SpaceMasks`]).
    pub fn own_spaces(&self) -> Option<Closed<'_>> {
        self.closed.filter(|c| c.shared().is_none())
    }

    /// Returns `0, 1, ..., n - 1`: the ids of a view whose robots are the whole team in order.
    pub fn identity(n: usize) -> Vec<usize> {
        (0..n).collect()
    }
}

/// One robot's plan: where it is heading and the path there.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Plan {
    /// The cell the robot is heading for, or `None` when it means to stay.
    pub target: Option<usize>,
    /// The cells from the next step towards the target, in order; empty to stay. Planning strategies
    /// give the whole path, ending at the target; reactive ones (`potential-field`, `random-walk`) give
    /// the next step alone.
    pub path: Vec<usize>,
    /// True when the strategy's main rule found nothing and a fallback decided (for Tang-Jarvis: no unknown
    /// cell met the candidate conditions).
    pub fallback: bool,
}

impl Plan {
    /// Returns the cell the robot at `position` should step to next: the first cell of the path, or
    /// `position` itself to stay.
    pub fn next(&self, position: usize) -> usize {
        self.path.first().copied().unwrap_or(position)
    }

    /// Makes this a plan to stay, keeping the path's allocation.
    pub fn stay(&mut self, fallback: bool) {
        self.target = None;
        self.path.clear();
        self.fallback = fallback;
    }

    /// Heads for `goal` by the main rule with no path of the strategy's own: the run's path rule
    /// (`paths = "explore-bench"`) finds it.
    pub fn aim(&mut self, goal: usize) {
        self.target = Some(goal);
        self.path.clear();
        self.fallback = false;
    }
}

/// An exploration strategy: plans for the whole team from one shared snapshot.
pub trait Strategy: Send {
    /// Writes one plan per robot of the team into `plans`: `plans[i]` for the robot at
    /// `view.positions[i]`, for i below `plans.len()` (the robots after those are others, without plans).
    /// `rng` is the strategy's own seeded stream, for strategies that make random choices.
    fn plan(&mut self, view: &TeamView<'_>, rng: &mut dyn RngCore, plans: &mut [Plan]);

    /// Plans as [`Strategy::plan`] does on a view whose map is a part of the team's, which goes on
    /// beyond the `open` sides, and returns true when the plans are those the whole map gives; false
    /// (its plans unspecified) when the part may not be enough. Only strategies that declare
    /// [`Needs::plans_in_part`] are asked, for teams no larger; the rest keep the default, which is
    /// never enough.
    fn plan_in_part(
        &mut self,
        view: &TeamView<'_>,
        rng: &mut dyn RngCore,
        plans: &mut [Plan],
        open: OpenSides,
    ) -> bool {
        let _ = (view, rng, plans, open);
        false
    }
}

/// The sides of a view's map beyond which the team's map goes on (see [`Strategy::plan_in_part`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpenSides {
    /// Beyond the first column.
    pub west: bool,
    /// Beyond the first row.
    pub north: bool,
    /// Beyond the last column.
    pub east: bool,
    /// Beyond the last row.
    pub south: bool,
}

impl OpenSides {
    /// Returns how far a wave from `cell` of `map` may go and settle no cell of an open side: every such
    /// cell lies at least that many cells away (`u64::MAX` with no open side).
    pub fn reach<T>(&self, map: &Grid<T>, cell: usize) -> u64 {
        let (x, y) = map.xy(cell);
        let (w, h) = (map.width(), map.height());
        [
            (self.west, x),
            (self.north, y),
            (self.east, w - 1 - x),
            (self.south, h - 1 - y),
        ]
        .into_iter()
        .filter(|&(open, _)| open)
        .map(|(_, d)| d as u64)
        .min()
        .unwrap_or(u64::MAX)
    }
}

/// What a strategy declares about itself, in its own module: its name, how it is built from a run's
/// settings, the options it reads, and what the simulator must give it.
pub struct StrategyInfo {
    /// The command-line name (`tang-jarvis`).
    pub name: &'static str,
    /// Where it comes from, in a few words.
    pub source: &'static str,
    /// Builds the strategy from a run's settings.
    pub build: fn(&RunConfig) -> Box<dyn Strategy>,
    /// The strategy parameters it reads (keys of [`crate::config::OPTIONS`]).
    pub parameters: &'static [&'static str],
    /// What the simulator gives it beyond the map and the robots.
    pub needs: Needs,
    /// Whether it is one of Explore-Bench's planners: experiments that run it record Explore-Bench's
    /// metrics (`runs.csv`'s balance columns).
    pub explore_bench: bool,
    /// A literal reading of its rule, one robot at a time, which `check = true` holds its plans to on
    /// sampled steps under the shared map.
    pub reference: Option<ReferencePlanner>,
}

/// A literal reading of a strategy's rule: every robot's plan on a map (`known`), the robots at
/// `positions`, under a run's settings.
pub type ReferencePlanner = fn(&Grid<Knowledge>, &[usize], &RunConfig) -> Vec<ReferencePlan>;

/// What a strategy needs of the simulator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Needs {
    /// The cells each robot sensed itself ([`TeamView::own_sensing`]), kept whatever their size.
    pub own_sensing: bool,
    /// How far beyond the cells a team knows it looks when it plans on a window of the grid (own maps and
    /// failures; see the simulator's planning by groups); `None`: the whole grid (a strategy that
    /// remembers cells from plan to plan, or whose moves may reach any cell).
    pub view_margin: Option<usize>,
    /// The largest team that plans on a part of its window first ([`Strategy::plan_in_part`]); 0 for
    /// none.
    pub plans_in_part: usize,
    /// Whether its plans depend on the view alone: it draws no random numbers, and what it keeps from
    /// one plan to the next (scratch, kernels sized for a team) decides only how fast it plans. Groups
    /// may then plan at once, each on a strategy of its own.
    pub independent_plans: bool,
}

impl Needs {
    /// What a strategy on distance transforms and frontier cells needs: nothing more, and a window one
    /// cell beyond what its team knows.
    pub const WINDOW: Needs = Needs {
        own_sensing: false,
        view_margin: Some(1),
        plans_in_part: 0,
        independent_plans: true,
    };
}

/// Returns the strategy a run's settings name, with their parameters.
pub fn from_config(config: &RunConfig) -> Box<dyn Strategy> {
    (config.strategy.info().build)(config)
}

/// Builds `mask` from the view's shared map with every robot's cell blocked (none when robots share
/// cells), and lists each robot's node in `robots`, robot 0 first: the map every strategy's DTs run on.
pub(crate) fn team_mask(view: &TeamView<'_>, mask: &mut Mask, robots: &mut Vec<Node>) {
    if let Some(space) = view.closed.and_then(|c| c.shared().map(|s| (c, s))) {
        // Every robot on one configuration space: its closed cells blocked for all.
        let (closed, space) = space;
        return closed.mask(view, space, mask, robots);
    }
    mask.build(view.known, view.corners);
    robots.clear();
    if view.robots_share_cells {
        robots.extend(view.positions.iter().map(|&r| mask.node(r)));
    } else {
        robots.extend(view.positions.iter().map(|&r| mask.block(r)));
    }
}
