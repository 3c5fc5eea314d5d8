//! Experiments with swarmex: sweeps over maps, strategies, option values, team sizes and trials.
//!
//! - [`experiment`]: experiment files and the run set they describe, with SPEC 9's seeding;
//! - [`document`]: the JSON document of one run;
//! - [`load`]: the map a configuration names, loaded as every front end loads it;
//! - [`prepare`]: a run's input made a simulation, and one moment planned, as every front end does it;
//! - [`trace`]: what a front end keeps of a run as it steps (coverage, trails, changed cells);
//! - [`step_log`]: a run step by step as JSON lines (`run --trace`);
//! - [`runner`]: running a set of runs in parallel;
//! - [`record`] and [`store`]: `runs.csv` rows and the results folder (resumable, crash-safe, mergeable);
//! - [`sweep`]: running an experiment into its results folder, resumable;
//! - [`chunks`]: a sweep through the caller's executor (Python's `concurrent.futures`, Dask): chunks out, rows back;
//! - [`shards`]: the shards of a run set, their folders' markers and progress, and whether folders cover it;
//! - [`summary`]: means, confidence intervals and efficiencies;
//! - [`paper`]: the paper's statements of SPEC 10, judged on a study's figures;
//! - [`families`]: the spread over instances of generated maps, and the shape of a parameter's effect;
//! - [`bench`](mod@bench): the workloads of `swarmex bench`.

#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod bench;
pub mod chunks;
pub mod crash;
pub mod document;
pub mod experiment;
pub mod families;
pub mod load;
pub mod paper;
pub mod prepare;
pub mod record;
pub mod runner;
pub mod shards;
pub mod step_log;
pub mod store;
pub mod summary;
pub mod sweep;
pub mod trace;

pub use experiment::{Experiment, ExperimentError, RunSpec};
pub use load::{load_map, LoadError, LoadedMap};
pub use prepare::{plan_once, prepare, PrepareError, PreparedRun};
pub use record::{RunKey, RunRecord};
pub use shards::Shard;
pub use store::{Store, StoreError};
pub use summary::{summarise, SummaryRow};
pub use trace::RunTrace;

/// The paper's experiment file (Tang & Jarvis 2003, section 6), which `swarmex reproduce` runs.
pub const PAPER_EXPERIMENT: &str = include_str!("../../../experiments/paper.toml");

/// The comparison of every strategy in the paper's environments, which `swarmex compare` runs.
pub const COMPARE_EXPERIMENT: &str = include_str!("../../../experiments/compare.toml");
