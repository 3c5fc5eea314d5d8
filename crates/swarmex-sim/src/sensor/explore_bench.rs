//! Explore-Bench's scan (`sensor_shape = "explore-bench"`): what its grid simulator's
//! `optimized_build_map` (efc-robot/Explore-Bench, `GridEnv.py`) makes known from a robot's cell.
//!
//! In its terms, rows `x` and columns `y` (swarmex's `(x, y)` is its `(y, x)`):
//! 1. **The centre.** The robot's cell goes to metres and back at 0.1 m a cell, and the truncation moves
//!    some centres one cell: on a 250-cell side, rows and columns 4, 9, 14, 19, 24, 29 and 62 scan from
//!    the cell before.
//! 2. **The window**: rows `x - r .. x + r - 1` and columns `y - r .. y + r - 1` (`r` the range in
//!    cells), cut to the map; every cell of it is known unless a ray hides it.
//! 3. **The rays.** From every cell of the window's border, one ray is drawn towards the centre: a
//!    line from a corner of the border cell chosen by its quadrant to the centre, sampled at
//!    `max(|di|, |dj|)` evenly spaced points (floored), walked from the centre outwards and ending at the
//!    border cell. At the first obstacle `p` of the walk with the next cell `q`, the ray stops and hides
//!    every cell after `p`, unless `q` is an obstacle in the same column (rays from the top and bottom
//!    rows) or row (rays from the left and right columns) and `p` is not in the centre's column (row)
//!    or the one before. So a ray that meets a wall at a grazing angle runs along it and sees it far
//!    out, where the line-of-sight rule sees only the first cell of each line; but a ray that meets a
//!    wall's first cell and goes on in another column (row) stops there, and can hide wall cells the
//!    line of sight would reach.
//! 4. **The 3 x 3** around the centre is always known.
//!
//! The map's own unknown cells (205 in a PGM) are what they are there: not obstacles to a ray, and never
//! known. Where Explore-Bench's code would fail (a border cell next to the centre, with no quadrant; a
//! 3 x 3 cell off the map), swarmex casts no ray and leaves the cell out.

use swarmex_grid::{Grid, Terrain};

/// Explore-Bench's metres a cell, with which its scan finds the centre.
const RESOLUTION: f64 = 0.1;

/// Explore-Bench's scan of a given range, with or without its rays.
#[derive(Clone, Debug)]
pub(super) struct ExploreBenchScan {
    /// The range in cells: the window reaches this far before the centre, and one less after it.
    reach: isize,
    /// Whether the rays hide cells (off: the whole window is known).
    rays: bool,
}

/// Which of the window's sides a ray starts from: the rule that lets a ray go on through a wall looks
/// along columns for rays from the top and bottom rows, along rows for the others.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    TopOrBottom,
    LeftOrRight,
}

/// A cell of the scan window: its row and column there (Explore-Bench's `[i, j]`).
type WindowCell = (isize, isize);

/// One scan's window on the map: where it lies, where its centre is, and what a ray meets in it.
struct Window<'a> {
    truth: &'a Grid<Terrain>,
    unmapped: Option<&'a Grid<bool>>,
    /// The map row and column of the window's first cell.
    row0: isize,
    col0: isize,
    rows: isize,
    cols: isize,
    /// The centre, in window coordinates.
    centre: WindowCell,
}

