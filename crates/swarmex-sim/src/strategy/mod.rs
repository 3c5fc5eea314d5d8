//! Exploration strategies: the plug-ins that decide where every robot goes.
//!
//! A [`Strategy`] plans for the whole team at once from a [`TeamView`] (the shared map and every robot's
//! cell), writing one [`Plan`] per robot. Decentralised strategies such as [`TangJarvis`] loop over the
//! robots; assignment and auction methods use the joint view. Each strategy owns its scratch buffers.

mod tang_jarvis;

pub use tang_jarvis::{TangJarvis, TangJarvisParams};

use crate::config::{Config, StrategyKind};
use rand::RngCore;
use swarmex_grid::{Grid, Knowledge};

/// What a strategy sees when it plans: one shared map snapshot and every robot's cell.
#[derive(Clone, Copy, Debug)]
pub struct TeamView<'a> {
    /// The shared knowledge map.
    pub known: &'a Grid<Knowledge>,
    /// Each robot's cell index, robot 0 first.
    pub positions: &'a [usize],
    /// Whether diagonal moves may cut obstacle corners.
    pub corner_cutting: bool,
}

/// One robot's plan: where it is heading and the path there.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Plan {
    /// The cell the robot is heading for, or `None` when it means to stay.
    pub target: Option<usize>,
    /// The cells from the next step to the target, in order; empty to stay.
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

    /// Writes one plan per robot into `plans` (which has one entry per robot of `view`). `rng` is the
    /// strategy's own seeded stream, for strategies that make random choices.
    fn plan(&mut self, view: &TeamView<'_>, rng: &mut dyn RngCore, plans: &mut [Plan]);
}

/// Returns the strategy a configuration names, with that configuration's parameters.
pub fn from_config(config: &Config) -> Box<dyn Strategy> {
    match config.strategy {
        StrategyKind::TangJarvis => {
            Box::new(TangJarvis::new(TangJarvisParams::from_config(config)))
        }
    }
}
