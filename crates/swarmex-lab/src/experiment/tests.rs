//! The experiment file's rules: the run set, seeds, sweeps, families of maps and every refusal.

use super::*;

const PAPER: &str = include_str!("../../../../experiments/paper.toml");

#[test]
fn the_paper_study_has_8000_runs() {
    let e = Experiment::from_toml(PAPER).unwrap();
    assert_eq!(e.run_count(), 8000);
    let runs = e.runs();
    assert_eq!(runs.len(), 8000);
    // Common random numbers: one start seed per (map, trial), whatever the team size.
    let a = &runs[0];
    let b = runs
        .iter()
        .find(|r| r.map == 0 && r.trial == 0 && r.robots == 7)
        .unwrap();
    assert_eq!(a.config.start_seed, b.config.start_seed);
    assert_ne!(a.config.seed, b.config.seed);
    assert_eq!(b.config.robots, 7);
    assert_eq!(b.config.map, "maze");
}

#[test]
fn the_comparison_runs_every_strategy_of_the_papers_model() {
    // Explore-Bench's planners have their own experiment, on its maps and settings.
    let e = Experiment::from_toml(crate::COMPARE_EXPERIMENT).unwrap();
    let papers: Vec<StrategyKind> = StrategyKind::all()
        .filter(|s| !s.info().explore_bench)
        .collect();
    assert_eq!(e.strategies, papers);
    assert_eq!(e.run_count(), 4 * 8 * 10 * 50);
}

#[test]
fn lists_in_config_are_swept() {
    let e = Experiment::from_toml(
        "maps = ['empty']\nrobots = 2\ntrials = 3\n[config]\nsensor_range = [3, 5]\nstarts = [[1, 1], [2, 2]]\nstart = 'fixed'\nselection = ['max-gap', 'nearest-own']\n",
    )
    .unwrap();
    assert_eq!(e.swept.len(), 2, "starts is one value, not a sweep");
    assert_eq!(e.base.start.starts, vec![[1, 1], [2, 2]]);
    assert_eq!(e.run_count(), 2 * 2 * 3);
    // Sweeps go in key order (selection, sensor_range), the last fastest, then robots, then trials.
    let runs = e.runs();
    assert_eq!(e.swept[0].key, "selection");
    let at = |i: usize| {
        (
            runs[i].config.tang_jarvis.selection,
            runs[i].config.sensor.range.cells().unwrap(),
            runs[i].trial,
        )
    };
    use swarmex_sim::Selection::{MaxGap, NearestOwn};
    assert_eq!(at(0), (MaxGap, 3.0, 0));
    assert_eq!(at(2), (MaxGap, 3.0, 2));
    assert_eq!(at(3), (MaxGap, 5.0, 0));
    assert_eq!(at(6), (NearestOwn, 3.0, 0));
    assert_eq!(e.value_text(0, 1), "nearest-own");
    assert_eq!(e.value_text(1, 1), "5");
    // The identity reads back as the same experiment.
    assert_eq!(
        Experiment::from_toml(&e.identity()).unwrap().identity(),
        e.identity()
    );
}

#[test]
fn tables_of_generated_maps_expand_into_recipes() {
    let e = Experiment::from_toml(
        "maps = ['maze?corridor=3&seed=2', { env = 'chamber', doorway = [2, 3], instances = 2 }, 'maze-loops', 'maps/x.txt']",
    )
    .unwrap();
    assert_eq!(
        e.maps,
        [
            "maze?seed=2&corridor=3",
            "chamber?seed=1&doorway=2",
            "chamber?seed=2&doorway=2",
            "chamber?seed=1&doorway=3",
            "chamber?seed=2&doorway=3",
            "maze-loops",
            "maps/x.txt"
        ]
    );
    let tables = Experiment::from_toml(
        "[[maps]]\nenv = 'random'\ndensity = ['10%', 0.2]\nseed = [7]\n[[maps]]\nenv = 'empty'\n",
    )
    .unwrap();
    assert_eq!(
        tables.maps,
        [
            "random?seed=7&density=0.1",
            "random?seed=7&density=0.2",
            "empty?seed=2003"
        ]
    );
    let err = |t: &str| Experiment::from_toml(t).unwrap_err().to_string();
    assert!(err("maps = [{ env = 'maze', corridor = 0 }]")
        .starts_with("maps, entry 1: corridor = \"0\": expected a width"));
    assert!(err("maps = ['empty', { corridor = 2 }]")
        .contains("entry 2: a table of generated maps needs env"));
    assert!(err("maps = [{ env = 'maze', doorway = 2 }]").contains("maze has no key \"doorway\""));
    assert!(err("maps = [{ env = 'maze', instances = 2, seed = [1] }]")
        .contains("either instances or seed"));
    assert!(err("maps = [{ env = 'maze', instances = 0 }]").contains("instances = 0"));
    // Found by the fuzzer: a family of 222 million maps was made whole before anything refused it.
    assert!(err("maps = [{ env = 'chamber', instances = 222222270 }]")
        .contains("instances = 222222270: expected a whole number from 1 to 1000000"));
    assert!(
        err("maps = [{ env = 'maze', corridor = [2, 3], instances = 999999 }]")
            .contains("the table makes 1999998 maps, more than the 1000000 runs")
    );
    assert!(
        err("maps = ['maze']\nrobots = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\ntrials = 100001")
            .contains("the run set has 1000010 runs, more than the 1000000")
    );
    assert!(err("maps = ['maze']\ntrials = 9223372036854775807\nrobots = [1, 2]\n[config]\nsensor_range = [1, 2, 3]")
        .contains("the run set has more than 2^64 runs"));
    assert!(err("maps = [{ env = 'maze', corridor = [] }]").contains("corridor has no values"));
    assert!(err("maps = [{ env = 'office' }]").contains("unknown environment \"office\""));
    assert!(err("maps = ['maze?seed=1', { env = 'maze', seed = 1 }]")
        .contains("maps: maze?seed=1 is listed twice"));
    assert!(
        err("maps = ['maze?corridor=0']").contains("maps, entry 1: \"maze?corridor=0\": corridor")
    );
    assert!(err("maps = [{ env = 'maze', corridor = 40 }]").contains("at most 23 wide"));
}

