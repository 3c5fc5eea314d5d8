//! ROS map_server maps: a YAML file naming an image, and the rule that turns pixels into cells.
//!
//! The YAML fields are those of map_server: `image` (relative to the YAML's folder), `resolution`
//! (metres per pixel, > 0), `origin` (`[x, y, yaw]` of the lower-left pixel), `negate` (0/1 or a
//! boolean), `occupied_thresh` and `free_thresh` (in [0, 1]), and optionally `mode` (`trinary`, the
//! default, `scale` or `raw`). Other fields are ignored.
//!
//! A pixel's colour is the mean of its channels (in `scale` and `raw` mode, of its colour channels
//! only, as map_server does), as a fraction c of the largest sample. With `negate`, c becomes 1 - c. Its
//! occupancy is p = 1 - c. Then, as map_server:
//! - `trinary`: p > occupied_thresh is an obstacle, p < free_thresh is free, anything else unknown;
//! - `scale`: the same ends, a fully transparent pixel unknown, and between the thresholds an occupancy
//!   of 1 to 99, which swarmex takes as an obstacle from 50 up and free below;
//! - `raw`: the colour itself, round(255 c), is the occupancy: 0 to 100 (an obstacle from 50 up), and
//!   anything above 100 (map_server's -1 is 255) unknown.

use crate::raster::Raster;
use crate::{pgm, png, Format, Map, MapCell, MapError, Place, Problem, ReadOptions};
use std::path::Path;
use swarmex_grid::Grid;
use yaml_rust2::{Yaml, YamlLoader};

/// How map_server turns pixel values into occupancy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Free, obstacle or unknown by the two thresholds.
    Trinary,
    /// Thresholds at the ends, a linear occupancy between.
    Scale,
    /// The pixel value is the occupancy.
    Raw,
}

/// The parameters of map_server's rule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    /// Occupancy above this is an obstacle.
    pub occupied: f64,
    /// Occupancy below this is free.
    pub free: f64,
    /// Whether dark pixels are free.
    pub negate: bool,
    /// The rule.
    pub mode: Mode,
}

/// map_server's default occupied threshold.
pub const DEFAULT_OCCUPIED: f64 = 0.65;
/// map_server's default free threshold.
pub const DEFAULT_FREE: f64 = 0.196;

impl Thresholds {
    /// Returns the rule for an image without YAML: map_server's defaults (trinary, 0.65, 0.196, not
    /// negated), each overridden where the options say.
    pub fn bare(options: &ReadOptions) -> Self {
        Thresholds {
            occupied: options.occupied_thresh.unwrap_or(DEFAULT_OCCUPIED),
            free: options.free_thresh.unwrap_or(DEFAULT_FREE),
            negate: options.negate.unwrap_or(false),
            mode: Mode::Trinary,
        }
    }
}

/// Returns the cells of an image under map_server's rule.
pub fn classify(raster: &Raster, t: &Thresholds) -> Grid<MapCell> {
    let alpha = raster.has_alpha();
    let averaged = if t.mode == Mode::Trinary || !alpha {
        raster.channels
    } else {
        raster.channels - 1
    };
    let max = raster.max.max(1) as f64;
    let cells = (0..raster.width * raster.height)
        .map(|i| {
            let px = raster.pixel(i);
            let sum: f64 = px[..averaged].iter().map(|&v| v as f64).sum();
            let mut colour = sum / averaged as f64 / max;
            if t.negate {
                colour = 1.0 - colour;
            }
            let occupancy = 1.0 - colour;
            let from_percent = |o: i64| {
                if o > 100 {
                    MapCell::Unknown
                } else if o >= 50 {
                    MapCell::Obstacle
                } else {
                    MapCell::Free
                }
            };
            match t.mode {
                Mode::Raw => from_percent((colour * 255.0).round() as i64),
                _ if occupancy > t.occupied => MapCell::Obstacle,
                _ if occupancy < t.free => MapCell::Free,
                Mode::Trinary => MapCell::Unknown,
                Mode::Scale => {
                    let transparent = alpha && px[raster.channels - 1] == 0;
                    if transparent {
                        MapCell::Unknown
                    } else {
                        let ratio = (occupancy - t.free) / (t.occupied - t.free);
                        from_percent((1.0 + 98.0 * ratio) as i64)
                    }
                }
            }
        })
        .collect();
    Grid::from_vec(raster.width, raster.height, cells).expect("one cell per pixel")
}

