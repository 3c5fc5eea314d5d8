//! Own maps, links and failures (SPEC 11 and 12) in whole runs: what crosses links and what does not, the
//! records of robots out of range, failures and their detection, and the shared map as the limit of an
//! unbounded range.

use crate::config;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use swarmex_grid::{ascii, Grid, Knowledge, Terrain};
use swarmex_sim::comm::Heard;
use swarmex_sim::envs::PaperEnv;
use swarmex_sim::{Config, Plan, Simulation, Strategy, StrategyKind, TangJarvis, TeamView};

/// A corridor 40 cells long and 3 high (walls around), robots at the given x on its middle row.
fn corridor(xs: &[usize], pairs: &[(&str, &str)]) -> Simulation {
    let mut text = "#".repeat(42) + "\n";
    for _ in 0..3 {
        text += &format!("#{}#\n", ".".repeat(40));
    }
    text += &"#".repeat(42);
    let truth = ascii::parse(&text).unwrap();
    let starts: Vec<String> = xs.iter().map(|x| format!("[{}, 2]", x + 1)).collect();
    let starts = format!("[{}]", starts.join(", "));
    let robots = xs.len().to_string();
    let mut all = vec![
        ("robots", robots.as_str()),
        ("start", "fixed"),
        ("starts", starts.as_str()),
        ("sensor_range", "1"),
    ];
    all.extend_from_slice(pairs);
    Simulation::new(truth, &config(&all)).unwrap()
}

fn knows(sim: &Simulation, r: usize, x: usize) -> bool {
    let w = sim.world();
    w.comm
        .as_ref()
        .unwrap()
        .maps
        .knows(r, w.truth.index(x + 1, 2))
}

#[test]
fn maps_cross_relay_chains_with_multi_hop_and_one_link_with_one_hop() {
    // Robots at x = 0, 2, 4 with range 2: a chain 0 - 1 - 2, robots 0 and 2 not linked directly.
    let multi = corridor(&[0, 2, 4], &[("comm_range", "2")]);
    let one = corridor(&[0, 2, 4], &[("comm_range", "2"), ("comm_hops", "1")]);
    let far = corridor(&[0, 20], &[("comm_range", "2")]);
    for sim in [&multi, &one] {
        let links = &sim.world().comm.as_ref().unwrap().links;
        assert_eq!(links.pairs, vec![(0, 1), (1, 2)]);
    }
    // Robot 2 sensed x = 5; robot 0 learns it through robot 1 only when robot 1 relays.
    assert!(knows(&multi, 0, 5));
    assert!(!knows(&one, 0, 5));
    assert!(knows(&one, 1, 5) && knows(&one, 0, 3));
    // Nothing leaks between components: robot 0 knows only what it sensed.
    assert!(knows(&far, 0, 1) && !knows(&far, 0, 19) && !knows(&far, 1, 1));
    // The union is what the swarm knows.
    let w = far.world();
    let known: usize = w.known.cells().iter().filter(|k| !k.is_unknown()).count();
    let net = w.comm.as_ref().unwrap();
    let either = (0..w.truth.len())
        .filter(|&c| net.maps.knows(0, c) || net.maps.knows(1, c))
        .count();
    assert_eq!(known, either);
}

#[test]
fn records_of_robots_out_of_range_keep_their_last_cell() {
    // Two robots side by side, linked at the start (range 1.5); they head apart along the corridor.
    let mut sim = corridor(&[19, 20], &[("comm_range", "1.5")]);
    let start = sim.world().positions[1];
    assert_eq!(
        sim.world().comm.as_ref().unwrap().records.get(0, 1).cell,
        start
    );
    for _ in 0..8 {
        sim.step();
    }
    let w = sim.world();
    let net = w.comm.as_ref().unwrap();
    assert!(net.links.pairs.is_empty(), "they drifted apart");
    let record = net.records.get(0, 1);
    assert_eq!(record.heard, Heard::Working);
    assert_ne!(
        record.cell, w.positions[1],
        "robot 0 has not heard where robot 1 went"
    );
    let (x0, _) = w.truth.xy(record.cell);
    let (x1, _) = w.truth.xy(w.positions[1]);
    assert!(
        x0 < x1,
        "the record is where robot 1 was, behind where it is"
    );
    // With global positions the record follows the robot without any link.
    let mut global = corridor(
        &[19, 20],
        &[("comm_range", "0"), ("share_positions", "\"global\"")],
    );
    for _ in 0..8 {
        global.step();
    }
    let w = global.world();
    let net = w.comm.as_ref().unwrap();
    assert_eq!(net.records.get(0, 1).cell, w.positions[1]);
    assert_eq!(net.records.get(0, 1).step, 8);
    // ... and no map crosses: robot 0 never knows what only robot 1 sensed.
    assert!(!knows(&global, 0, 21) && knows(&global, 1, 21));
}

