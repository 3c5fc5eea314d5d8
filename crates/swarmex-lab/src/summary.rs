//! Summaries of runs: means with 95% confidence intervals, and the paper's efficiencies (SPEC 9).

use crate::experiment::Experiment;
use crate::record::{RunRecord, Schema};
use crate::store::sort;
use std::fmt::Write as _;

/// A mean and the half-width of its 95% confidence interval (Student's t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The mean.
    pub mean: f64,
    /// Half the width of the 95% confidence interval; `NaN` with fewer than two values.
    pub ci95: f64,
}

/// One line of the summary: one team size of one (environment, strategy, swept values) group.
#[derive(Clone, Debug, PartialEq)]
pub struct SummaryRow {
    /// The map.
    pub environment: String,
    /// The strategy.
    pub strategy: String,
    /// The swept values, in sweep order.
    pub values: Vec<String>,
    /// Team size.
    pub robots: usize,
    /// Runs recorded.
    pub runs: usize,
    /// Runs that ended incomplete (they are left out of every mean).
    pub incomplete: usize,
    /// Steps of the complete runs.
    pub steps: Option<Estimate>,
    /// Energy of the complete runs.
    pub energy: Option<Estimate>,
    /// T_1 / (n T_n) over the trials complete for both n and 1 robot.
    pub time_efficiency: Option<Estimate>,
    /// E_1 / E_n over the same trials.
    pub energy_efficiency: Option<Estimate>,
    /// Steps until 90% of R and B was known.
    pub t90: Option<Estimate>,
    /// Sensing overlap.
    pub overlap: Option<Estimate>,
    /// Own maps and failures, over every run (complete or not), for an experiment that tracks them.
    pub comm: Option<CommSummary>,
    /// Explore-Bench's per-robot metrics, over every run, for an experiment that tracks them.
    pub balance: Option<BalanceSummary>,
}

/// The means of Explore-Bench's per-robot metrics over a row's runs
/// ([`crate::record::BALANCE_COLUMNS`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BalanceSummary {
    /// The robots' mean explored share.
    pub explored_mean: Option<Estimate>,
    /// The spread of their explored shares (balance).
    pub explored_std: Option<Estimate>,
}

/// The means of the own-map and failure columns over a row's runs ([`crate::record::COMM_COLUMNS`]).
#[derive(Clone, Debug, PartialEq)]
pub struct CommSummary {
    /// The share of runs that completed.
    pub completion: f64,
    /// Robots failed per run.
    pub failed: Option<Estimate>,
    /// Links per step.
    pub links_per_step: Option<Estimate>,
    /// A robot's share of steps in contact.
    pub contact: Option<Estimate>,
    /// The smallest share of R and B a robot's own map held at the end.
    pub goal_known_min: Option<Estimate>,
    /// The step every working robot knew R and B, over the runs where they came to.
    pub all_know_step: Option<Estimate>,
    /// Cells sent over the links per run.
    pub cells_sent: Option<Estimate>,
    /// The mean age of the records planned with.
    pub record_age: Option<Estimate>,
    /// The step a base station knew 90% of R and B, over the runs where it came to.
    pub base_knows_90: Option<Estimate>,
}

/// The two-sided 95% quantile of Student's t with `df` degrees of freedom.
pub fn t95(df: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::NAN,
        1..=30 => TABLE[df - 1],
        _ => 1.96 + 2.4 / df as f64,
    }
}

/// The mean of `xs` with its 95% confidence interval, or `None` for no values.
pub fn estimate(xs: &[f64]) -> Option<Estimate> {
    if xs.is_empty() {
        return None;
    }
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    Some(Estimate {
        mean,
        ci95: t95(xs.len() - 1) * (var / n).sqrt(),
    })
}

