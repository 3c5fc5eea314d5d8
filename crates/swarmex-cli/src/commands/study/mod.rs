//! What `reproduce`, `sweep` and `merge` share: running an experiment into a results folder, and writing
//! its summaries and charts (`charts`), and for families of generated maps the spread over instances and
//! the shape charts (`families`).

mod charts;
#[path = "families.rs"]
mod family_outputs;
mod sweep_charts;

use crate::input::{bad, read_text};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::{Mutex, OnceLock};
use std::time::Instant;
use swarmex_lab::families::{self, Family, SpreadRow};
use swarmex_lab::store::FolderLock;
use swarmex_lab::sweep::SweepPlan;
use swarmex_lab::sweep::{self, SweepError};
use swarmex_lab::{Experiment, RunRecord, Shard, StoreError, SummaryRow};

/// How far an experiment has got, on standard error: a bar on a terminal, else a line every 10 seconds
/// (`SWARMEX_PROGRESS_SECONDS` sets another interval) with the runs done, the time elapsed and an estimate
/// of what is left, for the logs of batch jobs. Runs are executed in an order that mixes maps and team
/// sizes (see `runner::execute`), so the estimate holds from the start.
struct Progress {
    bar: Option<ProgressBar>,
    name: String,
    total: usize,
    every: std::time::Duration,
    started: Instant,
    state: Mutex<(usize, Instant)>,
}

