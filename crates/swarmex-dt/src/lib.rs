//! Exact 8-connected geodesic distance transforms (DT) on a [`Grid`](swarmex_grid::Grid).
//!
//! A DT gives every cell its shortest path distance from the nearest of a set of source cells, moving
//! orthogonally at cost 1 and diagonally at cost sqrt(2), through passable cells only, with the same corner
//! rule as robot motion ([`swarmex_grid::step`]). Cells no path reaches hold [`Dist::UNREACHABLE`].
//!
//! # Exact arithmetic
//! A path with `a` orthogonal and `b` diagonal steps has length `a + b * sqrt(2)`; because sqrt(2) is
//! irrational, two paths have equal length exactly when they have the same `a` and `b`. [`Dist`] stores
//! lengths as integers in units of 2^-32 cell, with sqrt(2) rounded once to [`DIAG`]: equal lengths are
//! bit-identical whatever the order in which the steps were summed, so ties between robots are exact, and
//! distinct lengths keep their true order on any grid up to billions of cells.
//!
//! # Algorithm
//! A bucket queue in the manner of Dial and Dinitz: bucket `k` holds the cells whose tentative distance lies
//! in `[k, k + 1)`. The smallest step costs exactly 1, so no cell of bucket `k` can improve another cell of
//! the same bucket: when the sweep reaches bucket `k`, every cell in it is final and the order within the
//! bucket does not matter. A step costs less than 2, so only buckets `k`, `k + 1` and `k + 2` are ever live
//! and three reusable vectors suffice. Each cell is settled once: O(N) for N cells. One sweep engine
//! (`sweep.rs`) serves the single-label DT and both phases of [`NearestBits`].
//!
//! ```
//! use swarmex_dt::{Dist, DistanceTransform};
//! use swarmex_grid::ascii;
//! let grid = ascii::parse("....\n.##.\n....\n").unwrap();
//! let mut dt = DistanceTransform::new();
//! let mut field = grid.same_size(Dist::UNREACHABLE);
//! dt.compute(&grid, &[0], &[], false, &mut field);
//! assert_eq!(field[grid.index(3, 0)], Dist::cells(3, 0));
//! // Round the wall: no diagonal may cut the wall's corner, so (0,0) -> (2,2) takes 4 orthogonal steps.
//! assert_eq!(field[grid.index(2, 2)], Dist::cells(4, 0));
//! assert_eq!(field[grid.index(1, 1)], Dist::UNREACHABLE);
//! ```

mod mask;
mod nearest;
mod nearest_bits;
mod nearest_sets;
mod sweep;
mod transform;

pub use mask::{Mask, BLOCKED, NE, NW, OPEN, SE, SW, WALL};
pub use nearest::{Label, NearestTwo, NO_SOURCE};
pub use nearest_bits::{NearestBits, MAX_SOURCES};
pub use nearest_sets::NearestSets;

/// What a two-label kernel ([`NearestTwo`], [`NearestBits`]) gives per padded cell after a run.
pub trait NearestLabels {
    /// The nearest source (the lowest-numbered where several tie) and its distance.
    fn first(&self, p: usize) -> Label;
    /// The second-nearest distance: the nearest again where sources tie, with a second tied source;
    /// elsewhere the nearest other source's, with that source where the kernel keeps it
    /// ([`NO_SOURCE`] where not: [`NearestBits`] and [`NearestSets`] never keep it).
    fn second(&self, p: usize) -> Label;
    /// Calls `f` with every source tied with the nearest distance beyond the first two.
    fn for_each_extra_tie(&self, p: usize, f: &mut dyn FnMut(u32));
    /// Source `j`'s distance wherever `j` is a nearest source (exact along its shortest paths to such
    /// cells); elsewhere `UNREACHABLE` or a distance the kernel happened to keep.
    fn dist_from(&self, p: usize, j: u32) -> Dist;
}

