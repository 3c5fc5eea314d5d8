//! `voronoi-frontier`: the multi-wavefront planner of nav2d (Kulich et al.; the `MultiWavefrontPlanner`
//! of the nav2d ROS stack).
//!
//! Rule: one multi-source DT from all robots at once splits the map into regions, each cell going to its
//! nearest robot (the lowest-numbered one on a tie). A robot heads for the nearest frontier cell in its
//! own region, or waits if its region has none. Its path stays in its region, so it walks down the
//! shared DT.
//!
//! Robots on different configuration spaces (SPEC 13's footprints) measure each their own Self-Map on
//! their own space; a cell then goes to the robot nearest it on its own space (the lowest-numbered on a
//! tie).
//!
//! Parameter: `min_frontier_size` (default 1).

use super::frontier::{Fields, Frontier};
use super::{Needs, Plan, Strategy, StrategyInfo, TeamView};
use rand::RngCore;
use swarmex_dt::{path_down, Dist, NearestBits, NearestLabels, NearestSets, MAX_SOURCES};

/// Frontier exploration in robot regions from one multi-source DT.
pub struct VoronoiFrontier {
    min_size: usize,
    frontier: Frontier,
    fields: Fields,
    bits: NearestBits,
    sets: NearestSets,
}

impl VoronoiFrontier {
    /// Returns the strategy, counting frontier clusters of at least `min_size` cells.
    pub fn new(min_size: usize) -> Self {
        VoronoiFrontier {
            min_size,
            frontier: Frontier::default(),
            fields: Fields::default(),
            bits: NearestBits::new(),
            sets: NearestSets::new(),
        }
    }
}

/// nav2d's multi-wavefront planner.
pub const INFO: StrategyInfo = StrategyInfo {
    name: "voronoi-frontier",
    source: "nav2d's multi-wavefront planner",
    build: |c| Box::new(VoronoiFrontier::new(c.strategies.min_frontier_size)),
    parameters: &["min_frontier_size"],
    needs: Needs::WINDOW,
    explore_bench: false,
    reference: None,
};

impl Strategy for VoronoiFrontier {
    fn plan(&mut self, view: &TeamView<'_>, _rng: &mut dyn RngCore, plans: &mut [Plan]) {
        self.frontier.find(view.known, self.min_size);
        if view.own_spaces().is_some() {
            return self.plan_by_own_spaces(view, plans);
        }
        self.fields.mask_only(view);
        let (mask, robots) = (&self.fields.mask, &self.fields.robots);
        let labels: &dyn NearestLabels = if robots.len() <= MAX_SOURCES {
            self.bits.run(mask, robots);
            &self.bits
        } else {
            self.sets.run(mask, robots);
            &self.sets
        };
        // Each robot's nearest frontier cell in its own region: (distance, cell).
        let mut goal: Vec<Option<(Dist, usize)>> = vec![None; robots.len()];
        for &f in &self.frontier.cells {
            let label = labels.first(mask.node(f));
            if !label.dist.is_reachable() || label.dist == Dist::ZERO {
                continue;
            }
            let slot = &mut goal[label.source as usize];
            if slot.is_none_or(|b| (label.dist, f) < b) {
                *slot = Some((label.dist, f));
            }
        }
        for (i, plan) in plans.iter_mut().enumerate() {
            let Some((_, g)) = goal[i] else {
                plan.stay(true);
                continue;
            };
            let s = |node| labels.dist_from(node, i as u32);
            path_down(mask, s, robots[i], mask.node(g), &mut plan.path);
            plan.target = Some(g);
            plan.fallback = false;
        }
    }
}

impl VoronoiFrontier {
    /// The rule on each robot's own configuration space: every frontier cell to the robot nearest it by
    /// its own Self-Map, each robot to the nearest frontier cell it was given.
    fn plan_by_own_spaces(&mut self, view: &TeamView<'_>, plans: &mut [Plan]) {
        self.fields.compute_covering(view, &self.frontier);
        let n = view.positions.len();
        let mut goal: Vec<Option<(Dist, usize)>> = vec![None; n];
        for &f in &self.frontier.cells {
            let nearest = (0..n)
                .map(|i| (self.fields.dist(i, f), i))
                .filter(|(d, _)| d.is_reachable())
                .min();
            // A frontier cell a robot stands on is no robot's goal, as in the shared DT's rule.
            if let Some((d, i)) = nearest.filter(|&(d, _)| d > Dist::ZERO) {
                if goal[i].is_none_or(|b| (d, f) < b) {
                    goal[i] = Some((d, f));
                }
            }
        }
        for (i, plan) in plans.iter_mut().enumerate() {
            match goal[i] {
                Some((_, g)) => self.fields.head_for(i, g, plan),
                None => plan.stay(true),
            }
        }
    }
}
