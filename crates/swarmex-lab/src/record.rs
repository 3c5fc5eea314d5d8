//! One row of `runs.csv`: what one run was and what it gave.

use crate::experiment::{Experiment, RunSpec};
use swarmex_sim::Report;

/// The fixed columns of `runs.csv`; the swept option keys follow, one column each.
pub const COLUMNS: [&str; 16] = [
    "environment",
    "strategy",
    "robots",
    "trial",
    "seed",
    "start_seed",
    "complete",
    "reason",
    "steps",
    "energy",
    "moves",
    "stays",
    "t50",
    "t90",
    "overlap",
    "explored_cells",
];

/// The columns of an experiment's `runs.csv` and `coverage.csv`, decided once for the experiment (and
/// held by its results folder's [`crate::Store`]): its swept keys, and whether its rows carry the
/// columns of own maps and failures ([`COMM_COLUMNS`]) and of Explore-Bench's metrics
/// ([`BALANCE_COLUMNS`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Schema {
    /// The swept keys, in the experiment's order: one column each.
    pub swept: Vec<String>,
    /// Whether rows have [`COMM_COLUMNS`] ([`Experiment::tracks_comm`]).
    pub comm: bool,
    /// Whether rows have [`BALANCE_COLUMNS`] ([`Experiment::tracks_balance`]).
    pub balance: bool,
}

impl Schema {
    /// Returns the columns of `experiment`'s rows.
    pub fn of(experiment: &Experiment) -> Schema {
        Schema {
            swept: experiment.swept.iter().map(|s| s.key.clone()).collect(),
            comm: experiment.tracks_comm(),
            balance: experiment.tracks_balance(),
        }
    }

    /// Returns the header of `runs.csv`.
    pub fn header(&self) -> Vec<String> {
        let comm = COMM_COLUMNS.iter().filter(|_| self.comm);
        let balance = BALANCE_COLUMNS.iter().filter(|_| self.balance);
        COLUMNS
            .iter()
            .map(|c| c.to_string())
            .chain(self.swept.iter().cloned())
            .chain(comm.chain(balance).map(|c| c.to_string()))
            .collect()
    }

    /// Returns the header of `coverage.csv`.
    pub fn coverage_header(&self) -> Vec<String> {
        ["environment", "strategy", "robots", "trial"]
            .iter()
            .map(|c| c.to_string())
            .chain(self.swept.iter().cloned())
            .chain(["percent_steps".to_string()])
            .collect()
    }
}

/// The columns `runs.csv` adds, after the swept options, for an experiment whose runs may keep own maps
/// or fail robots ([`Experiment::tracks_comm`]): the number of failures and each (robot@step, spaces
/// between), the mean links per step, the mean share of steps a robot was in contact, the smallest
/// share of R and B a robot's own map held at the end, the step every working robot knew them all, the
/// cells sent over the links, the mean age of the records planned with, and with a base station the
/// steps it knew 90% and all of R and B.
pub const COMM_COLUMNS: [&str; 10] = [
    "failed",
    "failures",
    "links_per_step",
    "contact",
    "goal_known_min",
    "all_know_step",
    "cells_sent",
    "record_age",
    "base_knows_90",
    "base_knows_100",
];

/// The columns `runs.csv` adds, after those of own maps, for an experiment that uses Explore-Bench's
/// options or planners ([`Experiment::tracks_balance`]): the mean of the robots' explored shares (of R
/// and B, each robot's own sensing) and their spread, Explore-Bench's balance metric.
pub const BALANCE_COLUMNS: [&str; 2] = ["explored_mean", "explored_std"];

/// What Explore-Bench's metrics add to a run's row ([`BALANCE_COLUMNS`]); empty where the run did not
/// keep each robot's sensed cells.
#[derive(Clone, Debug, PartialEq)]
pub struct BalanceColumns {
    /// The mean over robots of the share of R and B each sensed itself.
    pub explored_mean: Option<f64>,
    /// Their population standard deviation (the report's `balance`).
    pub explored_std: Option<f64>,
}

impl BalanceColumns {
    /// Returns the columns of a run's report.
    pub fn of(report: &Report) -> Self {
        let shares: Vec<f64> = report.robots.iter().filter_map(|r| r.explored).collect();
        BalanceColumns {
            explored_mean: (!shares.is_empty())
                .then(|| shares.iter().sum::<f64>() / shares.len() as f64),
            explored_std: report.balance,
        }
    }

    fn fields(&self) -> Vec<String> {
        let text = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
        vec![text(self.explored_mean), text(self.explored_std)]
    }

