//! What `reproduce`, `sweep` and `merge` share: running an experiment into a results folder, and writing
//! its summaries and charts.

use crate::input::{bad, load_map, map_key};
use crate::output::write_atomic;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::collections::hash_map::Entry;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;
use swarmex_lab::store;
use swarmex_lab::{
    runner, summarise, Experiment, RunKey, RunRecord, RunSpec, Store, StoreError, SummaryRow,
};
use swarmex_render::charts::{self, Chart, Corner, Series};
use swarmex_sim::StageTimes;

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
    pub shard: Option<(usize, usize)>,
    /// Set an option of every run, e.g. `--set sensor_range=7` (repeatable; not for swept keys). It is
    /// part of the experiment's identity, so give such a variant its own --out folder.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl RunArgs {
    /// Applies the `--set` overrides to an experiment.
    pub fn apply(&self, experiment: &mut Experiment) -> Result<()> {
        for pair in &self.set {
            let (key, value) = pair
                .split_once('=')
                .ok_or_else(|| bad(format!("--set {pair}: expected KEY=VALUE")))?;
            experiment
                .set(key.trim(), value.trim())
                .map_err(|e| bad(format!("--set {pair}: {e}")))?;
        }
        Ok(())
    }
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let err = || format!("expected K/N with 1 <= K <= N, e.g. 2/8; got {s:?}");
    let (k, n) = s.split_once('/').ok_or_else(err)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| err())?,
        n.trim().parse().map_err(|_| err())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(err());
    }
    Ok((k, n))
}

/// Store errors are about the user's folders (exit 2), except plain I/O failures (exit 1).
fn store_error(e: StoreError) -> anyhow::Error {
    match e {
        StoreError::Io { .. } => anyhow::Error::new(e),
        other => bad(other),
    }
}

/// Runs what `experiment` still lacks in its results folder, then rewrites runs.csv sorted and writes the
/// summaries and charts. `base` is the folder that relative map paths are relative to.
pub fn run(
    experiment: &mut Experiment,
    base: &Path,
    args: &RunArgs,
) -> Result<(PathBuf, Vec<RunRecord>)> {
    args.apply(experiment)?;
    let experiment = &*experiment;
    // Each distinct map (a file and how it is read) is loaded once, before the results folder is
    // touched, so that a bad map leaves nothing behind.
    let mut index: HashMap<String, usize> = HashMap::new();
    let mut maps = Vec::new();
    for spec in &experiment.runs() {
        let key = map_key(&spec.config);
        if let Entry::Vacant(slot) = index.entry(key) {
            slot.insert(maps.len());
            maps.push(load_map(&spec.config, base)?.run_map());
        }
    }
    let map_of = |spec: &RunSpec| index[&map_key(&spec.config)];
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("results").join(&experiment.name));
    let (store, existing) = Store::open(&dir, experiment).map_err(store_error)?;
    let done: HashSet<_> = existing.iter().map(RunRecord::key).collect();
    let mut runs = experiment.runs();
    if let Some((k, n)) = args.shard {
        runs = swarmex_lab::shard(runs, k, n);
    }
    let total = runs.len();
    runs.retain(|spec| !done.contains(&RunKey::of(experiment, spec)));
    eprintln!(
        "{}: {} runs{}, {} already in {}, {} to go",
        experiment.name,
        total,
        args.shard
            .map(|(k, n)| format!(" in shard {k}/{n}"))
            .unwrap_or_default(),
        total - runs.len(),
        dir.display(),
        runs.len()
    );
    let threads = args
        .threads
        .map(|t| t as usize)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let bar = ProgressBar::new(runs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ~{eta} left")
            .expect("a valid template"),
    );
    let store = Mutex::new(store);
    let fresh = Mutex::new(Vec::with_capacity(runs.len()));
    let failure: Mutex<Option<StoreError>> = Mutex::new(None);
    let times = Mutex::new(StageTimes::default());
    let started = Instant::now();
    let result = runner::execute(
        experiment,
        &maps,
        map_of,
        &runs,
        threads,
        |record, spent| {
            *times.lock().expect("no panics") += spent;
            if let Err(e) = store
                .lock()
                .expect("no panics while holding the lock")
                .append(&record)
            {
                failure.lock().expect("no panics").get_or_insert(e);
            }
            fresh.lock().expect("no panics").push(record);
            bar.inc(1);
        },
    );
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    result.map_err(bad)?;
    if let Some(e) = failure.into_inner().expect("no panics") {
        return Err(store_error(e));
    }
    let mut records = existing;
    records.extend(fresh.into_inner().expect("no panics"));
    store::write_sorted(&dir, experiment, &records).map_err(store_error)?;
    if !runs.is_empty() {
        let spent = times.into_inner().expect("no panics");
        eprintln!(
            "ran {} runs in {seconds:.2} s on {threads} threads: {:.2} ms per run; {}",
            runs.len(),
            1e3 * spent.total().as_secs_f64() / runs.len() as f64,
            spent.shares()
        );
    }
    Ok((dir, records))
}

