//! Start placement (SPEC 9): cluster, uniform or fixed.

use crate::config::{RunConfig, StartMode};
use crate::streams::{rng_for, Stream};
use rand::seq::SliceRandom;
use rand::Rng;
use swarmex_grid::{Components, Grid, Terrain};
use thiserror::Error;

/// Why robots cannot be placed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StartError {
    /// The map has no free cell at all.
    #[error("the map has no free cell to start on")]
    NoFreeCell,
    /// No cell of the map fits the team's widest robot (SPEC 13's footprints).
    #[error(
        "team: radius = {radius} leaves no start cell: no free cell of the map is further than {radius} \
         cells from every obstacle (give the kind a smaller radius)"
    )]
    NoRoom {
        /// The widest kind's radius.
        radius: f64,
    },
    /// A fixed start too near an obstacle for its robot's footprint.
    #[error(
        "starts[{index}] = {cell:?}: a robot of radius {radius} does not fit there (an obstacle lies within \
         {radius} cells)"
    )]
    FixedNoRoom {
        /// Its place in `starts`.
        index: usize,
        /// The cell `[x, y]`.
        cell: [usize; 2],
        /// The robot's radius.
        radius: f64,
    },
    /// The cluster around the drawn centre has fewer free cells than robots.
    #[error(
        "{robots} robots do not fit the start cluster: no cell of the map has more than {room} free cells \
         within cluster_radius = {radius} (first centre tried: {centre:?}); use fewer robots or a larger \
         cluster_radius"
    )]
    ClusterTooSmall {
        /// Robots asked for.
        robots: usize,
        /// The most free cells any cluster of the map holds.
        room: usize,
        /// The cluster radius.
        radius: f64,
        /// The drawn centre `[x, y]`.
        centre: [usize; 2],
    },
    /// The largest free component has fewer cells than robots.
    #[error("{robots} robots do not fit the largest free region, which has {room} cells")]
    RegionTooSmall {
        /// Robots asked for.
        robots: usize,
        /// Cells in the region.
        room: usize,
    },
    /// `start = "fixed"` with a list of the wrong length.
    #[error("start = \"fixed\" needs one cell in `starts` per robot: got {given} cells for {robots} robots")]
    FixedCount {
        /// Cells listed.
        given: usize,
        /// Robots asked for.
        robots: usize,
    },
    /// The base station outside the map or on an obstacle.
    #[error("base = \"{cell}\": {reason}")]
    Base {
        /// The cell as given.
        cell: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A fixed start outside the map, on an obstacle, repeated, or cut off from the first.
    #[error("starts[{index}] = {cell:?}: {reason}")]
    FixedCell {
        /// Position in `starts`.
        index: usize,
        /// The cell `[x, y]`.
        cell: [usize; 2],
        /// What is wrong with it.
        reason: &'static str,
    },
}

/// Returns the cell of the base station `config` names, if any, checked to be a free cell of `truth`.
pub fn base_cell(truth: &Grid<Terrain>, config: &RunConfig) -> Result<Option<usize>, StartError> {
    let Some(base) = config.comm.base else {
        return Ok(None);
    };
    let bad = |reason| StartError::Base {
        cell: base.to_string(),
        reason,
    };
    if base.x >= truth.width() || base.y >= truth.height() {
        return Err(bad(format!(
            "outside the map (columns 0..{}, rows 0..{})",
            truth.width(),
            truth.height()
        )));
    }
    let c = truth.index(base.x, base.y);
    if truth[c] != Terrain::Free {
        return Err(bad("an obstacle; a base stands on a free cell".into()));
    }
    Ok(Some(c))
}