/// The report of a run, with the fields own maps add cleared.
fn outcome(report: &swarmex_sim::Report) -> String {
    let mut r = report.clone();
    r.comm = None;
    r.config = Default::default();
    for robot in &mut r.robots {
        robot.contact = None;
        robot.goal_known = None;
    }
    format!("{r:?}")
}

#[test]
fn an_unbounded_range_is_the_shared_map_for_every_strategy() {
    // Every robot always in one component: the own maps are the shared map, every record is current,
    // and the group plans as the whole team does, so the runs are the shared map's.
    for strategy in StrategyKind::all() {
        for env in [PaperEnv::Random, PaperEnv::Maze] {
            let base = [
                ("strategy", strategy.name()),
                ("robots", "5"),
                ("max_steps", "400"),
            ];
            let shared = Simulation::new(env.shipped(), &config(&base))
                .unwrap()
                .run();
            let mut own = base.to_vec();
            own.push(("comm_range", "1e9"));
            let limited = Simulation::new(env.shipped(), &config(&own)).unwrap().run();
            assert_eq!(outcome(&shared), outcome(&limited), "{strategy} on {env:?}");
            let comm = limited.comm.unwrap();
            assert_eq!(comm.links_per_step, 10.0, "5 robots, all pairs linked");
            assert_eq!(comm.contact, 1.0);
        }
    }
    // One robot keeps the shared map whatever the range.
    let one = |pairs: &[(&str, &str)]| {
        let mut all = vec![("robots", "1")];
        all.extend_from_slice(pairs);
        Simulation::new(PaperEnv::Chamber.shipped(), &config(&all))
            .unwrap()
            .run()
    };
    assert_eq!(outcome(&one(&[])), outcome(&one(&[("comm_range", "0")])));
}

#[test]
fn a_failed_robot_stops_keeps_its_cell_and_stops_paying() {
    let env = PaperEnv::Empty;
    let run = |failures: &str| {
        let mut sim = Simulation::new(
            env.shipped(),
            &config(&[("robots", "3"), ("failures", failures)]),
        )
        .unwrap();
        let mut at_four = None;
        while sim.step().is_none() {
            if sim.world().steps == 4 {
                at_four = Some(sim.world().positions[1]);
            }
            if sim.world().steps > 4 {
                assert_eq!(Some(sim.world().positions[1]), at_four, "it moved");
            }
        }
        (sim.report(), at_four.unwrap())
    };
    let (report, cell) = run("\"1@5\"");
    let r1 = &report.robots[1];
    assert_eq!(r1.failed, Some(5));
    assert_eq!(
        r1.moves + r1.stays,
        4,
        "four steps worked, then nothing paid"
    );
    let (ex, ey) = (r1.end[0], r1.end[1]);
    assert_eq!(env.shipped().index(ex, ey), cell);
    let failures = report.failures.as_ref().unwrap();
    assert_eq!(failures.len(), 1);
    assert_eq!((failures[0].robot, failures[0].step), (1, 5));
    assert!(report.complete, "the others finish");
    // Everyone failing ends the run, incomplete.
    let (all, _) = run("\"0@5,1@5,2@5\"");
    assert_eq!(all.reason, Some("all-failed"));
    assert!(!all.complete);
    assert_eq!(all.steps, 4);
}

#[test]
fn random_failures_depend_on_the_seed_robot_and_step_only() {
    let failures = |robots: &str| {
        let c = config(&[
            ("robots", robots),
            ("failure_rate", "0.02"),
            ("max_steps", "60"),
        ]);
        let report = Simulation::new(PaperEnv::Random.shipped(), &c)
            .unwrap()
            .run();
        report.failures.unwrap()
    };
    let (small, large) = (failures("3"), failures("6"));
    assert!(!small.is_empty(), "no failure to compare");
    // Robots 0-2 fail at the same steps in both teams, as long as the smaller run lasts.
    let last = 60.min(small.iter().map(|f| f.step).max().unwrap_or(0));
    let common: Vec<_> = large
        .iter()
        .filter(|f| f.robot < 3 && f.step <= last)
        .collect();
    assert_eq!(common, small.iter().collect::<Vec<_>>());
}

