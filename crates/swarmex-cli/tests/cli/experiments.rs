//! `swarmex sweep`, `reproduce` and `merge` end to end: outputs, determinism across thread counts,
//! resuming, crash repair, shards, and bad input.

use crate::common::{ok, read, rejects, swarmex, write};
use std::path::Path;

const SMALL: &str =
    "name = 'small'\nmaps = ['empty', 'random']\nrobots = [1, 3]\ntrials = 3\nseed = 5\n\
                     [config]\nsensor_range = [4, 6]\n";

fn experiment(dir: &Path, text: &str) -> String {
    crate::common::write(dir, "exp.toml", text)
}

#[test]
fn sweep_writes_every_output_and_ignores_the_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = experiment(tmp.path(), SMALL);
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let table = ok(&[
        "sweep",
        &exp,
        "--out",
        a.to_str().unwrap(),
        "--threads",
        "1",
    ]);
    ok(&[
        "sweep",
        &exp,
        "--out",
        b.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    assert_eq!(
        read(&a.join("runs.csv")),
        read(&b.join("runs.csv")),
        "byte-identical runs.csv"
    );
    let runs = read(&a.join("runs.csv"));
    assert_eq!(
        runs.lines().count(),
        1 + 2 * 2 * 2 * 3,
        "header + maps x values x robots x trials"
    );
    assert!(runs
        .lines()
        .next()
        .unwrap()
        .ends_with(",explored_cells,sensor_range"));
    for f in [
        "summary.csv",
        "summary.md",
        "efficiency-empty.svg",
        "efficiency-empty.png",
        "efficiency.svg",
        "efficiency.png",
        "experiment.toml",
    ] {
        assert!(a.join(f).exists(), "{f}");
    }
    assert!(
        table.contains("### random · tang-jarvis · sensor_range = 6"),
        "{table}"
    );
    let summary = read(&a.join("summary.csv"));
    assert_eq!(summary.lines().count(), 1 + 2 * 2 * 2);
    // The 1-robot rows are the reference: efficiency exactly 1.
    let one = summary
        .lines()
        .find(|l| l.starts_with("empty,tang-jarvis,4,1,"))
        .unwrap();
    assert!(one.contains(",1.0000,"), "{one}");
    let png = image::open(a.join("efficiency-random.png")).unwrap();
    assert_eq!((png.width(), png.height()), (720, 480));
    // Coverage: a row per run, in the order of runs.csv, each as long as the percent reached allows,
    // complete runs to 100%, agreeing with t50 and t90.
    let coverage = read(&a.join("coverage.csv"));
    assert_eq!(
        coverage.lines().next().unwrap(),
        "environment,strategy,robots,trial,sensor_range,percent_steps"
    );
    for (run, cov) in runs.lines().skip(1).zip(coverage.lines().skip(1)) {
        let r: Vec<&str> = run.split(',').collect();
        let c: Vec<&str> = cov.split(',').collect();
        assert_eq!((r[0], r[1], r[2], r[3]), (c[0], c[1], c[2], c[3]));
        let steps: Vec<u64> = c[5].split(' ').map(|t| t.parse().unwrap()).collect();
        if r[6] == "true" {
            assert_eq!(steps.len(), 101);
            assert_eq!(steps[100].to_string(), r[8], "100% at the last step");
        }
        assert_eq!(steps[50].to_string(), r[12], "t50");
        assert_eq!(steps[90].to_string(), r[13], "t90");
    }
    assert_eq!(coverage.lines().count(), runs.lines().count());
    let png = image::open(a.join("coverage-random.png")).unwrap();
    assert_eq!((png.width(), png.height()), (720, 480));
}

#[test]
fn rerunning_resumes_and_repairs_a_cut_row() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = experiment(tmp.path(), SMALL);
    let (fresh, resumed) = (tmp.path().join("fresh"), tmp.path().join("resumed"));
    let (fresh_s, resumed_s) = (fresh.to_str().unwrap(), resumed.to_str().unwrap());
    ok(&["sweep", &exp, "--out", fresh_s]);
    // Two trials first, then all three: the second run only adds what is missing.
    ok(&["sweep", &exp, "--out", resumed_s, "--trials", "2"]);
    let partial = read(&resumed.join("runs.csv"));
    assert_eq!(partial.lines().count(), 1 + 16);
    // A crash in the middle of writing a row leaves it without its newline.
    let mut cut = partial.clone();
    cut.push_str("empty,tang-jarvis,3,2,123");
    std::fs::write(resumed.join("runs.csv"), cut).unwrap();
    // Coverage is written first: a whole row of a run that never reached runs.csv, then a cut one.
    let mut coverage = read(&resumed.join("coverage.csv"));
    coverage.push_str("empty,tang-jarvis,3,2,4,0 1 2\nempty,tang-jarvis,3,2,6,0 1");
    std::fs::write(resumed.join("coverage.csv"), coverage).unwrap();
    let out = swarmex(&["sweep", &exp, "--out", resumed_s]);
    assert!(out.status.success());
    let note = String::from_utf8_lossy(&out.stderr);
    assert!(note.contains("16 already in"), "{note}");
    assert_eq!(
        read(&resumed.join("runs.csv")),
        read(&fresh.join("runs.csv"))
    );
    assert_eq!(
        read(&resumed.join("coverage.csv")),
        read(&fresh.join("coverage.csv"))
    );
    // Nothing left to do.
    let out = swarmex(&["sweep", &exp, "--out", resumed_s]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("0 to go"));
    assert_eq!(
        read(&resumed.join("runs.csv")),
        read(&fresh.join("runs.csv"))
    );
}

