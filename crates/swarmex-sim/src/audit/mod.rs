//! `check = true`: after every step, the simulator verifies what SPEC promises, against its own copy of
//! the world before the step. A broken rule ends the run (`check-failed`) with a [`Violation`] naming the
//! step, the rule and the robots or cells involved. Checking never changes a run: it reads the world and
//! the plans, and keeps its copy to itself.
//!
//! The rules, after each step:
//! - every robot on a free cell of the ground truth, known free while it works; no two robots in one cell, and no two
//!   swapping cells (unless `robots_share_cells`);
//! - every move one cell, diagonal only with `motion = "8"`, never cutting an obstacle's corner (unless
//!   `corner_cutting`); a failed robot does not move;
//! - the energy identity: each working robot pays one move or one stay a step (SPEC 6), a failed one
//!   nothing;
//! - knowledge only grows (with own maps, a failing robot may take with it cells only it knew), and
//!   every known cell is what the ground truth says;
//! - the goal's counter of unknown cells of R and B equals a recount;
//! - on every tenth planning moment of Tang-Jarvis on the shared map, each robot's target, next cell and
//!   fallback equal [`reference::reference_plans`], SPEC 5 read literally.

pub mod reference;

use crate::config::{Connectivity, RunConfig};
use crate::strategy::Plan;
use crate::world::{RobotStats, World};
use swarmex_grid::{Grid, Knowledge, Terrain};

/// Plans are compared with the reference on planning moments at steps that are multiples of this.
pub const REFERENCE_EVERY: u64 = 10;

/// A rule of SPEC broken at some step.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("check failed at step {step}: {rule}: {detail}")]
pub struct Violation {
    /// The step after which the rule did not hold (0: the start).
    pub step: u64,
    /// The rule, in a few words.
    pub rule: &'static str,
    /// Which robots or cells, and what was found.
    pub detail: String,
}

/// The checker of one run: the world as it was before the step being checked.
pub(crate) struct Audit {
    known: Grid<Knowledge>,
    positions: Vec<usize>,
    robots: Vec<RobotStats>,
    /// The literal reading the plans are held to (the strategy's, under the shared map), if any.
    reference: Option<crate::strategy::ReferencePlanner>,
    /// Whether the step about to run plans at a sampled moment.
    sampled: bool,
}

fn broken(step: u64, rule: &'static str, detail: String) -> Result<(), Violation> {
    Err(Violation { step, rule, detail })
}

impl Audit {
    /// The checker of a run with these settings, or `None` when `check` is off.
    pub fn new(config: &RunConfig) -> Option<Audit> {
        config.schedule.check.then(|| Audit {
            known: Grid::new(1, 1, Knowledge::Unknown),
            positions: Vec::new(),
            robots: Vec::new(),
            // The references read SPEC 5 on the shared map: not on own maps, nor on a footprint's
            // configuration space.
            reference: config
                .strategy
                .info()
                .reference
                .filter(|_| !config.comm.is_limited())
                .filter(|_| config.kinds().iter().all(|k| k.radius == 0.0)),
            sampled: false,
        })
    }

    /// Keeps what the step about to run starts from.
    pub fn before(&mut self, world: &World) {
        self.known.clone_from(&world.known);
        self.positions.clone_from(&world.positions);
        self.robots.clone_from(&world.robots);
        self.sampled = world.steps.is_multiple_of(REFERENCE_EVERY);
    }

