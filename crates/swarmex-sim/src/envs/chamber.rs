//! Chamber: rooms joined by doorways, like an office floor.
//!
//! `layout = "grid"` (the default): `rows` x `columns` rooms with 1-cell walls, their sizes equal up to a
//! random few cells each way; every wall between two neighbouring rooms has `doors` doorways `doorway`
//! cells wide, at random places, never at a corner. With `corridor = W`, a corridor `W` cells wide runs
//! across the floor between every two rows of rooms, and the rooms on either side open onto it through
//! their doorways instead of onto each other.
//!
//! `layout = "tree"`: swarmex's first Chamber, a recursive division: a rectangle is cut by a wall with one
//! doorway, and each side in turn, until rooms are about 6 cells across; the rooms then form a tree.

use super::values::{bad, whole};
use super::{GenError, KeyDoc};
use rand::seq::{index, IndexedRandom};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::fmt;
use swarmex_grid::{Grid, Terrain};

/// The chamber generator's keys.
pub(crate) const KEYS: [KeyDoc; 6] = [
    KeyDoc {
        key: "rows",
        default: "3",
        accepts: "1 or more",
        meaning: "rows of rooms (grid layout)",
        share: false,
    },
    KeyDoc {
        key: "columns",
        default: "3",
        accepts: "1 or more",
        meaning: "rooms per row (grid layout)",
        share: false,
    },
    KeyDoc {
        key: "doorway",
        default: "3",
        accepts: "1 or more, as the walls allow",
        meaning: "doorway width in cells",
        share: false,
    },
    KeyDoc {
        key: "doors",
        default: "1",
        accepts: "1 or more, as the walls allow",
        meaning: "doorways in each wall between two rooms (grid layout)",
        share: false,
    },
    KeyDoc {
        key: "corridor",
        default: "0",
        accepts: "0 (none) or a width",
        meaning: "a corridor this wide between every two rows of rooms (grid layout)",
        share: false,
    },
    KeyDoc {
        key: "layout",
        default: "grid",
        accepts: "grid or tree",
        meaning: "a grid of rooms, or the recursive division of swarmex's first Chamber",
        share: false,
    },
];

/// How the floor is cut into rooms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChamberLayout {
    /// Rows and columns of rooms, every neighbouring pair joined.
    Grid,
    /// Recursive division: each wall has one doorway, so the rooms form a tree.
    Tree,
}

impl fmt::Display for ChamberLayout {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ChamberLayout::Grid => "grid",
            ChamberLayout::Tree => "tree",
        })
    }
}

/// The parameters of a chamber map.
#[derive(Clone, Debug, PartialEq)]
pub struct ChamberParams {
    /// Rows of rooms.
    pub rows: usize,
    /// Rooms per row.
    pub columns: usize,
    /// Doorway width in cells.
    pub doorway: usize,
    /// Doorways per wall between two rooms.
    pub doors: usize,
    /// Width of the corridor between rows of rooms; 0 for none.
    pub corridor: usize,
    /// How the floor is cut into rooms.
    pub layout: ChamberLayout,
}

impl Default for ChamberParams {
    fn default() -> Self {
        ChamberParams {
            rows: 3,
            columns: 3,
            doorway: 3,
            doors: 1,
            corridor: 0,
            layout: ChamberLayout::Grid,
        }
    }
}

/// The smallest room side of the grid layout.
const MIN_SIDE: usize = 3;
/// The tree layout's smallest room side.
const TREE_ROOM: usize = 6;

impl ChamberParams {
    pub(crate) fn set(&mut self, key: &str, value: &str) -> Result<(), GenError> {
        let most = super::values::MAX_SIDE;
        match key {
            "rows" => self.rows = whole(key, value, 1, most)?,
            "columns" => self.columns = whole(key, value, 1, most)?,
            "doorway" => self.doorway = whole(key, value, 1, most)?,
            "doors" => self.doors = whole(key, value, 1, most)?,
            "corridor" => self.corridor = whole(key, value, 0, most)?,
            "layout" => {
                self.layout = match value.trim() {
                    "grid" => ChamberLayout::Grid,
                    "tree" => ChamberLayout::Tree,
                    _ => return Err(bad(key, value, "grid or tree")),
                }
            }
            _ => unreachable!("only the chamber's keys reach it"),
        }
        Ok(())
    }

