//! The state of one exploration: plain data that the step pipeline reads and updates.

use crate::comm::{Network, OwnMaps};
use crate::config::Failure;
use crate::goal::Goal;
use crate::sensor::Heading;
use swarmex_grid::{Grid, Knowledge, Terrain};

/// What one robot has done so far.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RobotStats {
    /// The cell it started on.
    pub start: usize,
    /// Steps in which it moved.
    pub moves: u64,
    /// Steps in which it stayed while working, for whatever reason.
    pub stays: u64,
    /// The step it failed in (SPEC 12), or `None` while it works.
    pub failed: Option<u64>,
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
    /// What the swarm knows: the one shared map (full communication), or with own maps the union of the
    /// working robots' maps.
    pub known: Grid<Knowledge>,
    /// Each robot's cell, robot 0 first.
    pub positions: Vec<usize>,
    /// Each robot's heading (SPEC 13): the direction of its last move, east at the start.
    pub headings: Vec<Heading>,
    /// Each robot's counters, in the same order.
    pub robots: Vec<RobotStats>,
    /// Steps taken so far.
    pub steps: u64,
    /// Consecutive steps, up to now, in which no robot moved.
    pub idle_steps: u64,
    /// The cells that must be known for the exploration to be complete, and how many still are not.
    pub goal: Goal,
    /// Who sensed what, and how fast the goal became known.
    pub coverage: Coverage,
    /// The robots' own maps and records and the links between them, with a finite `comm_range`
    /// (SPEC 11); `None` under the shared map.
    pub comm: Option<Network>,
    /// The failures so far, in the order they happened (SPEC 12).
    pub failures: Vec<Failure>,
}

/// Who sensed which cells, and when the goal became half and 90% known.
#[derive(Clone, Debug)]
pub struct Coverage {
    /// For each cell: [`Coverage::NOBODY`], the index of the one robot that sensed it, or
    /// [`Coverage::MANY`].
    pub sensed_by: Vec<u32>,
    /// The cells each robot sensed itself (Explore-Bench's per-robot maps), when the run keeps them:
    /// one bit a cell a robot ([`Coverage::keeps_own`]).
    pub own: Option<OwnMaps>,
    /// Cells sensed by at least one robot.
    pub sensed_cells: usize,
    /// Cells sensed by two or more robots.
    pub shared_cells: usize,
    /// The first step at which half of the goal cells were known.
    pub t50: Option<u64>,
    /// The first step at which 90% of the goal cells were known.
    pub t90: Option<u64>,
    /// Entry p is the first step at which at least p% of the goal cells were known, for p = 0, 1, ...
    /// up to the highest whole percent reached (so 101 entries once complete).
    pub percent_steps: Vec<u64>,
}

impl Coverage {
    /// Nobody has sensed the cell.
    pub const NOBODY: u32 = u32::MAX;
    /// Two or more robots have sensed the cell.
    pub const MANY: u32 = u32::MAX - 1;

    /// The most bits (robots x cells) a run keeps each robot's sensed cells in without being asked:
    /// 32 MiB.
    pub const OWN_BITS: usize = 1 << 28;

    /// Returns true when a run of `robots` on `cells` cells keeps each robot's sensed cells: when
    /// they fit in [`Coverage::OWN_BITS`], or when its strategy needs them (`needed`).
    pub fn keeps_own(robots: usize, cells: usize, needed: bool) -> bool {
        needed || robots.saturating_mul(cells) <= Self::OWN_BITS
    }

    /// Returns an empty record for a map of `cells` cells, without each robot's sensed cells.
    pub fn new(cells: usize) -> Self {
        Self::with_own(cells, None)
    }

    /// Returns an empty record for a map of `cells` cells, keeping each robot's sensed cells in `own`
    /// when given (empty maps of the same grid).
    pub fn with_own(cells: usize, own: Option<OwnMaps>) -> Self {
        Coverage {
            own,
            sensed_by: vec![Self::NOBODY; cells],
            sensed_cells: 0,
            shared_cells: 0,
            t50: None,
            t90: None,
            percent_steps: Vec::new(),
        }
    }

    /// Records that robot `r` sensed cell `c`.
    #[inline]
    pub fn record(&mut self, r: usize, c: usize) {
        if let Some(own) = &mut self.own {
            own.learn(r, c);
        }
        let by = &mut self.sensed_by[c];
        if *by == Self::NOBODY {
            *by = r as u32;
            self.sensed_cells += 1;
        } else if *by != r as u32 && *by != Self::MANY {
            *by = Self::MANY;
            self.shared_cells += 1;
        }
    }

    /// Returns the share of sensed cells that two or more robots sensed (0 when nothing was sensed).
    pub fn overlap(&self) -> f64 {
        if self.sensed_cells == 0 {
            0.0
        } else {
            self.shared_cells as f64 / self.sensed_cells as f64
        }
    }

    /// Notes `step` as the time when half, and 90%, of the goal became known, if it is the first, and
    /// as the time of every whole percent first reached with `known` of `total` goal cells known.
    pub fn note_progress(&mut self, known_fraction: f64, known: usize, total: usize, step: u64) {
        while self.percent_steps.len() <= 100
            && known as u128 * 100 >= self.percent_steps.len() as u128 * total as u128
        {
            self.percent_steps.push(step);
        }
        if self.t50.is_none() && known_fraction >= 0.5 {
            self.t50 = Some(step);
        }
        if self.t90.is_none() && known_fraction >= 0.9 {
            self.t90 = Some(step);
        }
    }
}

impl World {
    /// Returns, for each robot, whether it still works.
    pub fn working(&self) -> Vec<bool> {
        self.robots.iter().map(|r| r.failed.is_none()).collect()
    }

    /// Returns the number of known cells (free or obstacle).
    pub fn known_cells(&self) -> usize {
        count_known(self.known.cells())
    }

    /// Notes the step count as t50 or t90 when the goal has just become half or 90% known.
    pub(crate) fn note_progress(&mut self) {
        let (total, left) = (self.goal.total(), self.goal.remaining());
        self.coverage
            .note_progress(self.goal.known_fraction(), total - left, total, self.steps);
    }
}

/// The cells of `cells` that are known, counted in byte lanes 255 cells at a time (a count that fits a
/// byte), which the compiler turns into vector adds: the learning environments count every step.
fn count_known(cells: &[Knowledge]) -> usize {
    cells
        .chunks(255)
        .map(|part| {
            part.iter()
                .map(|&k| u8::from(k != Knowledge::Unknown))
                .sum::<u8>() as usize
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_cells_are_counted_as_a_plain_filter_counts_them() {
        let kinds = [Knowledge::Unknown, Knowledge::Free, Knowledge::Obstacle];
        for len in [0, 1, 254, 255, 256, 511, 1000, 2500] {
            let cells: Vec<Knowledge> = (0..len).map(|i| kinds[(i * 7 + i / 3) % 3]).collect();
            let plain = cells.iter().filter(|k| !k.is_unknown()).count();
            assert_eq!(count_known(&cells), plain, "{len} cells");
            let all_known = vec![Knowledge::Free; len];
            assert_eq!(count_known(&all_known), len);
        }
    }
}
