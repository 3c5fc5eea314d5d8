//! The DT's view of a grid: one byte per cell, with a one-cell wall border so that no neighbour lookup
//! needs a bounds check, and the corner rule the wave moves by.

use crate::Node;
use std::cell::{Cell, Ref, RefCell};
use swarmex_grid::{Corners, Grid, Passable};

/// A cell the wave may enter.
pub(crate) const OPEN: u8 = 0;
/// A cell the wave may not enter but which does not block diagonal moves past it (a robot).
pub(crate) const BLOCKED: u8 = 1;
/// A wall: not enterable, and a diagonal move may not cut its corner (an obstacle, or outside the grid).
pub(crate) const WALL: u8 = 2;

/// A grid as the distance transforms see it: which cells the wave may enter, which are blocked (robots:
/// not entered, but no corner to round), and the corner rule ([`Corners`]) it moves by.
///
/// Callers speak cells (the grid's indices) and name them to the kernels as [`Node`]s ([`Mask::node`],
/// [`Mask::cell`]). Inside, the mask is a grid of bytes padded by one cell of wall on every side, so that
/// no neighbour lookup needs a bounds check: `(x, y)` is the padded index `(y + 1) * stride + x + 1` with
/// `stride = width + 2`, which is what a [`Node`] holds.
///
/// ```
/// use swarmex_dt::Mask;
/// use swarmex_grid::{ascii, Corners};
/// let grid = ascii::parse("..\n.#\n").unwrap();
/// let mut mask = Mask::new();
/// mask.build(&grid, Corners::Round);
/// let robot = mask.block(0);
/// assert_eq!(mask.cell(robot), 0);
/// assert!(!mask.is_open(robot) && mask.is_open(mask.node(1)) && !mask.is_open(mask.node(3)));
/// ```
#[derive(Clone, Debug, Default)]
pub struct Mask {
    width: usize,
    height: usize,
    corner_rule: Corners,
    cells: Vec<u8>,
    /// By padded cell: which diagonal moves from it pass no wall corner ([`Mask::diagonals`]),
    /// computed when first asked for after a build (`diagonals_valid`).
    diagonals: RefCell<Vec<u8>>,
    diagonals_valid: Cell<bool>,
}

/// The bits of [`Mask::diagonals`]: the diagonal move to the north-west, north-east, south-west and
/// south-east neighbour passes no wall corner.
pub(crate) const NW: u8 = 1;
/// See [`NW`].
pub(crate) const NE: u8 = 2;
/// See [`NW`].
pub(crate) const SW: u8 = 4;
/// See [`NW`].
pub(crate) const SE: u8 = 8;

impl Mask {
    /// Returns an empty mask; [`Mask::build`] gives it a grid.
    pub fn new() -> Self {
        Self::default()
    }

    /// Rebuilds the mask from `grid`: passable cells open, the rest walls, the wave moving by the corner
    /// rule `corners`. Reuses the allocation.
    pub fn build<T: Passable>(&mut self, grid: &Grid<T>, corners: Corners) {
        let (w, h) = (grid.width(), grid.height());
        self.width = w;
        self.height = h;
        self.corner_rule = corners;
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
        self.diagonals_valid.set(false);
    }

    /// Returns the corner rule the mask was built with.
    pub fn corners(&self) -> Corners {
        self.corner_rule
    }

    /// Returns the node of cell `cell` (the grid's index `y * width + x`).
    ///
    /// # Panics
    /// When the cell lies outside the grid.
    #[inline]
    pub fn node(&self, cell: usize) -> Node {
        assert!(
            cell < self.width * self.height,
            "cell {cell} outside the {}x{} mask",
            self.width,
            self.height
        );
        Node(self.padded(cell) as u32)
    }

    /// Returns the cell (the grid's index) of `node`.
    #[inline]
    pub fn cell(&self, node: Node) -> usize {
        self.unpadded(node.index())
    }