/// Places `config.robots` robots on `truth` and returns their cells, robot 0 first.
///
/// Randomness comes from `config.start_seed()` alone. For `cluster`, the candidate centres are the cells of
/// the largest free component in a random order that does not depend on the robot count; the centre is the
/// first candidate whose cluster (free component cells within `cluster_radius`) holds all the robots, so
/// runs of one trial with different robot counts share their centre unless the cluster is too small for
/// the larger team (SPEC 9's common random numbers). The robots then take distinct random cells of the
/// cluster, drawn so that the first k robots stand on the same cells whatever the team size.
pub fn place(truth: &Grid<Terrain>, config: &RunConfig) -> Result<Vec<usize>, StartError> {
    let n = config.robots;
    if config.start.mode == StartMode::Fixed {
        return fixed(truth, config);
    }
    let components = Components::new(truth, config.motion.corners());
    let largest = components.largest().ok_or(StartError::NoFreeCell)?;
    let region = components.cells_of(largest);
    let mut placement = rng_for(config.start_seed(), Stream::Placement);
    let mut pool = match config.start.mode {
        StartMode::Cluster => {
            let mut order = region.clone();
            order.shuffle(&mut rng_for(config.start_seed(), Stream::Start));
            let radius = config.start.cluster_radius.0;
            let r2 = radius * radius + 1e-9;
            let cluster = |centre: usize| -> Vec<usize> {
                let (cx, cy) = truth.xy(centre);
                // Cells beyond the grid are never in it: a radius past its size is the whole grid.
                let reach = radius.floor().min(isize::MAX as f64 / 4.0) as isize;
                let span = |cells: usize| cells.saturating_sub(1) as isize;
                let (reach_x, reach_y) = (
                    reach.min(span(truth.width())),
                    reach.min(span(truth.height())),
                );
                let mut cells = Vec::new();
                for dy in -reach_y..=reach_y {
                    for dx in -reach_x..=reach_x {
                        let Some(c) = truth.checked_index(cx as isize + dx, cy as isize + dy)
                        else {
                            continue;
                        };
                        if ((dx * dx + dy * dy) as f64) <= r2
                            && components.label(c) == Some(largest)
                        {
                            cells.push(c);
                        }
                    }
                }
                cells.sort_unstable();
                cells
            };
            let first = order[0];
            match order
                .iter()
                .map(|&c| cluster(c))
                .find(|pool| pool.len() >= n)
            {
                Some(pool) => pool,
                None => {
                    let (cx, cy) = truth.xy(first);
                    return Err(StartError::ClusterTooSmall {
                        robots: n,
                        room: order.iter().map(|&c| cluster(c).len()).max().unwrap_or(0),
                        radius,
                        centre: [cx, cy],
                    });
                }
            }
        }
        StartMode::Uniform => {
            if region.len() < n {
                return Err(StartError::RegionTooSmall {
                    robots: n,
                    room: region.len(),
                });
            }
            region
        }
        StartMode::Fixed => unreachable!("handled above"),
    };
    // A forward partial Fisher-Yates: the k-th draw does not depend on how many follow.
    for k in 0..n {
        let j = placement.random_range(k..pool.len());
        pool.swap(k, j);
    }
    pool.truncate(n);
    Ok(pool)
}

