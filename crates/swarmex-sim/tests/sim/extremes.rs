//! Every value every key accepts runs: each numeric key at the ends of its range (and at a huge value
//! where the range has no end), with the strategies that read it, builds a simulation and steps it a
//! few times in bounded time and memory, or is refused with a message. Tables that would grow with a
//! value (the sensor's rays, the start cluster, the potential field's reach) are held to the map.

use swarmex_sim::config::{Group, Kind, Range, OPTIONS};
use swarmex_sim::{Config, Simulation, StrategyKind};

/// The values at the ends of a key's range, as `--set` writes them.
fn extremes(range: Range, kind: Kind) -> Vec<String> {
    let huge = match kind {
        Kind::Whole | Kind::Limit => u64::MAX.to_string(),
        _ => "1e300".to_string(),
    };
    match range {
        Range::Any => vec!["0".into(), huge],
        Range::AtLeast(min) => vec![format!("{min}"), huge],
        Range::Above(min) => vec![format!("{}", min + 1e-9), huge],
        Range::Between(min, max) => vec![min.to_string(), max.to_string()],
        Range::Closed(min, max) => vec![format!("{min}"), format!("{max}")],
        Range::LeftOpen(min, max) => vec![format!("{}", min + 1e-9), format!("{max}")],
        Range::RightOpen(min, max) => vec![format!("{min}"), format!("{}", max - 1e-9)],
    }
}

#[test]
fn every_key_at_the_ends_of_its_range_runs_a_few_steps() {
    let truth = swarmex_grid::ascii::parse(
        "############\n#..........#\n#..#.......#\n#..#...##..#\n#......##..#\n#..........#\n\
         #.....#....#\n#..........#\n############\n",
    )
    .unwrap();
    let mut ran = 0;
    for spec in OPTIONS {
        if !matches!(
            spec.kind,
            Kind::Number | Kind::Whole | Kind::Limit | Kind::Length { .. }
        ) {
            continue;
        }
        // Keys that only size the run or read the map: the run set's, and the reading limits.
        if matches!(spec.group, Group::Run | Group::MapReading) {
            continue;
        }
        let strategies: Vec<StrategyKind> = match spec.strategies().as_slice() {
            [] => vec![StrategyKind::TANG_JARVIS],
            users => users
                .iter()
                .map(|s| StrategyKind::named(s.name).unwrap())
                .collect(),
        };
        for value in extremes(spec.range, spec.kind) {
            for &strategy in &strategies {
                let mut config = Config {
                    strategy,
                    robots: 3,
                    ..Config::default()
                };
                config.schedule.max_steps = Some(3);
                if let Err(e) = config.set(spec.key, &value) {
                    assert!(!e.to_string().is_empty());
                    continue;
                }
                let mut sim = match Simulation::new(truth.clone(), &config) {
                    Ok(sim) => sim,
                    Err(e) => {
                        assert!(!e.to_string().is_empty(), "{} = {value}", spec.key);
                        continue;
                    }
                };
                for _ in 0..3 {
                    sim.step();
                }
                ran += 1;
            }
        }
    }
    assert!(ran > 40, "only {ran} runs");
}