#[test]
fn strategy_is_a_sweepable_key() {
    let a = Experiment::from_toml("[config]\nstrategy = ['minpos', 'burgard']\n").unwrap();
    let b = Experiment::from_toml("strategies = ['minpos', 'burgard']\n").unwrap();
    assert_eq!(a, b);
    assert_eq!(
        a.strategies,
        [
            StrategyKind::named("minpos").unwrap(),
            StrategyKind::named("burgard").unwrap()
        ]
    );
    let one = Experiment::from_toml("[config]\nstrategy = 'potential-field'\n").unwrap();
    assert_eq!(
        one.strategies,
        [StrategyKind::named("potential-field").unwrap()]
    );
    let err = |t: &str| Experiment::from_toml(t).unwrap_err().to_string();
    assert!(err("strategies = ['minpos']\n[config]\nstrategy = 'burgard'\n").contains("twice"));
    assert!(err("[config]\nstrategy = ['minpos', 'x']\n")
        .contains("[config] strategy: unknown strategy \"x\""));
    assert!(err("[config]\nstrategy = 3\n").contains("expected a strategy name"));
    assert!(err("[config]\nstrategy = []\n").contains("`strategies` has no values"));
    let mut e = a.clone();
    assert!(matches!(
        e.set("strategy", "minpos"),
        Err(ExperimentError::RunSetKey { .. })
    ));
}

#[test]
fn overrides_change_the_identity_and_refuse_swept_keys() {
    let mut e = Experiment::from_toml("[config]\nsensor_range = [3, 5]\n").unwrap();
    let before = e.identity();
    e.set("stay_cost", "0.5").unwrap();
    assert_eq!(e.base.motion.stay_cost, 0.5);
    assert_ne!(e.identity(), before);
    assert!(matches!(
        e.set("sensor_range", "4"),
        Err(ExperimentError::Swept(_))
    ));
    assert!(matches!(
        e.set("robots", "4"),
        Err(ExperimentError::RunSetKey { .. })
    ));
    assert!(matches!(
        e.set("stay_cost", "-1"),
        Err(ExperimentError::Config(_))
    ));
}

#[test]
fn the_identity_file_keeps_the_name_and_matches_by_identity() {
    let a =
        Experiment::from_toml("name = 'a \"quoted\"'\ndescription = 'x'\ntrials = 3\n").unwrap();
    let file = a.identity_file();
    let back = Experiment::from_toml(&file).unwrap();
    assert_eq!(
        (back.name.as_str(), back.description.as_str()),
        ("a \"quoted\"", "x")
    );
    assert_eq!(back.identity(), a.identity());
    let b = Experiment::from_toml("name = 'b'\ntrials = 9\n").unwrap();
    assert!(
        b.same_as(&file) && a.same_as(&a.identity()),
        "names and trials do not count"
    );
    let c = Experiment::from_toml("[config]\nsensor_range = 4\n").unwrap();
    assert!(!c.same_as(&file));
    assert!(!a.same_as("not toml ["));
}

#[test]
fn identity_ignores_trials_and_name_only() {
    let a = Experiment::from_toml("name = 'a'\ntrials = 3\n").unwrap();
    let b = Experiment::from_toml("name = 'b'\ntrials = 9\n").unwrap();
    let c = Experiment::from_toml("trials = 3\n[config]\nsensor_range = 4\n").unwrap();
    assert_eq!(a.identity(), b.identity());
    assert_ne!(a.identity(), c.identity());
}

