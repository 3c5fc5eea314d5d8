//! The two ways the two-label kernel keeps a cell's set of nearest sources: [`BitSets`] (a bit per
//! source, for teams of at most 64) and [`TieLists`] (one source number, or a shared sorted list where
//! several tie, for teams of any size). Each holds phase 1's arrays in its own layout, runs phase 1 into
//! them, and reads them back.

use super::kept::{BitSet, KeptSource, SourceBit, SourceNumber};
use super::phase1::{fits, low_bits, Run};
use super::phase2::{SecondDistances, TargetCounts};
use super::ties::{SetsBeside, SetsInWords};
use crate::wave::fill_from;
use crate::Dist;

/// A layout of phase 1's arrays: how the kernel keeps each cell's nearest distance and tie set.
pub trait TieSets: sealed::Layout {}

pub(crate) mod sealed {
    use super::*;

    /// What the kernel asks of a layout (sealed: the two layouts of this crate are the only ones).
    pub trait Layout: Default {
        /// The largest team the layout numbers.
        const MAX_SOURCES: usize;
        /// Runs phase 1 and its tie completion, which also seeds phase 2 in `second`.
        fn nearest(&mut self, run: &mut Run<'_>, second: &mut SecondDistances, packing: bool);
        /// Runs phase 2 over the regions phase 1 left.
        fn spread_second(
            &self,
            run: Run<'_>,
            second: &mut SecondDistances,
            counts: &mut TargetCounts,
            targets: Option<&[u32]>,
        );
        /// The nearest distance of a reached padded cell.
        fn d1(&self, p: usize) -> Dist;
        /// The lowest-numbered nearest source of padded cell `p`, `None` where no source reached it.
        fn lowest(&self, p: usize) -> Option<u32>;
        /// The second-lowest nearest source, where several tie.
        fn second_tied(&self, p: usize) -> Option<u32>;
        /// Calls `f` with every nearest source beyond the first two.
        fn for_each_extra(&self, p: usize, f: impl FnMut(u32));
        /// Whether source `j` is among the nearest of padded cell `p`.
        fn holds(&self, p: usize, j: u32) -> bool;
    }
}

use sealed::Layout;

/// The largest team whose tie sets share phase 1's words (a bit per source below the distance).
const WORD_SOURCES: usize = 16;
/// The payload bits of those words.
const SOURCE_BITS: u32 = 16;
/// The payload bits of phase 1's words for larger teams: a source number below 64.
const NUMBER_BITS: u32 = 6;

/// Tie sets as bit sets, for teams of at most 64 sources ([`crate::NearestBits`]). For teams of up to 16
/// on grids where the words hold them ([`fits`]), each cell's distance and tie set share one word;
/// otherwise phase 1 keeps a source number (packed with the distance where it fits, else beside it) and
/// the sets are an array of their own.
#[derive(Default)]
pub struct BitSets {
    /// Phase 1's distances, shifted up by `shift` bits where a source shares their words.
    d1: Vec<u64>,
    shift: u32,
    /// Whether the words hold the tie sets (then `kept_bits` holds each cell's source bit, and its
    /// phase 2 region), or `kept` the source numbers and `ties` the sets.
    in_words: bool,
    kept_bits: Vec<SourceBit>,
    kept: Vec<SourceNumber<u8>>,
    ties: Vec<BitSet>,
}

impl BitSets {
    /// The tie set of padded cell `p`: empty where no source reaches it.
    #[inline(always)]
    fn set(&self, p: usize) -> u64 {
        if self.in_words {
            self.d1[p] & low_bits(self.shift)
        } else {
            self.ties[p].0
        }
    }
}

impl TieSets for BitSets {}

impl Layout for BitSets {
    const MAX_SOURCES: usize = 64;