/// The ratio of means mean(x) / mean(y) over paired samples, with a 95% interval by the delta method
/// (which accounts for the pairing through the covariance).
pub fn ratio_estimate(pairs: &[(f64, f64)]) -> Option<Estimate> {
    if pairs.is_empty() {
        return None;
    }
    let m = pairs.len() as f64;
    let mx = pairs.iter().map(|p| p.0).sum::<f64>() / m;
    let my = pairs.iter().map(|p| p.1).sum::<f64>() / m;
    if my == 0.0 {
        return None;
    }
    let r = mx / my;
    let d = m - 1.0;
    let sxx = pairs.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>() / d;
    let syy = pairs.iter().map(|p| (p.1 - my).powi(2)).sum::<f64>() / d;
    let sxy = pairs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / d;
    let var = (sxx - 2.0 * r * sxy + r * r * syy).max(0.0) / (m * my * my);
    Some(Estimate {
        mean: r,
        ci95: t95(pairs.len() - 1) * var.sqrt(),
    })
}

/// Summarises runs per (environment, strategy, swept values) group and team size, in the experiment's
/// order. Efficiencies need the group's 1-robot runs; without them they are `None`.
pub fn summarise(experiment: &Experiment, records: &[RunRecord]) -> Vec<SummaryRow> {
    let sorted = sort(experiment, records);
    let schema = Schema::of(experiment);
    let mut rows = Vec::new();
    let mut i = 0;
    while i < sorted.len() {
        let group_key =
            |r: &RunRecord| (r.environment.clone(), r.strategy.clone(), r.values.clone());
        let g = group_key(sorted[i]);
        let mut j = i;
        while j < sorted.len() && group_key(sorted[j]) == g {
            j += 1;
        }
        let group = &sorted[i..j];
        let single: Vec<&&RunRecord> = group
            .iter()
            .filter(|r| r.robots == 1 && r.complete)
            .collect();
        let mut k = 0;
        while k < group.len() {
            let n = group[k].robots;
            let mut l = k;
            while l < group.len() && group[l].robots == n {
                l += 1;
            }
            let runs = &group[k..l];
            let complete: Vec<&&RunRecord> = runs.iter().filter(|r| r.complete).collect();
            let values = |f: &dyn Fn(&RunRecord) -> Option<f64>| -> Vec<f64> {
                complete.iter().filter_map(|r| f(r)).collect()
            };
            let paired = |f: &dyn Fn(&RunRecord) -> f64, scale: f64| -> Vec<(f64, f64)> {
                complete
                    .iter()
                    .filter_map(|r| {
                        single
                            .iter()
                            .find(|s| s.trial == r.trial)
                            .map(|s| (f(s), scale * f(r)))
                    })
                    .collect()
            };
            rows.push(SummaryRow {
                environment: g.0.clone(),
                strategy: g.1.clone(),
                values: g.2.clone(),
                robots: n,
                runs: runs.len(),
                incomplete: runs.len() - complete.len(),
                steps: estimate(&values(&|r| Some(r.steps as f64))),
                energy: estimate(&values(&|r| Some(r.energy))),
                time_efficiency: ratio_estimate(&paired(&|r| r.steps as f64, n as f64)),
                energy_efficiency: ratio_estimate(&paired(&|r| r.energy, 1.0)),
                t90: estimate(&values(&|r| r.t90.map(|t| t as f64))),
                overlap: estimate(&values(&|r| Some(r.overlap))),
                comm: schema.comm.then(|| {
                    let all = |f: &dyn Fn(&crate::record::CommColumns) -> Option<f64>| {
                        let xs: Vec<f64> = runs
                            .iter()
                            .filter_map(|r| r.comm.as_ref().and_then(f))
                            .collect();
                        estimate(&xs)
                    };
                    CommSummary {
                        completion: complete.len() as f64 / runs.len() as f64,
                        failed: all(&|c| Some(c.failed as f64)),
                        links_per_step: all(&|c| Some(c.links_per_step)),
                        contact: all(&|c| Some(c.contact)),
                        goal_known_min: all(&|c| Some(c.goal_known_min)),
                        all_know_step: all(&|c| c.all_know_step.map(|s| s as f64)),
                        cells_sent: all(&|c| Some(c.cells_sent as f64)),
                        record_age: all(&|c| Some(c.record_age)),
                        base_knows_90: all(&|c| c.base_knows_90.map(|s| s as f64)),
                    }
                }),
                balance: schema.balance.then(|| {
                    let all = |f: &dyn Fn(&crate::record::BalanceColumns) -> Option<f64>| {
                        let xs: Vec<f64> = runs
                            .iter()
                            .filter_map(|r| r.balance.as_ref().and_then(f))
                            .collect();
                        estimate(&xs)
                    };
                    BalanceSummary {
                        explored_mean: all(&|b| b.explored_mean),
                        explored_std: all(&|b| b.explored_std),
                    }
                }),
            });
            k = l;
        }
        i = j;
    }
    rows
}

