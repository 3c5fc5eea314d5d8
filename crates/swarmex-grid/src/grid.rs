use std::fmt;
use std::ops::{Index, IndexMut};

/// The eight neighbour offsets `(dx, dy)`: the four orthogonal ones first, then the diagonals.
pub const NEIGHBOURS: [(isize, isize); 8] = [
    (0, -1),
    (-1, 0),
    (1, 0),
    (0, 1),
    (-1, -1),
    (1, -1),
    (-1, 1),
    (1, 1),
];

/// A dense rectangular array of cells, stored row by row.
///
/// Cells are addressed either by `(x, y)` or by their index `y * width + x`; `grid[i]` indexes by the latter.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Grid<T> {
    width: usize,
    height: usize,
    cells: Vec<T>,
}

impl<T: Clone> Grid<T> {
    /// Returns a `width x height` grid with every cell set to `fill`.
    pub fn new(width: usize, height: usize, fill: T) -> Self {
        Grid {
            width,
            height,
            cells: vec![fill; width * height],
        }
    }

    /// Returns a grid of the same size as `self`, every cell set to `fill`.
    pub fn same_size<U: Clone>(&self, fill: U) -> Grid<U> {
        Grid::new(self.width, self.height, fill)
    }

    /// Sets every cell to `value`, keeping the allocation.
    pub fn fill(&mut self, value: T) {
        self.cells.fill(value);
    }

    /// Makes `self` a `width x height` grid of `fill`, reusing the allocation where it is large enough.
    pub fn reset(&mut self, width: usize, height: usize, fill: T) {
        self.width = width;
        self.height = height;
        self.cells.clear();
        self.cells.resize(width * height, fill);
    }
}

impl<T> Grid<T> {
    /// Wraps row-major `cells` as a `width x height` grid, or returns `None` when the length does not match.
    pub fn from_vec(width: usize, height: usize, cells: Vec<T>) -> Option<Self> {
        (width.checked_mul(height) == Some(cells.len())).then_some(Grid {
            width,
            height,
            cells,
        })
    }

    /// Returns the number of columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Returns the number of rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Returns the number of cells, `width * height`.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Returns true when the grid has no cells.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Returns the index of `(x, y)`. The coordinates must be inside the grid.
    #[inline]
    pub fn index(&self, x: usize, y: usize) -> usize {
        debug_assert!(x < self.width && y < self.height);
        y * self.width + x
    }

    /// Returns the `(x, y)` coordinates of cell index `i`.
    #[inline]
    pub fn xy(&self, i: usize) -> (usize, usize) {
        (i % self.width, i / self.width)
    }

    /// Returns the index of `(x, y)`, or `None` when the point lies outside the grid.
    #[inline]
    pub fn checked_index(&self, x: isize, y: isize) -> Option<usize> {
        (x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height)
            .then(|| y as usize * self.width + x as usize)
    }

    /// Returns the index of the cell `(dx, dy)` away from cell `i`, or `None` when it lies outside the grid.
    #[inline]
    pub fn offset(&self, i: usize, dx: isize, dy: isize) -> Option<usize> {
        let (x, y) = self.xy(i);
        self.checked_index(x as isize + dx, y as isize + dy)
    }

    /// Returns the cell at `(x, y)`, or `None` outside the grid.
    pub fn get(&self, x: usize, y: usize) -> Option<&T> {
        (x < self.width && y < self.height).then(|| &self.cells[y * self.width + x])
    }

    /// Returns all cells, row by row.
    pub fn cells(&self) -> &[T] {
        &self.cells
    }

    /// Returns all cells, row by row, for writing.
    pub fn cells_mut(&mut self) -> &mut [T] {
        &mut self.cells
    }

    /// Applies `f` to every cell and returns the resulting grid.
    pub fn map<U>(&self, f: impl FnMut(&T) -> U) -> Grid<U> {
        Grid {
            width: self.width,
            height: self.height,
            cells: self.cells.iter().map(f).collect(),
        }
    }
}

impl<T> Index<usize> for Grid<T> {
    type Output = T;
    #[inline]
    fn index(&self, i: usize) -> &T {
        &self.cells[i]
    }
}

impl<T> IndexMut<usize> for Grid<T> {
    #[inline]
    fn index_mut(&mut self, i: usize) -> &mut T {
        &mut self.cells[i]
    }
}

