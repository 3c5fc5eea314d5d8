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
//! the same bucket: when the wave reaches bucket `k`, every cell in it is final and the order within the
//! bucket does not matter. A step costs less than 2, so only buckets `k`, `k + 1` and `k + 2` are ever live
//! and three reusable vectors suffice. Each cell is settled once: O(N) for N cells. One wave engine
//! (`wave.rs`) serves the single-label DT and both phases of the two-label kernels ([`two_label`]).
//!
//! ```
//! use swarmex_dt::{Dist, DistanceTransform};
//! use swarmex_grid::{ascii, Corners};
//! let grid = ascii::parse("....\n.##.\n....\n").unwrap();
//! let mut dt = DistanceTransform::new();
//! let mut field = grid.same_size(Dist::UNREACHABLE);
//! dt.compute(&grid, &[0], &[], Corners::Round, &mut field);
//! assert_eq!(field[grid.index(3, 0)], Dist::cells(3, 0));
//! // Round the wall: no diagonal may cut the wall's corner, so (0,0) -> (2,2) takes 4 orthogonal steps.
//! assert_eq!(field[grid.index(2, 2)], Dist::cells(4, 0));
//! assert_eq!(field[grid.index(1, 1)], Dist::UNREACHABLE);
//! ```

#![warn(missing_docs)]

mod dist;
mod edge;
mod flagged;
mod mask;
mod node;
mod path;
mod transform;
pub mod two_label;
mod wave;

pub use dist::{step_cost, Dist, DIAG, UNIT};
pub use edge::UnknownEdge;
pub(crate) use flagged::for_each_flagged;
pub use mask::Mask;
pub(crate) use mask::{NE, NW, OPEN, SE, SW, WALL};
pub use node::{Field, Node};
pub use path::path_down;
pub use transform::DistanceTransform;
pub use two_label::{
    BitSets, Label, NearestBits, NearestLabels, NearestSets, TieLists, TieSets, TwoLabel,
    MAX_SOURCES, NO_SOURCE,
};
