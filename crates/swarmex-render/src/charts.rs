//! Line charts (efficiency against team size, and the like) as SVG and PNG, with plotters.

use image::RgbImage;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::Once;

/// One line of a chart.
#[derive(Clone, Debug)]
pub struct Series {
    /// The legend entry.
    pub label: String,
    /// Its colour index into [`crate::PALETTE`].
    pub colour: usize,
    /// Dashed instead of solid.
    pub dashed: bool,
    /// `(x, y, half-width of the 95% interval)`; a `NaN` interval draws no bar.
    pub points: Vec<(f64, f64, f64)>,
}

/// A shaded band between two curves, such as the 5th-95th percentile range of a family of maps.
#[derive(Clone, Debug)]
pub struct Band {
    /// The legend entry.
    pub label: String,
    /// Its colour index into [`crate::PALETTE`] (drawn light).
    pub colour: usize,
    /// `(x, low, high)`, in increasing x.
    pub points: Vec<(f64, f64, f64)>,
}

/// One panel: axes, lines, bands, an optional horizontal reference line.
#[derive(Clone, Debug)]
pub struct Chart {
    /// The title above the panel.
    pub title: String,
    /// The x axis label.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Shaded bands, drawn beneath the lines.
    pub bands: Vec<Band>,
    /// A dashed grey line at this height, labelled, e.g. 100%.
    pub reference: Option<(f64, String)>,
    /// Where the panel shows its legend, if it does (panels that share lines may leave it to one).
    pub legend: Option<Corner>,
    /// A logarithmic x axis. Points at x <= 0 are left out.
    pub log_x: bool,
    /// Names for x = 0, 1, ...: a category axis (an option's values, `inf` among them) spanning all
    /// of them, whatever points the lines have.
    pub x_ticks: Option<Vec<String>>,
    /// The y axis' range, where several panels should share one; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// A logarithmic y axis, for measures that span orders of magnitude (steps of a random walk beside
    /// a planner's). Values at or below zero are left out, and intervals cut at the axis.
    pub log_y: bool,
}

/// A corner of a panel, for its legend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    /// Lower left: free when lines fall from a common start (efficiencies).
    LowerLeft,
    /// Lower right: free when lines rise and level off (coverage).
    LowerRight,
}

static FONT: Once = Once::new();

/// Registers the bundled DejaVu Sans as plotters' sans-serif face (once per process), so that text renders
/// the same everywhere without system fonts.
pub(crate) fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../fonts/DejaVuSans.ttf");
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
            .unwrap_or_else(|_| panic!("the bundled font is valid"));
    });
}

/// Renders the panels as an SVG document, `columns` to a row (rows fill from the top).
pub fn svg(panels: &[Chart], columns: usize, width: u32, height: u32) -> String {
    register_font();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        draw(&root, panels, columns).expect("drawing into a string");
    }
    out
}

/// Renders the panels as an image, `columns` to a row (rows fill from the top).
pub fn png(panels: &[Chart], columns: usize, width: u32, height: u32) -> RgbImage {
    register_font();
    let mut buffer = vec![0u8; (width * height * 3) as usize];
    {
        let root = crate::text::Glyphs(BitMapBackend::with_buffer(&mut buffer, (width, height)))
            .into_drawing_area();
        draw(&root, panels, columns).expect("drawing into memory");
    }
    RgbImage::from_raw(width, height, buffer).expect("the buffer has width x height pixels")
}