/// A cell type that can say whether a robot (or a distance wave) may enter it.
pub trait Passable {
    /// Returns true when the cell may be entered.
    fn is_passable(&self) -> bool;
}

/// A cell type with a one-character picture, used by `Grid`'s `Debug` output and the ASCII format.
pub trait CellChar {
    /// Returns the character that stands for this cell.
    fn to_char(&self) -> char;
}

/// A ground-truth cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Terrain {
    /// Open floor.
    Free,
    /// A wall or any other impassable cell.
    Obstacle,
}

impl Passable for Terrain {
    #[inline]
    fn is_passable(&self) -> bool {
        *self == Terrain::Free
    }
}

impl CellChar for Terrain {
    fn to_char(&self) -> char {
        match self {
            Terrain::Free => '.',
            Terrain::Obstacle => '#',
        }
    }
}

/// A cell of the robots' shared map: what the swarm knows about the ground truth.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Knowledge {
    /// Not sensed yet. Passable for planning: the robots assume unknown space is open.
    Unknown,
    /// Sensed and free.
    Free,
    /// Sensed and an obstacle.
    Obstacle,
}

impl Knowledge {
    /// Returns the knowledge of a sensed cell of the given terrain.
    pub fn sensed(terrain: Terrain) -> Self {
        match terrain {
            Terrain::Free => Knowledge::Free,
            Terrain::Obstacle => Knowledge::Obstacle,
        }
    }

    /// Returns true when the cell has not been sensed.
    #[inline]
    pub fn is_unknown(&self) -> bool {
        *self == Knowledge::Unknown
    }
}

impl Passable for Knowledge {
    #[inline]
    fn is_passable(&self) -> bool {
        *self != Knowledge::Obstacle
    }
}

impl CellChar for Knowledge {
    fn to_char(&self) -> char {
        match self {
            Knowledge::Unknown => '?',
            Knowledge::Free => '.',
            Knowledge::Obstacle => '#',
        }
    }
}

impl CellChar for bool {
    fn to_char(&self) -> char {
        if *self {
            'x'
        } else {
            '.'
        }
    }
}

/// Prints the grid as one character per cell, one line per row, so that test failures are readable.
impl<T: CellChar> fmt::Debug for Grid<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Grid {}x{}", self.width, self.height)?;
        for row in self.cells.chunks(self.width.max(1)) {
            let line: String = row.iter().map(CellChar::to_char).collect();
            writeln!(f, "{line}")?;
        }
        Ok(())
    }
}

/// The corner rule: whether a diagonal move may pass the corner of an impassable cell, or whether there
/// are diagonal moves at all.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Corners {
    /// A diagonal move needs both orthogonal cells it passes to be passable: paths go round corners
    /// (the MovingAI convention, and the default).
    #[default]
    Round,
    /// A diagonal move needs only its target to be passable: it may cut a corner.
    Cut,
    /// No diagonal moves: cells are 4-connected (Explore-Bench's grid).
    NoDiagonals,
}

impl Corners {
    /// Returns the rule with corner cutting allowed (`true`) or not.
    pub fn cutting(allowed: bool) -> Self {
        if allowed {
            Corners::Cut
        } else {
            Corners::Round
        }
    }

    /// Returns true when diagonal moves may cut corners.
    pub fn may_cut(self) -> bool {
        self == Corners::Cut
    }

    /// Returns true when there are diagonal moves (8-connected cells), false for
    /// [`Corners::NoDiagonals`].
    pub fn has_diagonals(self) -> bool {
        self != Corners::NoDiagonals
    }
}

/// Returns the cell reached from `from` by the move `(dx, dy)` (one of [`NEIGHBOURS`]), or `None` when the
/// move is not allowed.
///
/// A move is allowed when the target lies inside the grid and is passable; under [`Corners::Round`], a
/// diagonal move also needs both orthogonal cells it passes to be passable; under
/// [`Corners::NoDiagonals`] there is none. Outside the grid counts as impassable.
#[inline]
pub fn step<T: Passable>(
    grid: &Grid<T>,
    from: usize,
    dx: isize,
    dy: isize,
    corners: Corners,
) -> Option<usize> {
    let to = grid.offset(from, dx, dy)?;
    if !grid[to].is_passable() {
        return None;
    }
    if dx != 0 && dy != 0 && !corners.has_diagonals() {
        return None;
    }
    if dx != 0 && dy != 0 && corners == Corners::Round {
        let side_a = grid.offset(from, dx, 0)?;
        let side_b = grid.offset(from, 0, dy)?;
        if !grid[side_a].is_passable() || !grid[side_b].is_passable() {
            return None;
        }
    }
    Some(to)
}