/// Writes summary.csv, summary.md and the efficiency charts into `dir`, and returns the summary rows.
pub fn write_outputs(
    dir: &Path,
    experiment: &Experiment,
    records: &[RunRecord],
) -> Result<Vec<SummaryRow>> {
    let rows = summarise(experiment, records);
    let write = |name: &str, bytes: &[u8]| write_atomic(&dir.join(name), bytes);
    write(
        "summary.csv",
        swarmex_lab::summary::to_csv(experiment, &rows).as_bytes(),
    )?;
    let md = format!(
        "# {}\n\n{}\n{}",
        experiment.name,
        experiment.description,
        swarmex_lab::summary::to_markdown(experiment, &rows)
    );
    write("summary.md", md.as_bytes())?;
    let mut combined_time = Vec::new();
    let mut combined_energy = Vec::new();
    for (m, map) in experiment.maps.iter().enumerate() {
        let mut series = Vec::new();
        let groups = groups_of(&rows, map);
        for (g, (label, points)) in groups.iter().enumerate() {
            let suffix = if label.is_empty() {
                String::new()
            } else {
                format!(" {label}")
            };
            let time: Vec<_> = points
                .iter()
                .filter_map(|r| pct(r.robots, r.time_efficiency))
                .collect();
            let energy: Vec<_> = points
                .iter()
                .filter_map(|r| pct(r.robots, r.energy_efficiency))
                .collect();
            let colour = 2 * g;
            series.push(Series {
                label: format!("time{suffix}"),
                colour,
                dashed: false,
                points: time.clone(),
            });
            series.push(Series {
                label: format!("energy{suffix}"),
                colour: colour + 1,
                dashed: true,
                points: energy.clone(),
            });
            let tag = if groups.len() > 1 {
                format!("{map}{suffix}")
            } else {
                map.clone()
            };
            let c = m * groups.len() + g;
            combined_time.push(Series {
                label: tag.clone(),
                colour: c,
                dashed: false,
                points: time,
            });
            combined_energy.push(Series {
                label: tag,
                colour: c,
                dashed: false,
                points: energy,
            });
        }
        let chart = Chart {
            title: format!("Efficiency in {map}"),
            x_label: "robots".into(),
            y_label: "efficiency (%)".into(),
            series,
            reference: Some((100.0, "100%".into())),
            legend: Some(Corner::LowerLeft),
            log_x: false,
            log_y: false,
        };
        let stem = file_stem(map);
        write_chart(dir, &format!("efficiency-{stem}"), &[chart], 1, (720, 480))?;
    }
    let panel = |title: &str, series: Vec<Series>| Chart {
        title: title.into(),
        x_label: "robots".into(),
        y_label: "efficiency (%)".into(),
        series,
        reference: Some((100.0, "100%".into())),
        legend: Some(Corner::LowerLeft),
        log_x: false,
        log_y: false,
    };
    let both = [
        panel("Time efficiency", combined_time),
        panel("Energy efficiency", combined_energy),
    ];
    write_chart(dir, "efficiency", &both, 2, (1280, 480))?;
    if experiment.strategies.len() > 1 {
        write_comparison(dir, experiment, &rows)?;
    }
    write_coverage(dir, experiment, records)?;
    Ok(rows)
}

