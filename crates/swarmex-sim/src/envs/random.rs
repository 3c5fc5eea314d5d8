//! Random: blocks dropped anywhere inside the border, each refused if it would split the free space, until
//! `density` of the interior is obstacle.
//!
//! A block's shape is drawn from `blocks` (a list: a shape listed twice is drawn twice as often) and its
//! place uniformly among those where it fits inside the border; cells already obstacle are skipped. The
//! free space stays one region, never empty, so the whole map is reachable from anywhere. The last block
//! may pass the density by less than its own area.

use super::values::{bad, shapes, shapes_text, share, Shape};
use super::{GenError, KeyDoc};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;
use swarmex_grid::{Corners, Grid, Terrain};

/// The random generator's keys.
pub(crate) const KEYS: [KeyDoc; 2] = [
    KeyDoc {
        key: "density",
        default: "0.2",
        accepts: "0 to 0.5, or 0% to 50%",
        meaning: "share of the interior (inside the border) that is obstacle",
        share: true,
    },
    KeyDoc {
        key: "blocks",
        default: "1x1,1x1,2x2,3x3,4x4,5x5",
        accepts: "shapes WxH separated by commas",
        meaning:
            "the block shapes, drawn uniformly from the list (repeat one to draw it more often)",
        share: false,
    },
];

/// The most of the interior a random map may fill.
const MAX_DENSITY: f64 = 0.5;

/// The parameters of a random map.
#[derive(Clone, Debug, PartialEq)]
pub struct RandomParams {
    /// Share of the interior that is obstacle.
    pub density: f64,
    /// The shapes blocks are drawn from.
    pub blocks: Vec<Shape>,
}

impl Default for RandomParams {
    fn default() -> Self {
        RandomParams {
            density: 0.2,
            blocks: shapes("blocks", KEYS[1].default, 5).expect("the default shapes are valid"),
        }
    }
}

impl RandomParams {
    pub(crate) fn set(&mut self, key: &str, value: &str) -> Result<(), GenError> {
        match key {
            "density" => self.density = share(key, value, MAX_DENSITY)?,
            "blocks" => self.blocks = shapes(key, value, super::values::MAX_SIDE - 2)?,
            _ => unreachable!("only the random map's keys reach it"),
        }
        Ok(())
    }

    pub(crate) fn value(&self, key: &str) -> Option<String> {
        match key {
            "density" => Some(self.density.to_string()),
            "blocks" => Some(shapes_text(&self.blocks)),
            _ => None,
        }
    }

    /// Every block must fit inside the border.
    pub(crate) fn fit(&self, (width, height): (usize, usize)) -> Result<(), GenError> {
        match self
            .blocks
            .iter()
            .find(|s| s.width > width - 2 || s.height > height - 2)
        {
            Some(s) => Err(bad(
                "blocks",
                &shapes_text(&self.blocks),
                format!(
                    "shapes that fit inside the border of a {width} x {height} map, at most {} x {}; {}x{} does not",
                    width - 2,
                    height - 2,
                    s.width,
                    s.height
                ),
            )),
            None => Ok(()),
        }
    }

