//! Golden runs: whole runs with default options (and a few named variants), compared with the reports
//! recorded in `tests/sim/golden/runs.txt`. A default run's report is a contract: when an issue changes it on
//! purpose, record the new reports with `SWARMEX_BLESS=1 cargo test -p swarmex-sim --test sim golden` and say
//! so in the change.

use swarmex_sim::envs::BUILTIN_MAPS;
use swarmex_sim::{Config, Simulation, StrategyKind};

/// FNV-1a over the report's JSON, configuration left out (a new option must not change a run's figures).
fn fingerprint(report: &swarmex_sim::Report) -> String {
    let mut value = serde_json::to_value(report).unwrap();
    value.as_object_mut().unwrap().remove("config");
    let text = value.to_string();
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3)
    });
    format!(
        "steps {} energy {:.1} moves {} stays {} known {} t90 {:?} report {hash:016x}",
        report.steps, report.energy, report.moves, report.stays, report.explored_cells, report.t90
    )
}

/// The runs: every shipped map at 1 and 4 robots, every strategy on Random, and the other criterion and
/// selection on the Maze; each a line `name: fingerprint`.
fn runs() -> Vec<String> {
    let mut out = Vec::new();
    let mut run = |name: String, map: &str, config: Config| {
        let grid = swarmex_sim::envs::builtin(map).unwrap().grid();
        let report = Simulation::new(grid, &config).unwrap().run();
        out.push(format!("{name}: {}", fingerprint(&report)));
    };
    for map in &BUILTIN_MAPS {
        for robots in [1, 4] {
            let config = Config {
                robots,
                ..Config::default()
            };
            run(format!("{} {robots}", map.name), map.name, config);
        }
    }
    for kind in StrategyKind::all() {
        let config = Config {
            strategy: kind,
            ..Config::default()
        };
        run(format!("random 4 {}", kind.name()), "random", config);
    }
    let time = crate::config(&[("criterion", "time")]);
    run("maze 4 criterion=time".into(), "maze", time);
    let nearest = Config {
        robots: 7,
        ..crate::config(&[("selection", "nearest-own")])
    };
    run("chamber 7 selection=nearest-own".into(), "chamber", nearest);
    // Own maps and links (SPEC 11): sight, ageing records and waits, loss, bandwidth, a base.
    for (name, map, pairs) in [
        (
            "random 4 comm_range=3 comm_hops=1 seed=2",
            "random",
            &[("comm_range", "3"), ("comm_hops", "1"), ("seed", "2")][..],
        ),
        ("maze 4 comm_range=0", "maze", &[("comm_range", "0")]),
        (
            "chamber 6 comm_range=8 comm_loss=0.3",
            "chamber",
            &[("robots", "6"), ("comm_range", "8"), ("comm_loss", "0.3")],
        ),
        (
            "random 4 comm_range=6 comm_bandwidth=20",
            "random",
            &[("comm_range", "6"), ("comm_bandwidth", "20")],
        ),
        (
            "empty 4 comm_range=6 base=25,25 end=base-knows",
            "empty",
            &[
                ("comm_range", "6"),
                ("base", "\"25,25\""),
                ("end", "\"base-knows\""),
            ],
        ),
    ] {
        run(name.into(), map, crate::config(pairs));
    }
    out
}

#[test]
fn default_runs_give_their_recorded_reports() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/sim/golden/runs.txt");
    let now = runs();
    if std::env::var_os("SWARMEX_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, now.join("\n") + "\n").unwrap();
        return;
    }
    let recorded = std::fs::read_to_string(&path).expect("tests/sim/golden/runs.txt is recorded");
    let recorded: Vec<&str> = recorded.lines().collect();
    let changed: Vec<String> = now
        .iter()
        .zip(&recorded)
        .filter(|(a, b)| a != *b)
        .map(|(a, b)| format!("  now:    {a}\n  before: {b}"))
        .collect();
    assert!(
        changed.is_empty() && now.len() == recorded.len(),
        "{} of {} golden runs changed:\n{}",
        changed.len(),
        now.len(),
        changed.join("\n")
    );
}