#[test]
fn set_overrides_every_run_and_is_part_of_the_identity() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = experiment(
        tmp.path(),
        "maps = ['empty']\nrobots = [1, 2]\ntrials = 2\n",
    );
    let out = tmp.path().join("o");
    let o = out.to_str().unwrap();
    ok(&["sweep", &exp, "--out", o, "--set", "sensor_range=2"]);
    assert!(read(&out.join("experiment.toml")).contains("sensor_range = 2"));
    rejects(&["sweep", &exp, "--out", o], "different experiment");
    ok(&["sweep", &exp, "--out", o, "--set", "sensor_range=2"]);
}

#[test]
fn shards_merge_into_the_whole() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = experiment(tmp.path(), SMALL);
    let dir = |n: &str| tmp.path().join(n).to_string_lossy().into_owned();
    ok(&["sweep", &exp, "--out", &dir("whole")]);
    ok(&["sweep", &exp, "--out", &dir("s1"), "--shard", "1/3"]);
    ok(&["sweep", &exp, "--out", &dir("s2"), "--shard", "2/3"]);
    ok(&["sweep", &exp, "--out", &dir("s3"), "--shard", "3/3"]);
    let counts: usize = ["s1", "s2", "s3"]
        .iter()
        .map(|s| read(&tmp.path().join(s).join("runs.csv")).lines().count() - 1)
        .sum();
    assert_eq!(counts, 24, "disjoint shards covering the run set");
    let text = ok(&[
        "merge",
        &dir("s1"),
        &dir("s2"),
        &dir("s3"),
        "--out",
        &dir("merged"),
    ]);
    assert!(text.contains("merged 24 runs from 3 folders"));
    let whole = tmp.path().join("whole");
    let merged = tmp.path().join("merged");
    assert_eq!(
        read(&merged.join("runs.csv")),
        read(&whole.join("runs.csv"))
    );
    assert_eq!(
        read(&merged.join("summary.csv")),
        read(&whole.join("summary.csv"))
    );
    assert_eq!(
        read(&merged.join("coverage.csv")),
        read(&whole.join("coverage.csv"))
    );
    // The merged summary keeps the experiment's name.
    assert!(read(&merged.join("summary.md")).starts_with("# small\n"));
    assert_eq!(
        read(&merged.join("summary.md")),
        read(&whole.join("summary.md"))
    );
    assert_eq!(
        read(&merged.join("coverage-random.svg")),
        read(&whole.join("coverage-random.svg"))
    );
}

