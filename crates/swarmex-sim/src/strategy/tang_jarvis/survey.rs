//! The planner's kernels: how it finds, at a planning moment, each unknown cell's nearest robots and
//! their distances, which is all SPEC 5's choice needs ([`Survey`]). The kernel is chosen once, when the
//! planner first sees its team: the two-label transform ([`TwoLabelSurvey`], bit sets or tie lists by team
//! size) or one Self-Map per robot ([`PerRobotSurvey`], the reference).

use super::super::walk_down;
use swarmex_dt::{
    BitSets, Dist, DistanceTransform, Mask, NearestLabels, TieLists, TieSets, TwoLabel,
    MAX_SOURCES, NO_SOURCE,
};
use swarmex_grid::{with_wide_vectors, Grid, Knowledge};

/// A gap O - S in [`Dist`] units; `INFINITE` when no other robot reaches the cell.
pub(super) type Gap = u64;
/// The gap of a cell no other robot reaches.
pub(super) const INFINITE: Gap = u64::MAX;

/// One reachable unknown cell: its nearest robot distance `d1` (from robot `who`, the first of any tied
/// robots), whether several robots are that near, and the nearest other robot's `d2` (equal to `d1` on
/// a tie; only `max-gap` reads it, and the two-label kernel computes it only for that selection).
#[derive(Clone, Copy, Debug)]
pub(super) struct Entry {
    pub cell: u32,
    pub who: u32,
    pub tied: bool,
    pub d1: Dist,
    pub d2: Dist,
}

impl Entry {
    /// The gap of the nearest robot, for an untied cell.
    pub fn gap(&self) -> Gap {
        if self.d2.is_reachable() {
            self.d2.0 - self.d1.0
        } else {
            INFINITE
        }
    }
}

/// A planning moment as the kernels see it: the shared map, the team mask (every robot's cell blocked)
/// and the robots' padded cells.
pub(super) struct Moment<'a> {
    pub known: &'a Grid<Knowledge>,
    pub mask: &'a Mask,
    pub robots: &'a [u32],
    pub corner_cutting: bool,
}

