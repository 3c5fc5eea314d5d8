//! A small team among robots it only knows of (a group with its records of others, or the working
//! robots beside undetected failed ones): each robot's choice by two waves of its own that stop once
//! they have found it, rather than the survey's two waves over the whole map.
//!
//! Write S for the robot's Self-Map and O for its Others-Map, and call a cell the robot's when no other
//! robot is nearer (O >= S). Two facts carry the search:
//! - a shortest path of S to a cell of the robot's passes only cells of the robot's (a nearer robot at
//!   one would be nearer beyond it), so S's wave need not spread from other cells;
//! - along such a path the gap O - S never grows: for a cell f on it before c, S(c) = S(f) + D(f, c)
//!   and O(c) <= O(f) + D(f, c) (S's mask blocks every robot's cell, O's only the planner's, so S's
//!   paths are O's too).
//!
//! S's wave meets cells in the order of the choice's tie-break (smallest S, then index), one whole cell
//! of distance at a time. Every cell beyond bucket k is reached through a cell of the robot's in buckets
//! k - 1 or k (no step is longer than sqrt(2)), so the largest gap there bounds every gap not yet met;
//! before the first bucket, the robot's moves give the bound. O need be known only up to S plus that
//! bound, so its wave goes out just ahead of S's, each resumed where it paused. Once a candidate met has
//! a gap as large as the bound, the largest gap is known, and the choice (the nearest candidate whose gap
//! is within `tie_epsilon` of it) has been met. With `nearest-own` the first candidate met is the choice,
//! and O need be known only up to S. Like the survey, the waves look at the unknown cells next to known
//! free ones only.
//!
//! When some move of the robot leads to a cell no other robot reaches, gaps may be infinite and no bound
//! holds; the planner then surveys as for any team.

use super::select::Choice;
use super::survey::Moment;
use crate::config::Selection;
use swarmex_dt::{path_down, Dist, DistanceTransform, Field, Node, DIAG, UNIT};
use swarmex_grid::{moves, Knowledge, NEIGHBOURS};

/// The two waves of one robot among others, with their fields and buffers kept between plans.
#[derive(Default)]
pub(super) struct SoloSearch {
    self_dt: DistanceTransform,
    others_dt: DistanceTransform,
    self_map: Field,
    others_map: Field,
    /// The others' nodes.
    others: Vec<Node>,
    /// The robot's moves, with their steps.
    moves: Vec<(Node, u64)>,
    /// The candidates S's wave met (unknown edge cells where no other robot is nearer), with S and
    /// the gap.
    met: Vec<(Dist, Node, u64)>,
}

impl SoloSearch {
    /// Returns the choice of robot `i` of `moment` (every other robot an other), with its waves kept
    /// within `reach`.
    pub fn choose(
        &mut self,
        moment: &Moment<'_>,
        i: usize,
        selection: Selection,
        tie_epsilon: f64,
        reach: Reach,
    ) -> Solo {
        let mut others = std::mem::take(&mut self.others);
        others.clear();
        let robots = moment.robots.iter().enumerate();
        others.extend(robots.filter(|&(j, _)| j != i).map(|(_, &r)| r));
        let found = self.search(
            moment,
            moment.robots[i],
            &others,
            selection,
            tie_epsilon,
            reach,
        );
        self.others = others;
        found
    }

