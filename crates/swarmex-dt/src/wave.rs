//! The bucket-queue wave that every kernel of this crate runs, with a [`Wave`] saying what a step
//! from one cell does to its neighbour.
//!
//! Bucket `k` holds the cells whose distance lies in `[k, k + 1)` (in whole cells). The smallest step
//! costs exactly 1, so when the wave reaches bucket `k` every cell in it is final and the order within the
//! bucket does not matter. Only two buckets are filled while bucket `k` is swept: an orthogonal step from
//! `[k, k + 1)` lands in `k + 1`, and the four diagonal steps of one cell all land in `k + 1` or all in
//! `k + 2`. The step loop has no data-dependent branch: a closed neighbour gets the candidate `u64::MAX`,
//! which improves nothing, and every candidate is written to its bucket's next free slot, which only
//! counts when the wave says so. Branch mispredictions and dependency chains, not arithmetic, bound a
//! wave over a grid that fits in cache.
//!
//! A wave that covers the grid reads the corner rule from one byte per cell that the mask keeps
//! ([`Mask::corners`]: which diagonal moves pass no wall corner) instead of testing four sides per
//! settled cell; one that may stop after a few cells tests the sides and spares the pass that
//! computes those bytes ([`Wave::CORNER_BITS`]).
//!
//! Two things keep memory from bounding the larger grids. Most waves mark closed cells in their own
//! distance array ([`CLOSED_MARK`]: a value below one step, which no offer improves), so a step
//! touches one array instead of two and never reads the mask's bytes. And on grids over
//! [`PREFETCH_CELLS`] the wave prefetches the three rows around the cell [`AHEAD`] places further in
//! the bucket: a bucket's cells lie along a wave front scattered over the grid, so each one's rows are
//! otherwise a cache miss away.

use crate::mask::{corner_bits, diagonal_rule, NE, NW, SE, SW};
use crate::{Mask, DIAG, OPEN, UNIT, WALL};
pub(crate) use swarmex_grid::with_wide_vectors;

/// One kernel's rule: the distances it spreads and how a step enters a neighbour.
///
/// The wave calls these methods only with indices of cells of the mask it spreads over, and checks first that
/// [`Wave::len`] is at least the mask's length, so implementations may index their arrays unchecked.
pub(crate) trait Wave {
    /// Returns the length of the wave's arrays.
    fn len(&self) -> usize;
    /// Returns the raw distance of padded cell `c`.
    fn dist(&self, c: usize) -> u64;
    /// Prepares to spread from cell `c`, which the wave has just settled.
    fn enter(&mut self, c: usize);
    /// Whether the wave marks closed cells in its distances ([`CLOSED_MARK`], set up with
    /// [`fill_marked`]): then no step improves them, and the wave never reads the mask's bytes.
    const MARKED: bool = false;
    /// Returns all ones when the wave from the entered cell may not step into cell `n`, whose mask byte
    /// is `byte`; zero when it may. By default: never for a marked wave (its marks refuse every
    /// offer), else unless the cell is [`OPEN`].
    #[inline(always)]
    fn closed(&self, _n: usize, byte: u8) -> u64 {
        if Self::MARKED {
            0
        } else {
            ((byte != OPEN) as u64).wrapping_neg()
        }
    }
    /// Whether the wave reads the corner rule from the mask's corner bits ([`Mask::corners`]: one
    /// pass over the grid to compute, then one byte per settled cell) rather than testing four sides
    /// per settled cell: by default yes, for waves that cover the grid.
    const CORNER_BITS: bool = true;
    /// Hints that the three cells of a row from `west` on will be read soon.
    #[inline(always)]
    fn prefetch(&self, _west: usize) {}
    /// Offers cell `n` the distance `cand` (`u64::MAX` for a closed step); returns true when `n` must be
    /// queued: its distance improved into a whole distance it was not queued at.
    fn offer(&mut self, n: usize, cand: u64) -> bool;
}

/// What a wave does with a cell it has just settled, as its `visit` callback decides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Visit {
    /// Spread from the cell, and go on.
    Spread,
    /// Do not spread from the cell: nothing the caller wants lies beyond it.
    Hold,
    /// Spread from the cell, and stop after the current bucket.
    Finish,
}

