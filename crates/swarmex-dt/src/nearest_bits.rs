//! The two-label transform for teams of at most 64 sources, in two single-label sweeps.

use crate::sweep::{
    check_interior, choose, fill_from, fill_marked, get, join, lower, mark, prefetch, requeue, set,
    unmarked, with_wide_vectors, Ring, Visit, Wave, CLOSED_MARK,
};
use crate::transform::Distances;
use crate::{Dist, Label, Mask, DIAG, NE, NO_SOURCE, NW, OPEN, SE, SW, UNIT, WALL};

/// The largest team [`NearestBits`] handles: one bit per source.
pub const MAX_SOURCES: usize = 64;

/// What [`crate::NearestTwo`] computes, for at most [`MAX_SOURCES`] sources, in two sweeps of one label per
/// cell instead of one sweep of two:
///
/// 1. A multi-source sweep gives every cell its nearest distance `d1` and the *set* `T` of the sources at
///    that distance, as a bit set: `T(c)` is the union of `T(p)` over the predecessors `p` on shortest
///    paths, because a source nearest at `c` is nearest at every cell of its shortest path to `c`. The
///    sweep keeps only one source of each set, and the few cells where sources tie get their whole set
///    afterwards (see `Ties`). It keeps that source in one word per cell with the distance where they
///    fit (`Packed`: as a bit for up to 16 sources on small grids, else as a number), else beside it
///    (`First`).
/// 2. For a cell with one nearest source `a`, the nearest other source's distance `d2` is the shortest
///    path that reaches `c` either in one step from a cell whose nearest sources are not just `{a}` (at
///    `d1` of that cell plus the step), or through cells whose only nearest source is `a` (at their `d2`
///    plus the step): a second sweep seeded with the first kind and spreading over the second.
///
/// Each source's wave is kept out of other sources' cells: mark them `BLOCKED` in the mask.
#[derive(Default)]
pub struct NearestBits {
    /// Phase 1: the nearest distances, shifted up by `shift` bits where a source shares their words
    /// (see [`Packed`]).
    d1: Vec<u64>,
    shift: u32,
    /// Whether the words hold the tie sets too (small teams on small grids, `shift` source bits);
    /// else the source each cell kept (its number plus one, then phase 2's regions) is in `kept`,
    /// and the tie sets, once complete, are in `ties`.
    in_words: bool,
    kept: Vec<u8>,
    ties: Vec<u64>,
    /// The source bit each cell kept where `in_words`, for phase 2's seeding scan and then as its
    /// region.
    kept16: Vec<u16>,
    /// Whether phase 1 may pack words (see [`NearestBits::packing`]).
    no_packing: bool,
    ring: Ring,
    /// The cells that join each sweep, by whole distance: the sources, then phase 2's seeds.
    levels: Vec<Vec<u32>>,
    /// Phase 2's distances and seeds, and the tie completion's buffers.
    seeding: Seeding,
    /// `run_for`'s targets that need a second distance, and the regions that have seeds.
    second: SecondTargets,
}

/// Phase 1's result as the accessors read it: the distances from `d1` (shifted), the tie sets from
/// `ties` or from the same words (masked).
#[derive(Clone, Copy)]
struct Phase1<'a> {
    d1: &'a [u64],
    shift: u32,
    ties: &'a [u64],
    tie_mask: u64,
}

impl<'a> Phase1<'a> {
    /// Reads distances from `d1` (shifted by `shift`), and tie sets from the same words when
    /// `in_words`, else from `ties`.
    fn new(in_words: bool, shift: u32, d1: &'a [u64], ties: &'a [u64]) -> Self {
        if in_words {
            Phase1 {
                d1,
                shift,
                ties: d1,
                tie_mask: low_bits(shift),
            }
        } else {
            Phase1 {
                d1,
                shift,
                ties,
                tie_mask: u64::MAX,
            }
        }
    }

    /// The raw nearest distance of padded cell `p`, meaningful where its tie set is not empty.
    #[inline(always)]
    fn d1(&self, p: usize) -> u64 {
        self.d1[p] >> self.shift
    }

    /// The set of sources nearest to padded cell `p`: empty where no source reaches it.
    #[inline(always)]
    fn ties(&self, p: usize) -> u64 {
        self.ties[p] & self.tie_mask
    }
}

