//! The `swarmex` binary end to end: outputs, determinism, and the handling of bad input.

use crate::common::{ok, rejects, stderr, stdout, swarmex, write};
use serde_json::Value;
use std::path::Path;

#[test]
fn run_json_has_the_documented_fields() {
    let out = swarmex(&[
        "run", "--env", "empty", "--robots", "3", "--seed", "4", "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert_eq!(text.lines().count(), 1, "exactly one JSON object");
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["complete"], true);
    assert_eq!(v["reason"], Value::Null);
    for key in ["steps", "energy", "moves", "stays", "explored_cells"] {
        assert!(v[key].is_number(), "{key}");
    }
    let robots = v["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 3);
    for r in robots {
        assert_eq!(r["start"].as_array().unwrap().len(), 2);
        assert_eq!(r["end"].as_array().unwrap().len(), 2);
        assert!(r["moves"].is_u64() && r["stays"].is_u64());
    }
    let config = &v["config"];
    assert_eq!(config["seed"], 4);
    assert_eq!(config["robots"], 3);
    assert_eq!(config["map"], "empty");
    assert_eq!(config["max_steps"], 20 * 2500);
    assert_eq!(config["stall_steps"], 2 * 2500);
    assert_eq!(config["stay_cost"], 0.3);
    assert_eq!(config["criterion"], "energy");
    assert_eq!(config["start"], "cluster");
    let moves = v["moves"].as_f64().unwrap();
    let stays = v["stays"].as_f64().unwrap();
    assert!((v["energy"].as_f64().unwrap() - (moves + 0.3 * stays)).abs() < 1e-6);
    // Coverage: after the first sensing and after every step, never falling, ending at 1; it agrees
    // with t50, t90 and the whole-percent steps.
    let coverage: Vec<f64> = v["coverage"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(coverage.len() as u64, v["steps"].as_u64().unwrap() + 1);
    assert!(coverage[0] > 0.0 && coverage.windows(2).all(|w| w[0] <= w[1]));
    assert_eq!(*coverage.last().unwrap(), 1.0);
    let first = |f: f64| coverage.iter().position(|&c| c >= f).unwrap() as u64;
    assert_eq!(v["t50"].as_u64(), Some(first(0.5)));
    assert_eq!(v["t90"].as_u64(), Some(first(0.9)));
    let percent = v["percent_steps"].as_array().unwrap();
    assert_eq!(percent.len(), 101);
    assert_eq!(percent[90].as_u64(), Some(first(0.9)));
}

#[test]
fn same_seed_gives_the_same_json() {
    let args = [
        "run", "--env", "chamber", "--robots", "5", "--seed", "17", "--json",
    ];
    let a = stdout(&swarmex(&args));
    let b = stdout(&swarmex(&args));
    assert!(!a.is_empty());
    assert_eq!(a, b);
    let c = stdout(&swarmex(&[
        "run", "--env", "chamber", "--robots", "5", "--seed", "18", "--json",
    ]));
    assert_ne!(a, c);
}

#[test]
fn options_come_from_toml_then_set_then_flags() {
    let dir = tempfile::tempdir().unwrap();
    let toml = write(
        dir.path(),
        "c.toml",
        "robots = 2\nsensor_range = 3\nselection = \"nearest-own\"\n",
    );
    let out = swarmex(&[
        "run",
        "--config",
        &toml,
        "--set",
        "sensor_range=4",
        "--set",
        "robots=6",
        "--robots",
        "3",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(v["config"]["robots"], 3);
    assert_eq!(v["config"]["sensor_range"], 4.0);
    assert_eq!(v["config"]["selection"], "nearest-own");
    assert_eq!(v["robots"].as_array().unwrap().len(), 3);
}

#[test]
fn max_steps_ends_a_run_incomplete() {
    let out = swarmex(&["run", "--env", "maze", "--max-steps", "5", "--json"]);
    assert!(out.status.success());
    let v: Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(v["complete"], false);
    assert_eq!(v["reason"], "max-steps");
    assert_eq!(v["steps"], 5);
    let human = stdout(&swarmex(&["run", "--env", "maze", "--max-steps", "5"]));
    assert!(
        human.contains("INCOMPLETE after 5 steps (max-steps)"),
        "{human}"
    );
}

#[test]
fn map_files_load_and_png_is_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let map = write(
        dir.path(),
        "room.txt",
        "##########\n#........#\n#..##....#\n#........#\n##########\n",
    );
    let png = dir.path().join("run.png");
    let out = swarmex(&[
        "run",
        "--map",
        &map,
        "--robots",
        "2",
        "--png",
        png.to_str().unwrap(),
        "--cell-px",
        "8",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("complete after"));
    let img = image::open(&png).unwrap().to_rgb8();
    // The 80 x 40 px map, framed below its title and beside its margin, with a legend below.
    let (margin, title) = (
        swarmex_render::figures::MARGIN,
        swarmex_render::figures::TITLE,
    );
    assert!(
        img.width() >= 80 + 2 * margin && img.height() > title + 40,
        "{:?}",
        img.dimensions()
    );
    // The top-left corner cell is wall and drawn dark; the wall (0,2) too; the margin is not.
    assert_eq!(img.get_pixel(margin + 1, title + 1).0, [40, 40, 40]);
    assert_eq!(img.get_pixel(margin + 4, title + 20).0, [40, 40, 40]);
    assert_ne!(img.get_pixel(margin - 2, title + 20).0, [40, 40, 40]);
}

#[test]
fn plan_prints_targets_and_next_steps() {
    let dir = tempfile::tempdir().unwrap();
    let snap = write(
        dir.path(),
        "s.json",
        &serde_json::json!({"rows": ["###########", "#?.......?#", "###########"], "robots": [[3, 1], [7, 1]]}).to_string(),
    );
    let out = swarmex(&["plan", &snap]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(
        v,
        serde_json::json!({"robots": [
            {"target": [1, 1], "next": [2, 1], "fallback": false},
            {"target": [9, 1], "next": [8, 1], "fallback": false}
        ]})
    );
    // `-` reads the snapshot from standard input, with the same answer.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_swarmex"))
        .args(["plan", "-"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::io::Write::write_all(
        &mut child.stdin.take().unwrap(),
        std::fs::read(&snap).unwrap().as_slice(),
    )
    .unwrap();
    let piped = child.wait_with_output().unwrap();
    assert_eq!(stdout(&piped), stdout(&out));
    // A robot with nothing of its own: energy stays, time moves.
    let snap = write(
        dir.path(),
        "t.json",
        &serde_json::json!({"rows": ["#######", "#?.....#"], "robots": [[2, 1], [5, 1]]})
            .to_string(),
    );
    rejects(&["plan", &snap], "rows[1] has 8 cells, expected 7");
    let snap = write(
        dir.path(),
        "u.json",
        &serde_json::json!({"rows": ["########", "#?.....#", "#......#", "########"], "robots": [[2, 1], [5, 1]]}).to_string(),
    );
    let energy: Value = serde_json::from_str(&stdout(&swarmex(&["plan", &snap]))).unwrap();
    assert_eq!(
        energy["robots"][1],
        serde_json::json!({"target": null, "next": [5, 1], "fallback": true})
    );
    let time: Value =
        serde_json::from_str(&stdout(&swarmex(&["plan", &snap, "--criterion", "time"]))).unwrap();
    assert_eq!(time["robots"][1]["fallback"], true);
    assert_eq!(time["robots"][1]["target"], serde_json::json!([1, 1]));
    // Round A: (5,1) -> (4,1) -> (3,1) -> (2,2) -> (1,1); among equal predecessors the smaller index.
    assert_eq!(time["robots"][1]["next"], serde_json::json!([4, 1]));
}

#[test]
fn generate_reproduces_the_shipped_maps() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for name in [
        "maze",
        "random",
        "empty",
        "chamber",
        "maze-loops",
        "chamber-tree",
        "random-2026",
    ] {
        let shipped = std::fs::read_to_string(root.join(format!("maps/paper/{name}.txt"))).unwrap();
        assert_eq!(ok(&["generate", name]), shipped, "{name}");
        // The file's own header gives the command that writes it.
        let command = shipped
            .lines()
            .nth(1)
            .unwrap()
            .strip_prefix("; made by: swarmex ")
            .unwrap();
        let args: Vec<&str> = command.split(' ').collect();
        assert_eq!(ok(&args), shipped, "{command}");
    }
    // A seed and keys change the shipped map's recipe; a recipe names the same map.
    let five = ok(&["generate", "maze", "--seed", "5", "--set", "corridor=2"]);
    assert!(
        five.starts_with("; swarmex map: maze?seed=5&corridor=2\n"),
        "{five}"
    );
    assert_eq!(ok(&["generate", "maze?corridor=2&seed=5"]), five);
    let small = ok(&[
        "generate", "chamber", "--width", "30", "--height", "20", "--set", "rows=2",
    ]);
    assert_eq!(small.lines().count(), 2 + 20);
    assert!(small.lines().nth(2).unwrap().len() == 30);
    let help = ok(&["generate", "--help"]);
    assert!(
        help.contains("doorway") && help.contains("density") && help.contains("loops"),
        "{help}"
    );
}

#[test]
fn generated_maps_run_and_bad_generator_input_is_refused() {
    let json = ok(&[
        "run",
        "--env",
        "chamber?seed=3&doors=2",
        "--robots",
        "3",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["complete"], true);
    assert_eq!(v["config"]["map"], "chamber?seed=3&doors=2");
    ok(&[
        "run",
        "--set",
        "map=maze?seed=2&corridor=3",
        "--robots",
        "2",
    ]);
    rejects(
        &["generate", "maze", "--set", "corridor=0"],
        "corridor = \"0\": expected a width from 1 to 4094",
    );
    rejects(
        &["generate", "maze", "--width", "2"],
        "--width 2: width = \"2\": expected a whole number from 3 to 4096",
    );
    rejects(
        &["generate", "maze", "--width", "6"],
        "corridor = \"2-3\": expected corridors that fit twice across a 6 x 50 map",
    );
    rejects(
        &["generate", "chamber", "--set", "doorway=20"],
        "at most doorway = 13",
    );
    rejects(
        &["generate", "chamber", "--set", "doorways=2"],
        "chamber has no key \"doorways\"",
    );
    rejects(
        &["generate", "random", "--set", "density=100%"],
        "expected a share from 0 to 0.5",
    );
    rejects(
        &["generate", "random", "--set", "density"],
        "--set density: expected KEY=VALUE",
    );
    rejects(
        &["generate", "office"],
        "\"office\": expected maze, random, empty or chamber",
    );
    rejects(
        &["generate", "maze?corridor=9&corridor=2"],
        "corridor is given twice",
    );
    rejects(
        &["run", "--env", "maze?wall=0"],
        "wall = \"0\": expected a whole number from 1",
    );
    rejects(
        &["run", "--set", "map=chamber?rows=0"],
        "map \"chamber?rows=0\": rows = \"0\"",
    );
    rejects(
        &["run", "--set", "map=office?rooms=2"],
        "\"office\" is no environment",
    );
}

#[test]
fn every_command_has_help() {
    for args in [
        vec!["--help"],
        vec!["run", "--help"],
        vec!["plan", "--help"],
        vec!["generate", "--help"],
    ] {
        let out = swarmex(&args);
        assert!(out.status.success(), "{args:?}");
        assert!(stdout(&out).contains("Usage:"), "{args:?}");
    }
}

/// The defaults `--help` states are the ones a run uses, and a choice's listed values are accepted.
#[test]
fn help_states_the_defaults_a_run_uses() {
    let help = ok(&["run", "--help"]);
    let report: serde_json::Value =
        serde_json::from_str(&ok(&["run", "--env", "maze", "--max-steps", "1", "--json"])).unwrap();
    for key in [
        "robots",
        "seed",
        "strategy",
        "criterion",
        "selection",
        "kernel",
    ] {
        let value = match &report["config"][key] {
            serde_json::Value::String(s) => s.clone(),
            other => other.to_string(),
        };
        let flag = format!("--{}", key.replace('_', "-"));
        let line = help
            .lines()
            .find(|l| l.trim_start().starts_with(&flag))
            .unwrap_or_else(|| panic!("{flag} is not in run --help"));
        assert!(line.contains(&format!("[default: {value}]")), "{line}");
        if let Some(values) = line.split("[possible values: ").nth(1) {
            for choice in values.trim_end_matches(']').split(", ") {
                let out = swarmex(&["run", "--env", "maze", "--max-steps", "1", &flag, choice]);
                assert!(out.status.success(), "{flag} {choice}");
            }
        }
    }
}

#[test]
fn bad_maps_are_rejected_with_their_place() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    rejects(
        &["run", "--map", "/nonexistent/m.txt"],
        "cannot read map file /nonexistent/m.txt",
    );
    rejects(&["run", "--map", &write(d, "e.txt", "")], "is empty");
    rejects(
        &["run", "--map", &write(d, "r.txt", "####\n#..#\n#.#\n")],
        "line 3: row has 3 cells, expected 4",
    );
    rejects(
        &["run", "--map", &write(d, "c.txt", "####\n#.x#\n####\n")],
        "line 2, column 3",
    );
    rejects(
        &["run", "--map", &write(d, "w.txt", "####\n####\n")],
        "no free cell",
    );
    rejects(
        &[
            "run",
            "--map",
            &write(d, "s.txt", "#####\n#...#\n#####\n"),
            "--robots",
            "4",
        ],
        "do not fit the start cluster",
    );
    rejects(&["run", "--set", "map=office"], "neither a shipped map");
}

#[test]
fn bad_options_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    rejects(&["run", "--set", "criterion=fast"], "--set criterion=fast");
    rejects(&["run", "--set", "robot=3"], "unknown key \"robot\"");
    rejects(&["run", "--set", "robots"], "expected KEY=VALUE");
    rejects(&["run", "--robots", "0"], "robots");
    rejects(&["run", "--robots", "many"], "--robots many");
    rejects(&["run", "--seed", "-1"], "--seed -1");
    rejects(&["run", "--set", "stay_cost=-0.5"], "stay_cost");
    rejects(
        &[
            "run",
            "--config",
            &write(d, "bad.toml", "robots = 3\nrobots = 4\n"),
        ],
        "bad.toml",
    );
    rejects(
        &[
            "run",
            "--config",
            &write(d, "bad2.toml", "sensor_range = \"far\"\n"),
        ],
        "line 1",
    );
    rejects(
        &["run", "--config", "/nonexistent/c.toml"],
        "cannot read config file",
    );
    // clap's own errors also exit with 2.
    rejects(&["run", "--criterion", "fast"], "invalid value 'fast'");
    rejects(
        &["run", "--env", "maze", "--map", "x.txt"],
        "cannot be used with",
    );
    rejects(
        &["run", "--set", "start=fixed", "--set", "starts=[[1,1]]"],
        "needs one cell in `starts` per robot",
    );
    // Communication and failures: the key, the value and what is accepted.
    for (set, needle) in [
        ("comm_range=-1", "comm_range = -1: expected a length >= 0"),
        ("comm_range=nan", "comm_range = NaN: expected a length >= 0"),
        (
            "comm_range=far",
            "expected a number of cells, metres like \"1.5m\", or \"inf\"",
        ),
        (
            "failure_rate=1.5",
            "failure_rate = 1.5: expected a probability in [0, 1]",
        ),
        (
            "failure_rate=-0.1",
            "failure_rate = -0.1: expected a probability in [0, 1]",
        ),
        ("failure_rate=nan", "failure_rate = NaN"),
        (
            "failures=7@3",
            "robot 7 fails at step 3, but a team of 4 has robots 0 to 3",
        ),
        ("failures=1@2.5", "\"1@2.5\": expected ROBOT@STEP"),
        ("failures=1@0", "a whole step from 1"),
        ("failures=one", "expected ROBOT@STEP"),
        ("comm_hops=2", "comm_hops = 2: 2: expected \"multi\" or 1"),
        ("comm_hops=all", "expected \"multi\" or 1"),
        (
            "share_positions=everywhere",
            "expected `in-range` or `global`",
        ),
        ("comm_line_of_sight=maybe", "comm_line_of_sight"),
        // Explore-Bench's options.
        ("motion=6", "motion = 6: \"6\": expected \"8\" or \"4\""),
        ("motion=diagonal", "expected \"8\" or \"4\""),
        (
            "sensor_shape=round",
            "expected one of `disc`, `square`, `explore-bench`",
        ),
        (
            "stop_coverage=0",
            "stop_coverage = 0: expected a share of R and B in (0, 1]",
        ),
        ("stop_coverage=1.5", "stop_coverage = 1.5: expected a share"),
        (
            "mmpf_attract=0",
            "mmpf_attract = 0: expected a finite number > 0",
        ),
        (
            "mmpf_cluster_distance=0",
            "mmpf_cluster_distance = 0: expected a whole number of cells from 1 to 1000",
        ),
        ("mmpf_max_iterations=0", "mmpf_max_iterations = 0"),
        ("mmpf_revisit_penalty=-2", "mmpf_revisit_penalty = -2"),
        ("robots_share_cells=yes", "robots_share_cells = yes"),
        // Links as real teams have them.
        (
            "record_ttl=0",
            "record_ttl = 0: expected a whole number >= 1 or \"inf\"",
        ),
        (
            "record_ttl=-3",
            "record_ttl = -3: -3: expected a whole number or \"inf\"",
        ),
        (
            "comm_loss=1",
            "comm_loss = 1: expected a probability in [0, 1)",
        ),
        (
            "comm_loss=-0.5",
            "comm_loss = -0.5: expected a probability in [0, 1)",
        ),
        (
            "comm_bandwidth=0",
            "comm_bandwidth = 0: expected a whole number >= 1 or \"inf\"",
        ),
        (
            "base=70,3",
            "base = \"70,3\": outside the map (columns 0..50, rows 0..50)",
        ),
        (
            "base=0,0",
            "base = \"0,0\": an obstacle; a base stands on a free cell",
        ),
        ("base=north", "expected a cell \"x,y\""),
        (
            "end=base-knows",
            "end = \"base-knows\": expected \"team-knows\" without a base",
        ),
        ("end=operator", "expected `team-knows` or `base-knows`"),
    ] {
        rejects(&["run", "--set", set], needle);
    }
}

#[test]
fn bad_snapshots_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    rejects(
        &[
            "plan",
            &write(d, "a.json", "{\"rows\": [\"...\"], \"robots\": [[0, 0]]"),
        ],
        "a.json",
    );
    rejects(
        &[
            "plan",
            &write(d, "b.json", "{\"rows\": [\"#.#\"], \"robots\": [[0, 0]]}"),
        ],
        "stands on '#'",
    );
    rejects(
        &[
            "plan",
            &write(d, "c.json", "{\"rows\": [\"#.#\"], \"robots\": [[5, 0]]}"),
        ],
        "outside the 3x1 map",
    );
    rejects(
        &[
            "plan",
            &write(d, "d.json", "{\"rows\": [\"#.#\"], \"robots\": []}"),
        ],
        "\"robots\" is empty",
    );
    rejects(
        &[
            "plan",
            &write(d, "e.json", "{\"rows\": [\"#.Q\"], \"robots\": [[1, 0]]}"),
        ],
        "unexpected character 'Q'",
    );
    rejects(
        &[
            "plan",
            &write(
                d,
                "f.json",
                "{\"rows\": [\"#..\"], \"robots\": [[1, 0]], \"extra\": 1}",
            ),
        ],
        "unknown field",
    );
    rejects(&["plan", &write(d, "g.json", "[1, 2]")], "g.json");
    rejects(&["plan", "/nonexistent/s.json"], "cannot read snapshot");
}

#[test]
fn a_failed_picture_write_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    for (flag, name) in [("--png", "run.png"), ("--gif", "run.gif")] {
        let target = dir.path().join("missing-dir").join(name);
        let out = swarmex(&[
            "run",
            "--env",
            "empty",
            "--robots",
            "1",
            flag,
            target.to_str().unwrap(),
        ]);
        assert_eq!(
            out.status.code(),
            Some(1),
            "{flag}: an output failure is not bad input"
        );
        assert!(stderr(&out).contains("cannot write"), "{}", stderr(&out));
        assert!(!target.exists());
    }
}

/// Decodes a GIF into (delay, width, height) per frame.
fn gif_frames(path: &Path) -> Vec<(u16, u16, u16)> {
    let bytes = std::fs::read(path).unwrap();
    let mut decoder = gif::DecodeOptions::new().read_info(&bytes[..]).unwrap();
    let mut frames = Vec::new();
    while let Some(f) = decoder.read_next_frame().unwrap() {
        frames.push((f.delay, f.width, f.height));
    }
    frames
}

#[test]
fn run_animates_into_a_gif() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.gif");
    let p = path.to_str().unwrap();
    let json = ok(&[
        "run", "--env", "random", "--robots", "4", "--json", "--gif", p,
    ]);
    let v: Value = serde_json::from_str(&json).unwrap();
    let steps = v["steps"].as_u64().unwrap() as usize;
    let frames = gif_frames(&path);
    assert_eq!(frames.len(), steps + 1, "the first sensing and every step");
    assert!(frames.iter().all(|f| (f.1, f.2) == (500, 522)));
    assert_eq!(
        frames.last().unwrap().0,
        100,
        "the last frame holds a second"
    );
    assert!(frames[..steps].iter().all(|f| f.0 == 10));
    // Every 5th step at 4 fps, and the last step.
    let text = ok(&[
        "run", "--env", "random", "--robots", "4", "--gif", p, "--every", "5", "--fps", "4",
    ]);
    let frames = gif_frames(&path);
    assert_eq!(
        frames.len(),
        steps / 5 + 1 + usize::from(!steps.is_multiple_of(5))
    );
    assert_eq!(frames[0].0, 25);
    assert!(
        text.contains(&format!(
            "animation: {p} ({} frames, one every 5 steps",
            frames.len()
        )),
        "{text}"
    );
    rejects(&["run", "--gif", p, "--fps", "0"], "--fps");
    rejects(&["run", "--gif", p, "--every", "0"], "--every");
}

#[test]
fn figures_draws_every_picture_of_a_moment() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fig");
    let o = out.to_str().unwrap();
    let text = ok(&[
        "figures", "--env", "maze", "--robots", "2", "--at", "7", "--out", o,
    ]);
    assert!(
        text.starts_with("10 figures of 2 robots on maze after 7 steps"),
        "{text}"
    );
    let mut names = vec!["trajectories.png".to_string(), "snapshot.png".to_string()];
    for x in ["A", "B"] {
        for kind in ["self", "others", "candidates", "gap"] {
            names.push(format!("{kind}-{x}.png"));
        }
    }
    for name in &names {
        let img = image::open(out.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        // 50 x 50 cells at 10 px, framed.
        assert!(
            img.width() >= 520 && img.height() >= 534,
            "{name}: {}x{}",
            img.width(),
            img.height()
        );
    }
    assert!(!out.join("self-C.png").exists());
    // The top-left map cell is the maze's border wall: dark in the trajectories (the ground truth),
    // and in the snapshot unknown after 7 steps, at the frame's offset (10, 34).
    let traj = image::open(out.join("trajectories.png")).unwrap().to_rgb8();
    assert_eq!(*traj.get_pixel(15, 39), image::Rgb([40, 40, 40]));
    let snap = image::open(out.join("snapshot.png")).unwrap().to_rgb8();
    assert_eq!(*snap.get_pixel(15, 39), image::Rgb([160, 160, 172]));
    rejects(
        &["figures", "--env", "empty", "--at", "100000", "--out", o],
        "--at 100000: the run ended after",
    );
    // Another strategy runs; the planner's maps stay Tang-Jarvis's at that moment.
    let minpos = dir.path().join("minpos");
    let text = ok(&[
        "figures",
        "--env",
        "random",
        "--strategy",
        "minpos",
        "--robots",
        "2",
        "--out",
        minpos.to_str().unwrap(),
    ]);
    assert!(
        text.starts_with("10 figures of 2 robots on random"),
        "{text}"
    );
    assert!(minpos.join("gap-B.png").exists());
    rejects(
        &["figures", "--strategy", "frontier-magic", "--out", o],
        "invalid value 'frontier-magic' for '--strategy <NAME>'",
    );
    rejects(
        &["figures", "--map", "/nonexistent.map", "--out", o],
        "nonexistent.map",
    );
}

#[test]
fn pictures_mark_links_failures_and_one_robots_own_map() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fig");
    let o = out.to_str().unwrap();
    let comm = [
        "--env",
        "chamber",
        "--robots",
        "4",
        "--set",
        "comm_range=6",
        "--set",
        "failures=1@3",
    ];
    let mut args = vec!["figures", "--at", "8", "--view", "0", "--out", o];
    args.extend(comm);
    let text = ok(&args);
    assert!(text.contains("view-A.png"), "{text}");
    let count = |img: &image::RgbImage, c: [u8; 3]| img.pixels().filter(|p| p.0 == c).count();
    let red = swarmex_render::FAILED.0;
    let snap = image::open(out.join("snapshot.png")).unwrap().to_rgb8();
    assert!(count(&snap, red) > 10, "robot B crossed out");
    let view = image::open(out.join("view-A.png")).unwrap().to_rgb8();
    assert!(view.width() > 2 * 500, "two panels side by side");
    // The run's picture crosses out the failed robot where it stopped.
    let png = dir.path().join("run.png");
    // (Tang-Jarvis stalls on this map with own maps: the picture is what is tested.)
    let mut args = vec!["run", "--allow-stall", "--png", png.to_str().unwrap()];
    args.extend(comm);
    let text = ok(&args);
    assert!(text.contains("failed at step 3"), "{text}");
    assert!(text.contains("own maps: "), "{text}");
    let run = image::open(&png).unwrap().to_rgb8();
    assert!(count(&run, red) > 10);
    // Titled and with a legend, as `figures` draws trajectories: text in the title band.
    let title = swarmex_render::figures::TITLE;
    let inked = (0..run.width())
        .flat_map(|x| (0..title).map(move |y| (x, y)))
        .filter(|&(x, y)| run.get_pixel(x, y).0[0] < 100)
        .count();
    assert!(
        inked > 100,
        "no title: {inked} dark pixels in the title band"
    );
    rejects(
        &["figures", "--view", "0", "--out", o],
        "--view 0: robots keep their own maps only with a finite comm_range",
    );
    rejects(
        &[
            "figures",
            "--view",
            "9",
            "--set",
            "comm_range=3",
            "--out",
            o,
        ],
        "--view 9: the team has robots 0 to 2",
    );
}

#[test]
fn both_kernels_give_the_same_run_and_plan() {
    let run = |kernel: &str| {
        let text = ok(&[
            "run", "--env", "chamber", "--robots", "7", "--seed", "2", "--json", "--kernel", kernel,
        ]);
        let mut v: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["config"]["kernel"], kernel);
        v["config"]["kernel"] = Value::Null;
        v
    };
    assert_eq!(run("two-label"), run("per-robot"));
    let dir = tempfile::tempdir().unwrap();
    let snapshot = write(
        dir.path(),
        "s.json",
        concat!("{", "\"rows\": [\"#########\", \"#..?????#\", \"#..?????#\", \"#...????#\", \"#########\"], \"robots\": [[1, 1], [2, 3], [1, 2]]}"),
    );
    let a = ok(&["plan", &snapshot, "--kernel", "two-label"]);
    let b = ok(&["plan", &snapshot, "--kernel", "per-robot"]);
    assert_eq!(a, b);
    rejects(&["run", "--kernel", "fast"], "--kernel");
}

#[test]
fn bench_prints_its_tables() {
    let text = ok(&["bench", "--quick", "--robots", "1,3", "--kernel", "both"]);
    for heading in [
        "## Distance transform",
        "| grid | 50x50 | 256x256 | 1024x1024 |",
        "## Planner step: Tang-Jarvis on den520d upscaled 4x (1024x1028",
    ] {
        assert!(text.contains(heading), "{heading} in {text}");
    }
    for kind in ["empty", "random", "maze"] {
        let row = text
            .lines()
            .find(|l| l.starts_with(&format!("| {kind} |")))
            .unwrap();
        let figures: Vec<f64> = row
            .split('|')
            .filter_map(|f| f.trim().parse().ok())
            .collect();
        assert_eq!(figures.len(), 3, "{row}");
        assert!(figures.iter().all(|&ns| ns > 0.0 && ns < 10_000.0), "{row}");
    }
    let three = text.lines().find(|l| l.starts_with("| 3 |")).unwrap();
    assert!(three.contains(" ms |") && three.contains("x |"), "{three}");
    assert!(
        !text.contains("## Whole run"),
        "--quick skips the whole run"
    );
    rejects(&["bench", "--robots", "0"], "--robots 0");
}

#[test]
fn unwritable_outputs_fail_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let nowhere = dir.path().join("missing-dir");
    // A run of 200,000 steps would take long: the check comes first, so this returns at once.
    let started = std::time::Instant::now();
    for args in [
        vec![
            "run",
            "--env",
            "maze",
            "--robots",
            "1",
            "--max-steps",
            "200000",
            "--gif",
        ],
        vec!["run", "--env", "maze", "--robots", "1", "--save-map"],
        vec!["maps", "show", "maze", "--png"],
        vec!["generate", "maze", "-o"],
    ] {
        let target = nowhere.join("x.png");
        let mut args = args.clone();
        args.push(target.to_str().unwrap());
        let out = swarmex(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(
            stderr(&out).contains("cannot write"),
            "{args:?}: {}",
            stderr(&out)
        );
        assert!(stdout(&out).is_empty(), "{args:?}: nothing ran");
    }
    assert!(started.elapsed().as_secs() < 30);
    let out = swarmex(&[
        "figures",
        "--out",
        dir.path().join("f").join("x").to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "figures creates its folders: {}",
        stderr(&out)
    );
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    use std::io::{BufRead, BufReader};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for args in [
        vec!["maps", "show", "--full"],
        vec!["generate", "maze", "--width", "2000", "--height", "2000"],
    ] {
        let mut args: Vec<String> = args.into_iter().map(String::from).collect();
        if args[0] == "maps" {
            args.push(
                root.join("maps/real/den520d.map")
                    .to_string_lossy()
                    .into_owned(),
            );
        }
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_swarmex"))
            .args(&args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
        assert!(lines.next().is_some() && lines.next().is_some());
        drop(lines);
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe"),
            "{args:?}: {err}"
        );
        #[cfg(unix)]
        {
            use std::os::unix::process::ExitStatusExt;
            assert!(
                out.status.success() || out.status.signal() == Some(libc_sigpipe()),
                "{args:?}: {:?}",
                out.status
            );
        }
    }
}

/// SIGPIPE's number on Linux and the BSDs.
#[cfg(unix)]
fn libc_sigpipe() -> i32 {
    13
}

#[test]
fn run_names_its_strategy_and_crops_its_picture() {
    let text = ok(&["run", "--strategy", "minpos", "--robots", "3"]);
    let header = text.lines().next().unwrap();
    assert_eq!(
        header,
        "swarmex run: 3 robots on random (50x50), seed 0, strategy minpos"
    );
    let tj = ok(&["run", "--robots", "3"]);
    assert!(tj.starts_with("swarmex run: 3 robots on random (50x50), seed 0, strategy tang-jarvis (criterion energy, selection max-gap)"), "{tj}");
    rejects(
        &["run", "--strategy", "minpoz"],
        "invalid value 'minpoz' for '--strategy <NAME>'",
    );
    // A scan is a known island in an unknown canvas: the picture shows the island, readable.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = tempfile::tempdir().unwrap();
    let map = root.join("maps/real/tb3_sandbox.yaml");
    let map = map.to_str().unwrap();
    let png = dir.path().join("tb3.png");
    let full = dir.path().join("full.png");
    let p = png.to_str().unwrap();
    let f = full.to_str().unwrap();
    let run = [
        "run",
        "--map",
        map,
        "--cell-size",
        "0.2",
        "--robots",
        "2",
        "--cell-px",
        "5",
    ];
    ok(&[&run[..], &["--png", p]].concat());
    ok(&[&run[..], &["--png", f, "--no-crop"]].concat());
    let (cropped, whole) = (image::open(&png).unwrap(), image::open(&full).unwrap());
    // 96 x 96 cells in all (480 px, framed); the known island is about 30 x 28 of them.
    let margin = swarmex_render::figures::MARGIN;
    assert_eq!(whole.width(), 480 + 2 * margin);
    assert!(
        cropped.height() + 300 < whole.height(),
        "{}x{} against {}x{}",
        cropped.width(),
        cropped.height(),
        whole.width(),
        whole.height()
    );
    ok(&[
        "run",
        "--map",
        map,
        "--cell-size",
        "0.2",
        "--robots",
        "2",
        "--png",
        p,
    ]);
    let readable = image::open(&png).unwrap();
    assert!(
        readable.width().max(readable.height()) >= 450,
        "{}x{}",
        readable.width(),
        readable.height()
    );
    // maps show draws readably by default too: about 500 px on the longer side of the known part.
    ok(&["maps", "show", map, "--cell-size", "0.2", "--png", p]);
    let shown = image::open(&png).unwrap();
    assert!(
        shown.width().max(shown.height()) >= 450,
        "{}x{}",
        shown.width(),
        shown.height()
    );
}

#[test]
fn mistyped_names_get_a_suggestion_and_their_place() {
    rejects(
        &["run", "--set", "sensor_rnage=4"],
        "unknown key \"sensor_rnage\" (did you mean \"sensor_range\"?)",
    );
    rejects(&["run", "--set", "map=mze"], "(did you mean \"maze\"?)");
    rejects(
        &["run", "--set", "strategy=minpoz"],
        "(did you mean \"minpos\"?)",
    );
    rejects(
        &["generate", "chamber", "--set", "door=2"],
        "(did you mean \"doors\"?)",
    );
    let dir = tempfile::tempdir().unwrap();
    let exp = write(dir.path(), "typo.toml", "maps = ['mze']\n");
    rejects(
        &["sweep", &exp],
        &format!("experiment file {exp}: map \"mze\""),
    );
    let cfg = write(dir.path(), "c.toml", "sensor_rang = 4\n");
    rejects(
        &["run", "--config", &cfg],
        "(did you mean \"sensor_range\"?)",
    );
    rejects(
        &["reproduce", "--set", "robots=3"],
        "robots is part of the run set, not an option of every run",
    );
}

#[test]
fn a_map_header_larger_than_its_file_is_refused_without_allocating() {
    let dir = tempfile::tempdir().unwrap();
    let map = write(
        dir.path(),
        "huge.map",
        "type octile\nheight 100000\nwidth 100000\nmap\n....\n",
    );
    rejects(
        &["run", "--map", &map, "--set", "max_cells=20000000000"],
        "line 2: the header says 100000 x 100000 = 10000000000 cells, but the whole file is",
    );
}

#[test]
fn the_example_partial_map_is_what_its_recorded_command_writes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("maps/examples/README.md")).unwrap();
    let command = readme
        .split('`')
        .find(|s| s.starts_with("swarmex run") && s.contains("partial.yaml"))
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("partial.yaml");
    let mut args: Vec<&str> = command.split_whitespace().skip(1).collect();
    let at = args.iter().position(|a| *a == "--save-map").unwrap();
    args[at + 1] = out.to_str().unwrap();
    ok(&args);
    for name in ["partial.yaml", "partial.pgm"] {
        assert_eq!(
            std::fs::read(dir.path().join(name)).unwrap(),
            std::fs::read(root.join("maps/examples").join(name)).unwrap(),
            "{name}"
        );
    }
}

