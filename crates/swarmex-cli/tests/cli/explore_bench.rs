//! Explore-Bench's experiment on its own maps, which swarmex does not ship: read from the folder
//! `SWARMEX_EXPLORE_BENCH_MAPS` names, else from the developers' shared folder beside the checkout.

use crate::common::{ok, read, rejects, write};
use std::path::PathBuf;

/// The folder of Explore-Bench's 12 grid maps (see `experiments/explore-bench.toml` for where to get
/// them).
fn maps() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let candidates = [
        std::env::var_os("SWARMEX_EXPLORE_BENCH_MAPS").map(PathBuf::from),
        Some(manifest.join("../../../shared/maps/explore-bench")),
        Some(PathBuf::from("/work/shared/maps/explore-bench")),
    ];
    candidates
        .into_iter()
        .flatten()
        .find(|d| d.join("room_1.pgm").is_file())
        .expect(
            "Explore-Bench's maps: set SWARMEX_EXPLORE_BENCH_MAPS to the folder holding room_1.pgm and the \
             others (onpolicy/onpolicy/envs/GridEnv/datasets of efc-robot/Explore-Bench)",
        )
}

fn shipped() -> String {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    read(&manifest.join("../../experiments/explore-bench.toml"))
}

#[test]
fn the_shipped_experiment_names_the_twelve_maps() {
    let text = shipped();
    let table: toml::Table = toml::from_str(&text).unwrap();
    let names = table["maps"].as_array().unwrap();
    assert_eq!(names.len(), 12);
    for name in names {
        let file = maps().join(name.as_str().unwrap());
        assert!(file.is_file(), "{}", file.display());
    }
}

