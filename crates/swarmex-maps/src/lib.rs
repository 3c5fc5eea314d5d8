//! Map files for swarmex: reading the formats researchers already have, resampling them to robot-sized
//! cells, and writing them back out.
//!
//! | format | read | write | unknown cells |
//! |---|---|---|---|
//! | MovingAI `.map` ([`movingai`]) | yes | yes | none (written as `@`) |
//! | ROS map_server YAML + PGM/PNG ([`ros`]) | yes | yes (YAML + PGM) | grey 205 |
//! | bare PGM (P5, P2) or PNG image | yes, map_server's rule and defaults | yes | grey 205 |
//! | ASCII (`#` obstacle, `.` free, `?` unknown) | yes | yes | `?` |
//!
//! A [`Map`] holds three kinds of cell ([`MapCell`]): free, obstacle, and *unknown in the map* (ROS -1:
//! outside what was scanned). The simulator's ground truth ([`Map::truth`]) takes unknown cells as
//! obstacles: they are outside the world.
//!
//! Every reader checks the declared size against [`ReadOptions::max_cells`] before it allocates, and
//! every malformed input is a [`MapError`] naming the file and the line or field. The readers never
//! panic on any bytes (they are fuzzed).

#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod movingai;
pub mod pgm;
pub mod png;
pub mod raster;
pub mod ros;

use std::fmt;
use std::path::{Path, PathBuf};
use swarmex_grid::{ascii, CellChar, Components, Corners, Grid, Passable, Terrain};
use thiserror::Error;

/// A cell of a map file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MapCell {
    /// Open floor.
    Free,
    /// A wall, a tree, water, anything a ground robot cannot enter.
    Obstacle,
    /// Not in the map (ROS -1: never scanned). Outside the world: an obstacle for ground truth.
    Unknown,
}

impl CellChar for MapCell {
    fn to_char(&self) -> char {
        match self {
            MapCell::Free => '.',
            MapCell::Obstacle => '#',
            MapCell::Unknown => '?',
        }
    }
}

impl Passable for MapCell {
    fn is_passable(&self) -> bool {
        *self == MapCell::Free
    }
}

/// A map as read from a file: its cells, and where the format has them, its scale and placement.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    /// The cells, row 0 at the top (as the file shows them).
    pub cells: Grid<MapCell>,
    /// Metres per cell, where the format gives it (ROS YAML).
    pub resolution: Option<f64>,
    /// The pose `[x, y, yaw]` of the lower-left cell in metres and radians, where the format gives it.
    pub origin: Option<[f64; 3]>,
}

/// A rectangle of cells: its top-left cell and its size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Extent {
    /// The left column.
    pub x: usize,
    /// The top row.
    pub y: usize,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
}

/// How many cells of each kind a map has.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Free cells.
    pub free: usize,
    /// Obstacle cells.
    pub obstacle: usize,
    /// Cells unknown in the map.
    pub unknown: usize,
}

impl Map {
    /// Returns a map of these cells with no scale or placement.
    pub fn new(cells: Grid<MapCell>) -> Self {
        Map {
            cells,
            resolution: None,
            origin: None,
        }
    }

    /// Returns the count of each kind of cell.
    pub fn counts(&self) -> Counts {
        let mut counts = Counts::default();
        for c in self.cells.cells() {
            match c {
                MapCell::Free => counts.free += 1,
                MapCell::Obstacle => counts.obstacle += 1,
                MapCell::Unknown => counts.unknown += 1,
            }
        }
        counts
    }

    /// Returns the ground truth: free cells free, obstacles and unknown cells obstacles.
    pub fn truth(&self) -> Grid<Terrain> {
        self.cells.map(|c| match c {
            MapCell::Free => Terrain::Free,
            MapCell::Obstacle | MapCell::Unknown => Terrain::Obstacle,
        })
    }

    /// Returns which cells the map marks unknown.
    pub fn unknown_cells(&self) -> Grid<bool> {
        self.cells.map(|c| *c == MapCell::Unknown)
    }

