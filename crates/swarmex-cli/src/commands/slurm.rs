//! `swarmex slurm`: an experiment as a Slurm job array. Writes the job script (array task K runs shard
//! K/N into `OUT-shard-K`, as `scripts/slurm/sweep.sbatch` does), submits it with `sbatch`, and with
//! `--wait` merges the shards into `OUT` once the array has ended.

use super::{merge, study};
use crate::input::bad;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;
use swarmex_lab::shards;

#[derive(clap::Args)]
pub struct Args {
    /// The experiment file.
    #[arg(value_name = "EXPERIMENT.toml")]
    experiment: PathBuf,
    /// Array tasks: the run set is cut into this many shards, one a task.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    tasks: u32,
    /// CPUs a task asks for; its sweep runs on that many threads.
    #[arg(long, value_name = "C", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1024))]
    cpus_per_task: u32,
    /// Each task's time limit, as Slurm reads it (`MM`, `HH:MM:SS`, `D-HH:MM`).
    #[arg(long, value_name = "LIMIT", value_parser = parse_time)]
    time: Option<String>,
    /// The partition to submit to.
    #[arg(long, value_name = "NAME", value_parser = parse_name)]
    partition: Option<String>,
    /// The account to charge.
    #[arg(long, value_name = "NAME", value_parser = parse_name)]
    account: Option<String>,
    /// The merged results folder; task K writes OUT-shard-K [default: results/<experiment name>].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Override the file's number of trials.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    trials: Option<u32>,
    /// Set an option of every run (repeatable), as `sweep --set` does.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Where to write the job script [default: OUT.sbatch].
    #[arg(long, value_name = "FILE")]
    script: Option<PathBuf>,
    /// Write the script only.
    #[arg(long, conflicts_with = "wait")]
    no_submit: bool,
    /// Wait for the array to end (asking squeue each second), then merge the shards into OUT.
    #[arg(long)]
    wait: bool,
}

/// What a job script runs: the experiment, where, in how many shards, with which options.
struct Job {
    name: String,
    swarmex: PathBuf,
    experiment: PathBuf,
    out: PathBuf,
    tasks: u32,
    cpus: u32,
    time: Option<String>,
    partition: Option<String>,
    account: Option<String>,
    /// Options of every task's sweep (`--trials`, `--set`).
    options: Vec<String>,
}

pub fn run(args: Args) -> Result<()> {
    let mut experiment = study::read_experiment(&args.experiment)?;
    let mut options = Vec::new();
    if let Some(t) = args.trials {
        experiment.trials = t as usize;
        options.extend(["--trials".to_string(), t.to_string()]);
    }
    study::apply_sets(&args.set, &mut experiment)?;
    for pair in &args.set {
        options.extend(["--set".to_string(), pair.clone()]);
    }
    let runs = experiment.runs().len();
    if args.tasks as usize > runs {
        return Err(bad(format!(
            "--tasks {}: the experiment has {runs} runs, so at most {runs} tasks have work",
            args.tasks
        )));
    }
    let cwd = std::env::current_dir().context("the current folder")?;
    let absolute = |p: &Path| {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            cwd.join(p)
        }
    };
    let out = absolute(
        &args
            .out
            .clone()
            .unwrap_or_else(|| Path::new("results").join(&experiment.name)),
    );
    let job = Job {
        name: experiment.name.clone(),
        swarmex: std::env::current_exe().context("the swarmex binary's path")?,
        experiment: absolute(&args.experiment),
        out: out.clone(),
        tasks: args.tasks,
        cpus: args.cpus_per_task,
        time: args.time.clone(),
        partition: args.partition.clone(),
        account: args.account.clone(),
        options,
    };
    let script = absolute(&args.script.clone().unwrap_or_else(|| {
        let mut name = out.clone().into_os_string();
        name.push(".sbatch");
        PathBuf::from(name)
    }));
    if let Some(parent) = script.parent() {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
    }
    crate::output::write_atomic(&script, job.script().as_bytes())?;
    println!(
        "wrote {} ({} tasks of {} CPUs, {runs} runs)",
        script.display(),
        job.tasks,
        job.cpus
    );
    if args.no_submit {
        println!("submit it with: sbatch {}", script.display());
        return Ok(());
    }
    let mut sbatch = Command::new("sbatch");
    sbatch.arg("--parsable").arg(&script);
    let shard_dirs: Vec<PathBuf> = (1..=job.tasks).map(|k| job.shard_dir(k)).collect();
    let ran = sbatch.output().map_err(|e| {
        bad(format!(
            "sbatch: {e} (is Slurm installed here? --no-submit writes the script only)"
        ))
    })?;
    // `--parsable` prints the job's number, then `;cluster` on a federation.
    let said = String::from_utf8_lossy(&ran.stdout).trim().to_string();
    let job = said.split(';').next().unwrap_or_default().to_string();
    if !ran.status.success() || job.is_empty() {
        return Err(bad(format!(
            "sbatch refused {}: {}",
            script.display(),
            String::from_utf8_lossy(&ran.stderr).trim()
        )));
    }
    if !args.wait {
        println!(
            "submitted job {job}; see how far it is: swarmex status {}-shard-*; then swarmex merge \
             {}-shard-* --out {}",
            out.display(),
            out.display(),
            out.display()
        );
        return Ok(());
    }
    println!("submitted job {job}; waiting for its {} tasks", args.tasks);
    wait_for_job(&job)?;
    // The array has ended: merge when every shard is whole.
    let mut short = Vec::new();
    for dir in &shard_dirs {
        match shards::progress(dir) {
            Ok((p, _)) if Some(p.done) == p.total => {}
            Ok((p, _)) => short.push(format!(
                "{} has {} of {} runs",
                dir.display(),
                p.done,
                p.total.unwrap_or(0)
            )),
            Err(_) => short.push(format!("{} has no results", dir.display())),
        }
    }
    if !short.is_empty() {
        anyhow::bail!(
            "job {job} ended with shards unfinished ({}); the tasks' logs are {}-%j_K.out; submit \
             those tasks again (sbatch --array=K {}) and they resume",
            short.join("; "),
            out.display(),
            script.display()
        );
    }
    merge::merge(&shard_dirs, Some(out), false)
}

