//! Phase 1: every cell's nearest distance and one of its nearest sources, in one multi-source wave.
//!
//! Where a cell's distance and a source fit one 64-bit word ([`fits`]), the wave moves words
//! ([`PackedWords`]): the distance above, the source below (a bit for small teams, else a number), and an
//! offer is a plain `min` of words, which keeps the lowest of the nearest sources. Where they do not fit,
//! the source is kept beside the distance ([`KeepFirst`]): the first to arrive. Either way a cell keeps one
//! of its nearest sources; the tie completion (`ties.rs`) then gives the few cells where sources tie their
//! whole set.

use crate::wave::{
    choose, fill_from, fill_marked, get, lower, mark, prefetch, requeue, set, Ring, Visit, Wave,
    CLOSED_MARK,
};
use crate::{Mask, DIAG};

/// Returns a mask of the `bits` lowest bits.
pub(crate) const fn low_bits(bits: u32) -> u64 {
    (1 << bits) - 1
}

/// Whether phase 1's words, with `payload` bits below the distance, hold every distance on a padded
/// grid of `len` cells: a shortest path crosses each cell at most once, at a cost of at most sqrt(2)
/// each, so every distance, and every offer (one step more), is below `(len + 1) * DIAG`.
pub(crate) fn fits(len: usize, payload: u32) -> bool {
    (len as u128 + 1) * (DIAG as u128) < 1u128 << (64 - payload)
}

/// What one run of a kernel's waves works on: the queue and its levels (with the sources listed in
/// `levels[0]` for phase 1), the mask, the corner rule and the sources.
pub struct Run<'a> {
    pub(crate) ring: &'a mut Ring,
    pub(crate) levels: &'a mut Vec<Vec<u32>>,
    pub(crate) mask: &'a Mask,
    pub(crate) sources: &'a [u32],
}

impl<'a> Run<'a> {
    /// Returns a run from `sources` with the queue's levels emptied (not dropped: phase 2 fills the
    /// later levels again, into the same allocations) and the sources listed at level 0.
    pub(crate) fn new(
        ring: &'a mut Ring,
        levels: &'a mut Vec<Vec<u32>>,
        mask: &'a Mask,
        sources: &'a [u32],
    ) -> Self {
        if levels.is_empty() {
            levels.push(Vec::new());
        }
        for level in levels.iter_mut() {
            level.clear();
        }
        levels[0].extend_from_slice(sources);
        Run {
            ring,
            levels,
            mask,
            sources,
        }
    }

    /// Spreads [`PackedWords`] with `SHIFT` payload bits into `words` (which must [`fits`] the mask),
    /// source `j` carrying `payload(j)`.
    pub(crate) fn packed<const SHIFT: u32>(
        &mut self,
        words: &mut Vec<u64>,
        payload: impl Fn(usize) -> u64,
    ) {
        assert!(
            fits(self.mask.len(), SHIFT),
            "the words hold every distance"
        );
        fill_from(words, self.mask.bytes(), |&b| {
            mark(b, u64::MAX << SHIFT, CLOSED_MARK << SHIFT)
        });
        for (j, &s) in self.sources.iter().enumerate() {
            words[s as usize] = payload(j);
        }
        let mut wave = PackedWords::<SHIFT> { p: words, from: 0 };
        self.spread(&mut wave);
    }

    /// Spreads [`PackedWords`] whose payload is a source number (`SHIFT` bits), and lists each cell's
    /// kept source in `kept`, as [`KeepFirst`] does: `as_kept` of [`kept_number`].
    pub(crate) fn numbered<const SHIFT: u32, T: Copy + Default>(
        &mut self,
        words: &mut Vec<u64>,
        kept: &mut Vec<T>,
        as_kept: impl Fn(u64) -> T,
    ) {
        self.packed::<SHIFT>(words, |j| j as u64);
        fill_from(kept, words, |&w| as_kept(kept_number::<SHIFT>(w)));
    }

    /// Spreads [`KeepFirst`] into `d1` and `kept`, source `j` kept as `label(j)`.
    pub(crate) fn first<T: Copy + Default>(
        &mut self,
        d1: &mut Vec<u64>,
        kept: &mut Vec<T>,
        label: impl Fn(usize) -> T,
    ) {
        fill_marked(d1, self.mask);
        kept.clear();
        kept.resize(self.mask.len(), T::default());
        for (j, &s) in self.sources.iter().enumerate() {
            d1[s as usize] = 0;
            kept[s as usize] = label(j);
        }
        let mut wave = KeepFirst {
            d: d1,
            kept,
            from: T::default(),
        };
        self.spread(&mut wave);
    }

    fn spread(&mut self, wave: &mut impl Wave) {
        self.ring
            .spread(self.mask, self.levels, wave, |_| Visit::Spread);
    }
}

