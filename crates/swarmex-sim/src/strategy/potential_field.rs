//! `potential-field`: Howard, Mataric and Sukhatme, "Mobile sensor network deployment using potential
//! fields: a distributed, scalable solution to the area coverage problem", DARS 2002, with the frontier
//! attraction that turns their deployment into exploration.
//!
//! Rule, for each robot at cell centre p, every step:
//! - **Repulsion.** Every known obstacle cell o, and every cell outside the map, within Euclidean
//!   distance `pf_range` of p pushes with force `pf_obstacle_gain * (p - o) / |p - o|^3` (magnitude
//!   `gain / r^2`); every other robot q within `pf_range` pushes with `pf_robot_gain * (p - q) / |p - q|^3`.
//! - **Attraction.** The nearest frontier cell f by straight-line distance (smallest cell index on a tie)
//!   pulls with a force of magnitude 1 towards f: forces are measured in units of the attraction.
//!   As in every potential-field method, the robot knows no path: the pull goes through walls.
//! - **Move.** Of the 8 neighbours the move rule allows onto cells that no known obstacle or robot
//!   occupies, the robot takes the one whose direction is best aligned with the net force F
//!   (largest cosine, smallest index on a tie). It stays when no such move has a positive cosine, or when
//!   F is zero: it sits in a local minimum of the potential.
//! - **Against oscillation.** A robot does not step back onto one of the last `pf_memory` cells it stood
//!   on while another allowed move has a positive cosine (Balch and Arkin's "avoid the past" in its
//!   simplest form), so it cannot rock between two cells whose forces point at each other.
//!
//! A robot with no frontier left stays. Parameters (config keys): `pf_range` (default 3 cells),
//! `pf_obstacle_gain` (1.0), `pf_robot_gain` (1.0), `pf_memory` (8), `min_frontier_size` (1).
//!
//! The method needs no distance transform at all, which is its appeal; the price is local minima in
//! clutter, where the pull of a frontier behind a wall balances the push of the wall.

use super::frontier::Frontier;
use super::{Needs, Plan, Strategy, StrategyInfo, TeamView};
use rand::RngCore;
use std::collections::VecDeque;
use swarmex_grid::{step, Knowledge, NEIGHBOURS};

/// The longest repulsion range, in cells (`pf_range`'s limit).
const MAX_RANGE: f64 = 1000.0;

/// The parameters of [`PotentialField`], all documented in the module.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PotentialFieldParams {
    /// Repulsion range in cells (Euclidean, between cell centres).
    pub range: f64,
    /// Gain of the repulsion from known obstacles and the map's edge.
    pub obstacle_gain: f64,
    /// Gain of the repulsion from other robots.
    pub robot_gain: f64,
    /// How many of its last cells a robot avoids stepping back onto.
    pub memory: usize,
    /// The smallest frontier cluster that attracts.
    pub min_frontier_size: usize,
}

/// Potential-field exploration: repulsion from obstacles and robots, attraction to the nearest frontier.
pub struct PotentialField {
    params: PotentialFieldParams,
    frontier: Frontier,
    /// Each robot's last cells, newest at the back.
    history: Vec<VecDeque<usize>>,
    moves: Vec<(usize, f64)>,
    /// The nearest frontier cell of each cell, filled as robots ask and cleared when the frontier
    /// changes (`usize::MAX`: not known yet; `NONE`: no frontier but the cell itself).
    nearest: Vec<usize>,
}

const NONE: usize = usize::MAX - 1;

impl PotentialField {
    /// Returns the strategy with `params`.
    pub fn new(params: PotentialFieldParams) -> Self {
        PotentialField {
            params,
            frontier: Frontier::default(),
            history: Vec::new(),
            moves: Vec::new(),
            nearest: Vec::new(),
        }
    }

    /// Returns the net force on robot `i` of `view`, towards the frontier cell `goal`.
    fn force(&self, view: &TeamView<'_>, i: usize, goal: usize) -> (f64, f64) {
        let known = view.known;
        let w = known.width();
        let (px, py) = xy(view.positions[i], w);
        let (gx, gy) = xy(goal, w);
        let (ax, ay) = (gx - px, gy - py);
        let len = (ax * ax + ay * ay).sqrt();
        let (mut fx, mut fy) = (ax / len, ay / len);
        // A range in metres may pass the 1000 cells `pf_range` takes in cells: held to them.
        let range = self.params.range.min(MAX_RANGE);
        let reach = range.floor() as isize;
        let mut push = |ox: f64, oy: f64, gain: f64| {
            let (dx, dy) = (px - ox, py - oy);
            let r2 = dx * dx + dy * dy;
            if r2 > 0.0 && r2 <= range * range {
                let k = gain / (r2 * r2.sqrt());
                fx += k * dx;
                fy += k * dy;
            }
        };
        let (cx, cy) = (px as isize, py as isize);
        for oy in cy - reach..=cy + reach {
            for ox in cx - reach..=cx + reach {
                let obstacle = match known.checked_index(ox, oy) {
                    Some(c) => known[c] == Knowledge::Obstacle,
                    None => true,
                };
                if obstacle {
                    push(ox as f64, oy as f64, self.params.obstacle_gain);
                }
            }
        }
        for (j, &q) in view.positions.iter().enumerate() {
            if j != i {
                let (qx, qy) = xy(q, w);
                push(qx, qy, self.params.robot_gain);
            }
        }
        (fx, fy)
    }