#[test]
fn bad_experiments_are_rejected() {
    let err = |t: &str| Experiment::from_toml(t).unwrap_err().to_string();
    assert!(err("maps = []").contains("`maps` has no values"));
    assert!(err("robots = []").contains("`robots` has no values"));
    assert!(err("trials = 0").contains("`trials` has no values"));
    assert!(
        err("strategies = ['frontier-magic']")
            .contains("strategies: unknown strategy \"frontier-magic\"; the strategies are: tang-jarvis, nearest-frontier")
    );
    assert!(err("[config]\nrobots = 3").contains("set `robots` at the top level"));
    assert!(err("[config]\nsensor_rang = 3").contains("unknown key \"sensor_rang\""));
    assert!(err("[config]\nsensor_range = 'far'").contains("sensor_range"));
    assert!(err("[config]\nsensor_range = [3, 'far']").contains("value 1 of the list"));
    assert!(err("[config]\nsensor_range = []").contains("no values"));
    assert!(err("mapz = ['x']").contains("unknown field `mapz`"));
    assert!(err("mapz = ['x']").contains("(did you mean \"maps\"?)"));
    assert!(err("robots = [0]").contains("robots"));
    assert!(err("trials = 'many'").contains("line 1"));
    assert!(err("maps = ['maze', 'empty', 'maze']").contains("maps: maze is listed twice"));
    assert!(err("robots = [1, 2, 1]").contains("robots: 1 is listed twice"));
    assert!(err("strategies = ['minpos', 'minpos']").contains("minpos is listed twice"));
}

#[test]
fn seeds_are_stable() {
    // These values are part of the results' identity: changing them changes every published run.
    assert_eq!(run_seed(0, "random", 4, 0), run_seed(0, "random", 4, 0));
    assert_ne!(run_seed(0, "random", 4, 0), run_seed(0, "random", 4, 1));
    assert_ne!(run_seed(0, "random", 4, 0), run_seed(0, "maze", 4, 0));
    assert_ne!(start_seed(0, "random", 0), start_seed(1, "random", 0));
    assert_eq!(name_hash(""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(name_hash("a"), 0xaf63_dc4c_8601_ec8c);
}

#[test]
fn a_name_is_one_folder_name() {
    let named = |name: &str| Experiment::from_toml(&format!("name = {name:?}\nmaps = ['empty']"));
    for bad in [
        "../../escape",
        "/tmp/x",
        "..",
        ".",
        "a/b",
        "a\\b",
        "",
        "tab\there",
        "nl\n",
    ] {
        let e = named(bad).map(|_| ()).unwrap_err().to_string();
        assert!(e.contains("one folder name"), "{bad:?}: {e}");
    }
    for good in ["paper", "sensor-range v2", "ünïcode", "a.b"] {
        assert_eq!(named(good).unwrap().name, good);
    }
}

#[test]
fn teams_are_swept_by_their_kinds_and_named_by_them() {
    let e = Experiment::from_toml(
        "maps = ['empty']\nrobots = [2, 4]\ntrials = 1\n[config]\nteam = [[{ name = 'scout', count = 1, speed = 2 }, { name = 'carrier' }], [{ name = 'uniform' }]]\n",
    )
    .unwrap();
    assert_eq!(e.run_count(), 4);
    assert_eq!(e.value_text(0, 0), "scout 1 + carrier");
    assert_eq!(e.value_text(0, 1), "uniform");
    let runs = e.runs();
    let mixed = runs
        .iter()
        .find(|r| r.values == [0] && r.robots == 4)
        .unwrap();
    let kinds = mixed.config.resolve(100, None).unwrap().kinds();
    assert_eq!((kinds[0].count, kinds[1].count), (1, 3));
    // One team for every run is a sweep of one value, so that runs.csv names it; its identity reads
    // back as the same experiment.
    let one = Experiment::from_toml(
        "maps = ['empty']\nrobots = 4\n[config]\nteam = [{ count = 1, speed = 2 }, { count = 3 }]\n",
    )
    .unwrap();
    assert!(one.base.team.is_uniform() && one.swept.len() == 1 && one.swept[0].values.len() == 1);
    assert_eq!(one.value_text(0, 0), "kind 1 1 + kind 2 3");
    assert_eq!(one.runs()[0].config.team.0.len(), 2);
    assert!(one.same_as(&one.identity_file()));
    // A team that does not add up to a team size is refused before any run.
    let e = Experiment::from_toml(
        "maps = ['empty']\nrobots = [2, 4]\n[config]\nteam = [{ count = 1, speed = 2 }, { count = 3 }]\n",
    )
    .map(|_| ())
    .unwrap_err()
    .to_string();
    assert!(e.contains("add up to 4, but robots = 2"), "{e}");
}

#[test]
fn every_shipped_experiment_reads() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments");
    let mut read = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let text = std::fs::read_to_string(&path).unwrap();
            let e = Experiment::from_toml(&text).unwrap_or_else(|e| panic!("{path:?}: {e}"));
            assert!(e.run_count() > 0, "{path:?}");
            read += 1;
        }
    }
    assert!(read >= 13, "{read}");
}
