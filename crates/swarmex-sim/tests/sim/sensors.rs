//! SPEC 13's sensors in whole runs: every strategy explores with a narrow field of view, with beams
//! that drop out, and turning in place at the start; headings follow the moves; every step keeps
//! SPEC's rules (`check = true`); the same seed gives the same run.
//!
//! Tang-Jarvis heads for unknown cells and so always faces what it goes to learn; a strategy that
//! heads for known frontier cells may arrive facing away from the unknown cell beside it and pace
//! between two frontier cells, or stand on one, without ever facing it (a run then ends on
//! `max_steps`). Here Tang-Jarvis and the frontier strategies that pick a frontier by a cost finish;
//! voronoi-frontier, ebench-cost (which both stand and pace so with a 90-degree view) and mmpf
//! (which falls short with the full sensor too) are held to the rules and to their seeds only.

use crate::config;
use swarmex_sim::envs::PaperEnv;
use swarmex_sim::sensor::Heading;
use swarmex_sim::strategy::STRATEGIES;
use swarmex_sim::Simulation;

/// The sensors of these runs, as `--set` pairs.
const SENSORS: [&[(&str, &str)]; 3] = [
    &[("sensor_fov", "90")],
    &[("sensor_beams", "24"), ("beam_dropout", "0.2")],
    &[
        ("sensor_fov", "120"),
        ("sensor_beams", "12"),
        ("scan_on_start", "true"),
    ],
];

/// The strategies that finish with each of [`SENSORS`].
const FINISH: [&str; 5] = [
    "tang-jarvis",
    "nearest-frontier",
    "minpos",
    "burgard",
    "hungarian",
];

#[test]
fn every_strategy_explores_with_every_sensor_and_keeps_the_rules() {
    for info in STRATEGIES {
        if info.name == "random-walk" || info.name == "potential-field" {
            continue; // they finish rooms by chance or not at all with the full sensor too
        }
        for sensor in SENSORS {
            let mut pairs = vec![
                ("strategy", info.name),
                ("robots", "3"),
                ("check", "true"),
                ("sensor_range", "6"),
                ("max_steps", "4000"),
            ];
            pairs.extend_from_slice(sensor);
            let quoted: Vec<(String, String)> = pairs
                .iter()
                .map(|&(k, v)| match k {
                    "strategy" => (k.to_string(), format!("\"{v}\"")),
                    _ => (k.to_string(), v.to_string()),
                })
                .collect();
            let pairs: Vec<(&str, &str)> = quoted
                .iter()
                .map(|(k, v)| (k.as_str(), v.as_str()))
                .collect();
            let c = config(&pairs);
            let a = Simulation::new(PaperEnv::Random.shipped(), &c)
                .unwrap()
                .run();
            assert!(
                a.violation.is_none(),
                "{} {sensor:?}: {:?}",
                info.name,
                a.violation
            );
            assert!(
                a.complete || !FINISH.contains(&info.name),
                "{} {sensor:?}: {:?} after {} steps",
                info.name,
                a.reason,
                a.steps
            );
            let b = Simulation::new(PaperEnv::Random.shipped(), &c)
                .unwrap()
                .run();
            assert_eq!(
                a, b,
                "{} {sensor:?}: the same seed, the same run",
                info.name
            );
        }
    }
}

#[test]
fn a_narrow_sensor_takes_longer_and_turning_in_place_helps_at_the_start() {
    let steps = |pairs: &[(&str, &str)]| {
        let mut all = vec![("robots", "4"), ("sensor_range", "6")];
        all.extend_from_slice(pairs);
        let r = Simulation::new(PaperEnv::Empty.shipped(), &config(&all))
            .unwrap()
            .run();
        assert!(r.complete);
        r.steps
    };
    let full = steps(&[]);
    let narrow = steps(&[("sensor_fov", "60")]);
    assert!(narrow > full, "{narrow} <= {full}");
    let start = |scan: &str| {
        let c = config(&[("sensor_fov", "60"), ("scan_on_start", scan)]);
        let sim = Simulation::new(PaperEnv::Empty.shipped(), &c).unwrap();
        let w = sim.world();
        w.known.cells().iter().filter(|k| !k.is_unknown()).count()
    };
    assert!(start("true") > 2 * start("false"));
}

#[test]
fn headings_are_the_direction_of_each_robots_last_move() {
    let c = config(&[("robots", "5"), ("sensor_fov", "90")]);
    let mut sim = Simulation::new(PaperEnv::Maze.shipped(), &c).unwrap();
    let width = sim.world().truth.width();
    assert!(sim.world().headings.iter().all(|&h| h == Heading::East));
    let mut turned = 0;
    for _ in 0..200 {
        let (before, headings) = (sim.world().positions.clone(), sim.world().headings.clone());
        if sim.step().is_some() {
            break;
        }
        let w = sim.world();
        for r in 0..before.len() {
            let want = Heading::of_move(width, before[r], w.positions[r]).unwrap_or(headings[r]);
            assert_eq!(w.headings[r], want, "robot {r}");
            turned += (want != headings[r]) as usize;
        }
    }
    assert!(turned > 20, "{turned}");
}
