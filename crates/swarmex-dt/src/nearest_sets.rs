//! The two-label transform for teams of any size, in two single-label sweeps: [`NearestBits`]' method
//! with each tie set kept as one source number, or as a shared list where several sources tie.
//!
//! [`NearestBits`]: crate::NearestBits

use crate::nearest_bits::{fill_second, forward, seed_pairs, SecondRun, SecondTargets, Seeds};
use crate::sweep::{
    check_interior, fill_marked, get, lower, prefetch, requeue, set, unmarked, Ring, Visit, Wave,
};
use crate::{Dist, Label, Mask, NO_SOURCE, OPEN};

/// No source reaches the cell.
const NONE: u32 = u32::MAX;
/// Tie values from here on name a list in the table: `SET + index`.
const SET: u32 = 1 << 31;

/// What [`crate::NearestTwo`] computes, for any number of sources, in the two sweeps of
/// [`crate::NearestBits`]:
///
/// 1. A multi-source sweep gives every cell its nearest distance `d1` and the set `T` of the sources at
///    it. Most cells have one nearest source, kept as its number; a cell where several tie (along the
///    bisectors) names a sorted list in a table, made when two waves meet it at equal distance. `T(c)` is
///    final when `c` is settled, since every predecessor on a shortest path was settled before it.
/// 2. For a cell with a single nearest source `a`, the nearest other source's distance `d2`: a second
///    sweep seeded, at every pair of neighbours whose nearest sources differ, with one step from the
///    other cell's `d1`, and spreading only through cells whose single nearest source is `a`.
///
/// Each source's wave is kept out of other sources' cells: mark them `BLOCKED` in the mask.
#[derive(Default)]
pub struct NearestSets {
    d1: Vec<u64>,
    ties: Vec<u32>,
    d2: Vec<u64>,
    table: Table,
    ring: Ring,
    /// The cells that join each sweep, by whole distance: the sources, then phase 2's seeds.
    levels: Vec<Vec<u32>>,
    /// The cells phase 2's seeds reached, each once: the first `seeds` of `seeded`.
    seeded: Vec<u32>,
    seeds: usize,
    /// `run_for`'s targets that need a second distance, and the regions that have seeds.
    second: SecondTargets,
    /// Phase 2's regions: a cell's single nearest source plus one, or 0.
    region: Vec<u32>,
}

/// The tie lists: sorted source numbers, stored end to end.
#[derive(Default)]
struct Table {
    members: Vec<u32>,
    /// Each list's `(start, length)` in `members`.
    lists: Vec<(u32, u32)>,
}

impl Table {
    /// Returns the sources of tie value `t` (not [`NONE`]) in ascending order.
    #[inline]
    fn sources(&self, t: u32) -> Sources<'_> {
        if t >= SET {
            let (start, len) = self.lists[(t - SET) as usize];
            Sources::Many(&self.members[start as usize..(start + len) as usize])
        } else {
            Sources::One(t)
        }
    }

    /// Returns the tie value of the union of `a` and `b` (neither [`NONE`]), as a new list.
    fn union(&mut self, a: u32, b: u32) -> u32 {
        let start = self.members.len();
        let (mut i, mut j) = (0, 0);
        let (la, lb) = (self.sources(a).len(), self.sources(b).len());
        while i < la || j < lb {
            let x = (i < la).then(|| self.sources(a).get(i));
            let y = (j < lb).then(|| self.sources(b).get(j));
            let next = match (x, y) {
                (Some(x), Some(y)) if x == y => {
                    i += 1;
                    j += 1;
                    x
                }
                (Some(x), Some(y)) if x < y => {
                    i += 1;
                    x
                }
                (Some(x), None) => {
                    i += 1;
                    x
                }
                (_, Some(y)) => {
                    j += 1;
                    y
                }
                (None, None) => unreachable!("the loop runs while one list has members"),
            };
            self.members.push(next);
        }
        let len = self.members.len() - start;
        assert!(
            self.lists.len() < (NONE - SET) as usize,
            "too many tie lists"
        );
        self.lists.push((start as u32, len as u32));
        SET + (self.lists.len() - 1) as u32
    }
}

