//! Animated GIFs of runs: what the swarm knows, where each robot is heading, and its recent trail.
//!
//! An [`Animation`] is fed the world after every step ([`Animation::observe`]) and keeps one frame every
//! `every` steps, each compressed as soon as it is drawn. When the frames would make a file larger than
//! the byte budget, every other frame is dropped and `every` doubles, so a run of any length gives a
//! file under the budget. A moment that shows nothing new (no robot moved or turned, no cell became
//! known, the same links and failures) adds no frame: a run that stalls ends at its last change, whose
//! caption says until which step nothing changed. [`Animation::finish`] adds the last moment, held for
//! at least a second, and returns the GIF's bytes. Maps larger than `max_side` pixels at one pixel per cell are drawn smaller,
//! each pixel showing the cell under its centre.

use crate::{robot_colour, thick_line, Marks, FAILED, FREE, LINK, OBSTACLE};
use image::{Rgb, RgbImage};
use plotters::prelude::*;
use std::collections::{HashMap, VecDeque};
use swarmex_grid::{Grid, Knowledge};

/// Cells not sensed yet.
pub const UNKNOWN: Rgb<u8> = Rgb([172, 172, 184]);
/// How many of its last cells each robot's trail shows.
pub const TRAIL: usize = 16;
/// The height of the caption band above the map, in pixels.
const CAPTION: u32 = 22;

/// How an animation is drawn and how large it may grow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnimationOptions {
    /// Frames per second.
    pub fps: u32,
    /// Keep one frame every this many steps (at least; doubled when the budget demands).
    pub every: u64,
    /// The longest side of the map in pixels, at most.
    pub max_side: u32,
    /// Pixels per cell when the map fits `max_side` [default: 700 / the longer side, from 1 to 10: a
    /// 50 x 50 map at 500 px, a 256 x 256 one at 512].
    pub cell_px: Option<u32>,
    /// The largest file, in bytes.
    pub max_bytes: usize,
}

impl Default for AnimationOptions {
    fn default() -> Self {
        AnimationOptions {
            fps: 10,
            every: 1,
            max_side: 800,
            cell_px: None,
            max_bytes: 20 << 20,
        }
    }
}

/// A finished animation.
#[derive(Clone, Debug)]
pub struct Gif {
    /// The GIF file's bytes.
    pub bytes: Vec<u8>,
    /// Its number of frames.
    pub frames: usize,
    /// The stride it ended with: one frame every this many steps (and the last).
    pub every: u64,
    /// When the run ended on moments that showed nothing new: the step of the last change and the last
    /// step observed.
    pub unchanged: Option<(u64, u64)>,
}

/// An animation being recorded. See the module documentation.
pub struct Animation {
    options: AnimationOptions,
    /// Pixels per cell (below 1 on large maps).
    scale: f32,
    width: u32,
    height: u32,
    palette: Vec<Rgb<u8>>,
    /// Each colour met so far and its palette entry (the nearest, for anti-aliased text).
    lookup: HashMap<Rgb<u8>, u8>,
    frames: Vec<(u64, gif::Frame<'static>)>,
    bytes: usize,
    every: u64,
    trails: Vec<VecDeque<usize>>,
    /// The last moment that showed something new.
    last: Option<Moment>,
    /// The last step observed, when it showed nothing new since `last`.
    unchanged_until: Option<u64>,
    /// The map's size in cells.
    grid: (usize, usize),
}

/// What one frame shows.
#[derive(Clone)]
struct Moment {
    step: u64,
    known: Grid<Knowledge>,
    positions: Vec<usize>,
    targets: Vec<Option<usize>>,
    trails: Vec<VecDeque<usize>>,
    known_share: f64,
    marks: Marks,
}

impl Animation {
    /// Starts an animation of a `grid_width` x `grid_height` map.
    pub fn new(grid_width: usize, grid_height: usize, options: AnimationOptions) -> Self {
        let side = grid_width.max(grid_height).max(1) as f32;
        let wanted = options
            .cell_px
            .unwrap_or_else(|| (700 / grid_width.max(grid_height).max(1)).clamp(1, 10) as u32)
            .max(1) as f32;
        let scale = wanted.min(options.max_side.max(16) as f32 / side);
        let width = ((grid_width as f32 * scale).ceil() as u32).max(1);
        let height = ((grid_height as f32 * scale).ceil() as u32).max(1) + CAPTION;
        let mut palette = vec![UNKNOWN, FREE, OBSTACLE, Rgb([0, 0, 0]), LINK, FAILED];
        // Greys for the caption's anti-aliased text.
        palette.extend((1..8).map(|k| Rgb([k * 32, k * 32, k * 32])));
        for i in 0..30 {
            palette.push(robot_colour(i));
            palette.push(trail_colour(i));
        }
        let lookup = palette
            .iter()
            .enumerate()
            .map(|(i, &c)| (c, i as u8))
            .collect();
        Animation {
            every: options.every.max(1),
            options,
            scale,
            width,
            height,
            palette,
            lookup,
            frames: Vec::new(),
            bytes: 0,
            trails: Vec::new(),
            last: None,
            unchanged_until: None,
            grid: (grid_width, grid_height),
        }
    }

