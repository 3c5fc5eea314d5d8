//! The range sensor (SPEC 3): every cell within Euclidean range (or within Chebyshev range: a square
//! window) whose line of sight is clear; or Explore-Bench's own scan ([`explore_bench`]).

use crate::config::{SensorShape, WallRule};
use swarmex_grid::{Grid, Knowledge, Terrain};

mod explore_bench;

use explore_bench::ExploreBenchScan;

/// One cell the sensor can see, relative to the robot, with the cells its line of sight crosses.
#[derive(Clone, Debug)]
struct Ray {
    dx: isize,
    dy: isize,
    /// The cells strictly between the robot's cell and the target on a Bresenham line.
    between: Vec<(isize, isize)>,
}

/// A range sensor: the disc or square of SPEC 3 with its precomputed rays, or Explore-Bench's scan,
/// chosen once by the configuration's `sensor_shape`.
#[derive(Clone, Debug)]
pub struct Sensor {
    scan: Scan,
    /// The map's own unknown cells, when the simulation was given them: Explore-Bench's scan neither
    /// stops at them nor knows them (the disc and square take them as the obstacles the truth has).
    unmapped: Option<Grid<bool>>,
}

/// How a sensor finds the cells it senses.
#[derive(Clone, Debug)]
enum Scan {
    Rays(RaySensor),
    ExploreBench(ExploreBenchScan),
}

/// SPEC 3's sensor: every cell within range whose Bresenham line of sight is clear.
///
/// A cell is sensed when the distance between cell centres is at most the range (Euclidean for the disc,
/// Chebyshev for the square: `|dx|` and `|dy|` at most the range) and, with line of sight on,
/// no ground-truth obstacle lies strictly between the two centres on the Bresenham line from the robot to
/// the cell. The blocking obstacle itself is sensed. Cells outside the grid are never recorded.
#[derive(Clone, Debug)]
struct RaySensor {
    rays: Vec<Ray>,
    range: f64,
    shape: SensorShape,
    line_of_sight: bool,
    walls: WallRule,
    /// Whether the rays hold their lines; a sensor whose lines would pass [`LINE_BUDGET`] cells draws
    /// each line as it senses (the same cells: its memory stays bounded whatever the range).
    lines_kept: bool,
}

/// The most cells the precomputed lines of sight may hold in all (64 MiB).
const LINE_BUDGET: usize = 1 << 22;

impl Sensor {
    /// Returns a disc sensor of the given range in cells.
    pub fn new(range: f64, line_of_sight: bool) -> Self {
        Self::shaped(range, line_of_sight, SensorShape::Disc)
    }

    /// Returns a sensor of the given range in cells and window shape.
    pub fn shaped(range: f64, line_of_sight: bool, shape: SensorShape) -> Self {
        Self::on_grid(range, line_of_sight, shape, usize::MAX, usize::MAX)
    }

    /// Returns a sensor of the given range and shape for a grid of `width` x `height` cells: a cell
    /// further than the grid is wide or high is never in it, so a range beyond the grid's size covers
    /// the whole grid with no table larger than the grid.
    pub fn on_grid(
        range: f64,
        line_of_sight: bool,
        shape: SensorShape,
        width: usize,
        height: usize,
    ) -> Self {
        let scan = match shape {
            SensorShape::ExploreBench => {
                Scan::ExploreBench(ExploreBenchScan::new(range, line_of_sight))
            }
            SensorShape::Disc | SensorShape::Square => Scan::Rays(RaySensor::on_grid(
                range,
                line_of_sight,
                shape,
                width,
                height,
            )),
        };
        Sensor {
            scan,
            unmapped: None,
        }
    }

    /// Returns the sensor with the wall rule `walls` (`sensor_walls`; the disc and the square only:
    /// Explore-Bench's scan has its own).
    pub fn with_walls(mut self, walls: WallRule) -> Self {
        if let Scan::Rays(rays) = &mut self.scan {
            rays.walls = walls;
        }
        self
    }

    /// Returns the sensor for a map whose own unknown cells (true in `unmapped`, of the truth's size)
    /// the truth holds as obstacles.
    pub fn with_unmapped(mut self, unmapped: Grid<bool>) -> Self {
        self.unmapped = Some(unmapped);
        self
    }