    fn from_fields(fields: &[&str]) -> Result<Self, String> {
        let num = |i: usize| -> Result<Option<f64>, String> {
            if fields[i].is_empty() {
                return Ok(None);
            }
            fields[i]
                .parse()
                .map(Some)
                .map_err(|_| format!("{}: {:?} is not a number", BALANCE_COLUMNS[i], fields[i]))
        };
        Ok(BalanceColumns {
            explored_mean: num(0)?,
            explored_std: num(1)?,
        })
    }
}

/// What a run of own maps or failures adds to its row ([`COMM_COLUMNS`]).
#[derive(Clone, Debug, PartialEq)]
pub struct CommColumns {
    /// Robots that failed.
    pub failed: usize,
    /// Each failure as `robot@step`, separated by spaces.
    pub failures: String,
    /// Mean links per step (0 under the shared map).
    pub links_per_step: f64,
    /// Mean share of its working steps a robot was linked (1 under the shared map).
    pub contact: f64,
    /// The smallest share of R and B one robot's own map held at the end (the union's share under the
    /// shared map).
    pub goal_known_min: f64,
    /// The step at which every working robot's map first held R and B.
    pub all_know_step: Option<u64>,
    /// The cells that reached a robot or the base over the links (0 under the shared map).
    pub cells_sent: u64,
    /// The mean age of the records of others the robots planned with (0 under the shared map).
    pub record_age: f64,
    /// With a base station: the first step it knew 90% of R and B.
    pub base_knows_90: Option<u64>,
    /// With a base station: the first step it knew all of R and B.
    pub base_knows_100: Option<u64>,
}

impl CommColumns {
    /// Returns the columns of a run's report.
    pub fn of(report: &Report) -> Self {
        let failures = report.failures.as_deref().unwrap_or_default();
        let shared = 1.0 - report.goal_unknown as f64 / report.goal_cells.max(1) as f64;
        let comm = report.comm.as_ref();
        CommColumns {
            failed: failures.len(),
            failures: failures
                .iter()
                .map(|f| format!("{}@{}", f.robot, f.step))
                .collect::<Vec<_>>()
                .join(" "),
            links_per_step: comm.map_or(0.0, |c| c.links_per_step),
            contact: comm.map_or(1.0, |c| c.contact),
            goal_known_min: report
                .robots
                .iter()
                .filter(|r| r.failed.is_none())
                .filter_map(|r| r.goal_known)
                .reduce(f64::min)
                .unwrap_or(shared),
            all_know_step: match comm {
                Some(c) => c.all_know_step,
                None => report.complete.then_some(report.steps),
            },
            cells_sent: comm.map_or(0, |c| c.cells_sent),
            record_age: comm.map_or(0.0, |c| c.record_age),
            base_knows_90: comm.and_then(|c| c.base_knows.as_ref()?.step_90),
            base_knows_100: comm.and_then(|c| c.base_knows.as_ref()?.step_100),
        }
    }

    fn fields(&self) -> Vec<String> {
        let step = |s: Option<u64>| s.map(|s| s.to_string()).unwrap_or_default();
        vec![
            self.failed.to_string(),
            self.failures.clone(),
            self.links_per_step.to_string(),
            self.contact.to_string(),
            self.goal_known_min.to_string(),
            step(self.all_know_step),
            self.cells_sent.to_string(),
            self.record_age.to_string(),
            step(self.base_knows_90),
            step(self.base_knows_100),
        ]
    }

    fn from_fields(fields: &[&str]) -> Result<Self, String> {
        let num = |i: usize| -> Result<f64, String> {
            fields[i]
                .parse()
                .map_err(|_| format!("{}: {:?} is not a number", COMM_COLUMNS[i], fields[i]))
        };
        let step = |i: usize| -> Result<Option<u64>, String> {
            match fields[i].is_empty() {
                true => Ok(None),
                false => num(i).map(|s| Some(s as u64)),
            }
        };
        Ok(CommColumns {
            failed: num(0)? as usize,
            failures: fields[1].to_string(),
            links_per_step: num(2)?,
            contact: num(3)?,
            goal_known_min: num(4)?,
            all_know_step: step(5)?,
            cells_sent: num(6)? as u64,
            record_age: num(7)?,
            base_knows_90: step(8)?,
            base_knows_100: step(9)?,
        })
    }
}