impl NearestLabels for NearestTwo {
    #[inline]
    fn first(&self, p: usize) -> Label {
        NearestTwo::first(self, p)
    }
    #[inline]
    fn second(&self, p: usize) -> Label {
        NearestTwo::second(self, p)
    }
    fn for_each_extra_tie(&self, p: usize, f: &mut dyn FnMut(u32)) {
        NearestTwo::for_each_extra_tie(self, p, f)
    }
    fn dist_from(&self, p: usize, j: u32) -> Dist {
        NearestTwo::dist_from(self, p, j)
    }
}

impl NearestLabels for NearestSets {
    #[inline]
    fn first(&self, p: usize) -> Label {
        NearestSets::first(self, p)
    }
    #[inline]
    fn second(&self, p: usize) -> Label {
        NearestSets::second(self, p)
    }
    fn for_each_extra_tie(&self, p: usize, f: &mut dyn FnMut(u32)) {
        NearestSets::for_each_extra_tie(self, p, f)
    }
    fn dist_from(&self, p: usize, j: u32) -> Dist {
        NearestSets::dist_from(self, p, j)
    }
}

impl NearestLabels for NearestBits {
    #[inline]
    fn first(&self, p: usize) -> Label {
        NearestBits::first(self, p)
    }
    #[inline]
    fn second(&self, p: usize) -> Label {
        NearestBits::second(self, p)
    }
    fn for_each_extra_tie(&self, p: usize, f: &mut dyn FnMut(u32)) {
        NearestBits::for_each_extra_tie(self, p, f)
    }
    fn dist_from(&self, p: usize, j: u32) -> Dist {
        NearestBits::dist_from(self, p, j)
    }
}
pub use transform::DistanceTransform;

use std::fmt;
use swarmex_grid::CellChar;

/// One orthogonal step, in [`Dist`] units.
pub const UNIT: u64 = 1 << 32;
/// One diagonal step, sqrt(2) rounded to the nearest [`Dist`] unit.
pub const DIAG: u64 = 6_074_001_000;

/// A path distance in units of 2^-32 cell, or [`Dist::UNREACHABLE`].
///
/// Ordering is the ordering of distances, with `UNREACHABLE` above every finite distance; still, never use
/// `UNREACHABLE` as a number: test it with [`Dist::is_reachable`] first.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
#[repr(transparent)]
pub struct Dist(pub u64);

impl Dist {
    /// The distance of a source from itself.
    pub const ZERO: Dist = Dist(0);
    /// The value of a cell that no path reaches (the paper writes -1).
    pub const UNREACHABLE: Dist = Dist(u64::MAX);

    /// Returns the length of a path with `orthogonal` unit steps and `diagonal` sqrt(2) steps.
    pub const fn cells(orthogonal: u64, diagonal: u64) -> Dist {
        Dist(orthogonal * UNIT + diagonal * DIAG)
    }

    /// Returns true for a finite distance.
    #[inline]
    pub fn is_reachable(self) -> bool {
        self != Dist::UNREACHABLE
    }

    /// Returns the distance in cells, or `None` when unreachable.
    pub fn to_cells(self) -> Option<f64> {
        self.is_reachable().then(|| self.0 as f64 / UNIT as f64)
    }

    /// Returns the whole number of cells (the distance rounded down), which is the bucket of the queue.
    #[inline]
    pub fn floor_cells(self) -> u64 {
        self.0 >> 32
    }

    /// Views a slice of distances as their raw units, for kernels that compute on integers.
    pub fn as_raw_mut(dists: &mut [Dist]) -> &mut [u64] {
        // SAFETY: `Dist` is `repr(transparent)` over `u64`.
        unsafe { &mut *(dists as *mut [Dist] as *mut [u64]) }
    }

    /// Converts a non-negative length in cells to `Dist` units, rounding to the nearest unit.
    pub fn from_cells(cells: f64) -> Dist {
        Dist((cells.max(0.0) * UNIT as f64).round() as u64)
    }
}

impl fmt::Debug for Dist {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.to_cells() {
            Some(d) => write!(f, "{d:.4}"),
            None => f.write_str("unreachable"),
        }
    }
}

