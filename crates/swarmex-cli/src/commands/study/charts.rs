//! The charts of a results folder: efficiency against team size (with the spread of a family of maps
//! as a band), coverage against steps, and the comparison of strategies.

use anyhow::{Context, Result};
use std::collections::HashSet;
use std::path::Path;
use swarmex_lab::families::{Family, SpreadRow};
use swarmex_lab::{Experiment, RunRecord, SummaryRow};
use swarmex_render::charts::{self, Band, Chart, Corner, Series};
use swarmex_sim::envs::NamedMap;

use crate::output::write_atomic;

/// The lines of one efficiency chart for one (strategy, swept values) group: time and energy efficiency
/// per team size, and where the chart has a family behind it, the 5th-95th percentile bands of its
/// instances.
struct Lines {
    label: String,
    time: Points,
    energy: Points,
    bands: Option<Bands>,
}

/// A chart's points: `(x, y, half-width of the interval)`, or `(x, low, high)` for a band.
type Points = Vec<(f64, f64, f64)>;

/// A family's 5th-95th percentile bands of time and energy efficiency.
struct Bands {
    time: Points,
    energy: Points,
}

/// The bands of a family's spread rows of one group, in percent.
fn bands_of(spread: &[&SpreadRow]) -> Bands {
    let band = |f: fn(&SpreadRow) -> Option<swarmex_lab::families::Spread>| {
        spread
            .iter()
            .filter_map(|r| f(r).map(|s| (r.robots as f64, 100.0 * s.p5, 100.0 * s.p95)))
            .collect()
    };
    Bands {
        time: band(|r| r.time),
        energy: band(|r| r.energy),
    }
}

/// Returns the family whose spread rows give a shipped map's chart its band: the family of the shipped
/// map's recipe (its recipe without the seed).
fn family_of_shipped(map: &str) -> Option<String> {
    match NamedMap::parse(map) {
        Ok(Some(NamedMap::Builtin(b))) => Some(b.recipe().family()),
        _ => None,
    }
}

/// Writes `efficiency-<map>.svg/png` for every map that belongs to no family of several instances, and
/// `efficiency-<family>.svg/png` for each such family (the mean of its instance means, the 5th-95th
/// percentile as a band), then `efficiency.svg/png` with all of them. A shipped map's chart gets the band
/// of its own family where `spread` (this experiment's or another's) holds it.
pub fn write_efficiency(
    dir: &Path,
    experiment: &Experiment,
    rows: &[SummaryRow],
    families: &[&Family],
    spread: &[&SpreadRow],
    grouped: &HashSet<String>,
) -> Result<()> {
    let mut subjects: Vec<(String, Vec<Lines>)> = experiment
        .maps
        .iter()
        .filter(|m| !grouped.contains(*m))
        .map(|map| (map.clone(), map_lines(map, rows, spread)))
        .collect();
    for family in families {
        let lines = family_lines(family, spread, experiment.strategies.len() > 1);
        let instances = family.maps.len();
        subjects.push((format!("{} ({instances} instances)", family.name), lines));
    }
    let mut combined_time = Vec::new();
    let mut combined_energy = Vec::new();
    for (m, (subject, lines)) in subjects.iter().enumerate() {
        let chart = subject_chart(subject, lines);
        let name = subject.split(" (").next().unwrap_or(subject);
        write_chart(
            dir,
            &format!("efficiency-{}", file_stem(name)),
            &[chart],
            1,
            (720, 480),
        )?;
        for (g, l) in lines.iter().enumerate() {
            let tag = match lines.len() > 1 {
                true => format!("{subject}{}", suffix(&l.label)),
                false => subject.clone(),
            };
            let colour = m * lines.len() + g;
            let line = |points: &Vec<(f64, f64, f64)>, label: String| Series {
                label,
                colour,
                dashed: false,
                points: points.clone(),
            };
            combined_time.push(line(&l.time, tag.clone()));
            combined_energy.push(line(&l.energy, tag));
        }
    }
    let both = [
        efficiency_chart("Time efficiency".into(), combined_time, vec![]),
        efficiency_chart("Energy efficiency".into(), combined_energy, vec![]),
    ];
    write_chart(dir, "efficiency", &both, 2, (1280, 480))
}

