//! The two-label transform for teams of at most 64 sources, in two single-label sweeps.

use crate::{Dist, Label, Mask, DIAG, NO_SOURCE, OPEN, UNIT, WALL};

/// The largest team [`NearestBits`] handles: one bit per source.
pub const MAX_SOURCES: usize = 64;

/// What [`crate::NearestTwo`] computes, for at most [`MAX_SOURCES`] sources, in two sweeps of one label per
/// cell instead of one sweep of two:
///
/// 1. A multi-source sweep gives every cell its nearest distance `d1` and the *set* `T` of the sources at
///    that distance, as a bit set: `T(c)` is the union of `T(p)` over the predecessors `p` on shortest
///    paths, because a source nearest at `c` is nearest at every cell of its shortest path to `c`.
/// 2. For a cell with one nearest source `a`, the nearest other source's distance `d2` is the shortest
///    path that reaches `c` either in one step from a cell whose nearest sources are not just `{a}` (at
///    `d1` of that cell plus the step), or through cells whose only nearest source is `a` (at their `d2`
///    plus the step): a second sweep seeded with the first kind and spreading over the second.
///
/// Each source's wave is kept out of other sources' cells: mark them `BLOCKED` in the mask.
#[derive(Default)]
pub struct NearestBits {
    d1: Vec<u64>,
    ties: Vec<u64>,
    d2: Vec<u64>,
    buckets: [Vec<u32>; 3],
    /// Phase 2's queue: one vector per whole distance, since its seeds start anywhere.
    levels: Vec<Vec<u32>>,
}

impl NearestBits {
    /// Returns a kernel with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Computes every cell's labels from `sources` (distinct padded indices of interior cells, at most
    /// [`MAX_SOURCES`]), moving as [`crate::DistanceTransform::run`] does.
    pub fn run(&mut self, mask: &Mask, sources: &[u32], corner_cutting: bool) {
        assert!(
            sources.len() <= MAX_SOURCES,
            "at most {MAX_SOURCES} sources"
        );
        let stride = mask.stride();
        for &s in sources {
            let (x, y) = (s as usize % stride, s as usize / stride);
            assert!(
                (1..=mask.width()).contains(&x) && (1..=mask.height()).contains(&y),
                "source {s} is not an interior cell of the padded mask"
            );
        }
        self.nearest(mask, sources, corner_cutting);
        self.spread_second(mask, corner_cutting);
    }

    /// Phase 1: `d1` and the tie sets.
    fn nearest(&mut self, mask: &Mask, sources: &[u32], corner_cutting: bool) {
        let len = mask.len();
        self.d1.clear();
        self.d1.resize(len, u64::MAX);
        self.ties.clear();
        self.ties.resize(len, 0);
        let (d, ties) = (&mut self.d1, &mut self.ties);
        let cells = mask.bytes();
        let stride = mask.stride();
        let [current, next, later] = &mut self.buckets;
        let (mut n_current, mut n_next, mut n_later) = (0usize, 0usize, 0usize);
        for b in [&mut *current, &mut *next, &mut *later] {
            if b.len() < 64 + sources.len() {
                b.resize(64 + sources.len(), 0);
            }
        }
        for (j, &s) in sources.iter().enumerate() {
            d[s as usize] = 0;
            ties[s as usize] = 1 << j;
            current[n_current] = s;
            n_current += 1;
        }
        let cut = corner_cutting as u64;
        let mut k = 0u64;
        while n_current + n_next + n_later > 0 {
            for &c in &current[..n_current] {
                let c = c as usize;
                let dc = d[c];
                if dc >> 32 != k {
                    continue; // stale: the cell improved into an earlier bucket
                }
                if next.len() < n_next + 8 {
                    next.resize(2 * next.len() + 8, 0);
                }
                if later.len() < n_later + 4 {
                    later.resize(2 * later.len() + 4, 0);
                }
                let tc = ties[c];
                let (north, west, east, south) = (c - stride, c - 1, c + 1, c + stride);
                let closed = |n: usize| ((cells[n] != OPEN) as u64).wrapping_neg();
                let side = |n: usize| (cells[n] != WALL) as u64 | cut;
                let (sn, sw, se, ss) = (side(north), side(west), side(east), side(south));
                let mut relax = |n: usize, cand: u64, bucket: &mut Vec<u32>, len: &mut usize| {
                    let old = d[n];
                    let better = cand < old;
                    let equal = (cand == old) & (cand != u64::MAX);
                    d[n] = if better { cand } else { old };
                    let keep = (!better as u64).wrapping_neg();
                    let add = ((better | equal) as u64).wrapping_neg();
                    ties[n] = (ties[n] & keep) | (tc & add);
                    bucket[*len] = n as u32;
                    *len += (better & (cand >> 32 != old >> 32)) as usize;
                };
                for n in [north, west, east, south] {
                    relax(n, (dc + UNIT) | closed(n), next, &mut n_next);
                }
                let diag = dc + DIAG;
                let diagonals = [
                    (north - 1, sn & sw),
                    (north + 1, sn & se),
                    (south - 1, ss & sw),
                    (south + 1, ss & se),
                ];
                let (bucket, len) = if diag >> 32 == k + 1 {
                    (&mut *next, &mut n_next)
                } else {
                    (&mut *later, &mut n_later)
                };
                for (n, ok) in diagonals {
                    relax(n, diag | closed(n) | (ok ^ 1).wrapping_neg(), bucket, len);
                }
            }
            std::mem::swap(current, next);
            std::mem::swap(next, later);
            n_current = n_next;
            n_next = n_later;
            n_later = 0;
            k += 1;
        }
    }