/// One run's row.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    /// The map's name.
    pub environment: String,
    /// The strategy's name.
    pub strategy: String,
    /// Team size.
    pub robots: usize,
    /// Trial number, from 0.
    pub trial: usize,
    /// The run's seed.
    pub seed: u64,
    /// The run's start seed.
    pub start_seed: u64,
    /// Whether the exploration finished.
    pub complete: bool,
    /// Why it stopped incomplete (empty when complete).
    pub reason: String,
    /// Steps taken.
    pub steps: u64,
    /// Energy paid by the whole team.
    pub energy: f64,
    /// Moves of the whole team.
    pub moves: u64,
    /// Stays of the whole team.
    pub stays: u64,
    /// Steps until half of R and B was known.
    pub t50: Option<u64>,
    /// Steps until 90% of R and B was known.
    pub t90: Option<u64>,
    /// Share of the sensed cells that two or more robots sensed.
    pub overlap: f64,
    /// Known cells at the end.
    pub explored_cells: usize,
    /// The value of each swept option, as text, in the experiment's sweep order.
    pub values: Vec<String>,
    /// Own maps and failures, for an experiment that tracks them.
    pub comm: Option<CommColumns>,
    /// Explore-Bench's per-robot metrics, for an experiment that tracks them.
    pub balance: Option<BalanceColumns>,
    /// Coverage over time (kept in `coverage.csv`, not `runs.csv`): entry p is the first step at which
    /// p% of R and B was known, up to the highest whole percent reached; empty when not recorded.
    pub percent_steps: Vec<u64>,
}

/// The identity of a run within its experiment: everything but the outcome.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RunKey {
    /// The map's name.
    pub environment: String,
    /// The strategy's name.
    pub strategy: String,
    /// Swept values as text.
    pub values: Vec<String>,
    /// Team size.
    pub robots: usize,
    /// Trial number.
    pub trial: usize,
}

impl RunKey {
    /// Returns the identity of `spec`'s run.
    pub fn of(experiment: &Experiment, spec: &RunSpec) -> RunKey {
        RunKey {
            environment: experiment.maps[spec.map].clone(),
            strategy: strategy_name(experiment, spec.strategy),
            values: spec
                .values
                .iter()
                .enumerate()
                .map(|(k, &v)| experiment.value_text(k, v))
                .collect(),
            robots: spec.robots,
            trial: spec.trial,
        }
    }
}

impl RunRecord {
    /// Builds the row of `spec`'s run from its report, with the columns of `schema`.
    pub fn new(experiment: &Experiment, schema: &Schema, spec: &RunSpec, report: &Report) -> Self {
        let key = RunKey::of(experiment, spec);
        RunRecord {
            environment: key.environment,
            strategy: key.strategy,
            robots: spec.robots,
            trial: spec.trial,
            seed: spec.config.seed,
            start_seed: spec.config.start_seed.unwrap_or(spec.config.seed),
            complete: report.complete,
            reason: report.reason.unwrap_or("").to_string(),
            steps: report.steps,
            energy: report.energy,
            moves: report.moves,
            stays: report.stays,
            t50: report.t50,
            t90: report.t90,
            overlap: report.overlap,
            explored_cells: report.explored_cells,
            values: key.values,
            comm: schema.comm.then(|| CommColumns::of(report)),
            balance: schema.balance.then(|| BalanceColumns::of(report)),
            percent_steps: report.percent_steps.clone(),
        }
    }

    /// Returns the run's identity.
    pub fn key(&self) -> RunKey {
        RunKey {
            environment: self.environment.clone(),
            strategy: self.strategy.clone(),
            values: self.values.clone(),
            robots: self.robots,
            trial: self.trial,
        }
    }

    /// Returns the row's fields as text, in column order.
    pub fn fields(&self) -> Vec<String> {
        let opt = |v: Option<u64>| v.map(|x| x.to_string()).unwrap_or_default();
        let mut out = vec![
            self.environment.clone(),
            self.strategy.clone(),
            self.robots.to_string(),
            self.trial.to_string(),
            self.seed.to_string(),
            self.start_seed.to_string(),
            self.complete.to_string(),
            self.reason.clone(),
            self.steps.to_string(),
            self.energy.to_string(),
            self.moves.to_string(),
            self.stays.to_string(),
            opt(self.t50),
            opt(self.t90),
            self.overlap.to_string(),
            self.explored_cells.to_string(),
        ];
        out.extend(self.values.iter().cloned());
        if let Some(c) = &self.comm {
            out.extend(c.fields());
        }
        if let Some(b) = &self.balance {
            out.extend(b.fields());
        }
        out
    }

