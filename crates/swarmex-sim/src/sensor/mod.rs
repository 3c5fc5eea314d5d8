//! The range sensor (SPEC 3): every cell within Euclidean range (or within Chebyshev range: a square
//! window) whose line of sight is clear; or Explore-Bench's own scan ([`explore_bench`]). SPEC 13's
//! options narrow it: a field of view around the robot's [`Heading`], or N beams ([`beams`]) that
//! may drop out.

use crate::config::{KindSettings, RunConfig, SensorShape, WallRule};
use crate::streams::Stream;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use swarmex_grid::{Grid, Knowledge, Terrain};

mod beams;
mod explore_bench;
mod heading;

use beams::BeamSensor;
pub use beams::Dropout;
use explore_bench::ExploreBenchScan;
pub use heading::{FieldOfView, Heading};

/// What a picture draws of a robot's sensor (SPEC 13): its field of view as a wedge, its beams as rays.
/// Angles in radians, in grid coordinates (see [`Heading::angle`]); lengths in cells.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorView {
    /// The heading.
    pub heading: f64,
    /// The field of view's width (a full turn for beams all around).
    pub fov: f64,
    /// The range.
    pub range: f64,
    /// Each beam's angle and how far it went; empty without beams.
    pub rays: Vec<(f64, f64)>,
}

/// Each robot's sensor: one a kind of the team (SPEC 13), the default team's one sensor for all.
#[derive(Clone, Debug)]
pub struct TeamSensors {
    kinds: Vec<Sensor>,
    /// Each robot's kind, an index into `kinds`.
    kind_of: Vec<usize>,
}

impl TeamSensors {
    /// The sensors of a run's team on a grid of `width` x `height` cells.
    pub fn for_run(config: &RunConfig, width: usize, height: usize) -> Self {
        let kinds = config.kinds();
        TeamSensors {
            kinds: kinds
                .iter()
                .enumerate()
                .map(|(i, k)| Sensor::for_kind(config, k, i, width, height))
                .collect(),
            kind_of: config.kind_of_robots(),
        }
    }

    /// Returns the sensors for a map whose own unknown cells are true in `unmapped` (see
    /// [`Sensor::with_unmapped`]).
    pub fn with_unmapped(mut self, unmapped: Grid<bool>) -> Self {
        self.kinds = self
            .kinds
            .into_iter()
            .map(|s| s.with_unmapped(unmapped.clone()))
            .collect();
        self
    }

    /// Returns the map's own unknown cells, where the sensors were given them.
    pub fn unmapped(&self) -> Option<&Grid<bool>> {
        self.kinds.first().and_then(Sensor::unmapped)
    }

    /// Returns what a picture draws of each robot's sensor in `world` ([`Sensor::view`]): empty when
    /// every robot sees all around without beams.
    pub fn views(&self, world: &crate::World) -> Vec<Option<SensorView>> {
        let views: Vec<Option<SensorView>> = (0..world.positions.len())
            .map(|r| {
                self.robot(r)
                    .view(&world.truth, world.positions[r], world.headings[r])
            })
            .collect();
        match views.iter().any(Option::is_some) {
            true => views,
            false => Vec::new(),
        }
    }

    /// Robot `robot`'s sensor.
    pub fn robot(&self, robot: usize) -> &Sensor {
        &self.kinds[self.kind_of[robot]]
    }

    /// Robot `robot`'s sensor, to sense with.
    pub fn robot_mut(&mut self, robot: usize) -> &mut Sensor {
        &mut self.kinds[self.kind_of[robot]]
    }
}

/// One cell the sensor can see, relative to the robot, with the cells its line of sight crosses.
#[derive(Clone, Debug)]
struct Ray {
    dx: isize,
    dy: isize,
    /// The cells strictly between the robot's cell and the target on a Bresenham line.
    between: Vec<(isize, isize)>,
}

/// A range sensor: the disc or square of SPEC 3 with its precomputed rays (within a field of view),
/// N beams, or Explore-Bench's scan, chosen once by the configuration.
#[derive(Clone, Debug)]
pub struct Sensor {
    scan: Scan,
    /// The map's own unknown cells, when the simulation was given them: Explore-Bench's scan neither
    /// stops at them nor knows them (the disc and square take them as the obstacles the truth has).
    unmapped: Option<Grid<bool>>,
    /// Which beams return nothing (`beam_dropout`), for a beam sensor.
    dropout: Option<Dropout>,
    /// The cells of one beam scan, to give each once (beams cross near the robot): the scan each cell
    /// was last met in, and the scan's number.
    met: Vec<u32>,
    scans: u32,
}