    /// Checks the step just run: `world` after it, the `plans` it moved by (`planned`: made in it).
    pub fn after(
        &self,
        world: &World,
        plans: &[Plan],
        planned: bool,
        config: &RunConfig,
    ) -> Result<(), Violation> {
        let step = world.steps;
        self.moves(world, config)?;
        self.knowledge(world)?;
        state(world)?;
        let reference = self.reference.filter(|_| self.sampled && planned);
        if let (Some(reference), true) = (reference, world.failures.is_empty()) {
            let expected = reference(&self.known, &self.positions, config);
            for (i, (plan, want)) in plans.iter().zip(&expected).enumerate() {
                let next = plan.next(self.positions[i]);
                if (plan.target, next, plan.fallback) != (want.target, want.next, want.fallback) {
                    let xy = |c: usize| world.truth.xy(c);
                    return broken(
                        step,
                        "the planner differs from SPEC 5 read literally",
                        format!(
                            "robot {i} at {:?}: target {:?} next {:?} fallback {}, the reference {:?} {:?} {}",
                            xy(self.positions[i]),
                            plan.target.map(xy),
                            xy(next),
                            plan.fallback,
                            want.target.map(xy),
                            xy(want.next),
                            want.fallback
                        ),
                    );
                }
            }
        }
        Ok(())
    }

    /// The moves: one cell (up to a robot's speed in a team of kinds, whose moves of one step are
    /// checked as a whole: no further than its moves, each paid for), corners kept, each paid for; then
    /// every pair: no sharing or swapping.
    fn moves(&self, world: &World, config: &RunConfig) -> Result<(), Violation> {
        let (truth, step) = (&world.truth, world.steps);
        let motion = &config.motion;
        let (kinds, kind_of) = (config.kinds(), config.kind_of_robots());
        let made = |i: usize| world.robots[i].moves.saturating_sub(self.robots[i].moves);
        for (i, (&from, &to)) in self.positions.iter().zip(&world.positions).enumerate() {
            let ((fx, fy), (tx, ty)) = (truth.xy(from), truth.xy(to));
            let moved = from != to;
            let speed = u64::from(kinds[kind_of[i]].speed);
            if speed > 1 {
                let (rb, ra) = (&self.robots[i], &world.robots[i]);
                let far = fx.abs_diff(tx).max(fy.abs_diff(ty)) as u64;
                let (m, stayed) = (made(i), ra.stays.saturating_sub(rb.stays));
                let paid = match (rb.failed.is_some() || ra.failed.is_some(), m) {
                    (true, _) => m == 0 && stayed == 0 && !moved,
                    (false, 0) => stayed == 1 && !moved,
                    (false, m) => m <= speed && stayed == 0 && far <= m,
                };
                if !paid || ra.moves < rb.moves || ra.stays < rb.stays {
                    return broken(
                        step,
                        "a robot's moves in a step: more than its speed, further than its moves, or not paid once",
                        format!(
                            "robot {i} (speed {speed}) from ({fx}, {fy}) to ({tx}, {ty}): moves {} -> {}, stays {} -> {}",
                            rb.moves, ra.moves, rb.stays, ra.stays
                        ),
                    );
                }
                continue;
            }
            if fx.abs_diff(tx) > 1 || fy.abs_diff(ty) > 1 {
                return broken(
                    step,
                    "a move of more than one cell",
                    format!("robot {i} from ({fx}, {fy}) to ({tx}, {ty})"),
                );
            }
            let diagonal = fx != tx && fy != ty;
            if diagonal && motion.motion != Connectivity::Eight {
                return broken(
                    step,
                    "a diagonal move with motion = \"4\"",
                    format!("robot {i} from ({fx}, {fy}) to ({tx}, {ty})"),
                );
            }
            if diagonal
                && !motion.corner_cutting
                && (truth[truth.index(tx, fy)] != Terrain::Free
                    || truth[truth.index(fx, ty)] != Terrain::Free)
            {
                return broken(
                    step,
                    "a move cutting an obstacle's corner",
                    format!("robot {i} from ({fx}, {fy}) to ({tx}, {ty})"),
                );
            }
            let (rb, ra) = (&self.robots[i], &world.robots[i]);
            if rb.failed.is_some() {
                if moved || (ra.moves, ra.stays) != (rb.moves, rb.stays) {
                    return broken(step, "a failed robot moved or paid", format!("robot {i}"));
                }
                continue;
            }
            let failed_now = ra.failed.is_some();
            let expected = if failed_now {
                (rb.moves, rb.stays)
            } else {
                (rb.moves + u64::from(moved), rb.stays + u64::from(!moved))
            };
            if (ra.moves, ra.stays) != expected || (failed_now && moved) {
                return broken(
                    step,
                    "the energy identity: a robot's moves and stays do not count this step once",
                    format!(
                        "robot {i}: moves {} -> {}, stays {} -> {}, moved {moved}",
                        rb.moves, ra.moves, rb.stays, ra.stays
                    ),
                );
            }
        }
        if motion.robots_share_cells {
            return Ok(());
        }
        // Every pair: no two robots in one cell, and none swapped by single moves.
        for (i, (&from, &to)) in self.positions.iter().zip(&world.positions).enumerate() {
            for j in 0..i {
                if to == world.positions[j] {
                    let (tx, ty) = truth.xy(to);
                    return broken(
                        step,
                        "two robots in one cell",
                        format!("robots {j} and {i} at ({tx}, {ty})"),
                    );
                }
                let single = made(i) <= 1 && made(j) <= 1;
                if from != to && single && to == self.positions[j] && world.positions[j] == from {
                    return broken(
                        step,
                        "two robots swapped cells",
                        format!("robots {j} and {i}"),
                    );
                }
            }
        }
        Ok(())
    }