    /// Returns the part of the map that it knows (its free and obstacle cells) as a rectangle `margin`
    /// cells larger on each side, within the map; the whole map when it knows no cell. Scans are often a
    /// small known island in a large unknown canvas, and pictures are drawn of this part.
    pub fn extent(&self, margin: usize) -> Extent {
        let (w, h) = (self.cells.width(), self.cells.height());
        let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
        for (i, c) in self.cells.cells().iter().enumerate() {
            if *c != MapCell::Unknown {
                let (x, y) = (i % w, i / w);
                (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
            }
        }
        if x0 == usize::MAX {
            return Extent {
                x: 0,
                y: 0,
                width: w,
                height: h,
            };
        }
        let (x0, y0) = (x0.saturating_sub(margin), y0.saturating_sub(margin));
        let (x1, y1) = ((x1 + margin).min(w - 1), (y1 + margin).min(h - 1));
        Extent {
            x: x0,
            y: y0,
            width: x1 - x0 + 1,
            height: y1 - y0 + 1,
        }
    }

    /// Returns the sizes of the connected free components (8-connected, no corner cutting), largest
    /// first.
    pub fn components(&self) -> Vec<usize> {
        let components = Components::new(&self.cells, Corners::Round);
        let mut sizes: Vec<usize> = (0..components.count() as u32)
            .map(|l| components.size(l))
            .collect();
        sizes.sort_unstable_by(|a, b| b.cmp(a));
        sizes
    }

    /// Returns the map with every `k` x `k` block of cells made one cell: an obstacle if any of its cells
    /// is one, else unknown if any is, else free. Blocks at the right and bottom edges may be partial.
    /// The resolution grows `k` times, and the origin moves so that the lower-left corner stays put.
    ///
    /// # Panics
    /// When `k` is 0.
    pub fn downsample(&self, k: usize) -> Map {
        assert!(k >= 1, "a downsampling factor of at least 1");
        if k == 1 {
            return self.clone();
        }
        let (w, h) = (self.cells.width(), self.cells.height());
        let (nw, nh) = (w.div_ceil(k), h.div_ceil(k));
        let mut cells = Grid::new(nw, nh, MapCell::Free);
        for y in 0..h {
            for x in 0..w {
                let here = self.cells[y * w + x];
                let block = &mut cells[(y / k) * nw + x / k];
                *block = match (*block, here) {
                    (MapCell::Obstacle, _) | (_, MapCell::Obstacle) => MapCell::Obstacle,
                    (MapCell::Unknown, _) | (_, MapCell::Unknown) => MapCell::Unknown,
                    _ => MapCell::Free,
                };
            }
        }
        let resolution = self.resolution.map(|r| r * k as f64);
        // The bottom row of blocks reaches (nh * k - h) source cells below the old lower-left corner.
        let origin = match (self.origin, self.resolution) {
            (Some([x, y, yaw]), Some(r)) => Some([x, y - (nh * k - h) as f64 * r, yaw]),
            (origin, _) => origin,
        };
        Map {
            cells,
            resolution,
            origin,
        }
    }
}

/// What ground robots make of MovingAI's water (`W`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Water {
    /// Water is an obstacle (the benchmark's rule for ground units).
    #[default]
    Obstacle,
    /// Water is free.
    Free,
}

/// How to read a map file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReadOptions {
    /// Refuse maps of more cells than this, before allocating them. Default 64 million.
    pub max_cells: u64,
    /// MovingAI water. Default obstacle.
    pub water: Water,
    /// Overrides the occupied threshold of images (bare, or a YAML's). Default: the YAML's, else 0.65.
    pub occupied_thresh: Option<f64>,
    /// Overrides the free threshold of images. Default: the YAML's, else 0.196.
    pub free_thresh: Option<f64>,
    /// Overrides whether images are negated (black free). Default: the YAML's, else false.
    pub negate: Option<bool>,
}

