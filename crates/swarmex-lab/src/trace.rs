//! What a front end keeps of a run as it steps, in one place: the known share after every step (the
//! `coverage` of `swarmex run --json`), each robot's trail (the cells it stood on, for the trajectory
//! picture) and the cells whose knowledge changed since it last asked (what the viewer is sent).

use swarmex_grid::{Grid, Knowledge};
use swarmex_sim::World;

/// What a [`RunTrace`] keeps beyond the coverage curve.
#[derive(Clone, Copy, Debug, Default)]
pub struct Keep {
    /// Each robot's trail.
    pub trails: bool,
    /// The cells whose knowledge changed, with the step they did.
    pub changes: bool,
}

/// A cell whose knowledge changed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellChange {
    /// The cell's index in the grid.
    pub cell: usize,
    /// What is known of it now.
    pub now: Knowledge,
    /// The step at which it became so.
    pub step: u64,
}

/// A run's moments as a front end keeps them: note the world after the first sensing and after every
/// step.
#[derive(Debug, Default)]
pub struct RunTrace {
    keep: Keep,
    coverage: Vec<f64>,
    trails: Vec<Vec<usize>>,
    /// The map as the changes handed out so far describe it (from the first note on).
    seen: Option<Grid<Knowledge>>,
    changes: Vec<CellChange>,
}

impl RunTrace {
    /// A trace that keeps the coverage curve and what `keep` asks for.
    pub fn new(keep: Keep) -> RunTrace {
        RunTrace {
            keep,
            ..RunTrace::default()
        }
    }

    /// Notes the world as it is now.
    pub fn note(&mut self, world: &World) {
        self.coverage.push(world.goal.known_fraction());
        if self.keep.trails {
            self.trails.resize(world.positions.len(), Vec::new());
            for (trail, &p) in self.trails.iter_mut().zip(&world.positions) {
                if trail.last() != Some(&p) {
                    trail.push(p);
                }
            }
        }
        if self.keep.changes {
            let seen = self
                .seen
                .get_or_insert_with(|| world.known.same_size(Knowledge::Unknown));
            for (cell, (&now, was)) in world.known.cells().iter().zip(seen.cells_mut()).enumerate()
            {
                if now != *was {
                    *was = now;
                    self.changes.push(CellChange {
                        cell,
                        now,
                        step: world.steps,
                    });
                }
            }
        }
    }

    /// The known share of R and B at every moment noted, from step 0.
    pub fn coverage(&self) -> &[f64] {
        &self.coverage
    }

    /// Each robot's trail: the cells it stood on, one entry a cell it moved to (empty unless kept).
    pub fn trails(&self) -> &[Vec<usize>] {
        &self.trails
    }

    /// Returns the cells whose knowledge changed since the last call, in the order they did (empty
    /// unless kept).
    pub fn take_changes(&mut self) -> Vec<CellChange> {
        std::mem::take(&mut self.changes)
    }
}
