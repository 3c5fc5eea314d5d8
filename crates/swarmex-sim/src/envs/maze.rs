//! Maze: corridors on a lattice, joined by a random spanning tree, with a share of extra openings.
//!
//! The map is cut into lanes across and down: corridors `corridor` cells wide, walls `wall` cells
//! thick. Each crossing of a column lane and a row lane is a maze cell; a depth-first search from a random
//! cell opens the wall to a random unvisited neighbour until every cell is reached (a spanning tree, so
//! every branch is a dead end), then `loops` of the walls still closed are opened (each opening adds one
//! loop). Cells that the lanes leave over on the right and at the bottom join the border wall.

use super::values::{bad, share, Widths};
use super::{GenError, KeyDoc};
use rand::seq::{IndexedRandom, SliceRandom};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::collections::HashSet;
use swarmex_grid::{Grid, Terrain};

/// The maze generator's keys.
pub(crate) const KEYS: [KeyDoc; 3] = [
    KeyDoc {
        key: "corridor",
        default: "2-3",
        accepts: "a width W, or a range LO-HI to draw each lane's width from",
        meaning: "corridor width in cells",
        share: false,
    },
    KeyDoc {
        key: "wall",
        default: "1",
        accepts: "1 or more",
        meaning: "wall thickness in cells",
        share: false,
    },
    KeyDoc {
        key: "loops",
        default: "0",
        accepts: "0 to 1, or 0% to 100%",
        meaning: "share of the walls left closed by the spanning tree that are opened (0: a tree, no loops)",
        share: true,
    },
];

/// The parameters of a maze.
#[derive(Clone, Debug, PartialEq)]
pub struct MazeParams {
    /// Corridor widths: each lane's width is drawn from this range.
    pub corridor: Widths,
    /// Wall thickness in cells.
    pub wall: usize,
    /// Share of the closed walls opened after the spanning tree.
    pub loops: f64,
}

impl Default for MazeParams {
    fn default() -> Self {
        MazeParams {
            corridor: Widths { lo: 2, hi: 3 },
            wall: 1,
            loops: 0.0,
        }
    }
}

/// One lane: where it starts and how wide it is.
#[derive(Clone, Copy, Debug)]
struct Lane {
    start: usize,
    width: usize,
}

impl MazeParams {
    pub(crate) fn set(&mut self, key: &str, value: &str) -> Result<(), GenError> {
        let most = super::values::MAX_SIDE - 2;
        match key {
            "corridor" => self.corridor = Widths::parse(key, value, most)?,
            "wall" => self.wall = super::values::whole(key, value, 1, most)?,
            "loops" => self.loops = share(key, value, 1.0)?,
            _ => unreachable!("only the maze's keys reach it"),
        }
        Ok(())
    }

    pub(crate) fn value(&self, key: &str) -> Option<String> {
        match key {
            "corridor" => Some(self.corridor.to_string()),
            "wall" => Some(self.wall.to_string()),
            "loops" => Some(self.loops.to_string()),
            _ => None,
        }
    }

    /// How many lanes fit in `total` cells.
    fn lane_count(&self, total: usize) -> usize {
        let Widths { lo, hi } = self.corridor;
        2 * (total + self.wall) / (lo + hi + 2 * self.wall)
    }

    /// Two lanes must fit across and down, so that the maze has a choice to make.
    pub(crate) fn fit(&self, (width, height): (usize, usize)) -> Result<(), GenError> {
        let total = width.min(height) - 2;
        if self.lane_count(total) >= 2 {
            return Ok(());
        }
        let t = self.wall;
        if 2 + t > total {
            return Err(bad(
                "wall",
                &t.to_string(),
                format!(
                    "at most {} on a {width} x {height} map, so that two corridors and a wall fit",
                    total.saturating_sub(2).max(1)
                ),
            ));
        }
        Err(bad(
            "corridor",
            &self.corridor.to_string(),
            format!(
                "corridors that fit twice across a {width} x {height} map with wall = {t}: at most {} wide \
                 (for a range LO-HI, LO + HI at most {})",
                (total - t) / 2,
                total - t
            ),
        ))
    }

