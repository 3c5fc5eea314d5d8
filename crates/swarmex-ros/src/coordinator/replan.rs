//! One replanning: the snapshot (the planning map within the boundary, the robots on their cells), the
//! strategy's targets through `swarmex_lab::plan_once` (what `swarmex plan` calls), the blacklist, the
//! commands, and the reason exploration ends when no robot has a target.

use super::{Command, Coordinator, Goal};
use crate::frames::Pose2;
use crate::markers::Picture;
use crate::occupancy::{neighbours4, PlanningMap};
use crate::params::Mode;
use serde::Serialize;
use swarmex_grid::{Grid, Knowledge};

/// One planning: the snapshot as `swarmex plan` reads it, and the targets it gave.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanRecord {
    /// What was planned from.
    pub snapshot: SnapshotRows,
    /// The planned robots' namespaces, in the snapshot's order.
    pub namespaces: Vec<String>,
    /// Each one's target `[x, y]`, or none.
    pub targets: Vec<Option<[usize; 2]>>,
}

/// A snapshot as `swarmex plan` reads it: the rows (`#` obstacle, `.` free, `?` unknown; row 0 at the
/// map's origin) and each planned robot's `[x, y]`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SnapshotRows {
    /// The map, a string a row.
    pub rows: Vec<String>,
    /// The robots' cells.
    pub robots: Vec<[usize; 2]>,
}

/// How many times a robot whose target is blacklisted for it is planned again with its blacklist
/// closed.
const BLACKLIST_ROUNDS: usize = 3;

impl Coordinator {
    pub(super) fn replan(&mut self, now: f64, out: &mut Vec<Command>) {
        let Some(planning) = self.take_planning_map() else {
            return;
        };
        self.replan_on(&planning, now, out);
        self.planning = Some(planning);
    }

    fn replan_on(&mut self, planning: &PlanningMap, now: f64, out: &mut Vec<Command>) {
        let mut known = planning.known.clone();
        if let Some(boundary) = &self.boundary {
            for c in 0..known.len() {
                let (x, y) = planning.placement.centre(known.xy(c).0, known.xy(c).1);
                if !crate::occupancy::inside_polygon(boundary, x, y) {
                    known[c] = Knowledge::Obstacle;
                }
            }
        }
        // The robots with a pose on the map, each on a cell of its own.
        let mut planned: Vec<usize> = Vec::new();
        let mut positions: Vec<usize> = Vec::new();
        for r in 0..self.robots.len() {
            let Some((pose, _)) = self.robots[r].pose else {
                continue;
            };
            if self.robots[r].unresponsive() {
                continue;
            }
            let ns = self.params.robots[r].clone();
            let Some(cell) = planning.placement.cell_in(&known, pose.x, pose.y) else {
                self.say_once(
                    format!("off map {ns}"),
                    format!(
                        "{ns}: at ({:.2}, {:.2}), outside the map: planned without it",
                        pose.x, pose.y
                    ),
                );
                continue;
            };
            if let Some(k) = positions.iter().position(|&p| p == cell) {
                let other = self.params.robots[planned[k]].clone();
                self.say_once(
                    format!("shared {ns} {other}"),
                    format!(
                        "{ns}: on the same planning cell as {other}: planned without it this time"
                    ),
                );
                continue;
            }
            planned.push(r);
            positions.push(cell);
        }
        if planned.is_empty() {
            let unseen = self.robots.iter().filter(|r| r.pose.is_none()).count();
            let mute = self.robots.iter().filter(|r| r.unresponsive()).count();
            self.say_once(
                format!("no robots {unseen} {mute}"),
                format!(
                    "no robot to plan ({unseen} without a pose, {mute} not answering): waiting"
                ),
            );
            return;
        }
        for &p in &positions {
            planning.clear_around(&mut known, p);
            known[p] = Knowledge::Free;
        }
        let settings = match self
            .config
            .resolve(known.len(), Some(planning.placement.resolution))
        {
            Ok(s) => s,
            Err(e) => {
                self.say_once(format!("config {e}"), format!("cannot plan: {e}"));
                return;
            }
        };
        let targets = self.targets(
            &settings,
            &known,
            &planning.placement,
            &planned,
            &positions,
            now,
        );
        let centre = |c: usize| planning.placement.centre(known.xy(c).0, known.xy(c).1);
        let frontiers = frontier_cells(&known);
        out.push(Command::Show(Picture {
            cell: planning.placement.resolution,
            frontiers: frontiers.iter().map(|&c| centre(c)).collect(),
            targets: planned
                .iter()
                .zip(&targets)
                .filter_map(|(&r, t)| Some((r, centre((*t)?))))
                .collect(),
            blacklist: self
                .robots
                .iter()
                .flat_map(|r| r.blacklist.iter())
                .filter(|b| now < b.until)
                .map(|b| (b.x, b.y, b.radius))
                .collect(),
        }));
        for (k, &r) in planned.iter().enumerate() {
            let from = self.robots[r].pose.expect("planned robots have poses").0;
            match targets[k] {
                Some(t) => {
                    let (x, y) = centre(t);
                    let same = self.robots[r].goal.as_ref().is_some_and(|g| {
                        (g.pose.x - x).hypot(g.pose.y - y) < planning.placement.resolution / 2.0
                    });
                    if same {
                        continue;
                    }
                    let pose = Pose2 {
                        x,
                        y,
                        yaw: (y - from.y).atan2(x - from.x),
                    };
                    // A goal that replaces one the robot still follows keeps its progress mark: a robot
                    // that does not move times out however often its target changes.
                    let (progress_at, progress_from) = match &self.robots[r].goal {
                        Some(g) => (g.progress_at, g.progress_from),
                        None => (now, Some(from)),
                    };
                    self.robots[r].goal = Some(Goal {
                        pose,
                        home: false,
                        progress_at,
                        progress_from,
                    });
                    out.push(match self.params.mode {
                        Mode::Drive => Command::Navigate { robot: r, pose },
                        Mode::Advise => Command::Advise { robot: r, pose },
                    });
                }
                None => {
                    if self.robots[r].goal.take().is_some() && self.params.mode == Mode::Drive {
                        out.push(Command::Cancel { robot: r });
                    }
                }
            }
        }
        if targets.iter().all(Option::is_none) {
            let reason = self.end_reason(&known, &frontiers, &positions, now);
            self.say(format!("exploration ended: {reason}"));
            out.push(Command::Status(format!("ended: {reason}")));
            self.ended = Some(reason);
            if self.params.return_to_init {
                self.send_home(now, out);
            }
        }
    }

