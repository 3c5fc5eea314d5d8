//! Every step of many seeded runs, on all four paper environments, keeps the model's invariants.

use crate::config;
use swarmex_grid::{Knowledge, Terrain};
use swarmex_sim::envs::PaperEnv;
use swarmex_sim::goal::unknown_reachable;
use swarmex_sim::{Config, End, Simulation, World};

/// Checks one step's transition from `before` to `after`.
fn check_step(before: &World, after: &World, config: &Config) {
    let truth = &after.truth;
    let n = after.positions.len();
    assert_eq!(after.steps, before.steps + 1);
    for i in 0..n {
        let (from, to) = (before.positions[i], after.positions[i]);
        assert_eq!(truth[to], Terrain::Free, "robot {i} in an obstacle");
        let (fx, fy) = truth.xy(from);
        let (tx, ty) = truth.xy(to);
        assert!(
            fx.abs_diff(tx) <= 1 && fy.abs_diff(ty) <= 1,
            "robot {i} jumped"
        );
        let diagonal = fx != tx && fy != ty;
        assert!(
            !diagonal || config.motion.motion == swarmex_sim::config::Connectivity::Eight,
            "robot {i} moved diagonally on a 4-connected grid"
        );
        if diagonal && !config.motion.corner_cutting {
            assert_eq!(
                truth[truth.index(tx, fy)],
                Terrain::Free,
                "robot {i} cut a corner"
            );
            assert_eq!(
                truth[truth.index(fx, ty)],
                Terrain::Free,
                "robot {i} cut a corner"
            );
        }
        for j in (0..i).filter(|_| !config.motion.robots_share_cells) {
            assert_ne!(to, after.positions[j], "robots {i} and {j} share a cell");
            let swapped = to == before.positions[j] && after.positions[j] == from;
            assert!(!swapped, "robots {i} and {j} swapped");
        }
        let (rb, ra) = (&before.robots[i], &after.robots[i]);
        let moved = from != to;
        assert_eq!(
            ra.moves,
            rb.moves + u64::from(moved),
            "robot {i} moves count"
        );
        assert_eq!(
            ra.stays,
            rb.stays + u64::from(!moved),
            "robot {i} stays count"
        );
        assert_eq!(
            ra.moves + ra.stays,
            after.steps,
            "robot {i} pays every step"
        );
    }
    for c in 0..truth.len() {
        let (k0, k1) = (before.known[c], after.known[c]);
        if !k0.is_unknown() {
            assert_eq!(k0, k1, "knowledge of cell {c} changed");
        }
    }
    check_state(after, config);
}

/// Checks what must hold of any world.
fn check_state(w: &World, config: &Config) {
    for c in 0..w.truth.len() {
        let k = w.known[c];
        assert!(
            k.is_unknown() || k == Knowledge::sensed(w.truth[c]),
            "cell {c} known wrongly"
        );
    }
    for &p in &w.positions {
        assert_eq!(
            w.known[p],
            Knowledge::Free,
            "a robot's own cell is known free"
        );
    }
    // SPEC 8's two forms of the end condition agree.
    assert_eq!(
        w.goal.is_complete(),
        !unknown_reachable(&w.known, &w.positions, config.motion.corners()),
        "end conditions disagree at step {}",
        w.steps
    );
}