    /// Reads a row with the columns of `schema` from its fields, or says which field is wrong.
    pub fn from_fields(fields: &[&str], schema: &Schema) -> Result<RunRecord, String> {
        let (sweeps, comm, balance) = (schema.swept.len(), schema.comm, schema.balance);
        let comm_len = if comm { COMM_COLUMNS.len() } else { 0 };
        let extra = comm_len + if balance { BALANCE_COLUMNS.len() } else { 0 };
        if fields.len() != COLUMNS.len() + sweeps + extra {
            return Err(format!(
                "expected {} fields, found {}",
                COLUMNS.len() + sweeps + extra,
                fields.len()
            ));
        }
        fn num<T: std::str::FromStr>(fields: &[&str], i: usize) -> Result<T, String> {
            fields[i]
                .parse()
                .map_err(|_| format!("{}: {:?} is not a number", COLUMNS[i], fields[i]))
        }
        let opt = |i: usize| -> Result<Option<u64>, String> {
            if fields[i].is_empty() {
                Ok(None)
            } else {
                num(fields, i).map(Some)
            }
        };
        Ok(RunRecord {
            environment: fields[0].to_string(),
            strategy: fields[1].to_string(),
            robots: num(fields, 2)?,
            trial: num(fields, 3)?,
            seed: num(fields, 4)?,
            start_seed: num(fields, 5)?,
            complete: match fields[6] {
                "true" => true,
                "false" => false,
                other => return Err(format!("complete: {other:?} is not true or false")),
            },
            reason: fields[7].to_string(),
            steps: num(fields, 8)?,
            energy: num(fields, 9)?,
            moves: num(fields, 10)?,
            stays: num(fields, 11)?,
            t50: opt(12)?,
            t90: opt(13)?,
            overlap: num(fields, 14)?,
            explored_cells: num(fields, 15)?,
            values: fields[COLUMNS.len()..COLUMNS.len() + sweeps]
                .iter()
                .map(|s| s.to_string())
                .collect(),
            comm: if comm {
                Some(CommColumns::from_fields(&fields[COLUMNS.len() + sweeps..])?)
            } else {
                None
            },
            balance: if balance {
                Some(BalanceColumns::from_fields(
                    &fields[COLUMNS.len() + sweeps + comm_len..],
                )?)
            } else {
                None
            },
            percent_steps: Vec::new(),
        })
    }

    /// Returns the row of `coverage.csv`: the run's identity, then its percent steps separated by
    /// spaces.
    pub fn coverage_fields(&self) -> Vec<String> {
        let mut out = vec![
            self.environment.clone(),
            self.strategy.clone(),
            self.robots.to_string(),
            self.trial.to_string(),
        ];
        out.extend(self.values.iter().cloned());
        let steps: Vec<String> = self.percent_steps.iter().map(u64::to_string).collect();
        out.push(steps.join(" "));
        out
    }
}

/// Reads a row of `coverage.csv` with the columns of `schema` into the run's identity and its percent
/// steps, or says what is wrong.
pub fn coverage_from_fields(
    fields: &[&str],
    schema: &Schema,
) -> Result<(RunKey, Vec<u64>), String> {
    let sweeps = schema.swept.len();
    if fields.len() != 5 + sweeps {
        return Err(format!(
            "expected {} fields, found {}",
            5 + sweeps,
            fields.len()
        ));
    }
    let num = |i: usize, name: &str| {
        fields[i]
            .parse::<usize>()
            .map_err(|_| format!("{name}: {:?} is not a number", fields[i]))
    };
    let key = RunKey {
        environment: fields[0].to_string(),
        strategy: fields[1].to_string(),
        robots: num(2, "robots")?,
        trial: num(3, "trial")?,
        values: fields[4..4 + sweeps]
            .iter()
            .map(|s| s.to_string())
            .collect(),
    };
    let steps = fields[4 + sweeps]
        .split_whitespace()
        .map(|t| {
            t.parse::<u64>()
                .map_err(|_| format!("percent_steps: {t:?} is not a number"))
        })
        .collect::<Result<Vec<u64>, String>>()?;
    if steps.len() > 101 || steps.windows(2).any(|w| w[0] > w[1]) {
        return Err("percent_steps: expected at most 101 steps, never decreasing".into());
    }
    Ok((key, steps))
}

/// The command-line name of strategy `s` of an experiment.
pub fn strategy_name(experiment: &Experiment, s: usize) -> String {
    experiment.strategies[s].name().to_string()
}
