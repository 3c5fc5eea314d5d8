//! The coordinator on DDS: `swarmex ros`.
//!
//! Subscribes to the map (merged on `/<map>` with `/<map>_updates`, or `/<ns>/map` and
//! `/<ns>/map_updates` a robot), `/tf`, `/tf_static` and every `/<ns>/tf`, `explore/boundary` and
//! `explore/resume`; in drive mode it is a `NavigateToPose` client of every `/<ns>/navigate_to_pose`, in
//! advise mode it publishes `/<ns>/exploration_goal`; it publishes `explore/frontiers` (markers) and
//! `explore/status`. One loop takes what arrived, ticks the [`Coordinator`] and carries out its
//! commands.

use crate::coordinator::{Command, Coordinator, GoalEnd, PlanRecord};
use crate::dds::{self, qos, DdsError, Network};
use crate::frames::Pose2;
use crate::msgs::*;
use crate::params::{MapSource, Mode, Params};
use ros2_client::action::ActionClient;
use ros2_client::action_msgs::{GoalId, GoalStatusEnum};
use ros2_client::{ActionTypeName, Publisher, RmwRequestId, ServiceMapping, Subscription};
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use thiserror::Error;

/// Why the node stopped with an error.
#[derive(Debug, Error)]
pub enum NodeError {
    /// DDS could not be set up.
    #[error(transparent)]
    Dds(#[from] DdsError),
    /// The plan log could not be written.
    #[error("plan log {path}: {why}")]
    PlanLog {
        /// Where.
        path: PathBuf,
        /// Why.
        why: std::io::Error,
    },
}

/// How the node runs, beyond the coordinator's parameters.
#[derive(Clone, Debug)]
pub struct NodeOptions {
    /// Where DDS talks.
    pub network: Network,
    /// The node's name.
    pub name: String,
    /// Write every planning's snapshot and targets here, one JSON file each (`plan-00001.json`, ...), as
    /// `swarmex plan` reads a snapshot.
    pub plan_log: Option<PathBuf>,
    /// Stop once exploration has ended (and the robots sent home have arrived or given up).
    pub exit_when_done: bool,
    /// Resend a goal that has no answer after this long.
    pub resend_after: Duration,
}

type NavigateClient = ActionClient<NavigateGoal, NavigateResult, NavigateFeedback>;

/// A goal sent to a robot's action server, followed until it ends.
struct Pending {
    goal_id: GoalId,
    pose: Pose2,
    sent: Instant,
    request: RmwRequestId,
    result: Option<RmwRequestId>,
}

/// Robot `i`'s side of DDS.
struct RobotLink {
    navigate: Option<NavigateClient>,
    advise: Option<Publisher<PoseStamped>>,
    tf: Subscription<TfMessage>,
    map: Option<(
        Subscription<OccupancyGrid>,
        Subscription<OccupancyGridUpdate>,
    )>,
    pending: Option<Pending>,
}

/// Runs the coordinator until `stop` is set (or, with `exit_when_done`, until exploration ends).
pub fn run(
    params: Params,
    config: swarmex_sim::Config,
    options: NodeOptions,
    stop: Arc<AtomicBool>,
) -> Result<Option<String>, NodeError> {
    let mut node = dds::node(&options.network, &options.name)?;
    let frame = params.global_frame.clone();
    let (map_sub, update_sub) = match &params.maps {
        MapSource::Merged(topic) => (
            Some(dds::subscription::<OccupancyGrid>(
                &mut node,
                &format!("/{topic}"),
                qos::map(),
            )?),
            Some(dds::subscription::<OccupancyGridUpdate>(
                &mut node,
                &format!("/{topic}_updates"),
                qos::stream(),
            )?),
        ),
        MapSource::PerRobot(_) => (None, None),
    };
    let tf = dds::subscription::<TfMessage>(&mut node, "/tf", qos::stream())?;
    let tf_static = dds::subscription::<TfMessage>(&mut node, "/tf_static", qos::tf_static())?;
    let boundary = dds::subscription::<PolygonStamped>(&mut node, "/explore/boundary", qos::map())?;
    let resume = dds::subscription::<Bool>(&mut node, "/explore/resume", qos::stream())?;
    let markers = dds::publisher::<MarkerArray>(&mut node, "/explore/frontiers", qos::stream())?;
    let status = dds::publisher::<Text>(&mut node, "/explore/status", qos::map())?;
    let mut links = Vec::new();
    for ns in &params.robots {
        let navigate = match params.mode {
            Mode::Drive => Some(
                node.create_action_client::<NavigateGoal, NavigateResult, NavigateFeedback>(
                    ServiceMapping::Enhanced,
                    &dds::name(&format!("/{ns}/navigate_to_pose"))?,
                    &ActionTypeName::new("nav2_msgs", "NavigateToPose"),
                    qos::action_client(),
                )
                .map_err(|e| DdsError::Create {
                    what: format!("the action client of /{ns}/navigate_to_pose"),
                    why: format!("{e:?}"),
                })?,
            ),
            Mode::Advise => None,
        };
        let advise = match params.mode {
            Mode::Advise => Some(dds::publisher::<PoseStamped>(
                &mut node,
                &format!("/{ns}/exploration_goal"),
                qos::stream(),
            )?),
            Mode::Drive => None,
        };
        let map = match params.maps {
            MapSource::PerRobot(_) => Some((
                dds::subscription::<OccupancyGrid>(&mut node, &format!("/{ns}/map"), qos::map())?,
                dds::subscription::<OccupancyGridUpdate>(
                    &mut node,
                    &format!("/{ns}/map_updates"),
                    qos::stream(),
                )?,
            )),
            MapSource::Merged(_) => None,
        };
        links.push(RobotLink {
            navigate,
            advise,
            tf: dds::subscription::<TfMessage>(&mut node, &format!("/{ns}/tf"), qos::stream())?,
            map,
            pending: None,
        });
    }
    let mut coordinator = Coordinator::new(params.clone(), config);
    if let Some(dir) = &options.plan_log {
        std::fs::create_dir_all(dir).map_err(|why| NodeError::PlanLog {
            path: dir.clone(),
            why,
        })?;
        coordinator.keep_records();
    }
    let started = Instant::now();
    let mut logger = Logger::new(started);
    logger.line(&format!(
        "coordinating {} robot(s) ({}), {} mode, domain {}",
        params.robots.len(),
        params.robots.join(", "),
        match params.mode {
            Mode::Drive => "drive",
            Mode::Advise => "advise",
        },
        options.network.domain_id
    ));
    let mut records = 0usize;
    let mut undecodable = Vec::new();
    while !stop.load(Ordering::Relaxed) {
        // What arrived.
        let mut out = Vec::new();
        if let (Some(maps), Some(updates)) = (&map_sub, &update_sub) {
            dds::drain(maps, &mut undecodable, |m| coordinator.on_map(None, &m));
            dds::drain(updates, &mut undecodable, |u| {
                coordinator.on_map_update(None, &u)
            });
        }
        dds::drain(&tf_static, &mut undecodable, |t| {
            coordinator.on_tf(None, &t)
        });
        dds::drain(&tf, &mut undecodable, |t| coordinator.on_tf(None, &t));
        for (i, link) in links.iter().enumerate() {
            let ns = params.robots[i].as_str();
            dds::drain(&link.tf, &mut undecodable, |t| {
                coordinator.on_tf(Some(ns), &t)
            });
            if let Some((maps, updates)) = &link.map {
                dds::drain(maps, &mut undecodable, |m| coordinator.on_map(Some(i), &m));
                dds::drain(updates, &mut undecodable, |u| {
                    coordinator.on_map_update(Some(i), &u)
                });
            }
        }
        dds::drain(&boundary, &mut undecodable, |b| coordinator.on_boundary(&b));
        dds::drain(&resume, &mut undecodable, |r| {
            coordinator.on_resume(r.data, &mut out)
        });
        if !undecodable.is_empty() {
            logger.line(&format!(
                "{} message(s) could not be decoded, not taken (first: {})",
                undecodable.len(),
                undecodable[0]
            ));
            undecodable.clear();
        }
        let now = started.elapsed().as_secs_f64();
        for (i, link) in links.iter_mut().enumerate() {
            follow_goal(i, link, &mut coordinator, &options, now, &mut logger);
        }
        out.extend(coordinator.tick(now));
        for command in out {
            carry_out(command, &mut links, &markers, &status, &frame, &mut logger);
        }
        for line in coordinator.take_logs() {
            logger.line(&line);
        }
        if let Some(dir) = &options.plan_log {
            for record in coordinator.take_records() {
                records += 1;
                write_record(dir, records, &record)?;
            }
        }
        if options.exit_when_done && coordinator.ended().is_some() {
            let homeward = coordinator
                .robots()
                .iter()
                .any(|r| r.goal.as_ref().is_some_and(|g| g.home));
            if !homeward {
                break;
            }
        }
        std::thread::sleep(dds::ROUND);
    }
    Ok(coordinator.ended().map(str::to_string))
}

/// Follows robot `i`'s pending goal: its acceptance, its result, and no answer at all.
fn follow_goal(
    i: usize,
    link: &mut RobotLink,
    coordinator: &mut Coordinator,
    options: &NodeOptions,
    now: f64,
    logger: &mut Logger,
) {
    let (Some(client), Some(pending)) = (&link.navigate, link.pending.as_mut()) else {
        return;
    };
    let ns = &coordinator.params().robots[i].clone();
    // Keep the feedback queue short; progress is judged from TF.
    while let Ok(Some(_)) = client.receive_feedback(pending.goal_id) {}
    if pending.result.is_none() {
        match client.receive_goal_response(pending.request) {
            Ok(Some(response)) if response.accepted => {
                match client.request_result(pending.goal_id) {
                    Ok(request) => pending.result = Some(request),
                    Err(e) => logger.line(&format!("{ns}: result request failed: {e:?}")),
                }
            }
            Ok(Some(_)) => {
                link.pending = None;
                coordinator.on_goal_end(i, GoalEnd::Rejected, now);
            }
            Ok(None) if pending.sent.elapsed() >= options.resend_after => {
                // No server yet, or it missed the request: send the goal again.
                let pose = pending.pose;
                logger.line(&format!(
                    "{ns}: no answer from /{ns}/navigate_to_pose for {:.1} s: goal sent again",
                    pending.sent.elapsed().as_secs_f64()
                ));
                link.pending =
                    send_goal(client, pose, &coordinator.params().global_frame, ns, logger);
            }
            Ok(None) => {}
            Err(e) => logger.line(&format!("{ns}: goal response unreadable: {e:?}")),
        }
        return;
    }
    let request = pending.result.expect("checked above");
    match client.receive_result(request) {
        Ok(Some((status, _))) => {
            link.pending = None;
            let end = match status {
                GoalStatusEnum::Succeeded => GoalEnd::Succeeded,
                GoalStatusEnum::Canceled => GoalEnd::Canceled,
                _ => GoalEnd::Aborted,
            };
            coordinator.on_goal_end(i, end, now);
        }
        Ok(None) => {}
        Err(e) => logger.line(&format!("{ns}: goal result unreadable: {e:?}")),
    }
}

fn send_goal(
    client: &NavigateClient,
    pose: Pose2,
    frame: &str,
    ns: &str,
    logger: &mut Logger,
) -> Option<Pending> {
    let goal = NavigateGoal {
        pose: pose_stamped(pose, frame),
        behavior_tree: String::new(),
    };
    match client.send_goal(goal) {
        Ok((request, goal_id)) => Some(Pending {
            goal_id,
            pose,
            sent: Instant::now(),
            request,
            result: None,
        }),
        Err(e) => {
            logger.line(&format!("{ns}: goal not sent: {e:?}"));
            None
        }
    }
}

fn carry_out(
    command: Command,
    links: &mut [RobotLink],
    markers: &Publisher<MarkerArray>,
    status: &Publisher<Text>,
    frame: &str,
    logger: &mut Logger,
) {
    match command {
        Command::Navigate { robot, pose } => {
            let link = &mut links[robot];
            if let Some(client) = &link.navigate {
                let ns = client.name().to_string();
                link.pending = send_goal(client, pose, frame, &ns, logger);
            }
        }
        Command::Cancel { robot } => {
            let link = &mut links[robot];
            if let (Some(client), Some(pending)) = (&link.navigate, link.pending.take()) {
                if let Err(e) = client.cancel_goal(pending.goal_id) {
                    logger.line(&format!("{}: cancel not sent: {e:?}", client.name()));
                }
            }
        }
        Command::Advise { robot, pose } => {
            if let Some(publisher) = &links[robot].advise {
                if let Err(e) = publisher.publish(pose_stamped(pose, frame)) {
                    logger.line(&format!("exploration goal not published: {e:?}"));
                }
            }
        }
        Command::Show(picture) => {
            if let Err(e) = markers.publish(crate::markers::markers(&picture, frame)) {
                logger.line(&format!("markers not published: {e:?}"));
            }
        }
        Command::Status(text) => {
            if let Err(e) = status.publish(Text { data: text }) {
                logger.line(&format!("status not published: {e:?}"));
            }
        }
    }
}

/// A pose of the global frame as a `PoseStamped`.
pub fn pose_stamped(pose: Pose2, frame: &str) -> PoseStamped {
    PoseStamped {
        header: Header::now(frame),
        pose: Pose {
            position: Point {
                x: pose.x,
                y: pose.y,
                z: 0.0,
            },
            orientation: Quaternion::from_yaw(pose.yaw),
        },
    }
}

fn write_record(dir: &std::path::Path, n: usize, record: &PlanRecord) -> Result<(), NodeError> {
    let path = dir.join(format!("plan-{n:05}.json"));
    let text = serde_json::to_string(record).expect("a plan record serialises");
    std::fs::write(&path, text).map_err(|why| NodeError::PlanLog { path, why })
}

/// Log lines on standard error, stamped with the seconds since the start.
struct Logger {
    started: Instant,
}

impl Logger {
    fn new(started: Instant) -> Logger {
        Logger { started }
    }

    fn line(&mut self, text: &str) {
        let mut err = std::io::stderr().lock();
        let _ = writeln!(
            err,
            "[swarmex ros {:8.3}] {text}",
            self.started.elapsed().as_secs_f64()
        );
    }
}