    /// Splits `total` cells into lanes (corridors) separated by walls, from cell 1.
    fn lanes(&self, total: usize, rng: &mut ChaCha8Rng) -> Vec<Lane> {
        let Widths { lo, hi } = self.corridor;
        let t = self.wall;
        let n = self.lane_count(total);
        let width_sum = total - (n - 1) * t;
        let mut widths = vec![lo; n];
        let mut extra = width_sum.min(n * hi) - n * lo;
        while extra > 0 {
            let k = rng.random_range(0..n);
            if widths[k] < hi {
                widths[k] += 1;
                extra -= 1;
            }
        }
        let mut at = 1;
        widths
            .into_iter()
            .map(|width| {
                let lane = Lane { start: at, width };
                at += width + t;
                lane
            })
            .collect()
    }

    pub(crate) fn carve(&self, grid: &mut Grid<Terrain>, rng: &mut ChaCha8Rng) {
        let (w, h) = (grid.width(), grid.height());
        grid.fill(Terrain::Obstacle);
        let cols = self.lanes(w - 2, rng);
        let rows = self.lanes(h - 2, rng);
        let (nc, nr) = (cols.len(), rows.len());
        let t = self.wall;
        let open =
            |grid: &mut Grid<Terrain>, xs: std::ops::Range<usize>, ys: std::ops::Range<usize>| {
                for y in ys {
                    for x in xs.clone() {
                        let c = grid.index(x, y);
                        grid[c] = Terrain::Free;
                    }
                }
            };
        for row in &rows {
            for col in &cols {
                open(
                    grid,
                    col.start..col.start + col.width,
                    row.start..row.start + row.width,
                );
            }
        }
        // The wall between maze cell (i, j) and its right (or lower) neighbour.
        let open_wall = |grid: &mut Grid<Terrain>, i: usize, j: usize, right: bool| {
            let (col, row) = (cols[i], rows[j]);
            if right {
                let x = col.start + col.width;
                open(grid, x..x + t, row.start..row.start + row.width);
            } else {
                let y = row.start + row.width;
                open(grid, col.start..col.start + col.width, y..y + t);
            }
        };
        let mut visited = vec![false; nc * nr];
        let mut stack = vec![(rng.random_range(0..nc), rng.random_range(0..nr))];
        visited[stack[0].1 * nc + stack[0].0] = true;
        let mut tree = HashSet::new();
        while let Some(&(i, j)) = stack.last() {
            let mut next = Vec::new();
            if i > 0 && !visited[j * nc + i - 1] {
                next.push((i - 1, j));
            }
            if i + 1 < nc && !visited[j * nc + i + 1] {
                next.push((i + 1, j));
            }
            if j > 0 && !visited[(j - 1) * nc + i] {
                next.push((i, j - 1));
            }
            if j + 1 < nr && !visited[(j + 1) * nc + i] {
                next.push((i, j + 1));
            }
            match next.choose(rng) {
                Some(&(a, b)) => {
                    visited[b * nc + a] = true;
                    let wall = (i.min(a), j.min(b), b == j);
                    open_wall(grid, wall.0, wall.1, wall.2);
                    tree.insert(wall);
                    stack.push((a, b));
                }
                None => {
                    stack.pop();
                }
            }
        }
        let mut closed: Vec<(usize, usize, bool)> = Vec::new();
        for j in 0..nr {
            for i in 0..nc {
                for right in [true, false] {
                    let exists = if right { i + 1 < nc } else { j + 1 < nr };
                    if exists && !tree.contains(&(i, j, right)) {
                        closed.push((i, j, right));
                    }
                }
            }
        }
        closed.shuffle(rng);
        let loops = (closed.len() as f64 * self.loops).round() as usize;
        for &(i, j, right) in closed.iter().take(loops) {
            open_wall(grid, i, j, right);
        }
    }
}
