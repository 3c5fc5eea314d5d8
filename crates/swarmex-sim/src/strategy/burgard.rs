//! `burgard`: Burgard, Moors, Stachniss & Schneider, "Coordinated multi-robot exploration", IEEE
//! Transactions on Robotics 21(3), 2005.
//!
//! Rule: the targets are the frontier cells, each with utility U = 1. Robot i's cost of target t is
//! V_i(t), its path distance to t divided by its largest distance to any reachable target. Repeatedly,
//! among the robots without a target, the (robot, target) pair with the largest U(t) - beta * V_i(t) is
//! assigned (ties: smallest robot, then smallest cell), and every target t' within sensor range r of t
//! loses utility P(d) = max(0, 1 - d / r), d the Euclidean distance between t and t' (t itself loses 1).
//! This goes on until every robot has a target or none is left reachable; those without one stay.
//!
//! Parameters: `burgard_beta` (beta, default 1), `min_frontier_size` (default 1); r is `sensor_range`.

use super::frontier::{Fields, Frontier};
use super::{Needs, Plan, Strategy, StrategyInfo, TeamView};
use rand::RngCore;
use swarmex_dt::Dist;

/// Burgard et al.'s utility-reducing greedy assignment.
pub struct Burgard {
    beta: f64,
    range: f64,
    min_size: usize,
    frontier: Frontier,
    fields: Fields,
    utility: Vec<f64>,
}

impl Burgard {
    /// Returns the strategy with trade-off `beta`, utility reduced within `range` cells.
    pub fn new(beta: f64, range: f64, min_size: usize) -> Self {
        Burgard {
            beta,
            range,
            min_size,
            frontier: Frontier::default(),
            fields: Fields::default(),
            utility: Vec::new(),
        }
    }
}

/// Burgard et al.'s greedy coordination.
pub const INFO: StrategyInfo = StrategyInfo {
    name: "burgard",
    source: "Burgard, Moors, Stachniss & Schneider 2005",
    build: |c| {
        let p = &c.strategies;
        Box::new(Burgard::new(
            p.burgard_beta,
            c.sensor.range.0,
            p.min_frontier_size,
        ))
    },
    parameters: &["burgard_beta", "min_frontier_size"],
    needs: Needs::WINDOW,
    explore_bench: false,
    reference: None,
};

impl Strategy for Burgard {
    fn plan(&mut self, view: &TeamView<'_>, _rng: &mut dyn RngCore, plans: &mut [Plan]) {
        self.frontier.find(view.known, self.min_size);
        self.fields.compute_covering(view, &self.frontier);
        // The auction is among the team; other robots known of are only obstacles.
        let n = plans.len();
        let targets = &self.frontier.cells;
        // V_i(t): distance over the robot's largest distance to a reachable target.
        let reach = |fields: &Fields, i: usize, t: usize| {
            let d = fields.dist(i, t);
            d.to_cells().filter(|_| d > Dist::ZERO)
        };
        let largest: Vec<f64> = (0..n)
            .map(|i| {
                targets
                    .iter()
                    .filter_map(|&t| reach(&self.fields, i, t))
                    .fold(0.0, f64::max)
            })
            .collect();
        self.utility.clear();
        self.utility.resize(targets.len(), 1.0);
        let mut goal: Vec<Option<usize>> = vec![None; n];
        for _ in 0..n {
            let mut best: Option<(f64, usize, usize)> = None;
            for (i, g) in goal.iter().enumerate() {
                if g.is_some() || largest[i] <= 0.0 {
                    continue;
                }
                for (k, &t) in targets.iter().enumerate() {
                    let Some(d) = reach(&self.fields, i, t) else {
                        continue;
                    };
                    let value = self.utility[k] - self.beta * d / largest[i];
                    if best.is_none_or(|(b, _, _)| value > b) {
                        best = Some((value, i, k));
                    }
                }
            }
            let Some((_, i, k)) = best else {
                break;
            };
            let t = targets[k];
            goal[i] = Some(t);
            let w = view.known.width();
            let (tx, ty) = ((t % w) as f64, (t / w) as f64);
            for (k2, &t2) in targets.iter().enumerate() {
                let (x, y) = ((t2 % w) as f64, (t2 / w) as f64);
                let d = ((x - tx).powi(2) + (y - ty).powi(2)).sqrt();
                let p = if self.range > 0.0 {
                    (1.0 - d / self.range).max(0.0)
                } else {
                    (k2 == k) as u8 as f64
                };
                self.utility[k2] -= p;
            }
        }
        for (i, plan) in plans.iter_mut().enumerate() {
            match goal[i] {
                Some(g) => self.fields.head_for(i, g, plan),
                None => plan.stay(true),
            }
        }
    }
}
