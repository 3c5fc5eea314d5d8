//! Text in bitmaps, drawn glyph by glyph with each glyph's left side bearing. plotters' own bitmap text
//! (0.3, with `ab_glyph`) places each glyph's outline at its pen position without the bearing, so narrow
//! glyphs crowd their left neighbour and leave a gap on their right ("effi ciency", "cham ber").
//! [`Glyphs`] wraps a bitmap backend and draws text itself, in the bundled font, at the same size,
//! anchor, rotation and colour; everything else goes to the backend it wraps.

use ab_glyph::{Font, FontRef, ScaleFont};
use plotters_backend::{
    text_anchor::{HPos, VPos},
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};
use std::sync::OnceLock;

/// The bundled font, parsed once.
fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| {
        FontRef::try_from_slice(include_bytes!("../fonts/DejaVuSans.ttf"))
            .expect("the bundled font is valid")
    })
}

/// A bitmap backend whose text is drawn with side bearings.
pub struct Glyphs<B>(pub B);

impl<B: DrawingBackend> DrawingBackend for Glyphs<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.blit_bitmap(pos, size, src)
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        // Placed as plotters places its text: the layout box, anchored, then rotated about `pos`.
        let ((min_x, min_y), (max_x, max_y)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let transform = style.transform();
        let (w, h) = self.get_size();
        let size = style.size() as f32;
        let scaled = font().as_scaled(size);
        let mut pen = 0f32;
        let mut previous = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                pen += scaled.kern(p, id);
            }
            previous = Some(id);
            if let Some(outline) = scaled.outline_glyph(scaled.scaled_glyph(c)) {
                let bounds = outline.px_bounds();
                let x0 = (pen + bounds.min.x).round() as i32;
                let y0 = (size / 2.0 + bounds.min.y) as i32;
                let mut pixels = Vec::new();
                outline
                    .draw(|x, y, coverage| pixels.push((x as i32 + x0, y as i32 + y0, coverage)));
                for (x, y, coverage) in pixels {
                    let (x, y) = transform.transform(x + dx - min_x, y + dy - min_y);
                    let (x, y) = (pos.0 + x, pos.1 + y);
                    if x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h {
                        let shade = BackendColor {
                            alpha: color.alpha * coverage as f64,
                            rgb: color.rgb,
                        };
                        self.0.draw_pixel((x, y), shade)?;
                    }
                }
            }
            pen += scaled.h_advance(id);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::Glyphs;
    use plotters::prelude::*;

    /// The columns of ink runs of `text` drawn at `size`: (first, last) column of each run.
    fn ink_runs(text: &str, size: f64) -> Vec<(u32, u32)> {
        crate::charts::register_font();
        let (w, h) = (400u32, 80u32);
        let mut buffer = vec![255u8; (w * h * 3) as usize];
        {
            let root = Glyphs(BitMapBackend::with_buffer(&mut buffer, (w, h))).into_drawing_area();
            let style = ("sans-serif", size).into_font().color(&BLACK);
            root.draw_text(text, &style, (10, 10)).unwrap();
            root.present().unwrap();
        }
        let inked = |x: u32| (0..h).any(|y| buffer[((y * w + x) * 3) as usize] < 128);
        let mut runs: Vec<(u32, u32)> = Vec::new();
        for x in 0..w {
            if inked(x) {
                match runs.last_mut() {
                    Some(run) if run.1 + 1 == x => run.1 = x,
                    _ => runs.push((x, x)),
                }
            }
        }
        runs
    }

    #[test]
    fn a_glyph_starts_after_its_left_side_bearing() {
        use ab_glyph::{Font, ScaleFont};
        // DejaVu Sans's "l" has a bearing of several pixels at 48 px: its ink starts that far right of
        // the pen, which is where the text is placed (column 10).
        let scaled = super::font().as_scaled(48.0);
        let bearing = scaled.h_side_bearing(scaled.glyph_id('l'));
        assert!(bearing >= 3.0, "{bearing}");
        let runs = ink_runs("l", 48.0);
        let start = runs[0].0 as f32 - 10.0;
        assert!(
            (start - bearing).abs() <= 1.0,
            "ink from {start}, bearing {bearing}"
        );
        // And the gaps of "lll" are equal: each glyph keeps its advance.
        let runs = ink_runs("lll", 48.0);
        let gaps: Vec<u32> = runs.windows(2).map(|p| p[1].0 - p[0].1).collect();
        assert!(gaps[0].abs_diff(gaps[1]) <= 1, "{gaps:?}");
    }
}