/// The three live buckets of a wave, kept between waves.
#[derive(Default)]
pub(crate) struct Ring {
    buckets: [Vec<u32>; 3],
    /// Where a paused wave stands ([`Ring::sweep_to`]).
    front: Front,
}

/// Where a wave stands between two sweeps: the bucket it sweeps next and how many entries each live
/// bucket holds.
#[derive(Clone, Copy, Debug, Default)]
struct Front {
    k: usize,
    current: usize,
    next: usize,
    later: usize,
}

impl Ring {
    /// Spreads over `mask` in order of whole distance. `levels[k]` lists cells that join the wave at bucket `k`
    /// (the sources at 0; seeds anywhere), each already holding its distance in the wave. `visit` sees
    /// every settled cell and says whether to spread from it and whether to stop after the current
    /// bucket ([`Visit`]). Every listed and reached cell must be an interior cell of the padded mask.
    pub(crate) fn spread<W: Wave>(
        &mut self,
        mask: &Mask,
        levels: &[Vec<u32>],
        wave: &mut W,
        mut visit: impl FnMut(usize) -> Visit,
    ) {
        self.restart();
        self.sweep_to(mask, levels, wave, usize::MAX, |c, _| visit(c));
    }

    /// Empties the buckets, for a new wave that [`Ring::sweep_to`] then sweeps.
    pub(crate) fn restart(&mut self) {
        self.front = Front::default();
    }

