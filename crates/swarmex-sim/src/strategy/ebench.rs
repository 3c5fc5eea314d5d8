//! What Explore-Bench's two grid planners share (efc-robot/Explore-Bench, `GridEnv.py`): its frontier
//! cells, its clusters of them with their centres, and its breadth-first distances over known free
//! cells.
//!
//! - A frontier cell is an **unknown** cell with a known free 4-neighbour `n` such that at least one of
//!   the three cells beyond `n` (straight on, and the two beside that) is free too
//!   (`frontiers_detection_for_mmpf`). Cells outside the grid are not free. (Explore-Bench skips the two
//!   outermost rows and columns, because its rule reads two cells beyond; here the grid's edge reads as
//!   not free, so no cell is skipped.)
//! - Clusters grow as Explore-Bench grows them, in its order: the last frontier cell in row-major order
//!   starts a cluster; passes over the cells left, from the last to the first, add each cell closer than
//!   `cluster_distance` (Manhattan) to a member, until a pass adds none; then the last cell left starts
//!   the next cluster. A cluster's size is its number of cells; its centre is the member nearest
//!   (Manhattan) to the members' mean, the first in the order they joined on a tie, in Explore-Bench's
//!   floating-point arithmetic. (Explore-Bench starts that search at distance 100 and fails on a
//!   cluster with no member that near; here it starts at infinity.)
//! - Distances are breadth-first steps over known free cells, four neighbours, from a source that may
//!   itself be unknown (a centre): Explore-Bench's `dismapConstruction_start_target`, whatever `motion`
//!   says, because they are part of its planners' rules rather than of the robots' motion.

use swarmex_grid::{Grid, Knowledge};

/// A cell's row-major neighbours in Explore-Bench's order: up, left, down, right (in its `[row, col]`
/// indexing: row - 1, col - 1, row + 1, col + 1).
pub(crate) const UP_LEFT_DOWN_RIGHT: [(isize, isize); 4] = [(0, -1), (-1, 0), (0, 1), (1, 0)];

/// One frontier cluster: its centre cell and its number of cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Cluster {
    /// The member nearest the members' mean.
    pub centre: usize,
    /// The number of frontier cells in the cluster: its information gain.
    pub size: usize,
}

/// Explore-Bench's frontier clusters of a map, with the scratch buffers that find them.
#[derive(Default)]
pub(crate) struct Clusters {
    /// The clusters, in the order Explore-Bench forms them.
    pub clusters: Vec<Cluster>,
    left: Vec<usize>,
    members: Vec<usize>,
    /// By cell: the number of the cluster (from 1) the cell joined, 0 for none yet.
    joined: Vec<u32>,
}

/// Returns true when cell `(x, y)` of `known` lies inside the grid and is known free.
fn free_at(known: &Grid<Knowledge>, x: isize, y: isize) -> bool {
    known
        .checked_index(x, y)
        .is_some_and(|c| known[c] == Knowledge::Free)
}

/// Returns true when unknown cell `c` is an Explore-Bench frontier cell of `known`.
pub(crate) fn is_frontier(known: &Grid<Knowledge>, c: usize) -> bool {
    if !known[c].is_unknown() {
        return false;
    }
    let (x, y) = known.xy(c);
    let (x, y) = (x as isize, y as isize);
    UP_LEFT_DOWN_RIGHT.iter().any(|&(dx, dy)| {
        let (nx, ny) = (x + dx, y + dy);
        // Beyond the neighbour: straight on, and the two cells beside that one.
        let (sx, sy) = (dy, dx);
        free_at(known, nx, ny)
            && (free_at(known, nx + dx, ny + dy)
                || free_at(known, nx + sx, ny + sy)
                || free_at(known, nx - sx, ny - sy))
    })
}

impl Clusters {
    /// Finds the frontier clusters of `known`, whose first cell is grid cell `origin`, cells joining when
    /// closer than `distance` (Manhattan).
    pub fn find(&mut self, known: &Grid<Knowledge>, origin: (usize, usize), distance: u32) {
        self.clusters.clear();
        self.left.clear();
        self.left
            .extend((0..known.len()).filter(|&c| is_frontier(known, c)));
        self.joined.clear();
        self.joined.resize(known.len(), 0);
        let reach = distance.saturating_sub(1) as isize;
        let (w, h) = (known.width() as isize, known.height() as isize);
        while let Some(first) = self.left.pop() {
            let number = self.clusters.len() as u32 + 1;
            self.members.clear();
            self.members.push(first);
            self.joined[first] = number;
            let joined = &mut self.joined;
            let near_member = |c: usize, joined: &[u32]| {
                let (x, y) = ((c % w as usize) as isize, (c / w as usize) as isize);
                (-reach..=reach).any(|dy| {
                    let span = reach - dy.abs();
                    (-span..=span).any(|dx| {
                        let (nx, ny) = (x + dx, y + dy);
                        nx >= 0
                            && ny >= 0
                            && nx < w
                            && ny < h
                            && joined[(ny * w + nx) as usize] == number
                    })
                })
            };
            loop {
                let mut grew = false;
                // One pass from the last cell left to the first; a cell that joins counts at once.
                let mut i = self.left.len();
                while i > 0 {
                    i -= 1;
                    let c = self.left[i];
                    if near_member(c, joined) {
                        joined[c] = number;
                        self.members.push(c);
                        self.left.remove(i);
                        grew = true;
                    }
                }
                if !grew {
                    break;
                }
            }
            self.clusters.push(Cluster {
                centre: centre(&self.members, known.width(), origin),
                size: self.members.len(),
            });
        }
    }
}