#[test]
fn reproduce_judges_the_papers_statements_and_the_spread_over_instances() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    let o = out.to_str().unwrap();
    let text = ok(&["reproduce", "--trials", "2", "--out", o]);
    assert!(
        text.contains("| statement | paper | swarmex | holds |"),
        "{text}"
    );
    assert!(
        text.contains("| Random, 4 robots, time efficiency | 95% (within 3 points) | "),
        "{text}"
    );
    // Every statement of SPEC 10 is judged: a verdict in its last column.
    let judged = text
        .lines()
        .filter(|l| l.ends_with("| yes |") || l.ends_with("| **no** |") || l.ends_with("| n/a |"))
        .count();
    assert_eq!(judged, 8, "{text}");
    assert_eq!(read(&out.join("runs.csv")).lines().count(), 1 + 80);
    assert!(read(&out.join("reference.md")).contains("Maze, 5-10 robots, energy efficiency"));
    for env in ["maze", "random", "empty", "chamber"] {
        assert!(out.join(format!("efficiency-{env}.svg")).exists());
    }
    assert!(!read(&out.join("efficiency-maze.svg")).contains("5th-95th"));
    // With instances: the instance study beside it, a count per statement, bands on the shipped charts.
    let text = ok(&[
        "reproduce",
        "--trials",
        "2",
        "--instances",
        "2",
        "--instance-trials",
        "2",
        "--out",
        o,
    ]);
    assert!(
        text.contains("| holds | holds in instances (of 2) |"),
        "{text}"
    );
    assert!(
        text.contains("| robots | maze shipped | maze family | random shipped |"),
        "{text}"
    );
    assert!(read(&out.join("efficiency.md")).starts_with("| robots | maze time |"));
    let runs = read(&out.join("instances").join("runs.csv"));
    assert_eq!(runs.lines().count(), 1 + 4 * 2 * 10 * 2);
    assert!(runs.contains("\nmaze?seed=2,tang-jarvis,"), "{runs}");
    assert!(read(&out.join("instances").join("instances.md")).contains("### chamber · tang-jarvis"));
    assert!(read(&out.join("instances.md")).contains("#### Energy efficiency"));
    assert!(read(&out.join("efficiency-maze.svg")).contains("5th-95th"));
    assert!(out.join("instances").join("efficiency-maze.svg").exists());
    assert!(!out
        .join("instances")
        .join("efficiency-maze_seed_1.svg")
        .exists());
}

#[test]
fn sweeps_take_tables_of_generated_maps_and_chart_their_parameters() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = experiment(
        tmp.path(),
        "name = 'shape'\nrobots = [1, 2]\ntrials = 2\n\
         maps = [{ env = 'chamber', doorway = [2, 3], instances = 2 }, 'maze?corridor=3&seed=4']\n",
    );
    let out = tmp.path().join("out");
    let text = ok(&["sweep", &exp, "--out", out.to_str().unwrap()]);
    assert!(
        text.contains("### chamber?doorway=2 · tang-jarvis"),
        "{text}"
    );
    assert!(
        text.contains("### maze?seed=4&corridor=3 · tang-jarvis"),
        "{text}"
    );
    let runs = read(&out.join("runs.csv"));
    for map in [
        "chamber?seed=1&doorway=2",
        "chamber?seed=2&doorway=3",
        "maze?seed=4&corridor=3",
    ] {
        assert!(runs.contains(&format!("\n{map},")), "{map}");
    }
    assert!(
        read(&out.join("instances.csv")).contains("\"chamber?doorway=3\",tang-jarvis,\"\",2,2,")
    );
    let shape = read(&out.join("shape-chamber-doorway.svg"));
    assert!(shape.contains("chamber energy efficiency") && shape.contains("2 robots"));
    assert!(out.join("efficiency-chamber_doorway_2.png").exists());
    assert!(out.join("efficiency-maze_seed_4_corridor_3.png").exists());
    rejects(
        &[
            "sweep",
            &experiment(tmp.path(), "maps = [{ env = 'maze', corridor = [2, 0] }]\n"),
        ],
        "maps, entry 1: corridor = \"0\": expected a width from 1",
    );
}

