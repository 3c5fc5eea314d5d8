//! What the coordinator keeps of each robot: where it was last seen, the goal it follows and how it is
//! getting on, and where it must not be sent again.

use crate::frames::Pose2;

/// A goal a robot has been given.
#[derive(Clone, Debug, PartialEq)]
pub struct Goal {
    /// The target, in the global frame.
    pub pose: Pose2,
    /// Whether it is the way home (`return_to_init`) rather than an exploration target.
    pub home: bool,
    /// When the robot last made progress toward it (or when it was given), seconds.
    pub progress_at: f64,
    /// Where the robot was then.
    pub progress_from: Option<Pose2>,
}

/// A place a robot will not be sent, until `until`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blacklisted {
    /// Its centre, global frame.
    pub x: f64,
    /// Its centre.
    pub y: f64,
    /// Metres around it.
    pub radius: f64,
    /// Seconds; infinite for ever.
    pub until: f64,
}

impl Blacklisted {
    /// Whether the point lies in it at time `now`.
    pub fn covers(&self, x: f64, y: f64, now: f64) -> bool {
        now < self.until && (x - self.x).hypot(y - self.y) <= self.radius
    }
}

/// One robot as the coordinator knows it.
#[derive(Clone, Debug, Default)]
pub struct Robot {
    /// Its pose in the global frame, and when it was had.
    pub pose: Option<(Pose2, f64)>,
    /// Where it was first seen: where `return_to_init` sends it.
    pub start: Option<Pose2>,
    /// The goal it follows (drive) or was last advised.
    pub goal: Option<Goal>,
    /// Where it will not be sent.
    pub blacklist: Vec<Blacklisted>,
    /// Whether "no pose" has been said of it (said once, until it is seen again).
    pub unseen_said: bool,
    /// Goals in a row that timed out without the robot moving: from [`Robot::UNRESPONSIVE`] on, it is
    /// planned without until it moves again.
    pub timeouts: u32,
    /// Where it stood when its first goal of those timed out.
    pub stuck_at: Option<Pose2>,
}

impl Robot {
    /// Timed-out goals in a row after which a robot that has not moved is left out of planning.
    pub const UNRESPONSIVE: u32 = 2;

    /// Whether it is left out of planning for not answering.
    pub fn unresponsive(&self) -> bool {
        self.timeouts >= Robot::UNRESPONSIVE
    }

    /// Whether a point is blacklisted for this robot at `now`.
    pub fn shuns(&self, x: f64, y: f64, now: f64) -> bool {
        self.blacklist.iter().any(|b| b.covers(x, y, now))
    }

    /// Records progress: the goal's mark moves when the robot is `distance` metres or more from the
    /// last one, and a robot that timed out is counted as answering again once it moves that far.
    pub fn note_progress(&mut self, distance: f64, now: f64) {
        let Some((pose, _)) = self.pose else {
            return;
        };
        let far = |from: Pose2| (pose.x - from.x).hypot(pose.y - from.y) >= distance;
        if self.stuck_at.is_some_and(far) {
            self.stuck_at = None;
            self.timeouts = 0;
        }
        if let Some(goal) = self.goal.as_mut() {
            if goal.progress_from.is_none_or(far) {
                goal.progress_from = Some(pose);
                goal.progress_at = now;
            }
        }
    }

    /// Counts a goal that timed out where the robot stands.
    pub fn timed_out(&mut self) {
        self.timeouts += 1;
        if self.stuck_at.is_none() {
            self.stuck_at = self.pose.map(|p| p.0);
        }
    }
}