/// Writes `coverage-<map>.svg/png`: the mean known fraction of R and B against steps. With one strategy,
/// one panel with a line per team size (and swept values); with several, a panel per team size with a
/// line per strategy, on a log step axis since their times differ by orders of magnitude.
fn write_coverage(dir: &Path, experiment: &Experiment, records: &[RunRecord]) -> Result<()> {
    use swarmex_lab::summary::coverage_curves;
    let compare = experiment.strategies.len() > 1;
    let curves = coverage_curves(experiment, records, 240, compare);
    for map in &experiment.maps {
        let here: Vec<_> = curves.iter().filter(|c| c.environment == *map).collect();
        if here.is_empty() {
            continue;
        }
        let label = |c: &swarmex_lab::summary::CoverageCurve, with_robots: bool| {
            let mut parts = Vec::new();
            if compare {
                parts.push(c.strategy.clone());
            }
            for (s, v) in experiment.sweeps.iter().zip(&c.values) {
                parts.push(format!("{}={v}", s.key));
            }
            if with_robots {
                parts.push(format!(
                    "{} robot{}",
                    c.robots,
                    if c.robots == 1 { "" } else { "s" }
                ));
            }
            parts.join(" ")
        };
        let series = |curves: &[&swarmex_lab::summary::CoverageCurve], with_robots: bool| {
            curves
                .iter()
                .enumerate()
                .map(|(i, c)| Series {
                    label: label(c, with_robots),
                    colour: if compare {
                        colour_of(&c.strategy, i, experiment.sweeps.is_empty())
                    } else {
                        i
                    },
                    dashed: !compare && i >= swarmex_render::PALETTE.len(),
                    points: c
                        .points
                        .iter()
                        .map(|&(t, f)| (t as f64, 100.0 * f, f64::NAN))
                        .collect(),
                })
                .collect::<Vec<_>>()
        };
        let panel = |title: String, series: Vec<Series>, legend: bool| Chart {
            title,
            x_label: if compare { "steps (log)" } else { "steps" }.into(),
            y_label: "known (% of R ∪ B)".into(),
            series,
            reference: None,
            legend: legend.then_some(Corner::LowerRight),
            log_x: compare,
            log_y: false,
        };
        let (panels, columns, size) = if compare {
            let mut sizes: Vec<usize> = here.iter().map(|c| c.robots).collect();
            sizes.sort_unstable();
            sizes.dedup();
            let panels: Vec<Chart> = sizes
                .iter()
                .enumerate()
                .map(|(k, &n)| {
                    let of_size: Vec<_> = here.iter().copied().filter(|c| c.robots == n).collect();
                    panel(
                        format!(
                            "Coverage in {map}, {n} robot{}",
                            if n == 1 { "" } else { "s" }
                        ),
                        series(&of_size, false),
                        k == 0,
                    )
                })
                .collect();
            let columns = panels.len().min(5);
            let rows = panels.len().div_ceil(columns) as u32;
            (panels, columns, (300 * columns as u32, 300 * rows))
        } else {
            (
                vec![panel(
                    format!("Coverage in {map}"),
                    series(&here, true),
                    true,
                )],
                1,
                (720, 480),
            )
        };
        let stem = file_stem(map);
        write_chart(dir, &format!("coverage-{stem}"), &panels, columns, size)?;
    }
    Ok(())
}

/// Writes `panels` (`columns` to a row, `size` pixels in all) as `<stem>.svg` and `<stem>.png` in `dir`.
fn write_chart(
    dir: &Path,
    stem: &str,
    panels: &[Chart],
    columns: usize,
    (width, height): (u32, u32),
) -> Result<()> {
    let svg = charts::svg(panels, columns, width, height);
    write_atomic(&dir.join(format!("{stem}.svg")), svg.as_bytes())?;
    let png = swarmex_render::png_bytes(&charts::png(panels, columns, width, height))
        .context("cannot encode PNG")?;
    write_atomic(&dir.join(format!("{stem}.png")), &png)
}

