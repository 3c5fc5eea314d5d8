//! Footprints (SPEC 13, a kind's `radius`): the configuration space of each radius of the team, the
//! cells a robot of that radius may stand on (Euclidean distance to the nearest obstacle cell's centre
//! above the radius), on the ground truth (which decides motion) and on the known map (which planning
//! takes, unknown cells counting as free).
//!
//! A cell is closed to a radius when some obstacle lies within the radius of it: the closed cells are the
//! exact Euclidean distance transform of the obstacles cut at the radius, kept by stamping the disc of
//! the radius around each obstacle as it becomes known. Each radius is kept once for the team, as the
//! map grows, never per robot or per step. Planning closes the known cells of it; an unknown cell stays
//! open, so that a planner still heads for it and the robot senses it from beside it.

use crate::strategy::Closed;
use swarmex_grid::{moves, Corners, Grid, Terrain};

/// The configuration space of one radius.
#[derive(Clone, Debug)]
pub(crate) struct Space {
    radius: f64,
    /// The offsets within the radius, `dx^2 + dy^2 <= r^2`.
    disc: Vec<(isize, isize)>,
    /// The truth with every cell closed to the radius an obstacle: where such a robot may move.
    pub(crate) truth: Grid<Terrain>,
}

impl Space {
    fn new(truth: &Grid<Terrain>, radius: f64) -> Space {
        let reach = radius.floor() as isize;
        let mut disc = Vec::new();
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                if ((dx * dx + dy * dy) as f64) <= radius * radius + 1e-9 {
                    disc.push((dx, dy));
                }
            }
        }
        let mut space = Space {
            radius,
            disc,
            truth: truth.clone(),
        };
        for c in (0..truth.len()).filter(|&c| truth[c] == Terrain::Obstacle) {
            let closed: Vec<usize> = space.around(truth, c).collect();
            for n in closed {
                space.truth[n] = Terrain::Obstacle;
            }
        }
        space
    }

    /// The cells within the radius of cell `c` of a grid like `grid`.
    fn around<'a, T>(&'a self, grid: &'a Grid<T>, c: usize) -> impl Iterator<Item = usize> + 'a {
        let (x, y) = grid.xy(c);
        self.disc
            .iter()
            .filter_map(move |&(dx, dy)| grid.checked_index(x as isize + dx, y as isize + dy))
    }

    /// Returns true when a robot of this radius may stand on cell `c` of the truth.
    pub(crate) fn fits(&self, c: usize) -> bool {
        self.truth[c] == Terrain::Free
    }

    /// Returns the truth's obstacles that close cell `c` to this radius.
    pub(crate) fn obstacles_closing(&self, truth: &Grid<Terrain>, c: usize) -> Vec<usize> {
        self.around(truth, c)
            .filter(|&n| truth[n] == Terrain::Obstacle)
            .collect()
    }
}

/// The team's configuration spaces: one a radius above 0 of its kinds.
#[derive(Clone, Debug, Default)]
pub(crate) struct Footprints {
    pub(crate) spaces: Vec<Space>,
    /// Each space's cells the known obstacles close: where planning may not send its robots.
    pub(crate) known_closed: Vec<Grid<bool>>,
    /// Each robot's space (an index into `spaces`), `None` for a robot of radius 0.
    pub(crate) of_robot: Vec<Option<usize>>,
}

impl Footprints {
    /// The spaces of a team whose robots have radii `radii` (robot 0 first), or `None` when every
    /// robot has radius 0 (the model of SPEC 2).
    pub(crate) fn new(truth: &Grid<Terrain>, radii: &[f64]) -> Option<Footprints> {
        if radii.iter().all(|&r| r == 0.0) {
            return None;
        }
        let mut distinct: Vec<f64> = radii.iter().copied().filter(|&r| r > 0.0).collect();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        let spaces: Vec<Space> = distinct.iter().map(|&r| Space::new(truth, r)).collect();
        let of_robot = radii
            .iter()
            .map(|&r| distinct.iter().position(|&d| d == r))
            .collect();
        Some(Footprints {
            known_closed: vec![truth.same_size(false); spaces.len()],
            spaces,
            of_robot,
        })
    }

    /// Notes that obstacle cell `c` became known: every space closes the cells within its radius.
    pub(crate) fn learn_obstacle(&mut self, c: usize) {
        for (space, closed) in self.spaces.iter().zip(&mut self.known_closed) {
            let (x, y) = closed.xy(c);
            for &(dx, dy) in &space.disc {
                if let Some(n) = closed.checked_index(x as isize + dx, y as isize + dy) {
                    closed[n] = true;
                }
            }
        }
    }