/// Returns the member of `members` nearest (Manhattan) to their mean, the first on a tie, in
/// Explore-Bench's floating-point arithmetic: the mean is each coordinate's sum divided by the count,
/// a distance `|mean_row - row| + |mean_col - col|`, and a member is taken when its distance is
/// strictly less, so rounding decides what would be an exact tie as it decides there. Rounding depends
/// on where the cells lie, so the map's cells are at `origin` (the grid cell of the map's first cell:
/// a group's window is measured where it lies in the grid).
fn centre(members: &[usize], width: usize, (x0, y0): (usize, usize)) -> usize {
    let n = members.len() as f64;
    let (sx, sy) = members.iter().fold((0u64, 0u64), |(sx, sy), &c| {
        (sx + (c % width + x0) as u64, sy + (c / width + y0) as u64)
    });
    let (mean_x, mean_y) = (sx as f64 / n, sy as f64 / n);
    let mut best = (f64::INFINITY, members[0]);
    for &c in members {
        let (x, y) = ((c % width + x0) as f64, (c / width + y0) as f64);
        let d = (mean_y - y).abs() + (mean_x - x).abs();
        if d < best.0 {
            best = (d, c);
        }
    }
    best.1
}

/// Breadth-first distances over known free cells, four neighbours, reusing its buffers.
#[derive(Default)]
pub(crate) struct FreeBfs {
    /// By cell: the distance in steps from the last search's source, valid where `seen` holds the
    /// search's stamp.
    pub dist: Vec<u32>,
    seen: Vec<u32>,
    stamp: u32,
    queue: std::collections::VecDeque<usize>,
}

impl FreeBfs {
    /// Searches from `source` (entered whatever it is) over the cells of `known` that `free` accepts,
    /// calling `reached(cell, distance)` for every cell reached other than the source, in order of
    /// distance.
    pub fn run(
        &mut self,
        known: &Grid<Knowledge>,
        source: usize,
        free: impl Fn(usize) -> bool,
        mut reached: impl FnMut(usize, u32),
    ) {
        if self.seen.len() != known.len() {
            self.seen.clear();
            self.seen.resize(known.len(), 0);
            self.dist.clear();
            self.dist.resize(known.len(), 0);
            self.stamp = 0;
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.seen.fill(0);
            self.stamp = 1;
        }
        let stamp = self.stamp;
        self.queue.clear();
        self.seen[source] = stamp;
        self.dist[source] = 0;
        self.queue.push_back(source);
        while let Some(c) = self.queue.pop_front() {
            let d = self.dist[c] + 1;
            let (x, y) = known.xy(c);
            for &(dx, dy) in &UP_LEFT_DOWN_RIGHT {
                let Some(n) = known.checked_index(x as isize + dx, y as isize + dy) else {
                    continue;
                };
                if self.seen[n] == stamp || !free(n) {
                    continue;
                }
                self.seen[n] = stamp;
                self.dist[n] = d;
                reached(n, d);
                self.queue.push_back(n);
            }
        }
    }

    /// Returns the last search's distance to `c`, or `None` when it did not reach it.
    pub fn distance(&self, c: usize) -> Option<u32> {
        (self.seen.get(c) == Some(&self.stamp)).then(|| self.dist[c])
    }
}

/// Reads a map snapshot for tests: `.` free, `#` obstacle, `?` unknown.
#[cfg(test)]
pub(crate) fn snapshot(map: &str) -> Grid<Knowledge> {
    let decode = |ch| match ch {
        '.' => Some(Knowledge::Free),
        '#' => Some(Knowledge::Obstacle),
        '?' => Some(Knowledge::Unknown),
        _ => None,
    };
    swarmex_grid::ascii::parse_with(map, decode, "'.', '#' or '?'").expect("a test snapshot")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frontier_cell_needs_a_free_neighbour_with_free_cells_beyond() {
        // The unknown cell at (2, 1) has the free neighbour (2, 2), with free cells beyond it; the one
        // at (0, 4) has a free neighbour (1, 4) with nothing free beyond.
        let known = snapshot("#####\n#.?.#\n#...#\n#####\n?.###\n");
        assert!(is_frontier(&known, known.index(2, 1)));
        assert!(!is_frontier(&known, known.index(0, 4)));
        assert!(
            !is_frontier(&known, known.index(1, 1)),
            "a free cell is none"
        );
    }

    #[test]
    fn clusters_join_cells_closer_than_the_distance_and_centre_on_the_mean() {
        // A row of four unknown cells above a free room, and one more three columns from its end: the
        // last in row-major order, (7, 0), is a cluster of its own; the row is the second, its members
        // joining from (4, 0) down to (1, 0), so that of the two nearest the mean x = 2.5 the first to
        // join, (3, 0), is the centre.
        let known = snapshot("#????##?#\n#........\n#........\n#########\n");
        let mut c = Clusters::default();
        c.find(&known, (0, 0), 3);
        let cells: Vec<(usize, (usize, usize))> = c
            .clusters
            .iter()
            .map(|k| (k.size, known.xy(k.centre)))
            .collect();
        assert_eq!(cells, [(1, (7, 0)), (4, (3, 0))]);
    }

    #[test]
    fn breadth_first_distances_stay_on_known_free_cells() {
        let known = snapshot("..?\n.#.\n...\n");
        let mut bfs = FreeBfs::default();
        bfs.run(&known, 0, |c| known[c] == Knowledge::Free, |_, _| {});
        assert_eq!(bfs.distance(known.index(2, 2)), Some(4));
        assert_eq!(
            bfs.distance(known.index(2, 0)),
            None,
            "unknown: not entered"
        );
        assert_eq!(bfs.distance(known.index(1, 1)), None, "an obstacle");
        assert_eq!(bfs.distance(known.index(2, 1)), Some(5));
    }
}
