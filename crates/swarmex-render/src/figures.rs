//! The paper's explanatory figures (Tang & Jarvis 2003, figures 2-9) for any map and moment: the
//! snapshot, each robot's Self-Map and Others-Map as heat maps with contour lines, its candidate cells,
//! and its gaps O - S with the chosen target.
//!
//! Each picture is a map raster (cells as `cell_px` squares, row 0 at the top as in the ASCII map) framed
//! by [`frame`] with a title above and a legend: a colour bar on the right, or colour keys below.

use crate::{disc, robot_colour, thick_line, FREE, OBSTACLE};
use image::{Rgb, RgbImage};
use plotters::prelude::*;
use swarmex_dt::Dist;
use swarmex_grid::{Grid, Knowledge};

/// Known free cells in the snapshot.
pub const KNOWN_FREE: Rgb<u8> = FREE;
/// Unknown cells in the snapshot.
pub const UNKNOWN: Rgb<u8> = Rgb([160, 160, 172]);
/// Obstacles and robots in the heat maps ("dark", as in the paper's figures 4 and 5).
pub const DARK: Rgb<u8> = Rgb([20, 20, 24]);
/// Cells a field does not reach.
pub const UNREACHED: Rgb<u8> = Rgb([120, 120, 120]);
/// Candidate cells in the candidates figure.
pub const CANDIDATE: Rgb<u8> = Rgb([255, 255, 255]);
/// Cells that are not candidates, in the candidates and gap figures.
pub const NOT_CANDIDATE: Rgb<u8> = Rgb([72, 72, 80]);
/// Contour lines.
pub const CONTOUR: Rgb<u8> = Rgb([255, 255, 255]);
/// Distance between contour lines, in cells.
pub const CONTOUR_STEP: f64 = 5.0;

/// Viridis, sampled: dark blue (near) to yellow (far).
pub const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
];

/// Inferno, sampled: black (small) to bright yellow (large).
pub const INFERNO: [[u8; 3]; 9] = [
    [0, 0, 4],
    [31, 12, 72],
    [85, 15, 109],
    [136, 34, 106],
    [186, 54, 85],
    [227, 89, 51],
    [249, 140, 10],
    [249, 201, 50],
    [252, 255, 164],
];

/// Returns the colour at `t` in [0, 1] along the evenly spaced `stops`.
pub fn colour_at(stops: &[[u8; 3]], t: f64) -> Rgb<u8> {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        1.0
    };
    let x = t * (stops.len() - 1) as f64;
    let k = (x.floor() as usize).min(stops.len() - 2);
    let f = x - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    Rgb([
        mix(stops[k][0], stops[k + 1][0]),
        mix(stops[k][1], stops[k + 1][1]),
        mix(stops[k][2], stops[k + 1][2]),
    ])
}

/// Returns robot `i`'s letter: A to Z, then AA, AB, ...
pub fn robot_label(i: usize) -> String {
    let mut n = i;
    let mut out = Vec::new();
    loop {
        out.push(b'A' + (n % 26) as u8);
        if n < 26 {
            break;
        }
        n = n / 26 - 1;
    }
    out.reverse();
    String::from_utf8(out).expect("ASCII letters")
}

/// What a figure explains beside its map.
pub enum Legend {
    /// A colour bar from `min` to `max` along `stops`, titled `label`; `top` names a value above `max`
    /// drawn in the top colour (e.g. "∞").
    Bar {
        /// The colours, low to high.
        stops: &'static [[u8; 3]],
        /// The value at the bottom.
        min: f64,
        /// The value at the top.
        max: f64,
        /// What the values are.
        label: String,
        /// A note for the top colour, when it stands for more than `max`.
        top: Option<String>,
    },
    /// Colour swatches with their meaning (a note without a swatch where the colour is `None`).
    Keys(Vec<(Option<Rgb<u8>>, String)>),
}

/// A text label drawn on the map: robot letters.
pub struct Label {
    /// The text.
    pub text: String,
    /// Its anchor in map pixels (the robot's centre).
    pub at: (f32, f32),
}