/// Pictures a distance field as the last digit of each rounded distance, `-` where unreachable.
impl CellChar for Dist {
    fn to_char(&self) -> char {
        match self.to_cells() {
            Some(d) => char::from_digit((d.round() as u64 % 10) as u32, 10).unwrap_or('?'),
            None => '-',
        }
    }
}

/// Returns the cost of the move `(dx, dy)` between neighbours.
#[inline]
pub fn step_cost(dx: isize, dy: isize) -> u64 {
    if dx != 0 && dy != 0 {
        DIAG
    } else {
        UNIT
    }
}

/// Calls `f` with the index of every nonzero byte of `flags`, in ascending order, looking at eight
/// bytes at a time: for passes that first compute a flag per cell over parallel slices (which the
/// compiler vectorises) and then visit the few flagged cells.
pub fn for_each_flagged(flags: &[u8], mut f: impl FnMut(usize)) {
    let mut eights = flags.chunks_exact(8);
    for (chunk, eight) in eights.by_ref().enumerate() {
        let mut bits = u64::from_le_bytes(eight.try_into().expect("eight flags"));
        while bits != 0 {
            f(chunk * 8 + bits.trailing_zeros() as usize / 8);
            // Clear the lowest nonzero byte.
            bits &= !(0xff << (bits.trailing_zeros() / 8 * 8));
        }
    }
    let tail = flags.len() - eights.remainder().len();
    for (i, &flag) in eights.remainder().iter().enumerate() {
        if flag != 0 {
            f(tail + i);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarmex_grid::{ascii, Grid, Terrain};

    #[test]
    fn for_each_flagged_lists_every_nonzero_byte_in_order() {
        for len in [0, 1, 7, 8, 9, 23, 64] {
            let flags: Vec<u8> = (0..len).map(|i| [0, 1, 0, 0, 7, 0, 255][i % 7]).collect();
            let mut seen = Vec::new();
            for_each_flagged(&flags, |i| seen.push(i));
            let expected: Vec<usize> = (0..len).filter(|&i| flags[i] != 0).collect();
            assert_eq!(seen, expected, "{len} flags");
        }
    }

    #[test]
    fn diag_is_sqrt2_rounded() {
        let exact = std::f64::consts::SQRT_2 * UNIT as f64;
        assert!((DIAG as f64 - exact).abs() <= 0.5);
    }

    #[test]
    fn blocked_cells_are_walls_but_not_corners() {
        let g = ascii::parse("...\n...\n...\n").unwrap();
        let mut dt = DistanceTransform::new();
        let mut out = g.same_size(Dist::ZERO);
        // Block the centre: (0,0) -> (2,2) must go round it, but (0,0) -> (1,0) -> (2,1) may pass diagonally
        // beside the blocked centre.
        dt.compute(&g, &[0], &[4], false, &mut out);
        assert_eq!(out[4], Dist::UNREACHABLE);
        assert_eq!(out[g.index(2, 1)], Dist::cells(1, 1));
        assert_eq!(out[g.index(2, 2)], Dist::cells(2, 1));
        // The next call forgets the blocked cell.
        dt.compute(&g, &[0], &[], false, &mut out);
        assert_eq!(out[g.index(2, 2)], Dist::cells(0, 2));
    }

    #[test]
    fn multi_source_takes_the_nearest() {
        let g = Grid::new(7, 1, Terrain::Free);
        let mut dt = DistanceTransform::new();
        let mut out = g.same_size(Dist::ZERO);
        dt.compute(&g, &[0, 6], &[], false, &mut out);
        let got: Vec<_> = out.cells().iter().map(|d| d.floor_cells()).collect();
        assert_eq!(got, vec![0, 1, 2, 3, 2, 1, 0]);
        assert_eq!(format!("{out:?}"), "Grid 7x1\n0123210\n");
    }

    #[test]
    fn a_source_on_a_wall_still_spreads() {
        let g = ascii::parse("#..\n").unwrap();
        let mut dt = DistanceTransform::new();
        let mut out = g.same_size(Dist::ZERO);
        dt.compute(&g, &[0], &[0], false, &mut out);
        assert_eq!(out[2], Dist::cells(2, 0));
    }
}
