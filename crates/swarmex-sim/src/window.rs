//! The part of the grid a team's view covers, and its cells. Three kinds of cell index meet in
//! planning: the grid's (every world map, every plan a robot follows), the window's (a group's map
//! with own maps, SPEC 11: a rectangle of the grid, row-major), and the distance transform's padded
//! nodes, which stay inside `swarmex-dt`. A [`Window`] converts between the first two.

use crate::comm::Bounds;

/// A rectangle of the grid, `width` x `height` cells from column `x0` and row `y0`, as a view's map
/// holds it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Window {
    x0: usize,
    y0: usize,
    width: usize,
    height: usize,
    grid_width: usize,
}

impl Window {
    /// The whole grid, `width` x `height` (window cells are grid cells).
    pub fn whole(width: usize, height: usize) -> Window {
        Window {
            x0: 0,
            y0: 0,
            width,
            height,
            grid_width: width,
        }
    }

    /// The cells of `bounds` (not empty) in a grid `grid_width` cells wide.
    pub fn of(bounds: Bounds, grid_width: usize) -> Window {
        Window {
            x0: bounds.x0,
            y0: bounds.y0,
            width: bounds.x1 - bounds.x0 + 1,
            height: bounds.y1 - bounds.y0 + 1,
            grid_width,
        }
    }

    /// The grid cell `(x, y)` of its first cell.
    pub fn origin(&self) -> (usize, usize) {
        (self.x0, self.y0)
    }

    /// Its width and height in cells.
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// Returns the window's cell of grid cell `cell` (which must lie inside it).
    pub fn local(&self, cell: usize) -> usize {
        let (x, y) = (cell % self.grid_width, cell / self.grid_width);
        debug_assert!(x >= self.x0 && y >= self.y0 && x - self.x0 < self.width);
        (y - self.y0) * self.width + (x - self.x0)
    }

    /// Returns the grid cell of the window's cell `local`.
    pub fn global(&self, local: usize) -> usize {
        (local / self.width + self.y0) * self.grid_width + (local % self.width + self.x0)
    }
}