/// The height of a framed picture's title band, in pixels.
pub const TITLE: u32 = 34;
/// The margin around a framed picture's map, in pixels.
pub const MARGIN: u32 = 10;
const BAR: u32 = 96;
const KEY_ROW: u32 = 22;

/// Frames a map raster: `title` above, `legend` on the right (a bar) or below (keys), and `labels` on
/// the map, each in a small white box beside its anchor.
pub fn frame(map: &RgbImage, title: &str, legend: &Legend, labels: &[Label]) -> RgbImage {
    crate::charts::register_font();
    let (mw, mh) = map.dimensions();
    let bar = matches!(legend, Legend::Bar { .. });
    let width = (MARGIN * 2 + mw + if bar { BAR } else { 0 }).max(460);
    // As many key columns as the longest key leaves room for (about 7 px a character), up to 3.
    let columns = match legend {
        Legend::Keys(keys) => {
            let longest = keys.iter().map(|k| k.1.chars().count()).max().unwrap_or(1) as u32;
            ((width - 2 * MARGIN) / (longest * 7 + 30)).clamp(1, 3)
        }
        Legend::Bar { .. } => 1,
    };
    let key_rows = match legend {
        Legend::Keys(keys) => (keys.len() as u32).div_ceil(columns),
        Legend::Bar { .. } => 0,
    };
    let below = if bar {
        2 * MARGIN
    } else {
        MARGIN + key_rows * KEY_ROW + MARGIN
    };
    let height = TITLE + mh + below;
    let mut img = RgbImage::from_pixel(width, height, FREE);
    image::imageops::replace(&mut img, map, MARGIN as i64, TITLE as i64);
    if let Legend::Bar { stops, .. } = legend {
        // The bar itself: 16 px wide, the map's height, high values at the top.
        let x0 = MARGIN + mw + 12;
        for y in 0..mh {
            let t = 1.0 - y as f64 / (mh.max(2) - 1) as f64;
            let c = colour_at(stops, t);
            for x in x0..x0 + 16 {
                img.put_pixel(x, TITLE + y, c);
            }
        }
    }
    let (w, h) = img.dimensions();
    {
        let root = crate::text::Glyphs(BitMapBackend::with_buffer(img.as_mut(), (w, h)))
            .into_drawing_area();
        let font = |size: u32| ("sans-serif", size).into_font().color(&BLACK);
        // Drawing into memory cannot fail; text that does not fit is only clipped.
        let size = crate::fitting_font_size(title, w - 2 * MARGIN, 17, 9);
        let _ = root.draw_text(
            title,
            &font(size),
            (MARGIN as i32, 9 + (17 - size as i32) / 2),
        );
        for l in labels {
            let (x, y) = (
                (l.at.0 + MARGIN as f32) as i32 + 5,
                (l.at.1 + TITLE as f32) as i32 - 17,
            );
            let wide = 9 * l.text.len() as i32 + 4;
            let _ = root.draw(&Rectangle::new(
                [(x, y), (x + wide, y + 15)],
                ShapeStyle::from(&WHITE).filled(),
            ));
            let _ = root.draw(&Rectangle::new(
                [(x, y), (x + wide, y + 15)],
                ShapeStyle::from(&BLACK).stroke_width(1),
            ));
            let _ = root.draw_text(&l.text, &font(13), (x + 3, y + 1));
        }
        match legend {
            Legend::Bar {
                min,
                max,
                label,
                top,
                ..
            } => {
                let x0 = (MARGIN + mw + 12) as i32;
                let _ = root.draw(&Rectangle::new(
                    [(x0, TITLE as i32), (x0 + 16, (TITLE + mh) as i32)],
                    ShapeStyle::from(&BLACK).stroke_width(1),
                ));
                let ticks = 5;
                for k in 0..=ticks {
                    let f = k as f64 / ticks as f64;
                    let y = (TITLE as f64 + (1.0 - f) * (mh.max(2) - 1) as f64) as i32;
                    let v = min + f * (max - min);
                    let _ = root.draw(&PathElement::new(
                        vec![(x0 + 16, y), (x0 + 20, y)],
                        ShapeStyle::from(&BLACK).stroke_width(1),
                    ));
                    let _ = root.draw_text(&tick(v), &font(12), (x0 + 23, y - 6));
                }
                if let Some(top) = top {
                    let _ = root.draw_text(top, &font(12), (x0 - 2, TITLE as i32 - 14));
                }
                let _ = root.draw_text(label, &font(12), (MARGIN as i32, (TITLE + mh) as i32 + 4));
            }
            Legend::Keys(keys) => {
                let y0 = (TITLE + mh + MARGIN) as i32;
                let column = ((w - 2 * MARGIN) / columns) as i32;
                let per_row = columns as usize;
                for (k, (colour, text)) in keys.iter().enumerate() {
                    let (x, y) = (
                        MARGIN as i32 + (k % per_row) as i32 * column,
                        y0 + (k / per_row) as i32 * KEY_ROW as i32,
                    );
                    let Some(Rgb([r, g, b])) = *colour else {
                        let _ = root.draw_text(text, &font(13), (x, y + 2));
                        continue;
                    };
                    let _ = root.draw(&Rectangle::new(
                        [(x, y + 2), (x + 14, y + 16)],
                        ShapeStyle::from(&RGBColor(r, g, b)).filled(),
                    ));
                    let _ = root.draw(&Rectangle::new(
                        [(x, y + 2), (x + 14, y + 16)],
                        ShapeStyle::from(&BLACK).stroke_width(1),
                    ));
                    let _ = root.draw_text(text, &font(13), (x + 20, y + 2));
                }
            }
        }
        let _ = root.present();
    }
    img
}