/// Writes `compare.md` and, per map, `compare-<map>.svg/png`: each measure against team size, one line per
/// strategy (and swept values), a strategy keeping its colour in every chart.
fn write_comparison(dir: &Path, experiment: &Experiment, rows: &[SummaryRow]) -> Result<()> {
    use swarmex_lab::summary::{compare_markdown, group_label, METRICS};
    let md = format!(
        "# {}\n\n{}\n{}",
        experiment.name,
        experiment.description,
        compare_markdown(experiment, rows)
    );
    write_atomic(&dir.join("compare.md"), md.as_bytes())?;
    for map in &experiment.maps {
        let here: Vec<&SummaryRow> = rows.iter().filter(|r| r.environment == *map).collect();
        let mut labels: Vec<(String, &str)> = Vec::new();
        for r in &here {
            let label = group_label(experiment, r);
            if !labels.iter().any(|(l, _)| *l == label) {
                labels.push((label, &r.strategy));
            }
        }
        let legend_panel = METRICS
            .iter()
            .position(|m| m.percent_of_lone_robot)
            .unwrap_or(0);
        let panels: Vec<Chart> = METRICS
            .iter()
            .enumerate()
            .map(|(k, m)| Chart {
                title: format!("{} in {map}", m.short),
                x_label: "robots".into(),
                y_label: m.short.into(),
                series: labels
                    .iter()
                    .enumerate()
                    .map(|(g, (label, strategy))| Series {
                        label: label.clone(),
                        colour: colour_of(strategy, g, experiment.sweeps.is_empty()),
                        dashed: g >= swarmex_render::PALETTE.len(),
                        points: here
                            .iter()
                            .filter(|r| group_label(experiment, r) == *label)
                            .filter_map(|r| (m.value)(r).map(|e| (r.robots as f64, e.mean, e.ci95)))
                            .collect(),
                    })
                    .collect(),
                reference: m.percent_of_lone_robot.then(|| (100.0, "100%".into())),
                // Efficiency lines start at 100% and fall: their lower left is free for the legend.
                legend: (k == legend_panel).then_some(Corner::LowerLeft),
                log_x: false,
                log_y: m.log_scale,
            })
            .collect();
        let stem = file_stem(map);
        write_chart(dir, &format!("compare-{stem}"), &panels, 3, (1500, 900))?;
    }
    Ok(())
}

/// A line's colour: when the lines are one per strategy, the strategy's place among all strategies, so
/// that it looks the same in every chart; else the line's own place.
fn colour_of(strategy: &str, line: usize, one_per_strategy: bool) -> usize {
    let place = swarmex_sim::StrategyKind::ALL
        .iter()
        .position(|k| k.name() == strategy);
    match place {
        Some(p) if one_per_strategy => p,
        _ => line,
    }
}

/// The summary rows of one map, split by (strategy, swept values), each with a label.
fn groups_of<'a>(rows: &'a [SummaryRow], map: &str) -> Vec<(String, Vec<&'a SummaryRow>)> {
    let mut groups: Vec<(String, Vec<&SummaryRow>)> = Vec::new();
    let distinct_strategies = rows
        .iter()
        .map(|r| &r.strategy)
        .collect::<HashSet<_>>()
        .len()
        > 1;
    for r in rows.iter().filter(|r| r.environment == map) {
        let mut parts = Vec::new();
        if distinct_strategies {
            parts.push(r.strategy.clone());
        }
        parts.extend(r.values.iter().cloned());
        let label = parts.join(" ");
        match groups.iter_mut().find(|(l, _)| *l == label) {
            Some((_, v)) => v.push(r),
            None => groups.push((label, vec![r])),
        }
    }
    groups
}

fn pct(robots: usize, e: Option<swarmex_lab::summary::Estimate>) -> Option<(f64, f64, f64)> {
    e.map(|e| (robots as f64, 100.0 * e.mean, 100.0 * e.ci95))
}

/// A name usable in a file name: the file stem of a map path, or the built-in name.
fn file_stem(map: &str) -> String {
    let stem = Path::new(map)
        .file_stem()
        .map_or(map.into(), |s| s.to_string_lossy().into_owned());
    stem.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Prints the summary on standard output: the comparison tables when the experiment has several
/// strategies, else one table per group.
pub fn print_summary(experiment: &Experiment, rows: &[SummaryRow]) {
    if experiment.strategies.len() > 1 {
        print!(
            "{}",
            swarmex_lab::summary::compare_markdown(experiment, rows)
        );
    } else {
        print!("{}", swarmex_lab::summary::to_markdown(experiment, rows));
    }
}
