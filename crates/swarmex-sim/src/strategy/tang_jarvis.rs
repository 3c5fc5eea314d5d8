//! The Tang-Jarvis planner (Tang & Jarvis 2003, section 5; SPEC 5).
//!
//! For robot i, the Self-Map S is the DT from i with every other robot's cell blocked, and the Others-Map O
//! the DT from all the other robots at once with i's cell blocked. Its candidates are the unknown cells c
//! with S(c) > 0, O(c) >= S(c) and O(c) > 0, where O(c) counts as +infinity when no other robot can reach
//! c. It heads for the candidate with the largest O - S (or, with `nearest-own`, the nearest candidate),
//! walking down S.
//!
//! The multi-source Others-Map never needs its own DT: a shortest path from the nearest other robot never
//! passes through a further robot (that robot would be nearer), so O_i(c) = min over j != i of S_j(c).
//! The candidates of i are then exactly the cells where S_i is the smallest of all Self-Maps, ties
//! included, and the gap there is the second smallest minus the smallest. Two kernels compute these:
//!
//! - [`Kernel::TwoLabel`] (the default): the whole team at once, O(N) per step whatever its size:
//!   [`NearestBits`] (two single-label sweeps with bit sets of tied robots) for up to 64 robots,
//!   [`NearestSets`] (the same sweeps with tie lists) beyond.
//! - [`Kernel::PerRobot`]: one Self-Map per robot, the direct reading; O(nN). The reference the other must
//!   equal.
//!
//! The two-label kernel also looks only at the unknown cells next to known free ones: the gap never
//! grows along a robot's shortest paths, so a robot's choice always lies there (see `frontier`). The
//! per-robot reference looks at every unknown cell, so the two agreeing checks that too. With
//! `nearest-own` it computes no second distances at all: every such cell of a robot's region is a
//! candidate, and only the nearest counts.

use super::{team_mask, walk_down, Plan, Strategy, TeamView};
use crate::config::{Criterion, Kernel, Selection, TangJarvisConfig};
use rand::RngCore;
use swarmex_dt::{
    Dist, DistanceTransform, Mask, NearestBits, NearestLabels, NearestSets, MAX_SOURCES, NO_SOURCE,
    OPEN,
};
use swarmex_grid::{with_wide_vectors, Grid, Knowledge};

/// A gap O - S in [`Dist`] units; `INFINITE` when no other robot reaches the cell.
type Gap = u64;
const INFINITE: Gap = u64::MAX;

/// One reachable unknown cell: its nearest robot distance `d1` (from robot `who`, the first of any tied
/// robots), whether several robots are that near, and the nearest other robot's `d2` (equal to `d1` on
/// a tie; only `max-gap` reads it, and the two-label kernel computes it only for that selection).
#[derive(Clone, Copy, Debug)]
struct Entry {
    cell: u32,
    who: u32,
    tied: bool,
    d1: Dist,
    d2: Dist,
}

impl Entry {
    fn tied(&self) -> bool {
        self.tied
    }

    /// The gap of the nearest robot, for an untied cell.
    fn gap(&self) -> Gap {
        if self.d2.is_reachable() {
            self.d2.0 - self.d1.0
        } else {
            INFINITE
        }
    }
}

/// The best cell found so far for one robot, compared by distance then cell index.
#[derive(Clone, Copy, Debug)]
struct Choice {
    cell: u32,
    dist: Dist,
}

/// Whether `(dist, cell)` beats the choice so far: smaller distance, then smaller index.
#[inline]
fn better(dist: Dist, cell: u32, so_far: Option<Choice>) -> bool {
    so_far.is_none_or(|b| (dist, cell) < (b.dist, b.cell))
}

/// The Tang-Jarvis planner, with its kernels and scratch buffers kept between steps.
pub struct TangJarvis {
    params: TangJarvisConfig,
    mask: Mask,
    robots: Vec<u32>,
    dt: DistanceTransform,
    sets: NearestSets,
    bits: NearestBits,
    self_maps: Vec<Vec<Dist>>,
    entries: Vec<Entry>,
    max_gap: Vec<Option<Gap>>,
    choice: Vec<Option<Choice>>,
    fallback_field: Vec<Dist>,
    found: Vec<u32>,
    path: Vec<u32>,
    /// The unknown cells the two-label kernel's choice is made among, and the scratch planes they are
    /// found with (see `frontier`).
    targets: Vec<u32>,
    frontier_scratch: Vec<u8>,
    /// The robots tied at an entry, while `select` looks at it.
    tied: Vec<usize>,
}