fn colour(i: usize) -> RGBColor {
    let image::Rgb([r, g, b]) = crate::robot_colour(i);
    RGBColor(r, g, b)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[Chart],
    columns: usize,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let areas = root.split_evenly((rows, columns));
    for (area, chart) in areas.iter().zip(panels) {
        let xs = chart
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .chain(
                chart
                    .bands
                    .iter()
                    .flat_map(|b| b.points.iter().map(|p| p.0)),
            )
            .filter(|&x| !chart.log_x || x > 0.0);
        let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        let (x0, x1) = match (x0.is_finite(), chart.log_x) {
            _ if chart.x_ticks.is_some() => {
                let k = chart.x_ticks.as_ref().map_or(1, Vec::len).max(1);
                (-0.5, k as f64 - 0.5)
            }
            (false, false) => (0.0, 1.0),
            (false, true) => (1.0, 10.0),
            // Whole numbers (team sizes, widths) get half a unit each side; fractions a share of the span.
            (true, false) if whole_x(chart) || x1 == x0 => (x0 - 0.5, x1 + 0.5),
            (true, false) => (x0 - 0.08 * (x1 - x0), x1 + 0.08 * (x1 - x0)),
            (true, true) => (x0 / 1.2, x1 * 1.2),
        };
        let (y0, y1) = if let Some(range) = chart.y_range {
            range
        } else if chart.log_y {
            let positive = chart
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .chain(chart.reference.iter().map(|r| r.0))
                .filter(|&y| y > 0.0);
            let (lo, hi) = positive.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                (a.min(y), b.max(y))
            });
            if lo.is_finite() {
                (lo / 1.5, hi * 1.5)
            } else {
                (1.0, 10.0)
            }
        } else {
            let ys = chart
                .series
                .iter()
                .flat_map(|s| {
                    s.points
                        .iter()
                        .flat_map(|p| [p.1 - nan0(p.2), p.1 + nan0(p.2)])
                })
                .chain(
                    chart
                        .bands
                        .iter()
                        .flat_map(|b| b.points.iter().flat_map(|p| [p.1, p.2])),
                )
                .chain(chart.reference.iter().map(|r| r.0));
            let (y0, y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                (a.min(y), b.max(y))
            });
            if y0.is_finite() {
                let pad = ((y1 - y0) * 0.08).max(chart_pad(y1 - y0));
                ((y0 - pad).max(0.0), y1 + pad)
            } else {
                (0.0, 1.0)
            }
        };
        let mut builder = ChartBuilder::on(area);
        builder
            .caption(&chart.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(64);
        let floor = if chart.log_y { y0 } else { f64::NEG_INFINITY };
        // The plot's size inside the panel: less the label areas and margins set above.
        let (pw, ph) = area.dim_in_pixel();
        let plot = (
            pw.saturating_sub(64 + 24).max(1),
            ph.saturating_sub(40 + 24 + 30).max(1),
        );
        let view = View {
            x: (x0, x1),
            floor,
            x_floor: if chart.log_x { 0.0 } else { f64::NEG_INFINITY },
            legend: legend_corner(chart, (x0, x1), (y0, y1), plot),
        };
        // Log axes get their own ticks: plotters' own give one label, or none, on a range within a decade;
        // as many as the axis has room for without their labels meeting.
        let log = |a: f64, b: f64, pixels: u32| {
            let (major, light) = log_ticks(a, b, pixels);
            (a..b)
                .log_scale()
                .with_key_points(major)
                .with_light_points(light)
        };
        match (chart.log_x, chart.log_y) {
            (false, false) => plot_panel(builder.build_cartesian_2d(x0..x1, y0..y1)?, chart, view)?,
            (false, true) => plot_panel(
                builder.build_cartesian_2d(x0..x1, log(y0, y1, plot.1))?,
                chart,
                view,
            )?,
            (true, false) => plot_panel(
                builder.build_cartesian_2d(log(x0, x1, plot.0), y0..y1)?,
                chart,
                view,
            )?,
            (true, true) => plot_panel(
                builder.build_cartesian_2d(log(x0, x1, plot.0), log(y0, y1, plot.1))?,
                chart,
                view,
            )?,
        }
    }
    root.present()
}

/// What `plot_panel` needs to know of a panel's axes.
#[derive(Clone)]
struct View {
    /// The x range.
    x: (f64, f64),
    /// Values at or below this are left out and intervals cut to it (a log axis has no zero).
    floor: f64,
    /// Points at or below this x are left out.
    x_floor: f64,
    /// Where the legend goes.
    legend: SeriesLabelPosition,
}

/// The smallest padding of a linear y axis: 1 for spans of a few units or more, less for fractions.
fn chart_pad(span: f64) -> f64 {
    if span >= 5.0 {
        1.0
    } else {
        (span * 0.08).max(0.01)
    }
}