    /// Each planned robot's target, its blacklist kept: the team is planned on the snapshot; a robot
    /// sent into its own blacklist is planned again with its blacklist's unknown cells closed (up to
    /// [`BLACKLIST_ROUNDS`] times, on the snapshot with every such robot's blacklist closed); and robots
    /// left without a target while one was turned away, whose plans the turned-away robot's claims may
    /// have emptied, are planned again among themselves on the open snapshot.
    fn targets(
        &mut self,
        settings: &swarmex_sim::RunConfig,
        known: &Grid<Knowledge>,
        placement: &crate::occupancy::Placement,
        planned: &[usize],
        positions: &[usize],
        now: f64,
    ) -> Vec<Option<usize>> {
        let centre = |c: usize| placement.centre(known.xy(c).0, known.xy(c).1);
        let shuns = |this: &Self, k: usize, t: Option<usize>| {
            t.is_some_and(|t| {
                let (x, y) = centre(t);
                this.robots[planned[k]].shuns(x, y, now)
            })
        };
        let mut targets = self.plan(settings, known, planned, positions);
        let mut turned_away = vec![false; planned.len()];
        for _ in 0..BLACKLIST_ROUNDS {
            let shunned: Vec<usize> = (0..planned.len())
                .filter(|&k| shuns(self, k, targets[k]))
                .collect();
            if shunned.is_empty() {
                break;
            }
            // Its blacklist's unknown cells are closed, not its free ones: it may not be sent there,
            // but it may pass.
            let mut closed = known.clone();
            for c in 0..closed.len() {
                let (x, y) = centre(c);
                if closed[c] == Knowledge::Unknown
                    && shunned
                        .iter()
                        .any(|&k| self.robots[planned[k]].shuns(x, y, now))
                {
                    closed[c] = Knowledge::Obstacle;
                }
            }
            let again = self.plan(settings, &closed, planned, positions);
            for &k in &shunned {
                turned_away[k] = true;
                targets[k] = again[k];
            }
        }
        for (k, target) in targets.iter_mut().enumerate() {
            if shuns(self, k, *target) {
                *target = None;
            }
        }
        let idle: Vec<usize> = (0..planned.len())
            .filter(|&k| targets[k].is_none() && !turned_away[k])
            .collect();
        if turned_away.contains(&true) && !idle.is_empty() {
            let robots: Vec<usize> = idle.iter().map(|&k| planned[k]).collect();
            let cells: Vec<usize> = idle.iter().map(|&k| positions[k]).collect();
            let among = self.plan(settings, known, &robots, &cells);
            for (i, &k) in idle.iter().enumerate() {
                if !shuns(self, k, among[i]) {
                    targets[k] = among[i];
                }
            }
        }
        targets
    }

