//! Detours from a strategy's plans with own maps (SPEC 11, as swarmex reads it), each a short sweep on
//! the group's map with unknown cells passable and the other robots' cells blocked, as every strategy
//! plans:
//! - **A wait that ages.** A robot its strategy leaves without a target because of the others (Tang-
//!   Jarvis's energy criterion: every unknown cell is nearer to another robot) trusts those others to
//!   take the cells. With own maps they may not know the cells at all, and robots that see each other
//!   but cannot talk can wait on each other for good. So a wait ages as a record does: a robot that has
//!   waited `record_ttl` steps in a row heads for its nearest reachable unknown cell.
//! - **Heading home** (`end = "base-knows"`): what the team knows counts only once the base holds it, so
//!   a robot left without a target that is not linked with the base walks to the base's cell.

use crate::strategy::{Fields, Plan, TeamView};

/// The scratch of the detours: the view's mask (built at the first detour of a view) and one sweep.
pub(crate) struct Detours {
    fields: Fields,
    built: bool,
}

impl Default for Detours {
    fn default() -> Self {
        Detours {
            fields: Fields::one_at_a_time(),
            built: false,
        }
    }
}

impl Detours {
    /// Forgets the last view's mask: call before the detours of a new view.
    pub fn new_view(&mut self) {
        self.built = false;
    }

    /// Makes robot `k`'s plan (of `view`) its shortest path to the nearest cell `target` accepts (other
    /// than its own, the smallest index on a tie); returns false, leaving the plan, when none is
    /// reachable.
    pub fn head_for(
        &mut self,
        view: &TeamView<'_>,
        k: usize,
        plan: &mut Plan,
        target: impl Fn(usize) -> bool,
    ) -> bool {
        if !self.built {
            self.fields.mask_only(view);
            self.built = true;
        }
        let Some(goal) = self.fields.nearest_until(k, target) else {
            return false;
        };
        self.fields.head_for(k, goal, plan);
        plan.fallback = true;
        true
    }
}
