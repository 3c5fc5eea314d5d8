//! Occupancy grids for swarmex.
//!
//! This crate knows about cells and nothing about robots:
//!
//! - [`Grid`] is a dense `W x H` array addressed by `(x, y)` (x to the right, y downward, `(0, 0)` top-left)
//!   or by the cell index `y * W + x`.
//! - [`Terrain`] is a ground-truth cell (free or obstacle), [`Knowledge`] a cell of the shared map
//!   (unknown, free or obstacle). Both implement [`Passable`].
//! - [`step`] applies the 8-connected motion rule under a [`Corners`] rule; [`Components`] labels the
//!   connected free regions under the same rule.
//! - [`ascii`] reads and writes the plain map format (`#` obstacle, `.` free).
//!
//! ```
//! use swarmex_grid::{ascii, Terrain};
//! let grid = ascii::parse("#####\n#...#\n#####\n").unwrap();
//! assert_eq!((grid.width(), grid.height()), (5, 3));
//! assert_eq!(grid[grid.index(2, 1)], Terrain::Free);
//! ```

#![warn(missing_docs)]

pub mod ascii;
mod components;
mod grid;

pub use components::Components;
pub use grid::{moves, step, CellChar, Corners, Grid, Knowledge, Passable, Terrain, NEIGHBOURS};

/// Runs `f` compiled with AVX2 enabled where the processor has it (checked once, then cached), else
/// as it is: for the passes that fill, narrow or compare every cell of a grid. The result is the same
/// either way (the same integer code); `f` itself is inlined into the AVX2 copy, and what it calls
/// benefits only where that is inlined too.
#[inline(always)]
pub fn with_wide_vectors<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2")]
        unsafe fn wide<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, checked just above.
            return unsafe { wide(f) };
        }
    }
    f()
}