impl Progress {
    fn new(name: &str, total: usize) -> Progress {
        use std::io::IsTerminal;
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(total as u64);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} runs, {elapsed} elapsed, ~{eta} left",
                )
                .expect("a valid template"),
            );
            bar
        });
        let now = Instant::now();
        let seconds = std::env::var("SWARMEX_PROGRESS_SECONDS")
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|s| s.is_finite() && *s >= 0.0)
            .unwrap_or(10.0);
        Progress {
            bar,
            name: name.into(),
            total,
            every: std::time::Duration::from_secs_f64(seconds),
            started: now,
            state: Mutex::new((0, now)),
        }
    }

    fn one_done(&self) {
        if let Some(bar) = &self.bar {
            bar.inc(1);
            return;
        }
        let mut state = self.state.lock().expect("no panics while holding the lock");
        state.0 += 1;
        if state.1.elapsed() >= self.every && state.0 < self.total {
            state.1 = Instant::now();
            let elapsed = self.started.elapsed().as_secs_f64();
            let left = elapsed / state.0 as f64 * (self.total - state.0) as f64;
            eprintln!(
                "{}: {}/{} runs, {} elapsed, about {} left",
                self.name,
                state.0,
                self.total,
                clock(elapsed),
                clock(left)
            );
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Seconds as `1m05s` or `42s`.
fn clock(seconds: f64) -> String {
    let s = seconds.round() as u64;
    if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}

/// Options of every command that runs an experiment.
#[derive(clap::Args)]
pub struct RunArgs {
    /// The results folder [default: results/<experiment name>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads [default: one per core]. Results do not depend on it.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,
    /// Run only the K-th of N disjoint parts of the run set, e.g. --shard 2/8 (then `swarmex merge`).
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Set an option of every run, e.g. `--set sensor_range=7` (repeatable; not for swept keys). It is
    /// part of the experiment's identity, so give such a variant its own --out folder.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl RunArgs {
    /// Applies the `--set` overrides to an experiment.
    pub fn apply(&self, experiment: &mut Experiment) -> Result<()> {
        apply_sets(&self.set, experiment)
    }
}

/// Applies `--set KEY=VALUE` overrides to an experiment.
pub fn apply_sets(pairs: &[String], experiment: &mut Experiment) -> Result<()> {
    for pair in pairs {
        let (key, value) = pair
            .split_once('=')
            .ok_or_else(|| bad(format!("--set {pair}: expected KEY=VALUE")))?;
        experiment
            .set(key.trim(), value.trim())
            .map_err(|e| bad(format!("--set {pair}: {e}")))?;
    }
    Ok(())
}

/// Reads an experiment file (exit 2 naming the file on a bad one).
pub fn read_experiment(path: &Path) -> Result<Experiment> {
    let text = read_text(path, "experiment file")?;
    Experiment::from_toml(&text)
        .map_err(|e| bad(format!("experiment file {}: {e}", path.display())))
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    Shard::parse(s)
}

/// Store errors are about the user's folders (exit 2), except plain I/O failures (exit 1).
fn store_error(e: StoreError) -> anyhow::Error {
    match e {
        StoreError::Io { .. } => anyhow::Error::new(e),
        other => bad(other),
    }
}

/// Runs what `experiment` still lacks in its results folder, then rewrites runs.csv sorted and writes the
/// summaries and charts; returns the folder, its rows and its lock (held while the caller writes). `base` is the folder that relative map paths are relative to, and `file` the
/// experiment file, which errors about its maps name.
pub fn run(
    experiment: &mut Experiment,
    base: &Path,
    file: Option<&Path>,
    args: &RunArgs,
) -> Result<(PathBuf, Vec<RunRecord>, FolderLock)> {
    args.apply(experiment)?;
    let experiment = &*experiment;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("results").join(&experiment.name));
    let threads = args
        .threads
        .map(|t| t as usize)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let progress: OnceLock<Progress> = OnceLock::new();
    let announce = |total: usize, existing: usize| {
        eprintln!(
            "{}: {} runs{}, {} already in {}, {} to go",
            experiment.name,
            total,
            args.shard
                .map(|s| format!(" in shard {s}"))
                .unwrap_or_default(),
            existing,
            dir.display(),
            total - existing
        );
        let _ = progress.set(Progress::new(&experiment.name, total - existing));
    };
    let stop = AtomicBool::new(false);
    let plan = SweepPlan {
        shard: args.shard,
        threads,
        stop: &stop,
    };
    let outcome = sweep::run(experiment, base, &dir, plan, announce, || {
        if let Some(p) = progress.get() {
            p.one_done();
        }
    });
    if let Some(p) = progress.get() {
        p.finish();
    }
    let done = outcome.map_err(|e| match e {
        // A bad map leaves nothing behind: maps load before the folder is touched.
        SweepError::Map(e) => match file {
            Some(f) => bad(format!("experiment file {}: {e}", f.display())),
            None => bad(e),
        },
        SweepError::Store(e) => store_error(e),
        SweepError::Run(e) => bad(e),
        e @ SweepError::Chunk(_) => bad(e),
        e @ SweepError::Interrupted { .. } => anyhow::Error::new(e),
    })?;
    if done.ran > 0 {
        eprintln!(
            "ran {} runs in {:.2} s on {threads} threads: {:.2} ms per run; {}",
            done.ran,
            done.seconds,
            1e3 * done.stages.total().as_secs_f64() / done.ran as f64,
            done.stages.shares()
        );
    }
    // Under `check = true` a broken rule is a failure of the command, named by its first run.
    let failed: Vec<&RunRecord> = done
        .records
        .iter()
        .filter(|r| r.reason == "check-failed")
        .collect();
    if let Some(first) = failed.first() {
        anyhow::bail!(
            "{} of {} runs broke a rule of SPEC under check = true (reason check-failed in {}); the              first: {} with {} robots, strategy {}, seed {}, start_seed {} (swarmex run with that              configuration and --set check=true names the rule and the step)",
            failed.len(),
            done.records.len(),
            dir.join("runs.csv").display(),
            first.environment,
            first.robots,
            first.strategy,
            first.seed,
            first.start_seed
        );
    }
    Ok((dir, done.records, done.lock))
}

/// What an experiment's summaries hold: a row per map, group and team size, and the spread over the
/// instances of each family of generated maps.
pub struct Summaries {
    /// The summary rows.
    pub rows: Vec<SummaryRow>,
    /// The families' spread rows (one instance per family counts too).
    pub spread: Vec<SpreadRow>,
    /// The families of several instances, whose maps are reported as one.
    pub families: Vec<Family>,
}

/// Writes summary.csv, summary.md, the efficiency, comparison and coverage charts, and for families of
/// generated maps the spread over instances and the shape charts, into `dir`. `beside` is the spread of
/// another experiment's families, whose bands the charts of this experiment's shipped maps show.
pub fn write_outputs(
    dir: &Path,
    experiment: &Experiment,
    records: &[RunRecord],
    beside: &[SpreadRow],
) -> Result<Summaries> {
    let rows = swarmex_lab::store::write_summaries(dir, experiment, records)?;
    let all = families::families(&experiment.maps);
    let spread = families::spread(&all, &rows);
    let several: Vec<Family> = all.iter().filter(|f| f.maps.len() >= 2).cloned().collect();
    let grouped: HashSet<String> = several.iter().flat_map(|f| f.maps.clone()).collect();
    let bands: Vec<&SpreadRow> = spread.iter().chain(beside).collect();
    let several_refs: Vec<&Family> = several.iter().collect();
    charts::write_efficiency(dir, experiment, &rows, &several_refs, &bands, &grouped)?;
    if experiment.strategies.len() > 1 {
        charts::write_comparison(dir, experiment, &rows, &grouped)?;
    }
    charts::write_coverage(dir, experiment, records, &grouped)?;
    sweep_charts::write(dir, experiment, &rows)?;
    family_outputs::write(dir, &all, &spread)?;
    Ok(Summaries {
        rows,
        spread,
        families: several,
    })
}

/// Names the files of a results folder, charts by pattern (`efficiency-*.svg/png (5)`), folders with a
/// slash (`instances/`).
pub fn outputs(dir: &Path) -> Result<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot list {}", dir.display()))?
        .filter_map(|e| e.ok())
        .map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            if e.path().is_dir() {
                format!("{name}/")
            } else {
                name
            }
        })
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    let mut files: Vec<String> = Vec::new();
    let mut charts: Vec<(String, usize)> = Vec::new();
    for name in names {
        let Some(stem) = name
            .strip_suffix(".svg")
            .or_else(|| name.strip_suffix(".png"))
        else {
            files.push(name);
            continue;
        };
        let kind = stem.split_once('-').map_or(stem, |(kind, _)| kind);
        let pattern = if kind == stem {
            format!("{kind}.svg/png")
        } else {
            format!("{kind}-*.svg/png")
        };
        match charts.iter_mut().find(|(p, _)| *p == pattern) {
            Some((_, count)) => *count += 1,
            None => charts.push((pattern, 1)),
        }
    }
    for (pattern, count) in charts {
        if pattern.contains('*') {
            files.push(format!("{pattern} ({})", count.div_ceil(2)));
        } else {
            files.push(pattern);
        }
    }
    Ok(files.join(", "))
}

/// Prints the summary on standard output: the comparison tables when the experiment has several
/// strategies, else one table per group; the maps of a family of several instances are printed as the
/// family's spread instead (each instance's table is in summary.md).
pub fn print_summary(experiment: &Experiment, summaries: &Summaries) {
    let grouped: HashSet<&String> = summaries.families.iter().flat_map(|f| &f.maps).collect();
    let rows: Vec<SummaryRow> = summaries
        .rows
        .iter()
        .filter(|r| !grouped.contains(&r.environment))
        .cloned()
        .collect();
    if !rows.is_empty() {
        if experiment.strategies.len() > 1 {
            print!(
                "{}",
                swarmex_lab::summary::compare_markdown(experiment, &rows)
            );
        } else {
            print!("{}", swarmex_lab::summary::to_markdown(experiment, &rows));
        }
    }
    let spread: Vec<SpreadRow> = summaries
        .spread
        .iter()
        .filter(|r| summaries.families.iter().any(|f| f.name == r.family))
        .cloned()
        .collect();
    if !spread.is_empty() {
        print!(
            "\n## Spread over instances\n{}",
            families::spread_markdown(&spread)
        );
    }
}
