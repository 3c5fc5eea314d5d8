//! `swarmex merge`: combine the results folders of shards of one experiment.

use super::study;
use crate::input::{bad, read_text};
use crate::output::write_atomic;
use anyhow::{Context, Result};
use std::path::PathBuf;
use swarmex_lab::shards;
use swarmex_lab::store::{self, IDENTITY_FILE};
use swarmex_lab::Experiment;

#[derive(clap::Args)]
pub struct Args {
    /// Results folders of one experiment (for instance one per shard).
    #[arg(value_name = "DIR", required = true)]
    dirs: Vec<PathBuf>,
    /// Where to write the merged results [default: the first DIR].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Merge even when the folders do not hold every run of the experiment (by default that is an
    /// error naming the shards that fall short).
    #[arg(long)]
    partial: bool,
}

pub fn run(args: Args) -> Result<()> {
    merge(&args.dirs, args.out, args.partial)
}

/// Merges the results folders `dirs` into `out` (the first by default), as `swarmex merge` does.
pub fn merge(dirs: &[PathBuf], out: Option<PathBuf>, partial: bool) -> Result<()> {
    let first = &dirs[0];
    let identity = read_text(&first.join(IDENTITY_FILE), "results identity")?;
    let experiment = Experiment::from_toml(&identity)
        .map_err(|e| bad(format!("{}: {e}", first.join(IDENTITY_FILE).display())))?;
    let records = store::merge(dirs, &experiment).map_err(|e| match e {
        store::StoreError::Io { .. } => anyhow::Error::new(e),
        other => bad(other),
    })?;
    if !partial {
        shards::check_cover(dirs, &experiment, &records).map_err(|e| match e {
            store::StoreError::Io { .. } => anyhow::Error::new(e),
            other => bad(other),
        })?;
    }
    let out = out.unwrap_or_else(|| first.clone());
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let _lock = store::FolderLock::take(&out).map_err(|e| match e {
        store::StoreError::Io { .. } => anyhow::Error::new(e),
        other => bad(other),
    })?;
    match std::fs::read_to_string(out.join(IDENTITY_FILE)) {
        Ok(existing) if !experiment.same_as(&existing) => {
            return Err(bad(store::StoreError::Different { dir: out }));
        }
        Ok(_) => {}
        Err(_) => write_atomic(&out.join(IDENTITY_FILE), identity.as_bytes())?,
    }
    store::write_sorted(&out, &experiment, &records).map_err(anyhow::Error::new)?;
    // The folder now holds more than one shard.
    shards::unmark(&out).map_err(anyhow::Error::new)?;
    let summaries = study::write_outputs(&out, &experiment, &records, &[])?;
    study::print_summary(&experiment, &summaries);
    super::reproduce::write_merged_paper_tables(&out, &experiment, &summaries.rows)?;
    println!(
        "\nmerged {} runs from {} folders into {}",
        records.len(),
        dirs.len(),
        out.display()
    );
    Ok(())
}
