//! The README's example outputs, checked so that they cannot go stale:
//!
//! - `<!-- output: ARGS -->` before a fenced block: `swarmex ARGS` prints the block (a line `...` skips
//!   the rest of the output; times in seconds are masked);
//! - `<!-- from: FILE -->` ... `<!-- end -->`: the lines between are FILE (in `docs/results/`), or with
//!   `<!-- from: FILE: HEADING -->` the first table after the heading that starts with HEADING in it;
//! - `<!-- each line runs -->` before a fenced block: each of its commands runs and succeeds;
//! - `<!-- options -->` ... `<!-- end -->`: the table of configuration options, as
//!   `swarmex_sim::config::markdown_table` writes it (`SWARMEX_BLESS=1` rewrites it);
//! - the files in `docs/results/` are what swarmex computes today: the first trial of each study, rerun,
//!   gives exactly the rows recorded beside them (`runs-trial0.csv`).

use crate::common::{ok, read};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn readme() -> String {
    read(&root().join("README.md"))
}

/// A line with its times in seconds masked: `0.015 s` becomes `<t> s`.
fn mask(line: &str) -> String {
    let words: Vec<&str> = line.split(' ').collect();
    words
        .iter()
        .enumerate()
        .map(|(i, w)| {
            let next_is_s = words
                .get(i + 1)
                .is_some_and(|n| n.trim_end_matches([',', ';', ')']) == "s");
            if next_is_s && w.parse::<f64>().is_ok() {
                "<t>".to_string()
            } else {
                w.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The fenced block that starts after line `at`.
fn block_after(lines: &[&str], at: usize) -> Vec<String> {
    let start = (at..lines.len())
        .find(|&i| lines[i].starts_with("```"))
        .expect("a fenced block follows the marker");
    let end = (start + 1..lines.len())
        .find(|&i| lines[i].starts_with("```"))
        .expect("the fenced block ends");
    lines[start + 1..end]
        .iter()
        .map(|l| l.to_string())
        .collect()
}

#[test]
fn the_readme_shows_what_the_commands_print() {
    let text = readme();
    let lines: Vec<&str> = text.lines().collect();
    let mut checked = 0;
    for (i, line) in lines.iter().enumerate() {
        let Some(args) = line
            .strip_prefix("<!-- output: swarmex ")
            .and_then(|l| l.strip_suffix(" -->"))
        else {
            continue;
        };
        let args: Vec<&str> = args.split_whitespace().collect();
        let out = ok(&args);
        let printed: Vec<&str> = out.lines().collect();
        let shown = block_after(&lines, i);
        for (k, want) in shown.iter().enumerate() {
            if want.trim() == "..." {
                break;
            }
            let got = printed.get(k).unwrap_or(&"<nothing>");
            assert_eq!(
                mask(got),
                mask(want),
                "README line {}: swarmex {}",
                i + 1,
                args.join(" ")
            );
        }
        checked += 1;
    }
    assert!(checked >= 2, "{checked} outputs checked");
}

#[test]
fn the_plan_example_answers_as_the_readme_says() {
    let text = readme();
    let at = text.find("### `swarmex plan`").expect("the plan section");
    let lines: Vec<&str> = text[at..].lines().collect();
    let blocks: Vec<usize> = (0..lines.len())
        .filter(|&i| lines[i] == "```json")
        .collect();
    let snapshot = block_after(&lines, blocks[0]).join("\n");
    let answer = block_after(&lines, blocks[1]).join("\n");
    let dir = tempfile::tempdir().unwrap();
    let path = crate::common::write(dir.path(), "snap.json", &snapshot);
    assert_eq!(ok(&["plan", &path]).trim(), answer.trim());
}

/// The first markdown table after the heading (`#`s, then `HEADING...`) in `text`.
fn table_after(text: &str, heading: &str) -> String {
    let at = text
        .lines()
        .position(|l| {
            l.starts_with('#') && l.trim_start_matches('#').trim_start().starts_with(heading)
        })
        .unwrap_or_else(|| panic!("no heading {heading:?}"));
    text.lines()
        .skip(at)
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_readme_tables_are_the_recorded_results() {
    let text = readme();
    let lines: Vec<&str> = text.lines().collect();
    let mut checked = 0;
    for (i, line) in lines.iter().enumerate() {
        let Some(source) = line
            .strip_prefix("<!-- from: ")
            .and_then(|l| l.strip_suffix(" -->"))
        else {
            continue;
        };
        let end = (i + 1..lines.len())
            .find(|&k| lines[k] == "<!-- end -->")
            .expect("every block ends with <!-- end -->");
        let shown = lines[i + 1..end].join("\n");
        let (file, heading) = match source.split_once(": ") {
            Some((file, heading)) => (file, Some(heading)),
            None => (source, None),
        };
        let recorded = read(&root().join(file));
        let want = match heading {
            Some(h) => table_after(&recorded, h),
            None => recorded.trim_end().to_string(),
        };
        assert_eq!(shown.trim(), want.trim(), "README line {}: {source}", i + 1);
        checked += 1;
    }
    assert!(checked >= 5, "{checked} tables checked");
}

#[test]
fn the_recorded_results_are_what_swarmex_computes_today() {
    let tmp = tempfile::tempdir().unwrap();
    let results = root().join("docs/results");
    let paper = tmp.path().join("paper");
    ok(&[
        "reproduce",
        "--trials",
        "1",
        "--out",
        paper.to_str().unwrap(),
    ]);
    assert_eq!(
        read(&paper.join("runs.csv")),
        read(&results.join("paper/runs-trial0.csv")),
        "the study's first trial differs from docs/results/paper: rerun the study and update the README"
    );
    let compare = tmp.path().join("compare");
    let strategies = "tang-jarvis,nearest-frontier,minpos,burgard,hungarian,voronoi-frontier";
    ok(&[
        "compare",
        "--trials",
        "1",
        "--maps",
        "maze,random",
        "--strategies",
        strategies,
        "--out",
        compare.to_str().unwrap(),
    ]);
    assert_eq!(
        read(&compare.join("runs.csv")),
        read(&results.join("compare/runs-trial0.csv")),
        "the comparison's first trial differs from docs/results/compare: rerun it and update the README"
    );
}

#[test]
fn the_readmes_example_commands_run() {
    // Run from a folder of their own, where `maps/` is the repository's: files they write land there.
    let tmp = tempfile::tempdir().unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(root().join("maps"), tmp.path().join("maps")).unwrap();
    #[cfg(not(unix))]
    return;
    let text = readme();
    let lines: Vec<&str> = text.lines().collect();
    let mut ran = 0;
    for (i, _) in lines
        .iter()
        .enumerate()
        .filter(|(_, l)| **l == "<!-- each line runs -->")
    {
        for command in block_after(&lines, i) {
            let command = command.split(" # ").next().unwrap_or_default().trim();
            let args: Vec<&str> = command.split_whitespace().skip(1).collect();
            if args.is_empty() {
                continue;
            }
            let out = std::process::Command::new(env!("CARGO_BIN_EXE_swarmex"))
                .args(&args)
                .current_dir(tmp.path())
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "README line {}: {command}: {}",
                i + 1,
                String::from_utf8_lossy(&out.stderr)
            );
            ran += 1;
        }
    }
    assert!(ran >= 5, "{ran} commands ran");
}

#[test]
fn the_explore_bench_table_is_its_recorded_summary() {
    // Each cell of the table: the summary's mean steps, rounded, and its incomplete runs in brackets.
    let results = root().join("docs/results/explore-bench");
    let summary = read(&results.join("summary.csv"));
    let mut lines = summary.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (env, strategy, robots) = (col("environment"), col("strategy"), col("robots"));
    let (incomplete, steps) = (col("incomplete"), col("steps_mean"));
    // The map tables are Explore-Bench's own scan; the last table compares sensors.
    let sensor = col("sensor_shape");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let table = read(&results.join("table.md"));
    let mut checked = 0;
    let mut team = "";
    let mut strategies: Vec<String> = Vec::new();
    let mut sensors = false;
    for line in table.lines() {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        if sensors {
            // | strategy | robots | explore-bench: short | square: short | ... |: the runs short of
            // 98%, summed over the maps.
            if line.starts_with("| ") && !line.starts_with("| strategy") {
                for (k, shape) in ["explore-bench", "square"].into_iter().enumerate() {
                    let short: usize = rows
                        .iter()
                        .filter(|r| {
                            r[strategy] == cells[0] && r[robots] == cells[1] && r[sensor] == shape
                        })
                        .map(|r| r[incomplete].parse::<usize>().unwrap())
                        .sum();
                    assert_eq!(cells[2 + k], short.to_string(), "{line}");
                }
                checked += 1;
            }
            continue;
        }
        if let Some(rest) = line.strip_prefix("#### ") {
            if rest.starts_with("What the sensor decides") {
                sensors = true;
            }
            team = rest.split(' ').next().unwrap();
            continue;
        }
        if line.starts_with("| map |") {
            strategies = cells[1..].iter().map(|s| s.to_string()).collect();
            continue;
        }
        if !line.starts_with("| ")
            || line.starts_with("| robots")
            || cells[0] == "2"
            || cells[0] == "4"
        {
            continue;
        }
        for (s, cell) in strategies.iter().zip(&cells[1..]) {
            let row = rows
                .iter()
                .find(|r| {
                    r[env] == format!("{}.pgm", cells[0])
                        && r[strategy] == s
                        && r[robots] == team
                        && r[sensor] == "explore-bench"
                })
                .unwrap_or_else(|| panic!("{} {s} {team} in the summary", cells[0]));
            let missing: usize = row[incomplete].parse().unwrap();
            let mut want = match row[steps] {
                "" => "-".to_string(),
                mean => format!("{:.0}", mean.parse::<f64>().unwrap()),
            };
            if missing > 0 {
                want += &format!(" ({missing})");
            }
            assert_eq!(cell.trim_matches('*'), want, "{} {s} {team}", cells[0]);
            checked += 1;
        }
    }
    assert_eq!(checked, 12 * 6 * 2 + 6 * 2);
}

/// The README's table of options is the one the code holds: every key, its group, default and doc.
#[test]
fn the_readmes_table_of_options_is_the_codes() {
    const START: &str = "<!-- options -->\n";
    const END: &str = "<!-- end -->\n";
    let path = root().join("README.md");
    let text = readme();
    let start = text.find(START).expect("the README has <!-- options -->") + START.len();
    let end = start + text[start..].find(END).expect("the options table ends");
    let table = swarmex_sim::config::markdown_table();
    if std::env::var_os("SWARMEX_BLESS").is_some() {
        std::fs::write(&path, format!("{}{table}{}", &text[..start], &text[end..])).unwrap();
        return;
    }
    assert_eq!(
        text[start..end],
        table,
        "the README's table of options differs from the code's: SWARMEX_BLESS=1 cargo test rewrites it"
    );
}

/// The pictures at the top of the README are what the commands it gives for them draw today, byte for
/// byte (`SWARMEX_BLESS=1` redraws them into `docs/images`).
#[test]
fn the_readmes_pictures_are_what_its_commands_draw() {
    let text = readme();
    let flat = text.split_whitespace().collect::<Vec<_>>().join(" ");
    let tmp = tempfile::tempdir().unwrap();
    let bless = std::env::var_os("SWARMEX_BLESS").is_some();
    let images = root().join("docs/images");
    let out = |name: &str| match bless {
        true => images.join(name),
        false => tmp.path().join(name),
    };
    for (command, args) in [
        (
            "swarmex figures --env random --robots 3 --seed 1 --out docs/images/figures",
            vec!["figures", "--env", "random", "--robots", "3", "--seed", "1", "--out"],
        ),
        (
            "swarmex run --map maps/real/room-64-64-8.map --robots 4 --gif docs/images/room-64-64-8.gif --every 2 --fps 15",
            vec!["run", "--map", "maps/real/room-64-64-8.map", "--robots", "4", "--every", "2", "--fps", "15", "--gif"],
        ),
    ] {
        assert!(flat.contains(command), "the README no longer gives `{command}`");
        let target = if command.contains("figures") { out("figures") } else { out("room-64-64-8.gif") };
        let mut args = args;
        let target_text = target.to_str().unwrap().to_string();
        args.push(&target_text);
        let run = std::process::Command::new(env!("CARGO_BIN_EXE_swarmex"))
            .args(&args)
            .current_dir(root())
            .output()
            .unwrap();
        assert!(run.status.success(), "{command}: {}", String::from_utf8_lossy(&run.stderr));
    }
    if bless {
        return;
    }
    let mut compared = 0;
    for entry in std::fs::read_dir(images.join("figures")).unwrap() {
        let name = entry.unwrap().file_name();
        let drawn = std::fs::read(tmp.path().join("figures").join(&name)).unwrap();
        let kept = std::fs::read(images.join("figures").join(&name)).unwrap();
        assert!(
            drawn == kept,
            "docs/images/figures/{name:?} is not what the command draws today"
        );
        compared += 1;
    }
    assert_eq!(compared, 14);
    let drawn = std::fs::read(tmp.path().join("room-64-64-8.gif")).unwrap();
    let kept = std::fs::read(images.join("room-64-64-8.gif")).unwrap();
    assert!(
        drawn == kept,
        "docs/images/room-64-64-8.gif is not what the command draws today"
    );
}
