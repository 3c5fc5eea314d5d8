//! The DT's view of a grid: one byte per cell, with a one-cell wall border so that no neighbour lookup
//! needs a bounds check.

use swarmex_grid::{Grid, Passable};

/// A cell the wave may enter.
pub const OPEN: u8 = 0;
/// A cell the wave may not enter but which does not block diagonal moves past it (a robot).
pub const BLOCKED: u8 = 1;
/// A wall: not enterable, and a diagonal move may not cut its corner (an obstacle, or outside the grid).
pub const WALL: u8 = 2;

/// A grid of [`OPEN`], [`BLOCKED`] and [`WALL`] bytes, padded by one cell of `WALL` on every side.
///
/// Cells are addressed by *padded* indices: `(x, y)` of the original grid is `(y + 1) * stride + x + 1`
/// with `stride = width + 2`. [`Mask::padded`] and [`Mask::unpadded`] convert.
#[derive(Clone, Debug, Default)]
pub struct Mask {
    width: usize,
    height: usize,
    cells: Vec<u8>,
}

impl Mask {
    /// Returns an empty mask; [`Mask::build`] gives it a grid.
    pub fn new() -> Self {
        Self::default()
    }

    /// Rebuilds the mask from `grid`: passable cells open, the rest walls. Reuses the allocation.
    pub fn build<T: Passable>(&mut self, grid: &Grid<T>) {
        let (w, h) = (grid.width(), grid.height());
        self.width = w;
        self.height = h;
        let stride = w + 2;
        self.cells.clear();
        self.cells.resize(stride * (h + 2), WALL);
        for (y, row) in grid.cells().chunks(w.max(1)).enumerate().take(h) {
            let base = (y + 1) * stride + 1;
            for (m, cell) in self.cells[base..base + w].iter_mut().zip(row) {
                *m = if cell.is_passable() { OPEN } else { WALL };
            }
        }
    }

    /// Returns the width of the original grid.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Returns the height of the original grid.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Returns the distance between vertically adjacent cells in padded indices: `width + 2`.
    #[inline]
    pub fn stride(&self) -> usize {
        self.width + 2
    }

    /// Returns the number of padded cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Returns true when the mask holds no grid.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Returns the padded index of cell index `i` of the original grid.
    #[inline]
    pub fn padded(&self, i: usize) -> usize {
        let (x, y) = (i % self.width, i / self.width);
        (y + 1) * self.stride() + x + 1
    }

    /// Returns the original grid's index of padded index `p`, which must not be on the border.
    #[inline]
    pub fn unpadded(&self, p: usize) -> usize {
        let s = self.stride();
        (p / s - 1) * self.width + (p % s - 1)
    }

    /// Returns the byte of padded cell `p`.
    #[inline]
    pub fn get(&self, p: usize) -> u8 {
        self.cells[p]
    }

    /// Sets the byte of padded cell `p`.
    #[inline]
    pub fn set(&mut self, p: usize, value: u8) {
        self.cells[p] = value;
    }

    /// Returns all bytes, border included.
    pub fn bytes(&self) -> &[u8] {
        &self.cells
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarmex_grid::ascii;

    #[test]
    fn pads_with_walls_and_maps_indices() {
        let g = ascii::parse(".#.\n...\n").unwrap();
        let mut m = Mask::new();
        m.build(&g);
        assert_eq!(m.stride(), 5);
        assert_eq!(m.len(), 20);
        for i in 0..g.len() {
            assert_eq!(m.unpadded(m.padded(i)), i);
        }
        assert_eq!(m.get(m.padded(1)), WALL);
        assert_eq!(m.get(m.padded(0)), OPEN);
        assert_eq!(m.get(0), WALL);
        assert_eq!(m.get(19), WALL);
    }
}