fn num(e: Option<Estimate>, scale: f64, digits: usize) -> (String, String) {
    match e {
        Some(e) => (
            format!("{:.*}", digits, e.mean * scale),
            if e.ci95.is_nan() {
                String::new()
            } else {
                format!("{:.*}", digits, e.ci95 * scale)
            },
        ),
        None => (String::new(), String::new()),
    }
}

/// `summary.csv`: one line per row; efficiencies as fractions (1 = 100%).
pub fn to_csv(experiment: &Experiment, rows: &[SummaryRow]) -> String {
    let mut out = String::from("environment,strategy,");
    for s in &experiment.swept {
        out.push_str(&s.key);
        out.push(',');
    }
    out.push_str(
        "robots,runs,incomplete,steps_mean,steps_ci95,energy_mean,energy_ci95,time_efficiency,\
         time_efficiency_ci95,energy_efficiency,energy_efficiency_ci95,t90_mean,t90_ci95,overlap_mean,overlap_ci95",
    );
    let schema = Schema::of(experiment);
    if schema.comm {
        out.push_str(
            ",completion,failed_mean,failed_ci95,links_per_step_mean,links_per_step_ci95,contact_mean,\
             contact_ci95,goal_known_min_mean,goal_known_min_ci95,all_know_step_mean,all_know_step_ci95,\
             cells_sent_mean,cells_sent_ci95,record_age_mean,record_age_ci95,base_knows_90_mean,base_knows_90_ci95",
        );
    }
    if schema.balance {
        out.push_str(",explored_mean,explored_mean_ci95,explored_std,explored_std_ci95");
    }
    let timed = in_seconds(experiment);
    if timed {
        out.push_str(",seconds_mean,seconds_ci95,t90_seconds_mean,t90_seconds_ci95");
    }
    out.push('\n');
    for r in rows {
        let mut fields = vec![r.environment.clone(), r.strategy.clone()];
        fields.extend(r.values.iter().cloned());
        fields.push(r.robots.to_string());
        fields.push(r.runs.to_string());
        fields.push(r.incomplete.to_string());
        for (e, scale, digits) in [
            (r.steps, 1.0, 2),
            (r.energy, 1.0, 2),
            (r.time_efficiency, 1.0, 4),
            (r.energy_efficiency, 1.0, 4),
            (r.t90, 1.0, 2),
            (r.overlap, 1.0, 4),
        ] {
            let (m, c) = num(e, scale, digits);
            fields.push(m);
            fields.push(c);
        }
        if let Some(comm) = &r.comm {
            fields.push(format!("{:.4}", comm.completion));
            for (e, digits) in [
                (comm.failed, 3),
                (comm.links_per_step, 3),
                (comm.contact, 4),
                (comm.goal_known_min, 4),
                (comm.all_know_step, 2),
                (comm.cells_sent, 1),
                (comm.record_age, 2),
                (comm.base_knows_90, 2),
            ] {
                let (m, c) = num(e, 1.0, digits);
                fields.push(m);
                fields.push(c);
            }
        }
        if let Some(b) = &r.balance {
            for e in [b.explored_mean, b.explored_std] {
                let (m, c) = num(e, 1.0, 4);
                fields.push(m);
                fields.push(c);
            }
        }
        if timed {
            let scale = step_seconds(experiment, r).unwrap_or(f64::NAN);
            for e in [r.steps, r.t90] {
                let (m, c) = num(e, scale, 2);
                fields.push(m);
                fields.push(c);
            }
        }
        let quoted: Vec<String> = fields
            .into_iter()
            .map(|f| {
                if f.contains([',', '"']) {
                    format!("\"{}\"", f.replace('"', "\"\""))
                } else {
                    f
                }
            })
            .collect();
        out.push_str(&quoted.join(","));
        out.push('\n');
    }
    out
}

