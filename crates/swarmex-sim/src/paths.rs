//! How a robot walks to its target (`paths`): the path its strategy planned on the known map (`known`,
//! the default), or Explore-Bench's (`explore-bench`): the A* search of its `Astar.py` on the ground
//! truth, as its grid simulator moves a robot (`step_for_mmpf`: the first cell of that path, every step).
//!
//! Explore-Bench's A*, ported for its ties:
//! - a binary heap of `(f, row, column)`, smallest first, so equal `f` go by row and then column;
//!   `f = g + h`, `g` summed move by move (1 straight, `hypot(1, 1)` diagonal), `h` the Euclidean
//!   distance to the goal;
//! - the neighbours in its order (up, up-right, right, down-right, down, down-left, left, up-left, in
//!   rows and columns), a neighbour taken when its cost to come is strictly lower than the best so far;
//!   no closed set (a cell popped again expands again, which changes nothing);
//! - it stops when the goal is popped.
//!
//! Its robot moves only when both its cell and its goal are free on the ground truth and the goal is
//! not its own cell; otherwise it stays (Explore-Bench prints "Choose a non-free frontier"). So do
//! swarmex's robots whose strategy only aims at a goal (`mmpf`). A strategy that plans its own path
//! to a target the truth has no free cell at (an unknown cell that is an obstacle: Tang-Jarvis's and
//! the frontier planners' targets are unknown cells) keeps that path: its robot walks on the known map
//! until it learns what is there, where a robot of Explore-Bench's would stay for good. Where the
//! search would fail (a goal it cannot reach; a neighbour off the map) the robot stays, and the search
//! takes no cell off the map. Its robots cut corners; with `corner_cutting = false` or `motion = "4"`
//! the search keeps the run's rule.

use crate::config::PathRule;
use crate::strategy::Plan;
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;
use swarmex_grid::{Corners, Grid, Terrain};

