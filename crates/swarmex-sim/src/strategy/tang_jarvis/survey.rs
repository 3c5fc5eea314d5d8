//! The planner's kernels: how it finds, at a planning moment, each unknown cell's nearest robots and
//! their distances, which is all SPEC 5's choice needs ([`Survey`]). The kernel is chosen once, when the
//! planner first sees its team: the two-label transform ([`TwoLabelSurvey`], bit sets or tie lists by team
//! size) or one Self-Map per robot ([`PerRobotSurvey`], the reference).

use super::super::SpaceMasks;
use swarmex_dt::{
    path_down, BitSets, Dist, DistanceTransform, Field, Mask, NearestLabels, Node, TieLists,
    TieSets, TwoLabel, UnknownEdge, MAX_SOURCES, NO_SOURCE,
};
use swarmex_grid::{Grid, Knowledge};

/// A gap O - S in [`Dist`] units; `INFINITE` when no other robot reaches the cell.
pub(super) type Gap = u64;
/// The gap of a cell no other robot reaches.
pub(super) const INFINITE: Gap = u64::MAX;

/// One reachable unknown cell: its nearest robot distance `d1` (from robot `who`, the first of any tied
/// robots), whether several robots are that near, and the nearest other robot's `d2` (equal to `d1` on
/// a tie; only `max-gap` reads it, and the two-label kernel computes it only for that selection).
#[derive(Clone, Copy, Debug)]
pub(super) struct Entry {
    pub cell: Node,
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
/// and the robots' nodes.
pub(super) struct Moment<'a> {
    pub known: &'a Grid<Knowledge>,
    pub mask: &'a Mask,
    pub robots: &'a [Node],
    /// With robots on different configuration spaces, each robot's own mask (the per-robot kernel
    /// takes it).
    pub spaces: Option<&'a SpaceMasks>,
}