    /// What planning takes of the spaces (see [`crate::strategy::Closed`]).
    pub(crate) fn closed(&self) -> Closed<'_> {
        Closed {
            cells: &self.known_closed,
            of_robot: &self.of_robot,
        }
    }

    /// Returns robot `r`'s space, if it has a footprint.
    pub(crate) fn of(&self, r: usize) -> Option<&Space> {
        self.of_robot
            .get(r)
            .copied()
            .flatten()
            .map(|s| &self.spaces[s])
    }

    /// Returns the truth the starts are placed on: every cell closed to the largest radius an obstacle,
    /// so that every robot fits wherever it starts.
    pub(crate) fn start_truth(&self) -> &Grid<Terrain> {
        &self.spaces.last().expect("a footprint has a space").truth
    }

    /// Returns SPEC 8's goal cells of a team whose robots start on `starts` (SPEC 13): R, the cells
    /// some robot can reach (a robot of radius 0 its free region, one with a footprint its space), and
    /// B, every other cell sharing an edge with a cell of R (the obstacles, and the free cells a
    /// footprint does not fit on, which a robot senses from beside them). A wider space's region from
    /// a cell already reached lies inside the region reached, so one mark serves every space.
    pub(crate) fn goal_cells(
        &self,
        truth: &Grid<Terrain>,
        starts: &[usize],
        corners: Corners,
    ) -> Vec<bool> {
        let mut reached = vec![false; truth.len()];
        let mut spaces: Vec<Option<usize>> = self.of_robot.clone();
        spaces.sort();
        spaces.dedup();
        for space in spaces {
            let grid = space.map_or(truth, |s| &self.spaces[s].truth);
            let mut stack: Vec<usize> = Vec::new();
            for (r, &s) in starts.iter().enumerate() {
                if self.of_robot[r] == space && grid[s] == Terrain::Free && !reached[s] {
                    reached[s] = true;
                    stack.push(s);
                }
            }
            while let Some(c) = stack.pop() {
                for n in moves(grid, c, corners).into_iter().flatten() {
                    if !reached[n] {
                        reached[n] = true;
                        stack.push(n);
                    }
                }
            }
        }
        let mut member = reached.clone();
        for c in (0..truth.len()).filter(|&c| reached[c]) {
            for (dx, dy) in [(0, -1), (-1, 0), (1, 0), (0, 1)] {
                if let Some(n) = truth.offset(c, dx, dy) {
                    member[n] = true;
                }
            }
        }
        member
    }

    /// The radius of space `s`.
    pub(crate) fn radius(&self, s: usize) -> f64 {
        self.spaces[s].radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed cells by their definition: some obstacle centre within the radius, measured cell by
    /// cell over the whole grid.
    #[test]
    fn a_space_closes_the_cells_within_its_radius_of_an_obstacle() {
        let mut seed = 5u64;
        let mut roll = move || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 33) as usize
        };
        for trial in 0..30 {
            let (w, h) = (6 + roll() % 15, 6 + roll() % 15);
            let cells = (0..w * h)
                .map(|_| match roll() % 7 {
                    0 => Terrain::Obstacle,
                    _ => Terrain::Free,
                })
                .collect();
            let truth = Grid::from_vec(w, h, cells).unwrap();
            let radius = [0.5, 1.0, 1.5, 2.0, 2.3, 3.0][roll() % 6];
            let mut f = Footprints::new(&truth, &[0.0, radius]).unwrap();
            let obstacles: Vec<usize> = (0..truth.len())
                .filter(|&c| truth[c] == Terrain::Obstacle)
                .collect();
            let known_half: Vec<usize> = obstacles.iter().copied().step_by(2).collect();
            for &o in &known_half {
                f.learn_obstacle(o);
            }
            let space = f.of(1).unwrap();
            assert!(f.of(0).is_none());
            let known_closed = &f.known_closed[0];
            for c in 0..truth.len() {
                let (x, y) = truth.xy(c);
                let near = |set: &[usize]| {
                    set.iter().any(|&o| {
                        let (ox, oy) = truth.xy(o);
                        let (dx, dy) = (ox as f64 - x as f64, oy as f64 - y as f64);
                        dx.hypot(dy) <= radius + 1e-9
                    })
                };
                assert_eq!(
                    !space.fits(c),
                    near(&obstacles),
                    "trial {trial}: ({x}, {y}) r {radius}"
                );
                assert_eq!(known_closed[c], near(&known_half), "trial {trial}");
            }
        }
    }
}