impl TangJarvis {
    /// Returns a planner with the given parameters.
    pub fn new(params: TangJarvisConfig) -> Self {
        TangJarvis {
            params,
            mask: Mask::new(),
            robots: Vec::new(),
            dt: DistanceTransform::new(),
            sets: NearestSets::new(),
            bits: NearestBits::new(),
            self_maps: Vec::new(),
            entries: Vec::new(),
            max_gap: Vec::new(),
            choice: Vec::new(),
            fallback_field: Vec::new(),
            found: Vec::new(),
            path: Vec::new(),
            targets: Vec::new(),
            frontier_scratch: Vec::new(),
            tied: Vec::new(),
        }
    }

    /// Runs the kernel and lists the reachable unknown cells the choice is made among (with the two-label
    /// kernel the frontier ones, with the reference all), each with its nearest two robot distances.
    fn survey(&mut self, view: &TeamView<'_>) {
        let n = self.robots.len();
        let (w, h) = (view.known.width(), view.known.height());
        let stride = self.mask.stride();
        self.entries.clear();
        match self.params.kernel {
            Kernel::TwoLabel => {
                // Only the unknown cells next to known free ones can be chosen (see `frontier`), so
                // only they need their second distance.
                frontier(
                    view.known,
                    &self.mask,
                    &mut self.frontier_scratch,
                    &mut self.targets,
                );
                let (mask, robots, targets) = (&self.mask, &self.robots, &self.targets);
                // Only the gaps need second distances: with `nearest-own`, every frontier cell of a
                // robot's region (where its S is the smallest, so O >= S) is a candidate, and the
                // nearest wins, so the kernel's phase 2 has nothing to do.
                let second_for: &[u32] = match self.params.selection {
                    Selection::MaxGap => targets,
                    Selection::NearestOwn => &[],
                };
                if n <= MAX_SOURCES {
                    self.bits
                        .run_for(mask, robots, view.corner_cutting, second_for);
                    collect(targets, &self.bits, &mut self.entries);
                } else {
                    self.sets
                        .run_for(mask, robots, view.corner_cutting, second_for);
                    collect(targets, &self.sets, &mut self.entries);
                }
            }
            Kernel::PerRobot => {
                while self.self_maps.len() < n {
                    self.self_maps.push(Vec::new());
                }
                for (j, &r) in self.robots.iter().enumerate() {
                    self.dt.run(
                        &self.mask,
                        &[r],
                        view.corner_cutting,
                        &mut self.self_maps[j],
                    );
                }
                for y in 0..h {
                    for x in 0..w {
                        if !view.known[y * w + x].is_unknown() {
                            continue;
                        }
                        let p = (y + 1) * stride + x + 1;
                        let (mut d1, mut who, mut d2) = (Dist::UNREACHABLE, 0, Dist::UNREACHABLE);
                        for (j, map) in self.self_maps[..n].iter().enumerate() {
                            let d = map[p];
                            if d < d1 {
                                d2 = d1;
                                d1 = d;
                                who = j as u32;
                            } else if d < d2 {
                                d2 = d;
                            }
                        }
                        if d1.is_reachable() {
                            self.entries.push(Entry {
                                cell: p as u32,
                                who,
                                tied: d1 == d2,
                                d1,
                                d2,
                            });
                        }
                    }
                }
            }
        }
    }

    /// The two-label kernel of the last plan: the bit-set one for teams it can hold, else the general one.
    fn labels(&self) -> &dyn NearestLabels {
        if self.robots.len() <= MAX_SOURCES {
            &self.bits
        } else {
            &self.sets
        }
    }

    /// Calls `f` with every robot at the nearest distance of a tied entry.
    fn for_each_tied(&self, e: &Entry, mut f: impl FnMut(usize)) {
        let p = e.cell as usize;
        match self.params.kernel {
            Kernel::TwoLabel => {
                let labels = self.labels();
                f(labels.first(p).source as usize);
                f(labels.second(p).source as usize);
                labels.for_each_extra_tie(p, &mut |j| f(j as usize));
            }
            Kernel::PerRobot => {
                for (j, map) in self.self_maps[..self.robots.len()].iter().enumerate() {
                    if map[p] == e.d1 {
                        f(j);
                    }
                }
            }
        }
    }