/// The sources of one cell.
enum Sources<'a> {
    One(u32),
    Many(&'a [u32]),
}

impl Sources<'_> {
    fn len(&self) -> usize {
        match self {
            Sources::One(_) => 1,
            Sources::Many(m) => m.len(),
        }
    }

    fn get(&self, k: usize) -> u32 {
        match self {
            Sources::One(j) => *j,
            Sources::Many(m) => m[k],
        }
    }

    fn contains(&self, j: u32) -> bool {
        match self {
            Sources::One(s) => *s == j,
            Sources::Many(m) => m.binary_search(&j).is_ok(),
        }
    }
}

/// Phase 1's wave: the nearest distance, and the sources at it; closed cells are marked in the
/// distances ([`crate::sweep::marked`]; their tie value stays [`NONE`]), so that a step reads no mask
/// byte. (Unchecked indexing: see [`Wave`].)
struct Nearest<'a> {
    d: &'a mut [u64],
    ties: &'a mut [u32],
    table: &'a mut Table,
    /// The tie value of the cell being spread from.
    from: u32,
}

impl Wave for Nearest<'_> {
    const MARKED: bool = true;

    fn len(&self) -> usize {
        self.d.len().min(self.ties.len())
    }

    #[inline(always)]
    fn dist(&self, c: usize) -> u64 {
        get(self.d, c)
    }

    #[inline(always)]
    fn enter(&mut self, c: usize) {
        self.from = get(self.ties, c);
    }

    #[inline(always)]
    fn prefetch(&self, west: usize) {
        for c in [west, west + 2] {
            prefetch(self.d, c);
            prefetch(self.ties, c);
        }
    }

    #[inline(always)]
    fn offer(&mut self, n: usize, cand: u64) -> bool {
        let old = lower(self.d, n, cand);
        let t = get(self.ties, n);
        // Better: the origin's sources replace the cell's (a select, not a branch).
        set(self.ties, n, if cand < old { self.from } else { t });
        if cand == old && cand != u64::MAX && t != self.from {
            // Two waves meet at equal distance: rare, off the bisectors.
            let u = self.table.union(t, self.from);
            set(self.ties, n, u);
        }
        requeue(old, cand)
    }
}

impl NearestSets {
    /// Returns a kernel with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Computes every cell's labels from `sources` (distinct padded indices of interior cells, fewer
    /// than 2^31), moving as [`crate::DistanceTransform::run`] does.
    pub fn run(&mut self, mask: &Mask, sources: &[u32], corner_cutting: bool) {
        self.sweep(mask, sources, corner_cutting, None);
    }

    /// Like [`NearestSets::run`], but phase 2 (the second distances) stops once every cell of `targets`
    /// that needs one has it. The targets then hold exact labels, as every cell does after `run`;
    /// other cells may lack their second distance. Phase 1 covers everything reachable either way.
    pub fn run_for(&mut self, mask: &Mask, sources: &[u32], corner_cutting: bool, targets: &[u32]) {
        check_interior(mask, targets);
        self.sweep(mask, sources, corner_cutting, Some(targets));
    }

    fn sweep(
        &mut self,
        mask: &Mask,
        sources: &[u32],
        corner_cutting: bool,
        targets: Option<&[u32]>,
    ) {
        assert!(sources.len() < SET as usize, "fewer than 2^31 sources");
        check_interior(mask, sources);
        let len = mask.len();
        fill_marked(&mut self.d1, mask);
        self.ties.clear();
        self.ties.resize(len, NONE);
        self.table.members.clear();
        self.table.lists.clear();
        // Emptied, not dropped: phase 2 fills the later levels again, into the same allocations.
        if self.levels.is_empty() {
            self.levels.push(Vec::new());
        }
        for level in &mut self.levels {
            level.clear();
        }
        for (j, &s) in sources.iter().enumerate() {
            self.d1[s as usize] = 0;
            self.ties[s as usize] = j as u32;
            self.levels[0].push(s);
        }
        let mut nearest = Nearest {
            d: &mut self.d1,
            ties: &mut self.ties,
            table: &mut self.table,
            from: NONE,
        };
        self.ring
            .sweep(mask, corner_cutting, &self.levels, &mut nearest, |_| {
                Visit::Spread
            });
        self.seed_second(mask, corner_cutting);
        let run = SecondRun {
            ring: &mut self.ring,
            mask,
            corner_cutting,
            levels: &mut self.levels,
            seeded: &self.seeded[..self.seeds],
            d2: &mut self.d2,
            targets,
        };
        self.second.sweep(run, &self.region);
    }