/// Returns true when the experiment gives times in seconds (`step_seconds` set or swept).
fn in_seconds(experiment: &Experiment) -> bool {
    experiment.base.schedule.step_seconds.is_some()
        || experiment.swept.iter().any(|s| s.key == "step_seconds")
}

/// The seconds a step of `row`'s runs stands for: its swept `step_seconds`, or the experiment's.
pub fn step_seconds(experiment: &Experiment, row: &SummaryRow) -> Option<f64> {
    let swept = experiment
        .swept
        .iter()
        .position(|s| s.key == "step_seconds");
    match swept {
        Some(k) => row.values.get(k).and_then(|v| v.parse().ok()),
        None => experiment.base.schedule.step_seconds,
    }
}

/// `summary.md`: a Markdown table per group, efficiencies in percent, each value ± its 95% interval.
pub fn to_markdown(experiment: &Experiment, rows: &[SummaryRow]) -> String {
    let mut out = String::new();
    let timed = in_seconds(experiment);
    let pm = |e: Option<Estimate>, scale: f64, digits: usize| {
        let (m, c) = num(e, scale, digits);
        if c.is_empty() {
            m
        } else {
            format!("{m} ± {c}")
        }
    };
    let mut last: Option<(&str, &str, &[String])> = None;
    for r in rows {
        let group = (
            r.environment.as_str(),
            r.strategy.as_str(),
            r.values.as_slice(),
        );
        if last != Some(group) {
            let mut title = format!("{} · {}", r.environment, r.strategy);
            for (s, v) in experiment.swept.iter().zip(&r.values) {
                let _ = write!(title, " · {} = {}", s.key, v);
            }
            let _ = writeln!(out, "\n### {title}\n");
            out.push_str(
                "| robots | runs | incomplete | steps | energy | time eff. % | energy eff. % | t90 | overlap % |",
            );
            out.push_str(if timed {
                " time (s) | t90 (s) |\n"
            } else {
                "\n"
            });
            out.push_str("|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
            out.push_str(if timed { "---:|---:|\n" } else { "\n" });
            last = Some(group);
        }
        let _ = write!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.robots,
            r.runs,
            r.incomplete,
            pm(r.steps, 1.0, 1),
            pm(r.energy, 1.0, 1),
            pm(r.time_efficiency, 100.0, 1),
            pm(r.energy_efficiency, 100.0, 1),
            pm(r.t90, 1.0, 1),
            pm(r.overlap, 100.0, 1),
        );
        if timed {
            let scale = step_seconds(experiment, r).unwrap_or(f64::NAN);
            let _ = write!(
                out,
                " {} | {} |",
                pm(r.steps, scale, 1),
                pm(r.t90, scale, 1)
            );
        }
        out.push('\n');
    }
    out
}

/// The mean coverage over time of one (environment, strategy, swept values, team size) group.
#[derive(Clone, Debug, PartialEq)]
pub struct CoverageCurve {
    /// The map.
    pub environment: String,
    /// The strategy.
    pub strategy: String,
    /// The swept values, in sweep order.
    pub values: Vec<String>,
    /// Team size.
    pub robots: usize,
    /// Runs with a recorded coverage.
    pub runs: usize,
    /// `(step, mean known fraction of R and B)`, steps ascending. A run that has ended counts with its
    /// final coverage (1 when complete).
    pub points: Vec<(u64, f64)>,
}

