//! The `swarmex` binary end to end, in one test crate: the commands that look at one run or map
//! (`commands`), the experiment commands (`experiments`), sweeps and merges killed and resumed (`crash`), real map files (`maps`), the stated limits and peak memory (`limits`), Explore-Bench's
//! experiment on its maps (`explore_bench`), the README's examples and tables (`readme`), and the viewer's
//! server over HTTP (`serve`).

mod commands;
mod common;
mod crash;
mod experiments;
mod explore_bench;
mod limits;
mod maps;
mod readme;
mod serve;
mod shards;