fn run_checked(env: PaperEnv, config: &Config) -> swarmex_sim::Report {
    let mut sim = Simulation::new(env.shipped(), config).unwrap();
    let mut previous: Option<World> = None;
    let report = sim.run_observed(|w| {
        match &previous {
            Some(before) => check_step(before, w, config),
            None => check_state(w, config),
        }
        previous = Some(w.clone());
    });
    assert_eq!(
        report.moves + report.stays,
        report.steps * report.robots.len() as u64
    );
    let energy = report.moves as f64 * config.motion.move_cost
        + report.stays as f64 * config.motion.stay_cost;
    assert!((report.energy - energy).abs() < 1e-6 * energy.max(1.0));
    let c = &sim.world().coverage;
    let sensed = c
        .sensed_by
        .iter()
        .filter(|&&b| b != swarmex_sim::Coverage::NOBODY)
        .count();
    let shared = c
        .sensed_by
        .iter()
        .filter(|&&b| b == swarmex_sim::Coverage::MANY)
        .count();
    assert_eq!((c.sensed_cells, c.shared_cells), (sensed, shared));
    assert_eq!(
        sensed,
        sim.world().known_cells(),
        "every known cell was sensed by someone"
    );
    assert!((0.0..=1.0).contains(&report.overlap));
    // Each robot's own sensing: within the goal, and together every known cell.
    if let Some(own) = &c.own {
        for r in &report.robots {
            assert!((0.0..=1.0).contains(&r.explored.unwrap()));
        }
        let w = sim.world();
        for cell in 0..w.truth.len() {
            let by_someone = (0..report.robots.len()).any(|r| own.knows(r, cell));
            assert_eq!(by_someone, !w.known[cell].is_unknown(), "cell {cell}");
        }
        assert!(report.balance.unwrap() >= 0.0);
    }
    if report.robots.len() == 1 {
        assert_eq!(report.overlap, 0.0);
    }
    if report.complete {
        let (t50, t90) = (report.t50.unwrap(), report.t90.unwrap());
        assert!(
            t50 <= t90 && t90 <= report.steps,
            "{t50} {t90} {}",
            report.steps
        );
    }
    report
}

#[test]
fn paper_settings_on_every_environment() {
    for env in PaperEnv::ALL {
        for (robots, seed) in [(1, 0), (2, 1), (4, 2), (7, 3), (10, 4)] {
            let config = Config {
                robots,
                seed,
                ..Config::default()
            };
            let report = run_checked(env, &config);
            assert!(
                report.complete,
                "{env} with {robots} robots: {:?}",
                report.reason
            );
        }
    }
}

#[test]
fn other_options_keep_the_invariants() {
    let variants = [
        config(&[("congestion", "false")]),
        config(&[("corner_cutting", "true")]),
        config(&[("criterion", "time"), ("selection", "nearest-own")]),
        config(&[("replan_every", "4"), ("congestion_distance", "2")]),
        config(&[("line_of_sight", "false"), ("sensor_range", "2.5")]),
        config(&[("motion", "4")]),
        config(&[("robots_share_cells", "true"), ("congestion", "false")]),
        config(&[
            ("sensor_shape", "square"),
            ("motion", "4"),
            ("strategy", "minpos"),
        ]),
    ];
    for (k, base) in variants.into_iter().enumerate() {
        for env in PaperEnv::ALL {
            let config = Config {
                robots: 6,
                seed: 10 + k as u64,
                ..base.clone()
            };
            let report = run_checked(env, &config);
            assert!(report.complete, "{env}, variant {k}: {:?}", report.reason);
        }
    }
}

#[test]
fn lone_robot_explores_empty_completely() {
    let config = Config {
        robots: 1,
        seed: 5,
        ..Config::default()
    };
    let report = run_checked(PaperEnv::Empty, &config);
    assert!(report.complete);
    let r = &report.robots[0];
    assert_eq!(report.energy, r.moves as f64 + 0.3 * r.stays as f64);
    assert_eq!(r.moves + r.stays, report.steps);
    // Every free cell is known at the end, and so is every wall cell that borders the floor.
    assert_eq!(report.goal_unknown, 0);
    assert_eq!(report.goal_cells, 50 * 50 - 4);
}

#[test]
fn same_seed_same_run() {
    for env in PaperEnv::ALL {
        let config = Config {
            robots: 5,
            seed: 99,
            ..Config::default()
        };
        let a = Simulation::new(env.shipped(), &config).unwrap().run();
        let b = Simulation::new(env.shipped(), &config).unwrap().run();
        assert_eq!(a, b);
        let other = Config {
            seed: 100,
            ..config
        };
        let c = Simulation::new(env.shipped(), &other).unwrap().run();
        assert_ne!(a.robots, c.robots, "a different seed starts elsewhere");
    }
}

#[test]
fn end_conditions_max_steps_and_stall() {
    let config = Config {
        robots: 3,
        ..crate::config(&[("max_steps", "10")])
    };
    let report = Simulation::new(PaperEnv::Maze.shipped(), &config)
        .unwrap()
        .run();
    assert!(!report.complete);
    assert_eq!(report.reason, Some("max-steps"));
    assert_eq!(report.steps, 10);
    assert!(report.goal_unknown > 0);

    // A map the start sensing already completes ends at time 0.
    let boxed = swarmex_grid::ascii::parse("#####\n#...#\n#####\n").unwrap();
    let config = Config {
        robots: 3,
        ..crate::config(&[("stall_steps", "7")])
    };
    let mut sim = Simulation::new(boxed, &config).unwrap();
    let report = sim.run();
    // Three robots fill the corridor: all known at once, complete at time 0.
    assert!(report.complete);
    assert_eq!(report.steps, 0);
    assert_eq!(sim.end(), Some(End::Complete));
}

