//! Occupancy grids for swarmex.
//!
//! This crate knows about cells and nothing about robots:
//!
//! - [`Grid`] is a dense `W x H` array addressed by `(x, y)` (x to the right, y downward, `(0, 0)` top-left)
//!   or by the cell index `y * W + x`.
//! - [`Terrain`] is a ground-truth cell (free or obstacle), [`Knowledge`] a cell of the shared map
//!   (unknown, free or obstacle). Both implement [`Passable`].
//! - [`step`] applies the 8-connected motion rule, with or without corner cutting; [`Components`] labels the
//!   connected free regions under the same rule.
//! - [`ascii`] reads and writes the plain map format (`#` obstacle, `.` free).
//!
//! ```
//! use swarmex_grid::{ascii, Terrain};
//! let grid = ascii::parse("#####\n#...#\n#####\n").unwrap();
//! assert_eq!((grid.width(), grid.height()), (5, 3));
//! assert_eq!(grid[grid.index(2, 1)], Terrain::Free);
//! ```

pub mod ascii;
mod components;
mod grid;

pub use components::Components;
pub use grid::{moves, step, CellChar, Grid, Knowledge, Passable, Terrain, NEIGHBOURS};