    /// Returns robot i's nearest frontier cell by straight-line distance, smallest index on a tie.
    fn nearest_frontier(&mut self, view: &TeamView<'_>, i: usize) -> Option<usize> {
        let at = view.positions[i];
        if self.nearest[at] == usize::MAX {
            self.nearest[at] = self.search_nearest(view.known.width(), at).unwrap_or(NONE);
        }
        Some(self.nearest[at]).filter(|&f| f != NONE)
    }

    /// Searches the frontier cells for the one nearest to cell `at` of a map `w` cells wide.
    fn search_nearest(&self, w: usize, at: usize) -> Option<usize> {
        let (px, py) = ((at % w) as i64, (at / w) as i64);
        // Squared distances are exact integers; cells are ascending, so the first minimum is the
        // smallest index.
        self.frontier
            .cells
            .iter()
            .filter(|&&f| f != at)
            .map(|&f| {
                let (dx, dy) = ((f % w) as i64 - px, (f / w) as i64 - py);
                (dx * dx + dy * dy, f)
            })
            .min()
            .map(|(_, f)| f)
    }
}

/// Returns the centre of cell `c` on a map `w` cells wide.
fn xy(c: usize, w: usize) -> (f64, f64) {
    ((c % w) as f64, (c / w) as f64)
}

/// Howard et al.'s potential field. It remembers each robot's last cells from plan to plan, so it plans
/// on the whole grid.
pub const INFO: StrategyInfo = StrategyInfo {
    name: "potential-field",
    source: "Howard, Matarić & Sukhatme 2002",
    build: |c| {
        let p = &c.strategies;
        let pf = &p.potential_field;
        Box::new(PotentialField::new(PotentialFieldParams {
            range: pf.range.0,
            obstacle_gain: pf.obstacle_gain,
            robot_gain: pf.robot_gain,
            memory: pf.memory,
            min_frontier_size: p.min_frontier_size,
        }))
    },
    parameters: &[
        "pf_range",
        "pf_obstacle_gain",
        "pf_robot_gain",
        "pf_memory",
        "min_frontier_size",
    ],
    needs: Needs {
        own_sensing: false,
        view_margin: None,
        plans_in_part: 0,
        independent_plans: false,
    },
    explore_bench: false,
    reference: None,
};

