//! The Tang-Jarvis planner (Tang & Jarvis 2003, section 5; SPEC 5).
//!
//! For robot i, the Self-Map S is the DT from i with every other robot's cell blocked, and the Others-Map O
//! the DT from all the other robots at once with i's cell blocked. Its candidates are the unknown cells c
//! with S(c) > 0, O(c) >= S(c) and O(c) > 0, where O(c) counts as +infinity when no other robot can reach
//! c. It heads for the candidate with the largest O - S (or, with `nearest-own`, the nearest candidate),
//! walking down S.
//!
//! The multi-source Others-Map never needs its own DT: a shortest path from the nearest other robot never
//! passes through a further robot (that robot would be nearer), so O_i(c) = min over j != i of S_j(c), and
//! the n Self-Maps give every Others-Map. Candidates of i are then exactly the cells where S_i is the
//! smallest of all the Self-Maps, ties included; the gap is the second smallest minus the smallest.

use super::{Plan, Strategy, TeamView};
use crate::config::{Config, Criterion, Selection};
use rand::RngCore;
use swarmex_dt::{step_cost, Dist, DistanceTransform};
use swarmex_grid::{step, Grid, NEIGHBOURS};

/// The parameters of the Tang-Jarvis planner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangJarvisParams {
    /// What a robot with no candidate does.
    pub criterion: Criterion,
    /// Which candidate it takes.
    pub selection: Selection,
    /// Gaps within this many cells are tied.
    pub tie_epsilon: f64,
}

impl TangJarvisParams {
    /// Returns the planner parameters of a configuration.
    pub fn from_config(config: &Config) -> Self {
        TangJarvisParams {
            criterion: config.criterion,
            selection: config.selection,
            tie_epsilon: config.tie_epsilon,
        }
    }
}

/// A gap O - S in [`Dist`] units; `INFINITE` when no other robot reaches the cell.
type Gap = u64;
const INFINITE: Gap = u64::MAX;

/// The best candidate found so far for one robot.
#[derive(Clone, Copy, Debug)]
struct Choice {
    cell: usize,
    dist: Dist,
}

/// The Tang-Jarvis planner, with its DT and one Self-Map per robot kept between steps.
pub struct TangJarvis {
    params: TangJarvisParams,
    dt: DistanceTransform,
    self_maps: Vec<Grid<Dist>>,
    blocked: Vec<usize>,
    max_gap: Vec<Option<Gap>>,
    choice: Vec<Option<Choice>>,
    nearest_unknown: Vec<Option<Choice>>,
}

impl TangJarvis {
    /// Returns a planner with the given parameters.
    pub fn new(params: TangJarvisParams) -> Self {
        TangJarvis {
            params,
            dt: DistanceTransform::new(),
            self_maps: Vec::new(),
            blocked: Vec::new(),
            max_gap: Vec::new(),
            choice: Vec::new(),
            nearest_unknown: Vec::new(),
        }
    }

    /// Returns robot i's Self-Map from the last call to `plan` (or `compute_maps`).
    pub fn self_map(&self, i: usize) -> &Grid<Dist> {
        &self.self_maps[i]
    }

    /// Fills `out` with robot i's Others-Map from the last computed Self-Maps: O_i = min over j != i of
    /// S_j, unreachable everywhere when i is alone.
    pub fn others_map(&self, i: usize, robots: usize, out: &mut Grid<Dist>) {
        let s = &self.self_maps[0];
        out.reset(s.width(), s.height(), Dist::UNREACHABLE);
        for j in (0..robots).filter(|&j| j != i) {
            for (o, &d) in out.cells_mut().iter_mut().zip(self.self_maps[j].cells()) {
                *o = (*o).min(d);
            }
        }
    }

    /// Computes every robot's Self-Map for `view`.
    pub fn compute_maps(&mut self, view: &TeamView<'_>) {
        let n = view.positions.len();
        while self.self_maps.len() < n {
            self.self_maps.push(Grid::new(0, 0, Dist::UNREACHABLE));
        }
        for (i, &p) in view.positions.iter().enumerate() {
            self.blocked.clear();
            self.blocked.extend(
                view.positions
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, &q)| q),
            );
            self.dt.compute(
                view.known,
                &[p],
                &self.blocked,
                view.corner_cutting,
                &mut self.self_maps[i],
            );
        }
    }

    /// The nearest and second-nearest robot distances at cell c: (smallest, first robot at it, second
    /// smallest over the other robots).
    #[inline]
    fn nearest_two(&self, n: usize, c: usize) -> (Dist, usize, Dist) {
        let (mut d1, mut who, mut d2) = (Dist::UNREACHABLE, 0, Dist::UNREACHABLE);
        for j in 0..n {
            let d = self.self_maps[j][c];
            if d < d1 {
                d2 = d1;
                d1 = d;
                who = j;
            } else if d < d2 {
                d2 = d;
            }
        }
        (d1, who, d2)
    }
}

/// The gap of the nearest robot at a cell, given the nearest and second-nearest distances.
#[inline]
fn gap(d1: Dist, d2: Dist) -> Gap {
    if d2.is_reachable() {
        d2.0 - d1.0
    } else {
        INFINITE
    }
}