    /// Returns the map's own unknown cells, where the sensor was given them.
    pub fn unmapped(&self) -> Option<&Grid<bool>> {
        self.unmapped.as_ref()
    }

    /// Returns true when a robot on cell `from` of `truth` senses cell `to`, as [`Sensor::sense`]
    /// senses it: for the disc and square, SPEC 3's rule for a cell (in range for the sensor's shape and,
    /// with line of sight, no obstacle strictly between on the line drawn from `from`).
    pub fn sees(&self, truth: &Grid<Terrain>, from: usize, to: usize) -> bool {
        match &self.scan {
            Scan::Rays(rays) => rays.sees(truth, from, to),
            Scan::ExploreBench(scan) => {
                let mut seen = false;
                scan.scan(truth, self.unmapped.as_ref(), from, |c| seen |= c == to);
                seen
            }
        }
    }

    /// Returns the number of cells an unobstructed sensor covers.
    pub fn footprint(&self) -> usize {
        match &self.scan {
            Scan::Rays(rays) => rays.rays.len(),
            Scan::ExploreBench(scan) => scan.footprint(),
        }
    }

    /// Senses from cell `at`: records what it sees of `truth` into `known`, and calls `seen(cell, new)` for
    /// every cell in view, `new` being true when the cell was unknown before.
    pub fn sense(
        &self,
        truth: &Grid<Terrain>,
        known: &mut Grid<Knowledge>,
        at: usize,
        mut seen: impl FnMut(usize, bool),
    ) {
        let record = |target: usize| {
            let new = known[target].is_unknown();
            if new {
                known[target] = Knowledge::sensed(truth[target]);
            }
            seen(target, new);
        };
        match &self.scan {
            Scan::Rays(rays) => rays.scan(truth, at, record),
            Scan::ExploreBench(scan) => scan.scan(truth, self.unmapped.as_ref(), at, record),
        }
    }
}

impl RaySensor {
    fn on_grid(
        range: f64,
        line_of_sight: bool,
        shape: SensorShape,
        width: usize,
        height: usize,
    ) -> Self {
        let reach = range.floor().min(isize::MAX as f64 / 4.0) as isize;
        let span = |cells: usize| (cells.saturating_sub(1)).min(isize::MAX as usize / 4) as isize;
        let (reach_x, reach_y) = (reach.min(span(width)), reach.min(span(height)));
        let mut offsets = Vec::new();
        for dy in -reach_y..=reach_y {
            for dx in -reach_x..=reach_x {
                if in_range(shape, range, dx, dy) {
                    offsets.push((dx, dy));
                }
            }
        }
        let line_cells: usize = offsets
            .iter()
            .map(|&(dx, dy)| dx.unsigned_abs().max(dy.unsigned_abs()))
            .fold(0usize, |a, b| a.saturating_add(b));
        let lines_kept = !line_of_sight || line_cells <= LINE_BUDGET;
        let rays = offsets
            .into_iter()
            .map(|(dx, dy)| Ray {
                dx,
                dy,
                between: match line_of_sight && lines_kept {
                    true => bresenham_between(dx, dy),
                    false => Vec::new(),
                },
            })
            .collect();
        RaySensor {
            rays,
            range,
            shape,
            line_of_sight,
            walls: WallRule::First,
            lines_kept,
        }
    }

    fn sees(&self, truth: &Grid<Terrain>, from: usize, to: usize) -> bool {
        let (x0, y0) = truth.xy(from);
        let (x1, y1) = truth.xy(to);
        let (dx, dy) = (x1 as isize - x0 as isize, y1 as isize - y0 as isize);
        in_range(self.shape, self.range, dx, dy)
            && (!self.line_of_sight
                || self.walls.allows(
                    bresenham_between(dx, dy).into_iter().map(|(bx, by)| {
                        truth[truth.index((x0 as isize + bx) as usize, (y0 as isize + by) as usize)]
                    }),
                    truth[to],
                ))
    }