/// Draws one panel's mesh, reference line, lines, points, error bars and legend on `ctx`, whatever
/// its axes.
fn plot_panel<'a, DB, X, Y>(
    mut ctx: ChartContext<'a, DB, Cartesian2d<X, Y>>,
    chart: &Chart,
    view: View,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let (x0, x1) = view.x;
    let floor = view.floor;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .x_labels(12)
        .x_label_formatter(&|&x| {
            if let Some(ticks) = &chart.x_ticks {
                let i = x.round();
                if (x - i).abs() < 1e-9 && i >= 0.0 {
                    ticks.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            } else if (x - x.round()).abs() < 1e-9 {
                format!("{:.0}", x + 0.0)
            } else if chart.log_x || !whole_x(chart) {
                number(x)
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|&y| number(y))
        .light_line_style(RGBColor(235, 235, 235))
        .label_style(("sans-serif", 13))
        .draw()?;
    if let Some((y, label)) = &chart.reference {
        let grey = RGBColor(120, 120, 120);
        ctx.draw_series(DashedLineSeries::new(
            vec![(x0, *y), (x1, *y)],
            6,
            4,
            grey.stroke_width(1),
        ))?
        .label(label.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], grey.stroke_width(1)));
    }
    for b in &chart.bands {
        let c = colour(b.colour);
        let outline: Vec<(f64, f64)> = b
            .points
            .iter()
            .filter(|p| p.0 > view.x_floor)
            .map(|p| (p.0, p.2.max(floor)))
            .chain(
                b.points
                    .iter()
                    .rev()
                    .filter(|p| p.0 > view.x_floor)
                    .map(|p| (p.0, p.1.max(floor))),
            )
            .collect();
        ctx.draw_series(std::iter::once(Polygon::new(outline, c.mix(0.18).filled())))?
            .label(b.label.clone())
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 5), (x + 18, y + 5)], c.mix(0.18).filled())
            });
    }
    for s in &chart.series {
        let c = colour(s.colour);
        let style = c.stroke_width(2);
        let points: Vec<(f64, f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.1 > floor && p.0 > view.x_floor)
            .collect();
        let line: Vec<(f64, f64)> = points.iter().map(|p| (p.0, p.1)).collect();
        let drawn = if s.dashed {
            ctx.draw_series(DashedLineSeries::new(line, 8, 4, style))?
        } else {
            ctx.draw_series(LineSeries::new(line, style))?
        };
        drawn
            .label(s.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        // Markers show where the measured points are; a dense curve is its own marker.
        if points.len() <= 40 {
            ctx.draw_series(
                points
                    .iter()
                    .map(|&(x, y, _)| Circle::new((x, y), 3, c.filled())),
            )?;
        }
        ctx.draw_series(points.iter().filter(|p| p.2.is_finite() && p.2 > 0.0).map(
            |&(x, y, e)| {
                let low = (y - e).max(floor);
                ErrorBar::new_vertical(x, low, y, y + e, c.stroke_width(1), 6)
            },
        ))?;
    }
    if chart.legend.is_some() {
        ctx.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .label_font(("sans-serif", 13))
            .position(view.legend)
            .draw()?;
    }
    Ok(())
}

/// The corner of a panel whose legend box covers the fewest drawn points (lines sampled between their
/// points), the chart's own corner first on a tie; `plot` is the plot's size in pixels.
fn legend_corner(
    chart: &Chart,
    x: (f64, f64),
    y: (f64, f64),
    plot: (u32, u32),
) -> SeriesLabelPosition {
    let preferred_left = matches!(chart.legend, Some(Corner::LowerLeft) | None);
    let scale = |v: f64, (a, b): (f64, f64), log: bool| match log {
        true if v > 0.0 => (v.ln() - a.ln()) / (b.ln() - a.ln()),
        true => f64::NAN,
        false => (v - a) / (b - a),
    };
    let mut points = Vec::new();
    for s in &chart.series {
        let at: Vec<(f64, f64)> = s
            .points
            .iter()
            .map(|p| (scale(p.0, x, chart.log_x), scale(p.1, y, chart.log_y)))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        for pair in at.windows(2) {
            for k in 0..8 {
                let t = k as f64 / 8.0;
                points.push((
                    pair[0].0 + t * (pair[1].0 - pair[0].0),
                    pair[0].1 + t * (pair[1].1 - pair[0].1),
                ));
            }
        }
        points.extend(at.last().copied());
    }
    // The legend's size: a row of 18 px a series, band and reference line, as wide as its longest label.
    let rows = chart.series.len() + chart.bands.len() + chart.reference.iter().count();
    let longest = chart
        .series
        .iter()
        .map(|s| s.label.chars().count())
        .chain(chart.bands.iter().map(|b| b.label.chars().count()))
        .max()
        .unwrap_or(4);
    let w = ((7 * longest + 50) as f64 / plot.0 as f64).min(1.0);
    let h = ((18 * rows + 16) as f64 / plot.1 as f64).min(1.0);
    let covered = |left: bool, low: bool| {
        points
            .iter()
            .filter(|&&(px, py)| {
                let in_x = if left { px <= w } else { px >= 1.0 - w };
                let in_y = if low { py <= h } else { py >= 1.0 - h };
                in_x && in_y
            })
            .count()
    };
    // The chart's own corner, then the others: (left, low).
    let corners = [
        (preferred_left, true),
        (true, true),
        (false, true),
        (true, false),
        (false, false),
    ];
    let (left, low) = corners
        .into_iter()
        .min_by_key(|&(left, low)| covered(left, low))
        .unwrap_or((preferred_left, true));
    match (left, low) {
        (true, true) => SeriesLabelPosition::LowerLeft,
        (false, true) => SeriesLabelPosition::LowerRight,
        (true, false) => SeriesLabelPosition::UpperLeft,
        (false, false) => SeriesLabelPosition::UpperRight,
    }
}