/// What a user wrote wrong is said in a user's words, not serde's or Rust's.
#[test]
fn messages_speak_of_what_to_write_not_of_rust_types() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    rejects(
        &["run", "--robots", "-3"],
        "robots = -3: expected a whole number, at least 1",
    );
    rejects(
        &["run", "--robots", "2.5"],
        "expected a whole number, at least 1",
    );
    rejects(
        &["run", "--set", "seed=-1"],
        "seed = -1: expected a whole number, 0 or more",
    );
    rejects(
        &["run", "--set", "move_cost=x"],
        "move_cost = x: expected a finite number >= 0",
    );
    rejects(
        &["run", "--set", "congestion=3"],
        "congestion = 3: expected true or false",
    );
    let experiment = write(
        d,
        "x.toml",
        "name = \"x\"\nmaps = [\"empty\"]\nrobots = [-1]\n",
    );
    rejects(
        &["sweep", &experiment],
        "robots: expected a team size (a whole number, at least 1) or a list of team sizes",
    );
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let paper = root.join("experiments/paper.toml");
    rejects(
        &["run", "--config", paper.to_str().unwrap()],
        "it is an experiment file (it has `maps`",
    );
    let maze = root.join("maps/real/maze-32-32-2.map");
    rejects(
        &[
            "run",
            "--map",
            maze.to_str().unwrap(),
            "--downsample",
            "1000",
        ],
        "(1 x 1 cells after downsample 1000): the map has no free cell",
    );
    for out in [
        swarmex(&["run", "--robots", "-3"]),
        swarmex(&["sweep", &experiment]),
    ] {
        let text = crate::common::stderr(&out);
        assert!(
            !text.contains("usize") && !text.contains("untagged enum"),
            "{text}"
        );
    }
}