impl Job {
    /// The folder of task `k`.
    fn shard_dir(&self, k: u32) -> PathBuf {
        let mut name = self.out.clone().into_os_string();
        name.push(format!("-shard-{k}"));
        PathBuf::from(name)
    }

    /// The job script.
    fn script(&self) -> String {
        let q = |p: &Path| quote(&p.to_string_lossy());
        let mut s = String::from("#!/bin/bash\n");
        s += &format!(
            "# Written by `swarmex slurm`: {} in {} shards, task K into {}-shard-K. Submit a task again\n\
             # (sbatch --array=K this-file) and it resumes its shard.\n",
            self.name,
            self.tasks,
            self.out.display()
        );
        s += &format!("#SBATCH --job-name=swarmex-{}\n", self.name);
        s += &format!("#SBATCH --array=1-{}\n", self.tasks);
        s += &format!("#SBATCH --cpus-per-task={}\n", self.cpus);
        s += &format!("#SBATCH --output={}-%A_%a.out\n", self.out.display());
        for (key, value) in [
            ("time", &self.time),
            ("partition", &self.partition),
            ("account", &self.account),
        ] {
            if let Some(v) = value {
                s += &format!("#SBATCH --{key}={v}\n");
            }
        }
        s += "set -euo pipefail\n";
        s += &format!("EXPERIMENT={}\n", q(&self.experiment));
        s += &format!("OUT={}\n", q(&self.out));
        s += &format!("SHARDS={}\n", self.tasks);
        let options: String = self
            .options
            .iter()
            .map(|o| format!(" {}", quote(o)))
            .collect();
        s += &format!("{} sweep \"$EXPERIMENT\"{options} \\\n", q(&self.swarmex));
        s += "    --shard \"${SLURM_ARRAY_TASK_ID}/${SHARDS}\" \\\n";
        s += "    --threads \"${SLURM_CPUS_PER_TASK:-1}\" \\\n";
        s += "    --out \"${OUT}-shard-${SLURM_ARRAY_TASK_ID}\"\n";
        s
    }
}

/// Waits until Slurm no longer lists job `job` (every array task ended), asking `squeue` each second:
/// sooner than `sbatch --wait`, whose polls grow to half a minute apart.
fn wait_for_job(job: &str) -> Result<()> {
    loop {
        let listed = Command::new("squeue")
            .args(["-h", "-j", job, "-o", "%i"])
            .output()
            .map_err(|e| bad(format!("squeue: {e} (needed to wait for job {job})")))?;
        // squeue fails for a job it no longer knows: ended.
        if !listed.status.success() || listed.stdout.iter().all(u8::is_ascii_whitespace) {
            return Ok(());
        }
        std::thread::sleep(std::time::Duration::from_secs(1));
    }
}

/// `text` quoted for the shell, in single quotes.
fn quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

/// A time limit as Slurm reads it: digits with `:` and one `-` (days), e.g. `90`, `2:00:00`, `1-12`.
fn parse_time(s: &str) -> Result<String, String> {
    let ok = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_digit() || c == ':' || c == '-')
        && s.matches('-').count() <= 1
        && s.matches(':').count() <= 2
        && s.chars().next().is_some_and(|c| c.is_ascii_digit())
        && s.chars().last().is_some_and(|c| c.is_ascii_digit());
    match ok {
        true => Ok(s.to_string()),
        false => Err(format!(
            "expected a Slurm time limit such as 90 (minutes), 2:00:00 or 1-12:00:00; got {s:?}"
        )),
    }
}

/// A partition or account name: letters, digits, `_`, `-` and `.`.
fn parse_name(s: &str) -> Result<String, String> {
    let ok = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    match ok {
        true => Ok(s.to_string()),
        false => Err(format!(
            "expected a name of letters, digits, '_', '-' and '.'; got {s:?}"
        )),
    }
}
