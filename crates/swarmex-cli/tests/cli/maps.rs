//! Real maps end to end: every shipped map is explored completely, `maps show` and `maps convert` work,
//! and bad map files are refused with their place named and exit code 2.

use crate::common::{ok, read, rejects, write};
use std::path::{Path, PathBuf};

fn real(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../maps/real")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

/// Every shipped real map, with the resampling that keeps a test run short.
pub const RUNS: &[(&str, &[&str])] = &[
    ("maze-32-32-2.map", &[]),
    ("maze-128-128-1.map", &[]),
    ("random-32-32-20.map", &[]),
    ("room-32-32-4.map", &[]),
    ("room-64-64-8.map", &[]),
    ("Berlin_1_256.map", &["--downsample", "4"]),
    ("den520d.map", &["--downsample", "4"]),
    ("arena.map", &[]),
    ("warehouse-10-20-10-2-1.map", &[]),
    ("tb3_sandbox.yaml", &["--cell-size", "0.2"]),
    ("depot.yaml", &["--cell-size", "0.4"]),
    ("lse_arena.yaml", &[]),
    ("willow-full.pgm", &["--downsample", "5"]),
];

#[test]
fn every_shipped_map_is_explored_completely() {
    for (name, extra) in RUNS {
        let path = real(name);
        let mut args = vec!["run", "--map", path.as_str(), "--robots", "4", "--json"];
        args.extend_from_slice(extra);
        let v: serde_json::Value = serde_json::from_str(&ok(&args)).unwrap();
        assert_eq!(v["complete"], true, "{name}: {v}");
        assert_eq!(v["goal_unknown"], 0, "{name}");
    }
}

#[test]
fn show_describes_a_map() {
    let out = ok(&["maps", "show", &real("tb3_sandbox.yaml")]);
    assert!(out.contains("384 x 384 cells, 0.05 m per cell"), "{out}");
    assert!(out.contains("7903 free"), "{out}");
    assert!(out.contains("138683 unknown in the map"), "{out}");
    assert!(out.contains("free regions"), "{out}");
    // A scan is mostly unknown: the preview shows its known part, as its picture does.
    assert!(
        out.contains("preview of the known part, 118 x 109 cells from (139, 130), one character per 2 x 2 cells"),
        "{out}"
    );
    let out = ok(&["maps", "show", &real("room-32-32-4.map")]);
    // Small maps print every cell: the header, three lines of counts, then 32 rows.
    assert_eq!(out.lines().count(), 3 + 32, "{out}");
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("m.png");
    ok(&[
        "maps",
        "show",
        "maze",
        "--png",
        png.to_str().unwrap(),
        "--cell-px",
        "3",
    ]);
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (150, 150));
}

#[test]
fn convert_round_trips_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let source = real("lse_arena.yaml");
    let reference = ok(&["maps", "show", &source, "--full"]);
    let cells = |shown: &str| {
        shown
            .lines()
            .filter(|l| l.chars().all(|c| "#.?".contains(c)))
            .collect::<Vec<_>>()
            .join("\n")
    };
    for ext in ["map", "yaml", "pgm", "png", "txt"] {
        let out: PathBuf = d.join(format!("arena.{ext}"));
        let said = ok(&["maps", "convert", &source, out.to_str().unwrap()]);
        assert!(said.contains("80 x 60"), "{said}");
        let back = ok(&["maps", "show", out.to_str().unwrap(), "--full"]);
        assert_eq!(cells(&back), cells(&reference), "via .{ext}");
    }
    assert!(read(&d.join("arena.yaml")).contains("image: arena.pgm"));
    // Downsampled on the way, with the resolution following.
    let coarse = d.join("coarse.yaml");
    ok(&[
        "maps",
        "convert",
        &source,
        coarse.to_str().unwrap(),
        "--downsample",
        "2",
    ]);
    assert!(read(&coarse).contains("resolution: 0.1"));
    let unknown = write(d, "u.txt", "#?#\n#.#\n");
    let said = ok(&[
        "maps",
        "convert",
        &unknown,
        d.join("u.map").to_str().unwrap(),
    ]);
    assert!(
        said.contains("1 unknown cells were written as obstacles"),
        "{said}"
    );
}

#[test]
fn metres_follow_the_resolution() {
    let arena = real("lse_arena.yaml");
    let json = |extra: &[&str]| {
        let mut args = vec!["run", "--map", arena.as_str(), "--json"];
        args.extend_from_slice(extra);
        serde_json::from_str::<serde_json::Value>(&ok(&args)).unwrap()
    };
    // 0.25 m at 0.05 m per cell is 5 cells: the same run as the default.
    let metres = json(&["--set", "sensor_range=\"0.25m\""]);
    let cells = json(&[]);
    assert_eq!(metres["steps"], cells["steps"]);
    assert_eq!(metres["config"]["sensor_range"], 5.0);
    rejects(
        &["run", "--env", "maze", "--set", "sensor_range=\"2m\""],
        "no resolution",
    );
    rejects(
        &["run", "--env", "maze", "--cell-size", "0.5"],
        "needs a map with a resolution",
    );
}