/// A tick label: whole numbers without decimals.
fn tick(v: f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

/// Returns the pixel centre of cell `c` of a map `w` cells wide.
fn centre(c: usize, w: usize, px: u32) -> (f32, f32) {
    let (x, y) = (c % w, c / w);
    ((x as f32 + 0.5) * px as f32, (y as f32 + 0.5) * px as f32)
}

/// Paints every cell of a `w x h` map in the colour `colour(c)` gives, as `px` squares.
fn cells(w: usize, h: usize, px: u32, colour: impl Fn(usize) -> Rgb<u8>) -> RgbImage {
    let mut img = RgbImage::new(w as u32 * px, h as u32 * px);
    for c in 0..w * h {
        let (x, y) = ((c % w) as u32, (c / w) as u32);
        crate::fill_rect(&mut img, x * px, y * px, px, px, colour(c));
    }
    img
}

/// Draws each robot as a disc in its colour with a dark rim, and returns the labels to frame with it.
fn robots(img: &mut RgbImage, positions: &[usize], w: usize, px: u32) -> Vec<Label> {
    let r = (px as f32 * 0.55).max(3.0);
    positions
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let (x, y) = centre(p, w, px);
            disc(img, x, y, r, DARK);
            disc(img, x, y, r - 1.5, robot_colour(i));
            Label {
                text: robot_label(i),
                at: (x, y),
            }
        })
        .collect()
}