/// Phase 1's wave for the teams and grids [`Packed`] does not take: the nearest distance in `d` (closed
/// cells marked, see [`crate::sweep::marked`]) and in `kept` one of the sources at that distance (a
/// [`Kept`] value; the default where no source reached the cell), the first to arrive. As with
/// `Packed`, [`Ties`] then gives the cells where sources tie their whole set; any one nearest source
/// kept per cell will do for that. (Unchecked indexing: see [`Wave`].)
pub(crate) struct First<'a, T> {
    pub d: &'a mut [u64],
    pub kept: &'a mut [T],
    /// The source kept by the cell being spread from.
    pub from: T,
}

impl<T: Copy> Wave for First<'_, T> {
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

/// The largest team phase 1 packs as bits: one tie bit per source in the low bits of the distance word.
const PACKED_SOURCES: usize = 16;
const TIE_BITS: u32 = 16;
const TIE_MASK: u64 = low_bits(TIE_BITS);
/// The payload bits of phase 1's words for larger teams: a source number below 64.
const INDEX_BITS: u32 = 6;

/// Returns a mask of the `bits` lowest bits.
const fn low_bits(bits: u32) -> u64 {
    (1 << bits) - 1
}

/// Whether phase 1's words, with `payload` bits below the distance, hold every distance on a padded
/// grid of `len` cells: a shortest path crosses each cell at most once, at a cost of at most sqrt(2)
/// each, so every distance, and every offer (one step more), is below `(len + 1) * DIAG`.
pub(crate) fn fits(len: usize, payload: u32) -> bool {
    (len as u128 + 1) * (DIAG as u128) < 1u128 << (64 - payload)
}

/// Phase 1's wave where each cell's distance and one of its nearest sources fit one word (see
/// [`fits`]): the raw distance shifted up past `SHIFT` payload bits, and the source below (a bit, or a
/// number), so that one load and one store serve both. An unreached cell holds the largest distance
/// and payload 0, and a closed cell is marked ([`CLOSED_MARK`] above payload 0), so that a step reads
/// no mask byte (see [`Sweeps::packed`]).
///
/// An offer is a plain `min` of words: it keeps, of the sources at the nearest distance, only the one
/// with the lowest payload (the lowest-numbered), so a cell ends with the nearest distance and the
/// lowest of its nearest sources. [`Ties`] then gives the cells where sources tie their whole set.
/// (Unchecked indexing: see [`Wave`].)
struct Packed<'a, const SHIFT: u32> {
    p: &'a mut [u64],
    /// The payload of the cell being spread from.
    from: u64,
}

impl<const SHIFT: u32> Wave for Packed<'_, SHIFT> {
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

/// The kept source of a [`Packed`] word whose payload is a source number: that number plus one where
/// a source reached the cell, else 0.
#[inline(always)]
fn kept_number<const SHIFT: u32>(word: u64) -> u64 {
    let d = word >> SHIFT;
    let reached = (d != CLOSED_MARK) & (d != u64::MAX >> SHIFT);
    choose(reached, (word & low_bits(SHIFT)) + 1, 0)
}

/// What one run of a kernel's sweeps works on: the queue and its levels (with the sources listed in
/// `levels[0]` for phase 1), the mask, the corner rule and the sources.
pub(crate) struct Sweeps<'a> {
    pub ring: &'a mut Ring,
    pub levels: &'a mut Vec<Vec<u32>>,
    pub mask: &'a Mask,
    pub corner_cutting: bool,
    pub sources: &'a [u32],
}

impl<'a> Sweeps<'a> {
    /// Returns a run from `sources` with the queue's levels emptied (not dropped: phase 2 fills the
    /// later levels again, into the same allocations) and the sources listed at level 0.
    pub(crate) fn new(
        ring: &'a mut Ring,
        levels: &'a mut Vec<Vec<u32>>,
        mask: &'a Mask,
        corner_cutting: bool,
        sources: &'a [u32],
    ) -> Self {
        if levels.is_empty() {
            levels.push(Vec::new());
        }
        for level in levels.iter_mut() {
            level.clear();
        }
        levels[0].extend_from_slice(sources);
        Sweeps {
            ring,
            levels,
            mask,
            corner_cutting,
            sources,
        }
    }