    /// Knowledge only grows; with own maps, a robot failing takes with it what only it knew (the
    /// shared map is the union of the working robots' maps, SPEC 12), so cells may then fall back to
    /// unknown, never to the other kind.
    fn knowledge(&self, world: &World) -> Result<(), Violation> {
        let forgetting = world.comm.is_some()
            && self
                .robots
                .iter()
                .zip(&world.robots)
                .any(|(b, a)| b.failed.is_none() && a.failed.is_some());
        for (c, (&was, &now)) in self
            .known
            .cells()
            .iter()
            .zip(world.known.cells())
            .enumerate()
        {
            if !was.is_unknown() && was != now && !(forgetting && now.is_unknown()) {
                let (x, y) = world.truth.xy(c);
                return broken(
                    world.steps,
                    "knowledge shrank or changed",
                    format!("cell ({x}, {y}) was {was:?}, is {now:?}"),
                );
            }
        }
        Ok(())
    }
}

/// What holds of any world: robots on free cells, known free while working, knowledge true to the ground truth, the
/// goal's counter right.
pub(crate) fn state(world: &World) -> Result<(), Violation> {
    let (truth, step) = (&world.truth, world.steps);
    for (i, &p) in world.positions.iter().enumerate() {
        // A failed robot's own map leaves the union (own maps), so its cell may be unknown again.
        let working = world.robots[i].failed.is_none();
        if truth[p] != Terrain::Free || (working && world.known[p] != Knowledge::Free) {
            let (x, y) = truth.xy(p);
            return broken(
                step,
                "a robot off a known free cell",
                format!(
                    "robot {i} at ({x}, {y}): {:?}, known {:?}",
                    truth[p], world.known[p]
                ),
            );
        }
    }
    let mut unknown_goal = 0;
    for c in 0..truth.len() {
        let k = world.known[c];
        if !k.is_unknown() && k != Knowledge::sensed(truth[c]) {
            let (x, y) = truth.xy(c);
            return broken(
                step,
                "knowledge disagrees with the ground truth",
                format!("cell ({x}, {y}) known {k:?}, is {:?}", truth[c]),
            );
        }
        unknown_goal += usize::from(world.goal.contains(c) && k.is_unknown());
    }
    if unknown_goal != world.goal.remaining() {
        return broken(
            step,
            "the goal's counter differs from a recount",
            format!(
                "{} cells of R and B unknown, a recount finds {unknown_goal}",
                world.goal.remaining()
            ),
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::Simulation;

    /// An 8 x 6 room with one obstacle at (3, 2) and robots at (1, 1), (2, 1) and (4, 2) sensing one
    /// cell around: the checker that saw the start, the world after a step in which every robot stayed,
    /// and the settings.
    fn stayed() -> (Audit, World, RunConfig) {
        let mut truth = Grid::new(8, 6, Terrain::Free);
        let wall = truth.index(3, 2);
        truth[wall] = Terrain::Obstacle;
        let mut config = Config::default();
        for (k, v) in [
            ("check", "true"),
            ("robots", "3"),
            ("start", "fixed"),
            ("starts", "[[1, 1], [2, 1], [4, 2]]"),
            ("sensor_range", "1"),
        ] {
            config.set(k, v).unwrap();
        }
        let config = config.resolve(truth.len(), None).unwrap();
        let sim = Simulation::from_settings(truth, &config).unwrap();
        let mut audit = Audit::new(&config).unwrap();
        audit.before(sim.world());
        let mut after = sim.world().clone();
        after.steps += 1;
        for r in &mut after.robots {
            r.stays += 1;
        }
        (audit, after, config)
    }

    /// Moves robot `i` to (x, y) in `w`, counting the move.
    fn moved(w: &mut World, i: usize, x: usize, y: usize) {
        w.positions[i] = w.truth.index(x, y);
        w.robots[i].stays -= 1;
        w.robots[i].moves += 1;
    }

    #[test]
    fn each_broken_rule_is_named() {
        let (audit, after, config) = stayed();
        type Break = fn(&mut World);
        let cases: [(&str, Break); 10] = [
            ("none", |_| {}),
            ("none", |w| moved(w, 2, 4, 3)),
            ("a move of more than one cell", |w| moved(w, 2, 6, 2)),
            ("two robots in one cell", |w| moved(w, 1, 1, 1)),
            ("two robots swapped cells", |w| {
                moved(w, 0, 2, 1);
                moved(w, 1, 1, 1);
            }),
            // (4, 2) to (3, 3) passes the corner of the obstacle at (3, 2).
            ("a move cutting an obstacle's corner", |w| moved(w, 2, 3, 3)),
            (
                "the energy identity: a robot's moves and stays do not count this step once",
                |w| w.robots[2].moves += 1,
            ),
            ("a robot off a known free cell", |w| moved(w, 2, 5, 3)),
            ("knowledge disagrees with the ground truth", |w| {
                let c = w.truth.index(6, 4);
                w.known[c] = Knowledge::Obstacle;
            }),
            ("the goal's counter differs from a recount", |w| {
                let c = w.truth.index(6, 4);
                w.goal.record(c);
            }),
        ];
        for (expected, break_it) in cases {
            let mut w = after.clone();
            break_it(&mut w);
            let found = match audit.after(&w, &[], false, &config) {
                Ok(()) => "none",
                Err(v) => v.rule,
            };
            assert_eq!(found, expected);
        }
        // Knowledge that shrinks: a cell the start sensed, forgotten.
        let mut w = after.clone();
        let c = w.truth.index(4, 1);
        assert_eq!(w.known[c], Knowledge::Free);
        w.known[c] = Knowledge::Unknown;
        let v = audit.after(&w, &[], false, &config).unwrap_err();
        assert_eq!(v.rule, "knowledge shrank or changed");
        assert_eq!(
            v.to_string(),
            "check failed at step 1: knowledge shrank or changed: cell (4, 1) was Free, is Unknown"
        );
    }

    #[test]
    fn a_diagonal_move_on_a_4_connected_grid_is_named() {
        let (mut audit, mut after, mut config) = stayed();
        config.motion.motion = Connectivity::Four;
        audit.reference = None;
        moved(&mut after, 2, 5, 1);
        let v = audit.after(&after, &[], false, &config).unwrap_err();
        assert_eq!(v.rule, "a diagonal move with motion = \"4\"");
    }
}