/// Figure 3: the shared map at a moment, known free white, unknown grey, obstacles black, robots
/// labelled A, B, C..., with `marks`' links between robots in contact and crosses on failed robots.
pub fn snapshot(
    known: &Grid<Knowledge>,
    positions: &[usize],
    marks: &crate::Marks,
    px: u32,
    title: &str,
) -> RgbImage {
    let (w, h) = (known.width(), known.height());
    let mut img = cells(w, h, px, |c| match known[c] {
        Knowledge::Free => KNOWN_FREE,
        Knowledge::Unknown => UNKNOWN,
        Knowledge::Obstacle => OBSTACLE,
    });
    let centre = |c: usize| {
        let p = px as f32;
        (((c % w) as f32 + 0.5) * p, ((c / w) as f32 + 0.5) * p)
    };
    marks.draw_links(&mut img, positions, centre, (px as f32 * 0.15).max(1.0));
    let labels = robots(&mut img, positions, w, px);
    marks.draw_failed(&mut img, positions, centre, (px as f32 * 0.7).max(3.0));
    let mut keys = vec![
        (Some(KNOWN_FREE), "known free".to_string()),
        (Some(UNKNOWN), "unknown".to_string()),
        (Some(OBSTACLE), "obstacle".to_string()),
    ];
    if !marks.links.is_empty() {
        keys.push((Some(crate::LINK), "link (in contact)".to_string()));
    }
    if !marks.failed.is_empty() {
        keys.push((Some(crate::FAILED), "failed (crossed)".to_string()));
    }
    frame(&img, title, &Legend::Keys(keys), &labels)
}

/// Two pictures side by side, tops aligned, on white.
pub fn beside(left: &RgbImage, right: &RgbImage) -> RgbImage {
    let (lw, lh) = left.dimensions();
    let (rw, rh) = right.dimensions();
    let mut out = RgbImage::from_pixel(lw + rw, lh.max(rh), Rgb([255, 255, 255]));
    image::imageops::replace(&mut out, left, 0, 0);
    image::imageops::replace(&mut out, right, i64::from(lw), 0);
    out
}

/// Figures 4 and 5: a distance field (a Self-Map or an Others-Map) as a heat map, near dark blue to far
/// yellow, white contour lines every [`CONTOUR_STEP`] cells, obstacles and robots dark, unreached cells
/// grey. `label` names the field in the colour bar.
pub fn distance_map(
    field: &Grid<Dist>,
    known: &Grid<Knowledge>,
    positions: &[usize],
    px: u32,
    title: &str,
    label: &str,
) -> RgbImage {
    let (w, h) = (known.width(), known.height());
    let value = |c: usize| field[c].to_cells();
    let max = (0..field.len())
        .filter_map(value)
        .fold(0.0f64, f64::max)
        .max(1.0);
    let mut img = cells(w, h, px, |c| {
        if known[c] == Knowledge::Obstacle {
            DARK
        } else {
            match value(c) {
                Some(d) => colour_at(&VIRIDIS, d / max),
                None => UNREACHED,
            }
        }
    });
    // Contours: a line along every cell edge where the field crosses a multiple of the step.
    let band = |c: usize| value(c).map(|d| (d / CONTOUR_STEP).floor() as i64);
    for c in 0..w * h {
        let (x, y) = ((c % w) as u32, (c / w) as u32);
        let Some(here) = band(c) else { continue };
        if x + 1 < w as u32 && band(c + 1).is_some_and(|b| b != here) {
            crate::fill_rect(
                &mut img,
                (x + 1) * px - px.min(2) / 2,
                y * px,
                px.clamp(1, 2) / 2 + 1,
                px,
                CONTOUR,
            );
        }
        if y + 1 < h as u32 && band(c + w).is_some_and(|b| b != here) {
            crate::fill_rect(
                &mut img,
                x * px,
                (y + 1) * px - px.min(2) / 2,
                px,
                px.clamp(1, 2) / 2 + 1,
                CONTOUR,
            );
        }
    }
    let r = (px as f32 * 0.55).max(3.0);
    let labels = positions
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let (x, y) = centre(p, w, px);
            disc(&mut img, x, y, r, DARK);
            Label {
                text: robot_label(i),
                at: (x, y),
            }
        })
        .collect::<Vec<_>>();
    let legend = Legend::Bar {
        stops: &VIRIDIS,
        min: 0.0,
        max,
        label: format!(
            "{label} (cells); white contours every {CONTOUR_STEP} cells; obstacles and robots dark, grey: not reached"
        ),
        top: None,
    };
    frame(&img, title, &legend, &labels)
}