/// The default cell limit: 64 million cells.
pub const DEFAULT_MAX_CELLS: u64 = 64 << 20;

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            max_cells: DEFAULT_MAX_CELLS,
            water: Water::Obstacle,
            occupied_thresh: None,
            free_thresh: None,
            negate: None,
        }
    }
}

/// The map file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// MovingAI grid benchmark `.map`.
    MovingAi,
    /// ROS map_server YAML with its image.
    RosYaml,
    /// A bare PGM image (P5 or P2).
    Pgm,
    /// A bare PNG image.
    Png,
    /// The ASCII format: `#`, `.` and `?`.
    Ascii,
}

impl Format {
    /// Returns the format a file name's extension names, if any: `.map`, `.yaml`/`.yml`, `.pgm`,
    /// `.png`, `.txt`/`.ascii`.
    pub fn from_extension(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "map" => Format::MovingAi,
            "yaml" | "yml" => Format::RosYaml,
            "pgm" => Format::Pgm,
            "png" => Format::Png,
            "txt" | "ascii" => Format::Ascii,
            _ => return None,
        })
    }

    /// Returns the format the first bytes of a file show, else ASCII.
    pub fn sniff(bytes: &[u8]) -> Format {
        if bytes.starts_with(b"\x89PNG") {
            Format::Png
        } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
            Format::Pgm
        } else if bytes.starts_with(b"type ") {
            Format::MovingAi
        } else if bytes.windows(6).any(|w| w == b"image:") {
            Format::RosYaml
        } else {
            Format::Ascii
        }
    }

    /// Returns the name of the format, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Format::MovingAi => "MovingAI .map",
            Format::RosYaml => "ROS map_server YAML",
            Format::Pgm => "PGM image",
            Format::Png => "PNG image",
            Format::Ascii => "ASCII map",
        }
    }
}

/// Where in a file a problem is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Place {
    /// The file as a whole.
    File,
    /// A line (from 1).
    Line(usize),
    /// A line and column (from 1).
    LineColumn(usize, usize),
    /// A field of a YAML file.
    Field(String),
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::File => Ok(()),
            Place::Line(l) => write!(f, ", line {l}"),
            Place::LineColumn(l, c) => write!(f, ", line {l}, column {c}"),
            Place::Field(name) => write!(f, ", field `{name}`"),
        }
    }
}

/// A problem at a place in some bytes; [`MapError`] adds the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Where.
    pub place: Place,
    /// What is wrong and what was expected.
    pub message: String,
}

impl Problem {
    /// Returns a problem with the file as a whole.
    pub fn file(message: impl Into<String>) -> Self {
        Problem {
            place: Place::File,
            message: message.into(),
        }
    }

    /// Returns a problem on a line.
    pub fn line(line: usize, message: impl Into<String>) -> Self {
        Problem {
            place: Place::Line(line),
            message: message.into(),
        }
    }

    /// Returns a problem with a YAML field.
    pub fn field(name: &str, message: impl Into<String>) -> Self {
        Problem {
            place: Place::Field(name.into()),
            message: message.into(),
        }
    }

    /// Returns this problem as an error of the given file.
    pub fn in_file(self, file: &Path) -> MapError {
        MapError::Bad {
            file: file.to_path_buf(),
            place: self.place,
            message: self.message,
        }
    }
}

/// Why a map cannot be read or written.
#[derive(Debug, Error)]
pub enum MapError {
    /// The file cannot be read.
    #[error("cannot read map file {}: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The file holds more bytes than a map within the cell limit can (a device, a pipe or an endless
    /// file is refused once it has given that many).
    #[error(
        "map file {}: more than {limit} bytes, more than a map of max_cells = {max_cells} cells takes \
         in its format ({format}); raise max_cells for a larger map",
        file.display()
    )]
    TooLarge {
        /// The file.
        file: PathBuf,
        /// The format it was read as.
        format: &'static str,
        /// The most bytes read.
        limit: u64,
        /// The cell limit the byte limit comes from.
        max_cells: u64,
    },
    /// The file's content is not a valid map.
    #[error("map file {}{place}: {message}", file.display())]
    Bad {
        /// The file.
        file: PathBuf,
        /// Where in it.
        place: Place,
        /// What is wrong and what was expected.
        message: String,
    },
}

