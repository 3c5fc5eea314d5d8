//! The swarmex simulator: a swarm exploring an unknown grid (see `SPEC.md` of the project for the model).
//!
//! - [`Simulation`] owns a [`World`] (plain data: ground truth, the shared map, robots, clock) and runs the
//!   step pipeline: plan, resolve, move, charge, sense, check.
//! - [`strategy`] holds the [`Strategy`] trait and the strategies, [`TangJarvis`] first.
//! - [`Config`] is a run's configuration, in sections with flat keys (TOML, JSON, `--set`);
//!   [`Config::resolve`] makes it the run's settings ([`RunConfig`], every length in cells), which the
//!   simulator and the strategies take.
//! - [`envs`] holds the paper's four environments and their generators, [`snapshot`] the JSON planning
//!   moments of `swarmex plan`.
//!
//! ```
//! use swarmex_sim::{envs::PaperEnv, Config, Simulation};
//! let config = Config { robots: 3, ..Config::default() };
//! let report = Simulation::new(PaperEnv::Empty.shipped(), &config).unwrap().run();
//! assert!(report.complete);
//! ```
//!
//! A run step by step, on a map of one's own, with the strategy's plans and the world in between:
//!
//! ```
//! use swarmex_grid::ascii;
//! use swarmex_sim::{Config, Simulation, StartMode};
//! let truth = ascii::parse("##########\n#........#\n#.####...#\n#........#\n##########\n").unwrap();
//! let config = Config {
//!     robots: 2,
//!     start: swarmex_sim::config::StartConfig { mode: StartMode::Uniform, ..Default::default() },
//!     ..Config::default()
//! };
//! let mut sim = Simulation::new(truth, &config).unwrap();
//! let unknown = |sim: &Simulation| sim.world().known.cells().iter().filter(|k| k.is_unknown()).count();
//! let before = unknown(&sim);
//! while sim.step().is_none() {
//!     // Each robot's plan of this step: its target cell and the path there.
//!     assert_eq!(sim.plans().len(), 2);
//! }
//! assert!(unknown(&sim) < before);
//! let report = sim.report();
//! assert!(report.complete);
//! assert_eq!(report.steps, sim.world().steps);
//! ```

#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod audit;
pub mod comm;
pub mod config;
pub mod course;
mod detour;
mod end;
pub mod envs;
mod footprint;
pub mod goal;
pub mod motion;
mod paths;
mod pipeline;
mod planning;
mod report;
pub mod sensor;
mod sim;
pub mod snapshot;
pub mod start;
pub mod strategy;
mod streams;
pub mod suggest;
pub mod window;
mod world;

pub use audit::Violation;
pub use config::{
    Cells, Config, ConfigError, Criterion, Kernel, Length, RunConfig, Selection, StartMode,
    StrategyKind, TangJarvisConfig, WaterRule,
};
pub use course::Courses;
pub use end::End;
pub use report::{BaseKnows, CommReport, Report, RobotReport, Seconds};
pub use sim::{SimError, Simulation, StageTimes};
pub use strategy::{Plan, Strategy, TangJarvis, TeamView};
pub use streams::{rng_for, Stream};
pub use world::{Coverage, RobotStats, World};
