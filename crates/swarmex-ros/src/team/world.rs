//! The simulated team apart from DDS: the ground truth, what the robots have sensed, and each robot
//! following its goal as a Nav2 robot would: a shortest path on what is known (unknown cells passable,
//! as Nav2's planners take them with `allow_unknown`), one cell a move, replanned when a known obstacle
//! or a robot bars it, sensing after every move.

use crate::occupancy::STEPS8;
use pathfinding::prelude::astar;
use swarmex_grid::{Grid, Knowledge, Terrain};
use swarmex_sim::sensor::Sensor;

/// How a goal ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Reached (or, for a goal on a cell that turned out an obstacle, reached its side).
    Succeeded,
    /// No path to it on what is known (or only through a refused cell).
    Aborted,
}

/// One simulated robot.
#[derive(Clone, Debug)]
pub struct SimRobot {
    /// Its cell.
    pub cell: usize,
    /// The goal cell it follows, and its path there (next cell first).
    pub goal: Option<(usize, Vec<usize>)>,
    /// Cells it has moved.
    pub moves: usize,
    /// Moves it waited for another robot in its way, in a row.
    pub blocked: usize,
    /// What this robot itself has sensed (its own map, for per-robot maps).
    pub own: Grid<Knowledge>,
}

/// The team's world.
pub struct TeamWorld {
    /// The ground truth.
    pub truth: Grid<Terrain>,
    /// What the team has sensed together.
    pub known: Grid<Knowledge>,
    /// Cells a robot may not drive through (a blocked door): a goal that needs them is aborted.
    pub refused: Grid<bool>,
    /// The robots.
    pub robots: Vec<SimRobot>,
    sensor: Sensor,
    /// The bounding box of the cells sensed since the last `take_changed`: (x0, y0, x1, y1) inclusive.
    changed: Option<(usize, usize, usize, usize)>,
}

impl TeamWorld {
    /// A team on `truth` at `starts`, sensing with `sensor`; each robot senses where it starts.
    pub fn new(
        truth: Grid<Terrain>,
        starts: &[usize],
        sensor: Sensor,
        refused: Grid<bool>,
    ) -> Self {
        let unknown = Grid::new(truth.width(), truth.height(), Knowledge::Unknown);
        let mut world = TeamWorld {
            known: unknown.clone(),
            robots: starts
                .iter()
                .map(|&cell| SimRobot {
                    cell,
                    goal: None,
                    moves: 0,
                    blocked: 0,
                    own: unknown.clone(),
                })
                .collect(),
            truth,
            refused,
            sensor,
            changed: None,
        };
        for r in 0..world.robots.len() {
            world.sense(r);
        }
        world
    }

    /// Robot `r` senses from its cell, into its own map and the team's.
    pub fn sense(&mut self, r: usize) {
        let at = self.robots[r].cell;
        let mut fresh = Vec::new();
        let robot = &mut self.robots[r];
        // The team's lidars see all around.
        self.sensor
            .sense_around(&self.truth, &mut robot.own, at, |_, _| {});
        self.sensor
            .sense_around(&self.truth, &mut self.known, at, |cell, new| {
                if new {
                    fresh.push(cell);
                }
            });
        for cell in fresh {
            let (x, y) = self.known.xy(cell);
            self.changed = Some(match self.changed {
                None => (x, y, x, y),
                Some((x0, y0, x1, y1)) => (x0.min(x), y0.min(y), x1.max(x), y1.max(y)),
            });
        }
    }

    /// The rectangle sensed since the last call, if any.
    pub fn take_changed(&mut self) -> Option<(usize, usize, usize, usize)> {
        self.changed.take()
    }

    /// Gives robot `r` a goal (replacing any); `None` when no path leads there.
    pub fn set_goal(&mut self, r: usize, goal: usize) -> Option<()> {
        let path = self.path(r, goal)?;
        self.robots[r].goal = Some((goal, path));
        Some(())
    }