    /// Sweeps [`Packed`] words with `SHIFT` payload bits into `words` (which must [`fits`] the mask),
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
        let mut wave = Packed::<SHIFT> { p: words, from: 0 };
        self.sweep(&mut wave);
    }

    /// Sweeps [`Packed`] words whose payload is a source number (`SHIFT` bits), and lists each
    /// cell's kept source in `kept`, as [`First`] does: `as_kept` of [`kept_number`].
    pub(crate) fn numbered<const SHIFT: u32, T: Copy + Default>(
        &mut self,
        words: &mut Vec<u64>,
        kept: &mut Vec<T>,
        as_kept: impl Fn(u64) -> T,
    ) {
        self.packed::<SHIFT>(words, |j| j as u64);
        fill_from(kept, words, |&w| as_kept(kept_number::<SHIFT>(w)));
    }

    /// Sweeps [`First`] into `d1` and `kept`, source `j` kept as `label(j)`.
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
        let mut wave = First {
            d: d1,
            kept,
            from: T::default(),
        };
        self.sweep(&mut wave);
    }

    fn sweep(&mut self, wave: &mut impl Wave) {
        let (mask, corner_cutting) = (self.mask, self.corner_cutting);
        self.ring
            .sweep(mask, corner_cutting, self.levels, wave, |_| Visit::Spread);
    }
}

/// Where phase 1 left each cell's distance and tie set, for [`Ties`] to complete the sets.
pub(crate) trait TieStore {
    /// A set of sources: bits, or a tie value of [`crate::NearestSets`].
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

/// [`Packed`]'s words with source bits: the tie set in the bits below the distance. (Unchecked indexing:
/// see [`Wave`].)
struct InWords<'a>(&'a mut [u64]);

impl TieStore for InWords<'_> {
    type Set = u64;
    fn len(&self) -> usize {
        self.0.len()
    }
    #[inline(always)]
    fn dist(&self, c: usize) -> u64 {
        get(self.0, c) >> TIE_BITS
    }
    #[inline(always)]
    fn set(&self, c: usize) -> u64 {
        get(self.0, c) & TIE_MASK
    }
    #[inline(always)]
    fn add_where(&mut self, c: usize, bits: u64, yes: bool) {
        set(
            self.0,
            c,
            get(self.0, c) | (bits & (yes as u64).wrapping_neg()),
        );
    }
}

/// Phase 1's distances (shifted up by `shift` bits: see [`Packed`]), with the tie sets in an array of
/// their own, which `union` grows: bit sets, or the tie values of [`crate::NearestSets`]. (Unchecked
/// indexing: see [`Wave`].)
pub(crate) struct Beside<'a, T, U> {
    pub d1: &'a [u64],
    pub shift: u32,
    pub ties: &'a mut [T],
    pub union: U,
}

impl<T: Copy + Default + PartialEq, U: FnMut(T, T) -> T> TieStore for Beside<'_, T, U> {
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

/// The second half of phase 1: spreads tie sets forward along shortest paths from the cells where
/// phase 1 kept one of several nearest sources. A cell's set is its own source and the sets of its
/// predecessors (the neighbours one step shorter on a shortest path). So the cells whose set is more
/// than their kept source are the ones with a predecessor that kept another, found at the borders
/// between kept sources, and the successors of such cells; in order of distance, each of them adds its
/// set to its successors', which makes every set whole before its cell spreads it. (Along a shortest
/// path from a source the kept source must change somewhere, at such a border, whichever source each
/// cell kept.) (Unchecked indexing: see [`Wave`].)
struct Ties<'a, S: TieStore> {
    store: &'a mut S,
    /// By cell: queued already.
    queued: &'a mut [u8],
    /// The tie set of the cell being spread from.
    from: S::Set,
}

impl<S: TieStore> Wave for Ties<'_, S> {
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

/// A cell's kept source as phase 1 leaves it: a source bit (`u16`, where the words hold the tie sets)
/// or a source number plus one (`u8`, `u32`); the default where no source reached the cell. Once tied
/// cells and sources are cleared, the same values are phase 2's regions.
pub(crate) trait Kept<S>: Region {
    /// The source as a set of the tie store's kind; for the default, no source (an empty bit set, or
    /// `NearestSets`' value for no source).
    fn as_set(self) -> S;
}

impl Kept<u64> for u16 {
    #[inline(always)]
    fn as_set(self) -> u64 {
        self as u64
    }
}