    /// The map's size in cells (what every moment observed must have).
    pub fn grid_size(&self) -> (usize, usize) {
        self.grid
    }

    /// Returns the size of each frame in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Returns the number of frames kept so far.
    pub fn frames(&self) -> usize {
        self.frames.len()
    }

    /// Returns the current stride: one frame every this many steps.
    pub fn every(&self) -> u64 {
        self.every
    }

    /// Notes the world after `step` steps: the shared map, each robot's cell and target, the known
    /// share of the cells to explore, and the links and failed robots to mark; keeps a frame when `step`
    /// falls on the stride.
    pub fn observe(
        &mut self,
        step: u64,
        known: &Grid<Knowledge>,
        positions: &[usize],
        targets: &[Option<usize>],
        known_share: f64,
        marks: &Marks,
    ) {
        let same = self.last.as_ref().is_some_and(|l| {
            l.positions == positions
                && l.targets == targets
                && l.known_share == known_share
                && l.marks == *marks
                && l.known == *known
        });
        if same {
            self.unchanged_until = Some(step);
            return;
        }
        self.unchanged_until = None;
        self.trails.resize_with(positions.len(), VecDeque::new);
        for (trail, &p) in self.trails.iter_mut().zip(positions) {
            if trail.back() != Some(&p) {
                trail.push_back(p);
                if trail.len() > TRAIL {
                    trail.pop_front();
                }
            }
        }
        let moment = Moment {
            step,
            known: known.clone(),
            positions: positions.to_vec(),
            targets: targets.to_vec(),
            trails: self.trails.clone(),
            known_share,
            marks: marks.clone(),
        };
        if step.is_multiple_of(self.every) {
            let frame = self.frame(&moment);
            self.bytes += frame.buffer.len();
            self.frames.push((step, frame));
            while self.bytes > self.budget() && self.frames.len() > 1 {
                self.every *= 2;
                let every = self.every;
                self.frames.retain(|(s, _)| s % every == 0);
                self.bytes = self.frames.iter().map(|(_, f)| f.buffer.len()).sum();
            }
        }
        self.last = Some(moment);
    }

    /// The bytes the kept frames may take: the file's budget, less room for the last frame and headers.
    fn budget(&self) -> usize {
        let frame = (self.width * self.height) as usize;
        self.options.max_bytes.saturating_sub(frame + 4096)
    }