    /// Phase 2: `d2` of the cells with one nearest source.
    fn spread_second(&mut self, mask: &Mask, corner_cutting: bool) {
        let len = mask.len();
        self.d2.clear();
        self.d2.resize(len, u64::MAX);
        for level in &mut self.levels {
            level.clear();
        }
        let cells = mask.bytes();
        let stride = mask.stride();
        let (d1, ties, d2) = (&self.d1, &self.ties, &mut self.d2);
        let levels = &mut self.levels;
        // The eight moves into a cell: (offset of the origin, cost, offsets of the two side cells).
        let s = stride as isize;
        let moves: [(isize, u64, isize, isize); 8] = [
            (-s, UNIT, 0, 0),
            (-1, UNIT, 0, 0),
            (1, UNIT, 0, 0),
            (s, UNIT, 0, 0),
            (-s - 1, DIAG, -s, -1),
            (-s + 1, DIAG, -s, 1),
            (s - 1, DIAG, s, -1),
            (s + 1, DIAG, s, 1),
        ];
        let legal = |c: usize, (_, cost, a, b): (isize, u64, isize, isize)| {
            cost == UNIT
                || corner_cutting
                || (cells[(c as isize + a) as usize] != WALL
                    && cells[(c as isize + b) as usize] != WALL)
        };
        let single = |t: u64| t != 0 && t & (t - 1) == 0;
        // Seeds: one step from a cell whose nearest sources are not exactly this cell's one.
        for c in stride + 1..len - stride - 1 {
            let tc = ties[c];
            if cells[c] != OPEN || !single(tc) {
                continue;
            }
            // Inside a region every neighbour has the same nearest source: no seed (walls and
            // unreached cells have no sources and count as different, which the loop below sorts out).
            let differ = moves
                .iter()
                .fold(0, |acc, m| acc | (ties[(c as isize + m.0) as usize] ^ tc));
            if differ == 0 {
                continue;
            }
            let mut best = u64::MAX;
            for m in moves {
                let p = (c as isize + m.0) as usize;
                if d1[p] != u64::MAX && ties[p] != ties[c] && legal(c, m) {
                    best = best.min(d1[p] + m.1);
                }
            }
            if best != u64::MAX {
                d2[c] = best;
                let level = (best >> 32) as usize;
                if levels.len() <= level {
                    levels.resize_with(level + 1, Vec::new);
                }
                levels[level].push(c as u32);
            }
        }
        // Spread through cells with the same single nearest source: the branch-free bucket sweep of the
        // single-label DT, with the seeds of each whole distance joining when the sweep reaches it.
        let [current, next, later] = &mut self.buckets;
        let (mut n_current, mut n_next, mut n_later) = (0usize, 0usize, 0usize);
        let cut = corner_cutting as u64;
        let mut k = 0usize;
        while k < levels.len() || n_current + n_next + n_later > 0 {
            if let Some(seeds) = levels.get(k) {
                if current.len() < n_current + seeds.len() {
                    current.resize(n_current + seeds.len() + 64, 0);
                }
                current[n_current..n_current + seeds.len()].copy_from_slice(seeds);
                n_current += seeds.len();
            }
            for &c in &current[..n_current] {
                let c = c as usize;
                let dc = d2[c];
                if (dc >> 32) as usize != k {
                    continue; // stale: improved into an earlier bucket
                }
                if next.len() < n_next + 8 {
                    next.resize(2 * next.len() + 8, 0);
                }
                if later.len() < n_later + 4 {
                    later.resize(2 * later.len() + 4, 0);
                }
                let tc = ties[c];
                let (north, west, east, south) = (c - stride, c - 1, c + 1, c + stride);
                // All ones unless the neighbour is open and has this cell's single nearest source.
                let closed =
                    |n: usize| (((cells[n] != OPEN) | (ties[n] != tc)) as u64).wrapping_neg();
                let side = |n: usize| (cells[n] != WALL) as u64 | cut;
                let (sn, sw, se, ss) = (side(north), side(west), side(east), side(south));
                let mut relax = |n: usize, cand: u64, bucket: &mut Vec<u32>, len: &mut usize| {
                    let old = d2[n];
                    let better = cand < old;
                    d2[n] = if better { cand } else { old };
                    bucket[*len] = n as u32;
                    *len += (better & (cand >> 32 != old >> 32)) as usize;
                };
                for n in [north, west, east, south] {
                    relax(n, (dc + UNIT) | closed(n), next, &mut n_next);
                }
                let diag = dc + DIAG;
                let diagonals = [
                    (north - 1, sn & sw),
                    (north + 1, sn & se),
                    (south - 1, ss & sw),
                    (south + 1, ss & se),
                ];
                let (bucket, len) = if (diag >> 32) as usize == k + 1 {
                    (&mut *next, &mut n_next)
                } else {
                    (&mut *later, &mut n_later)
                };
                for (n, ok) in diagonals {
                    relax(n, diag | closed(n) | (ok ^ 1).wrapping_neg(), bucket, len);
                }
            }
            std::mem::swap(current, next);
            std::mem::swap(next, later);
            n_current = n_next;
            n_next = n_later;
            n_later = 0;
            k += 1;
        }
    }

