//! `swarmex ros` in a closed loop over DDS: `swarmex ros-team` plays a Nav2 team (it publishes the map
//! and TF and serves `NavigateToPose` a robot) and the coordinator drives it, each its own process.
//!
//! Every scenario runs inside a network namespace of its own (`unshare --net`), whose only interface is
//! its loopback: DDS discovery, which multicasts on every interface, never reaches the machine's real
//! ones, and scenarios running side by side never see each other. Where namespaces cannot be made the
//! tests say so and stop.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_swarmex")
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Whether this machine lets a test make a network namespace with its loopback up.
fn namespaces_work() -> bool {
    let ok = Command::new("unshare")
        .args(["--net", "--map-root-user", "ip", "link", "set", "lo", "up"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        eprintln!(
            "skipped: cannot make a network namespace here (unshare --net and ip link), and DDS must \
             not run on this machine's real interfaces"
        );
    }
    ok
}

/// What one closed loop left behind.
struct Loop {
    dir: tempfile::TempDir,
    coordinator_rc: i32,
    coordinator_out: String,
    coordinator_log: String,
    team_log: String,
    team: Value,
}

impl Loop {
    fn robot(&self, ns: &str) -> &Value {
        self.team["robots"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["namespace"] == ns)
            .unwrap()
    }

    fn total(&self, field: &str) -> u64 {
        self.team["robots"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r[field].as_u64().unwrap())
            .sum()
    }

    fn plans(&self) -> Vec<PathBuf> {
        let mut files: Vec<PathBuf> = std::fs::read_dir(self.dir.path().join("plans"))
            .map(|d| d.map(|e| e.unwrap().path()).collect())
            .unwrap_or_default();
        files.sort();
        files
    }

    fn assert_no_panic(&self) {
        for log in [&self.coordinator_log, &self.team_log] {
            assert!(!log.contains("panicked"), "{log}");
        }
    }
}

/// Runs the team and the coordinator in a namespace of their own; the coordinator exits when
/// exploration ends (or is stopped after `limit` seconds), then the team is stopped and writes its
/// report.
fn closed_loop(team: &[&str], coordinator: &[&str], limit: u32) -> Loop {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let quote = |args: &[&str]| {
        args.iter()
            .map(|a| format!("'{a}'"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let script = format!(
        r#"
ip link set lo up
"$BIN" ros-team {team} --report "$DIR/team.json" >"$DIR/team.out" 2>"$DIR/team.err" &
team=$!
"$BIN" ros {coordinator} --exit-when-done --plan-log "$DIR/plans" >"$DIR/coord.out" 2>"$DIR/coord.err" &
coord=$!
i=0
while kill -0 $coord 2>/dev/null; do
  sleep 0.1; i=$((i+1))
  if [ $i -eq {ticks} ]; then echo "stopped after {limit} s" >>"$DIR/coord.err"; kill -TERM $coord; fi
done
wait $coord; echo $? >"$DIR/coord.rc"
kill -TERM $team; wait $team
"#,
        team = quote(team),
        coordinator = quote(coordinator),
        ticks = limit * 10,
    );
    let status = Command::new("unshare")
        .args(["--net", "--map-root-user", "sh", "-c", &script])
        .env("BIN", bin())
        .env("DIR", d)
        .current_dir(repo())
        .status()
        .unwrap();
    assert!(status.success());
    let read = |f: &str| std::fs::read_to_string(d.join(f)).unwrap_or_default();
    let team = serde_json::from_str(&read("team.json")).unwrap_or_else(|e| {
        panic!("team report: {e}\n{}", read("team.err"));
    });
    Loop {
        coordinator_rc: read("coord.rc").trim().parse().unwrap_or(-1),
        coordinator_out: read("coord.out"),
        coordinator_log: read("coord.err"),
        team_log: read("team.err"),
        team,
        dir,
    }
}

/// Each planning file's snapshot through `swarmex plan` (with `set`) gives the targets the coordinator
/// took; every `every`th file is checked. Returns how many were.
fn plans_equal_swarmex_plan(run: &Loop, set: &[&str], every: usize) -> usize {
    let plans = run.plans();
    assert!(!plans.is_empty(), "no plannings recorded");
    let mut checked = 0;
    for file in plans.iter().step_by(every) {
        let record: Value = serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
        let snapshot = file.with_extension("snapshot.json");
        std::fs::write(&snapshot, record["snapshot"].to_string()).unwrap();
        let mut args = vec!["plan".to_string(), snapshot.display().to_string()];
        for s in set {
            args.extend(["--set".to_string(), s.to_string()]);
        }
        let out = Command::new(bin()).args(&args).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let planned: Value = serde_json::from_slice(&out.stdout).unwrap();
        let targets: Vec<Value> = planned["robots"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["target"].clone())
            .collect();
        assert_eq!(
            Value::Array(targets),
            record["targets"],
            "{}: swarmex plan and the coordinator differ",
            file.display()
        );
        checked += 1;
    }
    checked
}

fn assert_explored(run: &Loop) {
    assert_eq!(run.coordinator_rc, 0, "{}", run.coordinator_log);
    assert!(
        run.coordinator_out
            .starts_with("exploration ended: explored"),
        "{}\n{}",
        run.coordinator_out,
        run.coordinator_log
    );
    assert_eq!(
        run.team["known"], run.team["reachable"],
        "the team knows every free cell it can reach\n{}",
        run.coordinator_log
    );
}

#[test]
fn a_team_explores_a_shipped_map_and_every_plan_is_swarmex_plans() {
    if !namespaces_work() {
        return;
    }
    let run = closed_loop(
        &[
            "--env",
            "maze",
            "--set",
            "robots=3",
            "--step-period",
            "0.01",
        ],
        &[
            "--robot",
            "robot1,robot2,robot3",
            "--robot-radius",
            "0",
            "--planner-period",
            "0.1",
        ],
        120,
    );
    assert_explored(&run);
    run.assert_no_panic();
    assert!(run.total("succeeded") > 0);
    assert_eq!(run.total("aborted"), 0, "{}", run.coordinator_log);
    let checked = plans_equal_swarmex_plan(&run, &[], 1);
    eprintln!(
        "maze: {} steps, {} plannings checked, goals {} ({} reached)",
        run.team["steps"],
        checked,
        run.total("goals"),
        run.total("succeeded")
    );
}

#[test]
fn a_team_explores_a_real_map_with_a_map_a_robot_and_namespaced_tf() {
    if !namespaces_work() {
        return;
    }
    let team = [
        "--map",
        "maps/real/depot.yaml",
        "--set",
        "robots=3",
        "--set",
        "sensor_range=3.5m",
        "--per-robot-maps",
        "--tf",
        "namespaced",
        "--step-period",
        "0.005",
    ];
    // The starts the team prints, as --init-pose for the coordinator (the same seed places them).
    let starts = starts_of(&team);
    let mut coordinator = vec![
        "--robot",
        "robot1,robot2,robot3",
        "--robot-radius",
        "0",
        "--planner-period",
        "0.2",
        "--set",
        "strategy=minpos",
    ];
    for s in &starts {
        coordinator.extend(["--init-pose", s.as_str()]);
    }
    let run = closed_loop(&team, &coordinator, 400);
    assert_explored(&run);
    run.assert_no_panic();
    let checked = plans_equal_swarmex_plan(&run, &["strategy=minpos"], 10);
    eprintln!(
        "depot: {} steps, {} plannings checked, goals {} ({} reached, {} aborted)",
        run.team["steps"],
        checked,
        run.total("goals"),
        run.total("succeeded"),
        run.total("aborted")
    );
}

/// The `--init-pose` of each robot the team would place, read from what `ros-team` says as it starts
/// (it is stopped at once: it is run with a step period no robot waits for).
fn starts_of(team: &[&str]) -> Vec<String> {
    let script =
        r#"ip link set lo up; "$BIN" ros-team "$@" 2>&1 & p=$!; sleep 1; kill -TERM $p; wait $p"#;
    let mut args = vec!["--net", "--map-root-user", "sh", "-c", script, "sh"];
    args.extend(team);
    let out = Command::new("unshare")
        .args(&args)
        .env("BIN", bin())
        .current_dir(repo())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let starts: Vec<String> = text
        .lines()
        .filter_map(|l| l.split("--init-pose ").nth(1))
        .map(|s| s.trim_end_matches(')').to_string())
        .collect();
    assert!(!starts.is_empty(), "{text}");
    starts
}

#[test]
fn a_refused_door_aborts_goals_that_are_blacklisted_and_the_rest_goes_on() {
    if !namespaces_work() {
        return;
    }
    // A side room of the maze (x 36-44, y 36-40 as the map shows it) refused: goals in it abort and
    // are blacklisted, and the robots explore the rest.
    let run = closed_loop(
        &[
            "--env",
            "maze",
            "--set",
            "robots=2",
            "--step-period",
            "0.01",
            "--refuse",
            "36,36,44,40",
        ],
        &[
            "--robot",
            "robot1,robot2",
            "--robot-radius",
            "0",
            "--planner-period",
            "0.1",
        ],
        120,
    );
    run.assert_no_panic();
    assert_eq!(run.coordinator_rc, 0, "{}", run.coordinator_log);
    assert!(run.total("aborted") > 0, "{}", run.team);
    assert!(
        run.coordinator_log
            .contains("aborted: blacklisted within 0.5 m"),
        "{}",
        run.coordinator_log
    );
    assert!(run.coordinator_out.starts_with("exploration ended:"));
    let (known, reachable) = (
        run.team["known"].as_u64().unwrap(),
        run.team["reachable"].as_u64().unwrap(),
    );
    assert!(
        known * 2 > reachable,
        "{known} of {reachable}\n{}",
        run.coordinator_log
    );
}

#[test]
fn a_robot_that_stops_answering_times_out_and_the_others_finish() {
    if !namespaces_work() {
        return;
    }
    let run = closed_loop(
        &[
            "--env",
            "maze",
            "--set",
            "robots=3",
            "--step-period",
            "0.02",
            "--mute",
            "robot3@0.5",
        ],
        &[
            "--robot",
            "robot1,robot2,robot3",
            "--robot-radius",
            "0",
            "--planner-period",
            "0.1",
            "--progress-timeout",
            "1.5",
            // Every robot always has a target under nearest-frontier (Tang-Jarvis lets a robot with
            // others near it stay).
            "--set",
            "strategy=nearest-frontier",
        ],
        180,
    );
    run.assert_no_panic();
    assert!(run.team_log.contains("robot3: stops answering"));
    assert!(
        run.coordinator_log.contains("robot3: no progress toward"),
        "{}",
        run.coordinator_log
    );
    assert!(
        run.coordinator_log
            .contains("robot3: 2 goals in a row timed out"),
        "{}",
        run.coordinator_log
    );
    assert_explored(&run);
    assert!(run.robot("robot1")["moves"].as_u64().unwrap() > 0);
}

#[test]
fn bad_messages_are_logged_once_and_the_robots_are_still_served() {
    if !namespaces_work() {
        return;
    }
    let run = closed_loop(
        &[
            "--env",
            "maze",
            "--set",
            "robots=2",
            "--step-period",
            "0.01",
            "--send-bad-input",
        ],
        &[
            "--robot",
            "robot1,robot2,ghost",
            "--robot-radius",
            "0",
            "--planner-period",
            "0.1",
            "--pose-timeout",
            "1",
        ],
        120,
    );
    run.assert_no_panic();
    let log = &run.coordinator_log;
    let once = |needle: &str| {
        let n = log.matches(needle).count();
        assert_eq!(n, 1, "{needle:?} said {n} times:\n{log}");
    };
    once("map on /map not taken: resolution 0: expected metres a cell, more than 0");
    once("map on /map not taken: 50 x 50 cells but 1250 values in data: expected 2500");
    once("map on /map not taken: 100000 x 100000 cells is more than max_cells = 64000000");
    once("/tf: transform map -> nan/base_link holds a number that is not finite");
    once("ghost: no pose for");
    assert!(log.contains("loop back to ghost/"), "{log}");
    assert!(
        log.contains("update of /map not taken: update 4 x 4 at (50, 0): outside the 50 x 50 map"),
        "{log}"
    );
    assert_explored(&run);
}