    fn nearest(&mut self, run: &mut Run<'_>, second: &mut SecondDistances, packing: bool) {
        let len = run.mask.len();
        let pack = |payload| packing && fits(len, payload);
        self.in_words = run.sources.len() <= WORD_SOURCES && pack(SOURCE_BITS);
        if self.in_words {
            self.shift = SOURCE_BITS;
            run.packed::<SOURCE_BITS>(&mut self.d1, |j| 1 << j);
            // Sixteen bits per cell, so that the border scan runs eight cells per instruction.
            fill_from(&mut self.kept_bits, &self.d1, |&w| SourceBit(w as u16));
            let mut store = SetsInWords::<SOURCE_BITS>(&mut self.d1);
            second.complete(run, &mut store, &mut self.kept_bits);
        } else {
            if pack(NUMBER_BITS) {
                self.shift = NUMBER_BITS;
                run.numbered::<NUMBER_BITS, _>(&mut self.d1, &mut self.kept, |k| {
                    SourceNumber(k as u8)
                });
            } else {
                self.shift = 0;
                run.first(&mut self.d1, &mut self.kept, |j| SourceNumber(j as u8 + 1));
            }
            fill_from(&mut self.ties, &self.kept, |&k| k.as_set());
            let mut store = SetsBeside {
                d1: &self.d1,
                shift: self.shift,
                ties: &mut self.ties,
                union: |a: BitSet, b: BitSet| BitSet(a.0 | b.0),
            };
            second.complete(run, &mut store, &mut self.kept);
        }
    }

    fn spread_second(
        &self,
        run: Run<'_>,
        second: &mut SecondDistances,
        counts: &mut TargetCounts,
        targets: Option<&[u32]>,
    ) {
        if self.in_words {
            second.spread(run, counts, &self.kept_bits, targets);
        } else {
            second.spread(run, counts, &self.kept, targets);
        }
    }

    #[inline(always)]
    fn d1(&self, p: usize) -> Dist {
        Dist(self.d1[p] >> self.shift)
    }

    #[inline(always)]
    fn lowest(&self, p: usize) -> Option<u32> {
        let t = self.set(p);
        (t != 0).then(|| t.trailing_zeros())
    }

    #[inline(always)]
    fn second_tied(&self, p: usize) -> Option<u32> {
        let rest = self.set(p);
        let rest = rest & rest.wrapping_sub(1);
        (rest != 0).then(|| rest.trailing_zeros())
    }

    fn for_each_extra(&self, p: usize, mut f: impl FnMut(u32)) {
        let mut t = self.set(p);
        t &= t.wrapping_sub(1);
        t &= t.wrapping_sub(1);
        while t != 0 {
            f(t.trailing_zeros());
            t &= t - 1;
        }
    }

    #[inline(always)]
    fn holds(&self, p: usize, j: u32) -> bool {
        self.set(p) >> j & 1 == 1
    }
}

/// A tie value of [`TieLists`]: a source number, a list in the table (`LIST + index`), or [`NONE`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(transparent)]
pub(crate) struct TieValue(u32);

/// No source reaches the cell.
const NONE: TieValue = TieValue(u32::MAX);
/// Tie values from here on name a list in the table.
const LIST: u32 = 1 << 31;

impl KeptSource<TieValue> for SourceNumber<u32> {
    /// The tie value of that source alone ([`NONE`] for none).
    #[inline(always)]
    fn as_set(self) -> TieValue {
        TieValue(self.0.wrapping_sub(1))
    }
}

/// The tie lists: sorted source numbers, stored end to end.
#[derive(Default)]
struct Table {
    members: Vec<u32>,
    /// Each list's `(start, length)` in `members`.
    lists: Vec<(u32, u32)>,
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

impl Table {
    /// Returns the sources of tie value `t` (not [`NONE`]) in ascending order.
    #[inline]
    fn sources(&self, t: TieValue) -> Sources<'_> {
        if t.0 >= LIST {
            let (start, len) = self.lists[(t.0 - LIST) as usize];
            Sources::Many(&self.members[start as usize..(start + len) as usize])
        } else {
            Sources::One(t.0)
        }
    }

    /// Returns the tie value of the union of `a` and `b` (neither [`NONE`]), as a new list.
    fn union(&mut self, a: TieValue, b: TieValue) -> TieValue {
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
            self.lists.len() < (NONE.0 - LIST) as usize,
            "too many tie lists"
        );
        self.lists.push((start as u32, len as u32));
        TieValue(LIST + (self.lists.len() - 1) as u32)
    }
}

/// The payload bits of the lists' phase 1 words: a source number below 256 (words that fit grids of
/// about 12 million cells), else below 2048 (about 1.5 million); larger teams are not packed.
const SMALL_NUMBER_BITS: u32 = 8;
const LARGE_NUMBER_BITS: u32 = 11;

/// Tie sets as one source number per cell, or where several sources tie a sorted list in a table made
/// by a union where a set grows: teams of any size ([`crate::NearestSets`]).
#[derive(Default)]
pub struct TieLists {
    /// Phase 1's distances (shifted up by `shift` bits where a source number shares their words), the
    /// source each cell kept (then phase 2's regions), and the whole tie values.
    d1: Vec<u64>,
    shift: u32,
    kept: Vec<SourceNumber<u32>>,
    ties: Vec<TieValue>,
    table: Table,
}

