//! The simulator as a whole, in one test crate: the model's rules at every step (`invariants`), the
//! planner against the literal reading of SPEC 5 (`planner`), the figures' maps against the planner's
//! kernels (`explain`), the competitor strategies (`strategies`), and the recorded default runs
//! (`golden`).

mod explain;
mod golden;
mod invariants;
mod planner;
mod strategies;
