//! A simulated team of Nav2 robots on DDS (`swarmex ros-team`): what a coordinator sees of a real team,
//! played by a swarmex world.
//!
//! Every robot serves `NavigateToPose` on `/<ns>/navigate_to_pose` (accepting, preempting, cancelling,
//! aborting when no path leads to the goal, sending feedback and results as Nav2 does) and moves one cell
//! every `step_period` along its path, sensing as swarmex's sensor does. The team publishes the map
//! (merged on `/map` with `/map_updates`, or each robot's own on `/<ns>/map`) and TF (`map` ->
//! `<ns>/odom` -> `<ns>/base_link`, on `/tf` with prefixed frames or on `/<ns>/tf` without), and writes a
//! report of how the exploration went.

mod publish;
mod serve;
mod world;

use publish::{publish_full, publish_tf, publish_updates, BadInput};
use serve::{finish, serve};

pub use world::{Outcome, SimRobot, TeamWorld};

use crate::dds::{self, qos, DdsError, Network};
use crate::frames::Pose2;
use crate::msgs::*;
use crate::occupancy::Placement;
use ros2_client::action::ActionServer;
use ros2_client::action_msgs::{GoalId, GoalStatusEnum};
use ros2_client::builtin_interfaces::{Duration as RosDuration, Time};
use ros2_client::{ActionTypeName, Publisher, RmwRequestId, ServiceMapping};
use serde::Serialize;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Whose maps the team publishes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TeamMaps {
    /// One merged map on `/map` (frame `map`).
    Merged,
    /// Each robot's own on `/<ns>/map` (frame `<ns>/map`, placed at the robot's start).
    PerRobot,
}

/// Where the team publishes TF.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TfTopics {
    /// `/tf` with frames prefixed by the namespace.
    Shared,
    /// `/<ns>/tf` with frames as each robot names them.
    Namespaced,
}

/// How the team is set up.
pub struct TeamSetup {
    /// The robots' namespaces.
    pub namespaces: Vec<String>,
    /// The world, its robots at their starts.
    pub world: TeamWorld,
    /// Where the grid lies in `map` (row 0 at the origin).
    pub placement: Placement,
    /// Whose maps are published.
    pub maps: TeamMaps,
    /// Where TF goes.
    pub tf: TfTopics,
    /// Robots that stop answering (no moves, no action server) from the given second on.
    pub mute: Vec<(usize, f64)>,
    /// Seconds a move takes.
    pub step_period: Duration,
    /// How often the whole map is published (updates go out every move).
    pub full_map_every: Duration,
    /// Where DDS talks.
    pub network: Network,
    /// The report, written every second and at the end.
    pub report: Option<PathBuf>,
    /// Publish malformed and out-of-order messages for the first seconds (a coordinator's robustness
    /// test).
    pub send_bad_input: bool,
}

/// What the team reports: how much it knows and how each robot's goals went.
#[derive(Clone, Debug, Default, Serialize)]
pub struct TeamReport {
    /// Moves made (steps of the clock).
    pub steps: usize,
    /// Free cells reachable from the robots.
    pub reachable: usize,
    /// Of those, the known ones.
    pub known: usize,
    /// Each robot's figures.
    pub robots: Vec<RobotReport>,
}

/// One robot's figures.
#[derive(Clone, Debug, Default, Serialize)]
pub struct RobotReport {
    /// Its namespace.
    pub namespace: String,
    /// Cells moved.
    pub moves: usize,
    /// Goals received.
    pub goals: usize,
    /// Goals reached.
    pub succeeded: usize,
    /// Goals aborted (no path).
    pub aborted: usize,
    /// Goals rejected (not on the map, bad frame or numbers).
    pub rejected: usize,
    /// Goals cancelled by the client.
    pub canceled: usize,
    /// Goals replaced by a newer one before they ended.
    pub preempted: usize,
}

impl TeamSetup {
    /// Whether robot `r` has stopped answering at second `now`.
    fn muted(&self, r: usize, now: f64) -> bool {
        self.mute.iter().any(|&(m, at)| m == r && now >= at)
    }
}

type NavigateServer = ActionServer<NavigateGoal, NavigateResult, NavigateFeedback>;

/// Robot `r`'s side of DDS and its goals.
struct Served {
    server: NavigateServer,
    tf: Option<Publisher<TfMessage>>,
    map: Option<(Publisher<OccupancyGrid>, Publisher<OccupancyGridUpdate>)>,
    /// The goal it follows.
    active: Option<(GoalId, Time)>,
    /// Goals that ended, by id, with how.
    ended: HashMap<String, GoalStatusEnum>,
    /// Result requests not yet answered, with their goal.
    waiting: Vec<(RmwRequestId, GoalId)>,
    muted_said: bool,
}