/// Robot 0's plan for step 1 on `env` when robot 1 fails at step 1, with detection on or off.
fn first_plan(env: PaperEnv, seed: &str, detection: &str) -> (Plan, swarmex_sim::World) {
    let c = config(&[
        ("robots", "2"),
        ("seed", seed),
        ("failures", "\"1@1\""),
        ("failure_detection", detection),
    ]);
    let mut sim = Simulation::new(env.shipped(), &c).unwrap();
    let before = sim.world().clone();
    sim.step();
    (sim.plans()[0].clone(), before)
}

#[test]
fn detection_decides_whether_the_others_plan_around_a_failed_robot() {
    let mut differ = 0;
    for seed in 0..6 {
        let seed = seed.to_string();
        let (detected, w) = first_plan(PaperEnv::Random, &seed, "true");
        let (undetected, _) = first_plan(PaperEnv::Random, &seed, "false");
        let corners = <Config>::default().motion.corners();
        let plan = |known: &Grid<Knowledge>, positions: &[usize]| {
            let mut plans = vec![Plan::default()];
            TangJarvis::new(Default::default()).plan(
                &TeamView {
                    known,
                    positions,
                    ids: &[0, 1],
                    corners,
                    robots_share_cells: false,
                    window: swarmex_sim::window::Window::whole(known.width(), known.height()),
                    closed: None,
                    own_sensing: None,
                },
                &mut ChaCha8Rng::seed_from_u64(0),
                &mut plans,
            );
            plans.remove(0)
        };
        // Detected: robot 0 plans alone, the failed robot's cell a known obstacle.
        let mut known = w.known.clone();
        known[w.positions[1]] = Knowledge::Obstacle;
        assert_eq!(detected, plan(&known, &w.positions[..1]), "seed {seed}");
        // Undetected: the failed robot is still in robot 0's Others-Map.
        assert_eq!(undetected, plan(&w.known, &w.positions), "seed {seed}");
        differ += (detected.target != undetected.target) as usize;
    }
    assert!(differ > 0, "detection never changed a plan");
}

#[test]
fn a_failure_can_cut_a_room_off_and_what_only_its_map_held_is_lost() {
    // Robot 1 alone in a side room behind a one-cell door, robot 0 outside and far from it.
    let truth = ascii::parse(
        "##########\n\
         #........#\n\
         #........#\n\
         ####.#####\n\
         #........#\n\
         ##########",
    )
    .unwrap();
    let c = config(&[
        ("robots", "2"),
        ("start", "fixed"),
        ("starts", "[[1, 1], [4, 3]]"),
        ("sensor_range", "1"),
        ("comm_range", "1"),
        ("failures", "\"1@1\""),
    ]);
    let mut sim = Simulation::new(truth.clone(), &c).unwrap();
    let goal_before = sim.world().goal.total();
    let door = truth.index(4, 3);
    let below = truth.index(4, 4);
    assert!(
        sim.world().known[below] != Knowledge::Unknown,
        "robot 1 sensed below the door"
    );
    sim.step();
    let w = sim.world();
    // Robot 1 died in the doorway: the room below is cut off, R and B shrink.
    assert!(w.goal.total() < goal_before);
    assert!(!w.goal.contains(truth.index(6, 4)));
    assert!(
        w.goal.contains(door),
        "its cell is an obstacle next to R, so in B"
    );
    // Only robot 1's map held the cell below the door; it is lost to the swarm.
    assert_eq!(w.known[below], Knowledge::Unknown);
    assert_eq!(truth[below], Terrain::Free);
    let report = sim.run();
    assert!(report.complete, "{report:?}");
}

#[test]
fn comm_runs_are_deterministic() {
    let c = config(&[
        ("robots", "6"),
        ("comm_range", "4"),
        ("comm_line_of_sight", "true"),
        ("failure_rate", "0.01"),
        ("strategy", "minpos"),
    ]);
    let a = Simulation::new(PaperEnv::Chamber.shipped(), &c)
        .unwrap()
        .run();
    let b = Simulation::new(PaperEnv::Chamber.shipped(), &c)
        .unwrap()
        .run();
    assert_eq!(a, b);
}