/// Returns the problem of a declared size over the cell limit or of zero area, else nothing. Callers
/// check this before allocating.
pub(crate) fn check_size(
    width: u64,
    height: u64,
    options: &ReadOptions,
    place: Place,
) -> Result<(), Problem> {
    if width == 0 || height == 0 {
        return Err(Problem {
            place,
            message: format!("the map is {width} x {height}: expected at least one cell"),
        });
    }
    let cells = width.saturating_mul(height);
    if cells > options.max_cells {
        return Err(Problem {
            place,
            message: format!(
                "the map is {width} x {height} = {cells} cells, over the limit of {} cells \
                 (raise it with max_cells)",
                options.max_cells
            ),
        });
    }
    Ok(())
}

/// Reads the map file at `path`, in the format its extension names (or its first bytes show).
///
/// ```
/// use std::path::Path;
/// use swarmex_maps::{read, ReadOptions};
/// let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/real/room-64-64-8.map");
/// let map = read(&path, &ReadOptions::default()).unwrap();
/// assert_eq!((map.cells.width(), map.cells.height()), (64, 64));
/// // The simulator's ground truth: free cells free, the rest obstacles.
/// let truth = map.truth();
/// assert_eq!(truth.len(), 64 * 64);
/// // A file that is not there, or not a map, is an error naming the file.
/// let missing = read(Path::new("no/such.map"), &ReadOptions::default()).unwrap_err();
/// assert!(missing.to_string().contains("no/such.map"));
/// ```
pub fn read(path: &Path, options: &ReadOptions) -> Result<Map, MapError> {
    let named = Format::from_extension(path);
    let bytes = read_bounded(path, named, options.max_cells)?;
    let format = named.unwrap_or_else(|| Format::sniff(&bytes));
    match format {
        Format::RosYaml => {
            let folder = path.parent().unwrap_or(Path::new(""));
            ros::read_yaml(&bytes, folder, options).map_err(|e| match e {
                ros::YamlError::Yaml(p) => p.in_file(path),
                ros::YamlError::Image(e) => e,
            })
        }
        other => parse(&bytes, other, options).map_err(|p| p.in_file(path)),
    }
}

/// Returns the most bytes a file in `format` (`None`: not known yet) holds for a map of at most
/// `max_cells` cells: what its most verbose form takes a cell (three bytes a cell of a text map with one
/// cell and a CRLF a row, eight of a 16-bit plain PGM, nine of a 16-bit RGBA PNG stored uncompressed),
/// and a mebibyte for headers and comments; a YAML is text of a mebibyte at most.
pub fn byte_limit(format: Option<Format>, max_cells: u64) -> u64 {
    const SLACK: u64 = 1 << 20;
    let per_cell = match format {
        Some(Format::RosYaml) => return SLACK,
        Some(Format::MovingAi) | Some(Format::Ascii) => 3,
        Some(Format::Pgm) => 8,
        Some(Format::Png) | None => 9,
    };
    max_cells.saturating_mul(per_cell).saturating_add(SLACK)
}