/// The labelled ticks of a log axis from `lo` to `hi` (both positive) that is `pixels` long: 1, 2 and 5
/// times each power of ten in range, or every whole multiple when that gives fewer than three; fewer
/// (1 and 5, then the powers of ten, then every other one) where their labels would meet; and the light
/// grid lines at every whole multiple.
fn log_ticks(lo: f64, hi: f64, pixels: u32) -> (Vec<f64>, Vec<f64>) {
    let (major, every) = log_ticks_all(lo, hi);
    // A label of k characters takes about 7.5 px at the labels' 13 px, and wants 8 px of air.
    let fits = |ticks: &[f64]| {
        let span = (hi / lo).ln();
        ticks.windows(2).all(|p| {
            let chars = number(p[0]).len().max(number(p[1]).len()) as f64;
            pixels as f64 * (p[1] / p[0]).ln() / span >= 7.5 * chars + 8.0
        })
    };
    if fits(&major) {
        return (major, every);
    }
    let leading = |v: f64| (v / 10f64.powf(v.log10().floor())).round();
    let fives: Vec<f64> = major
        .iter()
        .copied()
        .filter(|&v| leading(v) != 2.0)
        .collect();
    if fives.len() >= 2 && fits(&fives) {
        return (fives, every);
    }
    let decades: Vec<f64> = major
        .iter()
        .copied()
        .filter(|&v| leading(v) == 1.0)
        .collect();
    if decades.len() >= 2 && fits(&decades) {
        return (decades, every);
    }
    let sparse: Vec<f64> = decades.iter().copied().step_by(2).collect();
    (if sparse.len() >= 2 { sparse } else { decades }, every)
}

/// [`log_ticks`] with room for every label.
fn log_ticks_all(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let mut every = Vec::new();
    let mut decade = 10f64.powf(lo.log10().floor());
    while decade <= hi {
        for m in 1..=9 {
            let v = decade * m as f64;
            if v >= lo && v <= hi {
                every.push(v);
            }
        }
        decade *= 10.0;
    }
    let major: Vec<f64> = every
        .iter()
        .copied()
        .filter(|v| {
            let m = (v / 10f64.powf(v.log10().floor())).round();
            m == 1.0 || m == 2.0 || m == 5.0
        })
        .collect();
    if major.len() >= 3 {
        (major, every)
    } else {
        (every.clone(), every)
    }
}

/// Whether every x value of the chart is a whole number.
fn whole_x(chart: &Chart) -> bool {
    chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .all(|x| (x - x.round()).abs() < 1e-9)
}

/// An axis label: whole numbers without decimals, others with one.
fn number(y: f64) -> String {
    if (y - y.round()).abs() < 1e-9 || y.abs() >= 100.0 {
        format!("{y:.0}")
    } else {
        format!("{y:.1}")
    }
}

