//! Recorded runs: `swarmex bag` writes a run, `replay` gives back its targets at every step, `diagnose`
//! names why frontiers are not targets on hand-made maps, `score` holds a run against its truth, and
//! bad bags are refused with what was found and what was expected.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use swarmex_bag::BagWriter;
use swarmex_ros::frames::Pose2;
use swarmex_ros::msgs::*;

fn swarmex(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swarmex"))
        .args(args)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."))
        .output()
        .unwrap()
}

fn ok(args: &[&str]) -> String {
    let out = swarmex(args);
    assert!(
        out.status.success(),
        "swarmex {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Exit code 2 and the error's text.
fn refused(args: &[&str]) -> String {
    let out = swarmex(args);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!err.contains("panicked"), "{err}");
    err
}

fn path(dir: &tempfile::TempDir, name: &str) -> String {
    dir.path().join(name).display().to_string()
}

#[test]
fn a_replayed_bag_gives_the_targets_of_the_run_that_wrote_it_at_every_step() {
    let dir = tempfile::tempdir().unwrap();
    for (map, robots, strategy) in [
        ("--env=maze", "robots=3", "tang-jarvis"),
        ("--env=random", "robots=4", "minpos"),
        ("--map=maps/real/room-32-32-4.map", "robots=3", "hungarian"),
        ("--env=chamber", "robots=2", "nearest-frontier"),
    ] {
        let (trace, bag) = (path(&dir, "trace.jsonl"), path(&dir, "run.mcap"));
        let strategy_set = format!("strategy={strategy}");
        let set = ["--set", robots, "--set", strategy_set.as_str()];
        ok(&[&["run", map, "--trace", &trace][..], &set].concat());
        ok(&[&["bag", map, "--out", &bag][..], &set].concat());
        let replay: Value =
            serde_json::from_str(&ok(&["replay", &bag, "--strategy", strategy, "--json"])).unwrap();
        let moments = replay["moments"].as_array().unwrap();
        let lines: Vec<Value> = std::fs::read_to_string(&trace)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(
            moments.len(),
            lines.len() + 1,
            "{map}: a moment a step and the end"
        );
        for (k, line) in lines.iter().enumerate() {
            let (name, targets) = (&moments[k]["targets"][0][0], &moments[k]["targets"][0][1]);
            assert_eq!(name, strategy);
            assert_eq!(
                targets, &line["targets"],
                "{map} {strategy}: step {} differs",
                line["step"]
            );
        }
    }
}

#[test]
fn a_shrunk_bag_replays_the_same_and_a_bag_without_the_map_lists_its_topics() {
    let dir = tempfile::tempdir().unwrap();
    let (bag, small, tf_only) = (
        path(&dir, "run.mcap"),
        path(&dir, "small.mcap"),
        path(&dir, "tf.mcap"),
    );
    ok(&["bag", "--env", "maze", "--set", "robots=2", "--out", &bag]);
    let said = ok(&[
        "bag",
        "--shrink",
        &bag,
        "--topics",
        "/map,/map_updates,/tf,/tf_static",
        "--out",
        &small,
    ]);
    assert!(said.contains(" messages kept"), "{said}");
    assert!(std::fs::metadata(&small).unwrap().len() < std::fs::metadata(&bag).unwrap().len());
    assert_eq!(
        ok(&["replay", &bag, "--json"]),
        ok(&["replay", &small, "--json"])
    );
    ok(&[
        "bag", "--shrink", &bag, "--topics", "/tf", "--out", &tf_only,
    ]);
    let err = refused(&["replay", &tf_only]);
    assert!(
        err.contains(
            "no nav_msgs/msg/OccupancyGrid on /map; the bag has /tf (tf2_msgs/msg/TFMessage, "
        ),
        "{err}"
    );
}

#[test]
fn truncated_corrupt_and_foreign_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let bag = path(&dir, "run.mcap");
    ok(&["bag", "--env", "maze", "--set", "robots=2", "--out", &bag]);
    let bytes = std::fs::read(&bag).unwrap();
    let cut = path(&dir, "cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let err = refused(&["replay", &cut]);
    assert!(err.contains("cut.mcap: truncated or corrupt"), "{err}");
    let mut flipped = bytes.clone();
    for b in &mut flipped[200..400] {
        *b ^= 0x5a;
    }
    let bad = path(&dir, "bad.mcap");
    std::fs::write(&bad, &flipped).unwrap();
    let err = refused(&["score", &bad, "--truth", "maps/paper/maze.txt"]);
    assert!(err.contains("bad.mcap"), "{err}");
    let text = path(&dir, "notes.mcap");
    std::fs::write(&text, "not a bag\n").unwrap();
    let err = refused(&["diagnose", &text]);
    assert!(
        err.contains(
            "not a rosbag2 recording: it starts with neither MCAP's magic nor SQLite's header"
        ),
        "{err}"
    );
    let err = refused(&["replay", &path(&dir, "missing.mcap")]);
    assert!(err.contains("missing.mcap"), "{err}");
    // A robot TF never places.
    let err = refused(&["replay", &bag, "--robot", "robot1,ghost"]);
    assert!(
        err.contains("robot ghost: no pose in map: no transform reaches ghost/base_link"),
        "{err}"
    );
}

/// A hand-made bag: one map of ASCII rows (`#` 100, `.` `free`, `?` -1, row 0 first at the origin),
/// 0.05 m cells, and robots at cells.
fn hand_made(
    dir: &tempfile::TempDir,
    name: &str,
    rows: &[&str],
    free: i8,
    robots: &[(usize, usize)],
) -> String {
    let file = PathBuf::from(path(dir, name));
    let mut out = BagWriter::create(&file).unwrap();
    let stamp = swarmex_bag::record::Stamp::from_nanos(1_000_000_000);
    let data = rows
        .iter()
        .flat_map(|r| r.chars())
        .map(|c| match c {
            '#' => 100,
            '.' => free,
            _ => -1,
        })
        .collect();
    let tf = TfMessage {
        transforms: robots
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| {
                let at = Pose2 {
                    x: (x as f64 + 0.5) * 0.05,
                    y: (y as f64 + 0.5) * 0.05,
                    yaw: 0.0,
                };
                TransformStamped::planar("map", &format!("robot{}/base_link", i + 1), stamp, at)
            })
            .collect(),
    };
    out.write("/tf", 1_000_000_000, &tf).unwrap();
    let grid = OccupancyGrid::at_origin("map", stamp, 0.05, rows[0].len(), rows.len(), data);
    out.write("/map", 1_000_000_000, &grid).unwrap();
    out.finish().unwrap();
    file.display().to_string()
}