/// Explore-Bench's neighbour order, as (row, column) offsets.
const UPSTREAM_ORDER: [(isize, isize); 8] = [
    (-1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
];

/// The path rule a run chose, with its scratch.
#[derive(Clone, Debug)]
pub(crate) enum Walk {
    /// The strategy's own path on the known map.
    Known,
    /// Explore-Bench's A* on the ground truth.
    ExploreBench(TruthSearch),
}

impl Walk {
    /// Returns the rule a configuration names, for a map of `cells` cells.
    pub(crate) fn new(rule: PathRule, cells: usize) -> Walk {
        match rule {
            PathRule::Known => Walk::Known,
            PathRule::ExploreBench => Walk::ExploreBench(TruthSearch::new(cells)),
        }
    }

    /// Rewrites the paths of `plans` (robot `i` on `positions[i]`) by the rule; targets stay.
    pub(crate) fn apply(
        &mut self,
        truth: &Grid<Terrain>,
        positions: &[usize],
        corners: Corners,
        plans: &mut [Plan],
    ) {
        let Walk::ExploreBench(search) = self else {
            return;
        };
        for (plan, &from) in plans.iter_mut().zip(positions) {
            let Some(goal) = plan.target else {
                continue;
            };
            let free = |c: usize| truth[c] == Terrain::Free;
            if goal == from {
                plan.path.clear();
            } else if free(goal) && free(from) {
                plan.path.clear();
                search.path(truth, from, goal, corners, &mut plan.path);
            }
            // Otherwise the truth has no free cell at the target: a strategy that only aimed there
            // (Explore-Bench's planners) stays, one that planned a path on the known map keeps it.
        }
    }
}

/// A heap entry: `f`, then row, then column, ordered as Python orders the tuple `(f, (row, col))`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Entry {
    f: f64,
    row: usize,
    col: usize,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        self.f
            .total_cmp(&other.f)
            .then(self.row.cmp(&other.row))
            .then(self.col.cmp(&other.col))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Explore-Bench's A* on the ground truth, with its tables kept between searches.
#[derive(Clone, Debug)]
pub(crate) struct TruthSearch {
    /// The best cost to come of each cell (infinite where not reached).
    cost: Vec<f64>,
    /// The cell each reached cell was reached from.
    parent: Vec<usize>,
    /// The cells whose cost was set, to clear before the next search.
    touched: Vec<usize>,
    open: BinaryHeap<Reverse<Entry>>,
}

impl TruthSearch {
    fn new(cells: usize) -> Self {
        TruthSearch {
            cost: vec![f64::INFINITY; cells],
            parent: vec![usize::MAX; cells],
            touched: Vec::new(),
            open: BinaryHeap::new(),
        }
    }

    /// Writes into `path` the cells after `from` of Explore-Bench's A* path to `goal`, ending at the goal;
    /// leaves it empty when the search does not reach the goal.
    pub(crate) fn path(
        &mut self,
        truth: &Grid<Terrain>,
        from: usize,
        goal: usize,
        corners: Corners,
        path: &mut Vec<usize>,
    ) {
        for &c in &self.touched {
            self.cost[c] = f64::INFINITY;
        }
        self.touched.clear();
        self.open.clear();
        let w = truth.width();
        let (goal_row, goal_col) = (goal / w, goal % w);
        let distance = |dr: usize, dc: usize| ((dr * dr + dc * dc) as f64).sqrt();
        let h = |row: usize, col: usize| distance(row.abs_diff(goal_row), col.abs_diff(goal_col));
        self.cost[from] = 0.0;
        self.parent[from] = from;
        self.touched.push(from);
        self.open.push(Reverse(Entry {
            f: h(from / w, from % w),
            row: from / w,
            col: from % w,
        }));
        let mut reached = false;
        while let Some(Reverse(Entry { row, col, .. })) = self.open.pop() {
            let s = row * w + col;
            if s == goal {
                reached = true;
                break;
            }
            for &(dr, dc) in &UPSTREAM_ORDER {
                let Some(n) = truth.checked_index(col as isize + dc, row as isize + dr) else {
                    continue;
                };
                if truth[n] == Terrain::Obstacle || !allowed(truth, s, dc, dr, corners) {
                    continue;
                }
                let cost = self.cost[s] + distance(dr.unsigned_abs(), dc.unsigned_abs());
                if cost < self.cost[n] {
                    if self.cost[n] == f64::INFINITY {
                        self.touched.push(n);
                    }
                    self.cost[n] = cost;
                    self.parent[n] = s;
                    let (nr, nc) = (n / w, n % w);
                    self.open.push(Reverse(Entry {
                        f: cost + h(nr, nc),
                        row: nr,
                        col: nc,
                    }));
                }
            }
        }
        if !reached {
            return;
        }
        let mut c = goal;
        while c != from {
            path.push(c);
            c = self.parent[c];
        }
        path.reverse();
    }
}

/// Returns true when the run's corner rule allows the move `(dx, dy)` from cell `s` (whose target is
/// passable): Explore-Bench's robots cut corners, which `corner_cutting = true` allows.
fn allowed(truth: &Grid<Terrain>, s: usize, dx: isize, dy: isize, corners: Corners) -> bool {
    if dx == 0 || dy == 0 {
        return true;
    }
    match corners {
        Corners::Cut => true,
        Corners::NoDiagonals => false,
        Corners::Round => {
            let free = |c: Option<usize>| c.is_some_and(|c| truth[c] == Terrain::Free);
            free(truth.offset(s, dx, 0)) && free(truth.offset(s, 0, dy))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarmex_grid::ascii;

    fn search(map: &str, from: (usize, usize), to: (usize, usize)) -> Vec<(usize, usize)> {
        let truth = ascii::parse(map).unwrap();
        let mut search = TruthSearch::new(truth.len());
        let mut path = Vec::new();
        let (a, b) = (truth.index(from.0, from.1), truth.index(to.0, to.1));
        search.path(&truth, a, b, Corners::Cut, &mut path);
        path.into_iter().map(|c| truth.xy(c)).collect()
    }

    #[test]
    fn ties_go_by_the_upstream_heap_and_neighbour_order() {
        // Straight and diagonal lines.
        let map = "\
#####
#...#
#...#
#...#
#####";
        assert_eq!(search(map, (1, 1), (3, 1)), vec![(2, 1), (3, 1)]);
        // Diagonal to a corner.
        assert_eq!(search(map, (1, 1), (3, 3)), vec![(2, 2), (3, 3)]);
        // A knight's move: a straight step and a diagonal one, in either order. Both first cells have
        // f = 1 + sqrt 2, and the heap pops the smaller row first: (2, 1), on row 1.
        assert_eq!(search(map, (1, 1), (3, 2)), vec![(2, 1), (3, 2)]);
    }

    #[test]
    fn a_goal_it_cannot_reach_leaves_no_path_and_walls_are_walked_round() {
        let map = "\
#######
#..#..#
#..#..#
#######";
        assert!(search(map, (1, 1), (4, 1)).is_empty());
        let map = "\
#####
#.#.#
#...#
#####";
        // Cutting the corner of the wall beside the start, as Explore-Bench's robots do.
        assert_eq!(search(map, (1, 1), (3, 1)), vec![(2, 2), (3, 1)]);
    }

    /// The A* finds shortest paths: its length equals a plain Dijkstra's on random maps.
    #[test]
    fn its_paths_are_shortest() {
        let mut seed = 5u64;
        let mut roll = move || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 33) as usize
        };
        for _ in 0..60 {
            let (w, h) = (4 + roll() % 12, 4 + roll() % 12);
            let cells = (0..w * h)
                .map(|_| match roll() % 4 {
                    0 => Terrain::Obstacle,
                    _ => Terrain::Free,
                })
                .collect();
            let truth = Grid::from_vec(w, h, cells).unwrap();
            let free: Vec<usize> = (0..truth.len())
                .filter(|&c| truth[c] == Terrain::Free)
                .collect();
            if free.len() < 2 {
                continue;
            }
            let (a, b) = (free[roll() % free.len()], free[roll() % free.len()]);
            let mut search = TruthSearch::new(truth.len());
            let mut path = Vec::new();
            search.path(&truth, a, b, Corners::Cut, &mut path);
            let reference = pathfinding::prelude::dijkstra(
                &a,
                |&c| {
                    let (x, y) = truth.xy(c);
                    let truth = &truth;
                    UPSTREAM_ORDER.iter().filter_map(move |&(dr, dc)| {
                        let n = truth.checked_index(x as isize + dc, y as isize + dr)?;
                        let cost = if dr != 0 && dc != 0 { 14142u64 } else { 10000 };
                        (truth[n] == Terrain::Free).then_some((n, cost))
                    })
                },
                |&c| c == b,
            );
            let length = |p: &[usize]| {
                let mut at = a;
                p.iter().fold(0u64, |sum, &c| {
                    let (x0, y0) = truth.xy(at);
                    let (x1, y1) = truth.xy(c);
                    at = c;
                    sum + if x0 != x1 && y0 != y1 { 14142 } else { 10000 }
                })
            };
            match reference {
                None => assert!(path.is_empty() || a == b),
                Some((_, cost)) => assert_eq!(length(&path), cost),
            }
        }
    }
}