    /// Ends the animation with the last moment observed, held for at least a second, and returns the GIF.
    pub fn finish(mut self) -> Result<Gif, gif::EncodingError> {
        let unchanged = self.unchanged_until.zip(self.last.as_ref().map(|l| l.step));
        let unchanged = unchanged.map(|(until, since)| (since, until));
        if let Some(last) = self.last.take() {
            if self.frames.last().map(|(s, _)| *s) != Some(last.step) || unchanged.is_some() {
                let frame = self.frame_until(&last, unchanged.map(|(_, until)| until));
                match self.frames.last_mut() {
                    Some((s, f)) if *s == last.step => *f = frame,
                    _ => self.frames.push((last.step, frame)),
                }
            }
        }
        let delay = (100 / self.options.fps.clamp(1, 100)) as u16;
        let mut flat = Vec::with_capacity(self.palette.len() * 3);
        for c in &self.palette {
            flat.extend_from_slice(&c.0);
        }
        let mut out = Vec::new();
        {
            let mut encoder =
                gif::Encoder::new(&mut out, self.width as u16, self.height as u16, &flat)?;
            encoder.set_repeat(gif::Repeat::Infinite)?;
            let count = self.frames.len();
            for (k, (_, frame)) in self.frames.iter_mut().enumerate() {
                frame.delay = if k + 1 == count {
                    delay.max(100)
                } else {
                    delay
                };
                encoder.write_lzw_pre_encoded_frame(frame)?;
            }
        }
        Ok(Gif {
            bytes: out,
            frames: self.frames.len(),
            every: self.every,
            unchanged,
        })
    }

    /// Draws a moment and returns it as a compressed indexed frame.
    fn frame(&mut self, m: &Moment) -> gif::Frame<'static> {
        self.frame_until(m, None)
    }

    /// Draws a moment, captioned as unchanged until step `until` when given, as a compressed frame.
    fn frame_until(&mut self, m: &Moment, until: Option<u64>) -> gif::Frame<'static> {
        let img = self.draw(m, until);
        let mut pixels = Vec::with_capacity((self.width * self.height) as usize);
        let mut last = (FREE, 1u8);
        for p in img.pixels() {
            if *p != last.0 {
                let i = match self.lookup.get(p) {
                    Some(&i) => i,
                    None => {
                        let i = self.nearest(*p);
                        self.lookup.insert(*p, i);
                        i
                    }
                };
                last = (*p, i);
            }
            pixels.push(last.1);
        }
        let mut frame =
            gif::Frame::from_indexed_pixels(self.width as u16, self.height as u16, pixels, None);
        frame.make_lzw_pre_encoded();
        frame
    }

    fn nearest(&self, c: Rgb<u8>) -> u8 {
        let d = |p: &Rgb<u8>| {
            (0..3)
                .map(|k| (p.0[k] as i32 - c.0[k] as i32).pow(2))
                .sum::<i32>()
        };
        (0..self.palette.len())
            .min_by_key(|&i| d(&self.palette[i]))
            .unwrap_or(0) as u8
    }

    /// Draws a moment in full colour: the caption, the map, trails, targets and robots.
    fn draw(&self, m: &Moment, until: Option<u64>) -> RgbImage {
        let (w, h) = (self.width, self.height);
        let mut img = RgbImage::from_pixel(w, h, FREE);
        let known = &m.known;
        let (gw, gh) = (known.width(), known.height());
        for py in 0..h - CAPTION {
            let cy = ((py as f32 + 0.5) / self.scale) as usize;
            for px in 0..w {
                let cx = ((px as f32 + 0.5) / self.scale) as usize;
                let colour = match known[known.index(cx.min(gw - 1), cy.min(gh - 1))] {
                    Knowledge::Unknown => UNKNOWN,
                    Knowledge::Free => FREE,
                    Knowledge::Obstacle => OBSTACLE,
                };
                img.put_pixel(px, py + CAPTION, colour);
            }
        }
        let s = self.scale;
        let centre = |c: usize| {
            let (x, y) = known.xy(c);
            ((x as f32 + 0.5) * s, (y as f32 + 0.5) * s + CAPTION as f32)
        };
        let line = (0.25 * s).max(1.0);
        for (i, trail) in m.trails.iter().enumerate() {
            let colour = trail_colour(i);
            for pair in trail.iter().zip(trail.iter().skip(1)) {
                thick_line(&mut img, centre(*pair.0), centre(*pair.1), line, colour);
            }
        }
        m.marks
            .draw_views(&mut img, &m.positions, centre, s, trail_colour);
        m.marks
            .draw_links(&mut img, &m.positions, centre, (0.15 * s).max(1.0));
        let half = (0.45 * s).max(3.0);
        for (i, target) in m.targets.iter().enumerate() {
            if let Some(t) = *target {
                let (x, y) = centre(t);
                let colour = robot_colour(i);
                let corners = [
                    (x - half, y - half),
                    (x + half, y - half),
                    (x + half, y + half),
                    (x - half, y + half),
                ];
                for k in 0..4 {
                    thick_line(
                        &mut img,
                        corners[k],
                        corners[(k + 1) % 4],
                        line.max(1.5),
                        colour,
                    );
                }
            }
        }
        let r = (0.5 * s).max(3.0);
        for (i, &p) in m.positions.iter().enumerate() {
            let (x, y) = centre(p);
            crate::draw_robot(&mut img, x, y, r, m.marks.kind(i), robot_colour(i));
        }
        m.marks.draw_failed(&mut img, &m.positions, centre, r + 1.0);
        self.caption(&mut img, m, until);
        img
    }

    /// Writes "step N · K% known" into the band above the map; for a moment unchanged until a later step,
    /// says so instead of the key.
    fn caption(&self, img: &mut RgbImage, m: &Moment, until: Option<u64>) {
        crate::charts::register_font();
        let (w, h) = img.dimensions();
        let mut text = match until {
            Some(until) => format!(
                "step {} · {:.0}% known · nothing changed until the end, step {until}",
                m.step,
                100.0 * m.known_share
            ),
            None => format!(
                "step {} · {:.0}% known · {} robots, {}squares: targets",
                m.step,
                100.0 * m.known_share,
                m.positions.len(),
                if m.marks.kind_names.is_empty() {
                    ""
                } else {
                    "hollow "
                }
            ),
        };
        if !m.marks.failed.is_empty() {
            text += &format!(", {} failed (crossed)", m.marks.failed.len());
        }
        if !m.marks.links.is_empty() {
            text += ", lines: links";
        }
        if !m.marks.kind_names.is_empty() {
            text += &format!(" · {}", m.marks.kinds_legend());
        }
        let buffer: &mut [u8] = img.as_mut();
        let root =
            crate::text::Glyphs(BitMapBackend::with_buffer(buffer, (w, h))).into_drawing_area();
        let size = crate::fitting_font_size(&text, w.saturating_sub(12), 15, 8);
        let style = ("sans-serif", size).into_font().color(&BLACK);
        // Drawing into memory cannot fail, and a caption that did not fit would only be clipped.
        let _ = root.draw_text(&text, &style, (6, 3));
        let _ = root.present();
    }
}