impl Window<'_> {
    /// Returns the map's index of a window cell, if it is in the window.
    fn cell(&self, (i, j): WindowCell) -> Option<usize> {
        ((0..self.rows).contains(&i) && (0..self.cols).contains(&j)).then(|| {
            self.truth
                .index((self.col0 + j) as usize, (self.row0 + i) as usize)
        })
    }

    /// Returns true for a cell that stops a ray: an obstacle of the map (its unknown cells do not).
    fn obstacle(&self, at: WindowCell) -> bool {
        self.cell(at).is_some_and(|c| {
            self.truth[c] == Terrain::Obstacle && !self.unmapped.is_some_and(|u| u[c])
        })
    }

    /// Returns the cells of the ray from border cell `(i, j)`, from the centre outwards, ending at the
    /// border cell; empty where Explore-Bench has no quadrant for it.
    fn ray(&self, (i, j): WindowCell) -> Vec<WindowCell> {
        let (ox, oy) = self.centre;
        let (di, dj) = (i - ox, j - oy);
        // `optimized_simulate_laser`'s cases in its order: which corner of the border cell the line
        // starts from. Its tests `i + 0.5 - ox < -1` and `> 1` are `di <= -2` and `di >= 1`.
        let start = match (di, dj) {
            (..=-2, ..=-2) => (i + 1, j + 1),
            (1.., ..=-2) => (i, j + 1),
            (..=-2, 1..) => (i + 1, j),
            (1.., 1..) => (i, j),
            (-1, ..=-2) => (i, j + 1),
            (-1, 2..) => (i, j),
            (0, ..=-2) => (i + 1, j + 1),
            (0, 2..) => (i + 1, j),
            (..=-2, -1) => (i + 1, j),
            (2.., -1) => (i, j),
            (..=-2, 0) => (i + 1, j + 1),
            (2.., 0) => (i, j + 1),
            _ => return Vec::new(),
        };
        // `return_laser_path`: numpy's `linspace(start, centre, n + 2)` without its ends, floored.
        let n = (start.0 - ox).abs().max((start.1 - oy).abs());
        let point = |from: isize, to: isize, k: isize| {
            let step = (to - from) as f64 / (n + 1) as f64;
            (k as f64 * step + from as f64).floor() as isize
        };
        let mut path: Vec<WindowCell> = (1..=n)
            .rev()
            .map(|k| (point(start.0, ox, k), point(start.1, oy, k)))
            .collect();
        path.push((i, j));
        path
    }

    /// Walks the ray from border cell `at` and marks in `hidden` the cells it hides.
    fn cast(&self, at: WindowCell, side: Side, hidden: &mut [bool]) {
        let path = self.ray(at);
        let along = |c: WindowCell| match side {
            Side::TopOrBottom => c.1,
            Side::LeftOrRight => c.0,
        };
        let centre = along(self.centre);
        for (k, pair) in path.windows(2).enumerate() {
            let (p, q) = (pair[0], pair[1]);
            let goes_on = self.obstacle(q) && along(p) == along(q);
            let on_axis = along(p) == centre - 1 || along(p) == centre;
            if self.obstacle(p) && (!goes_on || on_axis) {
                for &(hi, hj) in &path[k + 1..] {
                    if (0..self.rows).contains(&hi) && (0..self.cols).contains(&hj) {
                        hidden[(hi * self.cols + hj) as usize] = true;
                    }
                }
                return;
            }
        }
    }
}

/// Returns the row (or column) Explore-Bench scans from for a robot on row `g` of a side of `n` cells:
/// `int(n / 2 + ((g - n / 2) * 0.1) / 0.1)`, as its conversion to metres and back computes it.
fn centre_of(g: usize, n: usize) -> isize {
    let half = n as f64 / 2.0;
    (half + ((g as f64 - half) * RESOLUTION) / RESOLUTION) as isize
}

impl ExploreBenchScan {
    /// Returns the scan of `range` cells (Explore-Bench's `int(sensor_range / resolution)`), with its
    /// rays when `rays` is true.
    pub(super) fn new(range: f64, rays: bool) -> Self {
        ExploreBenchScan {
            reach: range.floor().clamp(0.0, isize::MAX as f64 / 4.0) as isize,
            rays,
        }
    }

    /// Returns the number of cells an unobstructed scan away from the map's edges knows.
    pub(super) fn footprint(&self) -> usize {
        let side = (2 * self.reach) as usize;
        (side * side).max(9)
    }