    /// Picks each robot's candidate from the surveyed entries.
    fn select(&mut self) {
        let n = self.robots.len();
        self.choice.clear();
        self.choice.resize(n, None);
        let entries = std::mem::take(&mut self.entries);
        let mut tied = std::mem::take(&mut self.tied);
        match self.params.selection {
            Selection::NearestOwn => {
                for e in &entries {
                    if e.tied() {
                        tied.clear();
                        self.for_each_tied(e, |j| tied.push(j));
                        for &j in &tied {
                            if better(e.d1, e.cell, self.choice[j]) {
                                self.choice[j] = Some(Choice {
                                    cell: e.cell,
                                    dist: e.d1,
                                });
                            }
                        }
                    } else if better(e.d1, e.cell, self.choice[e.who as usize]) {
                        self.choice[e.who as usize] = Some(Choice {
                            cell: e.cell,
                            dist: e.d1,
                        });
                    }
                }
            }
            Selection::MaxGap => {
                // Pass 1: each robot's largest gap. Pass 2: among its candidates within tie_epsilon of
                // that, the smallest S, then the smallest index.
                self.max_gap.clear();
                self.max_gap.resize(n, None);
                for e in &entries {
                    if e.tied() {
                        tied.clear();
                        self.for_each_tied(e, |j| tied.push(j));
                        for &j in &tied {
                            self.max_gap[j] = self.max_gap[j].max(Some(0));
                        }
                    } else {
                        let w = e.who as usize;
                        self.max_gap[w] = self.max_gap[w].max(Some(e.gap()));
                    }
                }
                let eps = Dist::from_cells(self.params.tie_epsilon).0;
                let qualifies = |g: Gap, best: Option<Gap>| match best {
                    Some(INFINITE) => g == INFINITE,
                    Some(b) => g == INFINITE || g.saturating_add(eps) >= b,
                    None => false,
                };
                for e in &entries {
                    if e.tied() {
                        tied.clear();
                        self.for_each_tied(e, |j| tied.push(j));
                        for &j in &tied {
                            if qualifies(0, self.max_gap[j]) && better(e.d1, e.cell, self.choice[j])
                            {
                                self.choice[j] = Some(Choice {
                                    cell: e.cell,
                                    dist: e.d1,
                                });
                            }
                        }
                    } else {
                        let w = e.who as usize;
                        if qualifies(e.gap(), self.max_gap[w])
                            && better(e.d1, e.cell, self.choice[w])
                        {
                            self.choice[w] = Some(Choice {
                                cell: e.cell,
                                dist: e.d1,
                            });
                        }
                    }
                }
            }
        }
        self.entries = entries;
        self.tied = tied;
    }

    /// Robot i's Self-Map value at padded cell p, wherever the kernel keeps it (always along shortest
    /// paths to i's candidates).
    #[inline]
    fn self_dist(&self, i: usize, p: usize) -> Dist {
        match self.params.kernel {
            // Direct calls: a path walk asks for eight neighbours per step.
            Kernel::TwoLabel if self.robots.len() <= MAX_SOURCES => {
                self.bits.dist_from(p, i as u32)
            }
            Kernel::TwoLabel => self.sets.dist_from(p, i as u32),
            Kernel::PerRobot => self.self_maps[i][p],
        }
    }
}

/// Lists into `targets` (padded indices, ascending) the unknown cells of `known` with a known free
/// 8-neighbour, using `scratch` for its planes.
///
/// The planner's choice is always one of these. Along a shortest path from robot i to a cell where i is
/// nearest, i stays nearest and the gap O - S never grows: a step c' -> c gives S(c) = S(c') + step and
/// O(c) <= O(c') + step. So the first unknown cell on such a path is a candidate at least as good as the
/// cell (a gap as large, a smaller S), and the cell chosen, by either selection, has a known free
/// predecessor: the robot's own cell, or a cell it sensed.
fn frontier(known: &Grid<Knowledge>, mask: &Mask, scratch: &mut Vec<u8>, targets: &mut Vec<u32>) {
    let (w, stride, len) = (known.width(), mask.stride(), mask.len());
    targets.clear();
    if len < 2 * stride + 2 {
        return;
    }
    // Four planes in the padded layout: the known free cells, each cell's "a known free cell lies in
    // my row of three" (so that a 3 x 3 neighbourhood is three bytes), the unknown cells, and the
    // flags. Each is one pass over parallel slices, which the compiler vectorises; the few flagged
    // cells are then found eight at a time.
    scratch.clear();
    scratch.resize(4 * len, 0);
    let (free, rest) = scratch.split_at_mut(len);
    let (near, rest) = rest.split_at_mut(len);
    let (unknown, flags) = rest.split_at_mut(len);
    for (y, row) in known.cells().chunks(w.max(1)).enumerate() {
        let start = (y + 1) * stride + 1;
        let cells = free[start..start + w]
            .iter_mut()
            .zip(&mut unknown[start..start + w]);
        for ((f, u), k) in cells.zip(row) {
            *f = (*k == Knowledge::Free) as u8;
            *u = (*k == Knowledge::Unknown) as u8;
        }
    }
    let count = len - 2 * stride;
    with_wide_vectors(|| {
        for (i, n) in near[1..len - 1].iter_mut().enumerate() {
            *n = free[i] | free[i + 1] | free[i + 2];
        }
        let rows = (near[..count].iter().zip(&near[stride..stride + count]))
            .zip(&near[2 * stride..])
            .zip(&unknown[stride..stride + count]);
        for (flag, (((&above, &here), &below), &u)) in flags.iter_mut().zip(rows) {
            *flag = u & (above | here | below);
        }
    });
    swarmex_dt::for_each_flagged(&flags[..count], |i| targets.push((stride + i) as u32));
}

