//! The `swarmex` binary end to end, in one test crate: the commands that look at one run or map
//! (`commands`), the experiment commands (`experiments`), real map files (`maps`), and the README's
//! examples and tables (`readme`).

mod commands;
mod common;
mod experiments;
mod maps;
mod readme;