    /// Calls `visit` for every cell a robot on cell `at` senses.
    fn scan(&self, truth: &Grid<Terrain>, at: usize, mut visit: impl FnMut(usize)) {
        let (x, y) = truth.xy(at);
        let (x, y) = (x as isize, y as isize);
        'rays: for ray in &self.rays {
            let Some(target) = truth.checked_index(x + ray.dx, y + ray.dy) else {
                continue;
            };
            if self.line_of_sight {
                let drawn;
                let between = match self.lines_kept {
                    true => &ray.between,
                    false => {
                        drawn = bresenham_between(ray.dx, ray.dy);
                        &drawn
                    }
                };
                // Cells between two cells of the grid lie inside the grid.
                let line = between
                    .iter()
                    .map(|&(bx, by)| truth[truth.index((x + bx) as usize, (y + by) as usize)]);
                if !self.walls.allows(line, truth[target]) {
                    continue 'rays;
                }
            }
            visit(target);
        }
    }
}

impl WallRule {
    /// Returns true when a line of sight whose cells strictly between are `line` (from the robot out)
    /// lets the sensor see a target cell of terrain `target`: no obstacle on it; or, for `surface`, an
    /// obstacle target behind obstacles only, from the line's first obstacle on.
    #[inline]
    fn allows(self, mut line: impl Iterator<Item = Terrain>, target: Terrain) -> bool {
        match self {
            WallRule::First => line.all(|t| t != Terrain::Obstacle),
            WallRule::Surface => {
                let mut line = line.skip_while(|&t| t != Terrain::Obstacle).peekable();
                line.peek().is_none()
                    || (target == Terrain::Obstacle && line.all(|t| t == Terrain::Obstacle))
            }
        }
    }
}

/// Returns true when no ground-truth obstacle lies strictly between the centres of cells `a` and `b` on
/// the sensor's Bresenham line, drawn from the smaller cell index to the larger so that the answer does
/// not depend on the order of the two.
pub fn clear_between(truth: &Grid<Terrain>, a: usize, b: usize) -> bool {
    let (from, to) = (a.min(b), a.max(b));
    let (x0, y0) = truth.xy(from);
    let (x1, y1) = truth.xy(to);
    clear_line(
        truth,
        from,
        x1 as isize - x0 as isize,
        y1 as isize - y0 as isize,
    )
}

/// Returns true when an offset `(dx, dy)` lies within `range` of the sensor's centre for `shape`
/// (Euclidean for the disc, Chebyshev for the square), with the tolerance that lets a range of 5 reach
/// `(3, 4)`.
fn in_range(shape: SensorShape, range: f64, dx: isize, dy: isize) -> bool {
    match shape {
        SensorShape::Disc => ((dx * dx + dy * dy) as f64) <= range * range + 1e-9,
        SensorShape::Square | SensorShape::ExploreBench => {
            let reach = range.floor();
            (dx.unsigned_abs() as f64) <= reach && (dy.unsigned_abs() as f64) <= reach
        }
    }
}

/// Returns true when no ground-truth obstacle lies strictly between cell `from` and the cell `(dx, dy)`
/// from it, on the Bresenham line drawn from `from`.
fn clear_line(truth: &Grid<Terrain>, from: usize, dx: isize, dy: isize) -> bool {
    let (x0, y0) = truth.xy(from);
    bresenham_between(dx, dy).into_iter().all(|(bx, by)| {
        let c = truth.index((x0 as isize + bx) as usize, (y0 as isize + by) as usize);
        truth[c] != Terrain::Obstacle
    })
}

