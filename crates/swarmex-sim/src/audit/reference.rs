//! SPEC 5 read literally, one robot at a time: the slow planner that `check = true` and the tests hold
//! the fast kernels to. Each robot's Self-Map is a distance transform from its cell with every other
//! robot's cell closed; its Others-Map is one transform from all the other robots at once with its own
//! cell closed; the candidates are enumerated cell by cell.

use crate::config::{Criterion, Selection, TangJarvisConfig};
use swarmex_dt::{step_cost, Dist, DistanceTransform};
use swarmex_grid::{step, Corners, Grid, Knowledge, NEIGHBOURS};

/// What the literal reading decides for one robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReferencePlan {
    /// The cell it heads for, or `None` to stay.
    pub target: Option<usize>,
    /// The cell it steps to next (its own when it stays).
    pub next: usize,
    /// True when no cell met the candidate conditions.
    pub fallback: bool,
}

/// Plans every robot of the team at `positions` on `known` by SPEC 5's words.
pub fn reference_plans(
    known: &Grid<Knowledge>,
    positions: &[usize],
    p: &TangJarvisConfig,
    corners: Corners,
) -> Vec<ReferencePlan> {
    let n = positions.len();
    let mut dt = DistanceTransform::new();
    let mut s = Grid::new(1, 1, Dist::ZERO);
    let mut o = Grid::new(1, 1, Dist::ZERO);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let others: Vec<usize> = (0..n).filter(|&j| j != i).map(|j| positions[j]).collect();
        dt.compute(known, &[positions[i]], &others, corners, &mut s);
        if n > 1 {
            dt.compute(known, &others, &[positions[i]], corners, &mut o);
        } else {
            o = known.same_size(Dist::UNREACHABLE);
        }
        let cells = |d: Dist| d.to_cells().unwrap_or(f64::INFINITY);
        // (cell, S, O - S) of every candidate: unknown, S finite and > 0, O >= S, O > 0.
        let mut candidates = Vec::new();
        for c in 0..known.len() {
            if !known[c].is_unknown() || !s[c].is_reachable() {
                continue;
            }
            let (sc, oc) = (cells(s[c]), cells(o[c]));
            if sc > 0.0 && oc >= sc && oc > 0.0 {
                candidates.push((c, sc, oc - sc));
            }
        }
        let nearest = |a: &&(usize, f64, f64), b: &&(usize, f64, f64)| {
            (a.1, a.0).partial_cmp(&(b.1, b.0)).expect("no NaN")
        };
        let goal = match p.selection {
            Selection::MaxGap => {
                let best = candidates
                    .iter()
                    .map(|x| x.2)
                    .fold(f64::NEG_INFINITY, f64::max);
                candidates
                    .iter()
                    .filter(|x| {
                        if best.is_infinite() {
                            x.2.is_infinite()
                        } else {
                            x.2 >= best - p.tie_epsilon
                        }
                    })
                    .min_by(nearest)
                    .map(|x| x.0)
            }
            Selection::NearestOwn => candidates.iter().min_by(nearest).map(|x| x.0),
        };
        let fallback = goal.is_none();
        let goal = goal.or_else(|| match p.criterion {
            Criterion::Energy => None,
            Criterion::Time => (0..known.len())
                .filter(|&c| known[c].is_unknown() && s[c].is_reachable())
                .min_by_key(|&c| (s[c], c)),
        });
        // The first step of the path: walk back from the goal along S, the smallest cell at each
        // step, until the robot's own cell.
        let next = match goal {
            None => positions[i],
            Some(g) => {
                let mut cur = g;
                loop {
                    let pred = NEIGHBOURS
                        .iter()
                        .filter_map(|&(dx, dy)| {
                            let q = step(known, cur, dx, dy, corners)?;
                            (s[q].is_reachable() && s[q].0 + step_cost(dx, dy) == s[cur].0)
                                .then_some(q)
                        })
                        .min()
                        .expect("a reachable cell has a predecessor");
                    if pred == positions[i] {
                        break cur;
                    }
                    cur = pred;
                }
            }
        };
        out.push(ReferencePlan {
            target: goal,
            next,
            fallback,
        });
    }
    out
}
