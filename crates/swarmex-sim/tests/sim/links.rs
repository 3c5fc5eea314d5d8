//! Links as real teams have them (SPEC 11, revised): robots seeing robots, records that age, lossy and
//! narrow links, and a base station, in whole runs.

use crate::config;
use swarmex_grid::ascii;
use swarmex_sim::comm::Heard;
use swarmex_sim::envs::PaperEnv;
use swarmex_sim::{Report, Simulation};

/// A room 12 x 5 with a wall segment in its middle column; robots at the given cells.
fn room(starts: &str, pairs: &[(&str, &str)]) -> Simulation {
    let truth = ascii::parse(
        "##############\n\
         #............#\n\
         #......#.....#\n\
         #......#.....#\n\
         #......#.....#\n\
         #............#\n\
         ##############",
    )
    .unwrap();
    let robots = starts.matches('[').count() - 1;
    let robots = robots.to_string();
    let mut all = vec![
        ("robots", robots.as_str()),
        ("start", "fixed"),
        ("starts", starts),
        ("comm_range", "0"),
        ("sensor_range", "6"),
    ];
    all.extend_from_slice(pairs);
    Simulation::new(truth, &config(&all)).unwrap()
}

#[test]
fn robots_in_view_are_known_where_they_stand_and_walls_hide_them() {
    // Robots 0 and 1 on the same row in view of each other; robot 2 behind the wall from robot 0.
    let sim = room("[[2, 3], [5, 3], [10, 3]]", &[]);
    let net = sim.world().comm.as_ref().unwrap();
    assert!(net.links.pairs.is_empty(), "comm_range = 0: no link");
    let seen = net.records.get(0, 1);
    assert_eq!(
        (seen.heard, seen.cell, seen.step),
        (Heard::Working, sim.world().positions[1], 0)
    );
    assert_eq!(net.records.get(0, 2).heard, Heard::Never, "behind the wall");
    assert_eq!(
        net.records.get(2, 0).heard,
        Heard::Never,
        "and the other way"
    );
    // Seen, not heard: no map crosses.
    let w = sim.world();
    let far = w.truth.index(12, 3);
    assert!(net.maps.knows(2, far) && !net.maps.knows(0, far));
    // Each step refreshes what is in view.
    let mut sim = sim;
    for _ in 0..5 {
        sim.step();
        let w = sim.world();
        let net = w.comm.as_ref().unwrap();
        for (i, k) in [(0, 1), (1, 0)] {
            let (from, to) = (w.positions[i], w.positions[k]);
            let (a, b) = (w.truth.xy(from), w.truth.xy(to));
            let d2 = (a.0.abs_diff(b.0).pow(2) + a.1.abs_diff(b.1).pow(2)) as f64;
            let r = net.records.get(i, k);
            if d2 <= 36.0 && swarmex_sim::sensor::clear_between(&w.truth, from, to) {
                assert_eq!((r.cell, r.step), (to, w.steps), "robot {i} sees robot {k}");
            }
        }
    }
}

/// The whole run on `env` of the configuration `common` with `extra` added.
fn run_on(env: PaperEnv, common: &[(&str, &str)], extra: &[(&str, &str)]) -> Report {
    let pairs: Vec<(&str, &str)> = common.iter().chain(extra).copied().collect();
    Simulation::new(env.shipped(), &config(&pairs))
        .unwrap()
        .run()
}

/// The run of the team that deadlocked before records aged: four Tang-Jarvis robots on Random,
/// comm_range = 3, comm_hops = 1, seed 2.
fn crowded(ttl: &str) -> Report {
    let team = [
        ("robots", "4"),
        ("seed", "2"),
        ("comm_range", "3"),
        ("comm_hops", "1"),
        ("max_steps", "3000"),
    ];
    run_on(PaperEnv::Random, &team, &[("record_ttl", ttl)])
}

#[test]
fn records_that_age_free_the_cells_a_departed_robot_claimed() {
    let aged = crowded("20");
    assert!(aged.complete, "{:?}", aged.reason);
    assert!(aged.robots.iter().all(|r| r.moves > 0));
    let comm = aged.comm.as_ref().unwrap();
    assert!(comm.record_age <= 20.0, "{}", comm.record_age);
    // A team of four on Random at comm_range = 10 (a comm.toml trial): with records that never age,
    // robots plan around where others were long ago and the run stalls; with ageing it completes.
    let team = [
        ("robots", "4"),
        ("seed", "2364760905502876806"),
        ("start_seed", "3672418375057804122"),
        ("comm_range", "10"),
        ("stall_steps", "100"),
    ];
    let run = |ttl: &str| run_on(PaperEnv::Random, &team, &[("record_ttl", ttl)]);
    let kept = run("\"inf\"");
    assert_eq!(kept.reason, Some("stall"));
    assert!(kept.comm.as_ref().unwrap().record_age > 20.0);
    assert!(run("20").complete);
}