    /// Returns every cell with its node, in cell order.
    pub fn nodes(&self) -> impl Iterator<Item = (usize, Node)> + '_ {
        let (w, stride) = (self.width, self.stride());
        (0..self.height).flat_map(move |y| {
            (0..w).map(move |x| (y * w + x, Node(((y + 1) * stride + x + 1) as u32)))
        })
    }

    /// Blocks cell `cell`, if it is open, to the wave (a robot stands there: no wave enters it, but a
    /// diagonal move may pass its corner), and returns its node.
    pub fn block(&mut self, cell: usize) -> Node {
        let node = self.node(cell);
        if self.cells[node.index()] == OPEN {
            self.set(node.index(), BLOCKED);
        }
        node
    }

    /// Returns true when the wave may enter `node`: the cell is passable and not blocked.
    #[inline]
    pub fn is_open(&self, node: Node) -> bool {
        self.cells[node.index()] == OPEN
    }

    /// The corner rule's verdict on the four diagonal moves from interior cell `p`.
    fn corners_at(&self, p: usize) -> u8 {
        let stride = self.stride();
        let open = |q: usize| self.cells[q] != WALL;
        corner_bits(open(p - stride), open(p - 1), open(p + 1), open(p + stride))
    }

    /// Returns, by padded cell, which diagonal moves from it pass no wall corner (bits [`NW`], [`NE`],
    /// [`SW`], [`SE`]; none on the border). The first call after [`Mask::build`] computes them, in
    /// one pass over the mask: a wave that covers the grid asks for them, a short one does not.
    pub(crate) fn diagonals(&self) -> Ref<'_, [u8]> {
        if !self.diagonals_valid.get() {
            let (w, h, stride) = (self.width, self.height, self.stride());
            let mut corners = self.diagonals.borrow_mut();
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
            self.diagonals_valid.set(true);
        }
        Ref::map(self.diagonals.borrow(), |c| c.as_slice())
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
    pub(crate) fn stride(&self) -> usize {
        self.width + 2
    }

    /// Returns the number of padded cells: the length of a [`Field`](crate::Field) over the mask.
    pub(crate) fn len(&self) -> usize {
        self.cells.len()
    }

    /// Returns the padded index of cell index `i` of the original grid.
    #[inline]
    pub(crate) fn padded(&self, i: usize) -> usize {
        let (x, y) = (i % self.width, i / self.width);
        (y + 1) * self.stride() + x + 1
    }

    /// Returns the original grid's index of padded index `p`, which must not be on the border.
    #[inline]
    pub(crate) fn unpadded(&self, p: usize) -> usize {
        let s = self.stride();
        (p / s - 1) * self.width + (p % s - 1)
    }

    /// Returns the byte of padded cell `p`.
    #[inline]
    pub(crate) fn get(&self, p: usize) -> u8 {
        self.cells[p]
    }

    /// Sets the byte of padded cell `p` (keeping [`Mask::diagonals`] up to date).
    #[inline]
    pub(crate) fn set(&mut self, p: usize, value: u8) {
        let was_wall = self.cells[p] == WALL;
        self.cells[p] = value;
        if was_wall != (value == WALL) && self.diagonals_valid.get() {
            // The cell is a side of its four orthogonal neighbours' diagonal moves.
            let stride = self.stride();
            for q in [p.wrapping_sub(stride), p.wrapping_sub(1), p + 1, p + stride] {
                let (x, y) = (q % stride, q / stride);
                if (1..=self.width).contains(&x) && (1..=self.height).contains(&y) {
                    let bits = self.corners_at(q);
                    self.diagonals.get_mut()[q] = bits;
                }
            }
        }
    }

    /// Returns all bytes, border included.
    pub(crate) fn bytes(&self) -> &[u8] {
        &self.cells
    }
}

/// The corner rule as two masks on a cell's corner bits ([`Mask::diagonals`], which follow
/// [`Corners::Round`]): the diagonal moves a kernel may take are `(bits | or) & and`. Cutting corners
/// sets all four; with no diagonal moves none is left.
#[inline]
pub(crate) fn diagonal_rule(corners: Corners) -> (u8, u8) {
    let all = NW | NE | SW | SE;
    match corners {
        Corners::Round => (0, all),
        Corners::Cut => (all, all),
        Corners::NoDiagonals => (0, 0),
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
        m.build(&g, Corners::Round);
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
        m.build(&g, Corners::Round);
        let at = |x: usize, y: usize| m.padded(y * 3 + x);
        // The middle wall blocks every diagonal that passes its corner, and the border the rest; a
        // move onto the wall itself is the wave's business, not the corner rule's.
        assert_eq!(m.diagonals()[at(0, 0)], SE);
        assert_eq!(m.diagonals()[at(1, 0)], 0);
        assert_eq!(m.diagonals()[at(0, 1)], 0);
        let mut open = Mask::new();
        open.build(&ascii::parse("...\n...\n...\n").unwrap(), Corners::Round);
        assert_eq!(open.diagonals()[at(1, 1)], NW | NE | SW | SE);
        assert_eq!(open.diagonals()[at(0, 0)], SE);
        // Setting and clearing a wall updates its neighbours; a blocked cell is no wall.
        open.set(at(1, 0), WALL);
        assert_eq!(open.diagonals()[at(1, 1)], SW | SE);
        // Before the first request the bits are computed from the bytes as they are then.
        let mut late = Mask::new();
        late.build(&ascii::parse("...\n...\n...\n").unwrap(), Corners::Round);
        late.set(at(1, 0), WALL);
        assert_eq!(*late.diagonals(), *open.diagonals());
        assert_eq!(open.diagonals()[at(0, 0)], 0);
        open.set(at(1, 0), BLOCKED);
        assert_eq!(open.diagonals()[at(1, 1)], NW | NE | SW | SE);
        assert_eq!(open.diagonals()[at(0, 0)], SE);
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
            m.build(&ascii::parse(&text).unwrap(), Corners::Round);
            for p in 0..m.len() {
                let (x, y) = (p % m.stride(), p / m.stride());
                let interior = (1..=w).contains(&x) && (1..=h).contains(&y);
                let want = if interior { m.corners_at(p) } else { 0 };
                assert_eq!(m.diagonals()[p], want, "{w}x{h}, cell {p}");
            }
        }
    }
}