/// Runs the team until `stop` is set; returns its report.
pub fn run(mut setup: TeamSetup, stop: Arc<AtomicBool>) -> Result<TeamReport, DdsError> {
    let mut node = dds::node(&setup.network, "swarmex_team")?;
    let map_pubs = match setup.maps {
        TeamMaps::Merged => Some((
            dds::publisher::<OccupancyGrid>(&mut node, "/map", qos::map())?,
            dds::publisher::<OccupancyGridUpdate>(&mut node, "/map_updates", qos::stream())?,
        )),
        TeamMaps::PerRobot => None,
    };
    let shared_tf = dds::publisher::<TfMessage>(&mut node, "/tf", qos::stream())?;
    let tf_static = dds::publisher::<TfMessage>(&mut node, "/tf_static", qos::tf_static())?;
    let mut served = Vec::new();
    for ns in &setup.namespaces {
        let server = node
            .create_action_server::<NavigateGoal, NavigateResult, NavigateFeedback>(
                ServiceMapping::Enhanced,
                &dds::name(&format!("/{ns}/navigate_to_pose"))?,
                &ActionTypeName::new("nav2_msgs", "NavigateToPose"),
                qos::action_server(),
            )
            .map_err(|e| DdsError::Create {
                what: format!("the action server /{ns}/navigate_to_pose"),
                why: format!("{e:?}"),
            })?;
        let tf = match setup.tf {
            TfTopics::Namespaced => Some(dds::publisher::<TfMessage>(
                &mut node,
                &format!("/{ns}/tf"),
                qos::stream(),
            )?),
            TfTopics::Shared => None,
        };
        let map = match setup.maps {
            TeamMaps::PerRobot => Some((
                dds::publisher::<OccupancyGrid>(&mut node, &format!("/{ns}/map"), qos::map())?,
                dds::publisher::<OccupancyGridUpdate>(
                    &mut node,
                    &format!("/{ns}/map_updates"),
                    qos::stream(),
                )?,
            )),
            TeamMaps::Merged => None,
        };
        served.push(Served {
            server,
            tf,
            map,
            active: None,
            ended: HashMap::new(),
            waiting: Vec::new(),
            muted_said: false,
        });
    }
    let bad = if setup.send_bad_input {
        Some(BadInput::new(&mut node)?)
    } else {
        None
    };
    let starts: Vec<Pose2> = (0..setup.world.robots.len())
        .map(|r| centre_pose(&setup.placement, &setup.world, setup.world.robots[r].cell))
        .collect();
    let mut report = TeamReport {
        robots: setup
            .namespaces
            .iter()
            .map(|ns| RobotReport {
                namespace: ns.clone(),
                ..Default::default()
            })
            .collect(),
        ..Default::default()
    };
    let started = Instant::now();
    let (mut next_step, mut next_full, mut next_report) = (started, started, started);
    let mut static_sent = false;
    while !stop.load(Ordering::Relaxed) {
        let now = started.elapsed().as_secs_f64();
        for (r, s) in served.iter_mut().enumerate() {
            if setup.muted(r, now) {
                if !s.muted_said {
                    s.muted_said = true;
                    eprintln!(
                        "[swarmex ros-team] {}: stops answering",
                        setup.namespaces[r]
                    );
                }
                continue;
            }
            serve(r, &mut setup, s, &mut report.robots[r]);
        }
        if Instant::now() >= next_step {
            next_step += setup.step_period;
            report.steps += 1;
            for (r, s) in served.iter_mut().enumerate() {
                if setup.muted(r, now) || s.active.is_none() {
                    continue;
                }
                let outcome = setup.world.advance(r);
                report.robots[r].moves = setup.world.robots[r].moves;
                if let Some(outcome) = outcome {
                    let status = match outcome {
                        Outcome::Succeeded => {
                            report.robots[r].succeeded += 1;
                            GoalStatusEnum::Succeeded
                        }
                        Outcome::Aborted => {
                            report.robots[r].aborted += 1;
                            GoalStatusEnum::Aborted
                        }
                    };
                    finish(s, status);
                } else if let Some((goal_id, _)) = s.active {
                    let feedback = NavigateFeedback {
                        current_pose: crate::node::pose_stamped(
                            pose_of(&setup, &starts, r, false),
                            "map",
                        ),
                        navigation_time: RosDuration::zero(),
                        estimated_time_remaining: RosDuration::zero(),
                        number_of_recoveries: 0,
                        distance_remaining: setup.world.robots[r]
                            .goal
                            .as_ref()
                            .map_or(0.0, |(_, p)| p.len() as f32)
                            * setup.placement.resolution as f32,
                    };
                    let _ = s.server.send_feedback(goal_id, feedback);
                }
            }
            publish_tf(
                &setup,
                &starts,
                &served,
                &shared_tf,
                &tf_static,
                &mut static_sent,
            );
            publish_updates(&mut setup, &served, map_pubs.as_ref());
            if let Some(bad) = &bad {
                if now < 5.0 {
                    bad.send(&setup);
                }
            }
        }
        if Instant::now() >= next_full {
            next_full += setup.full_map_every;
            publish_full(&setup, &starts, &served, map_pubs.as_ref());
        }
        if Instant::now() >= next_report {
            next_report += Duration::from_secs(1);
            write_report(&setup, &mut report);
        }
        std::thread::sleep(dds::ROUND);
    }
    write_report(&setup, &mut report);
    Ok(report)
}

fn write_report(setup: &TeamSetup, report: &mut TeamReport) {
    let (reachable, known) = setup.world.coverage();
    report.reachable = reachable;
    report.known = known;
    if let Some(path) = &setup.report {
        let tmp = path.with_extension("json.part");
        let text = serde_json::to_string_pretty(report).expect("a report serialises");
        if std::fs::write(&tmp, text)
            .and_then(|_| std::fs::rename(&tmp, path))
            .is_err()
        {
            eprintln!("[swarmex ros-team] cannot write {}", path.display());
        }
    }
}

pub(super) fn centre_pose(placement: &Placement, world: &TeamWorld, cell: usize) -> Pose2 {
    let (x, y) = world.truth.xy(cell);
    let (x, y) = placement.centre(x, y);
    Pose2 { x, y, yaw: 0.0 }
}

/// Robot `r`'s pose: in `map`, or (`odom`) relative to its start.
pub(super) fn pose_of(setup: &TeamSetup, starts: &[Pose2], r: usize, odom: bool) -> Pose2 {
    let here = centre_pose(&setup.placement, &setup.world, setup.world.robots[r].cell);
    if odom {
        Pose2 {
            x: here.x - starts[r].x,
            y: here.y - starts[r].y,
            yaw: 0.0,
        }
    } else {
        here
    }
}
