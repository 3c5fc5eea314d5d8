//! Planning by groups on several threads: a run steps the same on one thread and on three, robot by
//! robot and step by step, for every strategy whose plans depend on the view alone.

use crate::config;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use swarmex_grid::{Grid, Terrain};
use swarmex_sim::{Simulation, StrategyKind};

/// A 256 x 256 grid (large enough for groups to plan at once) with a wall around and scattered
/// blocks of obstacles.
fn blocks() -> Grid<Terrain> {
    let (w, h) = (256, 256);
    let mut g = Grid::new(w, h, Terrain::Free);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..900 {
        let (x, y) = (rng.random_range(1..w - 4), rng.random_range(1..h - 4));
        let (bw, bh) = (rng.random_range(1..4), rng.random_range(1..4));
        for yy in y..y + bh {
            for xx in x..x + bw {
                g[yy * w + xx] = Terrain::Obstacle;
            }
        }
    }
    for x in 0..w {
        g[x] = Terrain::Obstacle;
        g[(h - 1) * w + x] = Terrain::Obstacle;
    }
    for y in 0..h {
        g[y * w] = Terrain::Obstacle;
        g[y * w + w - 1] = Terrain::Obstacle;
    }
    g
}

/// Steps a run of `pairs` `steps` times on a pool of `threads` threads; returns every robot's cell at
/// every step and the report.
fn trace(pairs: &[(&str, &str)], steps: usize, threads: usize) -> (Vec<Vec<usize>>, String) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = Simulation::new(blocks(), &config(pairs)).unwrap();
        let mut cells = Vec::new();
        for _ in 0..steps {
            let ended = sim.step().is_some();
            cells.push(sim.world().positions.clone());
            if ended {
                break;
            }
        }
        (cells, format!("{:?}", sim.report()))
    })
}

#[test]
fn groups_plan_the_same_on_one_thread_and_on_three() {
    let base = [
        ("robots", "12"),
        ("start", "uniform"),
        ("seed", "3"),
        ("sensor_range", "4"),
        ("comm_range", "10"),
    ];
    let mut cases: Vec<Vec<(&str, &str)>> = Vec::new();
    for kind in StrategyKind::all() {
        if !kind.info().needs.independent_plans {
            continue;
        }
        let mut pairs = base.to_vec();
        pairs.push(("strategy", kind.info().name));
        cases.push(pairs);
    }
    assert!(
        cases.len() >= 5,
        "strategies planned at once: {}",
        cases.len()
    );
    // Tang-Jarvis by one-hop links (a task a robot), with limited bandwidth, and with failures.
    let tj = |extra: &[(&'static str, &'static str)]| {
        let mut pairs = base.to_vec();
        pairs.extend_from_slice(extra);
        pairs
    };
    cases.push(tj(&[("comm_hops", "1")]));
    cases.push(tj(&[("comm_bandwidth", "30")]));
    cases.push(tj(&[
        ("failure_rate", "0.002"),
        ("failure_detection", "false"),
    ]));
    for pairs in &cases {
        let one = trace(pairs, 120, 1);
        let three = trace(pairs, 120, 3);
        assert!(one.0.len() > 50, "{pairs:?}: the run went on");
        let parted = one.0.iter().zip(&three.0).position(|(a, b)| a != b);
        assert_eq!(parted, None, "{pairs:?}: the step where the cells part");
        assert_eq!(one.0.len(), three.0.len(), "{pairs:?}: steps");
        assert_eq!(one.1, three.1, "{pairs:?}: the report");
    }
}
