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
//! included, and the gap there is the second smallest minus the smallest. A plan is three stages:
//!
//! 1. the survey (`survey.rs`): each unknown cell's nearest robots and their two smallest distances, by
//!    the kernel the configuration names, chosen once: [`Kernel::TwoLabel`](crate::config::Kernel::TwoLabel) (the default; the whole team
//!    at once, O(N) per step whatever its size, looking only at the unknown cells next to known free ones)
//!    or [`Kernel::PerRobot`](crate::config::Kernel::PerRobot) (one Self-Map per robot, the reference the other must equal);
//! 2. the choice (`select.rs`): SPEC 5's candidates and selection;
//! 3. the paths: each robot walks down its Self-Map to its target; with no candidate it stays, or with
//!    `criterion = "time"` heads for its nearest unknown cell.
//!
//! `explain` computes one robot's S, O and candidates the literal way, one plain DT each: the figures
//! draw it, and the tests hold the kernels against it.

mod explain;
mod select;
mod solo;
mod survey;

pub use explain::{explain, Explanation};

use super::{
    robot_mask, team_mask, Needs, OpenSides, Plan, SpaceMasks, Strategy, StrategyInfo, TeamView,
};
use crate::config::{Criterion, Kernel, Selection, TangJarvisConfig};
use rand::RngCore;
use select::{choose, Choice, Choosing};
use solo::{Reach, Solo, SoloSearch};
use survey::{survey_for, Entry, Moment, SpacesSurvey, Survey};
use swarmex_dt::{path_down, DistanceTransform, Field, Mask, Node};

/// The Tang-Jarvis planner, with its kernel and scratch buffers kept between steps.
pub struct TangJarvis {
    params: TangJarvisConfig,
    mask: Mask,
    robots: Vec<Node>,
    /// The kernel, chosen at the first plan for the team's size (again should a larger team come, or
    /// robots on different configuration spaces).
    survey: Option<Box<dyn Survey>>,
    survey_kernel: Option<(Kernel, bool)>,
    /// Each robot's own mask, with robots on different configuration spaces.
    spaces: SpaceMasks,
    /// A team of one among robots without plans, by the two-label kernel: waves that stop at its choice.
    solo: SoloSearch,
    entries: Vec<Entry>,
    choice: Vec<Option<Choice>>,
    choosing: Choosing,
    /// The nearest unknown cell's sweep (a lone robot, and the time criterion), and its field.
    dt: DistanceTransform,
    fallback_field: Field,
    found: Vec<Node>,
    /// How far a wave from each robot may go (see [`OpenSides::reach`]; unbounded on a whole map).
    reach: Vec<u64>,
}

/// The largest team among others planned robot by robot with its own waves (`solo.rs`) rather than by
/// the survey.
pub(crate) const SOLO_TEAM: usize = 8;

impl TangJarvis {
    /// Returns a planner with the given parameters.
    pub fn new(params: TangJarvisConfig) -> Self {
        TangJarvis {
            params,
            mask: Mask::new(),
            robots: Vec::new(),
            survey: None,
            survey_kernel: None,
            spaces: SpaceMasks::default(),
            solo: SoloSearch::default(),
            entries: Vec::new(),
            choice: Vec::new(),
            choosing: Choosing::default(),
            dt: DistanceTransform::new(),
            fallback_field: Field::new(),
            found: Vec::new(),
            reach: Vec::new(),
        }
    }

    /// The time criterion's fallback: finds robot i's nearest reachable unknown cell (smallest S, then
    /// smallest index) into `found[0]`, with its Self-Map so far in `fallback_field`. Returns false when
    /// no unknown cell is reachable.
    fn nearest_unknown(&mut self, view: &TeamView<'_>, i: usize) -> bool {
        let known = view.known;
        let spaces = view.own_spaces().map(|_| &self.spaces);
        let mask = robot_mask(spaces, &self.mask, i);
        let unknown = |node| mask.is_open(node) && known[mask.cell(node)].is_unknown();
        self.dt.run_until(
            mask,
            &[self.robots[i]],
            &mut self.fallback_field,
            unknown,
            &mut self.found,
        );
        self.found.sort_unstable();
        !self.found.is_empty()
    }
}

