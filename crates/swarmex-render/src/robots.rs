//! How a robot is drawn beyond its colour (SPEC 13): its kind's shape, and its sensor as a wedge (the
//! field of view) with its beams as rays.

use crate::{disc, thick_line};
use image::{Rgb, RgbImage};

/// A robot's sensor as a picture draws it. Angles in radians in grid coordinates (x east, y south, so
/// they turn clockwise on the picture), lengths in cells.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewMark {
    /// The heading.
    pub heading: f32,
    /// The field of view's width; a full turn draws no wedge.
    pub fov: f32,
    /// The range.
    pub range: f32,
    /// Each beam's angle and how far it went.
    pub rays: Vec<(f32, f32)>,
}

/// The shapes robots of each kind are drawn as, in kind order (then again).
pub const SHAPES: [Shape; 4] = [Shape::Disc, Shape::Square, Shape::Diamond, Shape::Triangle];

/// A robot's shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// A disc (the default team's, and the first kind's).
    Disc,
    /// A square.
    Square,
    /// A square on its corner.
    Diamond,
    /// A triangle, point up.
    Triangle,
}

impl Shape {
    /// The shape of kind `kind`.
    pub fn of_kind(kind: usize) -> Shape {
        SHAPES[kind % SHAPES.len()]
    }

    /// The character legends name it by.
    pub fn glyph(self) -> char {
        match self {
            Shape::Disc => '●',
            Shape::Square => '■',
            Shape::Diamond => '◆',
            Shape::Triangle => '▲',
        }
    }

    /// Fills the shape of half-size `r` centred at `(cx, cy)`, clipped to the image.
    pub fn fill(self, img: &mut RgbImage, cx: f32, cy: f32, r: f32, colour: Rgb<u8>) {
        if self == Shape::Disc {
            return disc(img, cx, cy, r, colour);
        }
        let inside = |dx: f32, dy: f32| match self {
            Shape::Disc => unreachable!("drawn above"),
            Shape::Square => dx.abs() <= r * 0.9 && dy.abs() <= r * 0.9,
            Shape::Diamond => dx.abs() + dy.abs() <= r * 1.2,
            // Apex at the top, base at 0.8 r below the centre.
            Shape::Triangle => dy <= 0.8 * r && dy >= -1.1 * r && dx.abs() <= (dy + 1.1 * r) * 0.55,
        };
        let x0 = (cx - 1.3 * r).floor().max(0.0) as u32;
        let y0 = (cy - 1.3 * r).floor().max(0.0) as u32;
        let x1 = ((cx + 1.3 * r).ceil() as u32).min(img.width());
        let y1 = ((cy + 1.3 * r).ceil() as u32).min(img.height());
        for y in y0..y1 {
            for x in x0..x1 {
                if inside(x as f32 + 0.5 - cx, y as f32 + 0.5 - cy) {
                    img.put_pixel(x, y, colour);
                }
            }
        }
    }
}

/// Draws robot `kind`'s shape at `(x, y)`, half-size `r`, outlined in black.
pub fn draw_robot(img: &mut RgbImage, x: f32, y: f32, r: f32, kind: usize, colour: Rgb<u8>) {
    let shape = Shape::of_kind(kind);
    shape.fill(img, x, y, r, Rgb([0, 0, 0]));
    shape.fill(img, x, y, r - 1.0, colour);
}

/// Draws a sensor's wedge (its two edges and its arc, unless it sees all around) and its beams from
/// `(x, y)`, `px` pixels a cell, lines `width` wide: under the robots, so draw it first.
pub fn draw_view(
    img: &mut RgbImage,
    (x, y): (f32, f32),
    view: &ViewMark,
    px: f32,
    width: f32,
    colour: Rgb<u8>,
) {
    let at = |angle: f32, cells: f32| (x + angle.cos() * cells * px, y + angle.sin() * cells * px);
    for &(angle, length) in &view.rays {
        thick_line(
            img,
            (x, y),
            at(angle, length),
            (width * 0.6).max(1.0),
            colour,
        );
    }
    if view.fov >= std::f32::consts::TAU - 1e-4 {
        return;
    }
    let (from, to) = (view.heading - view.fov / 2.0, view.heading + view.fov / 2.0);
    thick_line(img, (x, y), at(from, view.range), width, colour);
    thick_line(img, (x, y), at(to, view.range), width, colour);
    let steps = ((view.fov * view.range * px / 4.0).ceil() as usize).clamp(4, 256);
    let mut last = at(from, view.range);
    for k in 1..=steps {
        let next = at(from + (to - from) * k as f32 / steps as f32, view.range);
        thick_line(img, last, next, width, colour);
        last = next;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wedge_is_drawn_on_the_heading_side_only() {
        let mut img = RgbImage::from_pixel(101, 101, Rgb([255, 255, 255]));
        let view = ViewMark {
            heading: 0.0,
            fov: std::f32::consts::FRAC_PI_2,
            range: 4.0,
            rays: vec![],
        };
        draw_view(&mut img, (50.5, 50.5), &view, 10.0, 2.0, Rgb([0, 0, 0]));
        let dark = |x: u32, y: u32| img.get_pixel(x, y).0[0] < 128;
        assert!(dark(90, 50), "the arc ahead, 4 cells east");
        assert!(!dark(10, 50), "nothing behind");
        assert!(
            dark(50 + 14, 50 - 14) && dark(50 + 14, 50 + 14),
            "both edges at 45 degrees"
        );
        let mut rays = RgbImage::from_pixel(101, 101, Rgb([255, 255, 255]));
        let beams = ViewMark {
            heading: 0.0,
            fov: std::f32::consts::TAU,
            range: 4.0,
            rays: vec![(std::f32::consts::PI, 2.0)],
        };
        draw_view(&mut rays, (50.5, 50.5), &beams, 10.0, 2.0, Rgb([0, 0, 0]));
        assert!(
            rays.get_pixel(35, 50).0[0] < 128 && rays.get_pixel(20, 50).0[0] > 128,
            "a ray 2 cells west"
        );
    }

    #[test]
    fn each_kind_has_its_own_shape() {
        let shapes: Vec<Shape> = (0..5).map(Shape::of_kind).collect();
        assert_eq!(shapes[0], Shape::Disc);
        assert_eq!(shapes[4], Shape::Disc);
        let count = |shape: Shape| {
            let mut img = RgbImage::from_pixel(41, 41, Rgb([255, 255, 255]));
            shape.fill(&mut img, 20.5, 20.5, 10.0, Rgb([0, 0, 0]));
            img.pixels().filter(|p| p.0[0] == 0).count()
        };
        let areas: Vec<usize> = SHAPES.iter().map(|&s| count(s)).collect();
        let mut distinct = areas.clone();
        distinct.sort_unstable();
        distinct.dedup();
        assert_eq!(distinct.len(), 4, "{areas:?}");
    }
}
