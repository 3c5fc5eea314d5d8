//! `swarmex merge`: combine the results folders of shards of one experiment.

use super::study;
use crate::input::{bad, read_text};
use crate::output::write_atomic;
use anyhow::{Context, Result};
use std::path::PathBuf;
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
}

pub fn run(args: Args) -> Result<()> {
    let first = &args.dirs[0];
    let identity = read_text(&first.join(IDENTITY_FILE), "results identity")?;
    let experiment = Experiment::from_toml(&identity)
        .map_err(|e| bad(format!("{}: {e}", first.join(IDENTITY_FILE).display())))?;
    let records = store::merge(&args.dirs, &experiment).map_err(|e| match e {
        store::StoreError::Io { .. } => anyhow::Error::new(e),
        other => bad(other),
    })?;
    let out = args.out.unwrap_or_else(|| first.clone());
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
    let summaries = study::write_outputs(&out, &experiment, &records, &[])?;
    study::print_summary(&experiment, &summaries);
    super::reproduce::write_merged_paper_tables(&out, &experiment, &summaries.rows)?;
    println!(
        "\nmerged {} runs from {} folders into {}",
        records.len(),
        args.dirs.len(),
        out.display()
    );
    Ok(())
}
