//! Congestion and conflict resolution (SPEC 6): which planned moves happen.

use rand::seq::SliceRandom;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use swarmex_grid::{step, Corners, Grid, Terrain};

const NONE: u32 = u32::MAX;

/// The motion rules of a run, taken from its configuration.
#[derive(Clone, Copy, Debug)]
pub struct MotionRules {
    /// Whether congested groups disperse one robot at a time.
    pub congestion: bool,
    /// Chebyshev distance at or below which two robots are too close.
    pub congestion_distance: u32,
    /// The corner rule robots move by.
    pub corners: Corners,
    /// Whether robots may stand in one cell and pass through each other: no conflicts between moves.
    pub share_cells: bool,
}

/// What happened to one robot's planned move this step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Status {
    Pending,
    Stayed,
    Moved,
}

/// Turns the robots' wanted cells into the cells they end the step on, keeping its scratch buffers between
/// steps.
///
/// 1. Congestion: robots within `congestion_distance` of each other (Chebyshev), chained, form a group. In
///    each group of two or more, one robot drawn at random among those that want to move may move; the
///    rest stay.
/// 2. Conflicts: robots are taken in a random order. A robot moves when its wanted cell is a legal move on
///    the ground truth, no robot has already claimed it this step, and any robot standing there has already
///    moved away; otherwise it stays. So no two robots share a cell and no two swap.
#[derive(Default)]
pub struct Resolver {
    occupant: Vec<u32>,
    claimed: Vec<u32>,
    generation: u32,
    parent: Vec<u32>,
    groups: Vec<(u32, u32)>,
    movers: Vec<u32>,
    allowed: Vec<bool>,
    status: Vec<Status>,
    order: Vec<u32>,
}

impl Resolver {
    /// Returns a resolver with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Fills `next` with each robot's cell at the end of the step, given where each stands and wants to go
    /// (`wanted[i] == positions[i]` to stay). Draws from `rng` in a fixed order, so equal inputs and rng
    /// state give equal results.
    pub fn resolve(
        &mut self,
        truth: &Grid<Terrain>,
        positions: &[usize],
        wanted: &[usize],
        rules: MotionRules,
        rng: &mut ChaCha8Rng,
        next: &mut Vec<usize>,
    ) {
        let n = positions.len();
        if self.occupant.len() < truth.len() {
            self.occupant.resize(truth.len(), NONE);
            self.claimed.resize(truth.len(), 0);
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.claimed.fill(0);
            self.generation = 1;
        }
        for (i, &p) in positions.iter().enumerate() {
            self.occupant[p] = i as u32;
        }
        self.allowed.clear();
        self.allowed
            .extend(positions.iter().zip(wanted).map(|(p, w)| p != w));
        if rules.congestion && n > 1 {
            self.disperse(truth, positions, rules.congestion_distance, rng);
        }
        self.settle(truth, positions, wanted, rules, rng, next);
        for &p in positions {
            self.occupant[p] = NONE;
        }
    }

    /// Lets one robot per congested group keep its move.
    fn disperse(
        &mut self,
        truth: &Grid<Terrain>,
        positions: &[usize],
        distance: u32,
        rng: &mut ChaCha8Rng,
    ) {
        let n = positions.len();
        self.parent.clear();
        self.parent.extend(0..n as u32);
        let d = distance as isize;
        for (i, &p) in positions.iter().enumerate() {
            let (x, y) = truth.xy(p);
            for dy in -d..=d {
                for dx in -d..=d {
                    let Some(c) = truth.checked_index(x as isize + dx, y as isize + dy) else {
                        continue;
                    };
                    let j = self.occupant[c];
                    if j != NONE && j as usize > i {
                        union(&mut self.parent, i as u32, j);
                    }
                }
            }
        }
        self.groups.clear();
        for i in 0..n as u32 {
            let root = find(&mut self.parent, i);
            self.groups.push((root, i));
        }
        self.groups.sort_unstable();
        let mut start = 0;
        while start < n {
            let root = self.groups[start].0;
            let mut end = start;
            while end < n && self.groups[end].0 == root {
                end += 1;
            }
            if end - start > 1 {
                self.movers.clear();
                self.movers.extend(
                    self.groups[start..end]
                        .iter()
                        .map(|&(_, i)| i)
                        .filter(|&i| self.allowed[i as usize]),
                );
                if !self.movers.is_empty() {
                    let chosen = self.movers[rng.random_range(0..self.movers.len())];
                    for &(_, i) in &self.groups[start..end] {
                        self.allowed[i as usize] = i == chosen;
                    }
                }
            }
            start = end;
        }
    }