/// Reads the file at `path`, refusing it once it gives more than [`byte_limit`] bytes (a regular
/// file's size is checked before anything is read; a device, FIFO or pipe is read up to the limit).
pub(crate) fn read_bounded(
    path: &Path,
    format: Option<Format>,
    max_cells: u64,
) -> Result<Vec<u8>, MapError> {
    use std::io::Read;
    let limit = byte_limit(format, max_cells);
    let io = |source| MapError::Io {
        file: path.to_path_buf(),
        source,
    };
    let too_large = || MapError::TooLarge {
        file: path.to_path_buf(),
        format: format.map_or("not known from its name", Format::name),
        limit,
        max_cells,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if meta.is_file() && meta.len() > limit {
        return Err(too_large());
    }
    let mut bytes = Vec::with_capacity(if meta.is_file() {
        meta.len() as usize
    } else {
        0
    });
    file.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    Ok(bytes)
}

/// Parses a map file's bytes in a format other than ROS YAML (whose image lives in another file: see
/// [`ros::read_yaml`]).
///
/// ```
/// use swarmex_maps::{parse, Format, MapCell, Place, ReadOptions};
/// let text = b"type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n";
/// let map = parse(text, Format::MovingAi, &ReadOptions::default()).unwrap();
/// assert_eq!(map.cells[1], MapCell::Obstacle);
/// assert_eq!(map.counts().free, 5);
/// // A bad line is a problem naming it.
/// let bad = parse(b"type octile\nheight x\n", Format::MovingAi, &ReadOptions::default());
/// assert_eq!(bad.unwrap_err().place, Place::Line(2));
/// ```
pub fn parse(bytes: &[u8], format: Format, options: &ReadOptions) -> Result<Map, Problem> {
    match format {
        Format::MovingAi => movingai::parse(bytes, options).map(Map::new),
        Format::Pgm => {
            let raster = pgm::parse(bytes, options)?;
            Ok(Map::new(ros::classify(
                &raster,
                &ros::Thresholds::bare(options),
            )))
        }
        Format::Png => {
            let raster = png::parse(bytes, options)?;
            Ok(Map::new(ros::classify(
                &raster,
                &ros::Thresholds::bare(options),
            )))
        }
        Format::Ascii => parse_ascii(bytes, options).map(Map::new),
        Format::RosYaml => Err(Problem::file(
            "a ROS YAML map names its image by path: read it from a file",
        )),
    }
}

/// The characters of the ASCII format, in words.
const ASCII_CELLS: &str = "'#' (obstacle), '.' (free) or '?' (unknown)";

fn parse_ascii(bytes: &[u8], options: &ReadOptions) -> Result<Grid<MapCell>, Problem> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        Problem::line(line, format!("not text: expected {ASCII_CELLS}"))
    })?;
    let grid = ascii::parse_with(
        text,
        |ch| match ch {
            '.' => Some(MapCell::Free),
            '#' => Some(MapCell::Obstacle),
            '?' => Some(MapCell::Unknown),
            _ => None,
        },
        ASCII_CELLS,
    )
    .map_err(|e| match e {
        ascii::AsciiError::Empty => {
            Problem::file(format!("the map is empty: expected rows of {ASCII_CELLS}"))
        }
        ascii::AsciiError::Ragged {
            line,
            expected,
            found,
        } => Problem::line(
            line,
            format!("row has {found} cells, expected {expected} like line 1"),
        ),
        ascii::AsciiError::BadChar {
            line,
            column,
            found,
            expected,
        } => Problem {
            place: Place::LineColumn(line, column),
            message: format!("unexpected character {found:?}, expected {expected}"),
        },
    })?;
    check_size(
        grid.width() as u64,
        grid.height() as u64,
        options,
        Place::File,
    )?;
    Ok(grid)
}

/// A map encoded for writing: the main file, and for ROS YAML the image file it names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Encoded {
    /// The bytes of the file asked for.
    pub main: Vec<u8>,
    /// For ROS YAML: the image's file name (beside the YAML) and bytes.
    pub image: Option<(String, Vec<u8>)>,
}