impl Moment<'_> {
    /// Robot `j`'s mask: its own space's, or the team's.
    pub fn mask_of(&self, j: usize) -> &Mask {
        super::super::robot_mask(self.spaces, self.mask, j)
    }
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
    /// Writes into `path` the cells of a shortest path of robot `i` to `goal`, down its Self-Map.
    fn path(&self, moment: &Moment<'_>, i: usize, goal: Node, path: &mut Vec<usize>);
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
/// cells next to known free ones (the [`UnknownEdge`]; see the note below), and computes second
/// distances only where the gaps are wanted.
///
/// The planner's choice is always one of those cells. Along a shortest path from robot i to a cell
/// where i is nearest, i stays nearest and the gap O - S never grows: a step c' -> c gives
/// S(c) = S(c') + step and O(c) <= O(c') + step. So the first unknown cell on such a path is a candidate
/// at least as good as the cell (a gap as large, a smaller S), and the cell chosen, by either selection,
/// has a known free predecessor: the robot's own cell, or a cell it sensed.
#[derive(Default)]
pub(super) struct TwoLabelSurvey<S: TieSets> {
    labels: TwoLabel<S>,
    edge: UnknownEdge,
}

impl<S: TieSets + Send> Survey for TwoLabelSurvey<S> {
    fn capacity(&self) -> usize {
        TwoLabel::<S>::MAX_SOURCES
    }

    fn survey(&mut self, moment: &Moment<'_>, gaps: bool, entries: &mut Vec<Entry>) {
        let edge = self.edge.find(moment.known, moment.mask);
        // Only the gaps need second distances: with `nearest-own`, every edge cell of a robot's region
        // (where its S is the smallest, so O >= S) is a candidate, and the nearest wins, so the kernel's
        // phase 2 has nothing to do.
        let second_for: &[Node] = if gaps { edge } else { &[] };
        self.labels.run_for(moment.mask, moment.robots, second_for);
        entries.clear();
        for &p in edge {
            let (f, s) = (self.labels.first(p), self.labels.second(p));
            if f.dist.is_reachable() {
                entries.push(Entry {
                    cell: p,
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
        let p = e.cell;
        f(self.labels.first(p).source as usize);
        f(self.labels.second(p).source as usize);
        self.labels.for_each_extra_tie(p, &mut |j| f(j as usize));
    }

    fn path(&self, moment: &Moment<'_>, i: usize, goal: Node, path: &mut Vec<usize>) {
        // The kernel keeps S_i exactly along i's shortest paths to the cells where it is nearest.
        let s = |node| self.labels.dist_from(node, i as u32);
        path_down(moment.mask, s, moment.robots[i], goal, path);
    }
}

/// Robots on several configuration spaces (SPEC 13's footprints): one two-label transform a space,
/// its robots the sources on its own mask, combined cell by cell: a cell's nearest robot is the nearest
/// of the spaces' nearest, and the nearest other robot's distance the least of its own space's second
/// and the other spaces' first. Exact as [`PerRobotSurvey`] is (robot j's distances are on j's space),
/// at a few transforms a space instead of one a robot. Like the per-robot kernel it looks at every
/// unknown cell: with robots on different spaces, a gap may grow along a shortest path (a cell open to
/// one robot may be closed to another), so the edge cells are not enough.
#[derive(Default)]
pub(super) struct SpacesSurvey {
    labels: Vec<TwoLabel<TieLists>>,
    /// Each space's robots (team indices, ascending) and their nodes.
    members: Vec<Vec<u32>>,
    nodes: Vec<Node>,
    unknown: Vec<Node>,
}

impl SpacesSurvey {
    /// The team index of space `m`'s local source `j`.
    fn global(&self, m: usize, j: u32) -> u32 {
        self.members[m][j as usize]
    }
}

impl Survey for SpacesSurvey {
    fn capacity(&self) -> usize {
        usize::MAX
    }

    fn survey(&mut self, moment: &Moment<'_>, _gaps: bool, entries: &mut Vec<Entry>) {
        let spaces = moment.spaces.expect("robots on several spaces");
        let k = spaces.count();
        self.labels.resize_with(k, TwoLabel::new);
        self.members.resize_with(k, Vec::new);
        self.unknown.clear();
        self.unknown.extend(
            moment
                .mask
                .nodes()
                .filter(|&(c, _)| moment.known[c].is_unknown())
                .map(|(_, p)| p),
        );
        for m in 0..k {
            self.members[m].clear();
            self.nodes.clear();
            for (i, &r) in moment.robots.iter().enumerate() {
                if spaces.space_of(i) == m {
                    self.members[m].push(i as u32);
                    self.nodes.push(r);
                }
            }
            self.labels[m].run_for(spaces.mask(m), &self.nodes, &self.unknown);
        }
        entries.clear();
        for &p in &self.unknown {
            // The nearest of the spaces' nearest (the lowest team index on a tie), and how many are
            // that near.
            let (mut d1, mut who, mut space) = (Dist::UNREACHABLE, u32::MAX, 0);
            for m in 0..k {
                let f = self.labels[m].first(p);
                if f.dist.is_reachable() {
                    let g = self.global(m, f.source);
                    if (f.dist, g) < (d1, who) {
                        (d1, who, space) = (f.dist, g, m);
                    }
                }
            }
            if !d1.is_reachable() {
                continue;
            }
            let mut d2 = self.labels[space].second(p).dist;
            for m in (0..k).filter(|&m| m != space) {
                d2 = d2.min(self.labels[m].first(p).dist);
            }
            entries.push(Entry {
                cell: p,
                who,
                tied: d2 == d1,
                d1,
                d2,
            });
        }
    }

    fn for_each_tied(&self, e: &Entry, f: &mut dyn FnMut(usize)) {
        let p = e.cell;
        for (m, labels) in self.labels.iter().enumerate() {
            let first = labels.first(p);
            if first.dist != e.d1 {
                continue;
            }
            f(self.global(m, first.source) as usize);
            let second = labels.second(p);
            if second.source != NO_SOURCE && second.dist == e.d1 {
                f(self.global(m, second.source) as usize);
            }
            labels.for_each_extra_tie(p, &mut |j| f(self.global(m, j) as usize));
        }
    }

    fn path(&self, moment: &Moment<'_>, i: usize, goal: Node, path: &mut Vec<usize>) {
        let spaces = moment.spaces.expect("robots on several spaces");
        let m = spaces.space_of(i);
        let local = self.members[m]
            .iter()
            .position(|&g| g as usize == i)
            .expect("every robot is in its space") as u32;
        let s = |node| self.labels[m].dist_from(node, local);
        path_down(moment.mask_of(i), s, moment.robots[i], goal, path);
    }
}

/// One Self-Map per robot, the direct reading of SPEC 5; O(nN). It looks at every unknown cell, so its
/// agreeing with [`TwoLabelSurvey`] checks that the edge cells are enough.
#[derive(Default)]
pub(super) struct PerRobotSurvey {
    dt: DistanceTransform,
    self_maps: Vec<Field>,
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
            self.self_maps.push(Field::new());
        }
        for (j, &r) in moment.robots.iter().enumerate() {
            self.dt.run(moment.mask_of(j), &[r], &mut self.self_maps[j]);
        }
        entries.clear();
        for (c, p) in moment.mask.nodes() {
            if !moment.known[c].is_unknown() {
                continue;
            }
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
                    cell: p,
                    who,
                    tied: d1 == d2,
                    d1,
                    d2,
                });
            }
        }
    }

    fn for_each_tied(&self, e: &Entry, f: &mut dyn FnMut(usize)) {
        let p = e.cell;
        for (j, map) in self.self_maps[..self.robots].iter().enumerate() {
            if map[p] == e.d1 {
                f(j);
            }
        }
    }

    fn path(&self, moment: &Moment<'_>, i: usize, goal: Node, path: &mut Vec<usize>) {
        let map = &self.self_maps[i];
        path_down(
            moment.mask_of(i),
            |node| map[node],
            moment.robots[i],
            goal,
            path,
        );
    }
}