/// Figure 6: robot `i`'s candidate cells (conditions (1)-(3)) in white, every other cell dark,
/// obstacles black.
pub fn candidates(
    known: &Grid<Knowledge>,
    positions: &[usize],
    candidates: &[usize],
    px: u32,
    title: &str,
) -> RgbImage {
    let (w, h) = (known.width(), known.height());
    let mut is = vec![false; known.len()];
    for &c in candidates {
        is[c] = true;
    }
    let mut img = cells(w, h, px, |c| {
        if is[c] {
            CANDIDATE
        } else if known[c] == Knowledge::Obstacle {
            Rgb([0, 0, 0])
        } else {
            NOT_CANDIDATE
        }
    });
    let labels = robots(&mut img, positions, w, px);
    let keys = vec![
        (Some(CANDIDATE), "candidate: unknown, O ≥ S > 0".to_string()),
        (Some(NOT_CANDIDATE), "not a candidate".to_string()),
        (Some(Rgb([0, 0, 0])), "known obstacle".to_string()),
    ];
    frame(&img, title, &Legend::Keys(keys), &labels)
}

/// Figures 7-9: O - S over robot `i`'s candidates, brighter for larger (infinite gaps, where no other
/// robot reaches, brightest), other cells dark, and the chosen `target` ringed in the robot's colour.
pub fn gaps(
    known: &Grid<Knowledge>,
    positions: &[usize],
    i: usize,
    gap: impl Fn(usize) -> Option<f64>,
    target: Option<usize>,
    px: u32,
    title: &str,
) -> RgbImage {
    let (w, h) = (known.width(), known.height());
    let max = (0..known.len())
        .filter_map(&gap)
        .filter(|g| g.is_finite())
        .fold(0.0f64, f64::max)
        .max(1.0);
    let any_infinite = (0..known.len()).any(|c| gap(c).is_some_and(f64::is_infinite));
    let mut img = cells(w, h, px, |c| match gap(c) {
        Some(g) if g.is_infinite() => colour_at(&INFERNO, 1.0),
        // Candidates start a little above black, so that a zero gap still shows.
        Some(g) => colour_at(&INFERNO, 0.15 + 0.85 * g / max),
        None if known[c] == Knowledge::Obstacle => Rgb([0, 0, 0]),
        None => NOT_CANDIDATE,
    });
    let labels = robots(&mut img, positions, w, px);
    if let Some(t) = target {
        let (x, y) = centre(t, w, px);
        let r = (px as f32 * 1.1).max(6.0);
        let c = robot_colour(i);
        // A dark ring under the coloured one, so that it shows on bright and dark cells alike.
        for (width, colour) in [(5.0, DARK), (2.5, c)] {
            let steps = 48;
            for k in 0..steps {
                let a0 = k as f32 / steps as f32 * std::f32::consts::TAU;
                let a1 = (k + 1) as f32 / steps as f32 * std::f32::consts::TAU;
                thick_line(
                    &mut img,
                    (x + r * a0.cos(), y + r * a0.sin()),
                    (x + r * a1.cos(), y + r * a1.sin()),
                    width,
                    colour,
                );
            }
            let arm = width - 0.5;
            thick_line(&mut img, (x - r * 1.6, y), (x - r * 0.6, y), arm, colour);
            thick_line(&mut img, (x + r * 0.6, y), (x + r * 1.6, y), arm, colour);
            thick_line(&mut img, (x, y - r * 1.6), (x, y - r * 0.6), arm, colour);
            thick_line(&mut img, (x, y + r * 0.6), (x, y + r * 1.6), arm, colour);
        }
    }
    let legend = Legend::Bar {
        stops: &INFERNO,
        min: 0.0,
        max,
        label: "O - S (cells) over the candidates; ring: the target; grey: not a candidate".into(),
        top: any_infinite.then(|| "top: ∞ (no other robot reaches)".to_string()),
    };
    frame(&img, title, &legend, &labels)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn known() -> Grid<Knowledge> {
        let mut k = Grid::new(10, 6, Knowledge::Unknown);
        for c in 0..30 {
            k[c] = Knowledge::Free;
        }
        k[5] = Knowledge::Obstacle;
        k
    }

    /// The pixel of cell (x, y)'s centre inside a framed figure.
    fn at(img: &RgbImage, x: u32, y: u32, px: u32) -> Rgb<u8> {
        *img.get_pixel(MARGIN + x * px + px / 2, TITLE + y * px + px / 2)
    }

    #[test]
    fn labels_run_a_to_z_then_double() {
        let names: Vec<String> = [0, 1, 25, 26, 27, 51, 52]
            .iter()
            .map(|&i| robot_label(i))
            .collect();
        assert_eq!(names, ["A", "B", "Z", "AA", "AB", "AZ", "BA"]);
    }

    #[test]
    fn the_snapshot_has_its_colours_title_and_size() {
        let img = snapshot(&known(), &[12], &crate::Marks::default(), 20, "Snapshot");
        assert_eq!(img.width(), (2 * MARGIN + 200).max(460));
        assert_eq!(img.height(), TITLE + 120 + MARGIN + KEY_ROW + MARGIN);
        assert_eq!(at(&img, 0, 0, 20), KNOWN_FREE);
        assert_eq!(at(&img, 5, 0, 20), OBSTACLE);
        assert_eq!(at(&img, 0, 5, 20), UNKNOWN);
        assert_eq!(at(&img, 2, 1, 20), robot_colour(0));
        // The title is drawn: dark pixels in the band above the map.
        let dark = (0..img.width())
            .flat_map(|x| (0..TITLE).map(move |y| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0[0] < 100)
            .count();
        assert!(dark > 30);
    }

    #[test]
    fn heat_maps_go_from_dark_near_to_bright_far() {
        let k = known();
        let mut field = Grid::new(10, 6, Dist::UNREACHABLE);
        for c in 0..60 {
            if k[c] != Knowledge::Obstacle {
                field[c] = Dist::from_cells((c % 10) as f64);
            }
        }
        let img = distance_map(&field, &k, &[], 20, "Self-Map", "S");
        assert_eq!(at(&img, 0, 2, 20), colour_at(&VIRIDIS, 0.0));
        assert_eq!(at(&img, 9, 2, 20), colour_at(&VIRIDIS, 1.0));
        assert_eq!(at(&img, 5, 0, 20), DARK);
        // A contour between x = 4 and x = 5 (distance 5): white on the shared edge.
        assert_eq!(
            *img.get_pixel(MARGIN + 5 * 20, TITLE + 2 * 20 + 10),
            CONTOUR
        );
        assert!(img.width() >= 2 * MARGIN + 200 + BAR);
    }

    #[test]
    fn candidates_are_white_and_the_target_is_ringed() {
        let k = known();
        let cands = [40, 41, 50];
        let img = candidates(&k, &[2], &cands, 20, "Candidates");
        assert_eq!(at(&img, 0, 4, 20), CANDIDATE);
        assert_eq!(at(&img, 3, 4, 20), NOT_CANDIDATE);
        let gap = |c: usize| match c {
            40 => Some(0.0),
            41 => Some(3.0),
            50 => Some(f64::INFINITY),
            _ => None,
        };
        let img = gaps(&k, &[2], 0, gap, Some(41), 20, "Gaps");
        let bright = |p: Rgb<u8>| p.0.iter().map(|&v| v as u32).sum::<u32>();
        assert!(
            bright(at(&img, 1, 4, 20)) > bright(at(&img, 0, 4, 20)),
            "larger is brighter"
        );
        assert_eq!(
            at(&img, 0, 5, 20),
            colour_at(&INFERNO, 1.0),
            "infinite is brightest"
        );
        assert_eq!(at(&img, 3, 3, 20), NOT_CANDIDATE);
        // The ring of radius 22 px round cell (1, 4)'s centre, in robot A's colour.
        let (cx, cy) = (MARGIN + 30, TITLE + 90);
        assert_eq!(*img.get_pixel(cx + 22, cy), robot_colour(0));
    }
}
