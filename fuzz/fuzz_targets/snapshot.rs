//! The `swarmex plan --snapshot` JSON: rows and robots, then the planner on it as `plan` runs it.
#![no_main]
use libfuzzer_sys::fuzz_target;
use swarmex_fuzz::check_message;
use swarmex_grid::Knowledge;
use swarmex_sim::snapshot::Snapshot;

fuzz_target!(|data: &[u8]| {
    let Ok(snapshot) = serde_json::from_slice::<Snapshot>(data) else {
        return;
    };
    let (known, robots) = match snapshot.to_map() {
        Ok(m) => m,
        Err(e) => return check_message(&e.to_string()),
    };
    assert_eq!(known.height(), snapshot.rows.len());
    assert_eq!(robots.len(), snapshot.robots.len());
    let mut seen = std::collections::HashSet::new();
    for &r in &robots {
        assert_eq!(known[r], Knowledge::Free, "a robot off a free cell");
        assert!(seen.insert(r), "two robots in a cell");
    }
    // Written back as rows, the same map.
    let rows: Vec<String> = (0..known.height())
        .map(|y| {
            (0..known.width())
                .map(|x| match known[known.index(x, y)] {
                    Knowledge::Free => '.',
                    Knowledge::Obstacle => '#',
                    Knowledge::Unknown => '?',
                })
                .collect()
        })
        .collect();
    let again = Snapshot {
        rows,
        robots: snapshot.robots.clone(),
    }
    .to_map()
    .expect("rows written back read");
    assert_eq!(again.0, known);
    assert_eq!(again.1, robots);
    if known.len() <= 4096 {
        swarmex_fuzz::plan_once(&known, &robots);
    }
});