/// A run that ends on the stall rule exits with code 3 (0 with --allow-stall), and its GIF ends at the
/// last change instead of repeating one frame for thousands of steps.
#[test]
fn a_stalled_run_exits_3_and_its_gif_ends_at_its_last_change() {
    let dir = tempfile::tempdir().unwrap();
    let gif = dir.path().join("stall.gif");
    let args = [
        "run",
        "--env",
        "chamber",
        "--robots",
        "8",
        "--set",
        "comm_range=6",
        // Records that never age: robots wait on where others were (the deadlock ageing prevents).
        "--set",
        "record_ttl=inf",
        "--gif",
        gif.to_str().unwrap(),
    ];
    let out = swarmex(&args);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("the run stalled after"),
        "{}",
        stderr(&out)
    );
    let printed = stdout(&out);
    assert!(
        printed.contains("INCOMPLETE") && printed.contains("(stall)"),
        "{printed}"
    );
    assert!(printed.contains("nothing changed from step"), "{printed}");
    let steps: u64 = printed
        .lines()
        .find_map(|l| l.strip_prefix("INCOMPLETE after "))
        .and_then(|l| l.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options
        .read_info(std::fs::File::open(&gif).unwrap())
        .unwrap();
    let mut frames = 0u64;
    while decoder.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert!(frames * 4 < steps, "{frames} frames for {steps} steps");
    let mut allowed = args.to_vec();
    allowed.push("--allow-stall");
    assert_eq!(swarmex(&allowed).status.code(), Some(0));
}

/// A run with a base station prints when the base knew R and B, and draws its pictures (the base and
/// its links are drawn as `swarmex_render`'s tests hold).
#[test]
fn a_run_with_a_base_reports_it_and_draws_it() {
    let dir = tempfile::tempdir().unwrap();
    let (gif, png) = (dir.path().join("base.gif"), dir.path().join("base.png"));
    let run = |extra: &[&str]| {
        let mut args = vec![
            "run",
            "--env",
            "empty",
            "--robots",
            "4",
            "--set",
            "comm_range=6",
            "--gif",
            gif.to_str().unwrap(),
            "--png",
            png.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        ok(&args)
    };
    let text = run(&["--set", "base=25,25", "--set", "end=base-knows"]);
    assert!(
        text.contains("base at (25,25): knew 90% of R and B at step"),
        "{text}"
    );
    assert!(text.contains("100% at the end"), "{text}");
    assert!(gif.exists() && png.exists());
}