    pub(crate) fn value(&self, key: &str) -> Option<String> {
        Some(match key {
            "rows" => self.rows.to_string(),
            "columns" => self.columns.to_string(),
            "doorway" => self.doorway.to_string(),
            "doors" => self.doors.to_string(),
            "corridor" => self.corridor.to_string(),
            "layout" => self.layout.to_string(),
            _ => return None,
        })
    }

    /// The cells between two rows of rooms: a wall, or a wall, the corridor and a wall.
    fn separator(&self) -> usize {
        match self.corridor {
            0 => 1,
            w => w + 2,
        }
    }

    /// The length a wall needs for its doorways: a solid cell at each end and between doorways.
    fn wall_need(&self) -> usize {
        self.doors * self.doorway + self.doors + 1
    }

    /// The rooms' smallest sides `(across, down)`: enough for the doorways of the walls they have.
    fn min_sides(&self) -> (usize, usize) {
        let need = self.wall_need();
        let across = if self.rows > 1 { need } else { MIN_SIDE };
        let down = if self.columns > 1 { need } else { MIN_SIDE };
        (across.max(MIN_SIDE), down.max(MIN_SIDE))
    }

    pub(crate) fn fit(
        &self,
        (width, height): (usize, usize),
        given: &[&'static str],
    ) -> Result<(), GenError> {
        let value = |k: &str| self.value(k).unwrap_or_default();
        if self.layout == ChamberLayout::Tree {
            if let Some(k) = ["rows", "columns", "corridor"]
                .into_iter()
                .find(|k| given.contains(k))
            {
                return Err(bad(
                    k,
                    &value(k),
                    "no value with layout = tree, whose recursive division decides the rooms",
                ));
            }
            if self.doors != 1 {
                return Err(bad("doors", &value("doors"), "1 with layout = tree"));
            }
            if self.doorway > TREE_ROOM {
                return Err(bad(
                    "doorway",
                    &value("doorway"),
                    format!("at most {TREE_ROOM} with layout = tree"),
                ));
            }
            return Ok(());
        }
        if self.corridor > 0 && self.rows < 2 {
            return Err(bad(
                "corridor",
                &value("corridor"),
                "0 with rows = 1: a corridor runs between two rows of rooms",
            ));
        }
        let sep = self.separator();
        let across = (width - 2 + 1) / self.columns;
        let down = (height - 2 + sep) / self.rows;
        // A room's side with its wall (or separator): `across - 1` and `down - sep`.
        if across < MIN_SIDE + 1 {
            return Err(bad(
                "columns",
                &value("columns"),
                format!(
                    "at most {} on a {width}-cell-wide map (rooms at least {MIN_SIDE} cells wide)",
                    (width - 1) / (MIN_SIDE + 1)
                ),
            ));
        }
        if down < MIN_SIDE + sep {
            let key = if self.corridor > 0 {
                "corridor"
            } else {
                "rows"
            };
            return Err(bad(
                key,
                &value(key),
                format!(
                    "rows = {} with corridor = {} leave rooms under {MIN_SIDE} cells tall on a {height}-cell-tall map; at most {} rows",
                    self.rows,
                    self.corridor,
                    (height - 2 + sep) / (MIN_SIDE + sep)
                ),
            ));
        }
        let (need_across, need_down) = self.min_sides();
        let (room_w, room_h) = (across - 1, down - sep);
        if room_w < need_across || room_h < need_down {
            let wall = if room_w < need_across { room_w } else { room_h };
            let widest = wall.saturating_sub(self.doors + 1) / self.doors;
            return Err(bad(
                "doorway",
                &value("doorway"),
                format!(
                    "doorways that fit the walls: {} of width {} need walls of {} cells, and the walls between \
                     these rooms are {} cells long; at most doorway = {widest} with doors = {}",
                    self.doors,
                    self.doorway,
                    self.wall_need(),
                    wall,
                    self.doors
                ),
            ));
        }
        Ok(())
    }

    pub(crate) fn carve(&self, grid: &mut Grid<Terrain>, rng: &mut ChaCha8Rng) {
        match self.layout {
            ChamberLayout::Grid => self.carve_grid(grid, rng),
            ChamberLayout::Tree => {
                super::border(grid);
                let (w, h) = (grid.width(), grid.height());
                divide(
                    grid,
                    rng,
                    self.doorway,
                    Rect {
                        x0: 1,
                        y0: 1,
                        wd: w - 2,
                        ht: h - 2,
                    },
                );
            }
        }
    }

    fn carve_grid(&self, grid: &mut Grid<Terrain>, rng: &mut ChaCha8Rng) {
        let (w, h) = (grid.width(), grid.height());
        let sep = self.separator();
        let (need_across, need_down) = self.min_sides();
        let widths = split(w - 2 - (self.columns - 1), self.columns, need_across, rng);
        let heights = split(h - 2 - (self.rows - 1) * sep, self.rows, need_down, rng);
        let starts = |sizes: &[usize], gap: usize| {
            let mut at = 1;
            sizes
                .iter()
                .map(|&s| {
                    let start = at;
                    at += s + gap;
                    start
                })
                .collect::<Vec<_>>()
        };
        let (xs, ys) = (starts(&widths, 1), starts(&heights, sep));
        grid.fill(Terrain::Obstacle);
        let mut open = |x: usize, y: usize| {
            let c = grid.index(x, y);
            grid[c] = Terrain::Free;
        };
        for (&y0, &ht) in ys.iter().zip(&heights) {
            for (&x0, &wd) in xs.iter().zip(&widths) {
                for y in y0..y0 + ht {
                    for x in x0..x0 + wd {
                        open(x, y);
                    }
                }
            }
        }
        if self.corridor > 0 {
            for j in 0..self.rows - 1 {
                let y0 = ys[j] + heights[j] + 1;
                for y in y0..y0 + self.corridor {
                    for x in 1..w - 1 {
                        open(x, y);
                    }
                }
            }
        }
        // Doorways between rooms side by side.
        for j in 0..self.rows {
            for i in 0..self.columns - 1 {
                let x = xs[i] + widths[i];
                for at in self.doorways(heights[j], rng) {
                    for y in ys[j] + at..ys[j] + at + self.doorway {
                        open(x, y);
                    }
                }
            }
        }
        // Doorways between rows: through the wall between them, or onto the corridor from either side.
        for j in 0..self.rows - 1 {
            let below = ys[j] + heights[j];
            let walls = if self.corridor > 0 {
                vec![below, below + self.corridor + 1]
            } else {
                vec![below]
            };
            for y in walls {
                for i in 0..self.columns {
                    for at in self.doorways(widths[i], rng) {
                        for x in xs[i] + at..xs[i] + at + self.doorway {
                            open(x, y);
                        }
                    }
                }
            }
        }
    }

    /// The doorways' offsets along a wall `len` cells long: uniformly random among the placements that
    /// keep a solid cell at each end and between doorways.
    fn doorways(&self, len: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
        let (d, k) = (self.doors, self.doorway);
        let slack = len - self.wall_need();
        // Stars and bars: `d` bars among `slack + d` places split the slack into `d + 1` gaps.
        let mut bars = index::sample(rng, slack + d, d).into_vec();
        bars.sort_unstable();
        // Door `m` starts after the end's solid cell, the `b - m` slack cells before its bar, and the `m`
        // doorways before it with a solid cell each: 1 + (b - m) + m (k + 1).
        bars.iter()
            .enumerate()
            .map(|(m, &b)| 1 + b + m * k)
            .collect()
    }
}

/// Splits `total` cells into `parts` sizes of at least `min`: equal, the remainder to random parts, then
/// each boundary moved by a random few cells (up to a fifth of a size).
fn split(total: usize, parts: usize, min: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
    let base = total / parts;
    let mut sizes = vec![base; parts];
    for _ in 0..total % parts {
        sizes[rng.random_range(0..parts)] += 1;
    }
    let reach = base / 5;
    if reach > 0 {
        for i in 0..parts - 1 {
            let shift = rng.random_range(0..=2 * reach) as isize - reach as isize;
            let (a, b) = (sizes[i] as isize + shift, sizes[i + 1] as isize - shift);
            if a >= min as isize && b >= min as isize {
                sizes[i] = a as usize;
                sizes[i + 1] = b as usize;
            }
        }
    }
    sizes
}

/// A free rectangle of the tree layout.
#[derive(Clone, Copy)]
struct Rect {
    x0: usize,
    y0: usize,
    wd: usize,
    ht: usize,
}

/// Divides the free rectangle by one wall with a doorway `door` cells wide, then each side in turn; no wall
/// ends in front of an earlier doorway.
fn divide(grid: &mut Grid<Terrain>, rng: &mut ChaCha8Rng, door: usize, r: Rect) {
    let Rect { x0, y0, wd, ht } = r;
    let can_split_x = wd > 2 * TREE_ROOM;
    let can_split_y = ht > 2 * TREE_ROOM;
    if !can_split_x && !can_split_y
        || (wd < 2 * TREE_ROOM + 4 && ht < 2 * TREE_ROOM + 4 && rng.random_bool(0.3))
    {
        return;
    }
    let vertical = if can_split_x && can_split_y {
        wd > ht || (wd == ht && rng.random_bool(0.5))
    } else {
        can_split_x
    };
    let is_free = |grid: &Grid<Terrain>, x: isize, y: isize| {
        grid.checked_index(x, y)
            .is_some_and(|c| grid[c] == Terrain::Free)
    };
    if vertical {
        // A wall at column x, from y0 to y0 + ht - 1; its ends must not face a doorway.
        let options: Vec<usize> = (x0 + TREE_ROOM..x0 + wd - TREE_ROOM)
            .filter(|&x| {
                !is_free(grid, x as isize, y0 as isize - 1)
                    && !is_free(grid, x as isize, (y0 + ht) as isize)
            })
            .collect();
        let Some(&x) = options.choose(rng) else {
            return;
        };
        let at = rng.random_range(y0..y0 + ht - door + 1);
        for y in y0..y0 + ht {
            if !(at..at + door).contains(&y) {
                let c = grid.index(x, y);
                grid[c] = Terrain::Obstacle;
            }
        }
        divide(
            grid,
            rng,
            door,
            Rect {
                x0,
                y0,
                wd: x - x0,
                ht,
            },
        );
        divide(
            grid,
            rng,
            door,
            Rect {
                x0: x + 1,
                y0,
                wd: x0 + wd - x - 1,
                ht,
            },
        );
    } else {
        let options: Vec<usize> = (y0 + TREE_ROOM..y0 + ht - TREE_ROOM)
            .filter(|&y| {
                !is_free(grid, x0 as isize - 1, y as isize)
                    && !is_free(grid, (x0 + wd) as isize, y as isize)
            })
            .collect();
        let Some(&y) = options.choose(rng) else {
            return;
        };
        let at = rng.random_range(x0..x0 + wd - door + 1);
        for x in x0..x0 + wd {
            if !(at..at + door).contains(&x) {
                let c = grid.index(x, y);
                grid[c] = Terrain::Obstacle;
            }
        }
        divide(
            grid,
            rng,
            door,
            Rect {
                x0,
                y0,
                wd,
                ht: y - y0,
            },
        );
        divide(
            grid,
            rng,
            door,
            Rect {
                x0,
                y0: y + 1,
                wd,
                ht: y0 + ht - y - 1,
            },
        );
    }
}