/// How a sensor finds the cells it senses.
#[derive(Clone, Debug)]
enum Scan {
    Rays(RaySensor),
    Beams(BeamSensor),
    ExploreBench(ExploreBenchScan),
}

/// SPEC 3's sensor: every cell within range whose Bresenham line of sight is clear (and, with a field
/// of view, whose bearing it covers: SPEC 13).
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
    /// With a field of view narrower than all around, the rays it covers facing each heading (indices
    /// into `rays`, by [`Heading::index`]).
    views: Option<Box<[Vec<u32>; 8]>>,
    fov: FieldOfView,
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
        Self::of_scan(scan)
    }

    /// A sensor that finds its cells by `scan`, nothing else set.
    fn of_scan(scan: Scan) -> Self {
        Sensor {
            scan,
            unmapped: None,
            dropout: None,
            met: Vec::new(),
            scans: 0,
        }
    }

    /// Returns the sensor of kind `index` of a run's team (`kind`, one of `config.kinds()`) for a grid
    /// of `width` x `height` cells: SPEC 3's shape and walls, or N beams, within the field of view, with
    /// beam dropout drawn from the run's own stream (each kind its own).
    pub fn for_kind(
        config: &RunConfig,
        kind: &KindSettings,
        index: usize,
        width: usize,
        height: usize,
    ) -> Self {
        let s = &config.sensor;
        let (range, fov) = (kind.sensor_range, FieldOfView::degrees(kind.sensor_fov));
        let mut sensor = match kind.sensor_beams {
            Some(beams) => Self::of_scan(Scan::Beams(BeamSensor::new(
                beams,
                fov,
                range,
                s.line_of_sight,
            ))),
            None => Self::on_grid(range, s.line_of_sight, s.sensor_shape, width, height)
                .with_walls(s.sensor_walls)
                .with_field_of_view(fov),
        };
        if s.beam_dropout > 0.0 && matches!(sensor.scan, Scan::Beams(_)) {
            let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
            rng.set_stream(Stream::BeamDropout as u64 | (index as u64) << 32);
            sensor.dropout = Some(Dropout::new(s.beam_dropout, rng));
        }
        sensor
    }

    /// Returns the sensor with the wall rule `walls` (`sensor_walls`; the disc and the square only:
    /// Explore-Bench's scan has its own).
    pub fn with_walls(mut self, walls: WallRule) -> Self {
        if let Scan::Rays(rays) = &mut self.scan {
            rays.walls = walls;
        }
        self
    }

    /// Returns the sensor covering only the bearings of `fov` around the robot's heading (the disc
    /// and the square; Explore-Bench's scan is all around).
    pub fn with_field_of_view(mut self, fov: FieldOfView) -> Self {
        if let Scan::Rays(rays) = &mut self.scan {
            rays.set_field_of_view(fov);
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

    /// Returns true when a robot on cell `from` of `truth` facing `heading` senses cell `to`, as
    /// [`Sensor::sense`] senses it: for the disc and square, SPEC 3's rule for a cell (in range for the
    /// sensor's shape and, with line of sight, no obstacle strictly between on the line drawn from
    /// `from`) within the field of view; for beams, some beam meets it (whatever the dropout).
    pub fn sees(&self, truth: &Grid<Terrain>, from: usize, heading: Heading, to: usize) -> bool {
        match &self.scan {
            Scan::Rays(rays) => rays.sees(truth, from, heading, to),
            Scan::Beams(beams) => beams.sees(truth, from, heading, to),
            Scan::ExploreBench(scan) => {
                let mut seen = false;
                scan.scan(truth, self.unmapped.as_ref(), from, |c| seen |= c == to);
                seen
            }
        }
    }

    /// Returns what a picture draws of this sensor on a robot on cell `at` facing `heading` (SPEC 13):
    /// its field of view and its beams; `None` for a sensor that sees all around without beams.
    pub fn view(&self, truth: &Grid<Terrain>, at: usize, heading: Heading) -> Option<SensorView> {
        let (fov, range, rays) = match &self.scan {
            Scan::Rays(r) if !r.fov.is_full() => (r.fov, r.range, Vec::new()),
            Scan::Beams(b) => (b.fov, b.range, b.rays(truth, at, heading)),
            _ => return None,
        };
        Some(SensorView {
            heading: heading.angle(),
            fov: fov.width(),
            range,
            rays,
        })
    }

    /// Returns the number of cells an unobstructed sensor covers (facing east).
    pub fn footprint(&self) -> usize {
        match &self.scan {
            Scan::Rays(rays) => rays.cast_count(Heading::East),
            Scan::Beams(beams) => beams.footprint(),
            Scan::ExploreBench(scan) => scan.footprint(),
        }
    }

    /// Senses from cell `at` facing `heading`: records what it sees of `truth` into `known`, and calls
    /// `seen(cell, new)` once for every cell in view, `new` being true when the cell was unknown before.
    pub fn sense(
        &mut self,
        truth: &Grid<Terrain>,
        known: &mut Grid<Knowledge>,
        at: usize,
        heading: Heading,
        seen: impl FnMut(usize, bool),
    ) {
        self.sense_as(truth, known, at, heading, false, seen);
    }

    /// Senses from cell `at` all around, as a robot that turns in place (`scan_on_start`); otherwise as
    /// [`Sensor::sense`].
    pub fn sense_around(
        &mut self,
        truth: &Grid<Terrain>,
        known: &mut Grid<Knowledge>,
        at: usize,
        seen: impl FnMut(usize, bool),
    ) {
        self.sense_as(truth, known, at, Heading::East, true, seen);
    }

    fn sense_as(
        &mut self,
        truth: &Grid<Terrain>,
        known: &mut Grid<Knowledge>,
        at: usize,
        heading: Heading,
        around: bool,
        mut seen: impl FnMut(usize, bool),
    ) {
        let mut record = |target: usize| {
            let new = known[target].is_unknown();
            if new {
                known[target] = Knowledge::sensed(truth[target]);
            }
            seen(target, new);
        };
        match &self.scan {
            Scan::Rays(rays) => rays.scan(truth, at, heading, around, record),
            Scan::Beams(beams) => {
                if self.met.len() != truth.len() || self.scans == u32::MAX {
                    self.met = vec![0; truth.len()];
                    self.scans = 0;
                }
                self.scans += 1;
                let (met, scan) = (&mut self.met, self.scans);
                beams.scan(truth, at, heading, around, self.dropout.as_mut(), |c| {
                    if met[c] != scan {
                        met[c] = scan;
                        record(c);
                    }
                });
            }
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
            views: None,
            fov: FieldOfView::full(),
        }
    }

    /// Covers only the bearings of `fov` around the heading: the rays of each heading listed once.
    fn set_field_of_view(&mut self, fov: FieldOfView) {
        self.fov = fov;
        self.views = (!fov.is_full()).then(|| {
            Box::new(Heading::ALL.map(|h| {
                let covered = self.rays.iter().enumerate();
                covered
                    .filter(|(_, r)| fov.covers(h, r.dx, r.dy))
                    .map(|(i, _)| i as u32)
                    .collect()
            }))
        });
    }

    /// The number of rays a robot facing `heading` casts.
    fn cast_count(&self, heading: Heading) -> usize {
        match &self.views {
            Some(views) => views[heading.index()].len(),
            None => self.rays.len(),
        }
    }

    fn sees(&self, truth: &Grid<Terrain>, from: usize, heading: Heading, to: usize) -> bool {
        let (x0, y0) = truth.xy(from);
        let (x1, y1) = truth.xy(to);
        let (dx, dy) = (x1 as isize - x0 as isize, y1 as isize - y0 as isize);
        in_range(self.shape, self.range, dx, dy)
            && self.fov.covers(heading, dx, dy)
            && (!self.line_of_sight
                || self.walls.allows(
                    bresenham_between(dx, dy).into_iter().map(|(bx, by)| {
                        truth[truth.index((x0 as isize + bx) as usize, (y0 as isize + by) as usize)]
                    }),
                    truth[to],
                ))
    }

    /// Calls `visit` for every cell a robot on cell `at` facing `heading` (or all around) senses.
    fn scan(
        &self,
        truth: &Grid<Terrain>,
        at: usize,
        heading: Heading,
        around: bool,
        visit: impl FnMut(usize),
    ) {
        match (&self.views, around) {
            (Some(views), false) => {
                let rays = views[heading.index()].iter();
                self.cast(truth, at, rays.map(|&i| &self.rays[i as usize]), visit)
            }
            _ => self.cast(truth, at, self.rays.iter(), visit),
        }
    }

    /// Calls `visit` for every cell of `rays` a robot on cell `at` senses.
    fn cast<'a>(
        &'a self,
        truth: &Grid<Terrain>,
        at: usize,
        rays: impl Iterator<Item = &'a Ray>,
        mut visit: impl FnMut(usize),
    ) {
        let (x, y) = truth.xy(at);
        let (x, y) = (x as isize, y as isize);
        'rays: for ray in rays {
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
mod tests;
