//! The outputs of an experiment over families of generated maps: the spread over instances
//! (`instances.md`, `instances.csv`) and how efficiency moves with each parameter swept
//! (`shape-<env>-<parameter>.svg/png`).

use super::charts::write_chart;
use crate::output::write_atomic;
use anyhow::Result;
use std::path::Path;
use swarmex_lab::families::{self, Family, ShapePanel, SpreadRow};
use swarmex_render::charts::{Chart, Corner, Series};

/// Writes `instances.md` and `instances.csv` when a family has two instances or more, and the shape
/// charts of every parameter that families differ in alone.
pub fn write(dir: &Path, families: &[Family], spread: &[SpreadRow]) -> Result<()> {
    let several: Vec<&SpreadRow> = spread
        .iter()
        .filter(|r| {
            families
                .iter()
                .any(|f| f.name == r.family && f.maps.len() >= 2)
        })
        .collect();
    if !several.is_empty() {
        let rows: Vec<SpreadRow> = several.into_iter().cloned().collect();
        let md = format!(
            "# Spread over instances\n\nEach instance's efficiency is the mean over its trials; each line gives the \
             mean of those means and, in brackets, their 5th to 95th percentile.\n{}",
            families::spread_markdown(&rows)
        );
        write_atomic(&dir.join("instances.md"), md.as_bytes())?;
        write_atomic(
            &dir.join("instances.csv"),
            families::spread_csv(&rows).as_bytes(),
        )?;
    }
    let panels = families::shape_panels(families, spread);
    let mut done: Vec<(String, &str)> = Vec::new();
    for p in &panels {
        let key = (p.env.name().to_string(), p.param);
        if done.contains(&key) {
            continue;
        }
        let of_param: Vec<&ShapePanel> = panels
            .iter()
            .filter(|q| q.env == p.env && q.param == p.param)
            .collect();
        write_shape(dir, &of_param)?;
        done.push(key);
    }
    Ok(())
}

/// One parameter's chart: a column per setting of the parameters held, time efficiency above, energy
/// below, a line per team size (the lone robot's 100% left out).
fn write_shape(dir: &Path, panels: &[&ShapePanel]) -> Result<()> {
    let first = panels[0];
    let several_strategies = panels.iter().any(|p| p.strategy != first.strategy);
    // Shares (loops, density) read better in percent.
    let share = first
        .env
        .keys()
        .find(|k| k.key == first.param)
        .is_some_and(|k| k.share);
    let (scale, x_label) = if share {
        (100.0, format!("{} (%)", first.param))
    } else {
        (1.0, first.param.to_string())
    };
    let mut charts = Vec::new();
    for measure in ["time", "energy"] {
        // One y range for every panel of a measure, so that panels compare at a glance.
        let ys: Vec<f64> = panels
            .iter()
            .flat_map(|p| &p.lines)
            .filter(|line| line.robots > 1)
            .flat_map(|line| &line.points)
            .filter_map(|p| if measure == "time" { p.time } else { p.energy })
            .map(|s| 100.0 * s.mean)
            .chain([100.0])
            .collect();
        let (lo, hi) = ys
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| {
                (a.min(y), b.max(y))
            });
        let pad = ((hi - lo) * 0.08).max(1.0);
        let y_range = Some(((lo - pad).max(0.0), hi + pad));
        for (i, p) in panels.iter().enumerate() {
            let mut context = Vec::new();
            if several_strategies {
                context.push(p.strategy.clone());
            }
            if !p.held.is_empty() {
                context.push(p.held.clone());
            }
            let context = if context.is_empty() {
                String::new()
            } else {
                format!(", {}", context.join(" "))
            };
            let series: Vec<Series> = p
                .lines
                .iter()
                .filter(|line| line.robots > 1)
                .enumerate()
                .map(|(k, line)| Series {
                    label: format!("{} robots", line.robots),
                    colour: k,
                    dashed: false,
                    points: line
                        .points
                        .iter()
                        .filter_map(|p| {
                            let s = if measure == "time" { p.time } else { p.energy };
                            s.map(|s| (scale * p.value, 100.0 * s.mean, f64::NAN))
                        })
                        .collect(),
                })
                .collect();
            // The legend goes where the lines are not: lower right when they rise, lower left when they fall.
            let rise: f64 = series
                .iter()
                .filter_map(|s: &Series| Some(s.points.last()?.1 - s.points.first()?.1))
                .sum();
            let corner = if rise > 0.0 {
                Corner::LowerRight
            } else {
                Corner::LowerLeft
            };
            charts.push(Chart {
                title: format!("{} {measure} efficiency{context}", first.env),
                x_label: x_label.clone(),
                y_label: format!("{measure} efficiency (%)"),
                series,
                bands: vec![],
                reference: Some((100.0, "100%".into())),
                legend: (i == 0).then_some(corner),
                log_x: false,
                x_ticks: None,
                y_range,
                log_y: false,
            });
        }
    }
    let columns = panels.len();
    write_chart(
        dir,
        &format!("shape-{}-{}", first.env, first.param),
        &charts,
        columns,
        (480 * columns as u32, 760),
    )
}
