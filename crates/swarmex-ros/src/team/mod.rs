//! A simulated team of Nav2 robots on DDS (`swarmex ros-team`): what a coordinator sees of a real team,
//! played by a swarmex world.
//!
//! Every robot serves `NavigateToPose` on `/<ns>/navigate_to_pose` (accepting, preempting, cancelling,
//! aborting when no path leads to the goal, sending feedback and results as Nav2 does) and moves one cell
//! every `step_period` along its path, sensing as swarmex's sensor does. The team publishes the map
//! (merged on `/map` with `/map_updates`, or each robot's own on `/<ns>/map`) and TF (`map` ->
//! `<ns>/odom` -> `<ns>/base_link`, on `/tf` with prefixed frames or on `/<ns>/tf` without), and writes a
//! report of how the exploration went.

mod world;

pub use world::{Outcome, SimRobot, TeamWorld};

use crate::dds::{self, qos, DdsError, Network};
use crate::frames::Pose2;
use crate::msgs::*;
use crate::occupancy::Placement;
use ros2_client::action::{ActionServer, GetResultResponse, SendGoalResponse};
use ros2_client::action_msgs::{
    CancelGoalResponse, CancelGoalResponseEnum, GoalId, GoalInfo, GoalStatus, GoalStatusArray,
    GoalStatusEnum,
};
use ros2_client::builtin_interfaces::{Duration as RosDuration, Time};
use ros2_client::{ActionTypeName, Publisher, RmwRequestId, ServiceMapping};
use serde::Serialize;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use swarmex_grid::Knowledge;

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

