//! The plain ASCII map format: one line per row, `#` for an obstacle, `.` for a free cell.
//!
//! Every row must have the same length. Lines may end in LF or CRLF; blank lines at the end of the file are
//! ignored, anywhere else they are a ragged row. Lines that start with `;` before the first row are
//! comments (swarmex's generated maps say there what made them); errors still count them as lines.

use crate::{CellChar, Grid, Terrain};
use thiserror::Error;

/// Why a text is not a valid ASCII map. Lines and columns count from 1.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum AsciiError {
    /// The text holds no row at all.
    #[error("the map is empty: expected rows of '#' (obstacle) and '.' (free)")]
    Empty,
    /// A row is longer or shorter than the first one.
    #[error("line {line}: row has {found} cells, expected {expected} like line 1")]
    Ragged {
        /// The offending line.
        line: usize,
        /// The width of the first row.
        expected: usize,
        /// The width of this row.
        found: usize,
    },
    /// A character that stands for no cell.
    #[error("line {line}, column {column}: unexpected character {found:?}, expected {expected}")]
    BadChar {
        /// The offending line.
        line: usize,
        /// The offending column.
        column: usize,
        /// The character found.
        found: char,
        /// The characters that stand for cells, in words.
        expected: &'static str,
    },
}

/// Parses an ASCII map into ground truth, or says where and why it is malformed.
pub fn parse(text: &str) -> Result<Grid<Terrain>, AsciiError> {
    parse_with(
        text,
        |ch| match ch {
            '.' => Some(Terrain::Free),
            '#' => Some(Terrain::Obstacle),
            _ => None,
        },
        "'#' (obstacle) or '.' (free)",
    )
}

/// Parses a grid of any cell type, one character per cell: `decode` returns the cell a character stands
/// for, or `None` for a character that stands for none, which is an error naming `expected`.
pub fn parse_with<T>(
    text: &str,
    decode: impl Fn(char) -> Option<T>,
    expected: &'static str,
) -> Result<Grid<T>, AsciiError> {
    let mut lines: Vec<&str> = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .collect();
    let comments = lines.iter().take_while(|l| l.starts_with(';')).count();
    lines.drain(..comments);
    while lines.last().is_some_and(|l| l.is_empty()) {
        lines.pop();
    }
    let Some(first) = lines.first() else {
        return Err(AsciiError::Empty);
    };
    let width = first.chars().count();
    let mut cells = Vec::with_capacity(width * lines.len());
    for (row, line) in lines.iter().enumerate() {
        let mut found = 0;
        for (col, ch) in line.chars().enumerate() {
            cells.push(decode(ch).ok_or(AsciiError::BadChar {
                line: comments + row + 1,
                column: col + 1,
                found: ch,
                expected,
            })?);
            found += 1;
        }
        if found != width {
            return Err(AsciiError::Ragged {
                line: comments + row + 1,
                expected: width,
                found,
            });
        }
    }
    Ok(Grid::from_vec(width, lines.len(), cells).expect("every row has `width` cells"))
}

/// Returns the comment lines at the start of an ASCII map, without their `;` and surrounding spaces.
pub fn comments(text: &str) -> Vec<&str> {
    text.lines()
        .take_while(|l| l.starts_with(';'))
        .map(|l| l[1..].trim())
        .collect()
}

/// Writes a grid in the ASCII format, each row ending in LF. `parse(&to_string(g)) == g` for ground truth.
pub fn to_string<T: CellChar>(grid: &Grid<T>) -> String {
    let mut out = String::with_capacity((grid.width() + 1) * grid.height());
    for row in grid.cells().chunks(grid.width().max(1)) {
        out.extend(row.iter().map(CellChar::to_char));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn reads_crlf_and_trailing_blank_lines() {
        let g = parse("##\r\n.#\r\n\r\n\n").unwrap();
        assert_eq!((g.width(), g.height()), (2, 2));
        assert_eq!(g[2], Terrain::Free);
    }

    #[test]
    fn names_the_line_and_column_of_errors() {
        assert_eq!(parse(""), Err(AsciiError::Empty));
        assert_eq!(parse("\n\n"), Err(AsciiError::Empty));
        assert_eq!(
            parse("###\n#.\n"),
            Err(AsciiError::Ragged {
                line: 2,
                expected: 3,
                found: 2
            })
        );
        assert_eq!(
            parse("###\n\n###\n"),
            Err(AsciiError::Ragged {
                line: 2,
                expected: 3,
                found: 0
            })
        );
        assert_eq!(
            parse("###\n#x#\n"),
            Err(AsciiError::BadChar {
                line: 2,
                column: 2,
                found: 'x',
                expected: "'#' (obstacle) or '.' (free)",
            })
        );
        let commented = parse("; made by hand\n;\n###\n#x#\n").unwrap_err();
        assert!(matches!(
            commented,
            AsciiError::BadChar {
                line: 4,
                column: 2,
                ..
            }
        ));
        assert_eq!(parse("; a\n#.\n").unwrap(), parse("#.\n").unwrap());
        assert_eq!(
            comments("; one\n;two \n#\n; not a comment\n"),
            ["one", "two"]
        );
        assert_eq!(parse("; only a comment\n"), Err(AsciiError::Empty));
        let msg = parse("#@").unwrap_err().to_string();
        assert!(msg.contains("line 1, column 2"), "{msg}");
    }

    proptest! {
        #[test]
        fn round_trips(w in 1usize..20, h in 1usize..20, seed in any::<u64>()) {
            let cells = (0..w * h)
                .map(|i| if (seed >> (i % 64)) & 1 == 1 { Terrain::Obstacle } else { Terrain::Free })
                .collect();
            let g = Grid::from_vec(w, h, cells).unwrap();
            prop_assert_eq!(parse(&to_string(&g)).unwrap(), g);
        }

        #[test]
        fn never_panics(text in ".{0,200}") {
            let _ = parse(&text);
        }
    }
}
