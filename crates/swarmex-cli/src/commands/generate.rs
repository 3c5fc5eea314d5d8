//! `swarmex generate`: one of the paper's environments, freshly generated.

use crate::output::write_atomic;
use anyhow::Result;
use std::io::Write;
use std::path::PathBuf;
use swarmex_grid::ascii;
use swarmex_sim::envs::{PaperEnv, PAPER_SEED, PAPER_SIDE};

#[derive(clap::Args)]
pub struct Args {
    /// The environment: maze, random, empty or chamber.
    #[arg(value_parser = clap::value_parser!(PaperEnvArg))]
    env: PaperEnvArg,
    /// Generator seed (the shipped maps use 2003).
    #[arg(long, default_value_t = PAPER_SEED)]
    seed: u64,
    /// Width in cells, border included (at least 8).
    #[arg(long, default_value_t = PAPER_SIDE)]
    width: usize,
    /// Height in cells, border included (at least 8).
    #[arg(long, default_value_t = PAPER_SIDE)]
    height: usize,
    /// Write the map to this file instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
}

#[derive(Clone)]
struct PaperEnvArg(PaperEnv);

impl std::str::FromStr for PaperEnvArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        s.parse().map(PaperEnvArg)
    }
}

pub fn run(args: Args) -> Result<()> {
    if args.width > 4096 || args.height > 4096 {
        return Err(crate::input::bad(format!(
            "--width {} --height {}: expected at most 4096 each",
            args.width, args.height
        )));
    }
    let text = ascii::to_string(&args.env.0.generate(args.width, args.height, args.seed));
    match args.output {
        Some(path) => write_atomic(&path, text.as_bytes()),
        None => Ok(std::io::stdout().write_all(text.as_bytes())?),
    }
}
