//! A ray-cast sensor of N beams (SPEC 13, `sensor_beams`): each beam senses the cells its centre line
//! passes through, walked from the robot's centre (a supercover walk: a line through a corner meets
//! the two cells beside it too), up to the first obstacle (sensed) or the range. Cells between beams
//! may go unsensed, as with a real lidar.

use super::heading::{turn_from, FieldOfView, Heading};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use swarmex_grid::{Grid, Terrain};

/// How near two crossings of a beam must be to count as one (a line through a cell corner), and how
/// far past its range a crossing may be and still count: the rounding of the walk's sums.
const EDGE: f64 = 1e-9;

/// The beams of a sensor, as turns from its heading.
#[derive(Clone, Debug)]
pub(super) struct BeamSensor {
    /// Each beam's turn from the heading, in radians, in the order they are cast.
    turns: Vec<f64>,
    /// The turns of the same sensor turning in place all around (`scan_on_start`): as many beams to
    /// the full turn as the field of view has to its width.
    around: Vec<f64>,
    pub(super) fov: FieldOfView,
    pub(super) range: f64,
    /// Whether obstacles stop a beam (`line_of_sight`).
    blocked: bool,
}

/// Beam dropout (`beam_dropout`): each beam cast returns nothing with this chance, drawn from the
/// run's own stream, one draw a beam in the order they are cast.
#[derive(Clone, Debug)]
pub struct Dropout {
    chance: f64,
    rng: ChaCha8Rng,
}

impl Dropout {
    /// Beams drop with `chance` in [0, 1), drawn from `rng`.
    pub fn new(chance: f64, rng: ChaCha8Rng) -> Self {
        Dropout { chance, rng }
    }

    /// Draws whether the next beam returns nothing.
    fn drops(&mut self) -> bool {
        self.rng.random::<f64>() < self.chance
    }
}

impl BeamSensor {
    /// `beams` beams spread evenly over `fov` (all around: from the heading on, a full turn split
    /// evenly; else from one edge of the field of view to the other, both included), each reaching
    /// `range` cells from the robot's centre.
    pub(super) fn new(beams: u32, fov: FieldOfView, range: f64, blocked: bool) -> Self {
        let around_count = if fov.is_full() {
            beams
        } else {
            ((beams as f64 * TAU / fov.width()).round() as u32).max(beams)
        };
        BeamSensor {
            turns: spread(beams, fov),
            around: spread(around_count, FieldOfView::full()),
            fov,
            range,
            blocked,
        }
    }

    /// Calls `visit` with every cell a robot on cell `at` facing `heading` senses (all around when
    /// `around`), a cell met by several beams once a beam; `dropout` decides which beams return
    /// nothing.
    pub(super) fn scan(
        &self,
        truth: &Grid<Terrain>,
        at: usize,
        heading: Heading,
        around: bool,
        dropout: Option<&mut Dropout>,
        mut visit: impl FnMut(usize),
    ) {
        let turns = if around { &self.around } else { &self.turns };
        let (x, y) = truth.xy(at);
        let mut dropout = dropout;
        visit(at);
        for &turn in turns {
            if dropout.as_mut().is_some_and(|d| d.drops()) {
                continue;
            }
            walk(
                truth,
                x,
                y,
                heading.angle() + turn,
                self.range,
                self.blocked,
                &mut visit,
            );
        }
    }

    /// Returns true when some beam of a robot on `from` facing `heading` meets cell `to` (dropout
    /// aside): only the beams whose bearing passes within the cell's reach from the robot's centre
    /// are walked.
    pub(super) fn sees(
        &self,
        truth: &Grid<Terrain>,
        from: usize,
        heading: Heading,
        to: usize,
    ) -> bool {
        if from == to {
            return true;
        }
        let (x0, y0) = truth.xy(from);
        let (x1, y1) = truth.xy(to);
        let (dx, dy) = (x1 as f64 - x0 as f64, y1 as f64 - y0 as f64);
        // Every point of the cell lies within half its diagonal of its centre.
        let (d, half_diagonal) = (dx.hypot(dy), std::f64::consts::FRAC_1_SQRT_2 + EDGE);
        if d - half_diagonal > self.range + EDGE {
            return false;
        }
        let bearing = dy.atan2(dx);
        let spread = (half_diagonal / d).min(1.0).asin() + EDGE;
        self.turns.iter().any(|&turn| {
            let angle = heading.angle() + turn;
            if turn_from(bearing, angle).abs() > spread {
                return false;
            }
            let mut met = false;
            walk(truth, x0, y0, angle, self.range, self.blocked, |c| {
                met |= c == to
            });
            met
        })
    }