impl TieSets for TieLists {}

impl Layout for TieLists {
    const MAX_SOURCES: usize = LIST as usize - 1;

    fn nearest(&mut self, run: &mut Run<'_>, second: &mut SecondDistances, packing: bool) {
        let (len, n) = (run.mask.len(), run.sources.len());
        self.table.members.clear();
        self.table.lists.clear();
        // The fewest payload bits that number the team, so that the words fit the largest grids.
        let bits = if n <= 1 << SMALL_NUMBER_BITS {
            SMALL_NUMBER_BITS
        } else {
            LARGE_NUMBER_BITS
        };
        let as_kept = |k: u64| SourceNumber(k as u32);
        self.shift = if !packing || n > 1 << bits || !fits(len, bits) {
            run.first(&mut self.d1, &mut self.kept, |j| SourceNumber(j as u32 + 1));
            0
        } else if bits == SMALL_NUMBER_BITS {
            run.numbered::<SMALL_NUMBER_BITS, _>(&mut self.d1, &mut self.kept, as_kept);
            bits
        } else {
            run.numbered::<LARGE_NUMBER_BITS, _>(&mut self.d1, &mut self.kept, as_kept);
            bits
        };
        fill_from(&mut self.ties, &self.kept, |&k| k.as_set());
        // A tie set grows by a union in the table, only where sources tie.
        let table = &mut self.table;
        let mut store = SetsBeside {
            d1: &self.d1,
            shift: self.shift,
            ties: &mut self.ties,
            union: |a, b| table.union(a, b),
        };
        second.complete(run, &mut store, &mut self.kept);
    }

    fn spread_second(
        &self,
        run: Run<'_>,
        second: &mut SecondDistances,
        counts: &mut TargetCounts,
        targets: Option<&[u32]>,
    ) {
        second.spread(run, counts, &self.kept, targets);
    }

    #[inline(always)]
    fn d1(&self, p: usize) -> Dist {
        Dist(self.d1[p] >> self.shift)
    }

    #[inline(always)]
    fn lowest(&self, p: usize) -> Option<u32> {
        let t = self.ties[p];
        (t != NONE).then(|| self.table.sources(t).get(0))
    }

    #[inline(always)]
    fn second_tied(&self, p: usize) -> Option<u32> {
        let t = self.ties[p];
        (t != NONE && t.0 >= LIST).then(|| self.table.sources(t).get(1))
    }

    fn for_each_extra(&self, p: usize, mut f: impl FnMut(u32)) {
        let t = self.ties[p];
        if t != NONE {
            let s = self.table.sources(t);
            for k in 2..s.len() {
                f(s.get(k));
            }
        }
    }

    #[inline(always)]
    fn holds(&self, p: usize, j: u32) -> bool {
        let t = self.ties[p];
        t != NONE && self.table.sources(t).contains(j)
    }
}

#[cfg(test)]
mod tests {
    use super::super::kept::Region;
    use super::*;

    #[test]
    fn kept_sources_are_single_sets_and_name_regions() {
        assert_eq!(SourceNumber(1u8).as_set(), BitSet(1));
        assert_eq!(SourceNumber(64u8).as_set(), BitSet(1 << 63));
        assert_eq!(SourceNumber(0u8).as_set(), BitSet(0), "none: the empty set");
        assert_eq!(SourceBit(1 << 5).as_set(), BitSet(1 << 5));
        assert_eq!(SourceNumber(0u32).as_set(), NONE);
        assert_eq!(SourceNumber(8u32).as_set(), TieValue(7));
        assert_eq!(SourceBit(1 << 5).number(), 6);
        assert_eq!(SourceBit(0).number(), 0);
        assert_eq!(SourceNumber(9u32).number(), 9);
    }

    #[test]
    fn unions_are_sorted_lists_without_repeats() {
        let mut table = Table::default();
        let ab = table.union(TieValue(7), TieValue(2));
        let abc = table.union(ab, TieValue(5));
        let again = table.union(abc, ab);
        let list = |t| {
            let s = table.sources(t);
            (0..s.len()).map(|k| s.get(k)).collect::<Vec<_>>()
        };
        assert_eq!(list(ab), [2, 7]);
        assert_eq!(list(abc), [2, 5, 7]);
        assert_eq!(list(again), [2, 5, 7]);
        assert!(table.sources(abc).contains(5) && !table.sources(abc).contains(3));
    }
}