/// Encodes `map` in `format`. `path` is where the main file will go: a ROS YAML names its image after
/// it (`office.yaml` and `office.pgm`). Cells a format cannot hold become obstacles (MovingAI has no
/// unknown).
pub fn encode(map: &Map, format: Format, path: &Path) -> Encoded {
    let image = None;
    let main = match format {
        Format::MovingAi => movingai::write(&map.cells),
        Format::Pgm => pgm::write_p5(&ros::trinary_pixels(&map.cells)),
        Format::Png => png::write_grey(&ros::trinary_pixels(&map.cells)),
        Format::Ascii => ascii::to_string(&map.cells).into_bytes(),
        Format::RosYaml => {
            let stem = path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("map")
                .to_string();
            let image_name = format!("{stem}.pgm");
            let yaml = ros::write_yaml(map, &image_name);
            let pixels = pgm::write_p5(&ros::trinary_pixels(&map.cells));
            return Encoded {
                main: yaml.into_bytes(),
                image: Some((image_name, pixels)),
            };
        }
    };
    Encoded { main, image }
}

/// How far into a file its provenance lines are looked for: [`notes`] reads no further.
pub const NOTES_BYTES: u64 = 64 << 10;

/// Returns a map file's provenance: its leading comment lines, without their marks (an ASCII map's `;`
/// lines, a YAML's `#` lines before its first field, a PGM header's `#` comments). PNG and MovingAI
/// files have none that swarmex reads.
pub fn notes(bytes: &[u8], format: Format) -> Vec<String> {
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(NOTES_BYTES as usize)]);
    let marked = |mark: char| -> Vec<String> {
        text.lines()
            .map(str::trim)
            .take_while(|l| l.starts_with(mark) || l.is_empty())
            .filter_map(|l| l.strip_prefix(mark))
            .map(|l| l.trim().to_string())
            .collect()
    };
    match format {
        Format::Ascii => marked(';'),
        Format::RosYaml => marked('#'),
        Format::Pgm => text
            .lines()
            .skip(1)
            .take_while(|l| l.trim_start().starts_with('#'))
            .map(|l| l.trim_start()[1..].trim().to_string())
            .filter(|l| l != "swarmex")
            .collect(),
        Format::Png | Format::MovingAi => Vec::new(),
    }
}

/// Writes `notes` into an encoded file as its format's comments (an ASCII map's `;` lines, a YAML's
/// `#` lines, a PGM header's `#` comments); returns false for a format that has none (MovingAI, PNG).
pub fn add_notes(encoded: &mut Encoded, format: Format, notes: &[String]) -> bool {
    let lines = |mark: &str| -> Vec<u8> {
        notes
            .iter()
            .flat_map(|n| format!("{mark} {n}\n").into_bytes())
            .collect()
    };
    match format {
        Format::Ascii => encoded.main.splice(0..0, lines(";")).for_each(drop),
        Format::RosYaml => encoded.main.splice(0..0, lines("#")).for_each(drop),
        // After the magic number's line.
        Format::Pgm => {
            let at = encoded
                .main
                .iter()
                .position(|&b| b == b'\n')
                .map_or(0, |i| i + 1);
            encoded.main.splice(at..at, lines("#")).for_each(drop);
        }
        Format::Png | Format::MovingAi => return notes.is_empty(),
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extent_is_the_known_part_with_a_margin() {
        let text = "????????\n????????\n??#..???\n??...???\n????????\n";
        let cells = ascii::parse_with(
            text,
            |c| match c {
                '.' => Some(MapCell::Free),
                '#' => Some(MapCell::Obstacle),
                '?' => Some(MapCell::Unknown),
                _ => None,
            },
            "map cells",
        )
        .unwrap();
        let map = Map::new(cells);
        let e = |margin| {
            let e = map.extent(margin);
            (e.x, e.y, e.width, e.height)
        };
        assert_eq!(e(0), (2, 2, 3, 2));
        assert_eq!(e(1), (1, 1, 5, 4));
        assert_eq!(e(9), (0, 0, 8, 5), "clamped to the map");
        let unknown = Map::new(Grid::new(4, 3, MapCell::Unknown));
        assert_eq!(
            unknown.extent(2),
            Extent {
                x: 0,
                y: 0,
                width: 4,
                height: 3
            }
        );
    }
}
