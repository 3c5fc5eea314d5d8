//! The MovingAI grid benchmark format (`.map`): four header lines, `type octile`, `height H`, `width W`
//! and `map`, then H rows of W characters, row 0 at the top.
//!
//! `.` and `G` are free; `@` and `O` (out of bounds) and `T` (trees) are obstacles; `S` (swamp) is
//! free; `W` (water) is an obstacle unless [`crate::Water::Free`] is asked for. Lines may end in LF or
//! CRLF.

use crate::{check_size, MapCell, Place, Problem, ReadOptions, Water};
use swarmex_grid::Grid;

/// Splits bytes into lines without their LF or CRLF; a final newline does not start a line.
fn lines(bytes: &[u8]) -> Vec<&[u8]> {
    let mut lines: Vec<&[u8]> = bytes
        .split(|&b| b == b'\n')
        .map(|l| l.strip_suffix(b"\r").unwrap_or(l))
        .collect();
    if lines.last().is_some_and(|l| l.is_empty()) {
        lines.pop();
    }
    lines
}

/// Shows a line in a message, shortened.
fn shown(line: &[u8]) -> String {
    let text = String::from_utf8_lossy(line);
    let mut s: String = text.chars().take(40).collect();
    if text.chars().count() > 40 {
        s.push_str("...");
    }
    format!("{s:?}")
}

/// Reads header line `n` (from 1), which must be `key VALUE`; returns VALUE.
fn header<'a>(lines: &[&'a [u8]], n: usize, key: &str, expected: &str) -> Result<&'a str, Problem> {
    let Some(line) = lines.get(n - 1) else {
        return Err(Problem::line(
            n,
            format!("the file ends before header line {n}: expected {expected}"),
        ));
    };
    let text = std::str::from_utf8(line).map_err(|_| {
        Problem::line(
            n,
            format!("expected {expected}, found bytes that are not text"),
        )
    })?;
    let mut words = text.split_whitespace();
    match (words.next(), words.next(), words.next()) {
        (Some(k), Some(v), None) if k == key => Ok(v),
        _ => {
            let hint = if key == "height" && text.trim_start().starts_with("width") {
                " (height comes before width)"
            } else {
                ""
            };
            Err(Problem::line(
                n,
                format!("expected {expected}{hint}, found {}", shown(line)),
            ))
        }
    }
}

fn dimension(lines: &[&[u8]], n: usize, key: &str) -> Result<u64, Problem> {
    let value = header(lines, n, key, &format!("`{key} N`"))?;
    value
        .parse::<u64>()
        .map_err(|_| Problem::line(n, format!("{key} {value:?}: expected a whole number")))
}

/// Parses a MovingAI map.
pub fn parse(bytes: &[u8], options: &ReadOptions) -> Result<Grid<MapCell>, Problem> {
    let lines = lines(bytes);
    header(&lines, 1, "type", "`type octile`")?;
    let height = dimension(&lines, 2, "height")?;
    let width = dimension(&lines, 3, "width")?;
    check_size(width, height, options, Place::Line(2))?;
    match lines.get(3) {
        Some(l) if l.trim_ascii() == b"map" => {}
        Some(l) => {
            return Err(Problem::line(
                4,
                format!("expected `map`, found {}", shown(l)),
            ))
        }
        None => return Err(Problem::line(4, "the file ends before the `map` line")),
    }
    // Every cell is a byte of the file: a header larger than the file is refused before anything is
    // allocated for it.
    if width.saturating_mul(height) > bytes.len() as u64 {
        return Err(Problem::line(
            2,
            format!(
                "the header says {width} x {height} = {} cells, but the whole file is {} bytes",
                width.saturating_mul(height),
                bytes.len()
            ),
        ));
    }
    let (width, height) = (width as usize, height as usize);
    let rows = &lines[4..];
    let mut cells = Vec::with_capacity(width * height);
    for y in 0..height {
        let n = y + 5;
        let Some(row) = rows.get(y) else {
            return Err(Problem::line(
                n,
                format!(
                    "the file ends after {y} of {height} rows: the header says height {height}"
                ),
            ));
        };
        if row.len() != width {
            return Err(Problem::line(
                n,
                format!(
                    "row {y} has {} cells, expected {width} (the header's width)",
                    row.len()
                ),
            ));
        }
        for (x, &b) in row.iter().enumerate() {
            cells.push(match b {
                b'.' | b'G' | b'S' => MapCell::Free,
                b'@' | b'O' | b'T' => MapCell::Obstacle,
                b'W' => match options.water {
                    Water::Obstacle => MapCell::Obstacle,
                    Water::Free => MapCell::Free,
                },
                _ => {
                    let found = if b.is_ascii_graphic() || b == b' ' {
                        format!("{:?}", b as char)
                    } else {
                        format!("byte 0x{b:02x}")
                    };
                    return Err(Problem {
                        place: Place::LineColumn(n, x + 1),
                        message: format!(
                            "unexpected {found}, expected one of . G S (free), @ O T W (obstacle)"
                        ),
                    });
                }
            });
        }
    }
    if let Some(extra) = rows[height..]
        .iter()
        .position(|l| !l.trim_ascii().is_empty())
    {
        return Err(Problem::line(
            height + 5 + extra,
            format!("a row beyond the header's height {height}"),
        ));
    }
    Ok(Grid::from_vec(width, height, cells).expect("height rows of width cells"))
}