#[test]
fn plan_reads_knowledge_from_a_map() {
    let dir = tempfile::tempdir().unwrap();
    let map = write(dir.path(), "k.txt", "#######\n#..?..#\n#.???.#\n#######\n");
    let out = ok(&["plan", "--map", &map, "--robot", "1,1", "--robot", "5,1"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["robots"][0]["target"], serde_json::json!([2, 2]));
    assert_eq!(v["robots"][1]["target"], serde_json::json!([4, 2]));
    rejects(
        &["plan", "--map", &map, "--robot", "0,0"],
        "known free cell",
    );
    rejects(&["plan", "--map", &map, "--robot", "x"], "expected X,Y");
}

#[test]
fn bad_map_files_name_their_place() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let run = |path: &str, needle: &str| rejects(&["run", "--map", path], needle);
    let header = "type octile\nheight 2\nwidth 3\nmap\n";
    run(
        &write(
            d,
            "a.map",
            "type octile\nwidth 3\nheight 2\nmap\n...\n...\n",
        ),
        "line 2: expected `height N` (height comes before width)",
    );
    run(
        &write(d, "b.map", &format!("{header}...\n")),
        "line 6: the file ends after 1 of 2 rows",
    );
    run(
        &write(d, "c.map", &format!("{header}...\n.x.\n")),
        "line 6, column 2: unexpected 'x'",
    );
    run(
        &write(d, "d.map", &format!("{header}...\n....\n")),
        "line 6: row 1 has 4 cells, expected 3",
    );
    run(
        &write(
            d,
            "e.map",
            "type octile\nheight 100000\nwidth 100000\nmap\n",
        ),
        "over the limit of 67108864 cells",
    );
    rejects(
        &[
            "run",
            "--map",
            &write(d, "f.map", &format!("{header}...\n...\n")),
            "--set",
            "max_cells=5",
        ],
        "over the limit of 5 cells",
    );
    run(&write(d, "g.pgm", "P5\n4 4\n255\n\0\0"), "truncated");
    let yaml = "image: img.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    run(
        &write(d, "h.yaml", yaml),
        "field `image`: cannot read the image",
    );
    std::fs::write(d.join("img.pgm"), b"P5\n2 2\n255\n\xfe\xfe\xfe\xfe").unwrap();
    run(
        &write(d, "i.yaml", &yaml.replace("0.05", "-1")),
        "field `resolution`: -1: expected metres per pixel",
    );
    run(
        &write(d, "j.yaml", &yaml.replace("0.65", "1.2")),
        "field `occupied_thresh`: 1.2: expected a number in [0, 1]",
    );
    run(
        &write(d, "k.yaml", &yaml.replace("negate: 0\n", "")),
        "field `negate`: missing",
    );
    run(
        &write(d, "l.yaml", &yaml.replace("0.05", "\"fine\"")),
        "found the string \"fine\"",
    );
    run(&write(d, "m.yaml", "image: [\n"), "not valid YAML");
    std::fs::write(d.join("bad.pgm"), b"P2\n2 1\n9\n3 10\n").unwrap();
    run(
        &write(d, "n.yaml", &yaml.replace("img.pgm", "bad.pgm")),
        "bad.pgm, line 4: sample of pixel (1, 0) is 10, over maxval 9",
    );
    rejects(
        &[
            "run",
            "--map",
            &write(d, "o.txt", "#.#\n"),
            "--set",
            "free_thresh=2",
        ],
        "free_thresh = 2: expected a number in [0, 1]",
    );
    rejects(
        &["maps", "convert", "maze", d.join("x.bmp").to_str().unwrap()],
        "cannot tell the format",
    );
    assert!(!d.join("x.bmp").exists());
}

#[test]
fn sweeps_take_map_files_and_sweep_their_resampling() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let exp = write(
        d,
        "e.toml",
        &format!(
            "name = 'real'\nmaps = [{:?}, 'random']\nrobots = [1, 2]\ntrials = 1\n[config]\ndownsample = [1, 2]\n",
            real("lse_arena.yaml")
        ),
    );
    let out = d.join("out");
    ok(&["sweep", &exp, "--out", out.to_str().unwrap()]);
    let runs = read(&out.join("runs.csv"));
    let rows: Vec<&str> = runs.lines().collect();
    assert_eq!(rows.len(), 1 + 8, "{runs}");
    assert!(rows[0].ends_with(",downsample"), "{}", rows[0]);
    assert!(
        rows.iter().skip(1).all(|r| r.contains(",true,")),
        "every run complete: {runs}"
    );
    let bad_exp = write(d, "bad.toml", "name = 'x'\nmaps = ['nothere.map']\n");
    rejects(
        &["sweep", &bad_exp, "--out", d.join("o2").to_str().unwrap()],
        "cannot read map file",
    );
}

