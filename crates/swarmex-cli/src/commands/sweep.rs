//! `swarmex sweep`: any experiment file.

use super::study::{self, RunArgs};
use crate::input::bad;
use anyhow::Result;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The experiment file (see experiments/*.toml and the README).
    #[arg(value_name = "EXPERIMENT.toml")]
    experiment: PathBuf,
    /// Override the file's number of trials.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    trials: Option<u32>,
    /// Read the experiment's map files (those given by a relative path) from this folder instead of
    /// the experiment file's, e.g. a checkout of maps swarmex does not ship.
    #[arg(long, value_name = "DIR")]
    maps_from: Option<PathBuf>,
    #[command(flatten)]
    run: RunArgs,
}

pub fn run(args: Args) -> Result<()> {
    let mut experiment = study::read_experiment(&args.experiment)?;
    if let Some(t) = args.trials {
        experiment.trials = t as usize;
    }
    let base = match &args.maps_from {
        Some(dir) if !dir.is_dir() => {
            return Err(bad(format!(
            "--maps-from {}: not a folder (give the folder that holds the experiment's map files)",
            dir.display()
        )))
        }
        Some(dir) => dir.clone(),
        None => args
            .experiment
            .parent()
            .map(PathBuf::from)
            .unwrap_or_default(),
    };
    let (dir, records, _lock) =
        study::run(&mut experiment, &base, Some(&args.experiment), &args.run)?;
    let summaries = study::write_outputs(&dir, &experiment, &records, &[])?;
    study::print_summary(&experiment, &summaries);
    println!("\nwritten to {}: {}", dir.display(), study::outputs(&dir)?);
    Ok(())
}