/// Robot `i`'s trail: its colour, half way to white.
pub fn trail_colour(i: usize) -> Rgb<u8> {
    let Rgb(c) = robot_colour(i);
    Rgb(c.map(|v| ((v as u16 + 255) / 2) as u8))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world(w: usize, h: usize) -> Grid<Knowledge> {
        let mut known = Grid::new(w, h, Knowledge::Unknown);
        for c in 0..w {
            known[c] = Knowledge::Free;
        }
        let corner = known.index(w - 1, 0);
        known[corner] = Knowledge::Obstacle;
        known
    }

    fn decode(bytes: &[u8]) -> Vec<(u16, Vec<u8>, Vec<u8>)> {
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options.read_info(bytes).unwrap();
        let mut frames = Vec::new();
        while let Some(f) = decoder.read_next_frame().unwrap() {
            frames.push((f.delay, f.buffer.to_vec(), Vec::new()));
        }
        frames
    }

    #[test]
    fn a_run_of_steps_decodes_to_its_frames_and_the_last_one_holds() {
        let known = world(20, 10);
        let opts = AnimationOptions {
            every: 3,
            cell_px: Some(10),
            ..AnimationOptions::default()
        };
        let mut a = Animation::new(20, 10, opts);
        assert_eq!(a.size(), (200, 100 + CAPTION));
        for step in 0..=10u64 {
            a.observe(
                step,
                &known,
                &[step as usize],
                &[Some(15)],
                0.5,
                &Marks::default(),
            );
        }
        // Steps 0, 3, 6, 9 and the last, 10.
        let gif = a.finish().unwrap();
        assert_eq!(gif.frames, 5);
        let frames = decode(&gif.bytes);
        assert_eq!(frames.len(), 5);
        assert!(frames[..4].iter().all(|f| f.0 == 10), "10 fps");
        assert_eq!(frames[4].0, 100, "the last frame holds a second");
        // In the last frame: a known free cell is white, the obstacle dark, an unknown cell grey, and
        // robot 0 (at cell 10) wears its colour.
        let rgba = &frames[4].1;
        let at = |x: u32, y: u32| {
            let i = 4 * ((y + CAPTION) * 200 + x) as usize;
            Rgb([rgba[i], rgba[i + 1], rgba[i + 2]])
        };
        assert_eq!(at(125, 5), FREE);
        assert_eq!(at(195, 5), OBSTACLE);
        assert_eq!(at(15, 55), UNKNOWN);
        assert_eq!(at(105, 5), robot_colour(0));
    }

    #[test]
    fn a_tight_budget_thins_the_frames_and_keeps_the_file_under_it() {
        let known = world(40, 40);
        let opts = AnimationOptions {
            max_bytes: 300_000,
            cell_px: Some(8),
            ..AnimationOptions::default()
        };
        let mut a = Animation::new(40, 40, opts);
        let mut k = known.clone();
        for step in 0..400u64 {
            // Something changes every step, so that frames differ.
            k[40 + (step as usize * 7) % 1500] = Knowledge::Free;
            a.observe(
                step,
                &k,
                &[(step as usize) % 40],
                &[None],
                0.1,
                &Marks::default(),
            );
        }
        assert!(a.every() > 1, "frames were thinned");
        let every = a.every();
        let kept = a.frames();
        let bytes = a.finish().unwrap().bytes;
        assert!(bytes.len() <= 300_000, "{} bytes", bytes.len());
        assert_eq!(
            decode(&bytes).len(),
            kept + 1,
            "the kept frames and the last"
        );
        assert!(
            kept as u64 >= 400 / every - 1,
            "{kept} frames at every {every}"
        );
    }

    #[test]
    fn large_maps_are_drawn_within_the_side_limit() {
        let a = Animation::new(2000, 1000, AnimationOptions::default());
        assert_eq!(a.size(), (800, 400 + CAPTION));
    }

    #[test]
    fn frames_mark_links_and_failed_robots() {
        let known = Grid::new(20, 10, Knowledge::Free);
        let draw = |marks: &Marks| {
            let mut a = Animation::new(20, 10, AnimationOptions::default());
            a.observe(0, &known, &[22, 37], &[None, None], 0.5, marks);
            let m = a.last.clone().unwrap();
            a.draw(&m, None)
        };
        let count = |img: &RgbImage, c: Rgb<u8>| img.pixels().filter(|p| **p == c).count();
        let plain = draw(&Marks::default());
        let marked = draw(&Marks {
            links: vec![(0, 1)],
            failed: vec![1],
            base: None,
            ..Marks::default()
        });
        assert_eq!(count(&plain, LINK) + count(&plain, FAILED), 0);
        assert!(count(&marked, LINK) > 20, "a line between the two robots");
        assert!(count(&marked, FAILED) > 10, "a cross on robot 1");
        // A base station: node 2 of a team of two, on cell 150; its link ends there.
        let based = draw(&Marks {
            links: vec![(0, 2)],
            failed: vec![],
            base: Some(150),
            ..Marks::default()
        });
        let only_link = draw(&Marks {
            links: vec![(0, 2)],
            failed: vec![],
            base: None,
            ..Marks::default()
        });
        assert_eq!(count(&only_link, LINK), 0, "no base, no end to draw to");
        assert!(count(&based, LINK) > 40, "the link and the base's square");
    }
}
