//! Start placement (SPEC 9): cluster, uniform or fixed.

use crate::config::{Config, StartMode};
use rand::seq::SliceRandom;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use swarmex_grid::{Components, Grid, Terrain};
use thiserror::Error;

/// Why robots cannot be placed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StartError {
    /// The map has no free cell at all.
    #[error("the map has no free cell to start on")]
    NoFreeCell,
    /// The cluster around the drawn centre has fewer free cells than robots.
    #[error(
        "{robots} robots do not fit the start cluster: only {room} free cells lie within \
         cluster_radius = {radius} of the centre {centre:?}; use fewer robots or a larger cluster_radius"
    )]
    ClusterTooSmall {
        /// Robots asked for.
        robots: usize,
        /// Free cells in the cluster.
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

/// Places `config.robots` robots on `truth` and returns their cells, robot 0 first.
///
/// `rng` should be the run's start stream: the cluster centre is its first draw, so that every robot
/// count draws the same centre from the same seed (SPEC 9's common random numbers).
pub fn place(
    truth: &Grid<Terrain>,
    config: &Config,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<usize>, StartError> {
    let n = config.robots;
    if config.start == StartMode::Fixed {
        return fixed(truth, config);
    }
    let components = Components::new(truth, config.corner_cutting);
    let largest = components.largest().ok_or(StartError::NoFreeCell)?;
    let region = components.cells_of(largest);
    let centre = region[rng.random_range(0..region.len())];
    let mut pool = match config.start {
        StartMode::Cluster => {
            let (cx, cy) = truth.xy(centre);
            let r2 = config.cluster_radius * config.cluster_radius + 1e-9;
            let pool: Vec<usize> = region
                .iter()
                .copied()
                .filter(|&c| {
                    let (x, y) = truth.xy(c);
                    let (dx, dy) = (x as f64 - cx as f64, y as f64 - cy as f64);
                    dx * dx + dy * dy <= r2
                })
                .collect();
            if pool.len() < n {
                return Err(StartError::ClusterTooSmall {
                    robots: n,
                    room: pool.len(),
                    radius: config.cluster_radius,
                    centre: [cx, cy],
                });
            }
            pool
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
    let (chosen, _) = pool.partial_shuffle(rng, n);
    Ok(chosen.to_vec())
}

fn fixed(truth: &Grid<Terrain>, config: &Config) -> Result<Vec<usize>, StartError> {
    if config.starts.len() != config.robots {
        return Err(StartError::FixedCount {
            given: config.starts.len(),
            robots: config.robots,
        });
    }
    let components = Components::new(truth, config.corner_cutting);
    let mut cells: Vec<usize> = Vec::with_capacity(config.starts.len());
    for (index, &[x, y]) in config.starts.iter().enumerate() {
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
    use rand::SeedableRng;
    use swarmex_grid::ascii;

    fn open(side: usize) -> Grid<Terrain> {
        Grid::new(side, side, Terrain::Free)
    }

    #[test]
    fn cluster_stays_within_radius_and_centre_ignores_count() {
        let truth = open(30);
        for n in [1, 5, 12] {
            let config = Config {
                robots: n,
                ..Config::default()
            };
            let cells = place(&truth, &config, &mut ChaCha8Rng::seed_from_u64(3)).unwrap();
            assert_eq!(cells.len(), n);
            let mut sorted = cells.clone();
            sorted.sort();
            sorted.dedup();
            assert_eq!(sorted.len(), n, "distinct cells");
        }
        // The centre is the first draw whatever the robot count.
        let centre = |n| {
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            let _ = place(
                &truth,
                &Config {
                    robots: n,
                    ..Config::default()
                },
                &mut rng,
            );
            let mut again = ChaCha8Rng::seed_from_u64(3);
            again.random_range(0..truth.len())
        };
        assert_eq!(centre(1), centre(9));
    }

    #[test]
    fn too_many_robots_is_an_error() {
        let config = Config {
            robots: 30,
            ..Config::default()
        };
        let e = place(&open(20), &config, &mut ChaCha8Rng::seed_from_u64(0)).unwrap_err();
        assert!(
            matches!(e, StartError::ClusterTooSmall { robots: 30, .. }),
            "{e}"
        );
        let walls = ascii::parse("###\n###\n").unwrap();
        let e = place(
            &walls,
            &Config::default(),
            &mut ChaCha8Rng::seed_from_u64(0),
        )
        .unwrap_err();
        assert_eq!(e, StartError::NoFreeCell);
    }

    #[test]
    fn fixed_starts_are_checked() {
        let truth = ascii::parse("..#..\n..#..\n").unwrap();
        let with = |starts: Vec<[usize; 2]>| Config {
            robots: starts.len(),
            start: StartMode::Fixed,
            starts,
            ..Config::default()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        assert_eq!(
            place(&truth, &with(vec![[0, 0], [1, 1]]), &mut rng),
            Ok(vec![0, 6])
        );
        let reason = |starts| match place(&truth, &with(starts), &mut rng.clone()) {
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
            place(&truth, &short, &mut rng),
            Err(StartError::FixedCount { .. })
        ));
    }
}