/// The paper's planner.
pub const INFO: StrategyInfo = StrategyInfo {
    name: "tang-jarvis",
    source: "Tang & Jarvis 2003",
    build: |c| Box::new(TangJarvis::new(c.tang_jarvis)),
    parameters: &["criterion", "selection", "tie_epsilon", "kernel"],
    needs: Needs {
        plans_in_part: SOLO_TEAM,
        ..Needs::WINDOW
    },
    explore_bench: false,
    reference: Some(|known, positions, c| {
        crate::audit::reference::reference_plans(
            known,
            positions,
            &c.tang_jarvis,
            c.motion.corners(),
        )
    }),
};

impl Strategy for TangJarvis {
    fn plan(&mut self, view: &TeamView<'_>, _rng: &mut dyn RngCore, plans: &mut [Plan]) {
        self.plan_view(view, plans, None);
    }

    fn plan_in_part(
        &mut self,
        view: &TeamView<'_>,
        _rng: &mut dyn RngCore,
        plans: &mut [Plan],
        open: OpenSides,
    ) -> bool {
        self.plan_view(view, plans, Some(open))
    }
}

impl TangJarvis {
    /// Plans the team. On a part of the team's map (beyond the `open` sides, when given) returns false
    /// as soon as a wave would have to reach an open side; true when the plans are the whole map's.
    fn plan_view(
        &mut self,
        view: &TeamView<'_>,
        plans: &mut [Plan],
        open: Option<OpenSides>,
    ) -> bool {
        // SPEC 5's maps close every other robot's cell, even when robots may share cells: the two-label
        // kernels are defined so. Which cells are candidates does not change by it: a shortest path
        // from one robot through another's cell makes the cells beyond nearer to that other robot.
        let closed = TeamView {
            robots_share_cells: false,
            ..*view
        };
        team_mask(&closed, &mut self.mask, &mut self.robots);
        let n = self.robots.len();
        let team = plans.len().min(n);
        // How far a wave from each robot may go on this part of the map.
        self.reach.clear();
        self.reach.extend(
            (0..n).map(|i| open.map_or(u64::MAX, |o| o.reach(view.known, view.positions[i]))),
        );
        // A lone robot owns every cell it can reach (O = +infinity), so all its gaps tie at infinity and
        // both selections take the nearest reachable unknown cell, smallest S then smallest index: a sweep
        // that stops at the first unknown cell it settles gives exactly that, without the survey.
        if n == 1 {
            return match plans.first_mut() {
                Some(plan) => self.finish(view, 0, None, plan),
                None => true,
            };
        }
        // A small team among robots without plans: each robot's own waves, which stop at its choice,
        // unless its gaps may be infinite.
        if team < n && team <= SOLO_TEAM && self.params.kernel == Kernel::TwoLabel {
            match self.plan_solo(view, &mut plans[..team]) {
                Some(done) => return done,
                None if open.is_some() => return false,
                None => {}
            }
        } else if open.is_some() {
            // The survey's waves cover the map.
            return false;
        }
        // Robots on different configuration spaces (SPEC 13's footprints): each robot's Self-Map on its
        // own space, O the least of the others' on theirs.
        let mixed = view.own_spaces();
        if let Some(c) = mixed {
            self.spaces.build(&closed, c);
        }
        // With several spaces the per-robot reference stays the per-robot kernel; the two-label kernel
        // becomes one two-label transform a space.
        let wanted = (self.params.kernel, mixed.is_some());
        if self.survey_kernel != Some(wanted)
            || self.survey.as_ref().is_none_or(|s| s.capacity() < n)
        {
            self.survey = Some(match wanted {
                (Kernel::TwoLabel, true) => Box::new(SpacesSurvey::default()),
                (kernel, _) => survey_for(kernel, n),
            });
            self.survey_kernel = Some(wanted);
        }
        let survey = self.survey.as_deref_mut().expect("just made");
        let moment = Moment {
            known: view.known,
            mask: &self.mask,
            robots: &self.robots,
            spaces: mixed.map(|_| &self.spaces),
        };
        let gaps = self.params.selection == Selection::MaxGap;
        survey.survey(&moment, gaps, &mut self.entries);
        choose(
            &self.entries,
            survey,
            self.params.selection,
            self.params.tie_epsilon,
            n,
            &mut self.choosing,
            &mut self.choice,
        );
        for (i, plan) in plans.iter_mut().enumerate().take(team) {
            let choice = self.choice[i];
            if let (Some(choice), Some(survey)) = (choice, self.survey.as_deref()) {
                let moment = Moment {
                    known: view.known,
                    mask: &self.mask,
                    robots: &self.robots,
                    spaces: mixed.map(|_| &self.spaces),
                };
                survey.path(&moment, i, choice.cell, &mut plan.path);
            }
            self.finish(view, i, choice, plan);
        }
        true
    }

