//! `swarmex reproduce`: the paper's efficiency study, next to the paper's reference points.

use super::study::{self, RunArgs};
use anyhow::Result;
use std::path::Path;
use swarmex_lab::summary::Estimate;
use swarmex_lab::{Experiment, SummaryRow, PAPER_EXPERIMENT};

#[derive(clap::Args)]
pub struct Args {
    /// Trials per environment and team size (the paper ran 200).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..))]
    trials: u32,
    #[command(flatten)]
    run: RunArgs,
}

pub fn run(mut args: Args) -> Result<()> {
    let mut experiment =
        Experiment::from_toml(PAPER_EXPERIMENT).expect("the shipped experiment is valid");
    experiment.trials = args.trials as usize;
    if args.run.out.is_none() {
        args.run.out = Some(Path::new("results").join("paper"));
    }
    let (dir, records) = study::run(&mut experiment, Path::new(""), &args.run)?;
    let rows = study::write_outputs(&dir, &experiment, &records)?;
    study::print_summary(&experiment, &rows);
    print_reference_points(&rows);
    println!("\nwritten to {}: runs.csv, summary.csv, summary.md, efficiency-*.svg/png, efficiency.svg/png", dir.display());
    Ok(())
}

/// The paper's stated reference points (SPEC 9) beside what this run measured.
fn print_reference_points(rows: &[SummaryRow]) {
    let find = |env: &str, n: usize| rows.iter().find(|r| r.environment == env && r.robots == n);
    let show = |e: Option<Estimate>| match e {
        Some(e) if e.ci95.is_finite() => format!("{:.1}% ± {:.1}", 100.0 * e.mean, 100.0 * e.ci95),
        Some(e) => format!("{:.1}%", 100.0 * e.mean),
        None => "n/a".into(),
    };
    let range = |env: &str, below: usize, f: &dyn Fn(&SummaryRow) -> Option<Estimate>| {
        let values: Vec<f64> = rows
            .iter()
            .filter(|r| r.environment == env && r.robots > 1 && r.robots < below)
            .filter_map(|r| f(r).map(|e| 100.0 * e.mean))
            .collect();
        match (
            values.iter().cloned().reduce(f64::min),
            values.iter().cloned().reduce(f64::max),
        ) {
            (Some(lo), Some(hi)) => format!("{lo:.1}% to {hi:.1}%"),
            _ => "n/a".into(),
        }
    };
    println!("\n### The paper's reference points (Tang & Jarvis 2003, section 6)\n");
    println!("| reference point | paper | swarmex |");
    println!("|---|---:|---:|");
    let random4 = find("random", 4);
    println!(
        "| Random, 4 robots, time efficiency | 95% | {} |",
        show(random4.and_then(|r| r.time_efficiency))
    );
    println!(
        "| Random, 4 robots, energy efficiency | 103% | {} |",
        show(random4.and_then(|r| r.energy_efficiency))
    );
    for env in ["random", "empty", "chamber"] {
        println!(
            "| {env}, 2-7 robots, time efficiency | over 90% | {} |",
            range(env, 8, &|r| r.time_efficiency)
        );
        println!(
            "| {env}, 2-7 robots, energy efficiency | over 90% | {} |",
            range(env, 8, &|r| r.energy_efficiency)
        );
    }
    println!(
        "| maze, 2-4 robots, energy efficiency | about 80% | {} |",
        range("maze", 5, &|r| r.energy_efficiency)
    );
}