    /// Whether a robot at `cell` has its goal `goal`: on it, or beside it when it is a known obstacle.
    fn arrived(&self, cell: usize, goal: usize) -> bool {
        if cell == goal {
            return true;
        }
        let (x, y) = self.known.xy(cell);
        let (gx, gy) = self.known.xy(goal);
        self.known[goal] == Knowledge::Obstacle && x.abs_diff(gx) <= 1 && y.abs_diff(gy) <= 1
    }

    /// A cell a robot may drive on: not known to be an obstacle and not refused.
    fn drivable(&self, cell: usize) -> bool {
        self.known[cell] != Knowledge::Obstacle && !self.refused[cell]
    }

    /// A shortest 8-connected path (no corner cutting) from robot `r` to `goal` on what is known, the
    /// next cell first; to a goal that is a known obstacle, to a cell beside it.
    fn path(&self, r: usize, goal: usize) -> Option<Vec<usize>> {
        let start = self.robots[r].cell;
        let (gx, gy) = self.known.xy(goal);
        let octile = |c: &usize| {
            let (x, y) = self.known.xy(*c);
            let (dx, dy) = (x.abs_diff(gx), y.abs_diff(gy));
            (10 * dx.max(dy) + 4 * dx.min(dy)) as u64
        };
        let successors = |&c: &usize| {
            let mut next = Vec::with_capacity(8);
            for (dx, dy) in STEPS8 {
                let Some(n) = self.known.offset(c, dx, dy) else {
                    continue;
                };
                if !self.drivable(n) {
                    continue;
                }
                if dx != 0 && dy != 0 {
                    let side = |ddx, ddy| {
                        self.known
                            .offset(c, ddx, ddy)
                            .is_some_and(|s| self.drivable(s))
                    };
                    if !side(dx, 0) || !side(0, dy) {
                        continue;
                    }
                }
                next.push((n, if dx != 0 && dy != 0 { 14u64 } else { 10 }));
            }
            next
        };
        let (cells, _) = astar(&start, successors, octile, |&c| self.arrived(c, goal))?;
        Some(cells[1..].to_vec())
    }

    /// Moves robot `r` one cell along its path (replanning when its next cell is barred) and senses;
    /// returns how its goal ended if it did.
    pub fn advance(&mut self, r: usize) -> Option<Outcome> {
        let (goal, _) = self.robots[r].goal.clone()?;
        if self.arrived(self.robots[r].cell, goal) {
            self.robots[r].goal = None;
            return Some(Outcome::Succeeded);
        }
        let others: Vec<usize> = (0..self.robots.len())
            .filter(|&o| o != r)
            .map(|o| self.robots[o].cell)
            .collect();
        let barred = |world: &TeamWorld, path: &[usize]| path.iter().any(|&c| !world.drivable(c));
        let needs_path = match &self.robots[r].goal {
            Some((_, path)) => path.is_empty() || barred(self, path),
            None => true,
        };
        if needs_path {
            match self.path(r, goal) {
                Some(path) => self.robots[r].goal = Some((goal, path)),
                None => {
                    self.robots[r].goal = None;
                    return Some(Outcome::Aborted);
                }
            }
        }
        let next = self.robots[r]
            .goal
            .as_ref()
            .and_then(|(_, p)| p.first().copied())?;
        if others.contains(&next) && self.robots[r].blocked < 5 {
            // Wait a little for the robot in the way; then pass it, as robots squeezing by would.
            self.robots[r].blocked += 1;
            return None;
        }
        self.robots[r].blocked = 0;
        if self.truth[next] == Terrain::Obstacle {
            // Pushed against an obstacle it did not know: now it knows.
            self.known[next] = Knowledge::Obstacle;
            self.robots[r].own[next] = Knowledge::Obstacle;
            return None;
        }
        let robot = &mut self.robots[r];
        robot.cell = next;
        robot.moves += 1;
        if let Some((_, path)) = robot.goal.as_mut() {
            path.remove(0);
        }
        self.sense(r);
        if self.arrived(self.robots[r].cell, goal) {
            self.robots[r].goal = None;
            return Some(Outcome::Succeeded);
        }
        None
    }