/// The efficiency lines of one shipped or named map: one a group, with the bands of the family of
/// generated maps it belongs to, if the spread has them.
fn map_lines(map: &str, rows: &[SummaryRow], spread: &[&SpreadRow]) -> Vec<Lines> {
    let family = family_of_shipped(map);
    groups_of(rows, map)
        .into_iter()
        .map(|(label, points)| {
            let behind: Vec<&SpreadRow> = spread
                .iter()
                .copied()
                .filter(|s| {
                    Some(&s.family) == family.as_ref()
                        && s.strategy == points[0].strategy
                        && s.values == points[0].values
                })
                .collect();
            Lines {
                label,
                time: points
                    .iter()
                    .filter_map(|r| pct(r.robots, r.time_efficiency))
                    .collect(),
                energy: points
                    .iter()
                    .filter_map(|r| pct(r.robots, r.energy_efficiency))
                    .collect(),
                bands: (!behind.is_empty()).then(|| bands_of(&behind)),
            }
        })
        .collect()
}

/// The efficiency lines of a family of generated maps: the mean over its instances, one a group, with
/// the instances' 5th-95th percentile band.
fn family_lines(family: &Family, spread: &[&SpreadRow], distinct_strategies: bool) -> Vec<Lines> {
    let mut lines: Vec<Lines> = Vec::new();
    for s in spread.iter().filter(|s| s.family == family.name) {
        let mut parts = Vec::new();
        if distinct_strategies {
            parts.push(s.strategy.clone());
        }
        parts.extend(s.values.iter().cloned());
        let label = parts.join(" ");
        if lines.iter().any(|l| l.label == label) {
            continue;
        }
        let of_group: Vec<&SpreadRow> = spread
            .iter()
            .copied()
            .filter(|r| r.family == family.name && r.strategy == s.strategy && r.values == s.values)
            .collect();
        let mean = |f: fn(&SpreadRow) -> Option<swarmex_lab::families::Spread>| {
            of_group
                .iter()
                .filter_map(|r| f(r).map(|x| (r.robots as f64, 100.0 * x.mean, f64::NAN)))
                .collect()
        };
        lines.push(Lines {
            label,
            time: mean(|r| r.time),
            energy: mean(|r| r.energy),
            bands: Some(bands_of(&of_group)),
        });
    }
    lines
}

/// A line label's suffix in a legend: ` LABEL`, or nothing for the one group of a map.
fn suffix(label: &str) -> String {
    match label.is_empty() {
        true => String::new(),
        false => format!(" {label}"),
    }
}

/// One subject's chart: time (solid) and energy (dashed) efficiency a group, with their bands.
fn subject_chart(subject: &str, lines: &[Lines]) -> Chart {
    let mut series = Vec::new();
    let mut bands = Vec::new();
    for (g, l) in lines.iter().enumerate() {
        let suffix = suffix(&l.label);
        let colour = 2 * g;
        for (what, colour, dashed, points) in [
            ("time", colour, false, &l.time),
            ("energy", colour + 1, true, &l.energy),
        ] {
            series.push(Series {
                label: format!("{what}{suffix}"),
                colour,
                dashed,
                points: points.clone(),
            });
        }
        if let Some(b) = &l.bands {
            for (what, colour, points) in
                [("time", colour, &b.time), ("energy", colour + 1, &b.energy)]
            {
                bands.push(Band {
                    label: format!("{what}{suffix}, family 5th-95th pct."),
                    colour,
                    points: points.clone(),
                });
            }
        }
    }
    efficiency_chart(format!("Efficiency in {subject}"), series, bands)
}

/// A chart of efficiencies against team size, with the 100% line.
fn efficiency_chart(title: String, series: Vec<Series>, bands: Vec<Band>) -> Chart {
    Chart {
        title,
        x_label: "robots".into(),
        y_label: "efficiency (%)".into(),
        series,
        bands,
        reference: Some((100.0, "100%".into())),
        legend: Some(Corner::LowerLeft),
        log_x: false,
        x_ticks: None,
        y_range: None,
        log_y: false,
    }
}

