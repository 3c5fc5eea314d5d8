//! The literal reading of SPEC 5 for one robot: its Self-Map, Others-Map and candidates with one plain DT
//! each, independently of the planner's kernels. The figures draw it, and the tests hold the kernels
//! against it.

use super::super::TeamView;
use swarmex_dt::{Dist, DistanceTransform};
use swarmex_grid::Grid;

/// One robot's view at a planning moment, computed the direct way (SPEC 5), for figures and checks.
#[derive(Clone, Debug, PartialEq)]
pub struct Explanation {
    /// The Self-Map S: the DT from the robot, every other robot's cell blocked.
    pub self_map: Grid<Dist>,
    /// The Others-Map O: the DT from all other robots at once, the robot's own cell blocked;
    /// unreachable everywhere for a lone robot.
    pub others_map: Grid<Dist>,
    /// The candidate cells, ascending: unknown, S finite and > 0, O >= S (O unreachable counts as
    /// +infinity), O > 0.
    pub candidates: Vec<usize>,
}

impl Explanation {
    /// Returns the gap O - S of cell `c` in cells when it is a candidate (`f64::INFINITY` where no other
    /// robot reaches it), or `None` when it is not.
    pub fn gap(&self, c: usize) -> Option<f64> {
        self.candidates.binary_search(&c).ok()?;
        let (s, o) = (self.self_map[c], self.others_map[c]);
        Some(match (s.to_cells(), o.to_cells()) {
            (Some(s), Some(o)) => o - s,
            _ => f64::INFINITY,
        })
    }
}

/// Computes robot `i`'s Self-Map, Others-Map and candidates on `view` with one plain DT each (SPEC 5,
/// read literally), independently of the planner's kernels.
pub fn explain(view: &TeamView<'_>, i: usize) -> Explanation {
    let known = view.known;
    let me = view.positions[i];
    let others: Vec<usize> = view
        .positions
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != i)
        .map(|(_, &p)| p)
        .collect();
    let mut dt = DistanceTransform::new();
    let mut self_map = Grid::new(known.width(), known.height(), Dist::UNREACHABLE);
    dt.compute(known, &[me], &others, view.corners, &mut self_map);
    let mut others_map = Grid::new(known.width(), known.height(), Dist::UNREACHABLE);
    if !others.is_empty() {
        dt.compute(known, &others, &[me], view.corners, &mut others_map);
    }
    let candidates = (0..known.len())
        .filter(|&c| {
            let (s, o) = (self_map[c], others_map[c]);
            known[c].is_unknown()
                && s.is_reachable()
                && s > Dist::ZERO
                && (!o.is_reachable() || (o >= s && o > Dist::ZERO))
        })
        .collect();
    Explanation {
        self_map,
        others_map,
        candidates,
    }
}
