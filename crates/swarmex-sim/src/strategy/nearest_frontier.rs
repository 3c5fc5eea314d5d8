//! `nearest-frontier`: Yamauchi, "Frontier-based exploration using multiple robots", Agents 1998.
//!
//! Rule: each robot heads for its nearest reachable frontier cell (path distance on its Self-Map,
//! smallest cell index on a tie), with no coordination: robots may pick the same cell. A robot with no
//! reachable frontier stays.
//!
//! Parameter: `min_frontier_size` (default 1), the smallest frontier cluster that counts.

use super::frontier::{Fields, Frontier};
use super::{Needs, Plan, Strategy, StrategyInfo, TeamView};
use rand::RngCore;

/// Yamauchi's nearest-frontier exploration.
pub struct NearestFrontier {
    min_size: usize,
    frontier: Frontier,
    fields: Fields,
}

impl NearestFrontier {
    /// Returns the strategy, counting frontier clusters of at least `min_size` cells.
    pub fn new(min_size: usize) -> Self {
        NearestFrontier {
            min_size,
            frontier: Frontier::default(),
            fields: Fields::one_at_a_time(),
        }
    }
}

/// Yamauchi's frontier exploration, every robot on its own.
pub const INFO: StrategyInfo = StrategyInfo {
    name: "nearest-frontier",
    source: "Yamauchi 1998",
    build: |c| Box::new(NearestFrontier::new(c.strategies.min_frontier_size)),
    parameters: &["min_frontier_size"],
    needs: Needs::WINDOW,
    explore_bench: false,
    reference: None,
};

impl Strategy for NearestFrontier {
    fn plan(&mut self, view: &TeamView<'_>, _rng: &mut dyn RngCore, plans: &mut [Plan]) {
        self.frontier.find(view.known, self.min_size);
        self.fields.mask_only(view);
        let member = &self.frontier.member;
        for (i, plan) in plans.iter_mut().enumerate() {
            // Only the nearest frontier cell matters: each robot's DT stops where it finds one.
            match self.fields.nearest_until(i, |c| member[c]) {
                Some(goal) => self.fields.head_for(i, goal, plan),
                None => plan.stay(true),
            }
        }
    }
}
