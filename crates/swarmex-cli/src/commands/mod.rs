//! One module per subcommand; `study` holds what the experiment commands share.

pub mod bench;
pub mod compare;
pub mod figures;
pub mod generate;
pub mod maps;
pub mod merge;
pub mod plan;
pub mod reproduce;
pub mod run;
mod study;
pub mod sweep;
