//! `hungarian`: optimal one-to-one assignment of robots to frontier clusters (Kuhn 1955, Munkres
//! 1957), the classic centralised allocation.
//!
//! Rule: the cost of robot i for cluster k is its path distance to the nearest cell of k. The assignment
//! of robots to distinct clusters with the smallest total cost is solved with the Kuhn-Munkres algorithm
//! (the `pathfinding` crate); each robot heads for the nearest cell of its cluster. With more robots
//! than clusters, every cluster gets one robot (the assignment of clusters to distinct robots), and the
//! rest head for their nearest frontier cell. Unreachable pairs cost more than any path. A robot with no
//! reachable frontier stays.
//!
//! Parameter: `min_frontier_size` (default 1).

use super::frontier::{nearest, Fields, Frontier};
use super::{Needs, Plan, Strategy, StrategyInfo, TeamView};
use pathfinding::kuhn_munkres::kuhn_munkres_min;
use pathfinding::matrix::Matrix;
use rand::RngCore;
use swarmex_dt::Dist;

/// The cost of a pair that cannot be reached: more than any sum of real paths.
const FAR: i64 = 1 << 56;

/// Optimal assignment of robots to frontier clusters.
pub struct Hungarian {
    min_size: usize,
    frontier: Frontier,
    fields: Fields,
    /// Per robot and cluster: the nearest cell of the cluster and its distance.
    best: Vec<Option<(Dist, usize)>>,
}

impl Hungarian {
    /// Returns the strategy, counting frontier clusters of at least `min_size` cells.
    pub fn new(min_size: usize) -> Self {
        Hungarian {
            min_size,
            frontier: Frontier::default(),
            fields: Fields::default(),
            best: Vec::new(),
        }
    }
}

/// The optimal assignment of robots to frontier clusters.
pub const INFO: StrategyInfo = StrategyInfo {
    name: "hungarian",
    source: "Kuhn-Munkres assignment",
    build: |c| Box::new(Hungarian::new(c.strategies.min_frontier_size)),
    parameters: &["min_frontier_size"],
    needs: Needs::WINDOW,
    explore_bench: false,
    reference: None,
};

impl Strategy for Hungarian {
    fn plan(&mut self, view: &TeamView<'_>, _rng: &mut dyn RngCore, plans: &mut [Plan]) {
        self.frontier.find(view.known, self.min_size);
        self.fields.compute_covering(view, &self.frontier);
        // The team is assigned; other robots known of are only obstacles and sources.
        let (n, k) = (plans.len(), self.frontier.clusters);
        self.best.clear();
        self.best.resize(n * k, None);
        for i in 0..n {
            for (&f, &c) in self.frontier.cells.iter().zip(&self.frontier.cluster) {
                let d = self.fields.dist(i, f);
                let slot = &mut self.best[i * k + c];
                if d.is_reachable() && d > Dist::ZERO && slot.is_none_or(|b| (d, f) < b) {
                    *slot = Some((d, f));
                }
            }
        }
        let cost = |i: usize, c: usize| match self.best[i * k + c] {
            // Whole cells and 2^-16 of a cell: exact enough to order real paths, small enough to sum.
            Some((d, _)) => (d.0 >> 16) as i64,
            None => FAR,
        };
        let mut goal: Vec<Option<usize>> = vec![None; n];
        if k > 0 {
            if n <= k {
                let (_, to) = kuhn_munkres_min(&Matrix::from_fn(n, k, |(i, c)| cost(i, c)));
                for (i, &c) in to.iter().enumerate() {
                    goal[i] = self.best[i * k + c].map(|(_, f)| f);
                }
            } else {
                let (_, to) = kuhn_munkres_min(&Matrix::from_fn(k, n, |(c, i)| cost(i, c)));
                for (c, &i) in to.iter().enumerate() {
                    goal[i] = self.best[i * k + c].map(|(_, f)| f);
                }
            }
        }
        for (i, plan) in plans.iter_mut().enumerate() {
            let target = goal[i].or_else(|| nearest(&self.fields, i, &self.frontier.cells));
            match target {
                Some(g) => self.fields.head_for(i, g, plan),
                None => plan.stay(true),
            }
        }
    }
}