impl Kept<u64> for u8 {
    #[inline(always)]
    fn as_set(self) -> u64 {
        (1u64 << (self.wrapping_sub(1) & 63)) & ((self != 0) as u64).wrapping_neg()
    }
}

/// The buffers of phase 1's tie completion and phase 2's seeding, and phase 2's distances.
#[derive(Default)]
pub(crate) struct Seeding {
    pub d2: Vec<u64>,
    /// The cells phase 2's seeds reached, each once: the first `seeds` of `seeded`.
    seeded: Vec<u32>,
    seeds: usize,
    /// The seeding scan's flags (see [`scan_boundary`]).
    flags: Vec<u8>,
    /// By cell: whether the tie completion queued it (all clear between runs); and the cells it
    /// queued, where sources tie.
    queued: Vec<u8>,
    tied: Vec<u32>,
}

impl Seeding {
    /// The second half of phase 1 and phase 2's seeds, from one look at the borders between the
    /// sources phase 1 kept (`kept`, with distances and tie sets in `store`): at each such pair of
    /// neighbours the sources differ, so each cell is offered the other's distance plus the step as a
    /// seed; and where one cell is the other's predecessor, the other gets the predecessor's source and
    /// is queued to spread its set (see [`Ties`]). The few cells where sources tie then leave phase 2
    /// (they need no second distance), and seed their neighbours, whose sets differ from theirs. Leaves
    /// in `kept` phase 2's regions: the kept source of cells with a single nearest source that are not
    /// sources themselves, else the default.
    pub(crate) fn complete<S: TieStore, T: Kept<S::Set>>(
        &mut self,
        run: &mut Sweeps<'_>,
        store: &mut S,
        kept: &mut [T],
    ) {
        let (mask, corner_cutting, levels) = (run.mask, run.corner_cutting, &mut *run.levels);
        let (cells, stride, len) = (mask.bytes(), mask.stride(), mask.len());
        // Phase 2's starting distances: unreached (`u64::MAX`) in a region, as if every reached open
        // cell had a single nearest source (the cells where several tie are closed below), else
        // `CLOSED_MARK`. Phase 2 is then a plain marked wave (`Distances`): it never enters a cell
        // outside the regions, and it steps across region borders as freely as within a region,
        // which changes nothing. A cell `c` next to a cell `n` of another region is seeded from `n`
        // with `d1(n)` plus the step (below, at every such pair), and the wave can only offer it
        // `d2(n)` plus the step, which is no smaller, since every distance the wave holds is the
        // length of some path from a source and so is at least `d1`. So no step across a border
        // improves anything, and a step reads no region.
        // (Every item is overwritten: a resize to the same length writes nothing.)
        self.d2.resize(len, 0);
        with_wide_vectors(|| {
            for (d, (&b, &t)) in self.d2.iter_mut().zip(cells.iter().zip(kept.iter())) {
                *d = choose((b == OPEN) & (t != T::default()), u64::MAX, CLOSED_MARK);
            }
        });
        // All clear between runs: the tie sweep below clears what it set.
        if self.queued.len() != len {
            self.queued.clear();
            self.queued.resize(len, 0);
        }
        for level in levels.iter_mut() {
            level.clear();
        }
        let queued = &mut self.queued;
        let mut seeds = Seeds::new(&mut self.d2, &mut self.seeded);
        let forward = forward(stride);
        let differs = |a: T, b: T| (a != b) & (b != T::default());
        scan_boundary(kept, stride, differs, &mut self.flags, |c| {
            for &(off, cost, a, b) in &forward {
                let n = c + off;
                if !passes(cells, c, (cost, a, b), corner_cutting) || !differs(kept[c], kept[n]) {
                    continue;
                }
                let (dc, dn) = (store.dist(c), store.dist(n));
                seeds.offer(c, dn + cost);
                seeds.offer(n, dc + cost);
                for (to, d_to, from, d_from) in [(c, dc, n, dn), (n, dn, c, dc)] {
                    if d_from + cost == d_to {
                        store.add_where(to, kept[from].as_set(), true);
                        if queued[to] == 0 {
                            queued[to] = 1;
                            join(levels, to, d_to);
                        }
                    }
                }
            }
        });
        self.tied.clear();
        if levels.iter().any(|level| !level.is_empty()) {
            let mut ties = Ties {
                store: &mut *store,
                queued,
                from: S::Set::default(),
            };
            let tied = &mut self.tied;
            run.ring
                .sweep(mask, corner_cutting, levels, &mut ties, |c| {
                    tied.push(c as u32);
                    Visit::Spread
                });
        }
        for &x in &self.tied {
            kept[x as usize] = T::default();
            self.queued[x as usize] = 0;
            seeds.close(x as usize);
        }
        // Every neighbour still open has a single nearest source, so not the tied cell's set: a seed.
        let corners = mask.corners();
        let cut = if corner_cutting { NW | NE | SW | SE } else { 0 };
        for &x in &self.tied {
            let x = x as usize;
            let (dx, allowed) = (store.dist(x), corners[x] | cut);
            for (y, cost, legal) in neighbours(x, stride, allowed) {
                seeds.offer(y, (dx + cost) | (!legal as u64).wrapping_neg());
            }
        }
        self.seeds = seeds.finish();
        for &s in run.sources {
            kept[s as usize] = T::default();
        }
    }

