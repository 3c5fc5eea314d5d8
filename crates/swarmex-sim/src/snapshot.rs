//! Planning snapshots: one planning moment written down as JSON, for `swarmex plan`.
//!
//! `{"rows": ["#####", "#.?.#", "#####"], "robots": [[1, 1], [3, 1]]}`: `#` known obstacle, `.` known free,
//! `?` unknown; robots stand on `.` cells, given as `[x, y]`.

use serde::Deserialize;
use swarmex_grid::{Grid, Knowledge};
use thiserror::Error;

/// A planning moment: the shared map and the robots' cells.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Snapshot {
    /// One string per map row.
    pub rows: Vec<String>,
    /// Each robot's `[x, y]`.
    pub robots: Vec<[i64; 2]>,
}

/// Why a snapshot cannot be planned from. Rows and columns count from 1, robots from 0.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SnapshotError {
    /// `rows` is empty or its first row is.
    #[error("\"rows\" is empty: expected rows of '#', '.' and '?'")]
    NoRows,
    /// A row's length differs from the first row's.
    #[error("rows[{row}] has {found} cells, expected {expected} like rows[0]")]
    Ragged {
        /// The row, from 0.
        row: usize,
        /// The first row's length.
        expected: usize,
        /// This row's length.
        found: usize,
    },
    /// A character other than `#`, `.` and `?`.
    #[error(
        "rows[{row}], column {column}: unexpected character {found:?}, expected '#', '.' or '?'"
    )]
    BadChar {
        /// The row, from 0.
        row: usize,
        /// The column, from 0 (the x coordinate).
        column: usize,
        /// The character.
        found: char,
    },
    /// No robots at all.
    #[error("\"robots\" is empty: expected at least one [x, y]")]
    NoRobots,
    /// A robot outside the map.
    #[error("robots[{robot}] = [{x}, {y}] is outside the {width}x{height} map")]
    Outside {
        /// The robot.
        robot: usize,
        /// Its x.
        x: i64,
        /// Its y.
        y: i64,
        /// Map width.
        width: usize,
        /// Map height.
        height: usize,
    },
    /// A robot not on a known free cell.
    #[error("robots[{robot}] = [{x}, {y}] stands on {found:?}, expected a known free cell '.'")]
    NotFree {
        /// The robot.
        robot: usize,
        /// Its x.
        x: i64,
        /// Its y.
        y: i64,
        /// The cell's character.
        found: char,
    },
    /// Two robots on one cell.
    #[error("robots[{robot}] = [{x}, {y}] shares its cell with robots[{other}]")]
    Shared {
        /// The later robot.
        robot: usize,
        /// The earlier robot.
        other: usize,
        /// x.
        x: i64,
        /// y.
        y: i64,
    },
}

impl Snapshot {
    /// Returns the knowledge map and the robots' cell indices, or what is wrong with the snapshot.
    pub fn to_map(&self) -> Result<(Grid<Knowledge>, Vec<usize>), SnapshotError> {
        let width = self.rows.first().map_or(0, |r| r.chars().count());
        if width == 0 {
            return Err(SnapshotError::NoRows);
        }
        let mut cells = Vec::with_capacity(width * self.rows.len());
        for (row, text) in self.rows.iter().enumerate() {
            let found = text.chars().count();
            if found != width {
                return Err(SnapshotError::Ragged {
                    row,
                    expected: width,
                    found,
                });
            }
            for (column, ch) in text.chars().enumerate() {
                cells.push(match ch {
                    '#' => Knowledge::Obstacle,
                    '.' => Knowledge::Free,
                    '?' => Knowledge::Unknown,
                    _ => {
                        return Err(SnapshotError::BadChar {
                            row,
                            column,
                            found: ch,
                        })
                    }
                });
            }
        }
        let grid =
            Grid::from_vec(width, self.rows.len(), cells).expect("rows are all `width` long");
        if self.robots.is_empty() {
            return Err(SnapshotError::NoRobots);
        }
        let mut robots: Vec<usize> = Vec::with_capacity(self.robots.len());
        for (robot, &[x, y]) in self.robots.iter().enumerate() {
            let Some(c) = grid.checked_index(x as isize, y as isize).filter(|_| {
                x >= 0 && y >= 0 && x < grid.width() as i64 && y < grid.height() as i64
            }) else {
                return Err(SnapshotError::Outside {
                    robot,
                    x,
                    y,
                    width: grid.width(),
                    height: grid.height(),
                });
            };
            if grid[c] != Knowledge::Free {
                return Err(SnapshotError::NotFree {
                    robot,
                    x,
                    y,
                    found: swarmex_grid::CellChar::to_char(&grid[c]),
                });
            }
            if let Some(other) = robots.iter().position(|&r| r == c) {
                return Err(SnapshotError::Shared { robot, other, x, y });
            }
            robots.push(c);
        }
        Ok((grid, robots))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snap(
        rows: &[&str],
        robots: &[[i64; 2]],
    ) -> Result<(Grid<Knowledge>, Vec<usize>), SnapshotError> {
        Snapshot {
            rows: rows.iter().map(|s| s.to_string()).collect(),
            robots: robots.to_vec(),
        }
        .to_map()
    }

    #[test]
    fn reads_a_snapshot() {
        let (g, r) = snap(&["#####", "#.?.#", "#####"], &[[1, 1], [3, 1]]).unwrap();
        assert_eq!(format!("{g:?}"), "Grid 5x3\n#####\n#.?.#\n#####\n");
        assert_eq!(r, vec![6, 8]);
    }

    #[test]
    fn rejects_bad_snapshots() {
        assert_eq!(snap(&[], &[[0, 0]]), Err(SnapshotError::NoRows));
        assert!(matches!(
            snap(&["..", "."], &[[0, 0]]),
            Err(SnapshotError::Ragged { row: 1, .. })
        ));
        assert!(matches!(
            snap(&[".x"], &[[0, 0]]),
            Err(SnapshotError::BadChar { column: 1, .. })
        ));
        assert_eq!(snap(&[".."], &[]), Err(SnapshotError::NoRobots));
        assert!(matches!(
            snap(&[".."], &[[2, 0]]),
            Err(SnapshotError::Outside { .. })
        ));
        assert!(matches!(
            snap(&[".."], &[[-1, 0]]),
            Err(SnapshotError::Outside { .. })
        ));
        assert!(matches!(
            snap(&[".#"], &[[1, 0]]),
            Err(SnapshotError::NotFree { found: '#', .. })
        ));
        assert!(matches!(
            snap(&[".?"], &[[1, 0]]),
            Err(SnapshotError::NotFree { found: '?', .. })
        ));
        assert!(matches!(
            snap(&[".."], &[[0, 0], [0, 0]]),
            Err(SnapshotError::Shared { other: 0, .. })
        ));
    }
}