/// Whether `(dist, cell)` beats the choice so far: smaller distance, then smaller index.
#[inline]
fn better(dist: Dist, cell: usize, so_far: Option<Choice>) -> bool {
    so_far.is_none_or(|b| (dist, cell) < (b.dist, b.cell))
}

impl Strategy for TangJarvis {
    fn name(&self) -> &'static str {
        "tang-jarvis"
    }

    fn plan(&mut self, view: &TeamView<'_>, _rng: &mut dyn RngCore, plans: &mut [Plan]) {
        let n = view.positions.len();
        self.compute_maps(view);
        self.max_gap.clear();
        self.max_gap.resize(n, None);
        self.choice.clear();
        self.choice.resize(n, None);
        self.nearest_unknown.clear();
        self.nearest_unknown.resize(n, None);
        let known = view.known;
        let max_gap = self.params.selection == Selection::MaxGap;
        let want_nearest = self.params.criterion == Criterion::Time;

        // Pass 1: each robot's largest gap (max-gap) or nearest candidate (nearest-own), and its nearest
        // unknown cell for the time criterion. Only robots at the smallest S of a cell have it as a
        // candidate; a robot tied with another there has gap 0.
        for c in (0..known.len()).filter(|&c| known[c].is_unknown()) {
            let (d1, who, d2) = self.nearest_two(n, c);
            if !d1.is_reachable() {
                continue;
            }
            if want_nearest {
                for j in 0..n {
                    let d = self.self_maps[j][c];
                    if d.is_reachable() && better(d, c, self.nearest_unknown[j]) {
                        self.nearest_unknown[j] = Some(Choice { cell: c, dist: d });
                    }
                }
            }
            if d2 == d1 {
                for j in (0..n).filter(|&j| self.self_maps[j][c] == d1) {
                    if max_gap {
                        self.max_gap[j] = self.max_gap[j].max(Some(0));
                    } else if better(d1, c, self.choice[j]) {
                        self.choice[j] = Some(Choice { cell: c, dist: d1 });
                    }
                }
            } else if max_gap {
                self.max_gap[who] = self.max_gap[who].max(Some(gap(d1, d2)));
            } else if better(d1, c, self.choice[who]) {
                self.choice[who] = Some(Choice { cell: c, dist: d1 });
            }
        }

        // Pass 2 (max-gap): among the candidates whose gap is within tie_epsilon of the largest, the
        // smallest S, then the smallest index.
        if max_gap {
            let eps = Dist::from_cells(self.params.tie_epsilon).0;
            let qualifies = |g: Gap, best: Option<Gap>| match best {
                Some(INFINITE) => g == INFINITE,
                Some(b) => g == INFINITE || g.saturating_add(eps) >= b,
                None => false,
            };
            for c in (0..known.len()).filter(|&c| known[c].is_unknown()) {
                let (d1, who, d2) = self.nearest_two(n, c);
                if !d1.is_reachable() {
                    continue;
                }
                if d2 == d1 {
                    for j in 0..n {
                        if self.self_maps[j][c] == d1
                            && qualifies(0, self.max_gap[j])
                            && better(d1, c, self.choice[j])
                        {
                            self.choice[j] = Some(Choice { cell: c, dist: d1 });
                        }
                    }
                } else if qualifies(gap(d1, d2), self.max_gap[who])
                    && better(d1, c, self.choice[who])
                {
                    self.choice[who] = Some(Choice { cell: c, dist: d1 });
                }
            }
        }

        for (i, plan) in plans.iter_mut().enumerate().take(n) {
            let (goal, fallback) = match (self.choice[i], self.params.criterion) {
                (Some(choice), _) => (Some(choice.cell), false),
                (None, Criterion::Energy) => (None, true),
                (None, Criterion::Time) => (self.nearest_unknown[i].map(|c| c.cell), true),
            };
            match goal {
                Some(goal) => {
                    plan.target = Some(goal);
                    plan.fallback = fallback;
                    walk_down(
                        known,
                        &self.self_maps[i],
                        view.positions[i],
                        goal,
                        view.corner_cutting,
                        &mut plan.path,
                    );
                }
                None => plan.stay(fallback),
            }
        }
    }
}

/// Writes into `path` a shortest path from `from` to `goal` on the distance field `s` (computed from
/// `from`), excluding `from`: walking down from the goal, each cell's predecessor is the neighbour q with
/// s(q) + step = s(cell), the smallest index among equals.
fn walk_down<T: swarmex_grid::Passable>(
    grid: &Grid<T>,
    s: &Grid<Dist>,
    from: usize,
    goal: usize,
    corner_cutting: bool,
    path: &mut Vec<usize>,
) {
    path.clear();
    let mut cur = goal;
    while cur != from {
        path.push(cur);
        let mut pred = None;
        for &(dx, dy) in &NEIGHBOURS {
            let Some(q) = step(grid, cur, dx, dy, corner_cutting) else {
                continue;
            };
            let dq = s[q];
            if dq.is_reachable()
                && dq.0 + step_cost(dx, dy) == s[cur].0
                && pred.is_none_or(|p| q < p)
            {
                pred = Some(q);
            }
        }
        cur = pred.expect("a reachable cell has a predecessor on its distance field");
    }
    path.reverse();
}
