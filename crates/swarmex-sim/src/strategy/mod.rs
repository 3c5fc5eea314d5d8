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
mod tang_jarvis;
mod voronoi;

pub use burgard::Burgard;
pub use ebench_cost::EbenchCost;
pub use hungarian::Hungarian;
pub use minpos::MinPos;
pub use mmpf::Mmpf;
pub use nearest_frontier::NearestFrontier;
pub use potential_field::{PotentialField, PotentialFieldParams};
pub use random_walk::RandomWalk;
pub use tang_jarvis::{explain, Explanation, TangJarvis};
pub use voronoi::VoronoiFrontier;

use crate::comm::OwnMaps;
use crate::config::{RunConfig, StrategyKind};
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
    /// The cells each robot sensed itself, when the run keeps them (Explore-Bench's per-robot maps).
    pub own_sensing: Option<OwnSensing<'a>>,
}

/// The cells each robot sensed itself (not those it was told of), seen through a view whose map may be
/// a window of the grid.
#[derive(Clone, Copy, Debug)]
pub struct OwnSensing<'a> {
    /// Each robot's sensed cells, in grid cells.
    pub maps: &'a OwnMaps,
    /// The view's column 0 in the grid.
    pub x0: usize,
    /// The view's row 0 in the grid.
    pub y0: usize,
    /// The grid's width.
    pub grid_width: usize,
}

impl OwnSensing<'_> {
    /// Returns true when robot `id` (its number in the whole team) sensed cell `cell` of a view
    /// `view_width` cells wide.
    pub fn sensed(&self, id: usize, view_width: usize, cell: usize) -> bool {
        let (x, y) = (cell % view_width + self.x0, cell / view_width + self.y0);
        self.maps.knows(id, y * self.grid_width + x)
    }
}

impl TeamView<'_> {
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
}

/// An exploration strategy: plans for the whole team from one shared snapshot.
pub trait Strategy: Send {
    /// Returns the strategy's command-line name.
    fn name(&self) -> &'static str;

    /// Writes one plan per robot of the team into `plans`: `plans[i]` for the robot at
    /// `view.positions[i]`, for i below `plans.len()` (the robots after those are others, without plans).
    /// `rng` is the strategy's own seeded stream, for strategies that make random choices.
    fn plan(&mut self, view: &TeamView<'_>, rng: &mut dyn RngCore, plans: &mut [Plan]);
}

/// Returns the strategy a run's settings name, with their parameters.
pub fn from_config(config: &RunConfig) -> Box<dyn Strategy> {
    let params = &config.strategies;
    let min = params.min_frontier_size;
    let pf = &params.potential_field;
    match config.strategy {
        StrategyKind::TangJarvis => Box::new(TangJarvis::new(config.tang_jarvis)),
        StrategyKind::NearestFrontier => Box::new(NearestFrontier::new(min)),
        StrategyKind::Minpos => Box::new(MinPos::new(min)),
        StrategyKind::Burgard => Box::new(Burgard::new(
            params.burgard_beta,
            config.sensor.range.0,
            min,
        )),
        StrategyKind::Hungarian => Box::new(Hungarian::new(min)),
        StrategyKind::VoronoiFrontier => Box::new(VoronoiFrontier::new(min)),
        StrategyKind::PotentialField => Box::new(PotentialField::new(PotentialFieldParams {
            range: pf.range.0,
            obstacle_gain: pf.obstacle_gain,
            robot_gain: pf.robot_gain,
            memory: pf.memory,
            min_frontier_size: min,
        })),
        StrategyKind::RandomWalk => Box::new(RandomWalk::default()),
        StrategyKind::Mmpf => Box::new(Mmpf::new(params.mmpf.clone())),
        StrategyKind::EbenchCost => Box::new(EbenchCost::new(params.mmpf.cluster_distance)),
    }
}

/// Returns true when the run's strategy plans from the cells each robot sensed itself (`mmpf`, as
/// Explore-Bench's does), so that the run must keep them whatever their size.
pub fn needs_own_sensing(config: &RunConfig) -> bool {
    config.strategy == StrategyKind::Mmpf
}

/// Returns how far beyond the cells a team knows its strategy looks, in cells, when it plans on a window
/// of the grid (own maps and failures; see the simulator's planning by groups): 1 for the strategies
/// that work on distance transforms and frontier cells; `None`, the whole grid, for `potential-field`,
/// which remembers each robot's last cells from plan to plan, and for `mmpf`, whose descent may step
/// onto any cell.
pub fn view_margin(config: &RunConfig) -> Option<usize> {
    match config.strategy {
        StrategyKind::PotentialField | StrategyKind::Mmpf => None,
        _ => Some(1),
    }
}

/// Builds `mask` from the view's shared map with every robot's cell blocked (none when robots share
/// cells), and lists each robot's node in `robots`, robot 0 first: the map every strategy's DTs run on.
pub(crate) fn team_mask(view: &TeamView<'_>, mask: &mut Mask, robots: &mut Vec<Node>) {
    mask.build(view.known, view.corners);
    robots.clear();
    if view.robots_share_cells {
        robots.extend(view.positions.iter().map(|&r| mask.node(r)));
    } else {
        robots.extend(view.positions.iter().map(|&r| mask.block(r)));
    }
}
