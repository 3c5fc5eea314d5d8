//! Pictures of swarmex runs.
//!
//! [`trajectories`] draws a finished run the way the paper's figure 2 does: the ground truth, what stayed
//! unknown, each robot's path in its own colour, a large disc at its start and a small one at its end.
//! [`charts`] draws line charts (efficiency against team size) as SVG and PNG with plotters, using a bundled
//! DejaVu Sans so that text looks the same on every machine. The crate only builds images and SVG text;
//! writing files is the caller's business.

#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod animation;
pub mod charts;
pub mod figures;
pub mod robots;
pub use robots::{draw_robot, draw_view, Shape, ViewMark};
mod text;

pub use image;
use image::{Rgb, RgbImage};
use swarmex_grid::{Grid, Knowledge, Terrain};

/// Free floor.
pub const FREE: Rgb<u8> = Rgb([255, 255, 255]);
/// A known obstacle.
pub const OBSTACLE: Rgb<u8> = Rgb([40, 40, 40]);
/// Free floor the swarm never sensed.
pub const UNKNOWN_FREE: Rgb<u8> = Rgb([200, 200, 212]);
/// An obstacle the swarm never sensed.
pub const UNKNOWN_OBSTACLE: Rgb<u8> = Rgb([120, 120, 138]);

/// Ten robot colours that stay apart on white and on dark grey (the Tableau 10 palette).
pub const PALETTE: [Rgb<u8>; 10] = [
    Rgb([31, 119, 180]),
    Rgb([255, 127, 14]),
    Rgb([44, 160, 44]),
    Rgb([214, 39, 40]),
    Rgb([148, 103, 189]),
    Rgb([140, 86, 75]),
    Rgb([227, 119, 194]),
    Rgb([127, 127, 127]),
    Rgb([188, 189, 34]),
    Rgb([23, 190, 207]),
];

/// How many robots have colours of their own: robot `i` is drawn as robot `i % ROBOT_COLOURS`.
pub const ROBOT_COLOURS: usize = 3 * PALETTE.len();

/// Returns robot `i`'s colour; beyond ten robots the palette repeats, darkened on each round.
pub fn robot_colour(i: usize) -> Rgb<u8> {
    let Rgb([r, g, b]) = PALETTE[i % PALETTE.len()];
    let shade = 1.0 - 0.25 * ((i / PALETTE.len()) % 3) as f32;
    Rgb([
        (r as f32 * shade) as u8,
        (g as f32 * shade) as u8,
        (b as f32 * shade) as u8,
    ])
}

/// Returns a default cell size in pixels: about 500 pixels on the longer side, at least 1.
pub fn default_cell_px(grid_width: usize, grid_height: usize) -> u32 {
    (500 / grid_width.max(grid_height).max(1)).clamp(1, 32) as u32
}

/// Draws a run: `truth` with the cells `known` never learned shaded, and each robot's `trails` (its cell
/// indices, start first) as a line in its colour, a large disc at the start and a small disc at the end.
/// Each cell is a `cell_px` square; row 0 is at the top, as in the ASCII map.
pub fn trajectories(
    truth: &Grid<Terrain>,
    known: &Grid<Knowledge>,
    trails: &[Vec<usize>],
    cell_px: u32,
) -> RgbImage {
    let px = cell_px.max(1);
    let mut img = RgbImage::new(truth.width() as u32 * px, truth.height() as u32 * px);
    for c in 0..truth.len() {
        let colour = match (truth[c], known[c].is_unknown()) {
            (Terrain::Free, false) => FREE,
            (Terrain::Obstacle, false) => OBSTACLE,
            (Terrain::Free, true) => UNKNOWN_FREE,
            (Terrain::Obstacle, true) => UNKNOWN_OBSTACLE,
        };
        let (x, y) = truth.xy(c);
        fill_rect(&mut img, x as u32 * px, y as u32 * px, px, px, colour);
    }
    let centre = |c: usize| {
        let (x, y) = truth.xy(c);
        ((x as f32 + 0.5) * px as f32, (y as f32 + 0.5) * px as f32)
    };
    let width = (px as f32 * 0.22).max(1.0);
    for (i, trail) in trails.iter().enumerate() {
        let colour = robot_colour(i);
        for pair in trail.windows(2) {
            thick_line(&mut img, centre(pair[0]), centre(pair[1]), width, colour);
        }
    }
    for (i, trail) in trails.iter().enumerate() {
        let colour = robot_colour(i);
        if let (Some(&first), Some(&last)) = (trail.first(), trail.last()) {
            let (sx, sy) = centre(first);
            disc(&mut img, sx, sy, px as f32 * 0.7, OBSTACLE);
            disc(
                &mut img,
                sx,
                sy,
                px as f32 * 0.7 - width.max(1.5) * 0.6,
                colour,
            );
            let (ex, ey) = centre(last);
            disc(&mut img, ex, ey, px as f32 * 0.42, OBSTACLE);
            disc(
                &mut img,
                ex,
                ey,
                px as f32 * 0.42 - width.max(1.5) * 0.5,
                colour,
            );
        }
    }
    img
}