    /// Runs phase 2 over `region` (each cell's [`Region`]) from the seeds [`Seeding::complete`] left,
    /// with `second`'s stops when there are `targets` (see [`SecondTargets::sweep`]).
    pub(crate) fn sweep_second<R: Region>(
        &mut self,
        run: Sweeps<'_>,
        second: &mut SecondTargets,
        region: &[R],
        targets: Option<&[u32]>,
    ) {
        let run = SecondRun {
            ring: run.ring,
            mask: run.mask,
            corner_cutting: run.corner_cutting,
            levels: run.levels,
            seeded: &self.seeded[..self.seeds],
            d2: &mut self.d2,
            targets,
        };
        second.sweep(run, region);
    }
}

/// A forward neighbour of a cell, for phase 2's seeding: (offset, step cost, offsets of the two side
/// cells from the cell, for the corner rule).
pub(crate) type Forward = (usize, u64, usize, usize);

/// The four forward neighbours (east, south-west, south, south-east) of a mask with `stride`: each pair
/// of neighbours is looked at once, from its upper or left cell.
pub(crate) fn forward(stride: usize) -> [Forward; 4] {
    [
        (1, UNIT, 0, 0),
        (stride - 1, DIAG, stride, usize::MAX),
        (stride, UNIT, 0, 0),
        (stride + 1, DIAG, stride, 1),
    ]
}

/// Whether the corner rule lets cell `c` of the mask bytes `cells` step to a forward neighbour whose
/// step costs `cost` and whose side cells lie `a` and `b` away (see [`Forward`]).
#[inline(always)]
fn passes(cells: &[u8], c: usize, (cost, a, b): (u64, usize, usize), corner_cutting: bool) -> bool {
    cost == UNIT
        || corner_cutting
        || (cells[c.wrapping_add(a)] != WALL) & (cells[c.wrapping_add(b)] != WALL)
}

/// The eight neighbours of interior cell `c` of a mask with `stride`, each with the step's cost and
/// whether the corner rule allows it, given the cell's corner bits `allowed` ([`Mask::corners`]).
fn neighbours(c: usize, stride: usize, allowed: u8) -> [(usize, u64, bool); 8] {
    [
        (c - stride, UNIT, true),
        (c - 1, UNIT, true),
        (c + 1, UNIT, true),
        (c + stride, UNIT, true),
        (c - stride - 1, DIAG, allowed & NW != 0),
        (c - stride + 1, DIAG, allowed & NE != 0),
        (c + stride - 1, DIAG, allowed & SW != 0),
        (c + stride + 1, DIAG, allowed & SE != 0),
    ]
}

/// Phase 2's seeds as the seeding finds them: each region cell's first `d2`, and the cells that got
/// one, each listed once.
pub(crate) struct Seeds<'a> {
    d2: &'a mut [u64],
    seeded: &'a mut Vec<u32>,
    count: usize,
}

impl<'a> Seeds<'a> {
    /// Starts seeding `d2` (unreached in the regions, marked elsewhere), listing the seeded cells at
    /// the start of `seeded`, which keeps its length (see [`Seeds::finish`]).
    pub(crate) fn new(d2: &'a mut [u64], seeded: &'a mut Vec<u32>) -> Self {
        // One slot per cell, and one more for the slot written by an offer that lists nothing; what
        // the slots held before is overwritten before it is read.
        if seeded.len() < d2.len() + 1 {
            seeded.resize(d2.len() + 1, 0);
        }
        Seeds {
            d2,
            seeded,
            count: 0,
        }
    }

