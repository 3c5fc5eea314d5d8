//! The DT's view of a grid: one byte per cell, with a one-cell wall border so that no neighbour lookup
//! needs a bounds check.

use std::cell::{Cell, Ref, RefCell};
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
    /// By padded cell: which diagonal moves from it the corner rule allows ([`Mask::corners`]),
    /// computed when first asked for after a build (`corners_valid`).
    corners: RefCell<Vec<u8>>,
    corners_valid: Cell<bool>,
}

/// The bits of [`Mask::corners`]: the diagonal move to the north-west, north-east, south-west and
/// south-east neighbour passes no wall corner.
pub const NW: u8 = 1;
/// See [`NW`].
pub const NE: u8 = 2;
/// See [`NW`].
pub const SW: u8 = 4;
/// See [`NW`].
pub const SE: u8 = 8;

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
        swarmex_grid::with_wide_vectors(|| {
            for (y, row) in grid.cells().chunks(w.max(1)).enumerate().take(h) {
                let base = (y + 1) * stride + 1;
                for (m, cell) in self.cells[base..base + w].iter_mut().zip(row) {
                    *m = if cell.is_passable() { OPEN } else { WALL };
                }
            }
        });
        self.corners_valid.set(false);
    }

    /// The corner rule's verdict on the four diagonal moves from interior cell `p`.
    fn corners_at(&self, p: usize) -> u8 {
        let stride = self.stride();
        let open = |q: usize| self.cells[q] != WALL;
        corner_bits(open(p - stride), open(p - 1), open(p + 1), open(p + stride))
    }

    /// Returns, by padded cell, which diagonal moves from it pass no wall corner (bits [`NW`], [`NE`],
    /// [`SW`], [`SE`]; none on the border). The first call after [`Mask::build`] computes them, in
    /// one pass over the mask: a sweep that covers the grid asks for them, a short one does not.
    pub fn corners(&self) -> Ref<'_, [u8]> {
        if !self.corners_valid.get() {
            let (w, h, stride) = (self.width, self.height, self.stride());
            let mut corners = self.corners.borrow_mut();
            corners.clear();
            corners.resize(self.cells.len(), 0);
            if w > 0 && h > 0 {
                // Each interior cell's four sides, as parallel slices, which the compiler
                // vectorises (the border cells in that range get none: their north and south are
                // border walls).
                let (first, count) = (stride + 1, (h - 1) * stride + w);
                let side = |from: usize| &self.cells[from..from + count];
                let (north, west) = (side(first - stride), side(first - 1));
                let (east, south) = (side(first + 1), side(first + stride));
                let out = &mut corners[first..first + count];
                swarmex_grid::with_wide_vectors(|| {
                    for i in 0..count {
                        let open = |side: &[u8]| side[i] != WALL;
                        out[i] = corner_bits(open(north), open(west), open(east), open(south));
                    }
                });
            }
            self.corners_valid.set(true);
        }
        Ref::map(self.corners.borrow(), |c| c.as_slice())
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

    /// Sets the byte of padded cell `p` (keeping [`Mask::corners`] up to date).
    #[inline]
    pub fn set(&mut self, p: usize, value: u8) {
        let was_wall = self.cells[p] == WALL;
        self.cells[p] = value;
        if was_wall != (value == WALL) && self.corners_valid.get() {
            // The cell is a side of its four orthogonal neighbours' diagonal moves.
            let stride = self.stride();
            for q in [p.wrapping_sub(stride), p.wrapping_sub(1), p + 1, p + stride] {
                let (x, y) = (q % stride, q / stride);
                if (1..=self.width).contains(&x) && (1..=self.height).contains(&y) {
                    let bits = self.corners_at(q);
                    self.corners.get_mut()[q] = bits;
                }
            }
        }
    }

    /// Returns all bytes, border included.
    pub fn bytes(&self) -> &[u8] {
        &self.cells
    }
}

/// The diagonal moves that pass no wall corner, from whether the cell's north, west, east and south
/// neighbours are free of walls.
#[inline(always)]
pub(crate) fn corner_bits(n: bool, w: bool, e: bool, s: bool) -> u8 {
    let bit = |ok: bool, bit: u8| if ok { bit } else { 0 };
    bit(n & w, NW) | bit(n & e, NE) | bit(s & w, SW) | bit(s & e, SE)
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

    #[test]
    fn corners_follow_the_walls() {
        let g = ascii::parse("...\n.#.\n...\n").unwrap();
        let mut m = Mask::new();
        m.build(&g);
        let at = |x: usize, y: usize| m.padded(y * 3 + x);
        // The middle wall blocks every diagonal that passes its corner, and the border the rest; a
        // move onto the wall itself is the wave's business, not the corner rule's.
        assert_eq!(m.corners()[at(0, 0)], SE);
        assert_eq!(m.corners()[at(1, 0)], 0);
        assert_eq!(m.corners()[at(0, 1)], 0);
        let mut open = Mask::new();
        open.build(&ascii::parse("...\n...\n...\n").unwrap());
        assert_eq!(open.corners()[at(1, 1)], NW | NE | SW | SE);
        assert_eq!(open.corners()[at(0, 0)], SE);
        // Setting and clearing a wall updates its neighbours; a blocked cell is no wall.
        open.set(at(1, 0), WALL);
        assert_eq!(open.corners()[at(1, 1)], SW | SE);
        // Before the first request the bits are computed from the bytes as they are then.
        let mut late = Mask::new();
        late.build(&ascii::parse("...\n...\n...\n").unwrap());
        late.set(at(1, 0), WALL);
        assert_eq!(*late.corners(), *open.corners());
        assert_eq!(open.corners()[at(0, 0)], 0);
        open.set(at(1, 0), BLOCKED);
        assert_eq!(open.corners()[at(1, 1)], NW | NE | SW | SE);
        assert_eq!(open.corners()[at(0, 0)], SE);
    }

    #[test]
    fn built_corners_equal_the_rule_cell_by_cell() {
        let mut seed = 7u32;
        for (w, h) in [(1, 1), (1, 5), (5, 1), (2, 3), (7, 6), (13, 9)] {
            let text: String = (0..h)
                .map(|_| {
                    let row: String = (0..w)
                        .map(|_| {
                            seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12_345);
                            if (seed >> 16).is_multiple_of(3) {
                                '#'
                            } else {
                                '.'
                            }
                        })
                        .collect();
                    row + "\n"
                })
                .collect();
            let mut m = Mask::new();
            m.build(&ascii::parse(&text).unwrap());
            for p in 0..m.len() {
                let (x, y) = (p % m.stride(), p / m.stride());
                let interior = (1..=w).contains(&x) && (1..=h).contains(&y);
                let want = if interior { m.corners_at(p) } else { 0 };
                assert_eq!(m.corners()[p], want, "{w}x{h}, cell {p}");
            }
        }
    }
}
