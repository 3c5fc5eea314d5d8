//! How a run ends (SPEC 8), as the simulation decides it and the report states it.

use serde::Serialize;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum End {
    /// Every cell of R and B is known (SPEC 8).
    Complete,
    /// `max_steps` steps were taken first.
    MaxSteps,
    /// No robot moved for `stall_steps` steps.
    Stall,
    /// Every robot failed (SPEC 12).
    AllFailed,
    /// `stop_coverage` of R and B is known, short of all of it: complete by that rule.
    Coverage,
    /// With `check = true`, a rule of SPEC did not hold ([`Simulation::violation`] says which).
    CheckFailed,
}

impl End {
    /// Returns the reason an incomplete run stopped, as `max-steps`, `stall` or `all-failed`; `None` when
    /// complete.
    pub fn reason(self) -> Option<&'static str> {
        match self {
            End::Complete | End::Coverage => None,
            End::MaxSteps => Some("max-steps"),
            End::Stall => Some("stall"),
            End::AllFailed => Some("all-failed"),
            End::CheckFailed => Some("check-failed"),
        }
    }
}