#[test]
fn bad_experiments_are_rejected_and_nothing_is_overwritten() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let write = |name: &str, text: &str| crate::common::write(d, name, text);
    rejects(&["sweep", &write("a.toml", "maps = ['empty'\n")], "a.toml");
    rejects(
        &["sweep", &write("b.toml", "mapz = ['empty']\n")],
        "unknown field `mapz`",
    );
    rejects(
        &["sweep", &write("c.toml", "strategies = ['greedy']\n")],
        "unknown strategy \"greedy\"",
    );
    rejects(&["sweep", &write("e.toml", "robots = []\n")], "empty sweep");
    rejects(
        &["sweep", &write("f.toml", "[config]\nsensor_rnage = 3\n")],
        "unknown key \"sensor_rnage\"",
    );
    rejects(
        &["sweep", &write("g.toml", "maps = ['nowhere.txt']\n")],
        "cannot read map file",
    );
    rejects(
        &["sweep", "/nonexistent/x.toml"],
        "cannot read experiment file",
    );
    let h = d.join("h");
    rejects(
        &[
            "sweep",
            &write("h.toml", "robots = 40\nmaps = ['empty']\n"),
            "--out",
            h.to_str().unwrap(),
        ],
        "do not fit the start cluster",
    );
    let exp = write("ok.toml", "maps = ['empty']\nrobots = [1, 2]\ntrials = 2\n");
    rejects(&["sweep", &exp, "--shard", "3/2"], "expected K/N");
    rejects(
        &["sweep", &exp, "--set", "criterion=fast"],
        "--set criterion=fast",
    );
    let swept = write(
        "swept.toml",
        "maps = ['empty']\n[config]\nsensor_range = [3, 4]\n",
    );
    rejects(
        &["sweep", &swept, "--set", "sensor_range=5"],
        "is swept over",
    );
    // A folder of another experiment is refused and left as it was.
    let out = d.join("out");
    ok(&["sweep", &exp, "--out", out.to_str().unwrap()]);
    let before = read(&out.join("runs.csv"));
    let other = write(
        "other.toml",
        "maps = ['empty']\nrobots = [1, 2]\ntrials = 2\n[config]\nsensor_range = 3\n",
    );
    rejects(
        &["sweep", &other, "--out", out.to_str().unwrap()],
        "holds results of a different experiment",
    );
    assert_eq!(read(&out.join("runs.csv")), before);
    let elsewhere = d.join("elsewhere");
    ok(&["sweep", &other, "--out", elsewhere.to_str().unwrap()]);
    rejects(
        &["merge", out.to_str().unwrap(), elsewhere.to_str().unwrap()],
        "merge takes the folders of one experiment",
    );
    rejects(
        &["merge", d.to_str().unwrap()],
        "cannot read results identity",
    );
}

#[test]
fn compare_tabulates_strategies_against_team_sizes_and_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cmp");
    let args = [
        "compare",
        "--maps",
        "empty,random",
        "--strategies",
        "tang-jarvis,minpos,potential-field",
        "--robots",
        "1-2,4",
        "--trials",
        "2",
        "--out",
        out.to_str().unwrap(),
    ];
    let printed = ok(&args);
    let runs = read(&out.join("runs.csv"));
    assert_eq!(runs.lines().count(), 1 + 2 * 3 * 3 * 2);
    let md = read(&out.join("compare.md"));
    assert!(
        printed.contains(md.lines().nth(4).unwrap()),
        "prints the tables"
    );
    for map in ["empty", "random"] {
        for title in [
            "Steps to complete",
            "Energy",
            "t90",
            "Sensing overlap",
            "Time efficiency",
            "Energy efficiency",
            "Incomplete runs",
        ] {
            let heading = format!("### {map} · {title}");
            let at = md.find(&heading).unwrap_or_else(|| panic!("{heading}"));
            let table: Vec<&str> = md[at..].lines().skip(2).take(5).collect();
            assert_eq!(table[0], "| strategy | 1 | 2 | 4 |");
            assert!(table[2].starts_with("| tang-jarvis | "));
            assert!(table[3].starts_with("| minpos | "));
            assert!(table[4].starts_with("| potential-field | "));
        }
        // Every lone robot is its own reference: 100% time efficiency.
        let at = md.find(&format!("### {map} · Time efficiency")).unwrap();
        assert!(md[at..]
            .lines()
            .nth(4)
            .unwrap()
            .starts_with("| tang-jarvis | 100.0 |"));
        let png = image::open(out.join(format!("compare-{map}.png"))).unwrap();
        assert_eq!((png.width(), png.height()), (1500, 900));
        assert!(read(&out.join(format!("compare-{map}.svg"))).contains("energy efficiency (%) in"));
    }
    // The same command again has nothing to do and gives the same tables.
    let again = swarmex(&args);
    assert!(crate::common::stderr(&again).contains("0 to go"));
    assert_eq!(read(&out.join("compare.md")), md);
    assert_eq!(read(&out.join("runs.csv")), runs);
}

