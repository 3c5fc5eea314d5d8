//! `swarmex reproduce`: the paper's efficiency study, with SPEC 10's statements judged on it, and with
//! `--instances K` the spread over K generated instances of each environment.

use super::study::{self, RunArgs};
use crate::output::write_atomic;
use anyhow::Result;
use std::path::Path;
use swarmex_lab::families::{Spread, SpreadRow};
use swarmex_lab::paper::STATEMENTS;
use swarmex_lab::{Experiment, SummaryRow, PAPER_EXPERIMENT};
use swarmex_sim::envs::PaperEnv;

#[derive(clap::Args)]
pub struct Args {
    /// Trials per environment and team size (the paper ran 200).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..))]
    trials: u32,
    /// Also run K generated instances of each environment (seeds 1 to K, the generators' defaults) into
    /// <out>/instances, and report their spread beside the shipped maps (0: none).
    #[arg(long, value_name = "K", default_value_t = 0, value_parser = clap::value_parser!(u32).range(0..=1000))]
    instances: u32,
    /// Trials per instance and team size of the instance study.
    #[arg(long, value_name = "N", default_value_t = 50, value_parser = clap::value_parser!(u32).range(1..))]
    instance_trials: u32,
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
    let (dir, records) = study::run(&mut experiment, Path::new(""), None, &args.run)?;
    let instances = match args.instances {
        0 => None,
        k => Some(run_instances(&args, &experiment, &dir, k as usize)?),
    };
    let beside = instances.as_ref().map_or(&[][..], |i| &i.spread[..]);
    let summaries = study::write_outputs(&dir, &experiment, &records, beside)?;
    study::print_summary(&experiment, &summaries);
    let table = reference_table(&summaries.rows, instances.as_ref());
    println!("\n{table}");
    let mut written =
        "runs.csv, summary.csv, summary.md, reference.md, efficiency-*.svg/png".to_string();
    write_atomic(
        &dir.join("reference.md"),
        format!("# SPEC 10, judged\n\n{table}").as_bytes(),
    )?;
    if let Some(i) = &instances {
        let spread = spread_table(&summaries.rows, &i.spread);
        println!("{spread}");
        write_atomic(&dir.join("instances.md"), spread.as_bytes())?;
        written.push_str(&format!(
            ", instances.md, and the instance study in {}",
            dir.join("instances").display()
        ));
    }
    println!("\nwritten to {}: {written}", dir.display());
    Ok(())
}

/// What the instance study gives: every instance's summary rows and each family's spread.
struct Instances {
    rows: Vec<SummaryRow>,
    spread: Vec<SpreadRow>,
    count: usize,
}

/// Runs the instance study: the paper's experiment on K instances of each environment's generator.
fn run_instances(args: &Args, paper: &Experiment, dir: &Path, k: usize) -> Result<Instances> {
    let mut experiment = paper.clone();
    experiment.name = "paper-instances".into();
    experiment.description = format!(
        "{}, on {k} generated instances of each environment",
        paper.description
    );
    experiment.maps = paper
        .maps
        .iter()
        .flat_map(|env| (1..=k).map(move |seed| format!("{env}?seed={seed}")))
        .collect();
    experiment.trials = args.instance_trials as usize;
    let run = RunArgs {
        out: Some(dir.join("instances")),
        threads: args.run.threads,
        shard: args.run.shard,
        set: Vec::new(),
    };
    let (idir, records) = study::run(&mut experiment, Path::new(""), None, &run)?;
    let summaries = study::write_outputs(&idir, &experiment, &records, &[])?;
    Ok(Instances {
        rows: summaries.rows,
        spread: summaries.spread,
        count: k,
    })
}

/// The summary rows of one map.
fn of<'a>(rows: &'a [SummaryRow], map: &str) -> Vec<&'a SummaryRow> {
    rows.iter()
        .filter(|r| r.environment == map && r.values.is_empty())
        .collect()
}

/// SPEC 10's statements with the paper's words, the shipped maps' figures and whether each holds; with an
/// instance study, in how many instances each holds.
fn reference_table(rows: &[SummaryRow], instances: Option<&Instances>) -> String {
    let mut out =
        String::from("### The paper's statements (Tang & Jarvis 2003, section 6; SPEC 10)\n\n");
    out.push_str("| statement | paper | swarmex | holds |");
    if let Some(i) = instances {
        out.push_str(&format!(" holds in instances (of {}) |", i.count));
    }
    out.push('\n');
    out.push_str(if instances.is_some() {
        "|---|---:|---:|:---:|---:|\n"
    } else {
        "|---|---:|---:|:---:|\n"
    });
    let word = |h: Option<bool>| match h {
        Some(true) => "yes",
        Some(false) => "**no**",
        None => "n/a",
    };
    for s in &STATEMENTS {
        let (measured, holds) = s.judge(&of(rows, s.env.name()));
        out.push_str(&format!(
            "| {} | {} | {measured} | {} |",
            s.subject(),
            s.paper,
            word(holds)
        ));
        if let Some(i) = instances {
            let held = (1..=i.count)
                .filter(|seed| {
                    s.judge(&of(&i.rows, &format!("{}?seed={seed}", s.env)))
                        .1
                        .unwrap_or(false)
                })
                .count();
            out.push_str(&format!(" {held} |"));
        }
        out.push('\n');
    }
    // Time efficiency beside them, as the paper reports it, not judged.
    for env in [PaperEnv::Random, PaperEnv::Empty, PaperEnv::Chamber] {
        let times: Vec<f64> = of(rows, env.name())
            .iter()
            .filter(|r| (2..=7).contains(&r.robots))
            .filter_map(|r| r.time_efficiency.map(|e| 100.0 * e.mean))
            .collect();
        if let (Some(lo), Some(hi)) = (
            times.iter().copied().reduce(f64::min),
            times.iter().copied().reduce(f64::max),
        ) {
            let name = env.name();
            let name = name[..1].to_uppercase() + &name[1..];
            out.push_str(&format!(
                "| {name}, 2-7 robots, time efficiency (beside, not judged) | | {lo:.1}% to {hi:.1}% | |{}\n",
                if instances.is_some() { " |" } else { "" }
            ));
        }
    }
    out
}

/// Per environment and team size: the shipped instance's efficiencies beside its family's spread.
fn spread_table(rows: &[SummaryRow], spread: &[SpreadRow]) -> String {
    let mut out = String::from(
        "### The shipped maps inside their families\n\nThe shipped instance's mean (200 trials) beside the \
         family's: the mean of its instances' means and their 5th-95th percentile, in percent.\n",
    );
    let show = Spread::percent;
    let mean = |e: Option<swarmex_lab::summary::Estimate>| {
        e.map_or(String::new(), |e| format!("{:.1}", 100.0 * e.mean))
    };
    for env in PaperEnv::ALL {
        let family = env.builtin().recipe().family();
        out.push_str(&format!(
            "\n#### {env} (family `{family}`)\n\n| robots | time, shipped | time, family | energy, shipped | \
             energy, family |\n|---:|---:|---:|---:|---:|\n"
        ));
        for r in rows.iter().filter(|r| r.environment == env.name()) {
            let f = spread
                .iter()
                .find(|s| s.family == family && s.robots == r.robots && s.values == r.values);
            out.push_str(&format!(
                "| {} | {} | {} | {} | {} |\n",
                r.robots,
                mean(r.time_efficiency),
                show(f.and_then(|f| f.time)),
                mean(r.energy_efficiency),
                show(f.and_then(|f| f.energy)),
            ));
        }
    }
    out
}
