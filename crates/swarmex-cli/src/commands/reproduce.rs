//! `swarmex reproduce`: the paper's efficiency study, with SPEC 10's statements judged on it, and with
//! `--instances K` the spread over K generated instances of each environment.

use super::study::{self, RunArgs};
use crate::output::write_atomic;
use anyhow::Result;
use std::path::Path;
use swarmex_lab::families::{Spread, SpreadRow};
use swarmex_lab::paper::STATEMENTS;
use swarmex_lab::summary::Estimate;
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
    let (dir, records, _lock) = study::run(&mut experiment, Path::new(""), None, &args.run)?;
    let instances = match args.instances {
        0 => None,
        k => Some(run_instances(&args, &experiment, &dir, k as usize)?),
    };
    let beside = instances.as_ref().map_or(&[][..], |i| &i.spread[..]);
    let summaries = study::write_outputs(&dir, &experiment, &records, beside)?;
    study::print_summary(&experiment, &summaries);
    if let Some(shard) = args.run.shard {
        // A shard holds part of every team's trials: the statements are judged on the merged study.
        println!(
            "\nshard {shard}: the paper's statements are judged on the whole study, which `swarmex merge` \
             of the shards' folders writes (reference.md, efficiency.md)"
        );
    } else {
        write_paper_tables(&dir, &summaries.rows, instances.as_ref())?;
    }
    if let Some(i) = &instances {
        let spread = spread_table(&summaries.rows, &i.spread);
        println!("{spread}");
        write_atomic(&dir.join("instances.md"), spread.as_bytes())?;
    }
    println!("\nwritten to {}: {}", dir.display(), study::outputs(&dir)?);
    Ok(())
}

/// Judges SPEC 10's statements on the study's summary rows and writes them (printed too) into
/// `reference.md`, with the efficiency table into `efficiency.md`.
fn write_paper_tables(
    dir: &Path,
    rows: &[SummaryRow],
    instances: Option<&Instances>,
) -> Result<()> {
    let table = reference_table(rows, instances);
    println!("\n{table}");
    write_atomic(&dir.join("reference.md"), table.as_bytes())?;
    write_atomic(
        &dir.join("efficiency.md"),
        efficiency_table(rows).as_bytes(),
    )
}

/// Writes the paper's tables of a merged study, when the experiment merged is the paper's.
pub fn write_merged_paper_tables(
    dir: &Path,
    experiment: &Experiment,
    rows: &[SummaryRow],
) -> Result<()> {
    let paper = Experiment::from_toml(PAPER_EXPERIMENT).expect("the shipped experiment is valid");
    if paper.same_as(&experiment.identity_file()) {
        write_paper_tables(dir, rows, None)?;
    }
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
    let (idir, records, _ilock) = study::run(&mut experiment, Path::new(""), None, &run)?;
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

/// Per measure, a table with a line per team size (2 and more) and, per environment, the shipped
/// instance's mean beside its family's spread.
fn spread_table(rows: &[SummaryRow], spread: &[SpreadRow]) -> String {
    let mut out = String::from(
        "### The shipped maps inside their families\n\nThe shipped instance's mean (its trials) beside its \
         family's: the mean of the instances' means and, in brackets, their 5th-95th percentile, in percent.\n",
    );
    let mean = |e: Option<Estimate>| e.map_or(String::new(), |e| format!("{:.1}", 100.0 * e.mean));
    type Pick = fn(&SummaryRow) -> Option<Estimate>;
    type PickSpread = fn(&SpreadRow) -> Option<Spread>;
    let measures: [(&str, Pick, PickSpread); 2] = [
        ("Energy", |r| r.energy_efficiency, |s| s.energy),
        ("Time", |r| r.time_efficiency, |s| s.time),
    ];
    for (name, of_row, of_spread) in measures {
        out.push_str(&format!("\n#### {name} efficiency\n\n| robots |"));
        for env in PaperEnv::ALL {
            out.push_str(&format!(" {env} shipped | {env} family |"));
        }
        out.push_str("\n|---:|");
        out.push_str(&"---:|---:|".repeat(PaperEnv::ALL.len()));
        out.push('\n');
        for n in team_sizes(rows).into_iter().filter(|&n| n > 1) {
            out.push_str(&format!("| {n} |"));
            for env in PaperEnv::ALL {
                let family = env.builtin().recipe().family();
                let f = spread
                    .iter()
                    .find(|s| s.family == family && s.robots == n && s.values.is_empty());
                out.push_str(&format!(
                    " {} | {} |",
                    mean(shipped(rows, env, n).and_then(of_row)),
                    Spread::percent(f.and_then(of_spread))
                ));
            }
            out.push('\n');
        }
    }
    out
}

/// The team sizes of the rows, in increasing order.
fn team_sizes(rows: &[SummaryRow]) -> Vec<usize> {
    let mut sizes: Vec<usize> = rows.iter().map(|r| r.robots).collect();
    sizes.sort_unstable();
    sizes.dedup();
    sizes
}

/// The summary row of a shipped map at a team size.
fn shipped(rows: &[SummaryRow], env: PaperEnv, robots: usize) -> Option<&SummaryRow> {
    rows.iter()
        .find(|r| r.environment == env.name() && r.robots == robots && r.values.is_empty())
}

/// The efficiencies of the shipped maps in percent: a line per team size, time then energy per
/// environment.
fn efficiency_table(rows: &[SummaryRow]) -> String {
    let mut out = String::from("| robots |");
    for measure in ["time", "energy"] {
        for env in PaperEnv::ALL {
            out.push_str(&format!(" {env} {measure} |"));
        }
    }
    out.push_str("\n|---:|");
    out.push_str(&"---:|".repeat(2 * PaperEnv::ALL.len()));
    out.push('\n');
    let cell =
        |e: Option<Estimate>| e.map_or(" |".to_string(), |e| format!(" {:.0}% |", 100.0 * e.mean));
    for n in team_sizes(rows) {
        out.push_str(&format!("| {n} |"));
        for env in PaperEnv::ALL {
            out.push_str(&cell(shipped(rows, env, n).and_then(|r| r.time_efficiency)));
        }
        for env in PaperEnv::ALL {
            out.push_str(&cell(
                shipped(rows, env, n).and_then(|r| r.energy_efficiency),
            ));
        }
        out.push('\n');
    }
    out
}