    /// The search of [`SoloSearch::choose`] for the robot at `me`.
    fn search(
        &mut self,
        moment: &Moment<'_>,
        me: Node,
        others: &[Node],
        selection: Selection,
        tie_epsilon: f64,
        reach: Reach,
    ) -> Solo {
        let (mask, known) = (moment.mask, moment.known);
        let gaps = selection == Selection::MaxGap;
        let is_edge = |node: Node| {
            let cell = mask.cell(node);
            known[cell].is_unknown()
                && NEIGHBOURS.iter().any(|&(dx, dy)| {
                    known
                        .offset(cell, dx, dy)
                        .is_some_and(|n| known[n] == Knowledge::Free)
                })
        };
        // The bound on the gaps beyond the robot's cell (none is wanted with `nearest-own`).
        let mut bound = match gaps.then(|| self.bound(moment, me, others, reach)) {
            None => 0,
            Some(Bound::Infinite) => return Solo::Unbounded,
            Some(Bound::Negative) => return Solo::Chosen(None),
            Some(Bound::Beyond) => return Solo::Wider,
            Some(Bound::At(b)) => b,
        };
        // The waves go out a whole cell of S at a time, O a bound ahead.
        self.self_dt.start(mask, &[me], &mut self.self_map);
        if !gaps {
            self.others_dt.start(mask, others, &mut self.others_map);
        }
        self.met.clear();
        let mut largest = None;
        // The largest gap of the cells of the last bucket where no other robot is nearer.
        let mut last_front = None;
        for k in 0.. {
            // O exactly up to S + G on every cell of S's bucket k (below k + 1 cells).
            let ahead = Dist((k + 1) * UNIT + bound);
            if k + 1 > reach.me || ahead.floor_cells() + 1 > reach.others {
                return Solo::Wider;
            }
            self.others_dt
                .sweep_to(mask, &mut self.others_map, ahead, |_, _| true);
            // S's wave spreads only from cells where no other robot is nearer: a shortest path to a
            // candidate passes no other cell. Its candidates are the edge cells among them.
            let (others_map, met) = (&self.others_map, &mut self.met);
            let mut front = None;
            let more =
                self.self_dt
                    .sweep_to(mask, &mut self.self_map, Dist(k * UNIT), |node, s| {
                        let o = others_map[node];
                        if o < s {
                            return false;
                        }
                        if node != me {
                            let gap = o.0 - s.0;
                            front = front.max(Some(gap));
                            if is_edge(node) {
                                largest = largest.max(Some(gap));
                                met.push((s, node, gap));
                            }
                        }
                        true
                    });
            debug_assert!(!gaps || largest.is_none_or(|gap| gap <= bound));
            if !more {
                break;
            }
            if gaps && k > 0 {
                // Every cell beyond bucket k is reached through one of buckets k - 1 and k (no step is
                // longer than sqrt(2)), where no other robot is nearer; its gap is no larger.
                match last_front.max(front) {
                    Some(b) => bound = b,
                    None => break,
                }
            }
            last_front = front;
            let chosen = match (gaps, largest) {
                (false, found) => found.is_some(),
                (true, found) => found >= Some(bound),
            };
            if chosen {
                break;
            }
        }
        let eps = Dist::from_cells(tie_epsilon).0;
        let qualifies = |gap: u64| !gaps || largest.is_some_and(|m| gap + eps >= m);
        let best = self
            .met
            .iter()
            .filter(|&&(_, _, gap)| qualifies(gap))
            .map(|&(dist, cell, _)| (dist, cell))
            .min();
        Solo::Chosen(best.map(|(dist, cell)| Choice { cell, dist }))
    }

    /// Returns the bound G on robot `me`'s gaps: the largest O(n) - S(n) over its moves n.
    fn bound(&mut self, moment: &Moment<'_>, me: Node, others: &[Node], reach: Reach) -> Bound {
        let mask = moment.mask;
        // The robot's moves (S of each is its step): legal on the map, into no robot's cell. The
        // first four of `moves` are the orthogonal ones.
        self.moves.clear();
        let to = moves(moment.known, mask.cell(me), mask.corners());
        for (k, to) in to.into_iter().enumerate() {
            let step = if k < 4 { UNIT } else { DIAG };
            match to.map(|c| mask.node(c)) {
                Some(n) if mask.is_open(n) => self.moves.push((n, step)),
                _ => {}
            }
        }
        // O out until every move is settled: the wave then goes on from there.
        self.others_dt.start(mask, others, &mut self.others_map);
        for k in 0.. {
            if k + 1 > reach.others {
                return Bound::Beyond;
            }
            let more =
                self.others_dt
                    .sweep_to(mask, &mut self.others_map, Dist(k * UNIT), |_, _| true);
            let settled = |&(n, _): &(Node, u64)| self.others_map[n].floor_cells() <= k;
            if self.moves.iter().all(settled) {
                break;
            }
            if !more {
                return Bound::Infinite;
            }
        }
        let gap = |&(n, step): &(Node, u64)| self.others_map[n].0 as i128 - step as i128;
        match self.moves.iter().map(gap).max() {
            Some(g) if g >= 0 => Bound::At(g as u64),
            // No move, or none that leads nearer to the robot than to the others: no candidate.
            _ => Bound::Negative,
        }
    }

    /// Writes into `path` the cells of robot `i`'s shortest path to `goal`, down the Self-Map of the
    /// last [`SoloSearch::choose`], which must have been robot `i`'s (exact out to the goal).
    pub fn path(&self, moment: &Moment<'_>, i: usize, goal: Node, path: &mut Vec<usize>) {
        let map = &self.self_map;
        path_down(moment.mask, |n| map[n], moment.robots[i], goal, path);
    }
}

/// How far each wave may go (in whole cells: it settles only cells nearer than that), from the robot
/// and from the nearest of the others: on a part of the map, the nearest open side.
#[derive(Clone, Copy, Debug)]
pub(super) struct Reach {
    pub me: u64,
    pub others: u64,
}

/// What the search found.
pub(super) enum Solo {
    /// The robot's choice (`None`: it has no candidate).
    Chosen(Option<Choice>),
    /// Its gaps may be infinite: no bound holds, survey the team instead.
    Unbounded,
    /// A wave would have to go beyond its reach.
    Wider,
}

/// What the robot's moves say of its gaps.
enum Bound {
    /// O's wave would have to go beyond its reach to tell.
    Beyond,
    /// Some move leads to a cell no other robot reaches: gaps may be infinite.
    Infinite,
    /// Every gap is below zero: the robot has no candidate.
    Negative,
    /// No gap exceeds this.
    At(u64),
}