    /// Phase 2's seeds: every cell with a single nearest source, one step from a reached cell whose
    /// nearest sources are not exactly that one, gets the shortest such step as its first `d2`, and
    /// joins the sweep at that whole distance.
    fn seed_second(&mut self, mask: &Mask, corner_cutting: bool) {
        let len = mask.len();
        for level in &mut self.levels {
            level.clear();
        }
        let cells = mask.bytes();
        let stride = mask.stride();
        let single = |t: u32| t < SET;
        self.region.clear();
        self.region
            .extend(cells.iter().zip(&self.ties).map(|(&b, &t)| {
                if b == OPEN && single(t) {
                    t + 1
                } else {
                    0
                }
            }));
        fill_second(&mut self.d2, &self.region);
        let (d1, ties) = (&self.d1, &self.ties);
        let mut seeds = Seeds::new(&mut self.d2, &mut self.seeded);
        let forward = forward(stride);
        // A pair differs when both cells are reached and their nearest sources are not the same (two
        // list values may hold the same sources, but a seed is only ever given to a single-source cell,
        // which differs from any list).
        let differs = |a: u32, b: u32| (a != b) & (a != NONE) & (b != NONE);
        for c in stride..len - stride - 1 {
            if ties[c] != NONE {
                seed_pairs(
                    c,
                    &forward,
                    cells,
                    |p| ties[p],
                    |p| d1[p],
                    corner_cutting,
                    &differs,
                    &mut seeds,
                );
            }
        }
        self.seeds = seeds.finish();
    }

    /// Returns the nearest source of padded cell `p` (the lowest-numbered one on a tie) and its distance.
    #[inline]
    pub fn first(&self, p: usize) -> Label {
        let t = self.ties[p];
        if t == NONE {
            return Label {
                dist: Dist::UNREACHABLE,
                source: NO_SOURCE,
            };
        }
        Label {
            dist: Dist(self.d1[p]),
            source: self.table.sources(t).get(0),
        }
    }

    /// Returns the second-nearest distance of padded cell `p`: the nearest distance again where sources
    /// tie (with the second-lowest tied source), else the nearest other source's distance (whose source
    /// is not tracked: [`NO_SOURCE`]).
    #[inline]
    pub fn second(&self, p: usize) -> Label {
        let t = self.ties[p];
        if t != NONE && t >= SET {
            Label {
                dist: Dist(self.d1[p]),
                source: self.table.sources(t).get(1),
            }
        } else {
            Label {
                // A closed cell's mark (below one step) is no distance.
                dist: unmarked(self.d2[p]),
                source: NO_SOURCE,
            }
        }
    }

    /// Calls `f` with every source tied with the nearest distance at padded cell `p` beyond the first two.
    pub fn for_each_extra_tie(&self, p: usize, mut f: impl FnMut(u32)) {
        let t = self.ties[p];
        if t != NONE {
            let s = self.table.sources(t);
            for k in 2..s.len() {
                f(s.get(k));
            }
        }
    }

    /// Returns source `j`'s distance at padded cell `p` where `j` is a nearest source, else
    /// `UNREACHABLE`: exact along every shortest path from `j` to a cell where it is nearest.
    #[inline]
    pub fn dist_from(&self, p: usize, j: u32) -> Dist {
        let t = self.ties[p];
        if t != NONE && self.table.sources(t).contains(j) {
            Dist(self.d1[p])
        } else {
            Dist::UNREACHABLE
        }
    }
}
