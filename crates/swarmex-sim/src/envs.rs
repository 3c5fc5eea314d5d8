//! The paper's four test environments (SPEC 10) and the seeded generators that made them.
//!
//! The shipped maps live in `maps/paper/*.txt` at the root of the repository, in the ASCII format, and are
//! compiled in. Each was written once by `swarmex generate ENV --seed 2003`, and a test checks that the
//! generator still makes exactly the shipped file.

use rand::seq::{IndexedRandom, SliceRandom};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt;
use std::str::FromStr;
use swarmex_grid::{ascii, Grid, Terrain};

/// The seed the shipped maps were generated with.
pub const PAPER_SEED: u64 = 2003;
/// The side of the paper's maps.
pub const PAPER_SIDE: usize = 50;

/// One of the paper's environments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PaperEnv {
    /// Narrow alleys, 1-3 cells wide, with few loops.
    Maze,
    /// Scattered single cells and small blocks, 15-20% of the interior, fully connected.
    Random,
    /// Only the border wall.
    Empty,
    /// Rooms joined by doorways, like an office floor.
    Chamber,
}

impl PaperEnv {
    /// All four, in the paper's order.
    pub const ALL: [PaperEnv; 4] = [
        PaperEnv::Maze,
        PaperEnv::Random,
        PaperEnv::Empty,
        PaperEnv::Chamber,
    ];

    /// Returns the lowercase name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            PaperEnv::Maze => "maze",
            PaperEnv::Random => "random",
            PaperEnv::Empty => "empty",
            PaperEnv::Chamber => "chamber",
        }
    }

    /// Returns the shipped 50 x 50 map file's text.
    pub fn shipped_text(self) -> &'static str {
        match self {
            PaperEnv::Maze => include_str!("../../../maps/paper/maze.txt"),
            PaperEnv::Random => include_str!("../../../maps/paper/random.txt"),
            PaperEnv::Empty => include_str!("../../../maps/paper/empty.txt"),
            PaperEnv::Chamber => include_str!("../../../maps/paper/chamber.txt"),
        }
    }

    /// Returns the shipped 50 x 50 map.
    pub fn shipped(self) -> Grid<Terrain> {
        ascii::parse(self.shipped_text()).expect("shipped maps are valid")
    }

    /// Generates a fresh map of this kind, `width x height` with a border wall, from `seed`. Sizes below
    /// 8 x 8 are raised to 8.
    pub fn generate(self, width: usize, height: usize, seed: u64) -> Grid<Terrain> {
        let (w, h) = (width.max(8), height.max(8));
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut grid = Grid::new(w, h, Terrain::Free);
        match self {
            PaperEnv::Empty => {}
            PaperEnv::Random => random_blocks(&mut grid, &mut rng),
            PaperEnv::Maze => maze(&mut grid, &mut rng),
            PaperEnv::Chamber => chambers(&mut grid, &mut rng),
        }
        border(&mut grid);
        grid
    }
}

impl fmt::Display for PaperEnv {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PaperEnv {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        PaperEnv::ALL
            .into_iter()
            .find(|e| e.name() == s)
            .ok_or_else(|| {
                format!("unknown environment {s:?}; expected maze, random, empty or chamber")
            })
    }
}

fn border(grid: &mut Grid<Terrain>) {
    let (w, h) = (grid.width(), grid.height());
    for x in 0..w {
        let (top, bottom) = (grid.index(x, 0), grid.index(x, h - 1));
        grid[top] = Terrain::Obstacle;
        grid[bottom] = Terrain::Obstacle;
    }
    for y in 0..h {
        let (left, right) = (grid.index(0, y), grid.index(w - 1, y));
        grid[left] = Terrain::Obstacle;
        grid[right] = Terrain::Obstacle;
    }
}

