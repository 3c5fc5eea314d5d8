//! The outcome of a run: [`Report`], with each robot's share and what own maps add, built from the world
//! at the end (or at any step).

use crate::config::{Failure, RunConfig};
use crate::end::End;
use crate::world::World;
use serde::Serialize;

/// One robot's share of a [`Report`].
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct RobotReport {
    /// Its kind's name, in a team of kinds (`team`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
    /// Start cell `[x, y]`.
    pub start: [usize; 2],
    /// Final cell `[x, y]`.
    pub end: [usize; 2],
    /// Moves it made (one a step, or up to its speed in a team of kinds).
    pub moves: u64,
    /// Steps in which it stayed.
    pub stays: u64,
    /// Energy it paid.
    pub energy: f64,
    /// The step it failed in, when it did (only with failures).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failed: Option<u64>,
    /// The share of the steps it worked in which it was linked to another robot (only with own maps).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact: Option<f64>,
    /// The share of R and B its own map holds at the end (only with own maps).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_known: Option<f64>,
    /// The share of R and B it sensed itself (Explore-Bench's per-robot explored ratio), where the run
    /// keeps each robot's sensed cells ([`crate::Coverage::keeps_own`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub explored: Option<f64>,
}

/// What a run with own maps adds to its [`Report`] (SPEC 11).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct CommReport {
    /// The mean number of links at a step's exchange.
    pub links_per_step: f64,
    /// The number of links at each step's exchange, step 1 first.
    pub links: Vec<u32>,
    /// The mean over robots of the share of the steps each worked in which it was linked.
    pub contact: f64,
    /// The first step (0: the start) at which every working robot's own map held all of R and B.
    pub all_know_step: Option<u64>,
    /// The cells that reached a robot (or the base) over the links, each once per receiver.
    pub cells_sent: u64,
    /// The mean age, in steps, of the records of other robots the robots planned with.
    pub record_age: f64,
    /// With a base station: the first steps at which its map held 90% and all of R and B.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base_knows: Option<BaseKnows>,
}

/// When a base station knew R and B (SPEC 11).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct BaseKnows {
    /// The base's cell `[x, y]`.
    pub cell: [usize; 2],
    /// The first step at which its map held 90% of R and B.
    pub step_90: Option<u64>,
    /// The first step at which its map held all of them.
    pub step_100: Option<u64>,
    /// The share of R and B its map holds at the end.
    pub goal_known: f64,
}

/// A run's times in seconds (`step_seconds`, SPEC 13).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Seconds {
    /// The seconds a step stands for.
    pub step_seconds: f64,
    /// The exploration time T.
    pub time: f64,
    /// Until half of R and B was known.
    pub t50: Option<f64>,
    /// Until 90% of R and B was known.
    pub t90: Option<f64>,
}

/// The outcome of a run.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Report {
    /// True when the exploration finished (SPEC 8).
    pub complete: bool,
    /// Why an incomplete run stopped (`max-steps`, `stall` or `all-failed`), `None` when complete.
    pub reason: Option<&'static str>,
    /// With `stop_coverage` below 1, the rule that ended the run: `coverage` (that share of R and B
    /// known), `all-known` (all of it, in the same step), or `incomplete` (see `reason`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop: Option<&'static str>,
    /// With `check = true`, the rule a step broke (the run's `reason` is then `check-failed`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub violation: Option<String>,
    /// Steps taken: the time T of a complete run.
    pub steps: u64,
    /// Energy paid by all robots: the energy E.
    pub energy: f64,
    /// Moves of all robots.
    pub moves: u64,
    /// Stays of all robots.
    pub stays: u64,
    /// Known cells at the end (free and obstacle).
    pub explored_cells: usize,
    /// Cells of R and B, the cells a complete exploration must know.
    pub goal_cells: usize,
    /// Cells of R and B still unknown at the end.
    pub goal_unknown: usize,
    /// Steps until half of R and B was known (`None` if never).
    pub t50: Option<u64>,
    /// Steps until 90% of R and B was known (`None` if never).
    pub t90: Option<u64>,
    /// Share of the sensed cells that two or more robots sensed.
    pub overlap: f64,
    /// The spread (population standard deviation) of the robots' `explored` shares: Explore-Bench's
    /// balance metric, 0 when every robot sensed as much; present with them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub balance: Option<f64>,
    /// Coverage over time: entry p is the first step at which at least p% of R and B was known, for
    /// p = 0, 1, ... up to the highest whole percent reached (101 entries when complete).
    pub percent_steps: Vec<u64>,
    /// The times in seconds, with `step_seconds`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seconds: Option<Seconds>,
    /// Each robot, robot 0 first.
    pub robots: Vec<RobotReport>,
    /// Each failure (robot, step) in the order they happened; present when the run may fail robots.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failures: Option<Vec<Failure>>,
    /// Links and own maps; present with a finite `comm_range` or `comm_line_of_sight`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comm: Option<CommReport>,
    /// Every configuration value used, map-dependent defaults filled in.
    pub config: RunConfig,
}