    pub(crate) fn carve(
        &self,
        grid: &mut Grid<Terrain>,
        rng: &mut ChaCha8Rng,
    ) -> Result<(), GenError> {
        super::border(grid);
        let (w, h) = (grid.width(), grid.height());
        let interior = (w - 2) * (h - 2);
        let target = (interior as f64 * self.density).floor() as usize;
        let mut filled = 0;
        let mut attempts = 0;
        let mut search = Search::default();
        while filled < target && attempts < interior * 20 {
            attempts += 1;
            let Shape {
                width: bw,
                height: bh,
            } = self.blocks[rng.random_range(0..self.blocks.len())];
            let x0 = rng.random_range(1..w - 1 - bw + 1);
            let y0 = rng.random_range(1..h - 1 - bh + 1);
            let cells: Vec<usize> = (y0..y0 + bh)
                .flat_map(|y| (x0..x0 + bw).map(move |x| (x, y)))
                .map(|(x, y)| grid.index(x, y))
                .filter(|&c| grid[c] == Terrain::Free)
                .collect();
            // A block must leave some free space, and leave it in one piece.
            if cells.is_empty() || filled + cells.len() >= interior {
                continue;
            }
            for &c in &cells {
                grid[c] = Terrain::Obstacle;
            }
            if still_connected(grid, &cells, &mut search) {
                filled += cells.len();
            } else {
                for &c in &cells {
                    grid[c] = Terrain::Free;
                }
            }
        }
        if filled < target {
            return Err(bad(
                "density",
                &self.density.to_string(),
                format!(
                    "a density these blocks reach while the free space stays connected: only {:.1}% was \
                     filled in {} tries; use a lower density or smaller blocks",
                    100.0 * filled as f64 / interior as f64,
                    attempts
                ),
            ));
        }
        Ok(())
    }
}

/// Whether the free space stays connected after the `block` cells (free until now) became obstacles,
/// given that it was connected before. That holds exactly when the free 8-neighbours of the block are
/// still connected to one another: a path that went through the block, or round one of its corners,
/// enters and leaves its neighbourhood. Searches from every neighbour at once, a step each in turn,
/// merging searches that meet; the first search to run out proves a split, so the work is about the
/// size of the smallest piece the block would cut off, not of the map.
pub(crate) fn still_connected(grid: &Grid<Terrain>, block: &[usize], search: &mut Search) -> bool {
    let mut starts: Vec<usize> = Vec::new();
    for &c in block {
        for &(dx, dy) in &swarmex_grid::NEIGHBOURS {
            if let Some(n) = grid.offset(c, dx, dy) {
                if grid[n] == Terrain::Free && !starts.contains(&n) {
                    starts.push(n);
                }
            }
        }
    }
    if starts.len() <= 1 {
        return true;
    }
    search.reset(grid.len());
    let k = starts.len();
    let mut parent: Vec<usize> = (0..k).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut queues: Vec<VecDeque<usize>> = vec![Default::default(); k];
    for (i, &s) in starts.iter().enumerate() {
        match search.owner(s) {
            Some(j) => {
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                parent[a] = b;
            }
            None => {
                search.mark(s, i);
                queues[i].push_back(s);
            }
        }
    }
    let mut groups = (0..k).filter(|&i| root(&mut parent, i) == i).count();
    while groups > 1 {
        for i in 0..k {
            let Some(c) = queues[i].pop_front() else {
                // A search with nothing left whose group has no other live search: a cut-off piece.
                let r = root(&mut parent, i);
                if (0..k).all(|j| root(&mut parent, j) != r || queues[j].is_empty()) {
                    return false;
                }
                continue;
            };
            for &(dx, dy) in &swarmex_grid::NEIGHBOURS {
                let Some(n) = swarmex_grid::step(grid, c, dx, dy, Corners::Round) else {
                    continue;
                };
                match search.owner(n) {
                    None => {
                        search.mark(n, i);
                        queues[i].push_back(n);
                    }
                    Some(j) => {
                        let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                        if a != b {
                            parent[a] = b;
                            groups -= 1;
                            if groups == 1 {
                                return true;
                            }
                        }
                    }
                }
            }
        }
    }
    true
}

/// The marks of [`still_connected`]'s searches, cleared in O(1) by a new generation.
#[derive(Default)]
pub(crate) struct Search {
    mark: Vec<(u32, u32)>,
    generation: u32,
}

impl Search {
    fn reset(&mut self, cells: usize) {
        if self.mark.len() != cells || self.generation == u32::MAX {
            self.mark = vec![(0, 0); cells];
            self.generation = 0;
        }
        self.generation += 1;
    }

    fn owner(&self, c: usize) -> Option<usize> {
        let (g, who) = self.mark[c];
        (g == self.generation).then_some(who as usize)
    }

    fn mark(&mut self, c: usize, who: usize) {
        self.mark[c] = (self.generation, who as u32);
    }
}
