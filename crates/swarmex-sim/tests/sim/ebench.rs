//! Explore-Bench's options: the coverage stop, robots that share cells, and its planners on whole runs.

use crate::config;
use swarmex_sim::envs::PaperEnv;
use swarmex_sim::{Simulation, StrategyKind};

#[test]
fn the_coverage_stop_ends_at_the_first_step_the_share_is_reached() {
    for (env, share) in [(PaperEnv::Maze, "0.5"), (PaperEnv::Random, "0.98")] {
        let c = config(&[("stop_coverage", share), ("robots", "3")]);
        let mut sim = Simulation::new(env.shipped(), &c).unwrap();
        let wanted: f64 = share.parse().unwrap();
        let mut first = None;
        let report = sim.run_observed(|w| {
            let known = w.goal.total() - w.goal.remaining();
            if first.is_none() && known as f64 >= wanted * w.goal.total() as f64 {
                first = Some(w.steps);
            }
        });
        assert_eq!(Some(report.steps), first, "{env} at {share}");
        assert!(report.complete && report.reason.is_none());
        assert_eq!(report.stop, Some("coverage"));
        assert!(report.goal_unknown > 0, "stopped short of everything");
        // The default rule runs on to the end, and says nothing of a stop rule.
        let all = Simulation::new(env.shipped(), &config(&[("robots", "3")]))
            .unwrap()
            .run();
        assert!(all.steps > report.steps && all.stop.is_none());
    }
}

#[test]
fn robots_that_share_cells_stand_together_and_pass_each_other() {
    // Nearest-frontier sends robots that start together to the same cells: with shared cells nothing
    // stops them standing on one.
    let c = config(&[
        ("strategy", "nearest-frontier"),
        ("robots", "8"),
        ("robots_share_cells", "true"),
        ("congestion", "false"),
    ]);
    let mut sim = Simulation::new(PaperEnv::Empty.shipped(), &c).unwrap();
    let mut together = 0;
    let report = sim.run_observed(|w| {
        let mut cells = w.positions.clone();
        cells.sort_unstable();
        cells.dedup();
        together += usize::from(cells.len() < w.positions.len());
    });
    assert!(report.complete);
    assert!(together > 0, "no two robots ever shared a cell");
}

#[test]
fn explore_bench_planners_explore_the_paper_maps_to_its_stop() {
    for strategy in [
        StrategyKind::named("mmpf").unwrap(),
        StrategyKind::named("ebench-cost").unwrap(),
    ] {
        for env in [PaperEnv::Empty, PaperEnv::Chamber] {
            let c = config(&[
                ("strategy", strategy.name()),
                ("robots", "2"),
                ("stop_coverage", "0.98"),
                ("sensor_shape", "square"),
                ("robots_share_cells", "true"),
                ("congestion", "false"),
            ]);
            let report = Simulation::new(env.shipped(), &c).unwrap().run();
            assert!(report.complete, "{strategy} on {env}: {:?}", report.reason);
            let explored: Vec<f64> = report.robots.iter().map(|r| r.explored.unwrap()).collect();
            let mean = explored.iter().sum::<f64>() / 2.0;
            let spread = ((explored[0] - mean).powi(2) + (explored[1] - mean).powi(2)) / 2.0;
            assert!((report.balance.unwrap() - spread.sqrt()).abs() < 1e-12);
        }
    }
}