    /// Lowers cell `c`'s seed to `cand` (`u64::MAX`: no seed), listing `c` the first time it gets
    /// one. Without a branch: a region cell starts unreached and any other cell marked, which no seed
    /// lowers, so "first seed" is "lowered from unreached".
    #[inline(always)]
    fn offer(&mut self, c: usize, cand: u64) {
        let old = self.d2[c];
        self.seeded[self.count] = c as u32;
        self.count += ((old == u64::MAX) & (cand != u64::MAX)) as usize;
        self.d2[c] = old.min(cand);
    }

    /// Closes cell `c` to phase 2 (marks it), whether or not it was seeded: no seed lowers it after.
    fn close(&mut self, c: usize) {
        self.d2[c] = CLOSED_MARK;
    }

    /// Ends the seeding and returns how many cells the list starts with: exactly the seeded cells that
    /// are still open. (The rest of the list is scratch, kept so that the next seeding need not clear
    /// it.)
    pub(crate) fn finish(self) -> usize {
        let mut open = 0;
        for i in 0..self.count {
            let c = self.seeded[i];
            self.seeded[open] = c;
            open += (self.d2[c as usize] != CLOSED_MARK) as usize;
        }
        open
    }
}

/// Calls `seed` with every cell `c` of `stride..len - stride - 1` (the cells with four forward
/// neighbours in a padded mask of `ties.len()` cells) whose tie value is not `T::default()` (unreached)
/// and `differs` from that of a forward neighbour: the cells phase 2's seeding must look at, in
/// ascending order. The tests run over the four forward neighbours as parallel slices into one flag
/// per cell (`flags` is scratch), which the compiler vectorises; the few flagged cells are then found
/// eight flags at a time.
pub(crate) fn scan_boundary<T: Copy + PartialEq + Default>(
    ties: &[T],
    stride: usize,
    differs: impl Fn(T, T) -> bool,
    flags: &mut Vec<u8>,
    mut seed: impl FnMut(usize),
) {
    let count = ties.len() - 2 * stride - 1;
    flags.clear();
    flags.resize(count.next_multiple_of(8), 0);
    let window = |from: usize| &ties[from..from + count];
    let rows = window(stride)
        .iter()
        .zip(window(stride + 1))
        .zip(window(2 * stride - 1))
        .zip(window(2 * stride))
        .zip(window(2 * stride + 1));
    with_wide_vectors(|| {
        for (f, ((((&tc, &te), &tsw), &ts), &tse)) in flags.iter_mut().zip(rows) {
            let any = differs(tc, te) | differs(tc, tsw) | differs(tc, ts) | differs(tc, tse);
            *f = (any & (tc != T::default())) as u8;
        }
    });
    crate::for_each_flagged(flags, |i| seed(stride + i));
}

/// A value naming a cell's phase 2 region: its single nearest source, or none (the default value).
pub(crate) trait Region: Copy + PartialEq + Default {
    /// The region's number from 1 (0 for none), for per-region bookkeeping.
    fn number(self) -> usize;
}

/// A source's number plus one.
impl Region for u8 {
    fn number(self) -> usize {
        self as usize
    }
}

/// A source bit, where phase 1's words hold the tie sets.
impl Region for u16 {
    fn number(self) -> usize {
        (16 - self.leading_zeros()) as usize
    }
}

/// A source's number plus one, for teams of any size.
impl Region for u32 {
    fn number(self) -> usize {
        self as usize
    }
}

/// What one run of phase 2 works on, besides the regions: the queue, the mask, the seeds (listed in
/// `seeded`, already holding their distances in `d2`) and the targets, if any.
struct SecondRun<'a> {
    pub ring: &'a mut Ring,
    pub mask: &'a Mask,
    pub corner_cutting: bool,
    /// The queue's levels, cleared and refilled with the seeds.
    pub levels: &'a mut Vec<Vec<u32>>,
    pub seeded: &'a [u32],
    pub d2: &'a mut [u64],
    pub targets: Option<&'a [u32]>,
}

