//! `--config` TOML, then `--set KEY=VALUE` lines, then resolving against a map: every step refuses
//! with a message or gives a configuration that writes back to TOML and reads again the same; and a
//! configuration that resolves runs a few steps on a small map (whatever its values, in bounded time
//! and memory: libFuzzer's limits in `fuzz/run` catch a table that grows with a value).
#![no_main]
use libfuzzer_sys::fuzz_target;
use swarmex_fuzz::{check_message, split};
use swarmex_sim::Config;

fuzz_target!(|data: &[u8]| {
    let (file, sets) = split(data);
    let (Ok(file), Ok(sets)) = (std::str::from_utf8(file), std::str::from_utf8(sets)) else {
        return;
    };
    let mut config = match Config::from_toml(file) {
        Ok(c) => c,
        Err(e) => return check_message(&e.to_string()),
    };
    for pair in sets.lines() {
        if let Err(e) = config.set_pair(pair) {
            return check_message(&e.to_string());
        }
    }
    let written = toml::to_string(&config).expect("a configuration writes as TOML");
    let again = Config::from_toml(&written)
        .unwrap_or_else(|e| panic!("the written configuration does not read: {e}\n{written}"));
    assert_eq!(again, config, "changed in a round trip:\n{written}");
    for (cells, resolution) in [(2500, None), (1 << 20, Some(0.05))] {
        if let Err(e) = config.resolve(cells, resolution) {
            check_message(&e.to_string());
        }
    }
    let truth = swarmex_grid::Grid::new(16, 12, swarmex_grid::Terrain::Free);
    let mut config = config;
    config.robots = config.robots.min(8);
    config.schedule.max_steps = Some(3);
    match swarmex_sim::Simulation::new(truth, &config) {
        Ok(mut sim) => {
            for _ in 0..3 {
                sim.step();
            }
        }
        Err(e) => check_message(&e.to_string()),
    }
});