/// Writes a map in the MovingAI format: free `.`, obstacles and unknown cells `@`.
pub fn write(cells: &Grid<MapCell>) -> Vec<u8> {
    let mut out = format!(
        "type octile\nheight {}\nwidth {}\nmap\n",
        cells.height(),
        cells.width()
    )
    .into_bytes();
    for row in cells.cells().chunks(cells.width().max(1)) {
        out.extend(row.iter().map(|c| match c {
            MapCell::Free => b'.',
            MapCell::Obstacle | MapCell::Unknown => b'@',
        }));
        out.push(b'\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Grid<MapCell>, Problem> {
        parse(text.as_bytes(), &ReadOptions::default())
    }

    #[test]
    fn reads_every_terrain_and_crlf() {
        let g = read("type octile\r\nheight 2\r\nwidth 4\r\nmap\r\n.GST\r\n@OW.\r\n").unwrap();
        assert_eq!(format!("{g:?}"), "Grid 4x2\n...#\n###.\n");
        let water = ReadOptions {
            water: Water::Free,
            ..ReadOptions::default()
        };
        let g = parse(b"type octile\nheight 1\nwidth 1\nmap\nW\n", &water).unwrap();
        assert_eq!(g[0], MapCell::Free);
    }

    #[test]
    fn names_the_line_of_every_problem() {
        let err = |t: &str| read(t).unwrap_err();
        assert_eq!(err("").place, Place::Line(1));
        let e = err("type octile\nwidth 2\nheight 2\nmap\n..\n..\n");
        assert!(e.message.contains("height comes before width"), "{e:?}");
        assert_eq!(
            err("type octile\nheight x\nwidth 2\nmap\n").place,
            Place::Line(2)
        );
        let e = err("type octile\nheight 3\nwidth 2\nmap\n..\n..\n");
        assert_eq!(e.place, Place::Line(7));
        assert!(e.message.contains("2 of 3 rows"));
        let e = err("type octile\nheight 2\nwidth 2\nmap\n..\n...\n");
        assert_eq!(e.place, Place::Line(6));
        let e = err("type octile\nheight 1\nwidth 2\nmap\n.x\n");
        assert_eq!(e.place, Place::LineColumn(5, 2));
        let e = err("type octile\nheight 1\nwidth 2\nmap\n..\n..\n");
        assert!(e.message.contains("beyond"));
        assert!(err("type octile\nheight 0\nwidth 2\nmap\n")
            .message
            .contains("at least one"));
        let e = err("type octile\nheight 100000\nwidth 100000\nmap\n");
        assert!(e.message.contains("over the limit"), "{e:?}");
        assert_eq!(
            err("type octile\nheight 1\nwidth 1\nmop\n.\n").place,
            Place::Line(4)
        );
    }

    #[test]
    fn a_header_larger_than_the_file_is_refused_before_allocating() {
        let huge = ReadOptions {
            max_cells: u64::MAX,
            ..ReadOptions::default()
        };
        let e = parse(
            b"type octile\nheight 100000\nwidth 100000\nmap\n....\n",
            &huge,
        )
        .unwrap_err();
        assert_eq!(e.place, Place::Line(2));
        assert!(
            e.message
                .contains("10000000000 cells, but the whole file is"),
            "{}",
            e.message
        );
        let e = parse(
            b"type octile\nheight 18446744073709551615\nwidth 9\nmap\n",
            &huge,
        )
        .unwrap_err();
        assert!(e.message.contains("but the whole file is"), "{}", e.message);
        let e = crate::pgm::parse(b"P5\n100000 100000\n65535\n\0\0", &huge).unwrap_err();
        assert!(e.message.contains("only 3 bytes follow"), "{}", e.message);
    }

    #[test]
    fn round_trips() {
        let text = "type octile\nheight 2\nwidth 3\nmap\n.@.\n@..\n";
        let g = read(text).unwrap();
        assert_eq!(String::from_utf8(write(&g)).unwrap(), text);
    }
}
