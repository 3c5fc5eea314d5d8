//! [`Dist`], the exact distance type of every transform, and its units.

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
///
/// ```
/// use swarmex_dt::Dist;
/// let d = Dist::cells(3, 1);
/// assert!((d.to_cells().unwrap() - (3.0 + 2f64.sqrt())).abs() < 1e-9);
/// assert!(d < Dist::UNREACHABLE && !Dist::UNREACHABLE.is_reachable());
/// ```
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diag_is_sqrt2_rounded() {
        let exact = std::f64::consts::SQRT_2 * UNIT as f64;
        assert!((DIAG as f64 - exact).abs() <= 0.5);
    }
}