    /// Plans each robot of the team with its own waves (see `solo.rs`). Returns whether the plans are
    /// the whole map's (false: a wave would reach an open side), or `None` when some robot's gaps may
    /// be infinite, for the survey to plan.
    fn plan_solo(&mut self, view: &TeamView<'_>, plans: &mut [Plan]) -> Option<bool> {
        for (i, plan) in plans.iter_mut().enumerate() {
            let others = (0..self.robots.len()).filter(|&j| j != i);
            let reach = Reach {
                me: self.reach[i],
                others: others.map(|j| self.reach[j]).min().unwrap_or(u64::MAX),
            };
            let moment = Moment {
                known: view.known,
                mask: &self.mask,
                robots: &self.robots,
                spaces: None,
            };
            let p = &self.params;
            let choice = match self
                .solo
                .choose(&moment, i, p.selection, p.tie_epsilon, reach)
            {
                Solo::Chosen(choice) => choice,
                Solo::Unbounded => return None,
                Solo::Wider => return Some(false),
            };
            if let Some(choice) = choice {
                self.solo.path(&moment, i, choice.cell, &mut plan.path);
            }
            if !self.finish(view, i, choice, plan) {
                return Some(false);
            }
        }
        Some(true)
    }

    /// Completes robot `i`'s plan from its choice, whose path is already in `plan` (or, with none, a
    /// lone robot's nearest unknown cell, the time criterion's fallback, or a stay). Returns false when
    /// the nearest unknown cell may lie beyond an open side of a part of the map.
    fn finish(
        &mut self,
        view: &TeamView<'_>,
        i: usize,
        choice: Option<Choice>,
        plan: &mut Plan,
    ) -> bool {
        let lone = self.robots.len() == 1;
        if let Some(choice) = choice {
            plan.fallback = false;
            plan.target = Some(self.mask.cell(choice.cell));
            return true;
        }
        if !lone && self.params.criterion != Criterion::Time {
            plan.stay(true);
            return true;
        }
        // Alone, the nearest unknown cell is the candidate; otherwise the time criterion's fallback.
        // On a part of the map, it must lie nearer than an open side.
        let found = self.nearest_unknown(view, i);
        let reach = self.reach[i];
        if reach < u64::MAX && !(found && self.fallback_field[self.found[0]].floor_cells() < reach)
        {
            return false;
        }
        if !found {
            plan.stay(true);
            return true;
        }
        let (goal, field) = (self.found[0], &self.fallback_field);
        let spaces = view.own_spaces().map(|_| &self.spaces);
        path_down(
            robot_mask(spaces, &self.mask, i),
            |node| field[node],
            self.robots[i],
            goal,
            &mut plan.path,
        );
        plan.fallback = !lone;
        plan.target = Some(self.mask.cell(goal));
        true
    }
}