#[test]
fn compare_rejects_bad_lists() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let o = out.to_str().unwrap();
    rejects(
        &[
            "compare",
            "--strategies",
            "tang-jarvis,frontier",
            "--out",
            o,
        ],
        "unknown strategy \"frontier\"; the strategies are: tang-jarvis, nearest-frontier",
    );
    rejects(
        &["compare", "--robots", "4-1", "--out", o],
        "from low to high",
    );
    rejects(&["compare", "--robots", "0,2", "--out", o], "at least 1");
    rejects(&["compare", "--robots", "two", "--out", o], "\"two\"");
    rejects(
        &["compare", "--maps", "maze,maze", "--out", o],
        "maps: maze is listed twice",
    );
    rejects(
        &["compare", "--maps", "nowhere.map", "--out", o],
        "nowhere.map",
    );
    rejects(&["compare", "--trials", "0", "--out", o], "--trials");
    assert!(!out.exists(), "nothing written");
}

#[test]
fn a_killed_sweep_resumes_to_the_same_result() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = experiment(
        tmp.path(),
        "name = 'long'\nmaps = ['maze', 'random']\nrobots = [1, 2, 3]\ntrials = 12\n",
    );
    let (fresh, killed) = (tmp.path().join("fresh"), tmp.path().join("killed"));
    ok(&["sweep", &exp, "--out", fresh.to_str().unwrap()]);
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_swarmex"))
        .args([
            "sweep",
            &exp,
            "--out",
            killed.to_str().unwrap(),
            "--threads",
            "2",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Let it record some runs, then SIGKILL it wherever it is.
    let runs = killed.join("runs.csv");
    let started = std::time::Instant::now();
    while started.elapsed() < std::time::Duration::from_secs(20) {
        if runs.exists() && read(&runs).lines().count() > 5 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    // Every complete line of what it left is a whole row.
    let left = read(&runs);
    let complete = &left[..left.rfind('\n').map_or(0, |i| i + 1)];
    assert!(
        complete.lines().count() < 1 + 72,
        "the sweep was killed before it finished"
    );
    let width = complete.lines().next().unwrap().split(',').count();
    assert!(
        complete.lines().all(|l| l.split(',').count() == width),
        "{left}"
    );
    ok(&["sweep", &exp, "--out", killed.to_str().unwrap()]);
    assert_eq!(read(&runs), read(&fresh.join("runs.csv")));
    assert_eq!(
        read(&killed.join("coverage.csv")),
        read(&fresh.join("coverage.csv"))
    );
}

#[test]
fn progress_prints_lines_when_not_on_a_terminal() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = experiment(
        tmp.path(),
        "name = 'p'\nmaps = ['empty']\nrobots = [1, 2]\ntrials = 3\n",
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_swarmex"))
        .args([
            "sweep",
            &exp,
            "--out",
            tmp.path().join("o").to_str().unwrap(),
        ])
        .env("SWARMEX_PROGRESS_SECONDS", "0")
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("p: ") && l.contains(" left"))
        .collect();
    assert_eq!(lines.len(), 5, "a line per run but the last: {err}");
    assert!(
        lines[0].starts_with("p: 1/6 runs, ") && lines[0].contains(" elapsed, about "),
        "{err}"
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("coverage.csv")
            && text.contains("experiment.toml")
            && text.contains("runs.csv"),
        "{text}"
    );
}

#[test]
fn an_unbounded_comm_range_gives_the_paper_study_byte_for_byte() {
    // Every robot in one component: own maps equal the shared map, so every run's outcome is the shared
    // map's; runs.csv only gains the communication columns after the default ones.
    let tmp = tempfile::tempdir().unwrap();
    let (shared, limited) = (tmp.path().join("shared"), tmp.path().join("limited"));
    ok(&[
        "reproduce",
        "--trials",
        "2",
        "--out",
        shared.to_str().unwrap(),
    ]);
    ok(&[
        "reproduce",
        "--trials",
        "2",
        "--set",
        "comm_range=1e9",
        "--out",
        limited.to_str().unwrap(),
    ]);
    let (a, b) = (
        read(&shared.join("runs.csv")),
        read(&limited.join("runs.csv")),
    );
    assert_eq!(a.lines().count(), b.lines().count());
    let width = a.lines().next().unwrap().split(',').count();
    assert!(b.starts_with(&format!(
        "{},failed,failures,links_per_step,contact,goal_known_min,all_know_step",
        a.lines().next().unwrap()
    )));
    for (x, y) in a.lines().zip(b.lines()).skip(1) {
        let y: Vec<&str> = y.split(',').collect();
        assert_eq!(x, y[..width].join(","));
        assert_eq!(y[width..width + 2], ["0", ""], "no failures");
    }
}

#[test]
fn comm_sweeps_do_not_depend_on_the_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write(
        tmp.path(),
        "comm.toml",
        "maps = ['chamber', 'maze']\nrobots = [1, 4]\ntrials = 2\nstrategies = ['tang-jarvis', 'hungarian']\n\
         [config]\ncomm_range = [0, 3, 'inf']\nshare_positions = ['in-range', 'global']\nfailure_rate = 0.005\n",
    );
    let run = |threads: &str| {
        let out = tmp.path().join(format!("t{threads}"));
        ok(&[
            "sweep",
            &file,
            "--threads",
            threads,
            "--out",
            out.to_str().unwrap(),
        ]);
        (read(&out.join("runs.csv")), read(&out.join("summary.csv")))
    };
    let (one, two) = (run("1"), run("2"));
    assert_eq!(one, two);
    assert!(one
        .0
        .lines()
        .next()
        .unwrap()
        .ends_with("all_know_step,cells_sent,record_age,base_knows_90,base_knows_100"));
    assert!(one
        .1
        .lines()
        .next()
        .unwrap()
        .contains(",completion,failed_mean,"));
    assert_eq!(one.0.lines().count(), 1 + 2 * 2 * 3 * 2 * 2 * 2);
}

