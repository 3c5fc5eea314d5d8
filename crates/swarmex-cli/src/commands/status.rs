//! `swarmex status`: how far each results folder (a shard's, or a whole sweep's) is, from its files
//! alone: its shard, the rows it holds of its runs, and, for the folders of one experiment, the whole.

use crate::input::bad;
use anyhow::Result;
use std::path::PathBuf;
use swarmex_lab::shards;
use swarmex_lab::StoreError;

#[derive(clap::Args)]
pub struct Args {
    /// Results folders, for instance the shards of a sweep (`results/paper-shard-*`).
    #[arg(value_name = "DIR", required = true)]
    dirs: Vec<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    let mut rows = Vec::new();
    for dir in &args.dirs {
        let (progress, experiment) = shards::progress(dir).map_err(|e| match e {
            StoreError::Io { .. } => anyhow::Error::new(e),
            other => bad(other),
        })?;
        rows.push((progress, experiment));
    }
    println!("| folder | experiment | shard | runs done | of | done |");
    println!("|---|---|---|---:|---:|---:|");
    for (p, _) in &rows {
        // A folder without a shard's marker does not say how many trials its sweep has.
        let (of, share) = match p.total {
            Some(t) => (t.to_string(), format!("{:.0}%", percent(p.done, t))),
            None => ("?".to_string(), "?".to_string()),
        };
        println!(
            "| {} | {} | {} | {} | {of} | {share} |",
            p.dir.display(),
            p.experiment,
            p.shard.map_or("whole".to_string(), |s| s.to_string()),
            p.done,
        );
    }
    // The folders of one experiment, shards of one count: the whole run set and the shards not given.
    let (first, experiment) = (&rows[0].0, &rows[0].1);
    let one = rows
        .iter()
        .all(|(_, e)| e.same_as(&experiment.identity_file()));
    let given: Vec<shards::Shard> = rows.iter().filter_map(|(p, _)| p.shard).collect();
    let absent = shards::absent(&given).filter(|_| given.len() == rows.len());
    if let (true, true, Some(absent)) = (one, rows.len() > 1, absent) {
        let n = given[0].count();
        let done: usize = rows.iter().map(|(p, _)| p.done).sum();
        let total = experiment.runs().len();
        println!(
            "\n{}: {done} of {total} runs ({:.0}%) in {} of {n} shards{}",
            first.experiment,
            percent(done, total),
            given.len(),
            if absent.is_empty() {
                String::new()
            } else {
                format!("; no folder given for shard {}", shards::listed(&absent))
            }
        );
    }
    Ok(())
}

fn percent(done: usize, total: usize) -> f64 {
    if total == 0 {
        100.0
    } else {
        100.0 * done as f64 / total as f64
    }
}