/// Returns the cells strictly between `(0, 0)` and `(dx, dy)` on the Bresenham line between them.
fn bresenham_between(dx: isize, dy: isize) -> Vec<(isize, isize)> {
    let (ax, ay) = (dx.abs(), dy.abs());
    let (sx, sy) = (dx.signum(), dy.signum());
    let (mut x, mut y) = (0isize, 0isize);
    let mut err = ax - ay;
    let mut cells = Vec::new();
    while (x, y) != (dx, dy) {
        let e2 = 2 * err;
        if e2 > -ay {
            err -= ay;
            x += sx;
        }
        if e2 < ax {
            err += ax;
            y += sy;
        }
        if (x, y) != (dx, dy) {
            cells.push((x, y));
        }
    }
    cells
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarmex_grid::ascii;

    #[test]
    fn footprint_of_range_5_is_81_cells() {
        // Cells with dx^2 + dy^2 <= 25.
        assert_eq!(Sensor::new(5.0, true).footprint(), 81);
        assert_eq!(Sensor::new(1.0, true).footprint(), 5);
        assert_eq!(Sensor::new(1.5, true).footprint(), 9);
        assert_eq!(Sensor::new(0.0, true).footprint(), 1);
    }

    #[test]
    fn a_robot_sees_another_where_it_would_sense_its_cell() {
        let truth = ascii::parse(
            "..........\n...#......\n..........\n.....##...\n..........\n..........\n",
        )
        .unwrap();
        for shape in [SensorShape::Disc, SensorShape::Square] {
            for los in [true, false] {
                let sensor = Sensor::shaped(3.5, los, shape);
                for from in 0..truth.len() {
                    let mut known = Grid::new(truth.width(), truth.height(), Knowledge::Unknown);
                    let mut sensed = vec![false; truth.len()];
                    sensor.sense(&truth, &mut known, from, |c, _| sensed[c] = true);
                    for (to, &seen) in sensed.iter().enumerate() {
                        assert_eq!(
                            sensor.sees(&truth, from, to),
                            seen,
                            "{shape:?} {los} {from} {to}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn bresenham_lines() {
        assert_eq!(bresenham_between(3, 0), vec![(1, 0), (2, 0)]);
        assert_eq!(bresenham_between(-2, -2), vec![(-1, -1)]);
        assert_eq!(bresenham_between(1, 1), vec![]);
        assert_eq!(bresenham_between(4, 2), vec![(1, 0), (2, 1), (3, 1)]);
    }

    #[test]
    fn walls_hide_what_is_behind_them_but_are_seen() {
        let truth = ascii::parse(".......\n...#...\n.......\n").unwrap();
        let mut known = truth.same_size(Knowledge::Unknown);
        let at = truth.index(1, 1);
        let mut fresh = Vec::new();
        let mut in_view = 0;
        Sensor::new(5.0, true).sense(&truth, &mut known, at, |c, new| {
            in_view += 1;
            if new {
                fresh.push(c);
            }
        });
        assert_eq!(known[truth.index(3, 1)], Knowledge::Obstacle);
        assert_eq!(known[truth.index(4, 1)], Knowledge::Unknown);
        assert_eq!(known[truth.index(6, 1)], Knowledge::Unknown);
        assert_eq!(known[truth.index(3, 0)], Knowledge::Free);
        assert_eq!(known[truth.index(6, 0)], Knowledge::Unknown, "out of range");
        assert_eq!(
            fresh.len(),
            known.cells().iter().filter(|k| !k.is_unknown()).count()
        );
        // Without line of sight everything in range is seen.
        let mut all = truth.same_size(Knowledge::Unknown);
        Sensor::new(5.0, false).sense(&truth, &mut all, at, |_, _| {});
        assert_eq!(all[truth.index(4, 1)], Knowledge::Free);
        for c in 0..truth.len() {
            let (x, y) = truth.xy(c);
            let in_range = (x as i64 - 1).pow(2) + (y as i64 - 1).pow(2) <= 25;
            assert_eq!(!all[c].is_unknown(), in_range, "({x},{y})");
        }
    }

    /// The Bresenham line swarmex senses along (SPEC 3), written out again per target, step by step:
    /// the cells strictly between `(x0, y0)` and `(x1, y1)`.
    fn line_between(x0: i64, y0: i64, x1: i64, y1: i64) -> Vec<(i64, i64)> {
        let (ax, ay) = ((x1 - x0).abs(), (y1 - y0).abs());
        let (sx, sy) = ((x1 - x0).signum(), (y1 - y0).signum());
        let (mut x, mut y, mut err) = (x0, y0, ax - ay);
        let mut out = Vec::new();
        loop {
            let e2 = 2 * err;
            if e2 > -ay {
                err -= ay;
                x += sx;
            }
            if e2 < ax {
                err += ax;
                y += sy;
            }
            if (x, y) == (x1, y1) {
                return out;
            }
            out.push((x, y));
        }
    }

    #[test]
    fn the_square_sensor_sees_what_a_brute_force_ray_check_sees() {
        let mut seed = 11u64;
        let mut roll = move || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 33) as usize
        };
        for trial in 0..40 {
            let (w, h) = (5 + roll() % 20, 5 + roll() % 20);
            let cells = (0..w * h)
                .map(|_| {
                    if roll() % 4 == 0 {
                        Terrain::Obstacle
                    } else {
                        Terrain::Free
                    }
                })
                .collect();
            let truth = Grid::from_vec(w, h, cells).unwrap();
            let at = roll() % truth.len();
            let range = (roll() % 8) as f64 + 0.5 * (roll() % 2) as f64;
            let mut known = truth.same_size(Knowledge::Unknown);
            Sensor::shaped(range, true, SensorShape::Square).sense(
                &truth,
                &mut known,
                at,
                |_, _| {},
            );
            let (x0, y0) = truth.xy(at);
            let reach = range.floor() as i64;
            for c in 0..truth.len() {
                let (x, y) = truth.xy(c);
                let (dx, dy) = (x as i64 - x0 as i64, y as i64 - y0 as i64);
                let in_window = dx.abs() <= reach && dy.abs() <= reach;
                let clear = c == at
                    || line_between(x0 as i64, y0 as i64, x as i64, y as i64)
                        .iter()
                        .all(|&(bx, by)| {
                            truth[truth.index(bx as usize, by as usize)] == Terrain::Free
                        });
                assert_eq!(
                    !known[c].is_unknown(),
                    in_window && clear,
                    "trial {trial}: ({x}, {y}) from ({x0}, {y0}), range {range}"
                );
            }
        }
        // The square holds the disc and its corners: (2r + 1)^2 cells.
        assert_eq!(
            Sensor::shaped(5.0, true, SensorShape::Square).footprint(),
            121
        );
    }

    /// The wall-surface rule, checked against its definition written out cell by cell: a free cell
    /// needs a clear line; an obstacle needs every cell of its line from the first obstacle on to be an
    /// obstacle. It sees all the first rule sees, and more only of obstacles.
    #[test]
    fn the_surface_rule_sees_what_its_definition_says() {
        let mut seed = 29u64;
        let mut roll = move || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 33) as usize
        };
        let mut more = 0;
        for trial in 0..40 {
            let (w, h) = (5 + roll() % 20, 5 + roll() % 20);
            let cells = (0..w * h)
                .map(|_| match roll() % 3 {
                    0 => Terrain::Obstacle,
                    _ => Terrain::Free,
                })
                .collect();
            let truth = Grid::from_vec(w, h, cells).unwrap();
            let at = roll() % truth.len();
            let range = 2.0 + (roll() % 7) as f64;
            let shape = [SensorShape::Disc, SensorShape::Square][roll() % 2];
            let surface = Sensor::shaped(range, true, shape).with_walls(WallRule::Surface);
            let first = Sensor::shaped(range, true, shape);
            let (mut by_surface, mut by_first) = (
                truth.same_size(Knowledge::Unknown),
                truth.same_size(Knowledge::Unknown),
            );
            surface.sense(&truth, &mut by_surface, at, |_, _| {});
            first.sense(&truth, &mut by_first, at, |_, _| {});
            let (x0, y0) = truth.xy(at);
            for c in 0..truth.len() {
                let (x, y) = truth.xy(c);
                let (dx, dy) = (x as isize - x0 as isize, y as isize - y0 as isize);
                let line: Vec<Terrain> = line_between(x0 as i64, y0 as i64, x as i64, y as i64)
                    .iter()
                    .map(|&(bx, by)| truth[truth.index(bx as usize, by as usize)])
                    .collect();
                let first_obstacle = line.iter().position(|&t| t == Terrain::Obstacle);
                let seen = c == at
                    || match first_obstacle {
                        None => true,
                        Some(k) => {
                            truth[c] == Terrain::Obstacle
                                && line[k..].iter().all(|&t| t == Terrain::Obstacle)
                        }
                    };
                let want = in_range(shape, range, dx, dy) && seen;
                assert_eq!(
                    !by_surface[c].is_unknown(),
                    want,
                    "trial {trial}: ({x}, {y})"
                );
                assert_eq!(surface.sees(&truth, at, c), want);
                if !by_first[c].is_unknown() {
                    assert!(!by_surface[c].is_unknown());
                } else if want {
                    assert_eq!(truth[c], Terrain::Obstacle);
                    more += 1;
                }
            }
        }
        assert!(more > 0, "the rule never saw more than the first rule");
    }
}
