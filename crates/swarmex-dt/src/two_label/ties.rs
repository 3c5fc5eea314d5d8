//! The second half of phase 1: the tie completion. Phase 1 keeps one nearest source per cell; the cells
//! where several sources tie (along the bisectors between them) then get their whole set.
//!
//! A cell's set is its own source and the sets of its predecessors (the neighbours one step shorter on a
//! shortest path). So the cells whose set is more than their kept source are the ones with a predecessor
//! that kept another, found at the borders between kept sources (see `borders.rs`), and the successors of
//! such cells; in order of distance, each of them adds its set to its successors' ([`TieSpread`]), which
//! makes every set whole before its cell spreads it. (Along a shortest path from a source the kept source
//! must change somewhere, at such a border, whichever source each cell kept.)

use super::kept::BitSet;
use crate::wave::{get, set, Wave};

/// Where phase 1 left each cell's distance and tie set, for the tie completion to grow the sets.
pub(crate) trait TieStore {
    /// A set of sources of the layout's kind.
    type Set: Copy + Default;
    /// Returns the length of the arrays.
    fn len(&self) -> usize;
    /// Returns the raw nearest distance of cell `c` (a mark below one step where closed).
    fn dist(&self, c: usize) -> u64;
    /// Returns the tie set of reached cell `c`.
    fn set(&self, c: usize) -> Self::Set;
    /// Adds the sources `s` to the tie set of cell `c` where `yes` (which only a reached cell gets);
    /// changes nothing where not.
    fn add_where(&mut self, c: usize, s: Self::Set, yes: bool);
}

/// Phase 1's words with source bits in their `BITS` lowest bits: the tie sets share the words with the
/// distances. (Unchecked indexing: see [`Wave`].)
pub(crate) struct SetsInWords<'a, const BITS: u32>(pub &'a mut [u64]);

impl<const BITS: u32> TieStore for SetsInWords<'_, BITS> {
    type Set = BitSet;

    fn len(&self) -> usize {
        self.0.len()
    }

    #[inline(always)]
    fn dist(&self, c: usize) -> u64 {
        get(self.0, c) >> BITS
    }

    #[inline(always)]
    fn set(&self, c: usize) -> BitSet {
        BitSet(get(self.0, c) & super::phase1::low_bits(BITS))
    }

    #[inline(always)]
    fn add_where(&mut self, c: usize, s: BitSet, yes: bool) {
        let word = get(self.0, c);
        set(self.0, c, word | (s.0 & (yes as u64).wrapping_neg()));
    }
}

/// Phase 1's distances (shifted up by `shift` bits where a source shared their words), with the tie sets
/// in an array of their own, which `union` grows: bit sets, or the lists' tie values. (Unchecked indexing:
/// see [`Wave`].)
pub(crate) struct SetsBeside<'a, T, U> {
    pub d1: &'a [u64],
    pub shift: u32,
    pub ties: &'a mut [T],
    pub union: U,
}

impl<T: Copy + Default + PartialEq, U: FnMut(T, T) -> T> TieStore for SetsBeside<'_, T, U> {
    type Set = T;

    fn len(&self) -> usize {
        self.d1.len().min(self.ties.len())
    }

    #[inline(always)]
    fn dist(&self, c: usize) -> u64 {
        get(self.d1, c) >> self.shift
    }

    #[inline(always)]
    fn set(&self, c: usize) -> T {
        get(self.ties, c)
    }

    #[inline(always)]
    fn add_where(&mut self, c: usize, s: T, yes: bool) {
        let t = get(self.ties, c);
        // Only where sources tie: a few cells.
        if yes && t != s {
            set(self.ties, c, (self.union)(t, s));
        }
    }
}

/// The tie completion's wave: spreads tie sets forward along shortest paths, each queued cell adding its
/// set to its successors' and queueing them. (Unchecked indexing: see [`Wave`].)
pub(crate) struct TieSpread<'a, S: TieStore> {
    pub store: &'a mut S,
    /// By cell: queued already.
    pub queued: &'a mut [u8],
    /// The tie set of the cell being spread from.
    pub from: S::Set,
}

impl<S: TieStore> Wave for TieSpread<'_, S> {
    const MARKED: bool = true;

    fn len(&self) -> usize {
        self.store.len().min(self.queued.len())
    }

    #[inline(always)]
    fn dist(&self, c: usize) -> u64 {
        self.store.dist(c)
    }

    #[inline(always)]
    fn enter(&mut self, c: usize) {
        self.from = self.store.set(c);
    }

    #[inline(always)]
    fn offer(&mut self, n: usize, cand: u64) -> bool {
        // A successor: the step is on a shortest path to it (a closed step's u64::MAX is no
        // distance, whatever an unreached cell holds, and a mark is below every step).
        let successor = (cand == self.store.dist(n)) & (cand != u64::MAX);
        self.store.add_where(n, self.from, successor);
        let first = successor & (get(self.queued, n) == 0);
        set(self.queued, n, get(self.queued, n) | successor as u8);
        first
    }
}
