//! The robots' courses: each robot's plan from the last planning moment and how far along its path it
//! has walked since, with the schedule of plans (`replan_every`). This is run state the simulation
//! owns, not the pipeline's scratch; front ends read what is still ahead of each robot from here.

use crate::strategy::Plan;

/// Every robot's course, and when the team plans next.
#[derive(Clone, Debug)]
pub struct Courses {
    /// The plans of the last planning moment, one a robot.
    plans: Vec<Plan>,
    /// How many cells of each robot's path it has walked since.
    walked: Vec<usize>,
    /// Steps since the last planning moment (0 before the first).
    since_plan: u32,
}

impl Courses {
    /// The courses of `robots` robots that have not planned yet.
    pub(crate) fn new(robots: usize) -> Courses {
        Courses {
            plans: vec![Plan::default(); robots],
            walked: vec![0; robots],
            since_plan: 0,
        }
    }

    /// Returns true when the team plans in this step: the first step, and every `replan_every` after.
    pub(crate) fn due(&self, replan_every: u32) -> bool {
        self.since_plan == 0 || self.since_plan >= replan_every
    }

    /// The plans to write a planning moment into; each course starts again from its path's beginning.
    pub(crate) fn replan(&mut self) -> &mut [Plan] {
        self.walked.fill(0);
        self.since_plan = 0;
        &mut self.plans
    }

    /// Notes that a step is being taken on the courses.
    pub(crate) fn step(&mut self) {
        self.since_plan += 1;
    }

    /// Returns the cell robot `robot` at `position` wants next: the next cell of its path, or its own
    /// to stay.
    pub(crate) fn wanted(&self, robot: usize, position: usize) -> usize {
        self.remaining(robot).first().copied().unwrap_or(position)
    }

    /// Notes that robot `robot` moved one cell along its path.
    pub(crate) fn advance(&mut self, robot: usize) {
        self.walked[robot] += 1;
    }

    /// Returns true when the step being taken is the one its plans were made in.
    pub fn just_planned(&self) -> bool {
        self.since_plan == 1
    }

    /// Returns the plans of the last planning moment, one a robot, paths whole.
    pub fn plans(&self) -> &[Plan] {
        &self.plans
    }

    /// Returns the cell robot `robot` is heading for, or `None` when it means to stay.
    pub fn target(&self, robot: usize) -> Option<usize> {
        self.plans[robot].target
    }

    /// Returns the cells of robot `robot`'s path still ahead of it, from its next step to its target.
    pub fn remaining(&self, robot: usize) -> &[usize] {
        let path = &self.plans[robot].path;
        &path[self.walked[robot].min(path.len())..]
    }

    /// Returns how many robots have courses.
    pub fn len(&self) -> usize {
        self.plans.len()
    }

    /// Returns true for a team of no robots.
    pub fn is_empty(&self) -> bool {
        self.plans.is_empty()
    }
}
