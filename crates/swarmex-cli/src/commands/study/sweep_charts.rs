//! Charts against a swept option of communication or failures (`comm_range`, `failure_rate`): per map,
//! time efficiency, energy efficiency, completion and steps at the largest team, one line per strategy
//! and value of the other swept options. (An efficiency needs complete 1-robot runs of the same values:
//! where failures end those, the steps of the complete runs still compare the strategies.)

use anyhow::Result;
use std::path::Path;
use swarmex_lab::{Experiment, SummaryRow};
use swarmex_render::charts::{Chart, Corner, Series};

use super::charts::{colour_of, file_stem, write_chart};

/// The keys charted against, in order of preference; the first one swept is used.
const AXES: [&str; 2] = ["comm_range", "failure_rate"];

/// Writes `by-<key>-<map>.svg/png` for an experiment that sweeps one of [`AXES`]; returns the key.
pub fn write(dir: &Path, experiment: &Experiment, rows: &[SummaryRow]) -> Result<Option<String>> {
    let Some(axis) = experiment
        .swept
        .iter()
        .position(|s| AXES.contains(&s.key.as_str()))
    else {
        return Ok(None);
    };
    let key = &experiment.swept[axis].key;
    let values: Vec<String> = (0..experiment.swept[axis].values.len())
        .map(|v| experiment.value_text(axis, v))
        .collect();
    let Some(&team) = experiment.robots.iter().max() else {
        return Ok(None);
    };
    let x_label = key.to_string();
    for map in &experiment.maps {
        let here: Vec<&SummaryRow> = rows
            .iter()
            .filter(|r| r.environment == *map && r.robots == team)
            .collect();
        // One line per strategy and value of the other sweeps.
        let mut lines: Vec<(String, String, Vec<String>)> = Vec::new();
        for r in &here {
            let others: Vec<String> = (0..r.values.len())
                .filter(|&k| k != axis)
                .map(|k| format!("{}={}", experiment.swept[k].key, r.values[k]))
                .collect();
            let label = std::iter::once(r.strategy.clone())
                .chain(others.iter().cloned())
                .collect::<Vec<_>>()
                .join(" ");
            if !lines.iter().any(|(l, _, _)| *l == label) {
                lines.push((label, r.strategy.clone(), others));
            }
        }
        // A strategy keeps its colour in every chart; the other swept values are told apart by dashes.
        let firsts: Vec<String> = (0..experiment.swept.len())
            .filter(|&k| k != axis)
            .map(|k| {
                format!(
                    "{}={}",
                    experiment.swept[k].key,
                    experiment.value_text(k, 0)
                )
            })
            .collect();
        let one_per_strategy = true;
        let measure =
            |title: &str, percent: bool, value: &dyn Fn(&SummaryRow) -> Option<(f64, f64)>| Chart {
                title: format!("{title} in {map}, {team} robots"),
                x_label: x_label.clone(),
                y_label: if percent {
                    format!("{title} (%)")
                } else {
                    title.to_string()
                },
                series: lines
                    .iter()
                    .enumerate()
                    .map(|(g, (label, strategy, others))| Series {
                        label: label.clone(),
                        colour: colour_of(strategy, g, one_per_strategy),
                        // Dashed: another swept key away from its first value (global
                        // positions, no detection, records that never age).
                        dashed: others.iter().zip(firsts.iter()).any(|(o, f)| o != f),
                        points: here
                            .iter()
                            .filter(|r| r.strategy == *strategy)
                            .filter(|r| {
                                let mine: Vec<String> = (0..r.values.len())
                                    .filter(|&k| k != axis)
                                    .map(|k| format!("{}={}", experiment.swept[k].key, r.values[k]))
                                    .collect();
                                mine == *others
                            })
                            .filter_map(|r| {
                                let x = values.iter().position(|v| *v == r.values[axis])? as f64;
                                value(r).map(|(m, c)| (x, m, c))
                            })
                            .collect(),
                    })
                    .collect(),
                bands: vec![],
                reference: percent.then(|| (100.0, "100%".into())),
                legend: None,
                log_x: false,
                x_ticks: Some(values.clone()),
                y_range: None,
                log_y: false,
            };
        let pct =
            |e: Option<swarmex_lab::summary::Estimate>| e.map(|e| (100.0 * e.mean, 100.0 * e.ci95));
        let mut panels = vec![
            measure("time efficiency", true, &|r| pct(r.time_efficiency)),
            measure("energy efficiency", true, &|r| pct(r.energy_efficiency)),
            measure("completion", true, &|r| {
                r.comm.as_ref().map(|c| (100.0 * c.completion, f64::NAN))
            }),
            measure("steps of the complete runs", false, &|r| {
                r.steps.map(|e| (e.mean, e.ci95))
            }),
        ];
        panels[2].legend = Some(Corner::LowerLeft);
        let stem = file_stem(map);
        write_chart(dir, &format!("by-{key}-{stem}"), &panels, 2, (1500, 1000))?;
    }
    Ok(Some(key.clone()))
}