impl Strategy for PotentialField {
    fn plan(&mut self, view: &TeamView<'_>, _rng: &mut dyn RngCore, plans: &mut [Plan]) {
        if self
            .frontier
            .find(view.known, self.params.min_frontier_size)
        {
            self.nearest.clear();
            self.nearest.resize(view.known.len(), usize::MAX);
        }
        let team = plans.len();
        if let Some(&most) = view.ids[..team].iter().max() {
            if self.history.len() <= most {
                self.history.resize_with(most + 1, VecDeque::new);
            }
        }
        let memory = self.params.memory;
        for (&id, &at) in view.ids.iter().zip(view.positions).take(team) {
            let h = &mut self.history[id];
            if h.back() != Some(&at) {
                h.push_back(at);
            }
            while h.len() > memory + 1 {
                h.pop_front();
            }
        }
        for (i, plan) in plans.iter_mut().enumerate() {
            let Some(goal) = self.nearest_frontier(view, i) else {
                plan.stay(true);
                continue;
            };
            let (fx, fy) = self.force(view, i, goal);
            let norm = (fx * fx + fy * fy).sqrt();
            let at = view.positions[i];
            self.moves.clear();
            if norm > 0.0 {
                for &(dx, dy) in &NEIGHBOURS {
                    let Some(n) = step(view.known, at, dx, dy, view.corners) else {
                        continue;
                    };
                    if view.known[n] == Knowledge::Obstacle
                        || view.positions.contains(&n)
                        || view.closed_to(i, n)
                    {
                        continue;
                    }
                    let (ux, uy) = (dx as f64, dy as f64);
                    let cosine = (fx * ux + fy * uy) / (norm * (ux * ux + uy * uy).sqrt());
                    // Square to the force, up to rounding in the sums, is not forward.
                    if cosine > 1e-9 {
                        self.moves.push((n, cosine));
                    }
                }
            }
            // The last `memory` cells before the current one are avoided while a fresh move exists.
            let h = &self.history[view.ids[i]];
            let recent = |c: usize| h.iter().rev().skip(1).any(|&p| p == c);
            let best = |fresh: bool| {
                self.moves
                    .iter()
                    .filter(|&&(c, _)| !fresh || !recent(c))
                    .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
                    .map(|&(c, _)| c)
            };
            match best(true).or_else(|| best(false)) {
                Some(next) => {
                    plan.target = Some(goal);
                    plan.fallback = false;
                    plan.path.clear();
                    plan.path.push(next);
                }
                None => {
                    plan.stay(false);
                    plan.target = Some(goal);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use swarmex_grid::{ascii, Corners, Grid};

    fn params() -> PotentialFieldParams {
        PotentialFieldParams {
            range: 3.0,
            obstacle_gain: 1.0,
            robot_gain: 1.0,
            memory: 8,
            min_frontier_size: 1,
        }
    }

    fn known(map: &str) -> Result<Grid<Knowledge>, ascii::AsciiError> {
        let decode = |ch| match ch {
            '.' => Some(Knowledge::Free),
            '#' => Some(Knowledge::Obstacle),
            '?' => Some(Knowledge::Unknown),
            _ => None,
        };
        ascii::parse_with(map, decode, "'.', '#' or '?'")
    }

    fn plan(map: &str, positions: &[usize], pf: &mut PotentialField) -> Vec<Plan> {
        let known = known(map).unwrap();
        let view = TeamView {
            known: &known,
            positions,
            ids: &TeamView::identity(positions.len()),
            corners: Corners::Round,
            robots_share_cells: false,
            window: crate::window::Window::whole(known.width(), known.height()),
            closed: None,
            own_sensing: None,
        };
        let mut plans = vec![Plan::default(); positions.len()];
        pf.plan(&view, &mut ChaCha8Rng::seed_from_u64(0), &mut plans);
        plans
    }

    #[test]
    fn open_space_moves_straight_at_the_frontier() {
        // Robot at (1, 3), frontier along x = 6: far from walls, the pull wins and points east.
        let map = "\
.........?
.........?
.........?
.........?
.........?
.........?
.........?
";
        let known = known(map).unwrap();
        let at = known.index(4, 3);
        let plans = plan(map, &[at], &mut PotentialField::new(params()));
        assert_eq!(plans[0].target, Some(known.index(8, 3)));
        assert_eq!(plans[0].path, vec![known.index(5, 3)]);
    }

    #[test]
    fn another_robot_pushes_sideways() {
        // Robot 0 at (4, 3) is pulled east; robot 1 at (5, 2), diagonally ahead and above, pushes it
        // down and back: the net force points between east and south-east, nearer south-east.
        let map = "\
...........?
...........?
...........?
...........?
...........?
...........?
...........?
";
        let known = known(map).unwrap();
        let (a, b) = (known.index(4, 3), known.index(5, 2));
        let plans = plan(map, &[a, b], &mut PotentialField::new(params()));
        assert_eq!(plans[0].path, vec![known.index(5, 4)]);
    }

    #[test]
    fn a_wall_between_robot_and_frontier_is_a_local_minimum() {
        // The nearest frontier (3, 3) is straight behind a wall. With a weak wall the net force points
        // south, into the wall; east and west are square to it, the diagonals cut the wall's corners:
        // no allowed move has a positive cosine, and the robot stays short of its target.
        let map = "\
.......
.......
#######
.......
???????
";
        let known = known(map).unwrap();
        let at = known.index(3, 1);
        let mut p = params();
        p.obstacle_gain = 0.1;
        let plans = plan(map, &[at], &mut PotentialField::new(p));
        assert_eq!(plans[0].target, Some(known.index(3, 3)));
        assert!(plans[0].path.is_empty());
        assert!(!plans[0].fallback);
        // With a strong wall the push wins and the robot backs away north.
        p.obstacle_gain = 3.0;
        let plans = plan(map, &[at], &mut PotentialField::new(p));
        assert_eq!(known.xy(plans[0].path[0]).1, 0);
    }

    #[test]
    fn memory_keeps_a_robot_from_stepping_back() {
        // First plan at (2, 1) goes east to (3, 1); placed back at (3, 1) with a frontier now west, it
        // does not return to (2, 1) while another westward move exists.
        let mut pf = PotentialField::new(params());
        let map = "\
.........
.........
.........
";
        let known = known(map).unwrap();
        let (p0, p1) = (known.index(4, 1), known.index(5, 1));
        pf.history = vec![VecDeque::from(vec![p0])];
        let west = "\
?........
?........
?........
";
        let plans = plan(west, &[p1], &mut pf);
        assert_eq!(plans[0].target, Some(known.index(1, 1)));
        let next = plans[0].path[0];
        assert_ne!(next, p0, "stepped back onto its last cell");
        assert_eq!(known.xy(next).0, 4, "still moves west, diagonally");
    }

    #[test]
    fn no_frontier_means_stay() {
        let map = "\
.....
.....
";
        let plans = plan(map, &[2], &mut PotentialField::new(params()));
        assert!(plans[0].path.is_empty() && plans[0].fallback);
    }
}