/// A large map that is mostly unknown (a scan's YAML) is previewed by its known part, as its picture is
/// drawn, not as a field of `?`.
#[test]
fn show_previews_the_known_part_of_a_mostly_unknown_map() {
    let dir = tempfile::tempdir().unwrap();
    let (w, h) = (2000usize, 2000usize);
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    for y in 0..h {
        for x in 0..w {
            let known = (970..1030).contains(&x) && (970..1030).contains(&y);
            pgm.push(if known { 254 } else { 128 });
        }
    }
    std::fs::write(dir.path().join("scan.pgm"), &pgm).unwrap();
    let yaml = write(
        dir.path(),
        "scan.yaml",
        "image: scan.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n",
    );
    let out = ok(&["maps", "show", &yaml]);
    let free = out.matches('.').count();
    assert!(free >= 60 * 60, "{free} free cells previewed:\n{out}");
    assert!(out.contains("of the known part"), "{out}");
}

/// A map's provenance lines go with it through conversions, in each format's comments, with a line
/// for each conversion; formats without comments say what they drop.
#[test]
fn convert_carries_the_provenance_lines() {
    let dir = tempfile::tempdir().unwrap();
    let at = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/paper/maze.txt");
    let shipped = shipped.to_str().unwrap();
    ok(&["maps", "convert", shipped, &at("m.pgm")]);
    ok(&["maps", "convert", &at("m.pgm"), &at("m.yaml")]);
    ok(&["maps", "convert", &at("m.yaml"), &at("back.txt")]);
    let back = read(Path::new(&at("back.txt")));
    let notes: Vec<&str> = back.lines().take_while(|l| l.starts_with(';')).collect();
    assert_eq!(notes[0], "; swarmex map: maze?seed=9", "{back}");
    assert!(
        notes
            .iter()
            .any(|l| l.contains("converted from") && l.contains("m.pgm")),
        "{notes:?}"
    );
    assert_eq!(notes.len(), 5, "{notes:?}");
    let text = ok(&["maps", "convert", shipped, &at("m.map")]);
    assert!(
        text.contains("provenance lines are not carried over"),
        "{text}"
    );
    // The cells are the shipped map's.
    let cells = |t: &str| {
        t.lines()
            .filter(|l| !l.starts_with(';'))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(cells(&back), cells(&read(Path::new(shipped))));
}

/// `step_seconds` on a map with a cell size: the report gives seconds beside steps; a sweep's summaries
/// give them too; on a map without a cell size it is refused.
#[test]
fn step_seconds_give_times_in_seconds_on_a_map_with_a_cell_size() {
    let map = real("tb3_sandbox.yaml");
    let json: serde_json::Value = serde_json::from_str(&ok(&[
        "run",
        "--map",
        &map,
        "--robots",
        "2",
        "--set",
        "step_seconds=0.25",
        "--json",
    ]))
    .unwrap();
    let steps = json["steps"].as_f64().unwrap();
    assert_eq!(json["seconds"]["time"].as_f64().unwrap(), steps * 0.25);
    assert_eq!(
        json["seconds"]["t90"].as_f64().unwrap(),
        json["t90"].as_f64().unwrap() * 0.25
    );
    rejects(
        &["run", "--env", "maze", "--set", "step_seconds=0.25"],
        "step_seconds = 0.25: expected a map with a cell size",
    );
    rejects(
        &["run", "--map", &map, "--set", "step_seconds=0"],
        "step_seconds = 0: expected a finite number of seconds > 0",
    );
    let dir = tempfile::tempdir().unwrap();
    let experiment = write(
        dir.path(),
        "timed.toml",
        &format!(
            "name = \"timed\"\nmaps = [{map:?}]\nrobots = [2]\ntrials = 2\n[config]\nstep_seconds = [0.5, 2]\n"
        ),
    );
    let out = dir.path().join("out");
    ok(&["sweep", &experiment, "--out", out.to_str().unwrap()]);
    let md = read(&out.join("summary.md"));
    assert!(md.contains("| time (s) | t90 (s) |"), "{md}");
    let csv = read(&out.join("summary.csv"));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    for row in rows {
        let scale: f64 = row[col("step_seconds")].parse().unwrap();
        let steps: f64 = row[col("steps_mean")].parse().unwrap();
        let seconds: f64 = row[col("seconds_mean")].parse().unwrap();
        assert!(
            (seconds - steps * scale).abs() < 0.01 * scale.max(1.0),
            "{row:?}"
        );
    }
}