    /// Calls `visit` once for every cell a robot on cell `at` knows after its scan of `truth`, whose
    /// `unmapped` cells (if given) are the map's own unknown cells.
    pub(super) fn scan(
        &self,
        truth: &Grid<Terrain>,
        unmapped: Option<&Grid<bool>>,
        at: usize,
        mut visit: impl FnMut(usize),
    ) {
        let (col, row) = truth.xy(at);
        let (height, width) = (truth.height() as isize, truth.width() as isize);
        let (x, y) = (
            centre_of(row, truth.height()),
            centre_of(col, truth.width()),
        );
        let (row0, col0) = ((x - self.reach).max(0), (y - self.reach).max(0));
        let (row1, col1) = ((x + self.reach).min(height), (y + self.reach).min(width));
        let window = Window {
            truth,
            unmapped,
            row0,
            col0,
            rows: (row1 - row0).max(0),
            cols: (col1 - col0).max(0),
            centre: (x - row0, y - col0),
        };
        let (rows, cols) = (window.rows, window.cols);
        let mut hidden = vec![false; (rows * cols) as usize];
        if self.rays && rows > 0 && cols > 0 {
            for j in 0..cols {
                window.cast((0, j), Side::TopOrBottom, &mut hidden);
            }
            for j in 0..cols {
                window.cast((rows - 1, j), Side::TopOrBottom, &mut hidden);
            }
            for i in 0..rows {
                window.cast((i, 0), Side::LeftOrRight, &mut hidden);
            }
            for i in 0..rows {
                window.cast((i, cols - 1), Side::LeftOrRight, &mut hidden);
            }
        }
        let mapped = |c: usize| !unmapped.is_some_and(|u| u[c]);
        for i in 0..rows {
            for j in 0..cols {
                let c = window.cell((i, j)).expect("a window cell");
                if !hidden[(i * cols + j) as usize] && mapped(c) {
                    visit(c);
                }
            }
        }
        for (r, c) in (x - 1..=x + 1).flat_map(|r| (y - 1..=y + 1).map(move |c| (r, c))) {
            let Some(cell) = truth.checked_index(c, r) else {
                continue;
            };
            let (i, j) = (r - row0, c - col0);
            let visited = (0..rows).contains(&i)
                && (0..cols).contains(&j)
                && !hidden[(i * cols + j) as usize];
            if !visited && mapped(cell) {
                visit(cell);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Returns the cells (as `(x, y)`) the scan of `range` knows from `(x, y)` on `truth`.
    fn known_from(
        truth: &Grid<Terrain>,
        unmapped: Option<&Grid<bool>>,
        range: f64,
        at: (usize, usize),
    ) -> Vec<(usize, usize)> {
        let mut cells = Vec::new();
        ExploreBenchScan::new(range, true).scan(truth, unmapped, truth.index(at.0, at.1), |c| {
            cells.push(truth.xy(c))
        });
        cells.sort();
        cells
    }

    #[test]
    fn an_open_window_is_rows_and_columns_from_r_before_to_r_minus_one_after() {
        let truth = Grid::new(40, 30, Terrain::Free);
        let cells = known_from(&truth, None, 5.0, (20, 15));
        let window: Vec<(usize, usize)> = (15..20)
            .flat_map(|x| (10..15).map(move |y| (x, y)))
            .chain((15..25).flat_map(|x| (10..20).map(move |y| (x, y))))
            .filter(|&(x, y)| (15..25).contains(&x) && (10..20).contains(&y))
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        assert_eq!(cells, window);
        assert_eq!(cells.len(), 100);
        assert_eq!(ExploreBenchScan::new(5.0, true).footprint(), 100);
    }

    #[test]
    fn the_centre_moves_where_explore_bench_converts_a_cell_to_metres_and_back() {
        let moved: Vec<usize> = (0..250)
            .filter(|&g| centre_of(g, 250) != g as isize)
            .collect();
        assert_eq!(moved, [4, 9, 14, 19, 24, 29, 62]);
        assert!(moved.iter().all(|&g| centre_of(g, 250) == g as isize - 1));
        // So a robot on row 29 scans rows 28 - 3 .. 28 + 2.
        let truth = Grid::new(250, 250, Terrain::Free);
        let rows: std::collections::BTreeSet<usize> = known_from(&truth, None, 3.0, (100, 29))
            .into_iter()
            .map(|(_, y)| y)
            .collect();
        assert_eq!(
            rows.into_iter().collect::<Vec<_>>(),
            (25..=30).collect::<Vec<_>>()
        );
    }

    #[test]
    fn a_wall_met_at_a_grazing_angle_is_seen_further_and_hides_what_is_behind_it() {
        // A wall two cells thick along rows 1 and 2; the robot on row 5. A ray that meets the wall
        // and goes on along it in its own row (the rays from the left and right columns) sees its
        // near row further than the line-of-sight rule does; nothing behind it is seen.
        let mut truth = Grid::new(31, 12, Terrain::Free);
        for x in 0..31 {
            for y in [1, 2] {
                let c = truth.index(x, y);
                truth[c] = Terrain::Obstacle;
            }
        }
        let cells = known_from(&truth, None, 10.0, (15, 5));
        let wall: Vec<usize> = (5..25).filter(|&x| cells.contains(&(x, 2))).collect();
        assert!(
            (0..31).all(|x| !cells.contains(&(x, 0))),
            "a cell behind the wall seen"
        );
        let disc = super::super::Sensor::shaped(10.0, true, crate::config::SensorShape::Square);
        let from = truth.index(15, 5);
        let by_sight: Vec<usize> = (5..25)
            .filter(|&x| {
                disc.sees(
                    &truth,
                    from,
                    crate::sensor::Heading::East,
                    truth.index(x, 2),
                )
            })
            .collect();
        // Far along the wall, where the line of sight meets it edge-on, the scan sees it (its rays
        // from the sides run along row 2); nearer, a ray from the top border stops at the wall's
        // first cell in another column and hides cells that the line of sight reaches.
        assert_eq!(wall, [5, 6, 7, 11, 12, 13, 14, 15, 16, 17, 18, 22, 23, 24]);
        assert_eq!(by_sight, (9..=21).collect::<Vec<_>>());
        // The 3 x 3 is always known, whatever hides it: a robot boxed in by obstacles.
        let mut boxed = Grid::new(9, 9, Terrain::Obstacle);
        let centre = boxed.index(4, 4);
        boxed[centre] = Terrain::Free;
        let cells = known_from(&boxed, None, 4.0, (4, 4));
        for (x, y) in (3..=5).flat_map(|x| (3..=5).map(move |y| (x, y))) {
            assert!(cells.contains(&(x, y)));
        }
        assert!(!cells.contains(&(1, 1)), "a cell behind the box seen");
    }

    #[test]
    fn the_maps_own_unknown_cells_are_never_known_and_stop_no_ray() {
        // An obstacle wall at x = 8 with unmapped cells behind it, then a free column: without
        // the unmapped mark, the wall would continue the rays into them and know them.
        let mut truth = Grid::new(20, 20, Terrain::Free);
        let mut unmapped = truth.same_size(false);
        for y in 0..20 {
            let c = truth.index(12, y);
            truth[c] = Terrain::Obstacle;
            unmapped[c] = true;
        }
        let cells = known_from(&truth, Some(&unmapped), 8.0, (10, 10));
        assert!(
            cells.iter().all(|&(x, _)| x != 12),
            "an unmapped cell known"
        );
        // They are not obstacles to a ray: the cells beyond them are known.
        assert!(cells.contains(&(13, 10)) && cells.contains(&(17, 10)));
        // Taken as obstacles, they hide what is behind them.
        let cells = known_from(&truth, None, 8.0, (10, 10));
        assert!(cells.contains(&(12, 10)) && !cells.contains(&(15, 10)));
    }
}
