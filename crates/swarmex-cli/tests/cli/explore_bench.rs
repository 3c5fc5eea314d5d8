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
    assert_eq!(rows.len(), 6);
    for row in &rows {
        let (strategy, complete, steps) = (row[1], row[6], row[8].parse::<u64>().unwrap());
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