/// Phase 1's wave where each cell's distance and one of its nearest sources fit one word (see
/// [`fits`]): the raw distance shifted up past `SHIFT` payload bits, and the source below (a bit, or a
/// number), so that one load and one store serve both. An unreached cell holds the largest distance
/// and payload 0, and a closed cell is marked ([`CLOSED_MARK`] above payload 0), so that a step reads
/// no mask byte (see [`Run::packed`]).
///
/// An offer is a plain `min` of words: it keeps, of the sources at the nearest distance, only the one
/// with the lowest payload (the lowest-numbered), so a cell ends with the nearest distance and the
/// lowest of its nearest sources. (Unchecked indexing: see [`Wave`].)
struct PackedWords<'a, const SHIFT: u32> {
    p: &'a mut [u64],
    /// The payload of the cell being spread from.
    from: u64,
}

impl<const SHIFT: u32> Wave for PackedWords<'_, SHIFT> {
    const MARKED: bool = true;

    fn len(&self) -> usize {
        self.p.len()
    }

    #[inline(always)]
    fn dist(&self, c: usize) -> u64 {
        get(self.p, c) >> SHIFT
    }

    #[inline(always)]
    fn enter(&mut self, c: usize) {
        self.from = get(self.p, c) & low_bits(SHIFT);
    }

    #[inline(always)]
    fn prefetch(&self, west: usize) {
        prefetch(self.p, west);
        prefetch(self.p, west + 2);
    }

    #[inline(always)]
    fn offer(&mut self, n: usize, cand: u64) -> bool {
        let word = get(self.p, n);
        // A closed step's u64::MAX shifts to a word above every other (an unreached cell's included),
        // and a closed cell's mark is below every offer.
        set(self.p, n, word.min((cand << SHIFT) | self.from));
        requeue(word >> SHIFT, cand)
    }
}

/// The kept source of a [`PackedWords`] word whose payload is a source number: that number plus one
/// where a source reached the cell, else 0.
#[inline(always)]
pub(crate) fn kept_number<const SHIFT: u32>(word: u64) -> u64 {
    let d = word >> SHIFT;
    let reached = (d != CLOSED_MARK) & (d != u64::MAX >> SHIFT);
    choose(reached, (word & low_bits(SHIFT)) + 1, 0)
}

/// Phase 1's wave for the teams and grids [`PackedWords`] does not take: the nearest distance in `d`
/// (closed cells marked, see [`crate::wave::marked`]) and in `kept` one of the sources at that distance
/// (the default where no source reached the cell), the first to arrive. (Unchecked indexing: see
/// [`Wave`].)
struct KeepFirst<'a, T> {
    d: &'a mut [u64],
    kept: &'a mut [T],
    /// The source kept by the cell being spread from.
    from: T,
}

impl<T: Copy> Wave for KeepFirst<'_, T> {
    const MARKED: bool = true;

    fn len(&self) -> usize {
        self.d.len().min(self.kept.len())
    }

    #[inline(always)]
    fn dist(&self, c: usize) -> u64 {
        get(self.d, c)
    }

    #[inline(always)]
    fn enter(&mut self, c: usize) {
        self.from = get(self.kept, c);
    }

    #[inline(always)]
    fn prefetch(&self, west: usize) {
        // Both ends of the distances (see `Distances`), the middle of the kept sources (narrow enough
        // to share one cache line nearly always).
        prefetch(self.d, west);
        prefetch(self.d, west + 2);
        prefetch(self.kept, west + 1);
    }

    #[inline(always)]
    fn offer(&mut self, n: usize, cand: u64) -> bool {
        let old = lower(self.d, n, cand);
        let kept = get(self.kept, n);
        set(self.kept, n, if cand < old { self.from } else { kept });
        requeue(old, cand)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::UNIT;

    /// The payload of the bit-set layout that shares its words, and of the numbered one.
    const SOURCE_BITS: u32 = 16;
    const NUMBER_BITS: u32 = 6;

    #[test]
    fn words_fit_the_grids_their_payload_leaves_room_for() {
        // Sixteen source bits: every grid the study and the tests use, and up to 46,000 cells.
        assert!(fits(52 * 52, SOURCE_BITS));
        assert!(fits(1 << 15, SOURCE_BITS));
        assert!(!fits(1 << 16, SOURCE_BITS));
        // A six-bit source number: tens of millions of cells.
        assert!(fits(1 << 25, NUMBER_BITS));
        assert!(!fits(1 << 26, NUMBER_BITS));
        // The bound is exact: the largest distance of a grid that fits, one step more, still has
        // room above the payload, and the unreached word stays above it.
        let len = (1usize << 25) - 1;
        let largest = (len as u64 + 1) * DIAG;
        assert!(largest << NUMBER_BITS >> NUMBER_BITS == largest);
        assert!(largest < u64::MAX >> NUMBER_BITS);
    }

    #[test]
    fn a_number_kept_in_a_word_is_one_more_than_its_source_where_reached() {
        let word = |dist: u64, j: u64| (dist << NUMBER_BITS) | j;
        let kept = kept_number::<NUMBER_BITS>;
        assert_eq!(kept(word(0, 0)), 1, "a source's own cell");
        assert_eq!(kept(word(3 * UNIT + DIAG, 63)), 64);
        assert_eq!(kept(u64::MAX << NUMBER_BITS), 0, "unreached");
        assert_eq!(kept(CLOSED_MARK << NUMBER_BITS), 0, "closed");
    }
}