    /// Sweeps the wave on from where the last call left it (from the start after
    /// [`Ring::restart`]) as [`Ring::spread`] does, but no bucket after bucket `last`: the cells nearer
    /// than `last + 1` whole cells are then settled, and farther ones hold upper bounds or nothing.
    /// `visit` sees each settled cell's raw distance too. Returns true when it paused there with
    /// entries still queued (some perhaps stale), false when the wave ran out or `visit` finished it
    /// (a wave that is finished cannot go on).
    pub(crate) fn sweep_to<W: Wave>(
        &mut self,
        mask: &Mask,
        levels: &[Vec<u32>],
        wave: &mut W,
        last: usize,
        mut visit: impl FnMut(usize, u64) -> Visit,
    ) -> bool {
        let cells = mask.bytes();
        assert!(wave.len() >= cells.len(), "the wave covers the mask");
        // SAFETY: the border of the padded mask is WALL, which no wave enters, and the joining cells are
        // interior cells (checked by the kernels with `check_interior`), so every settled cell is interior
        // and its eight neighbours are inside `cells`.
        let byte = |n: usize| unsafe { *cells.get_unchecked(n) };
        let stride = mask.stride();
        let [current, next, later] = &mut self.buckets;
        // A cell enters a bucket at most once (it is requeued only into another whole distance), so
        // every bucket has room for the whole mask plus one unused slot written by the step loop.
        for bucket in [&mut *current, &mut *next, &mut *later] {
            if bucket.len() < cells.len() + 1 {
                bucket.resize(cells.len() + 1, 0);
            }
        }
        let Front {
            mut k,
            current: mut n_current,
            next: mut n_next,
            later: mut n_later,
        } = self.front;
        // The corner rule on the corner bits: all four set when corner cutting is allowed, so that every
        // diagonal passes; all cleared with no diagonal moves.
        let (cut, keep) = diagonal_rule(mask.corners());
        let corner_bits_of_mask = W::CORNER_BITS.then(|| mask.diagonals());
        let corners: &[u8] = corner_bits_of_mask.as_deref().unwrap_or(cells);
        assert_eq!(
            corners.len(),
            cells.len(),
            "the mask's corner bits cover it"
        );
        // Grids this small stay in the nearest caches, where prefetching only costs.
        let fetch = cells.len() > PREFETCH_CELLS;
        if k > last {
            return k < levels.len() || n_current + n_next > 0;
        }
        while k < levels.len() || n_current + n_next + n_later > 0 {
            if let Some(joining) = levels.get(k) {
                if current.len() < n_current + joining.len() {
                    current.resize(n_current + joining.len() + 64, 0);
                }
                current[n_current..n_current + joining.len()].copy_from_slice(joining);
                n_current += joining.len();
            }
            let mut stop = false;
            for i in 0..n_current {
                // SAFETY: i < n_current <= current.len().
                let c = unsafe { *current.get_unchecked(i) } as usize;
                if fetch && i + AHEAD < n_current {
                    // SAFETY: as for `c`.
                    let ahead = unsafe { *current.get_unchecked(i + AHEAD) };
                    let a = ahead as usize;
                    for row in [a - stride, a, a + stride] {
                        wave.prefetch(row - 1);
                    }
                    if W::CORNER_BITS {
                        prefetch(corners, a);
                    }
                }
                let dc = wave.dist(c);
                if (dc >> 32) as usize != k {
                    continue; // a stale entry: the cell improved into an earlier bucket
                }
                match visit(c, dc) {
                    Visit::Spread => {}
                    Visit::Hold => continue,
                    Visit::Finish => stop = true,
                }
                wave.enter(c);
                let (north, west, east, south) = (c - stride, c - 1, c + 1, c + stride);
                let allowed = if W::CORNER_BITS {
                    // SAFETY: as for `byte` (the corner bits have one byte per cell, checked above).
                    unsafe { *corners.get_unchecked(c) }
                } else {
                    let open = |n: usize| byte(n) != WALL;
                    corner_bits(open(north), open(west), open(east), open(south))
                };
                let allowed = ((allowed | cut) & keep) as u64;
                let mut step = |n: usize, cand: u64, bucket: &mut Vec<u32>, len: &mut usize| {
                    let cand = cand | wave.closed(n, byte(n));
                    // SAFETY: `bucket` has room for every cell once and one slot more (sized above).
                    unsafe { *bucket.get_unchecked_mut(*len) = n as u32 };
                    *len += wave.offer(n, cand) as usize;
                };
                for n in [north, west, east, south] {
                    step(n, dc + UNIT, next, &mut n_next);
                }
                let diag = dc + DIAG;
                let (bucket, len) = if (diag >> 32) as usize == k + 1 {
                    (&mut *next, &mut n_next)
                } else {
                    (&mut *later, &mut n_later)
                };
                for (n, bit) in [
                    (north - 1, NW),
                    (north + 1, NE),
                    (south - 1, SW),
                    (south + 1, SE),
                ] {
                    let ok = (allowed >> bit.trailing_zeros()) & 1;
                    step(n, diag | (ok ^ 1).wrapping_neg(), bucket, len);
                }
            }
            std::mem::swap(current, next);
            std::mem::swap(next, later);
            n_current = n_next;
            n_next = n_later;
            n_later = 0;
            k += 1;
            if stop {
                self.front = Front::default();
                return false;
            }
            if k > last {
                self.front = Front {
                    k,
                    current: n_current,
                    next: n_next,
                    later: n_later,
                };
                return k < levels.len() || n_current + n_next > 0;
            }
        }
        self.front = Front {
            k,
            ..Front::default()
        };
        false
    }
}

/// Lists cell `c`, which holds the raw distance `dist`, to join a wave at its whole distance
/// (`levels` as [`Ring::spread`] takes them), adding levels as needed.
pub(crate) fn join(levels: &mut Vec<Vec<u32>>, c: usize, dist: u64) {
    let level = (dist >> 32) as usize;
    if levels.len() <= level {
        levels.resize_with(level + 1, Vec::new);
    }
    levels[level].push(c as u32);
}

/// A closed cell's distance during a wave, for waves that mark closed cells in their distances: below
/// every step (a step costs at least [`UNIT`]), so no offer improves it, and unlike any source's 0.
pub(crate) const CLOSED_MARK: u64 = 1;

/// The starting distance of a cell with mask byte `byte` in a wave that marks closed cells: unreached
/// (`u64::MAX`) where open, else [`CLOSED_MARK`].
#[inline]
pub(crate) fn marked(byte: u8) -> u64 {
    mark(byte, u64::MAX, CLOSED_MARK)
}

/// The starting value of a cell with mask byte `byte` in a wave that marks closed cells with `closed`,
/// and unreached open cells with `open`.
#[inline]
pub(crate) fn mark(byte: u8, open: u64, closed: u64) -> u64 {
    // Branch-free, so that a fill of many cells vectorises.
    choose(byte == OPEN, open, closed)
}