    /// Returns the nearest source of padded cell `p` (the lowest-numbered one on a tie) and its distance.
    #[inline]
    pub fn first(&self, p: usize) -> Label {
        if self.d1[p] == u64::MAX {
            return Label {
                dist: Dist::UNREACHABLE,
                source: NO_SOURCE,
            };
        }
        Label {
            dist: Dist(self.d1[p]),
            source: self.ties[p].trailing_zeros(),
        }
    }

    /// Returns the second-nearest distance of padded cell `p`: the nearest distance again where sources
    /// tie (with the second-lowest tied source), else the nearest other source's distance (whose source
    /// is not tracked: [`NO_SOURCE`]).
    #[inline]
    pub fn second(&self, p: usize) -> Label {
        let t = self.ties[p];
        if t & t.wrapping_sub(1) != 0 {
            let rest = t & (t - 1);
            Label {
                dist: Dist(self.d1[p]),
                source: rest.trailing_zeros(),
            }
        } else {
            Label {
                dist: Dist(self.d2[p]),
                source: NO_SOURCE,
            }
        }
    }

    /// Calls `f` with every source tied with the nearest distance at padded cell `p` beyond the first two.
    pub fn for_each_extra_tie(&self, p: usize, mut f: impl FnMut(u32)) {
        let mut t = self.ties[p];
        t &= t.wrapping_sub(1);
        t &= t.wrapping_sub(1);
        while t != 0 {
            f(t.trailing_zeros());
            t &= t - 1;
        }
    }

    /// Returns source `j`'s distance at padded cell `p` where `j` is a nearest source, else
    /// `UNREACHABLE`: exact along every shortest path from `j` to a cell where it is nearest.
    #[inline]
    pub fn dist_from(&self, p: usize, j: u32) -> Dist {
        if self.ties[p] >> j & 1 == 1 {
            Dist(self.d1[p])
        } else {
            Dist::UNREACHABLE
        }
    }
}