/// Returns one coverage curve per group with recorded coverage, in the experiment's order, each sampled
/// at about `samples` steps from 0 (or 1, when `log`, spaced evenly on a log axis) up to the last step
/// at which any of its runs gained a whole percent.
pub fn coverage_curves(
    experiment: &Experiment,
    records: &[RunRecord],
    samples: usize,
    log: bool,
) -> Vec<CoverageCurve> {
    let sorted = sort(experiment, records);
    let mut curves: Vec<CoverageCurve> = Vec::new();
    let mut groups: Vec<Vec<&RunRecord>> = Vec::new();
    for r in sorted.into_iter().filter(|r| !r.percent_steps.is_empty()) {
        let same = curves.last().is_some_and(|c| {
            c.environment == r.environment
                && c.strategy == r.strategy
                && c.values == r.values
                && c.robots == r.robots
        });
        if !same {
            curves.push(CoverageCurve {
                environment: r.environment.clone(),
                strategy: r.strategy.clone(),
                values: r.values.clone(),
                robots: r.robots,
                runs: 0,
                points: Vec::new(),
            });
            groups.push(Vec::new());
        }
        groups.last_mut().expect("pushed above").push(r);
    }
    for (curve, runs) in curves.iter_mut().zip(&groups) {
        curve.runs = runs.len();
        let end = runs
            .iter()
            .filter_map(|r| r.percent_steps.last().copied())
            .max()
            .unwrap_or(0)
            .max(1);
        let n = samples.max(2);
        let mut steps: Vec<u64> = (0..n)
            .map(|k| {
                let f = k as f64 / (n - 1) as f64;
                if log {
                    (end as f64).powf(f).round() as u64
                } else {
                    (f * end as f64).round() as u64
                }
            })
            .collect();
        steps.dedup();
        curve.points = steps
            .into_iter()
            .map(|t| {
                let known: usize = runs
                    .iter()
                    .map(|r| {
                        r.percent_steps
                            .partition_point(|&s| s <= t)
                            .saturating_sub(1)
                    })
                    .sum();
                (t, known as f64 / (100 * runs.len()) as f64)
            })
            .collect();
    }
    curves
}

/// One measure of a [`SummaryRow`] as a comparison shows it.
#[derive(Clone, Copy)]
pub struct Metric {
    /// The heading, e.g. "Time efficiency (%)".
    pub title: &'static str,
    /// A short name for file names and chart axes.
    pub short: &'static str,
    /// The value of a row, scaled for display.
    pub value: fn(&SummaryRow) -> Option<Estimate>,
    /// Decimal places shown.
    pub digits: usize,
    /// Whether 100 is the reference line (the efficiencies).
    pub percent_of_lone_robot: bool,
    /// Whether the values span orders of magnitude between strategies (steps, energy, t90), so that
    /// a chart wants a logarithmic axis.
    pub log_scale: bool,
}

fn scaled(e: Option<Estimate>, k: f64) -> Option<Estimate> {
    e.map(|e| Estimate {
        mean: k * e.mean,
        ci95: k * e.ci95,
    })
}

/// The measures a comparison of strategies reports, in order: steps, energy, t90, overlap and the two
/// efficiencies (in percent).
pub const METRICS: [Metric; 6] = [
    Metric {
        title: "Steps to complete (mean of complete runs)",
        short: "steps",
        log_scale: true,
        value: |r| r.steps,
        digits: 1,
        percent_of_lone_robot: false,
    },
    Metric {
        title: "Energy (mean of complete runs)",
        short: "energy",
        log_scale: true,
        value: |r| r.energy,
        digits: 1,
        percent_of_lone_robot: false,
    },
    Metric {
        title: "t90: steps until 90% is known",
        short: "t90",
        log_scale: true,
        value: |r| r.t90,
        digits: 1,
        percent_of_lone_robot: false,
    },
    Metric {
        title: "Sensing overlap (%)",
        short: "overlap (%)",
        log_scale: false,
        value: |r| scaled(r.overlap, 100.0),
        digits: 1,
        percent_of_lone_robot: false,
    },
    Metric {
        title: "Time efficiency (%)",
        short: "time efficiency (%)",
        log_scale: false,
        value: |r| scaled(r.time_efficiency, 100.0),
        digits: 1,
        percent_of_lone_robot: true,
    },
    Metric {
        title: "Energy efficiency (%)",
        short: "energy efficiency (%)",
        log_scale: false,
        value: |r| scaled(r.energy_efficiency, 100.0),
        digits: 1,
        percent_of_lone_robot: true,
    },
];

