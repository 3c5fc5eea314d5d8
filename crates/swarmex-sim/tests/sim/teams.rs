//! SPEC 13's teams of kinds in whole runs: each kind's speed, sensor and costs, the report naming each
//! robot's kind, every step within the rules (`check = true`).

use crate::config;
use swarmex_sim::envs::PaperEnv;
use swarmex_sim::strategy::STRATEGIES;
use swarmex_sim::Simulation;

const SCOUT_AND_CARRIERS: &str =
    "[{ name = \"scout\", count = 1, speed = 2, sensor_range = 8, move_cost = 2 }, { name = \"carrier\", sensor_range = 4, stay_cost = 0 }]";

#[test]
fn a_fast_scout_moves_up_to_its_speed_and_every_kind_pays_its_own_costs() {
    let c = config(&[
        ("robots", "4"),
        ("team", SCOUT_AND_CARRIERS),
        ("check", "true"),
    ]);
    let mut sim = Simulation::new(PaperEnv::Random.shipped(), &c).unwrap();
    let width = sim.world().truth.width();
    let (mut doubled, mut carriers_far) = (0, 0);
    while sim.end().is_none() {
        let before = sim.world().positions.clone();
        sim.step();
        for (r, (&a, &b)) in before.iter().zip(&sim.world().positions).enumerate() {
            let (ax, ay, bx, by) = (a % width, a / width, b % width, b / width);
            let far = ax.abs_diff(bx).max(ay.abs_diff(by));
            match r {
                0 => doubled += (far == 2) as usize,
                _ => carriers_far += (far > 1) as usize,
            }
        }
    }
    let report = sim.report();
    assert!(report.complete && report.violation.is_none(), "{report:?}");
    assert!(doubled > 10, "the scout made two moves in {doubled} steps");
    assert_eq!(carriers_far, 0, "carriers move one cell a step");
    let kinds: Vec<_> = report.robots.iter().map(|r| r.kind.as_deref()).collect();
    assert_eq!(
        kinds,
        [
            Some("scout"),
            Some("carrier"),
            Some("carrier"),
            Some("carrier")
        ]
    );
    let scout = &report.robots[0];
    assert!(
        scout.moves > report.steps / 2,
        "moves count each move: {}",
        scout.moves
    );
    assert_eq!(
        scout.energy,
        scout.moves as f64 * 2.0 + scout.stays as f64 * 0.3
    );
    for carrier in &report.robots[1..] {
        assert_eq!(carrier.energy, carrier.moves as f64);
        assert_eq!(carrier.moves + carrier.stays, report.steps);
    }
    let again = Simulation::new(PaperEnv::Random.shipped(), &c)
        .unwrap()
        .run();
    assert_eq!(again, report, "the same seed, the same run");
    // The default team's report names no kinds.
    let plain = Simulation::new(PaperEnv::Random.shipped(), &config(&[]))
        .unwrap()
        .run();
    assert!(plain.robots.iter().all(|r| r.kind.is_none()));
}

#[test]
fn a_team_of_one_kind_with_the_top_level_values_is_the_default_team() {
    let one = "[{ count = 4 }]";
    for env in PaperEnv::ALL {
        let mut a = Simulation::new(env.shipped(), &config(&[])).unwrap().run();
        let b = Simulation::new(env.shipped(), &config(&[("team", one)]))
            .unwrap()
            .run();
        a.config = b.config.clone();
        let kinds: Vec<_> = b.robots.iter().map(|r| r.kind.clone()).collect();
        let mut b = b;
        b.robots.iter_mut().for_each(|r| r.kind = None);
        assert_eq!(a, b, "{env:?}");
        assert!(kinds.iter().all(|k| k.as_deref() == Some("kind 1")));
    }
}

#[test]
fn every_strategy_runs_a_mixed_team_within_the_rules() {
    let team = "[{ count = 1, speed = 3, sensor_fov = 120 }, { sensor_beams = 32 }]";
    for info in STRATEGIES {
        let c = config(&[
            ("strategy", &format!("\"{}\"", info.name)),
            ("robots", "3"),
            ("team", team),
            ("check", "true"),
            ("max_steps", "3000"),
        ]);
        let r = Simulation::new(PaperEnv::Empty.shipped(), &c)
            .unwrap()
            .run();
        assert!(r.violation.is_none(), "{}: {:?}", info.name, r.violation);
        assert!(r.moves > 0, "{}", info.name);
    }
}

/// A room joined to another by a door one cell wide: a robot of radius 1 does not fit it.
const DOORWAY: &str = "\
#############
#.....#.....#
#.....#.....#
#...........#
#.....#.....#
#.....#.....#
#############
";

#[test]
fn a_wide_robot_does_not_pass_a_narrow_door_and_plans_around_it() {
    let truth = swarmex_grid::ascii::parse(DOORWAY).unwrap();
    let run = |team: &str, strategy: &str| {
        let c = config(&[
            ("robots", "1"),
            ("team", team),
            ("strategy", strategy),
            ("start", "\"fixed\""),
            ("starts", "[[2, 3]]"),
            ("sensor_range", "3"),
            ("check", "true"),
            ("max_steps", "400"),
        ]);
        let mut sim = Simulation::new(truth.clone(), &c).unwrap();
        let mut furthest = 0;
        while sim.end().is_none() {
            sim.step();
            furthest = furthest.max(sim.world().positions[0] % truth.width());
        }
        (sim.report(), furthest)
    };
    for strategy in ["\"tang-jarvis\"", "\"nearest-frontier\"", "\"hungarian\""] {
        let (narrow, far) = run("[{ count = 1 }]", strategy);
        assert!(narrow.complete && far > 6, "{strategy}: {narrow:?}");
        let (wide, far) = run("[{ count = 1, radius = 1 }]", strategy);
        assert!(wide.violation.is_none(), "{strategy}: {:?}", wide.violation);
        assert!(
            far < 6,
            "{strategy}: the wide robot went through the door to x = {far}"
        );
        // R and B are what it can reach and sense: the far room beyond its sensor's range is none of it.
        assert!(wide.goal_cells < narrow.goal_cells, "{strategy}");
        assert!(
            wide.complete,
            "{strategy}: {:?} {}",
            wide.reason, wide.steps
        );
    }
}

#[test]
fn a_radius_that_leaves_no_start_cell_is_refused() {
    let truth = swarmex_grid::ascii::parse(DOORWAY).unwrap();
    let c = config(&[("robots", "2"), ("team", "[{ count = 2, radius = 3 }]")]);
    let e = Simulation::new(truth.clone(), &c)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.starts_with("team: radius = 3 leaves no start cell"),
        "{e}"
    );
    let c = config(&[
        ("robots", "1"),
        ("team", "[{ count = 1, radius = 1 }]"),
        ("start", "\"fixed\""),
        ("starts", "[[1, 1]]"),
    ]);
    let e = Simulation::new(truth, &c).err().unwrap().to_string();
    assert!(
        e.contains("starts[0] = [1, 1]: a robot of radius 1 does not fit"),
        "{e}"
    );
}