/// The colour of a link between two robots in contact.
pub const LINK: Rgb<u8> = Rgb([0, 160, 150]);
/// The colour of the cross over a failed robot.
pub const FAILED: Rgb<u8> = Rgb([200, 0, 0]);

/// What a picture marks beyond the map and the robots (SPEC 11 and 12): the links between robots in
/// contact and the robots that failed, by robot number.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Marks {
    /// Each linked pair of nodes: robots by number, then the base station (number = team size).
    pub links: Vec<(usize, usize)>,
    /// The robots that failed.
    pub failed: Vec<usize>,
    /// The base station's cell, when there is one.
    pub base: Option<usize>,
    /// Each robot's sensor where it has a field of view or beams (SPEC 13); empty when none has.
    pub views: Vec<Option<ViewMark>>,
    /// Each robot's kind in a team of kinds (an index into `kind_names`); empty for the default team.
    pub kinds: Vec<usize>,
    /// The kinds' names.
    pub kind_names: Vec<String>,
}

impl Marks {
    /// Robot `i`'s kind (0 for the default team).
    pub fn kind(&self, i: usize) -> usize {
        self.kinds.get(i).copied().unwrap_or(0)
    }

    /// The kinds as a legend line, `● scout  ■ carrier` (empty for the default team).
    pub fn kinds_legend(&self) -> String {
        let kinds = self.kind_names.iter().enumerate();
        kinds
            .map(|(k, name)| format!("{} {name}", Shape::of_kind(k).glyph()))
            .collect::<Vec<_>>()
            .join("  ")
    }

    /// Draws every robot's sensor wedge and beams (`px` pixels a cell) in its trail colour: under the
    /// robots, so draw it first.
    pub fn draw_views(
        &self,
        img: &mut RgbImage,
        positions: &[usize],
        centre: impl Fn(usize) -> (f32, f32),
        px: f32,
        colour: impl Fn(usize) -> Rgb<u8>,
    ) {
        for (i, view) in self.views.iter().enumerate() {
            if let (Some(view), Some(&p)) = (view, positions.get(i)) {
                let width = (px * 0.12).clamp(1.0, 3.0);
                draw_view(img, centre(p), view, px, width, colour(i));
            }
        }
    }

    /// Draws a line between every linked pair, `centre` giving a robot's cell's centre in pixels: under
    /// the robots, so draw it first.
    pub fn draw_links(
        &self,
        img: &mut RgbImage,
        positions: &[usize],
        centre: impl Fn(usize) -> (f32, f32),
        width: f32,
    ) {
        let end = |k: usize| positions.get(k).copied().or(self.base);
        for &(a, b) in &self.links {
            if let (Some(a), Some(b)) = (end(a), end(b)) {
                thick_line(img, centre(a), centre(b), width, LINK);
            }
        }
        if let Some(base) = self.base {
            // The base: a square outline around its cell's centre.
            let (x, y) = centre(base);
            let h = 3.0 * width.max(1.0);
            let corners = [
                (x - h, y - h),
                (x + h, y - h),
                (x + h, y + h),
                (x - h, y + h),
            ];
            for k in 0..4 {
                thick_line(img, corners[k], corners[(k + 1) % 4], width, LINK);
            }
        }
    }

    /// Draws a cross of half-size `half` over every failed robot: over the robots, so draw it last.
    pub fn draw_failed(
        &self,
        img: &mut RgbImage,
        positions: &[usize],
        centre: impl Fn(usize) -> (f32, f32),
        half: f32,
    ) {
        let width = (half * 0.35).max(1.5);
        for &r in &self.failed {
            let (x, y) = centre(positions[r]);
            thick_line(
                img,
                (x - half, y - half),
                (x + half, y + half),
                width,
                FAILED,
            );
            thick_line(
                img,
                (x - half, y + half),
                (x + half, y - half),
                width,
                FAILED,
            );
        }
    }
}

/// Marks the end of a [`trajectories`] picture: each robot's sensor wedge and beams, the links of its
/// last moment, robots of a team of kinds in their kind's shape, and a cross on each failed robot,
/// whose trail ends where it failed.
pub fn mark_trajectories(
    img: &mut RgbImage,
    grid_width: usize,
    trails: &[Vec<usize>],
    cell_px: u32,
    marks: &Marks,
) {
    let px = cell_px.max(1) as f32;
    let ends: Vec<usize> = trails
        .iter()
        .map(|t| t.last().copied().unwrap_or(0))
        .collect();
    let centre = |c: usize| {
        (
            ((c % grid_width) as f32 + 0.5) * px,
            ((c / grid_width) as f32 + 0.5) * px,
        )
    };
    marks.draw_views(img, &ends, centre, px, robot_colour);
    marks.draw_links(img, &ends, centre, (px * 0.12).max(1.0));
    // Robots of the second kind on: their shape at the end (the first kind's is the disc drawn).
    for (i, &end) in ends.iter().enumerate().filter(|&(i, _)| marks.kind(i) > 0) {
        let (x, y) = centre(end);
        draw_robot(
            img,
            x,
            y,
            (px * 0.5).max(3.0),
            marks.kind(i),
            robot_colour(i),
        );
    }
    marks.draw_failed(img, &ends, centre, (px * 0.6).max(3.0));
}