#[test]
fn robots_that_see_each_other_but_cannot_talk_do_not_wait_on_each_other_for_good() {
    // Four Tang-Jarvis robots on the maze with comm_range = 0: two pairs end up in corridors in view of
    // each other, each waiting for the other to take the cells it knows of (which the other does not
    // know). A wait ages as a record does.
    let team = [
        ("robots", "4"),
        ("seed", "2220158881182648067"),
        ("start_seed", "497505299406497721"),
        ("comm_range", "0"),
        ("stall_steps", "100"),
    ];
    let run = |ttl: &str| run_on(PaperEnv::Maze, &team, &[("record_ttl", ttl)]);
    let waits = run("\"inf\"");
    assert_eq!(waits.reason, Some("stall"));
    let ages = run("20");
    assert!(ages.complete, "{:?} after {}", ages.reason, ages.steps);
}

#[test]
fn a_lossless_link_is_no_option_and_lossy_links_are_fewer_and_seeded() {
    let team = [("robots", "6"), ("comm_range", "8")];
    let run = |pairs: &[(&str, &str)]| run_on(PaperEnv::Chamber, &team, pairs);
    let plain = run(&[]);
    let mut zero = run(&[("comm_loss", "0")]);
    zero.config = plain.config.clone();
    assert_eq!(plain, zero);
    let lossy = run(&[("comm_loss", "0.5")]);
    assert_eq!(lossy, run(&[("comm_loss", "0.5")]), "seeded");
    let (p, l) = (plain.comm.unwrap(), lossy.comm.unwrap());
    assert!(
        l.links_per_step < 0.75 * p.links_per_step,
        "{} vs {}",
        l.links_per_step,
        p.links_per_step
    );
}

#[test]
fn a_narrow_link_fills_a_map_in_over_time() {
    // Two robots linked across the room from the start, a bandwidth of 5 cells a step.
    let narrow = |bandwidth: &str| {
        let mut sim = room(
            "[[2, 1], [11, 5]]",
            &[
                ("comm_range", "20"),
                ("comm_bandwidth", bandwidth),
                ("sensor_range", "3"),
            ],
        );
        let mut known = Vec::new();
        let mut sent = Vec::new();
        for _ in 0..6 {
            let w = sim.world();
            let net = w.comm.as_ref().unwrap();
            known.push((0..w.truth.len()).filter(|&c| net.maps.knows(0, c)).count());
            sent.push(net.cells_sent);
            sim.step();
        }
        (known, sent)
    };
    let (known, sent) = narrow("5");
    // At most 5 cells a step in each direction.
    for s in sent.windows(2) {
        assert!(s[1] - s[0] <= 10, "{sent:?}");
    }
    assert!(known.windows(2).all(|k| k[1] > k[0]), "{known:?}");
    // An unlimited link merges at once: robot 0 knows at the start what a narrow link brings later.
    let (wide, _) = narrow("\"inf\"");
    assert!(wide[0] > known[0] + 10, "{wide:?} vs {known:?}");
}

#[test]
fn a_base_station_relays_keeps_a_map_and_can_end_the_run() {
    let team = [("robots", "4"), ("comm_range", "6")];
    let run = |pairs: &[(&str, &str)]| run_on(PaperEnv::Empty, &team, pairs);
    // The base at the start cluster's edge: it knows what reaches it.
    let team = run(&[("base", "\"25,25\"")]);
    let base = team.comm.as_ref().unwrap().base_knows.clone().unwrap();
    assert_eq!(base.cell, [25, 25]);
    assert!(team.complete);
    let at_end = base.goal_known;
    assert!(at_end > 0.0 && at_end <= 1.0);
    if let Some(s90) = base.step_90 {
        assert!(s90 <= team.steps);
    }
    // Ending when the base knows: the robots bring what they know home, so the run is complete
    // with the base holding all of R and B, later than the team alone.
    let home = run(&[("base", "\"25,25\""), ("end", "\"base-knows\"")]);
    assert!(home.complete, "{:?}", home.reason);
    let known = home.comm.as_ref().unwrap().base_knows.clone().unwrap();
    assert_eq!(known.goal_known, 1.0);
    assert_eq!(known.step_100, Some(home.steps));
    assert!(home.steps >= team.steps);
}

#[test]
fn a_base_must_stand_on_a_free_cell_of_the_map() {
    let make = |base: &str| {
        let c = config(&[("robots", "2"), ("comm_range", "5"), ("base", base)]);
        Simulation::new(PaperEnv::Maze.shipped(), &c)
            .err()
            .map(|e| e.to_string())
    };
    let off = make("\"70,3\"").unwrap();
    assert!(off.contains("base = \"70,3\": outside the map"), "{off}");
    let wall = make("\"0,0\"").unwrap();
    assert!(wall.contains("base = \"0,0\": an obstacle"), "{wall}");
}
