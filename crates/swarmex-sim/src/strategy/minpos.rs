//! `minpos`: Bautin, Simonin & Charpillet, "MinPos: a novel frontier allocation algorithm for
//! multi-robot exploration", ICIRA 2012.
//!
//! Rule: for frontier cell f and robot i, the rank P_if is the number of other robots strictly nearer to
//! f (path distance). Robot i takes the frontier cell of smallest rank, then smallest own distance, then
//! smallest index. So a robot leaves a frontier to a nearer teammate and takes one where it ranks first.
//! A robot with no reachable frontier stays.
//!
//! Parameter: `min_frontier_size` (default 1).

use super::frontier::{Fields, Frontier};
use super::{Needs, Plan, Strategy, StrategyInfo, TeamView};
use rand::RngCore;
use swarmex_dt::Dist;

/// MinPos frontier allocation.
pub struct MinPos {
    min_size: usize,
    frontier: Frontier,
    fields: Fields,
    dists: Vec<Dist>,
}

impl MinPos {
    /// Returns the strategy, counting frontier clusters of at least `min_size` cells.
    pub fn new(min_size: usize) -> Self {
        MinPos {
            min_size,
            frontier: Frontier::default(),
            fields: Fields::default(),
            dists: Vec::new(),
        }
    }
}

/// MinPos's frontier allocation.
pub const INFO: StrategyInfo = StrategyInfo {
    name: "minpos",
    source: "Bautin, Simonin & Charpillet 2012",
    build: |c| Box::new(MinPos::new(c.strategies.min_frontier_size)),
    parameters: &["min_frontier_size"],
    needs: Needs::WINDOW,
    explore_bench: false,
    reference: None,
};

impl Strategy for MinPos {
    fn plan(&mut self, view: &TeamView<'_>, _rng: &mut dyn RngCore, plans: &mut [Plan]) {
        self.frontier.find(view.known, self.min_size);
        self.fields.compute_covering(view, &self.frontier);
        let n = view.positions.len();
        for (i, plan) in plans.iter_mut().enumerate() {
            let mut best: Option<(usize, Dist, usize)> = None;
            for &f in &self.frontier.cells {
                let own = self.fields.dist(i, f);
                if !own.is_reachable() || own == Dist::ZERO {
                    continue;
                }
                self.dists.clear();
                self.dists.extend((0..n).map(|j| self.fields.dist(j, f)));
                let rank = (0..n)
                    .filter(|&j| j != i && self.dists[j].is_reachable() && self.dists[j] < own)
                    .count();
                let key = (rank, own, f);
                if best.is_none_or(|b| key < b) {
                    best = Some(key);
                }
            }
            match best {
                Some((_, _, goal)) => self.fields.head_for(i, goal, plan),
                None => plan.stay(true),
            }
        }
    }
}