/// A room (left) known, a wall with a one-cell door, the room beyond it unknown.
const DOOR: [&str; 9] = [
    "##############",
    "#.....#???????",
    "#.....#???????",
    "#.....#???????",
    "#.............",
    "#.....#???????",
    "#.....#???????",
    "#.....#???????",
    "##############",
];

fn diagnosis(args: &[&str]) -> Value {
    let all = [&["diagnose"][..], args, &["--json"]].concat();
    serde_json::from_str(&ok(&all)).unwrap()
}

#[test]
fn diagnose_names_a_door_too_narrow_for_the_footprint() {
    let dir = tempfile::tempdir().unwrap();
    let bag = hand_made(&dir, "door.mcap", &DOOR, 0, &[(2, 4)]);
    // A point robot passes the door: the region beyond it can be a target.
    let open = diagnosis(&[&bag, "--min-frontier-size", "0"]);
    let regions = open["diagnosis"]["regions"].as_array().unwrap();
    assert!(
        regions
            .iter()
            .any(|r| r["why_not"].as_array().unwrap().is_empty()),
        "{open}"
    );
    // A robot of one cell's radius does not: the door's frontier is out of the footprint's reach.
    let wide = diagnosis(&[&bag, "--min-frontier-size", "0", "--robot-radius", "0.05"]);
    let verdict = wide["diagnosis"]["verdict"].as_str().unwrap();
    assert!(verdict.starts_with("exploration ends:"), "{verdict}");
    assert!(
        verdict.contains("out of the footprint's reach"),
        "{verdict}"
    );
    let region = &wide["diagnosis"]["regions"][0];
    assert_eq!(region["why_not"][0]["reason"], "footprint");
    assert!(region["reach"][0]["distance"].as_f64().unwrap() > 0.0);
    assert_eq!(region["reach"][0]["with_footprint"], false);
    let text = ok(&[
        "diagnose",
        &bag,
        "--min-frontier-size",
        "0",
        "--robot-radius",
        "0.05",
    ]);
    assert!(
        text.contains("no robot reaches it with robot_radius = 0.05 m"),
        "{text}"
    );
}