/// Encodes an image as PNG bytes.
pub fn png_bytes(img: &RgbImage) -> Result<Vec<u8>, image::ImageError> {
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )?;
    Ok(bytes)
}

/// Fills the `w x h` rectangle with top-left `(x0, y0)`, clipped to the image.
pub fn fill_rect(img: &mut RgbImage, x0: u32, y0: u32, w: u32, h: u32, colour: Rgb<u8>) {
    for y in y0..(y0 + h).min(img.height()) {
        for x in x0..(x0 + w).min(img.width()) {
            img.put_pixel(x, y, colour);
        }
    }
}

/// Fills the disc of radius `r` centred at `(cx, cy)` (pixel coordinates), clipped to the image.
pub fn disc(img: &mut RgbImage, cx: f32, cy: f32, r: f32, colour: Rgb<u8>) {
    if r <= 0.0 {
        return;
    }
    let x0 = (cx - r).floor().max(0.0) as u32;
    let y0 = (cy - r).floor().max(0.0) as u32;
    let x1 = ((cx + r).ceil() as u32).min(img.width());
    let y1 = ((cy + r).ceil() as u32).min(img.height());
    for y in y0..y1 {
        for x in x0..x1 {
            let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
            if dx * dx + dy * dy <= r * r {
                img.put_pixel(x, y, colour);
            }
        }
    }
}

/// Draws a segment `width` pixels wide with round ends from `a` to `b` (pixel coordinates).
pub fn thick_line(img: &mut RgbImage, a: (f32, f32), b: (f32, f32), width: f32, colour: Rgb<u8>) {
    let r = width / 2.0;
    let x0 = (a.0.min(b.0) - r).floor().max(0.0) as u32;
    let y0 = (a.1.min(b.1) - r).floor().max(0.0) as u32;
    let x1 = ((a.0.max(b.0) + r).ceil() as u32).min(img.width());
    let y1 = ((a.1.max(b.1) + r).ceil() as u32).min(img.height());
    let (vx, vy) = (b.0 - a.0, b.1 - a.1);
    let len2 = vx * vx + vy * vy;
    for y in y0..y1 {
        for x in x0..x1 {
            let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
            let t = if len2 > 0.0 {
                (((px - a.0) * vx + (py - a.1) * vy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (dx, dy) = (px - (a.0 + t * vx), py - (a.1 + t * vy));
            if dx * dx + dy * dy <= r * r {
                img.put_pixel(x, y, colour);
            }
        }
    }
}

/// Returns the largest font size from `largest` down to `smallest` at which `text` in the bundled sans
/// serif is at most `width` pixels wide (the smallest when none is): titles and captions shrink to fit
/// their picture instead of being cut off.
pub fn fitting_font_size(text: &str, width: u32, largest: u32, smallest: u32) -> u32 {
    use plotters::prelude::*;
    charts::register_font();
    let fits = |size: u32| {
        ("sans-serif", size)
            .into_font()
            .box_size(text)
            .is_ok_and(|(w, _)| w <= width)
    };
    (smallest..=largest)
        .rev()
        .find(|&s| fits(s))
        .unwrap_or(smallest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarmex_grid::ascii;

    #[test]
    fn cells_have_their_colours_and_rows_run_downward() {
        let truth = ascii::parse("#..\n...\n").unwrap();
        let mut known = truth.same_size(Knowledge::Unknown);
        known[0] = Knowledge::Obstacle;
        known[1] = Knowledge::Free;
        let img = trajectories(&truth, &known, &[], 10);
        assert_eq!(img.dimensions(), (30, 20));
        assert_eq!(*img.get_pixel(5, 5), OBSTACLE);
        assert_eq!(*img.get_pixel(15, 5), FREE);
        assert_eq!(*img.get_pixel(25, 5), UNKNOWN_FREE);
        assert_eq!(*img.get_pixel(5, 15), UNKNOWN_FREE);
    }

    #[test]
    fn trails_are_drawn_in_the_robot_colour() {
        let truth = Grid::new(5, 3, Terrain::Free);
        let known = truth.same_size(Knowledge::Free);
        let img = trajectories(&truth, &known, &[vec![5, 6, 7, 8]], 10);
        // Along the path between the cell centres: robot 0's colour.
        assert_eq!(*img.get_pixel(20, 15), robot_colour(0));
        // Beyond its end: untouched floor.
        assert_eq!(*img.get_pixel(45, 15), FREE);
        // The start disc (radius 7 px round (5, 15)) has a dark rim.
        assert_eq!(*img.get_pixel(5, 10), robot_colour(0));
        assert_eq!(*img.get_pixel(5, 8), OBSTACLE);
        assert_eq!(*img.get_pixel(5, 7), FREE);
    }

    #[test]
    fn colours_differ_between_robots() {
        for i in 0..30 {
            for j in 0..i {
                assert_ne!(robot_colour(i), robot_colour(j), "{i} {j}");
            }
        }
    }
}