    /// Returns each beam of a robot on `at` facing `heading`: its angle, and how far it goes before an
    /// obstacle stops it (or its range), in cells.
    pub(super) fn rays(
        &self,
        truth: &Grid<Terrain>,
        at: usize,
        heading: Heading,
    ) -> Vec<(f64, f64)> {
        let (x, y) = truth.xy(at);
        self.turns
            .iter()
            .map(|&turn| {
                let angle = heading.angle() + turn;
                (
                    angle,
                    walk(truth, x, y, angle, self.range, self.blocked, |_| {}),
                )
            })
            .collect()
    }

    /// The most cells one unobstructed scan meets (for the sensor's footprint): the beams walked on
    /// an open grid around its centre.
    pub(super) fn footprint(&self) -> usize {
        let side = 2 * (self.range.floor() as usize + 2) + 1;
        let open = Grid::new(side, side, Terrain::Free);
        let mut met = vec![false; open.len()];
        self.scan(&open, open.len() / 2, Heading::East, false, None, |c| {
            met[c] = true
        });
        met.into_iter().filter(|&m| m).count()
    }
}

/// `beams` turns spread evenly over `fov` (see [`BeamSensor::new`]).
fn spread(beams: u32, fov: FieldOfView) -> Vec<f64> {
    let n = beams as f64;
    (0..beams)
        .map(|i| {
            let i = i as f64;
            if fov.is_full() {
                i * TAU / n
            } else if beams == 1 {
                0.0
            } else {
                -fov.width() / 2.0 + i * fov.width() / (n - 1.0)
            }
        })
        .collect()
}

/// Walks the beam from the centre of cell `(x0, y0)` at `angle` (grid coordinates: see
/// [`Heading::angle`]) out to `range`, calling `visit` with each cell it meets after the robot's own,
/// in the order it meets them: where it passes a cell corner, the two cells beside the corner and the
/// one beyond. With `blocked` it stops after the first crossing that meets an obstacle; it stops where
/// it leaves the grid. Returns how far it went: to that crossing, or the range.
pub(super) fn walk(
    truth: &Grid<Terrain>,
    x0: usize,
    y0: usize,
    angle: f64,
    range: f64,
    blocked: bool,
    mut visit: impl FnMut(usize),
) -> f64 {
    let (ux, uy) = (angle.cos(), angle.sin());
    let axis = |u: f64| -> (isize, f64) {
        if u == 0.0 {
            (0, f64::INFINITY)
        } else {
            (if u > 0.0 { 1 } else { -1 }, 1.0 / u.abs())
        }
    };
    let ((sx, delta_x), (sy, delta_y)) = (axis(ux), axis(uy));
    // The beam's length to the next vertical and horizontal cell side: half a cell from the centre.
    let (mut next_x, mut next_y) = (delta_x / 2.0, delta_y / 2.0);
    let (mut x, mut y) = (x0 as isize, y0 as isize);
    let mut meet = |x: isize, y: isize| -> Option<bool> {
        let c = truth.checked_index(x, y)?;
        visit(c);
        Some(truth[c] == Terrain::Obstacle)
    };
    loop {
        let t = next_x.min(next_y);
        if t > range + EDGE {
            return range;
        }
        let hit = if (next_x - next_y).abs() <= EDGE {
            let beside = meet(x + sx, y).unwrap_or(false) | meet(x, y + sy).unwrap_or(false);
            (x, y) = (x + sx, y + sy);
            (next_x, next_y) = (next_x + delta_x, next_y + delta_y);
            match meet(x, y) {
                Some(beyond) => beside | beyond,
                None => return t,
            }
        } else {
            if next_x < next_y {
                x += sx;
                next_x += delta_x;
            } else {
                y += sy;
                next_y += delta_y;
            }
            match meet(x, y) {
                Some(hit) => hit,
                None => return t,
            }
        };
        if hit && blocked {
            return t;
        }
    }
}