    /// Applies the allowed moves in a random robot order.
    fn settle(
        &mut self,
        truth: &Grid<Terrain>,
        positions: &[usize],
        wanted: &[usize],
        rules: MotionRules,
        rng: &mut ChaCha8Rng,
        next: &mut Vec<usize>,
    ) {
        let n = positions.len();
        let generation = self.generation;
        next.clear();
        next.extend_from_slice(positions);
        self.status.clear();
        self.status.resize(n, Status::Pending);
        self.order.clear();
        self.order.extend(0..n as u32);
        self.order.shuffle(rng);
        for k in 0..n {
            let r = self.order[k] as usize;
            let (from, to) = (positions[r], wanted[r]);
            if self.allowed[r] && self.may_enter(truth, from, to, rules) {
                self.claimed[to] = generation;
                next[r] = to;
                self.status[r] = Status::Moved;
            } else {
                self.claimed[from] = generation;
                self.status[r] = Status::Stayed;
            }
        }
    }

    /// Returns true when a robot at `from` may move to `to` now.
    fn may_enter(&self, truth: &Grid<Terrain>, from: usize, to: usize, rules: MotionRules) -> bool {
        let corners = rules.corners;
        let (fx, fy) = truth.xy(from);
        let (tx, ty) = truth.xy(to);
        let (dx, dy) = (tx as isize - fx as isize, ty as isize - fy as isize);
        if dx.abs() > 1 || dy.abs() > 1 || step(truth, from, dx, dy, corners) != Some(to) {
            return false;
        }
        if rules.share_cells {
            return true;
        }
        if self.claimed[to] == self.generation {
            return false;
        }
        let there = self.occupant[to];
        there == NONE || self.status[there as usize] == Status::Moved
    }
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let up = parent[parent[i as usize] as usize];
        parent[i as usize] = up;
        i = up;
    }
    i
}

fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        parent[ra.max(rb) as usize] = ra.min(rb);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use swarmex_grid::ascii;

    const FREE: MotionRules = MotionRules {
        congestion: false,
        congestion_distance: 1,
        corners: Corners::Round,
        share_cells: false,
    };

    fn resolve(
        map: &str,
        positions: &[usize],
        wanted: &[usize],
        rules: MotionRules,
        seed: u64,
    ) -> Vec<usize> {
        let truth = ascii::parse(map).unwrap();
        let mut next = Vec::new();
        Resolver::new().resolve(
            &truth,
            positions,
            wanted,
            rules,
            &mut ChaCha8Rng::seed_from_u64(seed),
            &mut next,
        );
        next
    }

    #[test]
    fn swaps_never_happen() {
        for seed in 0..20 {
            assert_eq!(resolve("....\n", &[1, 2], &[2, 1], FREE, seed), vec![1, 2]);
        }
    }

    #[test]
    fn two_robots_wanting_one_cell_one_wins() {
        let mut winners = [0, 0];
        for seed in 0..40 {
            let next = resolve(".....\n", &[0, 2], &[1, 1], FREE, seed);
            assert!(next == vec![1, 2] || next == vec![0, 1], "{next:?}");
            winners[usize::from(next[1] == 1)] += 1;
        }
        assert!(
            winners[0] > 0 && winners[1] > 0,
            "the random order decides: {winners:?}"
        );
    }

    #[test]
    fn a_chain_moves_only_when_the_leader_goes_first() {
        for seed in 0..20 {
            let next = resolve(".....\n", &[0, 1], &[1, 2], FREE, seed);
            assert!(next == vec![1, 2] || next == vec![0, 2], "{next:?}");
        }
    }

    #[test]
    fn illegal_moves_stay() {
        // Into a wall, cutting a corner, or jumping two cells.
        let map = "..\n#.\n";
        assert_eq!(resolve(map, &[0], &[2], FREE, 0), vec![0]);
        assert_eq!(resolve(".#\n..\n", &[0], &[3], FREE, 0), vec![0]);
        assert_eq!(resolve("...\n", &[0], &[2], FREE, 0), vec![0]);
    }

    #[test]
    fn congested_group_moves_one_robot() {
        let rules = MotionRules {
            congestion: true,
            ..FREE
        };
        // Three robots in a row, all moving down: one group, one mover.
        let map = "...\n...\n";
        for seed in 0..20 {
            let next = resolve(map, &[0, 1, 2], &[3, 4, 5], rules, seed);
            let moved = next
                .iter()
                .zip([0, 1, 2])
                .filter(|(a, b)| **a != *b)
                .count();
            assert_eq!(moved, 1, "{next:?}");
        }
        // Two robots three cells apart are not congested.
        assert_eq!(
            resolve("....\n....\n", &[0, 3], &[4, 7], rules, 0),
            vec![4, 7]
        );
        // A robot that wants to stay does not use up the group's move.
        assert_eq!(resolve(map, &[0, 1], &[0, 4], rules, 0), vec![0, 4]);
    }
}
