//! The `swarmex` binary end to end, in one test crate: the commands that look at one run or map
//! (`commands`), the experiment commands (`experiments`), and real map files (`maps`).

mod commands;
mod common;
mod experiments;
mod maps;
