//! The simulator as a whole, in one test crate: the model's rules at every step (`invariants`), the
//! planner against the literal reading of SPEC 5 (`planner`), the figures' maps against the planner's
//! kernels (`explain`), the competitor strategies (`strategies`), and the recorded default runs
//! (`golden`), own maps, links and failures (`comm`), sight, ageing records, lossy and narrow links and
//! the base station (`links`), Explore-Bench's options (`ebench`), and
//! checking every step (`check`).

mod check;
mod comm;
mod ebench;
mod explain;
mod extremes;
mod golden;
mod invariants;
mod links;
mod planner;
mod sensors;
mod strategies;
mod teams;
mod threads;

/// The default configuration with each `(key, value)` set as `--set KEY=VALUE` sets it.
pub fn config(pairs: &[(&str, &str)]) -> swarmex_sim::Config {
    let mut config = swarmex_sim::Config::default();
    for (key, value) in pairs {
        config.set(key, value).unwrap();
    }
    config
}