/// Lists every reachable cell of `targets` with its nearest two robot distances from a two-label kernel
/// (generic, so that the per-cell calls are direct).
fn collect<K: NearestLabels>(targets: &[u32], labels: &K, entries: &mut Vec<Entry>) {
    for &p in targets {
        let p = p as usize;
        let (f, s) = (labels.first(p), labels.second(p));
        if f.dist.is_reachable() {
            entries.push(Entry {
                cell: p as u32,
                who: f.source,
                // A tie is a second source at the nearest distance. (The bit-set and list kernels
                // name no second source elsewhere, so this holds even where `run_for` gave no
                // second distance.)
                tied: s.source != NO_SOURCE && s.dist == f.dist,
                d1: f.dist,
                d2: s.dist,
            });
        }
    }
}

impl Strategy for TangJarvis {
    fn name(&self) -> &'static str {
        "tang-jarvis"
    }

    fn plan(&mut self, view: &TeamView<'_>, _rng: &mut dyn RngCore, plans: &mut [Plan]) {
        team_mask(view, &mut self.mask, &mut self.robots);
        // A lone robot owns every cell it can reach (O = +infinity), so all its gaps tie at infinity and
        // both selections take the nearest reachable unknown cell, smallest S then smallest index: a sweep
        // that stops at the first unknown cell it settles gives exactly that, without the survey.
        let lone = self.robots.len() == 1;
        if !lone {
            self.survey(view);
            self.select();
        }
        let mut path = std::mem::take(&mut self.path);
        for (i, plan) in plans.iter_mut().enumerate().take(self.robots.len()) {
            let from = self.robots[i] as usize;
            let choice = if lone { None } else { self.choice[i] };
            let goal = if let Some(choice) = choice {
                let goal = choice.cell as usize;
                let s = |p| self.self_dist(i, p);
                walk_down(&self.mask, s, from, goal, view.corner_cutting, &mut path);
                plan.fallback = false;
                goal
            } else if (lone || self.params.criterion == Criterion::Time)
                && self.nearest_unknown(view, i)
            {
                // Alone, this is the candidate; otherwise the time criterion's fallback.
                let goal = self.found[0] as usize;
                let field = &self.fallback_field;
                walk_down(
                    &self.mask,
                    |p| field[p],
                    from,
                    goal,
                    view.corner_cutting,
                    &mut path,
                );
                plan.fallback = !lone;
                goal
            } else {
                plan.stay(true);
                continue;
            };
            plan.target = Some(self.mask.unpadded(goal));
            plan.path.clear();
            plan.path
                .extend(path.iter().map(|&p| self.mask.unpadded(p as usize)));
        }
        self.path = path;
    }
}

impl TangJarvis {
    /// The time criterion's fallback: finds robot i's nearest reachable unknown cell (smallest S, then
    /// smallest index) into `found[0]`, with its Self-Map so far in `fallback_field`. Returns false when
    /// no unknown cell is reachable.
    fn nearest_unknown(&mut self, view: &TeamView<'_>, i: usize) -> bool {
        let (mask, known) = (&self.mask, view.known);
        let unknown = |p: usize| mask.get(p) == OPEN && known[mask.unpadded(p)].is_unknown();
        self.dt.run_until(
            mask,
            &[self.robots[i]],
            view.corner_cutting,
            &mut self.fallback_field,
            unknown,
            &mut self.found,
        );
        self.found.sort_unstable();
        !self.found.is_empty()
    }
}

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
    dt.compute(known, &[me], &others, view.corner_cutting, &mut self_map);
    let mut others_map = Grid::new(known.width(), known.height(), Dist::UNREACHABLE);
    if !others.is_empty() {
        dt.compute(known, &others, &[me], view.corner_cutting, &mut others_map);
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