/// What phase 2 keeps between runs besides its distances: the targets a run may stop at, and how many
/// of them each region still waits for.
#[derive(Default)]
pub(crate) struct SecondTargets {
    /// By cell: whether it is a target that waits for its second distance.
    target: Vec<bool>,
    /// By region number: how many targets are still without their second distance (empty for a run
    /// without targets, which sweeps everything).
    remaining: Vec<u32>,
    /// By region number: whether phase 2 queued a seed there.
    has_seed: Vec<bool>,
}

impl SecondTargets {
    /// Runs phase 2 (`run`) over `region` (each cell's [`Region`]).
    ///
    /// With targets, only the targets' second distances are wanted. Targets with several nearest
    /// sources need none, and phase 2 spreads within a region only, so a region is swept only until
    /// its last target has its distance: seeds of a region without targets are not queued, a region's
    /// cells stop spreading once its targets are done, and the run stops when every region is done.
    fn sweep<R: Region>(&mut self, run: SecondRun<'_>, region: &[R]) {
        let SecondRun {
            ring,
            mask,
            corner_cutting,
            levels,
            seeded,
            d2,
            targets,
        } = run;
        for level in levels.iter_mut() {
            level.clear();
        }
        let (flags, remaining, has_seed) =
            (&mut self.target, &mut self.remaining, &mut self.has_seed);
        flags.clear();
        remaining.clear();
        has_seed.clear();
        let mut wanted = 0usize;
        match targets {
            Some(targets) => {
                flags.resize(region.len(), false);
                for &t in targets {
                    let r = region[t as usize].number();
                    if r != 0 && !flags[t as usize] {
                        flags[t as usize] = true;
                        if remaining.len() <= r {
                            remaining.resize(r + 1, 0);
                        }
                        remaining[r] += 1;
                        wanted += 1;
                    }
                }
            }
            None => wanted = usize::MAX,
        }
        let waits = |remaining: &[u32], r: usize| {
            wanted == usize::MAX || remaining.get(r).is_some_and(|&k| k > 0)
        };
        for &c in seeded {
            let r = region[c as usize].number();
            if waits(remaining, r) {
                if has_seed.len() <= r {
                    has_seed.resize(r + 1, false);
                }
                has_seed[r] = true;
                join(levels, c as usize, d2[c as usize]);
            }
        }
        let mut second = Distances::<true> { d: d2 };
        if wanted == usize::MAX {
            ring.sweep(mask, corner_cutting, levels, &mut second, |_| Visit::Spread);
            return;
        }
        // A target whose region has no seed never gets a second distance: not waited for.
        let mut left = (remaining.iter().zip(has_seed.iter()))
            .filter(|(_, &seed)| seed)
            .map(|(&k, _)| k as usize)
            .sum::<usize>();
        if left == 0 {
            return;
        }
        ring.sweep(mask, corner_cutting, levels, &mut second, |c| {
            let r = region[c].number();
            let k = &mut remaining[r];
            if *k == 0 {
                return Visit::Hold;
            }
            if flags[c] {
                *k -= 1;
                left -= 1;
                if left == 0 {
                    return Visit::Finish;
                }
            }
            Visit::Spread
        });
    }
}

impl NearestBits {
    /// Returns a kernel with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Returns the kernel with phase 1's packed words allowed (the default) or not. The labels are
    /// the same either way: without packing, phase 1 keeps each cell's distance and source in two
    /// arrays, as it must on grids too large for one word, which tests and comparisons can then reach
    /// on small grids.
    pub fn packing(mut self, allowed: bool) -> Self {
        self.no_packing = !allowed;
        self
    }

    /// Computes every cell's labels from `sources` (distinct padded indices of interior cells, at most
    /// [`MAX_SOURCES`]), moving as [`crate::DistanceTransform::run`] does.
    pub fn run(&mut self, mask: &Mask, sources: &[u32], corner_cutting: bool) {
        self.sweep(mask, sources, corner_cutting, None);
    }