fn key(goal: &GoalId) -> String {
    serde_json::to_string(goal).expect("a goal id serialises")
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

/// Answers robot `r`'s action requests: new goals, result requests, cancels.
fn serve(r: usize, setup: &mut TeamSetup, served: &mut Served, report: &mut RobotReport) {
    while let Ok(Some((request, goal))) = served.server.receive_goal() {
        report.goals += 1;
        let target = goal_cell(setup, &goal.goal.pose);
        let response = SendGoalResponse {
            accepted: target.is_some(),
            stamp: Time::now(),
        };
        let _ = served.server.send_goal_response(request, response);
        let Some(target) = target else {
            report.rejected += 1;
            served
                .ended
                .insert(key(&goal.goal_id), GoalStatusEnum::Aborted);
            continue;
        };
        if served.active.is_some() {
            // Nav2 aborts the goal a new one preempts.
            report.preempted += 1;
            finish(served, GoalStatusEnum::Aborted);
        }
        served.active = Some((goal.goal_id, Time::now()));
        if setup.world.set_goal(r, target).is_none() {
            report.aborted += 1;
            finish(served, GoalStatusEnum::Aborted);
        }
    }
    while let Ok(Some((request, asked))) = served.server.receive_result_request() {
        served.waiting.push((request, asked.goal_id));
    }
    while let Ok(Some((request, cancel))) = served.server.receive_cancel_request() {
        // The request's goal id is read through its serialised form (ros2-client keeps it private).
        let asked = serde_json::to_value(&cancel).ok();
        let asked_id = asked
            .as_ref()
            .and_then(|v| v.get("goal_info")?.get("goal_id").cloned());
        let zero = asked_id.as_ref().is_some_and(|id| {
            id.to_string()
                .chars()
                .all(|c| !c.is_ascii_digit() || c == '0')
        });
        let matches = served.active.is_some_and(|(id, _)| {
            zero || asked_id
                .as_ref()
                .is_some_and(|a| serde_json::to_value(id).ok().as_ref() == Some(a))
        });
        let response = if matches {
            let (id, stamp) = served.active.expect("matched an active goal");
            report.canceled += 1;
            setup.world.robots[r].goal = None;
            finish(served, GoalStatusEnum::Canceled);
            CancelGoalResponse {
                return_code: CancelGoalResponseEnum::None,
                goals_canceling: vec![GoalInfo { goal_id: id, stamp }],
            }
        } else {
            CancelGoalResponse {
                return_code: CancelGoalResponseEnum::UnknownGoal,
                goals_canceling: Vec::new(),
            }
        };
        let _ = served.server.send_cancel_response(request, response);
    }
    answer_results(served);
}

/// Ends the active goal so, and answers whoever waits for it.
fn finish(served: &mut Served, status: GoalStatusEnum) {
    if let Some((id, stamp)) = served.active.take() {
        served.ended.insert(key(&id), status);
        let _ = served.server.send_goal_statuses(GoalStatusArray {
            status_list: vec![GoalStatus {
                goal_info: GoalInfo { goal_id: id, stamp },
                status,
            }],
        });
    }
    answer_results(served);
}

fn answer_results(served: &mut Served) {
    let mut still = Vec::new();
    for (request, goal) in std::mem::take(&mut served.waiting) {
        match served.ended.get(&key(&goal)) {
            Some(&status) => {
                let result = NavigateResult {
                    error_code: if status == GoalStatusEnum::Succeeded {
                        0
                    } else {
                        9000
                    },
                    error_msg: String::new(),
                };
                let _ = served
                    .server
                    .send_result(request, GetResultResponse { status, result });
            }
            None => still.push((request, goal)),
        }
    }
    served.waiting = still;
}

/// The cell a goal pose names, if it is in `map` (or unnamed), finite and on the grid.
fn goal_cell(setup: &TeamSetup, pose: &PoseStamped) -> Option<usize> {
    let frame = crate::frames::frame_name(&pose.header.frame_id);
    let p = &pose.pose.position;
    if !(frame.is_empty() || frame == "map") || !p.x.is_finite() || !p.y.is_finite() {
        return None;
    }
    setup.placement.cell_in(&setup.world.truth, p.x, p.y)
}

fn centre_pose(placement: &Placement, world: &TeamWorld, cell: usize) -> Pose2 {
    let (x, y) = world.truth.xy(cell);
    let (x, y) = placement.centre(x, y);
    Pose2 { x, y, yaw: 0.0 }
}

/// Robot `r`'s pose: in `map`, or (`odom`) relative to its start.
fn pose_of(setup: &TeamSetup, starts: &[Pose2], r: usize, odom: bool) -> Pose2 {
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

fn transform(parent: &str, child: &str, pose: Pose2) -> TransformStamped {
    TransformStamped {
        header: Header::now(parent),
        child_frame_id: child.into(),
        transform: Transform {
            translation: Point {
                x: pose.x,
                y: pose.y,
                z: 0.0,
            },
            rotation: Quaternion::from_yaw(pose.yaw),
        },
    }
}

/// `map` (or `<ns>/map`) -> `<ns>/odom` once on `/tf_static` (or `/<ns>/tf`), `<ns>/odom` ->
/// `<ns>/base_link` every move.
fn publish_tf(
    setup: &TeamSetup,
    starts: &[Pose2],
    served: &[Served],
    shared: &Publisher<TfMessage>,
    tf_static: &Publisher<TfMessage>,
    static_sent: &mut bool,
) {
    let mut shared_msg = Vec::new();
    let mut statics = Vec::new();
    for (r, ns) in setup.namespaces.iter().enumerate() {
        let odom_in_map = match setup.maps {
            TeamMaps::Merged => starts[r],
            TeamMaps::PerRobot => Pose2::IDENTITY,
        };
        let map_frame = match setup.maps {
            TeamMaps::Merged => "map".to_string(),
            TeamMaps::PerRobot => format!("{ns}/map"),
        };
        let base = pose_of(setup, starts, r, true);
        match setup.tf {
            TfTopics::Shared => {
                statics.push(transform(&map_frame, &format!("{ns}/odom"), odom_in_map));
                shared_msg.push(transform(
                    &format!("{ns}/odom"),
                    &format!("{ns}/base_link"),
                    base,
                ));
            }
            TfTopics::Namespaced => {
                // `map` here is the global map, or with a map a robot, the robot's own (`<ns>/map`).
                let msg = TfMessage {
                    transforms: vec![
                        transform("map", "odom", odom_in_map),
                        transform("odom", "base_link", base),
                    ],
                };
                if let Some(p) = &served[r].tf {
                    let _ = p.publish(msg);
                }
            }
        }
    }
    if !shared_msg.is_empty() {
        let _ = shared.publish(TfMessage {
            transforms: shared_msg,
        });
    }
    if !statics.is_empty() && !*static_sent {
        *static_sent = true;
        let _ = tf_static.publish(TfMessage {
            transforms: statics,
        });
    }
}

fn value(k: Knowledge) -> i8 {
    match k {
        Knowledge::Free => 0,
        Knowledge::Obstacle => 100,
        Knowledge::Unknown => -1,
    }
}

/// A map's message: the team's (`robot` None) or robot `robot`'s own, in its own frame.
fn grid_message(setup: &TeamSetup, starts: &[Pose2], robot: Option<usize>) -> OccupancyGrid {
    let (known, frame, origin) = match robot {
        None => (
            &setup.world.known,
            "map".to_string(),
            setup.placement.origin,
        ),
        Some(r) => (
            &setup.world.robots[r].own,
            format!("{}/map", setup.namespaces[r]),
            Pose2 {
                x: setup.placement.origin.x - starts[r].x,
                y: setup.placement.origin.y - starts[r].y,
                yaw: 0.0,
            },
        ),
    };
    OccupancyGrid {
        header: Header::now(&frame),
        info: MapMetaData {
            map_load_time: Time::now(),
            resolution: setup.placement.resolution as f32,
            width: known.width() as u32,
            height: known.height() as u32,
            origin: Pose {
                position: Point {
                    x: origin.x,
                    y: origin.y,
                    z: 0.0,
                },
                orientation: Quaternion::from_yaw(origin.yaw),
            },
        },
        data: known.cells().iter().map(|&k| value(k)).collect(),
    }
}

fn publish_full(
    setup: &TeamSetup,
    starts: &[Pose2],
    served: &[Served],
    merged: Option<&(Publisher<OccupancyGrid>, Publisher<OccupancyGridUpdate>)>,
) {
    if let Some((maps, _)) = merged {
        let _ = maps.publish(grid_message(setup, starts, None));
    }
    for (r, s) in served.iter().enumerate() {
        if let Some((maps, _)) = &s.map {
            let _ = maps.publish(grid_message(setup, starts, Some(r)));
        }
    }
}

/// The rectangle sensed since the last move, as an update of each published map.
fn publish_updates(
    setup: &mut TeamSetup,
    served: &[Served],
    merged: Option<&(Publisher<OccupancyGrid>, Publisher<OccupancyGridUpdate>)>,
) {
    let Some((x0, y0, x1, y1)) = setup.world.take_changed() else {
        return;
    };
    let update = |known: &swarmex_grid::Grid<Knowledge>, frame: String| {
        let mut data = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
        for y in y0..=y1 {
            for x in x0..=x1 {
                data.push(value(known[y * known.width() + x]));
            }
        }
        OccupancyGridUpdate {
            header: Header::now(&frame),
            x: x0 as i32,
            y: y0 as i32,
            width: (x1 - x0 + 1) as u32,
            height: (y1 - y0 + 1) as u32,
            data,
        }
    };
    if let Some((_, updates)) = merged {
        let _ = updates.publish(update(&setup.world.known, "map".into()));
    }
    for (r, s) in served.iter().enumerate() {
        if let Some((_, updates)) = &s.map {
            let frame = format!("{}/map", setup.namespaces[r]);
            let _ = updates.publish(update(&setup.world.robots[r].own, frame));
        }
    }
}

/// Malformed and out-of-order messages, sent beside the real ones.
struct BadInput {
    maps: Publisher<OccupancyGrid>,
    updates: Publisher<OccupancyGridUpdate>,
    tf: Publisher<TfMessage>,
}

impl BadInput {
    fn new(node: &mut ros2_client::Node) -> Result<BadInput, DdsError> {
        Ok(BadInput {
            maps: dds::publisher(node, "/map", qos::map())?,
            updates: dds::publisher(node, "/map_updates", qos::stream())?,
            tf: dds::publisher(node, "/tf", qos::stream())?,
        })
    }

    fn send(&self, setup: &TeamSetup) {
        let empty = || grid_message(setup, &[], None);
        // Resolution 0; a size that does not match the data; more cells than any limit.
        let mut zero = empty();
        zero.info.resolution = 0.0;
        let mut short = empty();
        short.data.truncate(short.data.len() / 2);
        let mut huge = empty();
        huge.info.width = 100_000;
        huge.info.height = 100_000;
        for m in [zero, short, huge] {
            let _ = self.maps.publish(m);
        }
        // An update outside the map.
        let _ = self.updates.publish(OccupancyGridUpdate {
            header: Header::now("map"),
            x: setup.world.truth.width() as i32,
            y: 0,
            width: 4,
            height: 4,
            data: vec![0; 16],
        });
        // A NaN pose, a loop under the namespace `ghost` (a robot a coordinator may be told of that never
        // publishes a pose), and a transform stamped in the past for a real robot.
        let nan = transform(
            "map",
            "nan/base_link",
            Pose2 {
                x: f64::NAN,
                y: 0.0,
                yaw: 0.0,
            },
        );
        let a = transform("ghost/odom", "ghost/base_link", Pose2::IDENTITY);
        let b = transform("ghost/base_link", "ghost/odom", Pose2::IDENTITY);
        let mut old = transform(
            &format!("{}/odom", setup.namespaces[0]),
            &format!("{}/base_link", setup.namespaces[0]),
            Pose2 {
                x: 1e6,
                y: 1e6,
                yaw: 0.0,
            },
        );
        old.header.stamp = Time::from_nanos(1);
        let _ = self.tf.publish(TfMessage {
            transforms: vec![nan, a, b, old],
        });
    }
}