/// Builds the report of `world` so far under `config`, ended by `end` (`None` while it runs); `failing`
/// says whether robots may fail in the run (then the report lists its failures).
pub(crate) fn build(world: &World, config: &RunConfig, end: Option<End>, failing: bool) -> Report {
    let w = world;
    let (kinds, kind_of) = (config.kinds(), config.kind_of_robots());
    let named = !config.team.is_uniform();
    let robots: Vec<RobotReport> = w
        .robots
        .iter()
        .zip(&w.positions)
        .zip(&kind_of)
        .map(|((r, &pos), &k)| {
            let (sx, sy) = w.truth.xy(r.start);
            let (ex, ey) = w.truth.xy(pos);
            let (mc, sc) = (kinds[k].move_cost, kinds[k].stay_cost);
            RobotReport {
                kind: named.then(|| kinds[k].name.clone()),
                start: [sx, sy],
                end: [ex, ey],
                moves: r.moves,
                stays: r.stays,
                energy: r.energy(mc, sc),
                failed: r.failed,
                contact: None,
                goal_known: None,
                explored: None,
            }
        })
        .collect();
    let mut robots = robots;
    let mut balance = None;
    if let Some(own) = &w.coverage.own {
        let goal = crate::comm::bit_set(w.truth.len(), |c| w.goal.contains(c));
        let total = w.goal.total().max(1) as f64;
        for (i, r) in robots.iter_mut().enumerate() {
            r.explored = Some(own.count_in(i, &goal) as f64 / total);
        }
        let shares: Vec<f64> = robots.iter().filter_map(|r| r.explored).collect();
        let mean = shares.iter().sum::<f64>() / shares.len() as f64;
        let var = shares.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / shares.len() as f64;
        balance = Some(var.sqrt());
    }
    let comm = w.comm.as_ref().map(|net| {
        for (i, r) in robots.iter_mut().enumerate() {
            let worked = net.working_steps[i];
            r.contact = Some(share(net.contact_steps[i], worked));
            r.goal_known = Some(net.goal_share(i, w.goal.total()));
        }
        let links: u64 = net.links_per_step.iter().map(|&l| u64::from(l)).sum();
        CommReport {
            links_per_step: share(links, net.links_per_step.len() as u64),
            links: net.links_per_step.clone(),
            contact: robots.iter().filter_map(|r| r.contact).sum::<f64>() / robots.len() as f64,
            all_know_step: net.all_know,
            cells_sent: net.cells_sent,
            record_age: net.mean_record_age(),
            base_knows: net.base().map(|(node, cell)| {
                let (x, y) = w.truth.xy(cell);
                BaseKnows {
                    cell: [x, y],
                    step_90: net.base_knows[0],
                    step_100: net.base_knows[1],
                    goal_known: net.goal_share(node, w.goal.total()),
                }
            }),
        }
    });
    Report {
        complete: matches!(end, Some(End::Complete | End::Coverage)),
        stop: (config.schedule.stop_coverage < 1.0).then_some(match end {
            Some(End::Coverage) => "coverage",
            Some(End::Complete) => "all-known",
            _ => "incomplete",
        }),
        reason: end.and_then(End::reason),
        violation: None,
        steps: w.steps,
        energy: robots.iter().map(|r| r.energy).sum(),
        moves: robots.iter().map(|r| r.moves).sum(),
        stays: robots.iter().map(|r| r.stays).sum(),
        explored_cells: w.known_cells(),
        goal_cells: w.goal.total(),
        goal_unknown: w.goal.remaining(),
        t50: w.coverage.t50,
        t90: w.coverage.t90,
        overlap: w.coverage.overlap(),
        balance,
        percent_steps: w.coverage.percent_steps.clone(),
        seconds: config.schedule.step_seconds.map(|s| Seconds {
            step_seconds: s,
            time: w.steps as f64 * s,
            t50: w.coverage.t50.map(|t| t as f64 * s),
            t90: w.coverage.t90.map(|t| t as f64 * s),
        }),
        robots,
        failures: failing.then(|| w.failures.clone()),
        comm,
        config: config.clone(),
    }
}

/// Returns `part / whole` (0 when `whole` is 0).
fn share(part: u64, whole: u64) -> f64 {
    if whole == 0 {
        0.0
    } else {
        part as f64 / whole as f64
    }
}
