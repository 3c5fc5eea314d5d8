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

/// SPEC 5 read literally for a team whose robots have different radii: robot i's Self-Map on its own
/// configuration space (the known cells within its radius of a known obstacle closed, every other
/// robot's cell closed), each other robot j's distances on j's own space, O the least of them; the
/// candidates and the choice as SPEC 5 says. Returns each robot's target.
fn literal_targets(
    known: &swarmex_grid::Grid<swarmex_grid::Knowledge>,
    positions: &[usize],
    radii: &[f64],
    epsilon: f64,
    time: bool,
) -> Vec<Option<usize>> {
    use swarmex_dt::{Dist, DistanceTransform};
    use swarmex_grid::{Corners, Grid, Knowledge};
    let n = positions.len();
    let closed = |r: f64| -> Vec<usize> {
        (0..known.len())
            .filter(|&c| {
                !known[c].is_unknown()
                    && (0..known.len()).any(|o| {
                        let ((x, y), (ox, oy)) = (known.xy(c), known.xy(o));
                        known[o] == Knowledge::Obstacle
                            && (x as f64 - ox as f64).hypot(y as f64 - oy as f64) <= r + 1e-9
                    })
            })
            .collect()
    };
    let mut dt = DistanceTransform::new();
    let maps: Vec<Grid<Dist>> = (0..n)
        .map(|j| {
            let mut blocked: Vec<usize> =
                (0..n).filter(|&k| k != j).map(|k| positions[k]).collect();
            blocked.extend(closed(radii[j]));
            let mut out = Grid::new(1, 1, Dist::ZERO);
            dt.compute(
                known,
                &[positions[j]],
                &blocked,
                Corners::default(),
                &mut out,
            );
            out
        })
        .collect();
    let cells = |d: Dist| d.to_cells().unwrap_or(f64::INFINITY);
    (0..n)
        .map(|i| {
            let mut candidates = Vec::new();
            for c in (0..known.len()).filter(|&c| known[c].is_unknown()) {
                let s = cells(maps[i][c]);
                let o = (0..n)
                    .filter(|&j| j != i)
                    .map(|j| cells(maps[j][c]))
                    .fold(f64::INFINITY, f64::min);
                if s.is_finite() && s > 0.0 && o >= s && o > 0.0 {
                    candidates.push((c, s, o - s));
                }
            }
            let best = candidates
                .iter()
                .map(|x| x.2)
                .fold(f64::NEG_INFINITY, f64::max);
            candidates
                .iter()
                .filter(|x| match best.is_infinite() {
                    true => x.2.is_infinite(),
                    false => x.2 >= best - epsilon,
                })
                .min_by(|a, b| (a.1, a.0).partial_cmp(&(b.1, b.0)).unwrap())
                .map(|x| x.0)
                // The time criterion's fallback: the nearest unknown cell on the robot's own space.
                .or_else(|| {
                    let unknown = (0..known.len()).filter(|&c| known[c].is_unknown());
                    time.then(|| {
                        unknown
                            .filter(|&c| maps[i][c].is_reachable())
                            .min_by_key(|&c| (maps[i][c], c))
                    })
                    .flatten()
                })
        })
        .collect()
}

#[test]
fn tang_jarvis_plans_robots_of_different_radii_each_on_its_own_space_as_spec_5_reads() {
    let mut checked = 0;
    // The two-label kernel (one transform a space) and the per-robot one (a transform a robot).
    let kernels = [
        (PaperEnv::Random, "\"two-label\"", "\"energy\""),
        (PaperEnv::Chamber, "\"two-label\"", "\"energy\""),
        (PaperEnv::Empty, "\"two-label\"", "\"energy\""),
        (PaperEnv::Random, "\"per-robot\"", "\"energy\""),
        (PaperEnv::Chamber, "\"two-label\"", "\"time\""),
    ];
    for (env, kernel, criterion) in kernels {
        for seed in 0..3 {
            let seed = seed.to_string();
            let c = config(&[
                ("robots", "4"),
                ("seed", &seed),
                ("kernel", kernel),
                ("criterion", criterion),
                (
                    "team",
                    "[{ count = 1, radius = 2 }, { count = 2, radius = 1 }, {}]",
                ),
            ]);
            let mut sim = Simulation::new(env.shipped(), &c).unwrap();
            let radii = [2.0, 1.0, 1.0, 0.0];
            for _ in 0..30 {
                let (known, positions) = (sim.world().known.clone(), sim.world().positions.clone());
                if sim.step().is_some() {
                    break;
                }
                let want =
                    literal_targets(&known, &positions, &radii, 1e-9, criterion.contains("time"));
                let got: Vec<Option<usize>> = sim.plans().iter().map(|p| p.target).collect();
                assert_eq!(
                    got,
                    want,
                    "{env:?} {kernel} seed {seed} step {}",
                    sim.world().steps
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 200, "{checked}");
}

#[test]
fn in_a_team_of_radii_the_narrow_robot_takes_the_door_the_wide_one_cannot() {
    let truth = swarmex_grid::ascii::parse(DOORWAY).unwrap();
    for strategy in [
        "\"tang-jarvis\"",
        "\"nearest-frontier\"",
        "\"minpos\"",
        "\"hungarian\"",
        "\"burgard\"",
        "\"voronoi-frontier\"",
    ] {
        let c = config(&[
            ("robots", "2"),
            (
                "team",
                "[{ name = \"wide\", count = 1, radius = 1 }, { name = \"narrow\" }]",
            ),
            ("strategy", strategy),
            ("start", "\"fixed\""),
            ("starts", "[[2, 3], [3, 3]]"),
            ("sensor_range", "3"),
            ("check", "true"),
            ("max_steps", "400"),
        ]);
        let mut sim = Simulation::new(truth.clone(), &c).unwrap();
        let mut furthest = [0, 0];
        while sim.end().is_none() {
            sim.step();
            for (r, f) in furthest.iter_mut().enumerate() {
                *f = (*f).max(sim.world().positions[r] % truth.width());
            }
        }
        let report = sim.report();
        assert!(
            report.complete,
            "{strategy}: {:?} after {}",
            report.reason, report.steps
        );
        assert!(
            furthest[0] < 6 && furthest[1] > 6,
            "{strategy}: {furthest:?}"
        );
    }
}
