//! What must be known for an exploration to be complete (SPEC 8).

use swarmex_grid::{moves, step, Corners, Grid, Knowledge, Passable, Terrain, NEIGHBOURS};

/// The cells an exploration must know: R, the free cells reachable from the starts, and B, the obstacles
/// sharing an edge with a cell of R. Tracks how many of them are still unknown.
#[derive(Clone, Debug)]
pub struct Goal {
    member: Vec<bool>,
    total: usize,
    remaining: usize,
    /// Whether a share is reached only when more of it is known (Explore-Bench's `> 0.98`).
    above: bool,
}

impl Goal {
    /// Computes R and B from the robots' starts on the ground truth, and counts which of them `known`
    /// already knows. The map's own unknown cells (true in `unmapped`), obstacles of the truth, are no
    /// part of B.
    pub fn new(
        truth: &Grid<Terrain>,
        known: &Grid<Knowledge>,
        starts: &[usize],
        corners: Corners,
        unmapped: Option<&Grid<bool>>,
    ) -> Self {
        let mut member = vec![false; truth.len()];
        let mut stack: Vec<usize> = Vec::new();
        for &s in starts {
            if !member[s] {
                member[s] = true;
                stack.push(s);
            }
        }
        let mut border = Vec::new();
        while let Some(c) = stack.pop() {
            let reach = moves(truth, c, corners);
            for (&n, &(dx, dy)) in reach.iter().zip(&NEIGHBOURS) {
                if let Some(n) = n {
                    if !member[n] {
                        member[n] = true;
                        stack.push(n);
                    }
                } else if dx == 0 || dy == 0 {
                    if let Some(n) = truth.offset(c, dx, dy) {
                        if truth[n] == Terrain::Obstacle && !unmapped.is_some_and(|u| u[n]) {
                            border.push(n);
                        }
                    }
                }
            }
        }
        for b in border {
            member[b] = true;
        }
        Self::counted(member, known, false)
    }

    /// The goal of the cells `member` marks (a team with footprints: see `footprint.rs`), with what
    /// `known` knows of them counted.
    pub(crate) fn of_cells(member: Vec<bool>, known: &Grid<Knowledge>) -> Self {
        Self::counted(member, known, false)
    }

    /// The goal of the cells `member` marks, with what `known` knows of them counted.
    fn counted(member: Vec<bool>, known: &Grid<Knowledge>, above: bool) -> Self {
        let total = member.iter().filter(|&&m| m).count();
        let remaining = (0..known.len())
            .filter(|&c| member[c] && known[c].is_unknown())
            .count();
        Goal {
            member,
            total,
            remaining,
            above,
        }
    }

    /// Explore-Bench's measure (`coverage_cells = "mapped"`): every cell that is not the map's own
    /// unknown (true in `unmapped`), a share reached when more of them than it is known.
    pub fn mapped(known: &Grid<Knowledge>, unmapped: Option<&Grid<bool>>) -> Self {
        let member = (0..known.len())
            .map(|c| !unmapped.is_some_and(|u| u[c]))
            .collect();
        Self::counted(member, known, true)
    }

    /// Returns the same cells to know, counted again on `known`.
    pub fn recounted(&self, known: &Grid<Knowledge>) -> Goal {
        Self::counted(self.member.clone(), known, self.above)
    }

    /// Records that cell `c` has just become known.
    #[inline]
    pub fn record(&mut self, c: usize) {
        if self.member[c] {
            self.remaining -= 1;
        }
    }

    /// Returns true when every cell of R and B is known.
    pub fn is_complete(&self) -> bool {
        self.remaining == 0
    }

    /// Returns |R| + |B|.
    pub fn total(&self) -> usize {
        self.total
    }

    /// Returns how many cells of R and B are still unknown.
    pub fn remaining(&self) -> usize {
        self.remaining
    }

    /// Returns the known fraction of R and B, in [0, 1].
    pub fn known_fraction(&self) -> f64 {
        if self.total == 0 {
            1.0
        } else {
            (self.total - self.remaining) as f64 / self.total as f64
        }
    }

    /// Returns true when at least the share `coverage` (in (0, 1]) of R and B is known: `known >=
    /// coverage x total`, with a relative tolerance of 1e-12 so that a share written in decimal (0.9 of
    /// 1000 cells) means what it says whatever its binary rounding. Under Explore-Bench's measure, when
    /// `known / total > coverage` as it computes it (or every cell is known).
    pub fn reaches(&self, coverage: f64) -> bool {
        let known = (self.total - self.remaining) as f64;
        match self.above {
            true => self.remaining == 0 || known / self.total as f64 > coverage,
            false => known >= coverage * self.total as f64 * (1.0 - 1e-12),
        }
    }

    /// Returns true when cell `c` belongs to R or B.
    pub fn contains(&self, c: usize) -> bool {
        self.member[c]
    }
}

/// Returns true when some unknown cell can be reached from the robots on the known map (unknown cells
/// passable, known obstacles not, corner rule on known obstacles): SPEC 8's second form of "incomplete".
pub fn unknown_reachable(known: &Grid<Knowledge>, robots: &[usize], corners: Corners) -> bool {
    let mut seen = vec![false; known.len()];
    let mut stack: Vec<usize> = robots.to_vec();
    for &r in robots {
        seen[r] = true;
    }
    while let Some(c) = stack.pop() {
        if known[c].is_unknown() {
            return true;
        }
        for &(dx, dy) in &NEIGHBOURS {
            if let Some(n) = step(known, c, dx, dy, corners) {
                if !seen[n] && known[n].is_passable() {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarmex_grid::ascii;

    #[test]
    fn corner_only_obstacles_are_not_required() {
        // The free region is the left column and the middle; the obstacle at (2,0) touches R at a corner only.
        let truth = ascii::parse("..#\n...\n###\n").unwrap();
        let known = truth.same_size(Knowledge::Unknown);
        let goal = Goal::new(&truth, &known, &[0], Corners::Round, None);
        // R: 5 free cells. B: (2,0) shares an edge with (1,0) and (2,1): in B; the bottom row: in B.
        assert_eq!(goal.total(), 9);
        let truth = ascii::parse(".#.\n#..\n").unwrap();
        let goal = Goal::new(
            &truth,
            &truth.same_size(Knowledge::Unknown),
            &[0],
            Corners::Round,
            None,
        );
        // (0,0) is boxed in by the corner rule: R = {(0,0)}, B = {(1,0), (0,1)}.
        assert_eq!(goal.total(), 3);
        assert!(!goal.contains(truth.index(2, 0)));
    }

    #[test]
    fn unknown_reachable_respects_known_walls() {
        let known = ascii::parse("..#..\n..#..\n")
            .unwrap()
            .map(|t| Knowledge::sensed(*t));
        let mut k = known.clone();
        assert!(!unknown_reachable(&k, &[0], Corners::Round));
        k[4] = Knowledge::Unknown;
        assert!(!unknown_reachable(&k, &[0], Corners::Round));
        k[1] = Knowledge::Unknown;
        assert!(unknown_reachable(&k, &[0], Corners::Round));
    }
}
