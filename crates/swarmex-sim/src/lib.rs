//! The swarmex simulator: a swarm exploring an unknown grid (see `SPEC.md` of the project for the model).
//!
//! - [`Simulation`] owns a [`World`] (plain data: ground truth, the shared map, robots, clock) and runs the
//!   step pipeline: plan, resolve, move, charge, sense, check.
//! - [`strategy`] holds the [`Strategy`] trait and the strategies, [`TangJarvis`] first.
//! - [`Config`] is the one configuration struct, [`envs`] the paper's four maps, [`snapshot`] the JSON
//!   planning moments of `swarmex plan`.
//!
//! ```
//! use swarmex_sim::{envs::PaperEnv, Config, Simulation};
//! let config = Config { robots: 3, ..Config::default() };
//! let report = Simulation::new(PaperEnv::Empty.shipped(), &config).unwrap().run();
//! assert!(report.complete);
//! ```

pub mod config;
pub mod envs;
pub mod goal;
pub mod motion;
pub mod sensor;
mod sim;
pub mod snapshot;
pub mod start;
pub mod strategy;
mod streams;
pub mod suggest;
mod world;

pub use config::{
    Cells, Config, ConfigError, Criterion, Kernel, Length, RunConfig, Selection, StartMode,
    StrategyKind, TangJarvisConfig, WaterRule,
};
pub use sim::{End, Report, RobotReport, SimError, Simulation, StageTimes};
pub use strategy::{Plan, Strategy, TangJarvis, TeamView};
pub use streams::{rng_for, Stream};
pub use world::{Coverage, RobotStats, World};