#[test]
fn a_sweep_of_its_settings_reads_maps_from_the_folder_given_and_writes_its_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let text = shipped();
    let settings = &text[text.find("[config]").unwrap()..];
    let file = write(
        dir.path(),
        "eb.toml",
        &format!(
            "name = \"eb\"\nmaps = [\"corridor.pgm\", \"room_2.pgm\"]\nrobots = [2]\ntrials = 1\n\
             strategies = [\"tang-jarvis\", \"mmpf\", \"ebench-cost\"]\n{settings}"
        ),
    );
    let out = dir.path().join("out");
    let folder = maps();
    ok(&[
        "sweep",
        &file,
        "--maps-from",
        folder.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let runs = read(&out.join("runs.csv"));
    let mut lines = runs.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header[header.len() - 2..],
        ["explored_mean", "explored_std"]
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // Two maps, three strategies, two sensors (Explore-Bench's scan and swarmex's square).
    assert_eq!(rows.len(), 12);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let sensors: std::collections::BTreeSet<&str> =
        rows.iter().map(|r| r[col("sensor_shape")]).collect();
    assert_eq!(
        sensors.into_iter().collect::<Vec<_>>(),
        ["explore-bench", "square"]
    );
    for row in &rows {
        let (strategy, complete, steps) = (
            row[col("strategy")],
            row[col("complete")],
            row[col("steps")].parse::<u64>().unwrap(),
        );
        let mean: f64 = row[header.len() - 2].parse().unwrap();
        assert!(mean > 0.0 && mean <= 1.0, "{row:?}");
        assert!(steps <= 3000, "{row:?}");
        if strategy == "tang-jarvis" {
            assert_eq!(complete, "true", "{row:?}");
        }
    }
    let summary = read(&out.join("summary.csv"));
    assert!(summary
        .lines()
        .next()
        .unwrap()
        .ends_with("explored_std,explored_std_ci95"));
    // Without the folder the maps are looked for beside the experiment file, and named when missing.
    rejects(
        &["sweep", &file, "--out", out.to_str().unwrap()],
        "corridor.pgm",
    );
    rejects(
        &["sweep", &file, "--maps-from", "/no/such/folder"],
        "--maps-from /no/such/folder: not a folder",
    );
}

#[test]
fn a_run_reports_the_coverage_stop_and_the_balance() {
    let map = maps().join("corridor.pgm");
    let json = ok(&[
        "run",
        "--map",
        map.to_str().unwrap(),
        "--strategy",
        "ebench-cost",
        "--robots",
        "2",
        "--set",
        "sensor_range=35",
        "--set",
        "sensor_shape=square",
        "--set",
        "stop_coverage=0.98",
        "--json",
    ]);
    let report: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(report["complete"], true);
    assert_eq!(report["stop"], "coverage");
    let known =
        1.0 - report["goal_unknown"].as_f64().unwrap() / report["goal_cells"].as_f64().unwrap();
    assert!(known >= 0.98, "{known}");
    let shares: Vec<f64> = report["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["explored"].as_f64().unwrap())
        .collect();
    let mean = shares.iter().sum::<f64>() / 2.0;
    let std = (shares.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    assert!((report["balance"].as_f64().unwrap() - std).abs() < 1e-12);
}

/// One of Explore-Bench's own recorded runs: its `mmpf` runs in the developers' shared folder (whose
/// README says how they were made), and swarmex's recordings of its `ebench-cost`
/// (`docs/results/explore-bench/traces`, by the `record.py` there).
struct RecordedRun {
    name: String,
    strategy: &'static str,
    /// The map's name, from the file's (`[upstream_]MAP_nN_sS`).
    map: String,
    /// Line 1: the starts, the cells known after the first scan.
    header: serde_json::Value,
    /// One line a step: `goal`, `pos`, `known`.
    steps: Vec<serde_json::Value>,
}

fn recorded_runs(dir: &std::path::Path, strategy: &'static str) -> Vec<RecordedRun> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".jsonl"))
        .collect();
    names.sort();
    names
        .into_iter()
        .map(|file| {
            let text = read(&dir.join(&file));
            let mut lines = text.lines().map(|l| serde_json::from_str(l).unwrap());
            let name = file.trim_end_matches(".jsonl").to_string();
            let map = name.trim_start_matches("upstream_");
            let map = map[..map.rfind("_n").unwrap()].to_string();
            RecordedRun {
                name: format!("{strategy} {name}"),
                strategy,
                map,
                header: lines.next().unwrap(),
                steps: lines.collect(),
            }
        })
        .collect()
}

/// Explore-Bench's `[row, col]` as swarmex's `[x, y]`.
fn xy(cell: &serde_json::Value) -> serde_json::Value {
    serde_json::json!([cell[1], cell[0]])
}

/// Runs the recorded run's strategy with the shipped experiment's settings from its starts, and returns
/// the first step (from 1) where swarmex's trace parts from it, with what each said; `None` when every
/// step and the run's length agree.
fn first_parting(run: &RecordedRun, dir: &std::path::Path) -> Option<String> {
    let text = shipped();
    let settings = &text[text.find("[config]").unwrap() + "[config]".len()..];
    let starts = run.header["starts"].as_array().unwrap();
    let starts: Vec<String> = starts.iter().map(|s| xy(s).to_string()).collect();
    let map = maps().join(format!("{}.pgm", run.map));
    let file = run.name.replace(' ', "_");
    let config = write(
        dir,
        &format!("{file}.toml"),
        &format!(
            "map = {:?}\nrobots = {}\nstrategy = \"{}\"\nstarts = [{}]\n{}",
            map.to_str().unwrap(),
            starts.len(),
            run.strategy,
            starts.join(", "),
            settings
                .replace("start = \"uniform\"", "start = \"fixed\"")
                .replace(
                    "sensor_shape = [\"explore-bench\", \"square\"]",
                    "sensor_shape = \"explore-bench\""
                ),
        ),
    );
    let trace = dir.join(format!("{file}.jsonl"));
    ok(&[
        "run",
        "--config",
        &config,
        "--trace",
        trace.to_str().unwrap(),
        "--allow-stall",
    ]);
    let text = read(&trace);
    let mine: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    if mine[0]["known"] != run.header["known0"] {
        return Some(format!(
            "the first scan: {} known, Explore-Bench {}",
            mine[0]["known"], run.header["known0"]
        ));
    }
    for (k, (ours, theirs)) in mine[1..].iter().zip(&run.steps).enumerate() {
        let pos: Vec<_> = theirs["pos"].as_array().unwrap().iter().map(xy).collect();
        let goal: Vec<_> = theirs["goal"].as_array().unwrap().iter().map(xy).collect();
        let ours_goal: Vec<_> = ours["targets"].as_array().unwrap().to_vec();
        if ours["positions"].as_array().unwrap() != &pos
            || ours_goal != goal
            || ours["known"] != theirs["known"]
        {
            return Some(format!(
                "step {}: positions {} targets {:?} known {}; Explore-Bench {:?} {:?} {}",
                k + 1,
                ours["positions"],
                ours_goal,
                ours["known"],
                pos,
                goal,
                theirs["known"]
            ));
        }
    }
    // A recording that stops short of 98% known is the start of a run: only its steps are compared.
    let finished = run
        .steps
        .last()
        .is_some_and(|s| s["cov"].as_f64().unwrap() > 0.98);
    let ran = mine.len() - 1;
    let wrong = match finished {
        true => ran != run.steps.len(),
        false => ran < run.steps.len(),
    };
    wrong.then(|| {
        format!(
            "the run's length: {} steps, Explore-Bench {}",
            mine.len() - 1,
            run.steps.len()
        )
    })
}

/// With Explore-Bench's scan, A* moves and coverage, swarmex's `mmpf` and `ebench-cost` run as
/// Explore-Bench's own simulator did: the same goals, cells and known counts at every step of every
/// recorded run, to the same end.
#[test]
fn its_planners_with_its_scan_and_moves_repeat_every_recorded_run_step_for_step() {
    let manifest = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let ours = manifest.join("../../docs/results/explore-bench/traces");
    let mut runs = recorded_runs(&maps().join("traces"), "mmpf");
    assert!(runs.len() >= 41, "{} recorded mmpf runs", runs.len());
    let cost = recorded_runs(&ours.join("ebench-cost"), "ebench-cost");
    assert!(cost.len() >= 2, "{} recorded ebench-cost runs", cost.len());
    runs.extend(cost);
    // The start of a run in which Explore-Bench's own mmpf stalls (from swarmex's starts).
    runs.extend(recorded_runs(&ours.join("mmpf"), "mmpf"));
    let dir = tempfile::tempdir().unwrap();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let partings = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(run) = runs.get(k) else { break };
                if let Some(why) = first_parting(run, dir.path()) {
                    partings
                        .lock()
                        .unwrap()
                        .push(format!("{}: {why}", run.name));
                }
            });
        }
    });
    let partings = partings.into_inner().unwrap();
    assert!(partings.is_empty(), "{}", partings.join("\n"));
}