    /// The strategy's target for each planned robot, on one snapshot; recorded when asked.
    fn plan(
        &mut self,
        settings: &swarmex_sim::RunConfig,
        known: &Grid<Knowledge>,
        planned: &[usize],
        positions: &[usize],
    ) -> Vec<Option<usize>> {
        let plans = swarmex_lab::plan_once(settings, known, positions);
        let targets: Vec<Option<usize>> = plans.iter().map(|p| p.target).collect();
        if self.keep_records {
            let xy = |c: usize| {
                let (x, y) = known.xy(c);
                [x, y]
            };
            self.records.push(PlanRecord {
                snapshot: SnapshotRows {
                    rows: rows(known),
                    robots: positions.iter().map(|&c| xy(c)).collect(),
                },
                namespaces: planned
                    .iter()
                    .map(|&r| self.params.robots[r].clone())
                    .collect(),
                targets: targets.iter().map(|t| t.map(xy)).collect(),
            });
        }
        targets
    }

    /// Why no robot has a target: nothing left, nothing left that the robots can reach, or what keeps
    /// them from what is left.
    fn end_reason(
        &self,
        known: &Grid<Knowledge>,
        frontiers: &[usize],
        positions: &[usize],
        now: f64,
    ) -> String {
        let unplanned = self.robots.len() - positions.len();
        let without = if unplanned > 0 {
            format!(" ({unplanned} robot(s) without a pose not planned)")
        } else {
            String::new()
        };
        let within = if self.boundary.is_some() {
            " within the boundary"
        } else {
            ""
        };
        if frontiers.is_empty() {
            return format!("explored: no frontier left{within}{without}");
        }
        let reached = reachable_free(known, positions);
        let open = frontiers
            .iter()
            .filter(|&&c| neighbours4(known, c).any(|n| reached[n]))
            .count();
        let radius = self.params.reading.robot_radius;
        if open == 0 {
            return format!(
                "explored: no frontier the robots can reach{within} ({} frontier cells beyond \
                 reach with robot_radius = {radius} m){without}",
                frontiers.len(),
            );
        }
        let blacklisted = self
            .robots
            .iter()
            .any(|r| r.blacklist.iter().any(|b| now < b.until));
        format!(
            "{open} reachable frontier cells left, {}{without}",
            if blacklisted {
                "all blacklisted for the robots that could reach them"
            } else {
                "but the strategy gave no robot a target"
            }
        )
    }

    fn send_home(&mut self, now: f64, out: &mut Vec<Command>) {
        for r in 0..self.robots.len() {
            let Some(start) = self.robots[r].start else {
                continue;
            };
            self.robots[r].goal = Some(Goal {
                pose: start,
                home: true,
                progress_at: now,
                progress_from: self.robots[r].pose.map(|p| p.0),
            });
            out.push(match self.params.mode {
                Mode::Drive => Command::Navigate {
                    robot: r,
                    pose: start,
                },
                Mode::Advise => Command::Advise {
                    robot: r,
                    pose: start,
                },
            });
        }
    }
}

/// The map as a snapshot's rows.
pub(super) fn rows(known: &Grid<Knowledge>) -> Vec<String> {
    (0..known.height())
        .map(|y| {
            (0..known.width())
                .map(|x| match known[y * known.width() + x] {
                    Knowledge::Free => '.',
                    Knowledge::Obstacle => '#',
                    Knowledge::Unknown => '?',
                })
                .collect()
        })
        .collect()
}

/// The known free cells a robot can reach from `starts` through known free cells (4-connected: the
/// cells an 8-connected move without corner cutting reaches too).
fn reachable_free(known: &Grid<Knowledge>, starts: &[usize]) -> Vec<bool> {
    let mut reached = vec![false; known.len()];
    let mut stack = starts.to_vec();
    while let Some(c) = stack.pop() {
        if reached[c] || known[c] != Knowledge::Free {
            continue;
        }
        reached[c] = true;
        stack.extend(neighbours4(known, c));
    }
    reached
}

/// The unknown cells with a known free 4-neighbour.
fn frontier_cells(known: &Grid<Knowledge>) -> Vec<usize> {
    let (w, h) = (known.width(), known.height());
    (0..known.len())
        .filter(|&c| {
            if known[c] != Knowledge::Unknown {
                return false;
            }
            let (x, y) = (c % w, c / w);
            (x > 0 && known[c - 1] == Knowledge::Free)
                || (x + 1 < w && known[c + 1] == Knowledge::Free)
                || (y > 0 && known[c - w] == Knowledge::Free)
                || (y + 1 < h && known[c + w] == Knowledge::Free)
        })
        .collect()
}