#[test]
fn the_check_experiment_finds_no_broken_rule() {
    // One trial of experiments/check.toml (450 runs: every strategy, the paper and real maps, 1-16
    // robots, every step checked); the README gives the command for all 10,350.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("check");
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/check.toml");
    let done = swarmex(&[
        "sweep",
        file,
        "--trials",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let runs = read(&out.join("runs.csv"));
    assert_eq!(runs.lines().count(), 1 + 450);
    assert!(!runs.contains("check-failed"));
}

/// Shards of `reproduce` leave the paper's verdicts to the merge, which judges the whole study: its
/// reference.md and efficiency.md are those of the unsharded study.
#[test]
fn merged_reproduce_shards_judge_the_whole_study() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = |name: &str| tmp.path().join(name).to_str().unwrap().to_string();
    let (whole, a, b, merged) = (dir("whole"), dir("a"), dir("b"), dir("merged"));
    for (out, shard) in [(&whole, None), (&a, Some("1/2")), (&b, Some("2/2"))] {
        let mut args = vec!["reproduce", "--trials", "4", "--out", out.as_str()];
        if let Some(s) = shard {
            args.extend(["--shard", s]);
        }
        let printed = crate::common::ok(&args);
        if shard.is_some() {
            assert!(printed.contains("judged on the whole study"), "{printed}");
            assert!(!std::path::Path::new(out).join("reference.md").exists());
        }
    }
    crate::common::ok(&["merge", &a, &b, "--out", &merged]);
    for file in ["reference.md", "efficiency.md", "runs.csv", "summary.csv"] {
        let read = |d: &str| std::fs::read_to_string(std::path::Path::new(d).join(file)).unwrap();
        assert_eq!(read(&merged), read(&whole), "{file}");
    }
}