/// How the planner finds each unknown cell's nearest robots.
pub(super) trait Survey: Send {
    /// The largest team the kernel plans for.
    fn capacity(&self) -> usize;
    /// Runs the kernel and lists into `entries` the reachable unknown cells the choice is made among,
    /// each with its nearest two robot distances; with `gaps` false only the nearest is wanted.
    fn survey(&mut self, moment: &Moment<'_>, gaps: bool, entries: &mut Vec<Entry>);
    /// Calls `f` with every robot at the nearest distance of a tied entry.
    fn for_each_tied(&self, e: &Entry, f: &mut dyn FnMut(usize));
    /// Writes into `path` a shortest path of robot `i` from `from` to `goal`, down its Self-Map.
    fn path(&self, moment: &Moment<'_>, i: usize, from: usize, goal: usize, path: &mut Vec<u32>);
}

/// Returns the kernel for a team of `robots`.
pub(super) fn survey_for(kernel: crate::config::Kernel, robots: usize) -> Box<dyn Survey> {
    match kernel {
        crate::config::Kernel::PerRobot => Box::new(PerRobotSurvey::default()),
        crate::config::Kernel::TwoLabel if robots <= MAX_SOURCES => {
            Box::new(TwoLabelSurvey::<BitSets>::default())
        }
        crate::config::Kernel::TwoLabel => Box::new(TwoLabelSurvey::<TieLists>::default()),
    }
}

/// The whole team at once, O(N) per step whatever its size ([`TwoLabel`]). It looks only at the unknown
/// cells next to known free ones (see [`unknown_edge`]), and computes second distances only where the
/// gaps are wanted.
#[derive(Default)]
pub(super) struct TwoLabelSurvey<S: TieSets> {
    labels: TwoLabel<S>,
    /// The unknown edge cells, and the scratch planes they are found with.
    edge: Vec<u32>,
    scratch: Vec<u8>,
}

impl<S: TieSets + Send> Survey for TwoLabelSurvey<S> {
    fn capacity(&self) -> usize {
        TwoLabel::<S>::MAX_SOURCES
    }

    fn survey(&mut self, moment: &Moment<'_>, gaps: bool, entries: &mut Vec<Entry>) {
        unknown_edge(moment.known, moment.mask, &mut self.scratch, &mut self.edge);
        // Only the gaps need second distances: with `nearest-own`, every edge cell of a robot's region
        // (where its S is the smallest, so O >= S) is a candidate, and the nearest wins, so the kernel's
        // phase 2 has nothing to do.
        let second_for: &[u32] = if gaps { &self.edge } else { &[] };
        self.labels.run_for(
            moment.mask,
            moment.robots,
            moment.corner_cutting,
            second_for,
        );
        entries.clear();
        for &p in &self.edge {
            let p = p as usize;
            let (f, s) = (self.labels.first(p), self.labels.second(p));
            if f.dist.is_reachable() {
                entries.push(Entry {
                    cell: p as u32,
                    who: f.source,
                    // A tie is a second source at the nearest distance. (The kernels name no second
                    // source elsewhere, so this holds even where `run_for` gave no second distance.)
                    tied: s.source != NO_SOURCE && s.dist == f.dist,
                    d1: f.dist,
                    d2: s.dist,
                });
            }
        }
    }

    fn for_each_tied(&self, e: &Entry, f: &mut dyn FnMut(usize)) {
        let p = e.cell as usize;
        f(self.labels.first(p).source as usize);
        f(self.labels.second(p).source as usize);
        self.labels.for_each_extra_tie(p, &mut |j| f(j as usize));
    }

    fn path(&self, moment: &Moment<'_>, i: usize, from: usize, goal: usize, path: &mut Vec<u32>) {
        // The kernel keeps S_i exactly along i's shortest paths to the cells where it is nearest.
        let s = |p| self.labels.dist_from(p, i as u32);
        walk_down(moment.mask, s, from, goal, moment.corner_cutting, path);
    }
}

/// One Self-Map per robot, the direct reading of SPEC 5; O(nN). It looks at every unknown cell, so its
/// agreeing with [`TwoLabelSurvey`] checks that the edge cells are enough.
#[derive(Default)]
pub(super) struct PerRobotSurvey {
    dt: DistanceTransform,
    self_maps: Vec<Vec<Dist>>,
    robots: usize,
}

impl Survey for PerRobotSurvey {
    fn capacity(&self) -> usize {
        usize::MAX
    }

    fn survey(&mut self, moment: &Moment<'_>, _gaps: bool, entries: &mut Vec<Entry>) {
        let n = moment.robots.len();
        self.robots = n;
        while self.self_maps.len() < n {
            self.self_maps.push(Vec::new());
        }
        for (j, &r) in moment.robots.iter().enumerate() {
            self.dt.run(
                moment.mask,
                &[r],
                moment.corner_cutting,
                &mut self.self_maps[j],
            );
        }
        let (known, stride) = (moment.known, moment.mask.stride());
        let (w, h) = (known.width(), known.height());
        entries.clear();
        for y in 0..h {
            for x in 0..w {
                if !known[y * w + x].is_unknown() {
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
                    entries.push(Entry {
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

    fn for_each_tied(&self, e: &Entry, f: &mut dyn FnMut(usize)) {
        let p = e.cell as usize;
        for (j, map) in self.self_maps[..self.robots].iter().enumerate() {
            if map[p] == e.d1 {
                f(j);
            }
        }
    }

    fn path(&self, moment: &Moment<'_>, i: usize, from: usize, goal: usize, path: &mut Vec<u32>) {
        let map = &self.self_maps[i];
        walk_down(
            moment.mask,
            |p| map[p],
            from,
            goal,
            moment.corner_cutting,
            path,
        );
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
fn unknown_edge(
    known: &Grid<Knowledge>,
    mask: &Mask,
    scratch: &mut Vec<u8>,
    targets: &mut Vec<u32>,
) {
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
