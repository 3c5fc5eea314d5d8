//! `random-walk`: the lower bound. Each step every robot takes a move drawn uniformly (from the
//! strategy's seeded stream) among its legal moves on the shared map: the neighbours it may enter under
//! the move rule that no known obstacle or robot occupies (and its footprint fits). A robot with none
//! stays. It has no parameters,
//! and it does not finish large maps within `max_steps`: it is there to show what planning buys.

use super::{Needs, Plan, Strategy, StrategyInfo, TeamView};
use rand::{Rng, RngCore};
use swarmex_grid::{step, Knowledge, NEIGHBOURS};

/// A seeded random walk.
#[derive(Default)]
pub struct RandomWalk {
    moves: Vec<usize>,
}

/// The lower bound.
pub const INFO: StrategyInfo = StrategyInfo {
    name: "random-walk",
    source: "lower bound",
    build: |_| Box::new(RandomWalk::default()),
    parameters: &[],
    // Its plans are its own stream's draws.
    needs: Needs {
        independent_plans: false,
        ..Needs::WINDOW
    },
    explore_bench: false,
    reference: None,
};

impl Strategy for RandomWalk {
    fn plan(&mut self, view: &TeamView<'_>, rng: &mut dyn RngCore, plans: &mut [Plan]) {
        for (i, plan) in plans.iter_mut().enumerate() {
            let at = view.positions[i];
            self.moves.clear();
            for &(dx, dy) in &NEIGHBOURS {
                if let Some(n) = step(view.known, at, dx, dy, view.corners) {
                    if view.known[n] != Knowledge::Obstacle
                        && !view.positions.contains(&n)
                        && !view.closed_to(i, n)
                    {
                        self.moves.push(n);
                    }
                }
            }
            if self.moves.is_empty() {
                plan.stay(true);
                continue;
            }
            let next = self.moves[rng.random_range(0..self.moves.len())];
            plan.target = Some(next);
            plan.fallback = false;
            plan.path.clear();
            plan.path.push(next);
        }
    }
}
