//! Which way a robot faces, and which bearings its sensor covers from there (SPEC 13).
//!
//! Angles are in grid coordinates: x grows east, y grows south (down the rows), so east is 0, south
//! is a quarter turn and a bearing is `atan2(dy, dx)`.

use std::f64::consts::{PI, TAU};

/// A robot's heading: the direction of its last move, one of eight (a robot that stays keeps it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Heading {
    /// +x, the heading of every robot at the start.
    #[default]
    East,
    /// +x +y.
    SouthEast,
    /// +y.
    South,
    /// -x +y.
    SouthWest,
    /// -x.
    West,
    /// -x -y.
    NorthWest,
    /// -y.
    North,
    /// +x -y.
    NorthEast,
}

impl Heading {
    /// The eight headings, each an eighth of a turn from the one before, east first.
    pub const ALL: [Heading; 8] = [
        Heading::East,
        Heading::SouthEast,
        Heading::South,
        Heading::SouthWest,
        Heading::West,
        Heading::NorthWest,
        Heading::North,
        Heading::NorthEast,
    ];

    /// Returns the heading of a move by `(dx, dy)` (each -1, 0 or 1), or `None` for no move.
    pub fn of_step(dx: isize, dy: isize) -> Option<Heading> {
        let i = match (dx.signum(), dy.signum()) {
            (0, 0) => return None,
            (1, 0) => 0,
            (1, 1) => 1,
            (0, 1) => 2,
            (-1, 1) => 3,
            (-1, 0) => 4,
            (-1, -1) => 5,
            (0, -1) => 6,
            _ => 7,
        };
        Some(Heading::ALL[i])
    }

    /// Returns the heading of a move from cell `from` to cell `to` of a grid `width` cells wide, or
    /// `None` when they are the same cell.
    pub fn of_move(width: usize, from: usize, to: usize) -> Option<Heading> {
        let (fx, fy) = ((from % width) as isize, (from / width) as isize);
        let (tx, ty) = ((to % width) as isize, (to / width) as isize);
        Heading::of_step(tx - fx, ty - fy)
    }

    /// Its place in [`Heading::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Its angle in radians, in grid coordinates (east 0, south a quarter turn).
    pub fn angle(self) -> f64 {
        self.index() as f64 * PI / 4.0
    }

    /// Its name, as reports and the viewer give it (`"east"`, `"south-east"`, ...).
    pub fn name(self) -> &'static str {
        [
            "east",
            "south-east",
            "south",
            "south-west",
            "west",
            "north-west",
            "north",
            "north-east",
        ][self.index()]
    }
}

/// The bearings a sensor covers around its heading (`sensor_fov`): within half the field of view of
/// the heading, both edges included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldOfView {
    degrees: f64,
}

/// How near a bearing may be to an edge of the field of view, beyond it, and still be inside: the
/// rounding of an angle computed from whole offsets.
const EDGE: f64 = 1e-9;

impl FieldOfView {
    /// A field of view of `degrees` in (0, 360].
    pub fn degrees(degrees: f64) -> Self {
        debug_assert!(degrees > 0.0 && degrees <= 360.0, "{degrees}");
        FieldOfView { degrees }
    }

    /// All around: SPEC 3's sensor.
    pub fn full() -> Self {
        FieldOfView { degrees: 360.0 }
    }

    /// Returns true for a field of view all around.
    pub fn is_full(self) -> bool {
        self.degrees >= 360.0
    }

    /// Its width in radians.
    pub fn width(self) -> f64 {
        self.degrees.to_radians()
    }

    /// Returns true when a robot facing `heading` covers the bearing to the offset `(dx, dy)` from its
    /// centre: every bearing when all around, else a bearing within half the field of view of the
    /// heading. The robot's own cell is always covered.
    pub fn covers(self, heading: Heading, dx: isize, dy: isize) -> bool {
        if self.is_full() || (dx, dy) == (0, 0) {
            return true;
        }
        turn_from(heading.angle(), (dy as f64).atan2(dx as f64)).abs() <= self.width() / 2.0 + EDGE
    }
}

/// Returns the turn from angle `from` to angle `to`, in (-pi, pi].
pub(crate) fn turn_from(from: f64, to: f64) -> f64 {
    let t = (to - from).rem_euclid(TAU);
    if t > PI {
        t - TAU
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_move_gives_its_heading_and_its_angle() {
        for (i, h) in Heading::ALL.into_iter().enumerate() {
            let a = h.angle();
            let (dx, dy) = (a.cos().round() as isize, a.sin().round() as isize);
            assert_eq!(Heading::of_step(dx, dy), Some(h), "{i}");
            assert_eq!(h.index(), i);
        }
        assert_eq!(Heading::of_step(0, 0), None);
        // On a grid 10 wide, cell 11 is (1, 1): to (2, 0) is north-east.
        assert_eq!(Heading::of_move(10, 11, 2), Some(Heading::NorthEast));
        assert_eq!(Heading::of_move(10, 11, 21), Some(Heading::South));
    }

    #[test]
    fn a_field_of_view_covers_half_its_width_each_side_of_the_heading() {
        let fov = FieldOfView::degrees(90.0);
        assert!(fov.covers(Heading::East, 1, 0));
        assert!(fov.covers(Heading::East, 1, 1), "the edge is inside");
        assert!(fov.covers(Heading::East, 1, -1));
        assert!(!fov.covers(Heading::East, 1, 2));
        assert!(!fov.covers(Heading::East, -1, 0));
        assert!(fov.covers(Heading::East, 0, 0), "the robot's own cell");
        assert!(fov.covers(Heading::West, -3, 1));
        assert!(fov.covers(Heading::NorthWest, -1, -1));
        assert!(!fov.covers(Heading::NorthWest, 1, -1));
        assert!(FieldOfView::full().covers(Heading::North, 0, 5));
        assert!(turn_from(0.1, -0.1) < 0.0 && turn_from(3.0, -3.0) > 0.0);
    }
}