/// Returns, for each of the eight [`NEIGHBOURS`] of cell `from` in order, the cell a legal move there
/// reaches (as [`step`] would), or `None`: [`step`] for all eight at the cost of one division.
#[inline]
pub fn moves<T: Passable>(grid: &Grid<T>, from: usize, corners: Corners) -> [Option<usize>; 8] {
    let (cut, diagonals) = (corners.may_cut(), corners.has_diagonals());
    let w = grid.width();
    let (x, y) = (from % w, from / w);
    let (west, east, north, south) = (x > 0, x + 1 < w, y > 0, y + 1 < grid.height());
    let open = |inside: bool, i: usize| inside && grid.cells[i].is_passable();
    let n = open(north, from.wrapping_sub(w));
    let wst = open(west, from.wrapping_sub(1));
    let e = open(east, from + 1);
    let s = open(south, from + w);
    let diagonal = |inside: bool, i: usize, a: bool, b: bool| {
        (diagonals && open(inside, i) && (cut || (a && b))).then_some(i)
    };
    [
        n.then_some(from.wrapping_sub(w)),
        wst.then_some(from.wrapping_sub(1)),
        e.then_some(from + 1),
        s.then_some(from + w),
        diagonal(north && west, from.wrapping_sub(w + 1), n, wst),
        diagonal(north && east, from.wrapping_sub(w).wrapping_add(1), n, e),
        diagonal(south && west, (from + w).wrapping_sub(1), s, wst),
        diagonal(south && east, from + w + 1, s, e),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ascii;

    #[test]
    fn moves_are_the_eight_steps() {
        let g = ascii::parse("..#.\n.#..\n....\n").unwrap();
        for corners in [Corners::Round, Corners::Cut, Corners::NoDiagonals] {
            for from in 0..g.len() {
                let expected: Vec<Option<usize>> = NEIGHBOURS
                    .iter()
                    .map(|&(dx, dy)| step(&g, from, dx, dy, corners))
                    .collect();
                assert_eq!(moves(&g, from, corners).to_vec(), expected, "{from}");
            }
        }
    }

    #[test]
    fn index_and_xy_round_trip() {
        let g = Grid::new(7, 3, 0u8);
        for i in 0..g.len() {
            let (x, y) = g.xy(i);
            assert_eq!(g.index(x, y), i);
        }
        assert_eq!(g.checked_index(-1, 0), None);
        assert_eq!(g.checked_index(7, 0), None);
        assert_eq!(g.checked_index(6, 2), Some(20));
    }

    #[test]
    fn diagonal_needs_both_sides_when_rounding_corners() {
        let g = ascii::parse("...\n.#.\n...\n").unwrap();
        let centre_top = g.index(1, 0);
        // (1,0) -> (0,1) passes (0,0) and (1,1); (1,1) is a wall.
        assert_eq!(step(&g, centre_top, -1, 1, Corners::Round), None);
        assert_eq!(
            step(&g, centre_top, -1, 1, Corners::Cut),
            Some(g.index(0, 1))
        );
        // (0,0) -> (1,0) is orthogonal and fine.
        assert_eq!(step(&g, 0, 1, 0, Corners::Round), Some(1));
        // Into the wall, or off the grid, never.
        assert_eq!(step(&g, centre_top, 0, 1, Corners::Cut), None);
        assert_eq!(step(&g, 0, -1, 0, Corners::Cut), None);
        // 4-connected: orthogonal moves only.
        assert_eq!(step(&g, 0, 1, 1, Corners::NoDiagonals), None);
        assert_eq!(step(&g, 0, 1, 0, Corners::NoDiagonals), Some(1));
    }

    #[test]
    fn debug_prints_characters() {
        let g = ascii::parse("#.#\n...\n").unwrap();
        assert_eq!(format!("{g:?}"), "Grid 3x2\n#.#\n...\n");
        let k = g.map(|_| Knowledge::Unknown);
        assert_eq!(format!("{k:?}"), "Grid 3x2\n???\n???\n");
    }
}