fn fixed(truth: &Grid<Terrain>, config: &RunConfig) -> Result<Vec<usize>, StartError> {
    let starts = &config.start.starts;
    if starts.len() != config.robots {
        return Err(StartError::FixedCount {
            given: starts.len(),
            robots: config.robots,
        });
    }
    let components = Components::new(truth, config.motion.corners());
    let mut cells: Vec<usize> = Vec::with_capacity(starts.len());
    for (index, &[x, y]) in starts.iter().enumerate() {
        let bad = |reason| StartError::FixedCell {
            index,
            cell: [x, y],
            reason,
        };
        if x >= truth.width() || y >= truth.height() {
            return Err(bad("outside the map"));
        }
        let c = truth.index(x, y);
        if truth[c] != Terrain::Free {
            return Err(bad("not a free cell"));
        }
        if cells.contains(&c) {
            return Err(bad("listed twice"));
        }
        if let Some(&first) = cells.first() {
            if components.label(c) != components.label(first) {
                return Err(bad("not reachable from starts[0]"));
            }
        }
        cells.push(c);
    }
    Ok(cells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{Config, StartConfig};
    use swarmex_grid::ascii;

    fn open(side: usize) -> Grid<Terrain> {
        Grid::new(side, side, Terrain::Free)
    }

    fn cluster(robots: usize, seed: u64) -> RunConfig {
        run(Config {
            robots,
            seed,
            ..Config::default()
        })
    }

    fn run(config: Config) -> RunConfig {
        config.resolve(100, None).unwrap()
    }

    #[test]
    fn cluster_stays_within_radius_and_grows_by_prefix() {
        let truth = open(30);
        let ten = place(&truth, &cluster(10, 3)).unwrap();
        let mut sorted = ten.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), 10, "distinct cells");
        for n in 1..10 {
            // Common random numbers: the first n robots of a larger team stand where an n-robot team does.
            assert_eq!(place(&truth, &cluster(n, 3)).unwrap(), ten[..n]);
        }
        for &a in &ten {
            for &b in &ten {
                let ((ax, ay), (bx, by)) = (truth.xy(a), truth.xy(b));
                let d2 = (ax as f64 - bx as f64).powi(2) + (ay as f64 - by as f64).powi(2);
                assert!(d2 <= 36.0 + 1e-9, "within two radii of each other");
            }
        }
        // start_seed decides, not seed.
        let shared = RunConfig {
            start_seed: Some(3),
            ..cluster(10, 99)
        };
        assert_eq!(place(&truth, &shared).unwrap(), ten);
    }

    #[test]
    fn a_cluster_too_small_for_the_team_moves_to_the_next_centre() {
        // A 1-wide corridor holds at most 7 cells within radius 3, and the room at its end holds more.
        let truth = ascii::parse(
            "###########\n#.......###\n#####.....#\n#####.....#\n#####.....#\n###########\n",
        )
        .unwrap();
        for seed in 0..20 {
            let cells = place(&truth, &cluster(12, seed)).unwrap();
            assert_eq!(cells.len(), 12);
        }
    }

    #[test]
    fn too_many_robots_is_an_error() {
        let e = place(&open(20), &cluster(30, 0)).unwrap_err();
        assert!(
            matches!(
                e,
                StartError::ClusterTooSmall {
                    robots: 30,
                    room: 29,
                    ..
                }
            ),
            "{e}"
        );
        let walls = ascii::parse("###\n###\n").unwrap();
        assert_eq!(
            place(&walls, &run(Config::default())).unwrap_err(),
            StartError::NoFreeCell
        );
    }

    #[test]
    fn fixed_starts_are_checked() {
        let truth = ascii::parse("..#..\n..#..\n").unwrap();
        let with = |starts: Vec<[usize; 2]>| {
            run(Config {
                robots: starts.len(),
                start: StartConfig {
                    mode: StartMode::Fixed,
                    starts,
                    ..StartConfig::default()
                },
                ..Config::default()
            })
        };
        assert_eq!(place(&truth, &with(vec![[0, 0], [1, 1]])), Ok(vec![0, 6]));
        let reason = |starts| match place(&truth, &with(starts)) {
            Err(StartError::FixedCell { reason, .. }) => reason,
            other => panic!("{other:?}"),
        };
        assert_eq!(reason(vec![[0, 0], [2, 0]]), "not a free cell");
        assert_eq!(reason(vec![[0, 0], [9, 0]]), "outside the map");
        assert_eq!(reason(vec![[0, 0], [0, 0]]), "listed twice");
        assert_eq!(reason(vec![[0, 0], [4, 1]]), "not reachable from starts[0]");
        let mut short = with(vec![[0, 0]]);
        short.robots = 2;
        assert!(matches!(
            place(&truth, &short),
            Err(StartError::FixedCount { .. })
        ));
    }
}