#[test]
fn stall_ends_a_run_where_nobody_moves() {
    // Sensor range 0: robots learn only the cells they stand on and the walls they push against. Planning
    // once in 1000 steps, they reach their first targets and stand still there, the map incomplete, until
    // the stall rule stops the run.
    let truth = swarmex_grid::ascii::parse("#######\n#.....#\n#######\n").unwrap();
    let run = |replan_every: &str| {
        let config = Config {
            robots: 2,
            ..crate::config(&[
                ("start", "fixed"),
                ("starts", "[[1, 1], [2, 1]]"),
                ("sensor_range", "0"),
                ("stall_steps", "5"),
                ("replan_every", replan_every),
            ])
        };
        Simulation::new(truth.clone(), &config).unwrap().run()
    };
    let report = run("1000");
    assert!(!report.complete);
    assert_eq!(report.reason, Some("stall"), "{report:?}");
    // Planning every step, they learn every wall of the corridor by touching it, and finish.
    let report = run("1");
    assert!(report.complete, "{report:?}");
}

#[test]
fn kernels_agree_on_whole_runs() {
    for env in PaperEnv::ALL {
        for (robots, seed) in [(1, 7), (3, 8), (9, 9)] {
            for criterion in ["energy", "time"] {
                let two = Config {
                    robots,
                    seed,
                    ..crate::config(&[("criterion", criterion)])
                };
                let mut per = two.clone();
                per.tang_jarvis.kernel = swarmex_sim::Kernel::PerRobot;
                let a = Simulation::new(env.shipped(), &two).unwrap().run();
                let mut b = Simulation::new(env.shipped(), &per).unwrap().run();
                b.config.tang_jarvis.kernel = a.config.tang_jarvis.kernel;
                assert_eq!(a, b, "{env}, {robots} robots, seed {seed}");
            }
        }
    }
}

#[test]
fn kernels_agree_on_whole_runs_of_large_teams() {
    // Beyond 64 robots the tie-list kernel plans; on 90 x 90 maps the runs last long enough to matter.
    for (env, robots) in [(PaperEnv::Random, 80), (PaperEnv::Empty, 100)] {
        let two = Config {
            robots,
            seed: 5,
            ..crate::config(&[("start", "uniform")])
        };
        let mut per = two.clone();
        per.tang_jarvis.kernel = swarmex_sim::Kernel::PerRobot;
        let map = env.generate(90, 90, 4).unwrap();
        let a = Simulation::new(map.clone(), &two).unwrap().run();
        let mut b = Simulation::new(map, &per).unwrap().run();
        b.config.tang_jarvis.kernel = a.config.tang_jarvis.kernel;
        assert!(a.complete, "{env}: {:?}", a.reason);
        assert_eq!(a, b, "{env}, {robots} robots");
    }
}

#[test]
fn percent_steps_follow_the_known_fraction() {
    for env in [PaperEnv::Maze, PaperEnv::Random] {
        let config = Config {
            robots: 3,
            ..Config::default()
        };
        let mut sim = Simulation::new(env.shipped(), &config).unwrap();
        // The known goal cells after each step, counted from the ground truth's goal set.
        let mut known_after: Vec<(usize, usize)> = Vec::new();
        let report = sim.run_observed(|w| {
            let total = w.goal.total();
            let known = (0..w.known.len())
                .filter(|&c| w.goal.contains(c) && !w.known[c].is_unknown())
                .count();
            known_after.push((known, total));
        });
        assert!(report.complete);
        assert_eq!(report.percent_steps.len(), 101);
        for (p, &step) in report.percent_steps.iter().enumerate() {
            let first = known_after
                .iter()
                .position(|&(k, t)| k * 100 >= p * t)
                .unwrap() as u64;
            assert_eq!(step, first, "{env:?}: {p}%");
        }
        assert_eq!(report.t50, Some(report.percent_steps[50]));
        assert_eq!(report.t90, Some(report.percent_steps[90]));
    }
}