/// Returns `a` when `yes`, else `b`, without a branch (a mask of all ones or none), so that loops
/// over many cells vectorise.
#[inline(always)]
pub(crate) fn choose(yes: bool, a: u64, b: u64) -> u64 {
    b ^ ((a ^ b) & (yes as u64).wrapping_neg())
}

/// Fills `v` with the starting distances of a marked wave over `mask` (see [`marked`]).
pub(crate) fn fill_marked(v: &mut Vec<u64>, mask: &Mask) {
    fill_from(v, mask.bytes(), |&b| marked(b));
}

/// Sets `v` to `f` of each item of `from`, in a loop over a slice of the right length (which
/// vectorises where `f` does).
#[inline(always)]
pub(crate) fn fill_from<T, U: Copy + Default>(v: &mut Vec<U>, from: &[T], f: impl Fn(&T) -> U) {
    // Every item is overwritten: only a change of length needs the vector cleared first (a resize to
    // the same length writes nothing).
    if v.len() != from.len() {
        v.clear();
        v.resize(from.len(), U::default());
    }
    with_wide_vectors(|| {
        for (out, x) in v.iter_mut().zip(from) {
            *out = f(x);
        }
    });
}

/// Returns the distance a marked wave holds, `UNREACHABLE` for a mark (below one step: no distance).
#[inline]
pub(crate) fn unmarked(d: u64) -> crate::Dist {
    if d < UNIT {
        crate::Dist::UNREACHABLE
    } else {
        crate::Dist(d)
    }
}

/// How many queued cells ahead of the one being settled the wave prefetches.
const AHEAD: usize = 8;
/// The largest mask (in cells) the wave does not prefetch for.
const PREFETCH_CELLS: usize = 1 << 14;

/// Hints that `v[i]` will be read soon (nothing where the target has no such hint).
#[inline(always)]
pub(crate) fn prefetch<T>(v: &[T], i: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        // SAFETY: a prefetch never faults, whatever the address.
        unsafe { _mm_prefetch::<_MM_HINT_T0>(v.as_ptr().wrapping_add(i) as *const i8) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (v, i);
}

/// Reads `v[i]` without a bounds check, for [`Wave`] implementations (see its contract).
#[inline(always)]
pub(crate) fn get<T: Copy>(v: &[T], i: usize) -> T {
    debug_assert!(i < v.len());
    // SAFETY: the wave only passes indices of mask cells, and checked that the wave covers the mask.
    unsafe { *v.get_unchecked(i) }
}

/// Writes `v[i]` without a bounds check, for [`Wave`] implementations (see its contract).
#[inline(always)]
pub(crate) fn set<T>(v: &mut [T], i: usize, x: T) {
    debug_assert!(i < v.len());
    // SAFETY: as for `get`.
    unsafe { *v.get_unchecked_mut(i) = x }
}

/// Lowers `d[n]` to `cand` where that is smaller, and returns the old value.
#[inline(always)]
pub(crate) fn lower(d: &mut [u64], n: usize, cand: u64) -> u64 {
    let old = get(d, n);
    set(d, n, old.min(cand));
    old
}

/// Whether a cell whose distance was `old` and was offered `cand` must be queued: it improved into a
/// whole distance where it is not queued yet (a cell already queued in the same bucket keeps its one
/// entry).
#[inline(always)]
pub(crate) fn requeue(old: u64, cand: u64) -> bool {
    // Improving into another whole distance is improving the whole distance: one compare.
    cand >> 32 < old >> 32
}

/// Panics unless every cell of `sources` is an interior cell of the padded mask: the wave reads the eight
/// neighbours of every cell it settles.
pub(crate) fn check_interior(mask: &Mask, sources: &[u32]) {
    let stride = mask.stride();
    for &s in sources {
        let (x, y) = (s as usize % stride, s as usize / stride);
        assert!(
            (1..=mask.width()).contains(&x) && (1..=mask.height()).contains(&y),
            "node {s} is not a cell of the {}x{} mask",
            mask.width(),
            mask.height()
        );
    }
}