/// Writes `coverage-<map>.svg/png`: the mean known fraction of R and B (or with `coverage_cells =
/// "mapped"`, of the map's cells) against steps. With one strategy,
/// one panel with a line per team size (and swept values); with several, a panel per team size with a
/// line per strategy, on a log step axis since their times differ by orders of magnitude.
pub fn write_coverage(
    dir: &Path,
    experiment: &Experiment,
    records: &[RunRecord],
    grouped: &HashSet<String>,
) -> Result<()> {
    use swarmex_lab::summary::coverage_curves;
    let compare = experiment.strategies.len() > 1;
    let curves = coverage_curves(experiment, records, 240, compare);
    // With `step_seconds` (set or swept), time in seconds: each curve at its runs' step.
    let swept_seconds = experiment
        .swept
        .iter()
        .position(|s| s.key == "step_seconds");
    let timed = swept_seconds.is_some() || experiment.base.schedule.step_seconds.is_some();
    let time_scale = |c: &swarmex_lab::summary::CoverageCurve| -> f64 {
        match swept_seconds {
            Some(k) => c.values.get(k).and_then(|v| v.parse().ok()).unwrap_or(1.0),
            None => experiment.base.schedule.step_seconds.unwrap_or(1.0),
        }
    };
    // The cells a run must know, as the runs counted them.
    let y_label = match experiment.base.schedule.coverage_cells {
        swarmex_sim::config::CoverageCells::Goal => "known (% of R ∪ B)",
        swarmex_sim::config::CoverageCells::Mapped => "known (% of the map's cells)",
    };
    for map in experiment.maps.iter().filter(|m| !grouped.contains(*m)) {
        let here: Vec<_> = curves.iter().filter(|c| c.environment == *map).collect();
        if here.is_empty() {
            continue;
        }
        let label = |c: &swarmex_lab::summary::CoverageCurve, with_robots: bool| {
            let mut parts = Vec::new();
            if compare {
                parts.push(c.strategy.clone());
            }
            for (s, v) in experiment.swept.iter().zip(&c.values) {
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
                        colour_of(&c.strategy, i, experiment.swept.is_empty())
                    } else {
                        i
                    },
                    dashed: !compare && i >= swarmex_render::PALETTE.len(),
                    points: c
                        .points
                        .iter()
                        .map(|&(t, f)| (t as f64 * time_scale(c), 100.0 * f, f64::NAN))
                        .collect(),
                })
                .collect::<Vec<_>>()
        };
        let panel = |title: String, series: Vec<Series>, legend: bool| Chart {
            title,
            x_label: match (compare, timed) {
                (true, false) => "steps (log)",
                (false, false) => "steps",
                (true, true) => "seconds (log)",
                (false, true) => "seconds",
            }
            .into(),
            y_label: y_label.into(),
            series,
            bands: vec![],
            reference: None,
            legend: legend.then_some(Corner::LowerRight),
            log_x: compare,
            x_ticks: None,
            y_range: None,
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
pub fn write_chart(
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
pub fn write_comparison(
    dir: &Path,
    experiment: &Experiment,
    rows: &[SummaryRow],
    grouped: &HashSet<String>,
) -> Result<()> {
    use swarmex_lab::summary::{compare_markdown, group_label, METRICS};
    let md = format!(
        "# {}\n\n{}\n{}",
        experiment.name,
        experiment.description,
        compare_markdown(experiment, rows)
    );
    write_atomic(&dir.join("compare.md"), md.as_bytes())?;
    for map in experiment.maps.iter().filter(|m| !grouped.contains(*m)) {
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
                        colour: colour_of(strategy, g, experiment.swept.is_empty()),
                        dashed: g >= swarmex_render::PALETTE.len(),
                        points: here
                            .iter()
                            .filter(|r| group_label(experiment, r) == *label)
                            .filter_map(|r| (m.value)(r).map(|e| (r.robots as f64, e.mean, e.ci95)))
                            .collect(),
                    })
                    .collect(),
                bands: vec![],
                reference: m.percent_of_lone_robot.then(|| (100.0, "100%".into())),
                // Efficiency lines start at 100% and fall: their lower left is free for the legend.
                legend: (k == legend_panel).then_some(Corner::LowerLeft),
                log_x: false,
                x_ticks: None,
                y_range: None,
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
pub fn colour_of(strategy: &str, line: usize, one_per_strategy: bool) -> usize {
    let place = swarmex_sim::StrategyKind::all().position(|k| k.name() == strategy);
    match place {
        Some(p) if one_per_strategy => p,
        _ => line,
    }
}

/// The summary rows of one map, split by (strategy, swept values), each with a label.
pub fn groups_of<'a>(rows: &'a [SummaryRow], map: &str) -> Vec<(String, Vec<&'a SummaryRow>)> {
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

pub fn pct(robots: usize, e: Option<swarmex_lab::summary::Estimate>) -> Option<(f64, f64, f64)> {
    e.map(|e| (robots as f64, 100.0 * e.mean, 100.0 * e.ci95))
}

/// A name usable in a file name: a shipped map's or a recipe's name (`maze?seed=1&loops=0.1` becomes
/// `maze_seed_1_loops_0_1`), or the file stem of a map path.
pub fn file_stem(map: &str) -> String {
    let generated = map
        .split('?')
        .next()
        .is_some_and(|e| e.parse::<swarmex_sim::envs::PaperEnv>().is_ok());
    let stem = if generated || NamedMap::parse(map).is_ok_and(|m| m.is_some()) {
        map.to_string()
    } else {
        Path::new(map)
            .file_stem()
            .map_or(map.into(), |s| s.to_string_lossy().into_owned())
    };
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
