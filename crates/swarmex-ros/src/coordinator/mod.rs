//! The coordinator, apart from DDS: messages and goal events in, commands out, time given by the caller.
//!
//! It holds the latest map (merged, or one a robot and merged by their start poses), the frame tree,
//! each robot's pose, goal and blacklist, the boundary and whether exploration is paused. `tick` checks
//! the goals' progress and, when a replanning is due, plans every robot from one snapshot through the
//! same code as `swarmex plan` ([`replan`]).

mod replan;
mod robots;
#[cfg(test)]
mod tests;

pub use replan::{PlanRecord, SnapshotRows};
pub use robots::{Blacklisted, Goal, Robot};

use crate::frames::{FrameTree, Pose2};
use crate::msgs::{OccupancyGrid, OccupancyGridUpdate, PolygonStamped, TfMessage};
use crate::occupancy::{merge, OccupancyMap, PlanningMap};
use crate::params::{MapSource, Mode, Params};
use std::collections::HashSet;
use swarmex_sim::Config;

/// What the coordinator asks of the robots and the world.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Drive: send robot `robot` a `NavigateToPose` goal (it replaces the one it follows).
    Navigate {
        /// The robot.
        robot: usize,
        /// Where, global frame.
        pose: Pose2,
    },
    /// Drive: cancel the robot's goal.
    Cancel {
        /// The robot.
        robot: usize,
    },
    /// Advise: publish the robot's target on `<ns>/exploration_goal`.
    Advise {
        /// The robot.
        robot: usize,
        /// Where, global frame.
        pose: Pose2,
    },
    /// Publish the frontiers, targets and blacklist for RViz.
    Show(crate::markers::Picture),
    /// Publish (and log) why exploration stopped, or that it goes on.
    Status(String),
}

/// How a robot's goal ended, as its action server says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GoalEnd {
    /// Reached.
    Succeeded,
    /// Refused when sent.
    Rejected,
    /// Given up by the robot.
    Aborted,
    /// Cancelled.
    Canceled,
}

/// The coordinator's state.
pub struct Coordinator {
    params: Params,
    config: Config,
    /// The merged map, or each robot's own.
    maps: Vec<Option<OccupancyMap>>,
    /// The planning map made of `maps`, until they change.
    planning: Option<PlanningMap>,
    frames: FrameTree,
    robots: Vec<Robot>,
    boundary: Option<Vec<(f64, f64)>>,
    paused: bool,
    /// Why exploration ended, once it has.
    ended: Option<String>,
    /// When the last replanning was, and whether one is wanted at once.
    last_plan: f64,
    replan_now: bool,
    /// What was said, for the caller to log; and the messages said once already.
    logs: Vec<String>,
    said: HashSet<String>,
    records: Vec<PlanRecord>,
    keep_records: bool,
    /// When the first tick was: a robot never seen is timed from it.
    first_tick: Option<f64>,
}

impl Coordinator {
    /// A coordinator of `params.robots` planning with `config`'s strategy and options.
    pub fn new(params: Params, config: Config) -> Coordinator {
        let maps = match &params.maps {
            MapSource::Merged(_) => 1,
            MapSource::PerRobot(_) => params.robots.len(),
        };
        Coordinator {
            robots: vec![Robot::default(); params.robots.len()],
            maps: vec![None; maps],
            params,
            config,
            planning: None,
            frames: FrameTree::default(),
            boundary: None,
            paused: false,
            ended: None,
            last_plan: f64::NEG_INFINITY,
            replan_now: true,
            logs: Vec::new(),
            said: HashSet::new(),
            records: Vec::new(),
            keep_records: false,
            first_tick: None,
        }
    }

