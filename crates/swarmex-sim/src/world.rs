//! The state of one exploration: plain data that the step pipeline reads and updates.

use crate::goal::Goal;
use swarmex_grid::{Grid, Knowledge, Terrain};

/// What one robot has done so far.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RobotStats {
    /// The cell it started on.
    pub start: usize,
    /// Steps in which it moved.
    pub moves: u64,
    /// Steps in which it stayed, for whatever reason.
    pub stays: u64,
}

impl RobotStats {
    /// Returns the energy it has paid: `moves * move_cost + stays * stay_cost`.
    pub fn energy(&self, move_cost: f64, stay_cost: f64) -> f64 {
        self.moves as f64 * move_cost + self.stays as f64 * stay_cost
    }
}

/// The world of one exploration: ground truth, the shared map, the robots, and the clock.
#[derive(Clone, Debug)]
pub struct World {
    /// What is really there.
    pub truth: Grid<Terrain>,
    /// What the swarm knows (full communication: one map for all).
    pub known: Grid<Knowledge>,
    /// Each robot's cell, robot 0 first.
    pub positions: Vec<usize>,
    /// Each robot's counters, in the same order.
    pub robots: Vec<RobotStats>,
    /// Steps taken so far.
    pub steps: u64,
    /// Consecutive steps, up to now, in which no robot moved.
    pub idle_steps: u64,
    /// The cells that must be known for the exploration to be complete, and how many still are not.
    pub goal: Goal,
}

impl World {
    /// Returns the number of known cells (free or obstacle).
    pub fn known_cells(&self) -> usize {
        self.known
            .cells()
            .iter()
            .filter(|k| !k.is_unknown())
            .count()
    }
}