/// The grey levels map_saver writes: free 254, obstacle 0, unknown 205.
pub fn trinary_pixels(cells: &Grid<MapCell>) -> Grid<u8> {
    cells.map(|c| match c {
        MapCell::Free => 254,
        MapCell::Obstacle => 0,
        MapCell::Unknown => 205,
    })
}

/// Why a ROS YAML map cannot be read: a problem in the YAML, or with its image file.
#[derive(Debug)]
pub enum YamlError {
    /// In the YAML file.
    Yaml(Problem),
    /// With the image it names (the error names that file).
    Image(MapError),
}

impl From<Problem> for YamlError {
    fn from(p: Problem) -> Self {
        YamlError::Yaml(p)
    }
}

/// The finest resolution a YAML may give, in metres per pixel (a micron).
pub const MIN_RESOLUTION: f64 = 1e-6;
/// The coarsest resolution a YAML may give, in metres per pixel.
pub const MAX_RESOLUTION: f64 = 1000.0;

/// A number as a person wrote it: `-1`, `0.05`, or `1e308` rather than its 309 digits.
fn short(v: f64) -> String {
    if v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// The fields of a map_server YAML.
#[derive(Clone, Debug, PartialEq)]
pub struct RosYaml {
    /// The image's path as written.
    pub image: String,
    /// Metres per pixel.
    pub resolution: f64,
    /// `[x, y, yaw]` of the lower-left pixel.
    pub origin: [f64; 3],
    /// The rule for the pixels.
    pub thresholds: Thresholds,
}

fn describe(v: &Yaml) -> String {
    match v {
        Yaml::Real(s) => format!("the number {s}"),
        Yaml::Integer(i) => format!("the number {i}"),
        Yaml::String(s) => format!("the string {s:?}"),
        Yaml::Boolean(b) => format!("{b}"),
        Yaml::Array(_) => "a list".into(),
        Yaml::Hash(_) => "a mapping".into(),
        Yaml::Null => "nothing".into(),
        _ => "an unreadable value".into(),
    }
}

fn number(v: &Yaml) -> Option<f64> {
    match v {
        Yaml::Real(s) => s.parse().ok(),
        Yaml::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// Returns field `name` of the document, or the problem that it is missing.
fn field<'a>(doc: &'a Yaml, name: &str, expected: &str) -> Result<&'a Yaml, Problem> {
    match &doc[name] {
        Yaml::BadValue => Err(Problem::field(
            name,
            format!("missing: expected {expected}"),
        )),
        v => Ok(v),
    }
}

fn number_field(doc: &Yaml, name: &str, expected: &str) -> Result<f64, Problem> {
    let v = field(doc, name, expected)?;
    number(v)
        .ok_or_else(|| Problem::field(name, format!("expected {expected}, found {}", describe(v))))
}

fn threshold(doc: &Yaml, name: &str, given: Option<f64>) -> Result<f64, Problem> {
    let v = match given {
        Some(v) => v,
        None => number_field(doc, name, "a number in [0, 1]")?,
    };
    if !(0.0..=1.0).contains(&v) {
        return Err(Problem::field(
            name,
            format!("{v}: expected a number in [0, 1]"),
        ));
    }
    Ok(v)
}

/// Parses a map_server YAML (without reading its image). Options override the thresholds and negate.
pub fn parse_yaml(text: &[u8], options: &ReadOptions) -> Result<RosYaml, Problem> {
    let text = std::str::from_utf8(text).map_err(|e| {
        let line = text[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        Problem::line(line, "not text: expected a YAML mapping")
    })?;
    let docs = YamlLoader::load_from_str(text).map_err(|e| Problem {
        place: Place::LineColumn(e.marker().line(), e.marker().col() + 1),
        message: format!("not valid YAML: {}", e.info()),
    })?;
    let doc = match docs.as_slice() {
        [doc @ Yaml::Hash(_)] => doc,
        [] => {
            return Err(Problem::file(
                "the file is empty: expected a YAML mapping with `image`, `resolution`, ...",
            ))
        }
        [other] => {
            return Err(Problem::file(format!(
                "expected a YAML mapping with `image`, `resolution`, ..., found {}",
                describe(other)
            )))
        }
        _ => return Err(Problem::file("expected one YAML document, found several")),
    };
    let image = match field(doc, "image", "the image file's path")? {
        Yaml::String(s) if !s.is_empty() => s.clone(),
        v => {
            return Err(Problem::field(
                "image",
                format!("expected the image file's path, found {}", describe(v)),
            ))
        }
    };
    // Bounded so that any length on the map, in cells or metres, stays a finite number.
    let expected = "metres per pixel, a number from 1e-6 to 1000";
    let resolution = number_field(doc, "resolution", expected)?;
    if !(MIN_RESOLUTION..=MAX_RESOLUTION).contains(&resolution) {
        return Err(Problem::field(
            "resolution",
            format!("{}: expected {expected}", short(resolution)),
        ));
    }
    let origin_expected = "[x, y, yaw], three numbers";
    let origin_value = field(doc, "origin", origin_expected)?;
    let origin = match origin_value {
        Yaml::Array(items) if items.len() == 3 => {
            let mut o = [0.0; 3];
            for (slot, item) in o.iter_mut().zip(items) {
                *slot = number(item).filter(|v| v.is_finite()).ok_or_else(|| {
                    Problem::field(
                        "origin",
                        format!("expected {origin_expected}, found {} in it", describe(item)),
                    )
                })?;
            }
            o
        }
        v => {
            return Err(Problem::field(
                "origin",
                format!("expected {origin_expected}, found {}", describe(v)),
            ))
        }
    };
    let negate = match options.negate {
        Some(n) => n,
        None => match field(doc, "negate", "0 or 1")? {
            Yaml::Integer(0) | Yaml::Boolean(false) => false,
            Yaml::Integer(1) | Yaml::Boolean(true) => true,
            v => {
                return Err(Problem::field(
                    "negate",
                    format!("expected 0 or 1, found {}", describe(v)),
                ))
            }
        },
    };
    let occupied = threshold(doc, "occupied_thresh", options.occupied_thresh)?;
    let free = threshold(doc, "free_thresh", options.free_thresh)?;
    if free > occupied {
        return Err(Problem::field(
            "free_thresh",
            format!("{free} is above occupied_thresh {occupied}: expected free_thresh <= occupied_thresh"),
        ));
    }
    let mode = match &doc["mode"] {
        Yaml::BadValue => Mode::Trinary,
        Yaml::String(s) if s == "trinary" => Mode::Trinary,
        Yaml::String(s) if s == "scale" => Mode::Scale,
        Yaml::String(s) if s == "raw" => Mode::Raw,
        v => {
            return Err(Problem::field(
                "mode",
                format!("expected trinary, scale or raw, found {}", describe(v)),
            ))
        }
    };
    Ok(RosYaml {
        image,
        resolution,
        origin,
        thresholds: Thresholds {
            occupied,
            free,
            negate,
            mode,
        },
    })
}

/// Reads a map_server YAML and the image it names (relative paths from `folder`).
pub fn read_yaml(text: &[u8], folder: &Path, options: &ReadOptions) -> Result<Map, YamlError> {
    let yaml = parse_yaml(text, options)?;
    let path = folder.join(&yaml.image);
    let format = Format::from_extension(&path).or(Some(Format::Png));
    let bytes = crate::read_bounded(&path, format, options.max_cells).map_err(|e| match e {
        MapError::Io { source, .. } => Problem::field(
            "image",
            format!("cannot read the image {}: {source}", path.display()),
        )
        .into(),
        other => YamlError::Image(other),
    })?;
    yaml_map(&yaml, &path, &bytes, options)
}

/// The map of a parsed YAML whose image, read from `path`, holds `bytes`.
pub fn yaml_map(
    yaml: &RosYaml,
    path: &Path,
    bytes: &[u8],
    options: &ReadOptions,
) -> Result<Map, YamlError> {
    let format = match Format::from_extension(path) {
        Some(f @ (Format::Pgm | Format::Png)) => f,
        _ => match Format::sniff(bytes) {
            f @ (Format::Pgm | Format::Png) => f,
            _ => {
                return Err(Problem::field(
                    "image",
                    format!("{} is neither a PGM nor a PNG image", path.display()),
                )
                .into())
            }
        },
    };
    let raster = match format {
        Format::Pgm => pgm::parse(bytes, options),
        _ => png::parse(bytes, options),
    }
    .map_err(|p| YamlError::Image(p.in_file(path)))?;
    Ok(Map {
        cells: classify(&raster, &yaml.thresholds),
        resolution: Some(yaml.resolution),
        origin: Some(yaml.origin),
    })
}

/// Writes the YAML of a map whose image (trinary grey, [`trinary_pixels`]) is `image_name`. A map with
/// no resolution is written at 1 m per cell; with no origin, at the origin.
pub fn write_yaml(map: &Map, image_name: &str) -> String {
    let r = map.resolution.unwrap_or(1.0);
    let [x, y, yaw] = map.origin.unwrap_or([0.0; 3]);
    format!(
        "image: {image_name}\nmode: trinary\nresolution: {r}\norigin: [{x}, {y}, {yaw}]\nnegate: 0\n\
         occupied_thresh: {DEFAULT_OCCUPIED}\nfree_thresh: {DEFAULT_FREE}\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(values: &[u16]) -> Raster {
        Raster {
            width: values.len(),
            height: 1,
            channels: 1,
            max: 255,
            samples: values.to_vec(),
        }
    }

    fn trinary() -> Thresholds {
        Thresholds::bare(&ReadOptions::default())
    }

    #[test]
    fn classifies_as_map_server_does() {
        use MapCell::*;
        // p = (255 - v) / 255: 0 -> 1.0, 254 -> 0.004, 205 -> 0.196 (not below 0.196), 100 -> 0.61.
        let g = classify(&grey(&[0, 254, 205, 100, 255, 89]), &trinary());
        assert_eq!(
            g.cells(),
            &[Obstacle, Free, Unknown, Unknown, Free, Obstacle]
        );
        let negated = Thresholds {
            negate: true,
            ..trinary()
        };
        let g = classify(&grey(&[0, 255]), &negated);
        assert_eq!(g.cells(), &[Free, Obstacle]);
        // Scale: between the thresholds an occupancy of 1..99, an obstacle from 50 up.
        let scale = Thresholds {
            mode: Mode::Scale,
            ..trinary()
        };
        let g = classify(&grey(&[200, 120]), &scale);
        assert_eq!(g.cells(), &[Free, Obstacle]);
        // Raw: the value is the occupancy; 255 is unknown.
        let raw = Thresholds {
            mode: Mode::Raw,
            ..trinary()
        };
        let g = classify(&grey(&[0, 100, 255, 49]), &raw);
        assert_eq!(g.cells(), &[Free, Obstacle, Unknown, Free]);
    }

    #[test]
    fn averages_colour_channels_and_reads_alpha() {
        use MapCell::*;
        let rgba = Raster {
            width: 2,
            height: 1,
            channels: 4,
            max: 255,
            samples: vec![255, 255, 255, 0, 0, 0, 0, 255],
        };
        // Trinary averages alpha in too (as map_server): white transparent -> 191 -> unknown.
        assert_eq!(classify(&rgba, &trinary()).cells(), &[Unknown, Obstacle]);
        let scale = Thresholds {
            mode: Mode::Scale,
            ..trinary()
        };
        assert_eq!(classify(&rgba, &scale).cells(), &[Free, Obstacle]);
        let mid = Raster {
            samples: vec![150, 150, 150, 0, 150, 150, 150, 255],
            ..rgba
        };
        assert_eq!(classify(&mid, &scale).cells(), &[Unknown, Free]);
    }

    fn yaml(text: &str) -> Result<RosYaml, Problem> {
        parse_yaml(text.as_bytes(), &ReadOptions::default())
    }

    const GOOD: &str = "image: m.pgm\nresolution: 0.05\norigin: [-1, 2.5, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    #[test]
    fn reads_the_fields() {
        let y = yaml(GOOD).unwrap();
        assert_eq!(
            (y.image.as_str(), y.resolution, y.origin),
            ("m.pgm", 0.05, [-1.0, 2.5, 0.0])
        );
        assert_eq!(y.thresholds.mode, Mode::Trinary);
        let y = yaml(&format!("{GOOD}mode: raw\n")).unwrap();
        assert_eq!(y.thresholds.mode, Mode::Raw);
    }

    #[test]
    fn names_the_field_of_every_problem() {
        let err = |t: &str| yaml(t).unwrap_err();
        let without = |name: &str| {
            GOOD.lines()
                .filter(|l| !l.starts_with(name))
                .collect::<Vec<_>>()
                .join("\n")
        };
        for name in [
            "image",
            "resolution",
            "origin",
            "negate",
            "occupied_thresh",
            "free_thresh",
        ] {
            let e = err(&without(name));
            assert_eq!(e.place, Place::Field(name.into()), "{e:?}");
            assert!(e.message.contains("missing"), "{e:?}");
        }
        let e = err(&GOOD.replace("0.05", "-0.05"));
        assert_eq!(e.place, Place::Field("resolution".into()));
        let e = err(&GOOD.replace("0.05", "fine"));
        assert!(e.message.contains("the string \"fine\""), "{e:?}");
        let e = err(&GOOD.replace("0.65", "1.5"));
        assert_eq!(e.place, Place::Field("occupied_thresh".into()));
        let e = err(&GOOD.replace("[-1, 2.5, 0]", "[1, 2]"));
        assert_eq!(e.place, Place::Field("origin".into()));
        let e = err(&GOOD.replace("negate: 0", "negate: 2"));
        assert_eq!(e.place, Place::Field("negate".into()));
        let e = err(&format!("{GOOD}mode: fuzzy\n"));
        assert_eq!(e.place, Place::Field("mode".into()));
        assert!(matches!(err("image: [1,\n").place, Place::LineColumn(..)));
        assert!(err("").message.contains("empty"));
        assert!(err("- 1\n- 2\n").message.contains("mapping"));
        let e = err(&GOOD.replace("0.196", "0.7"));
        assert!(e.message.contains("occupied_thresh"), "{e:?}");
    }

    #[test]
    fn a_resolution_that_makes_lengths_infinite_is_refused() {
        // 1e308 m a pixel: a 3-pixel map was inf m wide, and a cell_size of two pixels an infinite
        // resolution; 1e-300 m made a length of 1 m 1e300 cells.
        for bad in ["1e308", "1e-300", "1001"] {
            let e = yaml(&GOOD.replace("0.05", bad)).unwrap_err();
            assert_eq!(e.place, Place::Field("resolution".into()));
            assert!(e.message.contains("a number from 1e-6 to 1000"), "{e:?}");
        }
        assert!(yaml(&GOOD.replace("0.05", "1000")).is_ok());
        assert!(yaml(&GOOD.replace("0.05", "0.000001")).is_ok());
    }
}
