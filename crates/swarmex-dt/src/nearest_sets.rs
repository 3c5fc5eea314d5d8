//! The two-label transform for teams of any size, in two single-label sweeps: [`NearestBits`]' method
//! with each tie set kept as one source number, or as a shared list where several sources tie.
//!
//! [`NearestBits`]: crate::NearestBits

use crate::nearest_bits::{fits, Beside, Kept, SecondTargets, Seeding, Sweeps};
use crate::sweep::{check_interior, fill_from, unmarked, Ring};
use crate::{Dist, Label, Mask, NO_SOURCE};

/// No source reaches the cell.
const NONE: u32 = u32::MAX;
/// Tie values from here on name a list in the table: `SET + index`.
const SET: u32 = 1 << 31;

/// What [`crate::NearestTwo`] computes, for any number of sources, in the two sweeps of
/// [`crate::NearestBits`]:
///
/// 1. A multi-source sweep gives every cell its nearest distance `d1` and one of the sources at it; the
///    cells where several tie (along the bisectors) then get their whole set `T`, as in `NearestBits`.
///    Most cells have one nearest source, kept as its number; a cell where several tie names a sorted
///    list in a table, made by a union where a tie set grows.
/// 2. For a cell with a single nearest source `a`, the nearest other source's distance `d2`: a second
///    sweep seeded, at every pair of neighbours whose nearest sources differ, with one step from the
///    other cell's `d1`, and spreading only through cells whose single nearest source is `a`.
///
/// Each source's wave is kept out of other sources' cells: mark them `BLOCKED` in the mask.
#[derive(Default)]
pub struct NearestSets {
    /// Phase 1: the nearest distances (shifted up by `shift` bits where a source number shares their
    /// words: see `Packed` in `nearest_bits.rs`), the source each cell kept (its number plus one, 0
    /// for none; then phase 2's regions), and the whole tie values.
    d1: Vec<u64>,
    shift: u32,
    kept: Vec<u32>,
    ties: Vec<u32>,
    table: Table,
    ring: Ring,
    /// The cells that join each sweep, by whole distance: the sources, then phase 2's seeds.
    levels: Vec<Vec<u32>>,
    /// Phase 2's distances and seeds, and the tie completion's buffers.
    seeding: Seeding,
    /// `run_for`'s targets that need a second distance, and the regions that have seeds.
    second: SecondTargets,
    /// Whether phase 1 may pack words (see [`NearestSets::packing`]).
    no_packing: bool,
}

/// The payload bits of phase 1's words: a source number below 256 (words that fit grids of about 12
/// million cells), else below 2048 (about 1.5 million); larger teams are not packed.
const SMALL_INDEX_BITS: u32 = 8;
const INDEX_BITS: u32 = 11;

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

/// A source number plus one: as a set, the tie value of that source alone ([`NONE`] for none).
impl Kept<u32> for u32 {
    #[inline(always)]
    fn as_set(self) -> u32 {
        self.wrapping_sub(1)
    }
}

impl NearestSets {
    /// Returns a kernel with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Returns the kernel with phase 1's packed words allowed (the default) or not: the same as
    /// [`crate::NearestBits::packing`].
    pub fn packing(mut self, allowed: bool) -> Self {
        self.no_packing = !allowed;
        self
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
        self.table.members.clear();
        self.table.lists.clear();
        let mut run = Sweeps::new(
            &mut self.ring,
            &mut self.levels,
            mask,
            corner_cutting,
            sources,
        );
        // The fewest payload bits that number the team, so that the words fit the largest grids.
        let bits = if sources.len() <= 1 << SMALL_INDEX_BITS {
            SMALL_INDEX_BITS
        } else {
            INDEX_BITS
        };
        self.shift = if self.no_packing || sources.len() > 1 << bits || !fits(len, bits) {
            run.first(&mut self.d1, &mut self.kept, |j| j as u32 + 1);
            0
        } else if bits == SMALL_INDEX_BITS {
            run.numbered::<SMALL_INDEX_BITS, u32>(&mut self.d1, &mut self.kept, |k| k as u32);
            bits
        } else {
            run.numbered::<INDEX_BITS, u32>(&mut self.d1, &mut self.kept, |k| k as u32);
            bits
        };
        fill_from(&mut self.ties, &self.kept, |&k| k.as_set());
        // A tie set grows by a union in the table, only where sources tie.
        let table = &mut self.table;
        let mut store = Beside {
            d1: &self.d1,
            shift: self.shift,
            ties: &mut self.ties,
            union: |a, b| table.union(a, b),
        };
        self.seeding.complete(&mut run, &mut store, &mut self.kept);
        self.seeding
            .sweep_second(run, &mut self.second, &self.kept, targets);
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
            dist: Dist(self.d1[p] >> self.shift),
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
                dist: Dist(self.d1[p] >> self.shift),
                source: self.table.sources(t).get(1),
            }
        } else {
            Label {
                // A closed cell's mark (below one step) is no distance.
                dist: unmarked(self.seeding.d2[p]),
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
            Dist(self.d1[p] >> self.shift)
        } else {
            Dist::UNREACHABLE
        }
    }
}