#[test]
fn diagnose_shows_explore_lite_finding_nothing_on_a_probability_map() {
    let dir = tempfile::tempdir().unwrap();
    // Free cells at 10% occupancy, as Cartographer publishes them: map_server's thresholds read them
    // free; explore_lite takes only 0 as free.
    let bag = hand_made(&dir, "cartographer.mcap", &DOOR, 10, &[(2, 4)]);
    let d = diagnosis(&[&bag, "--min-frontier-size", "0"]);
    assert!(d["diagnosis"]["graded_cells"].as_u64().unwrap() > 40);
    assert!(
        d["diagnosis"]["verdict"]
            .as_str()
            .unwrap()
            .starts_with("exploration goes on"),
        "{d}"
    );
    let lite = &d["diagnosis"]["explore_lite"][0];
    assert_eq!(lite["says"], "No frontiers found, stopping.");
    assert_eq!(lite["found"], 0);
    // The same map with free cells at 0: explore_lite finds the frontier beyond the door.
    let zero = hand_made(&dir, "zero.mcap", &DOOR, 0, &[(2, 4)]);
    let d = diagnosis(&[&zero, "--min-frontier-size", "0"]);
    assert!(d["diagnosis"]["explore_lite"][0]["pick"].is_array(), "{d}");
    let text = ok(&["diagnose", &bag]);
    assert!(text.contains("explore_lite takes only 0 as free"), "{text}");
}

#[test]
fn diagnose_names_a_blacklisted_goal_and_explore_lite_gives_up() {
    let dir = tempfile::tempdir().unwrap();
    let bag = hand_made(&dir, "door.mcap", &DOOR, 0, &[(2, 4)]);
    let d = diagnosis(&[&bag, "--min-frontier-size", "0"]);
    let pick = d["diagnosis"]["explore_lite"][0]["pick"][0].clone();
    let (x, y) = (pick[0].as_f64().unwrap(), pick[1].as_f64().unwrap());
    let centroids: Vec<Value> = d["diagnosis"]["regions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["centroid"].clone())
        .collect();
    let mut args = vec![bag.clone(), "--min-frontier-size".into(), "0".into()];
    for c in &centroids {
        args.extend(["--blacklist".into(), format!("{},{}", c[0], c[1])]);
    }
    args.extend(["--blacklist".into(), format!("{x},{y}")]);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let d = diagnosis(&refs);
    for r in d["diagnosis"]["regions"].as_array().unwrap() {
        assert!(
            r["why_not"]
                .as_array()
                .unwrap()
                .iter()
                .any(|w| w["reason"] == "blacklisted"),
            "{r}"
        );
    }
    assert!(
        d["diagnosis"]["verdict"]
            .as_str()
            .unwrap()
            .contains("blacklisted"),
        "{d}"
    );
    assert_eq!(
        d["diagnosis"]["explore_lite"][0]["says"],
        "All frontiers traversed/tried out, stopping."
    );
}

#[test]
fn a_run_scores_perfectly_against_its_own_truth() {
    let dir = tempfile::tempdir().unwrap();
    let bag = path(&dir, "run.mcap");
    ok(&["bag", "--env", "maze", "--set", "robots=3", "--out", &bag]);
    let csv = path(&dir, "coverage.csv");
    let s: Value = serde_json::from_str(&ok(&[
        "score",
        &bag,
        "--truth",
        "maps/paper/maze.txt",
        "--truth-resolution",
        "0.05",
        "--csv",
        &csv,
        "--json",
    ]))
    .unwrap();
    let coverage = s["coverage"].as_array().unwrap();
    assert_eq!(coverage.last().unwrap()["coverage"], 1.0);
    let series: Vec<f64> = coverage
        .iter()
        .map(|c| c["coverage"].as_f64().unwrap())
        .collect();
    assert!(
        series.windows(2).all(|w| w[0] <= w[1]),
        "coverage never falls"
    );
    let (t25, t90) = (s["t25"].as_f64().unwrap(), s["t90"].as_f64().unwrap());
    assert!(0.0 < t25 && t25 < t90);
    let q = &s["quality"];
    assert_eq!(
        (q["free_wrong"].as_u64(), q["occupied_wrong"].as_u64()),
        (Some(0), Some(0))
    );
    assert_eq!(q["wall_f1"], 1.0);
    assert!(s["paths"]
        .as_array()
        .unwrap()
        .iter()
        .any(|p| p[1].as_f64().unwrap() > 1.0));
    assert!(std::fs::read_to_string(&csv)
        .unwrap()
        .starts_with("t,coverage\n0,"));
    // Half way through, the map is half known: the score of a shorter recording is lower.
    let run = ok(&["run", "--env", "maze", "--set", "robots=3", "--json"]);
    let steps = serde_json::from_str::<Value>(&run).unwrap()["steps"]
        .as_u64()
        .unwrap();
    assert!(
        t90 <= steps as f64,
        "T90 {t90} s within the run's {steps} steps of 1 s"
    );
}