fn nan0(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<Chart> {
        vec![Chart {
            title: "Efficiency in Random".into(),
            x_label: "robots".into(),
            y_label: "efficiency %".into(),
            series: vec![
                Series {
                    label: "time".into(),
                    colour: 0,
                    dashed: false,
                    points: vec![(1.0, 100.0, f64::NAN), (2.0, 96.0, 2.0), (4.0, 91.0, 3.0)],
                },
                Series {
                    label: "energy".into(),
                    colour: 1,
                    dashed: true,
                    points: vec![(1.0, 100.0, f64::NAN), (2.0, 104.0, 2.0), (4.0, 99.0, 2.5)],
                },
            ],
            bands: vec![],
            reference: Some((100.0, "100%".into())),
            legend: Some(Corner::LowerLeft),
            log_x: false,
            x_ticks: None,
            y_range: None,
            log_y: false,
        }]
    }

    #[test]
    fn bands_are_shaded_beneath_the_lines() {
        let mut chart = sample().remove(0);
        chart.bands.push(Band {
            label: "5th-95th percentile".into(),
            colour: 2,
            points: vec![(1.0, 100.0, 100.0), (2.0, 60.0, 140.0), (4.0, 60.0, 140.0)],
        });
        let img = png(std::slice::from_ref(&chart), 1, 640, 400);
        // The band is the palette colour mixed with white; it widens the y axis to 60-140.
        let image::Rgb([r, g, b]) = crate::robot_colour(2);
        let light = |c: u8| (255.0 - 0.18 * (255.0 - c as f64)).round() as i32;
        let near = |p: &image::Rgb<u8>| {
            (p.0[0] as i32 - light(r)).abs() <= 2
                && (p.0[1] as i32 - light(g)).abs() <= 2
                && (p.0[2] as i32 - light(b)).abs() <= 2
        };
        assert!(img.pixels().filter(|p| near(p)).count() > 5000);
        assert!(svg(&[chart], 1, 640, 400).contains("5th-95th percentile"));
    }

    #[test]
    fn svg_has_the_title_and_legend() {
        let text = svg(&sample(), 1, 640, 400);
        assert!(text.starts_with("<svg"), "{}", &text[..40]);
        assert!(text.contains("Efficiency in Random"));
        assert!(text.contains(">energy<") || text.contains("energy"));
    }

    #[test]
    fn log_axes_label_at_least_three_ticks() {
        assert_eq!(
            log_ticks_all(60.0, 4000.0).0,
            [100.0, 200.0, 500.0, 1000.0, 2000.0]
        );
        assert_eq!(
            log_ticks_all(60.0, 300.0).0,
            [60.0, 70.0, 80.0, 90.0, 100.0, 200.0, 300.0]
        );
        assert_eq!(log_ticks_all(1.0, 1e4).0.len(), 13);
        // A narrow axis keeps fewer labels, none of them meeting: 1-2-5, then 1-5, then decades.
        assert_eq!(log_ticks(1.0, 1e4, 2000).0.len(), 13);
        assert_eq!(
            log_ticks(1.0, 1e4, 200).0,
            vec![1.0, 10.0, 100.0, 1000.0, 10000.0]
        );
        let (narrow, _) = log_ticks(1.0, 1e4, 100);
        assert!(narrow.len() >= 2 && narrow.len() < 5, "{narrow:?}");
        // A narrow panel of steps still shows labels on its axis.
        let mut chart = sample().remove(0);
        chart.log_y = true;
        chart.reference = None;
        chart.series[0].points = vec![(1.0, 70.0, f64::NAN), (2.0, 160.0, f64::NAN)];
        chart.series[1].points = vec![(1.0, 80.0, f64::NAN), (2.0, 140.0, f64::NAN)];
        let text = svg(std::slice::from_ref(&chart), 1, 640, 400);
        for label in ["\n50\n", "\n100\n", "\n200\n"] {
            assert!(text.contains(label), "{label} on the axis");
        }
    }

    #[test]
    fn a_log_axis_shows_orders_of_magnitude() {
        let mut chart = sample().remove(0);
        chart.log_y = true;
        chart.reference = None;
        chart.series[0].points = vec![(1.0, 100.0, f64::NAN), (2.0, 50_000.0, 60_000.0)];
        chart.series[1].points = vec![(1.0, 0.0, 1.0), (2.0, 20.0, 1.0)];
        let text = svg(std::slice::from_ref(&chart), 1, 640, 400);
        for label in ["\n100\n", "\n1000\n", "\n10000\n"] {
            assert!(text.contains(label), "{label} on the axis");
        }
        // The zero value is left out, not drawn at minus infinity.
        assert!(!text.contains("NaN") && !text.contains("inf"));
    }

    #[test]
    fn panels_fill_a_grid() {
        // Three panels, two to a row: the second row's right half stays white.
        let three = [sample(), sample(), sample()].concat();
        let img = png(&three, 2, 800, 600);
        let white = |x0: u32, y0: u32| {
            (x0..x0 + 400)
                .flat_map(|x| (y0..y0 + 300).map(move |y| (x, y)))
                .all(|(x, y)| *img.get_pixel(x, y) == image::Rgb([255, 255, 255]))
        };
        assert!(!white(0, 0) && !white(400, 0) && !white(0, 300));
        assert!(white(400, 300));
    }

    #[test]
    fn png_draws_lines_in_the_series_colours() {
        let img = png(&sample(), 1, 640, 400);
        assert_eq!(img.dimensions(), (640, 400));
        let has = |c: image::Rgb<u8>| img.pixels().any(|p| *p == c);
        assert!(has(crate::robot_colour(0)), "the time line");
        assert!(has(crate::robot_colour(1)), "the energy line");
        // Text was rendered: some dark grey-to-black pixels exist beyond the plotted lines.
        assert!(
            img.pixels()
                .filter(|p| p.0[0] < 60 && p.0[1] < 60 && p.0[2] < 60)
                .count()
                > 200
        );
    }
}
