//! What every fuzz target checks beyond "no panic": a read either fails with a message or gives a map
//! within the cell limit that, written back in its format and read again, is the same map.

use std::path::Path;
use swarmex_maps::{encode, parse, ros, Format, Map, ReadOptions};

/// The cell limit the targets read under: a header asking for more must be refused before anything
/// that size is allocated (libFuzzer's `-malloc_limit_mb` in `fuzz/run` catches a reader that does not).
pub const MAX_CELLS: u64 = 1 << 20;

/// The reading options of every target.
pub fn options() -> ReadOptions {
    ReadOptions {
        max_cells: MAX_CELLS,
        ..ReadOptions::default()
    }
}

/// Checks a map read from bytes in `format`: within the limit, and the same after a write and a read.
pub fn check_map(map: &Map, format: Format) {
    assert!(
        map.cells.len() as u64 <= MAX_CELLS,
        "a map over the cell limit"
    );
    assert!(
        map.cells.width() > 0 && map.cells.height() > 0,
        "an empty map"
    );
    let encoded = encode(map, format, Path::new("again.yaml"));
    let again = match (format, &encoded.image) {
        (Format::RosYaml, Some((name, image))) => {
            let yaml = ros::parse_yaml(&encoded.main, &options())
                .unwrap_or_else(|e| panic!("the written YAML does not read: {e:?}"));
            ros::yaml_map(&yaml, Path::new(name), image, &options())
                .unwrap_or_else(|e| panic!("the written YAML's image does not read: {e:?}"))
        }
        _ => parse(&encoded.main, format, &options())
            .unwrap_or_else(|e| panic!("the written map does not read: {e:?}")),
    };
    assert_eq!(again.cells, map.cells, "cells changed in a round trip");
    assert_eq!(again.resolution, map.resolution, "resolution changed");
    assert_eq!(again.origin, map.origin, "origin changed");
}

/// A reader's error must say something.
pub fn check_message(message: &str) {
    assert!(!message.trim().is_empty(), "an empty error message");
}

/// Splits fuzz input in two at its first NUL byte (the whole input and nothing when there is none).
pub fn split(data: &[u8]) -> (&[u8], &[u8]) {
    match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[]),
    }
}

/// Plans once on a snapshot with every strategy, by `swarmex plan`'s own call, and checks each plan: a target
/// on the map and not an obstacle, a path of neighbouring cells that are not obstacles.
pub fn plan_once(known: &swarmex_grid::Grid<swarmex_grid::Knowledge>, robots: &[usize]) {
    use swarmex_grid::Knowledge;
    use swarmex_sim::{Config, StrategyKind};
    for kind in StrategyKind::all() {
        let config = Config {
            strategy: kind,
            robots: robots.len(),
            ..Config::default()
        };
        let Ok(config) = config.resolve(known.len(), None) else {
            continue;
        };
        let plans = swarmex_lab::plan_once(&config, known, robots);
        for (plan, &start) in plans.iter().zip(robots) {
            if let Some(t) = plan.target {
                assert!(
                    t < known.len() && known[t] != Knowledge::Obstacle,
                    "{kind:?}: target {t}"
                );
            }
            let mut at = known.xy(start);
            for &c in &plan.path {
                assert!(
                    c < known.len() && known[c] != Knowledge::Obstacle,
                    "{kind:?}: path through {c}"
                );
                let next = known.xy(c);
                assert!(
                    at.0.abs_diff(next.0) <= 1 && at.1.abs_diff(next.1) <= 1,
                    "{kind:?}: a jump in the path"
                );
                at = next;
            }
        }
    }
}

/// The message of a YAML map's error, whichever file it is in.
pub fn yaml_message(e: &ros::YamlError) -> String {
    match e {
        ros::YamlError::Yaml(p) => p.message.clone(),
        ros::YamlError::Image(e) => e.to_string(),
    }
}