/// Whether the free space is one region (the reference [`still_connected`] is checked against).
#[cfg(test)]
fn is_connected(grid: &Grid<Terrain>) -> bool {
    swarmex_grid::Components::new(grid, false).count() <= 1
}

/// Whether the free space stays connected after the `block` cells (free until now) became obstacles,
/// given that it was connected before. That holds exactly when the free 8-neighbours of the block are
/// still connected to one another: a path that went through the block, or round one of its corners,
/// enters and leaves its neighbourhood. Searches from every neighbour at once, a step each in turn,
/// merging searches that meet; the first search to run out proves a split, so the work is about the
/// size of the smallest piece the block would cut off, not of the map.
fn still_connected(grid: &Grid<Terrain>, block: &[usize], search: &mut Search) -> bool {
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
    let mut queues: Vec<std::collections::VecDeque<usize>> = vec![Default::default(); k];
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
                let Some(n) = swarmex_grid::step(grid, c, dx, dy, false) else {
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
struct Search {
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

/// Random: drop small blocks (1x1 most often, up to 3x2) anywhere inside the border, refusing any that
/// would split the free space, until about 17% of the interior is obstacle.
fn random_blocks(grid: &mut Grid<Terrain>, rng: &mut ChaCha8Rng) {
    border(grid);
    let (w, h) = (grid.width(), grid.height());
    let interior = (w - 2) * (h - 2);
    let target = interior * 17 / 100;
    const SHAPES: [(usize, usize); 8] = [
        (1, 1),
        (1, 1),
        (1, 1),
        (2, 1),
        (1, 2),
        (2, 2),
        (3, 1),
        (1, 3),
    ];
    let mut filled = 0;
    let mut attempts = 0;
    let mut search = Search::default();
    while filled < target && attempts < interior * 20 {
        attempts += 1;
        let (bw, bh) = SHAPES[rng.random_range(0..SHAPES.len())];
        let x0 = rng.random_range(1..w - 1 - bw + 1);
        let y0 = rng.random_range(1..h - 1 - bh + 1);
        let cells: Vec<usize> = (y0..y0 + bh)
            .flat_map(|y| (x0..x0 + bw).map(move |x| (x, y)))
            .map(|(x, y)| grid.index(x, y))
            .filter(|&c| grid[c] == Terrain::Free)
            .collect();
        if cells.is_empty() {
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
}

/// Splits `total` cells into `parts` corridor widths of 1 to 3 and returns each corridor's start
/// coordinate, with one wall cell between corridors, starting at 1.
fn corridor_starts(total: usize, rng: &mut ChaCha8Rng) -> Vec<(usize, usize)> {
    // With m corridors, widths sum to total - (m - 1) and each is 1..=3.
    let parts = (total + 1) / 3;
    let width_sum = total + 1 - parts;
    let mut widths = vec![1usize; parts];
    let mut extra = width_sum.saturating_sub(parts);
    while extra > 0 {
        let k = rng.random_range(0..parts);
        if widths[k] < 3 {
            widths[k] += 1;
            extra -= 1;
        }
    }
    let mut at = 1;
    widths
        .into_iter()
        .map(|wd| {
            let span = (at, wd);
            at += wd + 1;
            span
        })
        .collect()
}

/// Maze: a grid of corridors 1-3 cells wide separated by 1-cell walls; a random depth-first spanning tree
/// opens the walls between corridor cells, and a few extra openings make loops.
fn maze(grid: &mut Grid<Terrain>, rng: &mut ChaCha8Rng) {
    let (w, h) = (grid.width(), grid.height());
    grid.fill(Terrain::Obstacle);
    let cols = corridor_starts(w - 2, rng);
    let rows = corridor_starts(h - 2, rng);
    let (nc, nr) = (cols.len(), rows.len());
    let open = |grid: &mut Grid<Terrain>, x0: usize, wd: usize, y0: usize, ht: usize| {
        for y in y0..y0 + ht {
            for x in x0..x0 + wd {
                let c = grid.index(x, y);
                grid[c] = Terrain::Free;
            }
        }
    };
    for &(y0, ht) in &rows {
        for &(x0, wd) in &cols {
            open(grid, x0, wd, y0, ht);
        }
    }
    // Opening the wall between maze cell (i, j) and its right or lower neighbour.
    let open_wall = |grid: &mut Grid<Terrain>, i: usize, j: usize, right: bool| {
        let (x0, wd) = cols[i];
        let (y0, ht) = rows[j];
        if right {
            for y in y0..y0 + ht {
                let c = grid.index(x0 + wd, y);
                grid[c] = Terrain::Free;
            }
        } else {
            for x in x0..x0 + wd {
                let c = grid.index(x, y0 + ht);
                grid[c] = Terrain::Free;
            }
        }
    };
    let mut visited = vec![false; nc * nr];
    let mut walls_closed: Vec<(usize, usize, bool)> = Vec::new();
    let mut stack = vec![(rng.random_range(0..nc), rng.random_range(0..nr))];
    visited[stack[0].1 * nc + stack[0].0] = true;
    let mut tree = std::collections::HashSet::new();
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
    for j in 0..nr {
        for i in 0..nc {
            for right in [true, false] {
                let exists = if right { i + 1 < nc } else { j + 1 < nr };
                if exists && !tree.contains(&(i, j, right)) {
                    walls_closed.push((i, j, right));
                }
            }
        }
    }
    walls_closed.shuffle(rng);
    let loops = walls_closed.len() / 12;
    for &(i, j, right) in walls_closed.iter().take(loops) {
        open_wall(grid, i, j, right);
    }
}

/// Chamber: recursive division of the floor into rooms by 1-cell walls, each wall pierced by one doorway
/// 2 cells wide; no wall ends in front of an earlier doorway.
fn chambers(grid: &mut Grid<Terrain>, rng: &mut ChaCha8Rng) {
    border(grid);
    let (w, h) = (grid.width(), grid.height());
    divide(grid, rng, 1, 1, w - 2, h - 2);
}

const MIN_ROOM: usize = 6;
const DOOR: usize = 2;

/// Divides the free rectangle at `(x0, y0)` of size `wd x ht` by one wall, then each side in turn.
fn divide(
    grid: &mut Grid<Terrain>,
    rng: &mut ChaCha8Rng,
    x0: usize,
    y0: usize,
    wd: usize,
    ht: usize,
) {
    let can_split_x = wd > 2 * MIN_ROOM;
    let can_split_y = ht > 2 * MIN_ROOM;
    if !can_split_x && !can_split_y
        || (wd < 2 * MIN_ROOM + 4 && ht < 2 * MIN_ROOM + 4 && rng.random_bool(0.3))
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
        let options: Vec<usize> = (x0 + MIN_ROOM..x0 + wd - MIN_ROOM)
            .filter(|&x| {
                !is_free(grid, x as isize, y0 as isize - 1)
                    && !is_free(grid, x as isize, (y0 + ht) as isize)
            })
            .collect();
        let Some(&x) = options.choose(rng) else {
            return;
        };
        let door = rng.random_range(y0..y0 + ht - DOOR + 1);
        for y in y0..y0 + ht {
            if !(door..door + DOOR).contains(&y) {
                let c = grid.index(x, y);
                grid[c] = Terrain::Obstacle;
            }
        }
        divide(grid, rng, x0, y0, x - x0, ht);
        divide(grid, rng, x + 1, y0, x0 + wd - x - 1, ht);
    } else {
        let options: Vec<usize> = (y0 + MIN_ROOM..y0 + ht - MIN_ROOM)
            .filter(|&y| {
                !is_free(grid, x0 as isize - 1, y as isize)
                    && !is_free(grid, (x0 + wd) as isize, y as isize)
            })
            .collect();
        let Some(&y) = options.choose(rng) else {
            return;
        };
        let door = rng.random_range(x0..x0 + wd - DOOR + 1);
        for x in x0..x0 + wd {
            if !(door..door + DOOR).contains(&x) {
                let c = grid.index(x, y);
                grid[c] = Terrain::Obstacle;
            }
        }
        divide(grid, rng, x0, y0, wd, y - y0);
        divide(grid, rng, x0, y + 1, wd, y0 + ht - y - 1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generators_make_the_shipped_maps() {
        for env in PaperEnv::ALL {
            let made = env.generate(PAPER_SIDE, PAPER_SIDE, PAPER_SEED);
            assert_eq!(ascii::to_string(&made), env.shipped_text(), "{env}");
        }
    }

    #[test]
    fn the_local_connectivity_test_agrees_with_the_global_one() {
        // Random blocks on random connected maps: the local test and a full component count agree on
        // every placement, accepted or not.
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut search = Search::default();
        let (mut accepted, mut refused) = (0, 0);
        for _ in 0..20 {
            let mut g =
                PaperEnv::Empty.generate(rng.random_range(8..30), rng.random_range(8..30), 1);
            for _ in 0..400 {
                let (w, h) = (g.width(), g.height());
                let (bw, bh) = (rng.random_range(1..4), rng.random_range(1..3));
                let x0 = rng.random_range(1..w - bw);
                let y0 = rng.random_range(1..h - bh);
                let block: Vec<usize> = (y0..y0 + bh)
                    .flat_map(|y| (x0..x0 + bw).map(move |x| (x, y)))
                    .map(|(x, y)| g.index(x, y))
                    .filter(|&c| g[c] == Terrain::Free)
                    .collect();
                for &c in &block {
                    g[c] = Terrain::Obstacle;
                }
                let local = still_connected(&g, &block, &mut search);
                assert_eq!(local, is_connected(&g), "{g:?}");
                if local {
                    accepted += 1;
                } else {
                    refused += 1;
                    for &c in &block {
                        g[c] = Terrain::Free;
                    }
                }
            }
        }
        assert!(
            accepted > 100 && refused > 100,
            "{accepted} accepted, {refused} refused"
        );
    }

    #[test]
    fn large_random_maps_are_connected() {
        let g = PaperEnv::Random.generate(300, 200, 5);
        assert!(is_connected(&g));
        let obstacles = g
            .cells()
            .iter()
            .filter(|&&t| t == Terrain::Obstacle)
            .count();
        assert!(obstacles > 300 * 200 * 15 / 100, "{obstacles}");
    }

    #[test]
    fn every_environment_is_walled_and_connected() {
        for env in PaperEnv::ALL {
            for seed in 0..6 {
                let g = env.generate(50, 50, seed);
                assert!(is_connected(&g), "{env} seed {seed}:\n{g:?}");
                let (w, h) = (g.width(), g.height());
                for x in 0..w {
                    assert_eq!(g[g.index(x, 0)], Terrain::Obstacle);
                    assert_eq!(g[g.index(x, h - 1)], Terrain::Obstacle);
                }
                let walls = g
                    .cells()
                    .iter()
                    .filter(|&&t| t == Terrain::Obstacle)
                    .count()
                    - (2 * w + 2 * h - 4);
                let share = walls as f64 / ((w - 2) * (h - 2)) as f64;
                match env {
                    PaperEnv::Empty => assert_eq!(walls, 0),
                    PaperEnv::Random => assert!((0.15..=0.20).contains(&share), "{share}"),
                    PaperEnv::Maze => assert!(share > 0.25, "{share}"),
                    PaperEnv::Chamber => assert!((0.03..0.25).contains(&share), "{share}"),
                }
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for env in PaperEnv::ALL {
            assert_eq!(env.name().parse::<PaperEnv>(), Ok(env));
        }
        assert!("office".parse::<PaperEnv>().is_err());
    }
}