    /// Like [`NearestBits::run`], but phase 2 (the second distances) stops once every cell of `targets`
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
        assert!(
            sources.len() <= MAX_SOURCES,
            "at most {MAX_SOURCES} sources"
        );
        check_interior(mask, sources);
        let len = mask.len();
        let pack = |payload| !self.no_packing && fits(len, payload);
        self.in_words = sources.len() <= PACKED_SOURCES && pack(TIE_BITS);
        let mut run = Sweeps::new(
            &mut self.ring,
            &mut self.levels,
            mask,
            corner_cutting,
            sources,
        );
        if self.in_words {
            self.shift = TIE_BITS;
            run.packed::<TIE_BITS>(&mut self.d1, |j| 1 << j);
            // Sixteen bits per cell, so that the seeding scan runs eight cells per instruction.
            fill_from(&mut self.kept16, &self.d1, |&w| w as u16);
            let mut store = InWords(&mut self.d1);
            self.seeding
                .complete(&mut run, &mut store, &mut self.kept16);
        } else {
            if pack(INDEX_BITS) {
                self.shift = INDEX_BITS;
                run.numbered::<INDEX_BITS, u8>(&mut self.d1, &mut self.kept, |k| k as u8);
            } else {
                self.shift = 0;
                run.first(&mut self.d1, &mut self.kept, |j| j as u8 + 1);
            }
            fill_from(&mut self.ties, &self.kept, |&k| k.as_set());
            let mut store = Beside {
                d1: &self.d1,
                shift: self.shift,
                ties: &mut self.ties,
                union: |a, b| a | b,
            };
            self.seeding.complete(&mut run, &mut store, &mut self.kept);
        }
        if self.in_words {
            self.seeding
                .sweep_second(run, &mut self.second, &self.kept16, targets);
        } else {
            self.seeding
                .sweep_second(run, &mut self.second, &self.kept, targets);
        }
    }

    /// Phase 1's result, from the words and, unless they hold them, the tie sets.
    #[inline]
    fn phase1(&self) -> Phase1<'_> {
        Phase1::new(self.in_words, self.shift, &self.d1, &self.ties)
    }

    /// Returns the nearest source of padded cell `p` (the lowest-numbered one on a tie) and its distance.
    #[inline]
    pub fn first(&self, p: usize) -> Label {
        let phase1 = self.phase1();
        let t = phase1.ties(p);
        if t == 0 {
            return Label {
                dist: Dist::UNREACHABLE,
                source: NO_SOURCE,
            };
        }
        Label {
            dist: Dist(phase1.d1(p)),
            source: t.trailing_zeros(),
        }
    }

    /// Returns the second-nearest distance of padded cell `p`: the nearest distance again where sources
    /// tie (with the second-lowest tied source), else the nearest other source's distance (whose source
    /// is not tracked: [`NO_SOURCE`]).
    #[inline]
    pub fn second(&self, p: usize) -> Label {
        let phase1 = self.phase1();
        let t = phase1.ties(p);
        if t & t.wrapping_sub(1) != 0 {
            let rest = t & (t - 1);
            Label {
                dist: Dist(phase1.d1(p)),
                source: rest.trailing_zeros(),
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
        let mut t = self.phase1().ties(p);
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
        let phase1 = self.phase1();
        if phase1.ties(p) >> j & 1 == 1 {
            Dist(phase1.d1(p))
        } else {
            Dist::UNREACHABLE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_fit_the_grids_their_payload_leaves_room_for() {
        // Sixteen source bits: every grid the study and the tests use, and up to 46,000 cells.
        assert!(fits(52 * 52, TIE_BITS));
        assert!(fits(1 << 15, TIE_BITS));
        assert!(!fits(1 << 16, TIE_BITS));
        // A six-bit source number: tens of millions of cells.
        assert!(fits(1 << 25, INDEX_BITS));
        assert!(!fits(1 << 26, INDEX_BITS));
        // The bound is exact: the largest distance of a grid that fits, one step more, still has
        // room above the payload, and the unreached word stays above it.
        let len = (1usize << 25) - 1;
        let largest = (len as u64 + 1) * DIAG;
        assert!(largest << INDEX_BITS >> INDEX_BITS == largest);
        assert!(largest < u64::MAX >> INDEX_BITS);
    }

    #[test]
    fn a_number_kept_in_a_word_is_one_more_than_its_source_where_reached() {
        let word = |dist: u64, j: u64| (dist << INDEX_BITS) | j;
        let kept = kept_number::<INDEX_BITS>;
        assert_eq!(kept(word(0, 0)), 1, "a source's own cell");
        assert_eq!(kept(word(3 * UNIT + DIAG, 63)), 64);
        assert_eq!(kept(u64::MAX << INDEX_BITS), 0, "unreached");
        assert_eq!(kept(CLOSED_MARK << INDEX_BITS), 0, "closed");
    }
}