    /// The free cells reachable from the robots, and how many of them are known.
    pub fn coverage(&self) -> (usize, usize) {
        let reachable = self.reachable();
        let known = reachable
            .iter()
            .filter(|&&c| self.known[c] != Knowledge::Unknown)
            .count();
        (reachable.len(), known)
    }

    fn reachable(&self) -> Vec<usize> {
        let mut seen = Grid::new(self.truth.width(), self.truth.height(), false);
        let mut stack: Vec<usize> = self.robots.iter().map(|r| r.cell).collect();
        let mut out = Vec::new();
        while let Some(c) = stack.pop() {
            if seen[c] || self.truth[c] == Terrain::Obstacle {
                continue;
            }
            seen[c] = true;
            out.push(c);
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                if let Some(n) = self.truth.offset(c, dx, dy) {
                    stack.push(n);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A world of ASCII rows (`#` obstacle), row 0 first, robots at `starts`, a sensor of `range`.
    fn world(
        rows: &[&str],
        starts: &[(usize, usize)],
        refused: &[(usize, usize)],
        range: f64,
    ) -> TeamWorld {
        let (w, h) = (rows[0].len(), rows.len());
        let mut truth = Grid::new(w, h, Terrain::Free);
        for (y, row) in rows.iter().enumerate() {
            for (x, c) in row.chars().enumerate() {
                if c == '#' {
                    truth[y * w + x] = Terrain::Obstacle;
                }
            }
        }
        let mut no = Grid::new(w, h, false);
        for &(x, y) in refused {
            no[y * w + x] = true;
        }
        let starts: Vec<usize> = starts.iter().map(|&(x, y)| y * w + x).collect();
        TeamWorld::new(truth, &starts, Sensor::new(range, true), no)
    }

    const CORRIDOR: [&str; 3] = ["#########", "#.......#", "#########"];

    #[test]
    fn a_robot_walks_its_path_sensing_and_succeeds_at_its_goal() {
        let mut w = world(&CORRIDOR, &[(1, 1)], &[], 1.5);
        assert_eq!(w.known[9 + 3], Knowledge::Unknown);
        w.set_goal(0, 9 + 7).unwrap();
        let mut steps = 0;
        let outcome = loop {
            steps += 1;
            if let Some(o) = w.advance(0) {
                break o;
            }
        };
        assert_eq!(
            (outcome, steps, w.robots[0].cell),
            (Outcome::Succeeded, 6, 9 + 7)
        );
        assert_eq!(w.robots[0].moves, 6);
        assert_eq!(w.coverage(), (7, 7));
        assert!(w.take_changed().is_some());
    }

    #[test]
    fn a_goal_only_through_refused_cells_is_aborted() {
        // The walls known (a long sensor): no way round the refused cell.
        let mut w = world(&CORRIDOR, &[(1, 1)], &[(4, 1)], 10.0);
        assert!(w.set_goal(0, 9 + 7).is_none());
        // Given anyway (a goal accepted before the door was found), the robot gives up at the door.
        w.refused[9 + 4] = false;
        w.set_goal(0, 9 + 7).unwrap();
        w.refused[9 + 4] = true;
        let outcome = (0..20).find_map(|_| w.advance(0));
        assert_eq!(outcome, Some(Outcome::Aborted));
        assert!(w.robots[0].cell < 9 + 4);
    }

    #[test]
    fn a_goal_on_an_obstacle_is_reached_beside_it() {
        let mut w = world(&["#####", "#...#", "#####"], &[(1, 1)], &[], 10.0);
        w.set_goal(0, 4 + 5).unwrap();
        let outcome = (0..10).find_map(|_| w.advance(0));
        assert_eq!(outcome, Some(Outcome::Succeeded));
        assert_eq!(w.robots[0].cell, 3 + 5);
    }
}
