//! `ebench-cost`: Explore-Bench's cost-based planner (efc-robot/Explore-Bench, `GridEnv.py`,
//! `get_goal_for_cost` and `step_for_cost`): every robot to the nearest frontier-cluster centre.
//!
//! Rule, for each robot, every step:
//! 1. Find the frontier clusters of the map with their centres (see the `ebench` module).
//! 2. For each cluster, its goal cell is the first known free cell of the 3 x 3 block around its centre,
//!    in row-major order; a cluster with none is left out.
//! 3. The robot takes the goal cell of least breadth-first distance from it over known free cells (four
//!    neighbours), the first cluster's on a tie, and a shortest path there under the run's motion rule.
//!    A goal the search does not reach counts as distance 0, as Explore-Bench's unvisited cells do, so it
//!    comes first. A goal on its own cell means it stays; so does a robot with no goal, or whose goal no
//!    path reaches.
//!
//! Parameter: `mmpf_cluster_distance` (3), shared with `mmpf`.
//!
//! Where swarmex differs, and why: the robots move by swarmex's rules (SPEC 2, 6), as for `mmpf`: to a
//! goal its search does not reach, Explore-Bench's robots walk an A* path on the ground truth, swarmex's a
//! shortest path on the known map with unknown cells passable (SPEC 4). With `paths = "explore-bench"`
//! every goal is the target and the robots walk Explore-Bench's A* to it.

use super::ebench::{Clusters, FreeBfs};
use super::frontier::Fields;
use super::{Needs, Plan, Strategy, StrategyInfo, TeamView};
use crate::config::PathRule;
use rand::RngCore;
use swarmex_grid::{Grid, Knowledge};

/// Explore-Bench's cost-based planner.
pub struct EbenchCost {
    cluster_distance: u32,
    clusters: Clusters,
    goals: Vec<usize>,
    bfs: FreeBfs,
    fields: Fields,
    /// With `paths = "explore-bench"`: the goal is the target, for the run's A* on the ground truth
    /// to walk to (as Explore-Bench's `step_for_cost` does), with no path of its own.
    goals_as_targets: bool,
}

impl EbenchCost {
    /// Returns the strategy, joining frontier cells closer than `cluster_distance` (Manhattan).
    pub fn new(cluster_distance: u32) -> Self {
        EbenchCost {
            cluster_distance,
            clusters: Clusters::default(),
            goals: Vec::new(),
            bfs: FreeBfs::default(),
            fields: Fields::default(),
            goals_as_targets: false,
        }
    }

    /// Lists each cluster's goal cell, in cluster order.
    fn find_goals(&mut self, known: &Grid<Knowledge>, origin: (usize, usize)) {
        self.clusters.find(known, origin, self.cluster_distance);
        self.goals.clear();
        for cluster in &self.clusters.clusters {
            let (x, y) = known.xy(cluster.centre);
            let first_free = (-1..=1)
                .flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)))
                .find_map(|(dx, dy)| {
                    known
                        .checked_index(x as isize + dx, y as isize + dy)
                        .filter(|&c| known[c] == Knowledge::Free)
                });
            self.goals.extend(first_free);
        }
    }

    /// Returns the goal of the robot at `from`: the nearest cluster goal by breadth-first distance (0
    /// for one the search does not reach), the first on a tie, or `None` when there is none.
    fn goal_from(&mut self, known: &Grid<Knowledge>, from: usize) -> Option<usize> {
        self.bfs
            .run(known, from, |c| known[c] == Knowledge::Free, |_, _| {});
        let bfs = &self.bfs;
        let mut best: Option<(u32, usize)> = None;
        for &g in &self.goals {
            let d = bfs.distance(g).unwrap_or(0);
            if best.is_none_or(|b| d < b.0) {
                best = Some((d, g));
            }
        }
        best.map(|b| b.1)
    }
}

/// Explore-Bench's cost method.
pub const INFO: StrategyInfo = StrategyInfo {
    name: "ebench-cost",
    source: "Explore-Bench (Xu et al. 2022), GridEnv.py",
    build: |c| {
        let mut cost = EbenchCost::new(c.strategies.mmpf.cluster_distance);
        cost.goals_as_targets = c.motion.paths == PathRule::ExploreBench;
        Box::new(cost)
    },
    parameters: &["mmpf_cluster_distance"],
    needs: Needs::WINDOW,
    explore_bench: true,
    reference: None,
};

impl Strategy for EbenchCost {
    fn plan(&mut self, view: &TeamView<'_>, _rng: &mut dyn RngCore, plans: &mut [Plan]) {
        let known = view.known;
        self.find_goals(known, view.window.origin());
        self.fields.mask_only(view);
        for (i, plan) in plans.iter_mut().enumerate() {
            let from = view.positions[i];
            match self.goal_from(known, from) {
                Some(goal) if goal == from => plan.stay(false),
                Some(goal) if self.goals_as_targets => plan.aim(goal),
                Some(goal) => match self.fields.nearest_until(i, |c| c == goal) {
                    Some(_) => self.fields.head_for(i, goal, plan),
                    None => plan.stay(true),
                },
                None => plan.stay(true),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::ebench::snapshot;

    /// The map of `mmpf`'s test of a larger cluster: a cluster of one at (0, 1) and one of three, centred
    /// on (10, 2), at the ends of a corridor.
    fn two_ends() -> Grid<Knowledge> {
        snapshot("###########\n?.........?\n#######...?\n#######...?\n###########\n")
    }

    #[test]
    fn the_nearest_centre_wins_and_a_tie_goes_to_the_first_cluster() {
        let known = two_ends();
        let mut cost = EbenchCost::new(3);
        cost.find_goals(&known, (0, 0));
        // The large cluster is found first (it holds the last frontier cell); its goal is the first free
        // cell around (10, 2) in row-major order, (9, 1); the small one's is (1, 1).
        let goals: Vec<(usize, usize)> = cost.goals.iter().map(|&g| known.xy(g)).collect();
        assert_eq!(goals, [(9, 1), (1, 1)]);
        // From (4, 1): 3 steps left against 5 right. From (5, 1): 4 and 4, a tie: the first cluster's.
        let at = |cost: &mut EbenchCost, x| cost.goal_from(&known, known.index(x, 1));
        assert_eq!(at(&mut cost, 4).map(|g| known.xy(g)), Some((1, 1)));
        assert_eq!(at(&mut cost, 5).map(|g| known.xy(g)), Some((9, 1)));
        // Size does not matter to it: from (6, 1) the small cluster is 5 away, the large one 3.
        assert_eq!(at(&mut cost, 6).map(|g| known.xy(g)), Some((9, 1)));
    }

    #[test]
    fn a_goal_its_search_does_not_reach_comes_first() {
        // The right room is cut off by a wall: its cluster's goal, which the search does not reach, has
        // Explore-Bench's distance 0 and wins over the left one, one step away.
        let known = snapshot("#######\n?..#..?\n#######\n");
        let mut cost = EbenchCost::new(3);
        cost.find_goals(&known, (0, 0));
        assert_eq!(cost.goals.len(), 2);
        let goal = cost.goal_from(&known, known.index(2, 1));
        assert_eq!(goal.map(|g| known.xy(g)), Some((5, 1)));
    }
}
