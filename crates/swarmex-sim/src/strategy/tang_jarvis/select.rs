//! SPEC 5's choice for every robot, from the cells a [`Survey`] found.
//!
//! Robot i's candidates are the unknown cells c with S(c) > 0, O(c) >= S(c) and O(c) > 0 (O counting as
//! +infinity where no other robot reaches c). Since O_i = min over j != i of S_j, O(c) >= S(c) says that i
//! is a nearest robot at c: the surveyed entries where i is nearest are exactly its candidates (S(c) > 0
//! and O(c) > 0 hold at every unknown cell, which no robot stands on). At an entry where several robots
//! are nearest, O = S for each of them: a candidate of each, with gap 0.

use super::survey::{Entry, Gap, Survey, INFINITE};
use crate::config::Selection;
use swarmex_dt::{Dist, Node};

/// The best cell found so far for one robot, compared by distance then cell index.
#[derive(Clone, Copy, Debug)]
pub(super) struct Choice {
    pub cell: Node,
    pub dist: Dist,
}

/// The choice's buffers, kept between plans.
#[derive(Default)]
pub(super) struct Choosing {
    /// Each robot's largest gap so far.
    max_gap: Vec<Option<Gap>>,
    /// The robots tied at an entry.
    tied: Vec<usize>,
}

/// Calls `f(robot, entry, gap)` for every candidate of every robot: each entry is a candidate of the
/// robots nearest to it, with gap O - S (0 where several are nearest).
fn for_each_candidate(
    entries: &[Entry],
    survey: &dyn Survey,
    tied: &mut Vec<usize>,
    mut f: impl FnMut(usize, &Entry, Gap),
) {
    for e in entries {
        if e.tied {
            tied.clear();
            survey.for_each_tied(e, &mut |j| tied.push(j));
            for &j in tied.iter() {
                f(j, e, 0);
            }
        } else {
            f(e.who as usize, e, e.gap());
        }
    }
}

/// Whether `(dist, cell)` beats the choice so far: smaller distance, then smaller index.
#[inline]
fn better(dist: Dist, cell: Node, so_far: Option<Choice>) -> bool {
    so_far.is_none_or(|b| (dist, cell) < (b.dist, b.cell))
}

/// Writes into `choice` each robot's target among its candidates (`None`: no candidate). With
/// `max-gap`: the largest O - S, gaps within `tie_epsilon` cells of it tied (an infinite gap ranks above
/// every finite one), then the smallest S, then the smallest cell index. With `nearest-own`: the
/// smallest S, then the smallest index.
pub(super) fn choose(
    entries: &[Entry],
    survey: &dyn Survey,
    selection: Selection,
    tie_epsilon: f64,
    robots: usize,
    buffers: &mut Choosing,
    choice: &mut Vec<Option<Choice>>,
) {
    choice.clear();
    choice.resize(robots, None);
    let mut take = |j: usize, e: &Entry| {
        if better(e.d1, e.cell, choice[j]) {
            choice[j] = Some(Choice {
                cell: e.cell,
                dist: e.d1,
            });
        }
    };
    let Choosing { max_gap, tied } = buffers;
    match selection {
        Selection::NearestOwn => for_each_candidate(entries, survey, tied, |j, e, _| take(j, e)),
        Selection::MaxGap => {
            max_gap.clear();
            max_gap.resize(robots, None);
            for_each_candidate(entries, survey, tied, |j, _, gap| {
                max_gap[j] = max_gap[j].max(Some(gap));
            });
            let eps = Dist::from_cells(tie_epsilon).0;
            let qualifies = |gap: Gap, best: Option<Gap>| match best {
                Some(INFINITE) => gap == INFINITE,
                Some(b) => gap == INFINITE || gap.saturating_add(eps) >= b,
                None => false,
            };
            for_each_candidate(entries, survey, tied, |j, e, gap| {
                if qualifies(gap, max_gap[j]) {
                    take(j, e);
                }
            });
        }
    }
}