    /// Keeps a [`PlanRecord`] of every planning (for `take_records`).
    pub fn keep_records(&mut self) {
        self.keep_records = true;
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The robots.
    pub fn robots(&self) -> &[Robot] {
        &self.robots
    }

    /// Why exploration ended, if it has.
    pub fn ended(&self) -> Option<&str> {
        self.ended.as_deref()
    }

    /// What has been said since the last call, one line each.
    pub fn take_logs(&mut self) -> Vec<String> {
        std::mem::take(&mut self.logs)
    }

    /// The plannings since the last call.
    pub fn take_records(&mut self) -> Vec<PlanRecord> {
        std::mem::take(&mut self.records)
    }

    fn say(&mut self, line: String) {
        self.logs.push(line);
    }

    /// Says `line` unless it was said before under `key`.
    fn say_once(&mut self, key: String, line: String) {
        if self.said.insert(key) {
            self.logs.push(line);
        }
    }

    /// A whole map: the merged one (`robot` None) or robot `robot`'s own.
    pub fn on_map(&mut self, robot: Option<usize>, msg: &OccupancyGrid) {
        let slot = robot.unwrap_or(0);
        let source = self.map_topic(robot);
        match OccupancyMap::from_message(msg, self.params.max_cells) {
            Ok(map) => {
                if self.maps[slot].is_none() {
                    let age = ros2_client::builtin_interfaces::Time::now().to_nanos()
                        - msg.header.stamp.to_nanos();
                    self.say(format!(
                        "first map on {source}: {} x {} cells at {} m, read {:.0} ms after its stamp",
                        map.width,
                        map.height,
                        msg.info.resolution,
                        age as f64 / 1e6
                    ));
                }
                self.maps[slot] = Some(map);
                self.planning = None;
            }
            Err(e) => self.say_once(
                format!("map {source} {e}"),
                format!("map on {source} not taken: {e}"),
            ),
        }
    }

    /// An update of a map already received.
    pub fn on_map_update(&mut self, robot: Option<usize>, msg: &OccupancyGridUpdate) {
        let slot = robot.unwrap_or(0);
        let source = self.map_topic(robot);
        let result = match self.maps[slot].as_mut() {
            Some(map) => map.apply(msg),
            None => Err(crate::occupancy::MapRejected::Update {
                x: msg.x,
                y: msg.y,
                width: msg.width,
                height: msg.height,
                why: "no map received yet to update".into(),
            }),
        };
        match result {
            Ok(()) => self.planning = None,
            Err(e) => self.say(format!("update of {source} not taken: {e}")),
        }
    }

    fn map_topic(&self, robot: Option<usize>) -> String {
        match (&self.params.maps, robot) {
            (MapSource::Merged(topic), _) => format!("/{topic}"),
            (MapSource::PerRobot(_), Some(r)) => format!("/{}/map", self.params.robots[r]),
            (MapSource::PerRobot(_), None) => "/map".into(),
        }
    }

    /// Transforms from `/tf` or `/tf_static` (`namespace` None) or from `/<ns>/tf`.
    pub fn on_tf(&mut self, namespace: Option<&str>, msg: &TfMessage) {
        let shared = match self.params.maps {
            MapSource::Merged(_) => Some(self.params.global_frame.clone()),
            MapSource::PerRobot(_) => None,
        };
        for t in &msg.transforms {
            if let Err(e) = self.frames.insert(t, namespace, shared.as_deref()) {
                let key = format!("tf {}", e);
                let topic = namespace.map_or("/tf".to_string(), |ns| format!("/{ns}/tf"));
                self.say_once(key, format!("{topic}: {e}"));
            }
        }
    }

    /// The boundary exploration keeps within (an empty polygon removes it).
    pub fn on_boundary(&mut self, msg: &PolygonStamped) {
        let frame = crate::frames::frame_name(&msg.header.frame_id);
        if !frame.is_empty() && frame != self.params.global_frame {
            self.say(format!(
                "boundary in frame {frame:?} not taken: expected {:?}",
                self.params.global_frame
            ));
            return;
        }
        let points: Vec<(f64, f64)> = msg
            .points
            .iter()
            .map(|p| (f64::from(p.x), f64::from(p.y)))
            .collect();
        if points.iter().any(|(x, y)| !x.is_finite() || !y.is_finite()) {
            self.say("boundary not taken: a corner is not finite".into());
            return;
        }
        match points.len() {
            0 => {
                self.boundary = None;
                self.say("boundary removed".into());
            }
            1 | 2 => self.say(format!(
                "boundary of {} points not taken: expected 3 or more",
                points.len()
            )),
            n => {
                self.boundary = Some(points);
                self.say(format!("boundary of {n} corners taken"));
            }
        }
        self.replan_now = true;
    }

    /// `explore/resume`: false pauses (goals are cancelled), true resumes (and restarts an ended
    /// exploration).
    pub fn on_resume(&mut self, resume: bool, out: &mut Vec<Command>) {
        if resume {
            if self.paused || self.ended.is_some() {
                self.say("exploration resumed".into());
                out.push(Command::Status("exploring".into()));
            }
            self.paused = false;
            self.ended = None;
            self.replan_now = true;
        } else if !self.paused {
            self.paused = true;
            self.say("exploration paused".into());
            out.push(Command::Status("paused".into()));
            for robot in 0..self.robots.len() {
                if self.robots[robot].goal.take().is_some() && self.params.mode == Mode::Drive {
                    out.push(Command::Cancel { robot });
                }
            }
        }
    }

    /// Robot `robot`'s current goal ended so.
    pub fn on_goal_end(&mut self, robot: usize, end: GoalEnd, now: f64) {
        let Some(goal) = self.robots[robot].goal.take() else {
            return;
        };
        let ns = self.params.robots[robot].clone();
        match end {
            GoalEnd::Succeeded => {}
            GoalEnd::Canceled => self.say(format!("{ns}: goal cancelled by its server")),
            GoalEnd::Rejected | GoalEnd::Aborted if goal.home => {
                self.say(format!("{ns}: the way home was {end:?}"))
            }
            GoalEnd::Rejected | GoalEnd::Aborted => {
                self.blacklist(robot, goal.pose, now);
                self.say(format!(
                    "{ns}: goal ({:.2}, {:.2}) {}: blacklisted within {} m",
                    goal.pose.x,
                    goal.pose.y,
                    if end == GoalEnd::Rejected {
                        "rejected"
                    } else {
                        "aborted"
                    },
                    self.params.blacklist_radius
                ));
            }
        }
        if !goal.home {
            self.replan_now = true;
        }
    }

    fn blacklist(&mut self, robot: usize, at: Pose2, now: f64) {
        self.robots[robot].blacklist.push(Blacklisted {
            x: at.x,
            y: at.y,
            radius: self.params.blacklist_radius,
            until: now + self.params.blacklist_time,
        });
    }

    /// Looks up every robot's pose, checks the goals' progress and replans when due.
    pub fn tick(&mut self, now: f64) -> Vec<Command> {
        let mut out = Vec::new();
        self.update_poses(now);
        if self.paused {
            return out;
        }
        if self.params.mode == Mode::Drive {
            self.check_progress(now, &mut out);
        }
        let due = self.replan_now || now - self.last_plan >= self.params.planner_period;
        if due && self.ended.is_none() && self.maps.iter().any(Option::is_some) {
            self.last_plan = now;
            self.replan_now = false;
            self.replan(now, &mut out);
        }
        out
    }

    fn update_poses(&mut self, now: f64) {
        let first = *self.first_tick.get_or_insert(now);
        for i in 0..self.robots.len() {
            let base = self.params.base_of(i);
            let found = match &self.params.maps {
                MapSource::Merged(_) => self.frames.pose_in(&base, &self.params.global_frame),
                MapSource::PerRobot(starts) => {
                    let own = format!("{}/map", self.params.robots[i]);
                    self.frames
                        .pose_in(&base, &own)
                        .map(|p| starts[i].compose(&p))
                }
            };
            match found {
                Ok(pose) => {
                    let robot = &mut self.robots[i];
                    robot.pose = Some((pose, now));
                    robot.start.get_or_insert(pose);
                    robot.note_progress(self.params.progress_distance, now);
                    if robot.unseen_said {
                        robot.unseen_said = false;
                        self.say(format!("{}: pose found again", self.params.robots[i]));
                    }
                }
                Err(e) => {
                    let since = self.robots[i].pose.map_or(first, |(_, t)| t);
                    if now - since >= self.params.pose_timeout && !self.robots[i].unseen_said {
                        self.robots[i].unseen_said = true;
                        self.robots[i].pose = None;
                        self.say(format!(
                            "{}: no pose for {:.1} s ({e}); planning without it",
                            self.params.robots[i],
                            now - since
                        ));
                    }
                }
            }
        }
    }

    fn check_progress(&mut self, now: f64, out: &mut Vec<Command>) {
        for robot in 0..self.robots.len() {
            let Some(goal) = &self.robots[robot].goal else {
                continue;
            };
            if now - goal.progress_at < self.params.progress_timeout {
                continue;
            }
            let goal = self.robots[robot].goal.take().expect("checked above");
            self.robots[robot].timed_out();
            out.push(Command::Cancel { robot });
            self.say(format!(
                "{}: no progress toward ({:.2}, {:.2}) for {:.0} s: goal cancelled{}",
                self.params.robots[robot],
                goal.pose.x,
                goal.pose.y,
                now - goal.progress_at,
                if goal.home { "" } else { " and blacklisted" }
            ));
            if !goal.home {
                self.blacklist(robot, goal.pose, now);
                self.replan_now = true;
            }
            if self.robots[robot].unresponsive() {
                self.say(format!(
                    "{}: {} goals in a row timed out without a move: planned without it until it moves",
                    self.params.robots[robot],
                    self.robots[robot].timeouts
                ));
            }
        }
    }

    /// The planning map of the maps received, made again only when they change; taken out of the
    /// coordinator while a replanning uses it.
    fn take_planning_map(&mut self) -> Option<PlanningMap> {
        if self.planning.is_none() {
            let merged;
            let map = match &self.params.maps {
                MapSource::Merged(_) => self.maps[0].as_ref()?,
                MapSource::PerRobot(starts) => {
                    let have: Vec<(&OccupancyMap, Pose2)> = self
                        .maps
                        .iter()
                        .zip(starts)
                        .filter_map(|(m, s)| Some((m.as_ref()?, *s)))
                        .collect();
                    if have.is_empty() {
                        return None;
                    }
                    match merge(&have, self.params.max_cells) {
                        Ok(map) => {
                            merged = map;
                            &merged
                        }
                        Err(e) => {
                            self.say_once(format!("merge {e}"), format!("maps not merged: {e}"));
                            return None;
                        }
                    }
                }
            };
            self.planning = Some(PlanningMap::read(map, &self.params.reading));
        }
        self.planning.take()
    }
}