/// Returns the label of a row's group within its environment: the strategy, then the swept values.
pub fn group_label(experiment: &Experiment, row: &SummaryRow) -> String {
    let mut label = row.strategy.clone();
    for (s, v) in experiment.swept.iter().zip(&row.values) {
        let _ = write!(label, " {}={}", s.key, v);
    }
    label
}

/// `compare.md`: for each environment, one table per measure of [`METRICS`] with a line per strategy
/// (and swept values) and a column per team size, then a table of incomplete runs. Means only; the
/// confidence intervals are in `summary.md`. A blank cell has no complete run (or, for the
/// efficiencies, no complete 1-robot run to compare with).
pub fn compare_markdown(experiment: &Experiment, rows: &[SummaryRow]) -> String {
    let mut out = String::new();
    let mut environments: Vec<&str> = Vec::new();
    for r in rows {
        if !environments.contains(&r.environment.as_str()) {
            environments.push(&r.environment);
        }
    }
    for env in environments {
        let here: Vec<&SummaryRow> = rows.iter().filter(|r| r.environment == env).collect();
        let mut robots: Vec<usize> = here.iter().map(|r| r.robots).collect();
        robots.sort_unstable();
        robots.dedup();
        let mut labels: Vec<String> = Vec::new();
        for r in &here {
            let l = group_label(experiment, r);
            if !labels.contains(&l) {
                labels.push(l);
            }
        }
        let _ = writeln!(out, "\n## {env}");
        let table = |out: &mut String, title: &str, cell: &dyn Fn(&SummaryRow) -> String| {
            let _ = writeln!(out, "\n### {env} · {title}\n");
            out.push_str("| strategy |");
            for n in &robots {
                let _ = write!(out, " {n} |");
            }
            out.push_str("\n|---|");
            out.push_str(&"---:|".repeat(robots.len()));
            out.push('\n');
            for l in &labels {
                let _ = write!(out, "| {l} |");
                for &n in &robots {
                    let r = here
                        .iter()
                        .find(|r| r.robots == n && group_label(experiment, r) == *l);
                    let _ = write!(out, " {} |", r.map(|r| cell(r)).unwrap_or_default());
                }
                out.push('\n');
            }
        };
        for m in METRICS {
            table(&mut out, m.title, &|r| num((m.value)(r), 1.0, m.digits).0);
        }
        table(&mut out, "Incomplete runs (of all runs)", &|r| {
            format!("{}/{}", r.incomplete, r.runs)
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimates_match_hand_computation() {
        let e = estimate(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!(e.mean, 2.5);
        // s = sqrt(5/3), t(3) = 3.182, ci = 3.182 * s / 2
        assert!((e.ci95 - 3.182 * (5.0f64 / 3.0).sqrt() / 2.0).abs() < 1e-12);
        assert!(estimate(&[7.0]).unwrap().ci95.is_nan());
        assert_eq!(estimate(&[]), None);
    }

    #[test]
    fn ratio_of_perfectly_paired_samples_has_no_spread() {
        // y = 2x exactly: the ratio is 1/2 in every trial, so the delta-method interval is 0.
        let pairs: Vec<(f64, f64)> = (1..10).map(|i| (i as f64, 2.0 * i as f64)).collect();
        let r = ratio_estimate(&pairs).unwrap();
        assert!((r.mean - 0.5).abs() < 1e-12);
        assert!(r.ci95.abs() < 1e-9);
        let noisy = [(10.0, 5.0), (10.0, 15.0), (10.0, 10.0)];
        let r = ratio_estimate(&noisy).unwrap();
        assert!((r.mean - 1.0).abs() < 1e-12 && r.ci95 > 0.5);
    }

    fn row(strategy: &str, robots: usize, steps: f64, incomplete: usize) -> SummaryRow {
        let e = |mean| Some(Estimate { mean, ci95: 1.0 });
        SummaryRow {
            environment: "maze".into(),
            strategy: strategy.into(),
            values: Vec::new(),
            robots,
            runs: 5,
            incomplete,
            steps: e(steps),
            energy: e(2.0 * steps),
            time_efficiency: if robots == 1 { e(1.0) } else { e(0.875) },
            energy_efficiency: None,
            t90: e(steps - 1.0),
            overlap: e(0.25),
            comm: None,
            balance: None,
        }
    }

    #[test]
    fn comparison_tables_put_strategies_against_team_sizes() {
        let experiment = Experiment::from_toml("maps = ['maze']").unwrap();
        let rows = [
            row("minpos", 1, 100.0, 0),
            row("minpos", 2, 60.0, 1),
            row("burgard", 1, 110.0, 0),
            row("burgard", 2, 58.0, 0),
        ];
        let md = compare_markdown(&experiment, &rows);
        let section = |title: &str| {
            let at = md.find(title).unwrap_or_else(|| panic!("{title} in {md}"));
            md[at..]
                .lines()
                .skip(2)
                .take(4)
                .collect::<Vec<_>>()
                .join("\n")
        };
        assert_eq!(
            section("maze · Steps to complete"),
            "| strategy | 1 | 2 |\n|---|---:|---:|\n| minpos | 100.0 | 60.0 |\n| burgard | 110.0 | 58.0 |"
        );
        assert!(section("maze · Time efficiency").contains("| minpos | 100.0 | 87.5 |"));
        assert!(section("maze · Energy efficiency").contains("| burgard |  |  |"));
        assert!(section("maze · Sensing overlap").contains("| 25.0 | 25.0 |"));
        assert!(section("maze · Incomplete").contains("| minpos | 0/5 | 1/5 |"));
    }

    #[test]
    fn coverage_curves_average_the_runs_step_by_step() {
        let experiment = Experiment::from_toml("maps = ['maze']\nrobots = [1, 2]").unwrap();
        let record = |robots, trial, percent_steps: Vec<u64>| RunRecord {
            environment: "maze".into(),
            strategy: "tang-jarvis".into(),
            robots,
            trial,
            seed: 0,
            start_seed: 0,
            complete: percent_steps.len() == 101,
            reason: String::new(),
            steps: 0,
            energy: 0.0,
            moves: 0,
            stays: 0,
            t50: None,
            t90: None,
            overlap: 0.0,
            explored_cells: 0,
            values: Vec::new(),
            comm: None,
            balance: None,
            percent_steps,
        };
        // Run A reaches p% at step p (complete at 100); run B stops at 50% after step 50 and stays.
        let a: Vec<u64> = (0..=100).collect();
        let b: Vec<u64> = (0..=50).collect();
        let records = [record(2, 0, a.clone()), record(2, 1, b), record(1, 0, a)];
        let curves = coverage_curves(&experiment, &records, 11, false);
        assert_eq!(curves.len(), 2);
        assert_eq!(
            (curves[0].robots, curves[1].robots),
            (1, 2),
            "experiment order"
        );
        let two = &curves[1];
        assert_eq!(two.runs, 2);
        let at = |t: u64| two.points.iter().find(|p| p.0 == t).unwrap().1;
        assert!((at(0) - 0.0).abs() < 1e-12);
        assert!((at(30) - 0.30).abs() < 1e-12);
        assert!((at(80) - (0.8 + 0.5) / 2.0).abs() < 1e-12);
        assert!((at(100) - 0.75).abs() < 1e-12);
        assert_eq!(two.points.last().unwrap().0, 100);
        // On a log axis the samples start at step 1 and spread geometrically.
        let log = coverage_curves(&experiment, &records, 3, true);
        let steps: Vec<u64> = log[1].points.iter().map(|p| p.0).collect();
        assert_eq!(steps, [1, 10, 100]);
    }

    #[test]
    fn t_quantiles() {
        assert_eq!(t95(1), 12.706);
        assert_eq!(t95(30), 2.042);
        assert!((t95(199) - 1.972).abs() < 0.002);
    }
}
