//! `swarmex ros`: the ROS 2 exploration coordinator; `swarmex ros-team`: a simulated Nav2 team for it.

use crate::input::{bad, ConfigArgs, MapChoice};
use anyhow::Result;
use std::net::IpAddr;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;
use swarmex_grid::Grid;
use swarmex_ros::dds::Network;
use swarmex_ros::frames::Pose2;
use swarmex_ros::occupancy::{flipped_cell, flipped_rows, Placement, Reading, Thresholds};
use swarmex_ros::params::{MapSource, Mode, Params};
use swarmex_ros::team::{TeamMaps, TeamSetup, TeamWorld, TfTopics};

/// Where DDS talks, for both commands.
#[derive(clap::Args, Debug)]
pub struct NetworkArgs {
    /// The DDS domain [default: $ROS_DOMAIN_ID, else 0].
    #[arg(long, value_name = "ID")]
    domain_id: Option<String>,
    /// Send and listen only on the interface with this address (repeatable): keeps DDS discovery on
    /// the robots' network.
    #[arg(long, value_name = "IP")]
    interface: Vec<String>,
}

impl NetworkArgs {
    fn network(&self) -> Result<Network> {
        let (text, from) = match &self.domain_id {
            Some(id) => (Some(id.clone()), "--domain-id"),
            None => (std::env::var("ROS_DOMAIN_ID").ok(), "ROS_DOMAIN_ID"),
        };
        let domain_id = match text.filter(|t| !t.trim().is_empty()) {
            None => 0,
            Some(t) => t
                .trim()
                .parse::<u16>()
                .ok()
                .filter(|d| *d <= 232)
                .ok_or_else(|| bad(format!("{from} {t}: expected a DDS domain, 0 to 232")))?,
        };
        let interfaces = self
            .interface
            .iter()
            .map(|i| {
                i.parse::<IpAddr>()
                    .map_err(|_| bad(format!("--interface {i}: expected an IP address")))
            })
            .collect::<Result<_>>()?;
        Ok(Network {
            domain_id,
            interfaces,
        })
    }
}

#[derive(clap::Args)]
pub struct Args {
    /// A robot's namespace (repeatable, or comma-separated), in the order the strategy numbers them.
    #[arg(
        long = "robot",
        value_name = "NS",
        required = true,
        value_delimiter = ','
    )]
    robots: Vec<String>,
    /// drive: send NavigateToPose goals; advise: publish each target on <ns>/exploration_goal.
    #[arg(long, value_name = "MODE", default_value = "drive")]
    mode: String,
    /// The merged map's topic (its updates on <topic>_updates).
    #[arg(
        long,
        value_name = "TOPIC",
        default_value = "map",
        conflicts_with = "init_pose"
    )]
    map_topic: String,
    /// Read a map a robot on <ns>/map, placed by the robot's start pose in the global frame (the pose of
    /// <ns>/map): NS=X,Y[,YAW] in metres and radians, one for every robot.
    #[arg(long, value_name = "NS=X,Y[,YAW]")]
    init_pose: Vec<String>,
    /// The frame of the merged map and of goals.
    #[arg(long, value_name = "FRAME", default_value = "map")]
    global_frame: String,
    /// Each robot's base frame, under its namespace (<ns>/<frame>).
    #[arg(long, value_name = "FRAME", default_value = "base_link")]
    base_frame: String,
    /// An occupancy below this (0-1) is free.
    #[arg(long, value_name = "P", default_value_t = 0.196)]
    free_thresh: f64,
    /// An occupancy above this (0-1) is an obstacle.
    #[arg(long, value_name = "P", default_value_t = 0.65)]
    occupied_thresh: f64,
    /// The robots' radius in metres: obstacles grow by it before planning.
    #[arg(long, value_name = "METRES", default_value_t = 0.1)]
    robot_radius: f64,
    /// Plan every K x K block of map cells as one (an obstacle if any cell is, else unknown if any is).
    #[arg(long, value_name = "K", default_value_t = 1)]
    downsample: usize,
    /// Refuse maps of more cells than this.
    #[arg(long, value_name = "CELLS", default_value_t = 64_000_000)]
    max_cells: u64,
    /// Seconds between replannings at most (a goal's end replans at once).
    #[arg(long, value_name = "SECONDS", default_value_t = 1.0)]
    planner_period: f64,
    /// Seconds without progress after which a goal is cancelled and blacklisted.
    #[arg(long, value_name = "SECONDS", default_value_t = 30.0)]
    progress_timeout: f64,
    /// Metres a robot must move to count as progress.
    #[arg(long, value_name = "METRES", default_value_t = 0.1)]
    progress_distance: f64,
    /// Metres around an aborted or timed-out goal that its robot is not sent to again.
    #[arg(long, value_name = "METRES", default_value_t = 0.5)]
    blacklist_radius: f64,
    /// Seconds a blacklisting lasts (inf: for the whole run).
    #[arg(long, value_name = "SECONDS", default_value = "inf")]
    blacklist_time: f64,
    /// Seconds without a pose after which a robot is planned without.
    #[arg(long, value_name = "SECONDS", default_value_t = 5.0)]
    pose_timeout: f64,
    /// When exploration ends, send every robot back to where it was first seen.
    #[arg(long)]
    return_to_init: bool,
    /// Write every planning's snapshot and targets to this folder (plan-00001.json, ...); each file's
    /// `snapshot` is what `swarmex plan` reads.
    #[arg(long, value_name = "DIR")]
    plan_log: Option<PathBuf>,
    /// Exit once exploration has ended (after the robots sent home arrive).
    #[arg(long)]
    exit_when_done: bool,
    #[command(flatten)]
    network: NetworkArgs,
    #[command(flatten)]
    config: ConfigArgs,
}

/// Parses `NS=X,Y[,YAW]`.
fn init_pose(text: &str) -> Result<(String, Pose2)> {
    text.split_once('=')
        .and_then(|(ns, pose)| Some((ns.trim().to_string(), Pose2::parse(pose)?)))
        .ok_or_else(|| {
            bad(format!(
                "--init-pose {text}: expected NS=X,Y or NS=X,Y,YAW (metres, radians)"
            ))
        })
}

fn positive(flag: &str, value: f64) -> Result<f64> {
    if value > 0.0 {
        Ok(value)
    } else {
        Err(bad(format!("--{flag} {value}: expected a number above 0")))
    }
}

fn namespaces(list: &[String], flag: &str) -> Result<Vec<String>> {
    let mut out: Vec<String> = Vec::new();
    for ns in list {
        let ns = ns.trim().trim_matches('/').to_string();
        let fine = !ns.is_empty()
            && ns.split('/').all(|part| {
                !part.is_empty()
                    && !part.starts_with(|c: char| c.is_ascii_digit())
                    && part.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            });
        if !fine {
            return Err(bad(format!(
                "{flag} {ns:?}: expected a ROS namespace (letters, digits and _, not starting with a digit)"
            )));
        }
        if out.contains(&ns) {
            return Err(bad(format!("{flag} {ns}: given twice")));
        }
        out.push(ns);
    }
    Ok(out)
}

fn params(args: &Args) -> Result<Params> {
    let robots = namespaces(&args.robots, "--robot")?;
    let mut params = Params::new(robots.clone());
    params.mode = match args.mode.as_str() {
        "drive" => Mode::Drive,
        "advise" => Mode::Advise,
        other => return Err(bad(format!("--mode {other}: expected drive or advise"))),
    };
    if !args.init_pose.is_empty() {
        let given = args
            .init_pose
            .iter()
            .map(|t| init_pose(t))
            .collect::<Result<Vec<_>>>()?;
        let mut starts = Vec::new();
        for ns in &robots {
            let found = given.iter().find(|(g, _)| g == ns).ok_or_else(|| {
                bad(format!("--init-pose: none given for robot {ns} (each robot needs one with per-robot maps)"))
            })?;
            starts.push(found.1);
        }
        if let Some((stray, _)) = given.iter().find(|(g, _)| !robots.contains(g)) {
            return Err(bad(format!(
                "--init-pose {stray}=...: {stray} is not one of the --robot namespaces"
            )));
        }
        params.maps = MapSource::PerRobot(starts);
    } else {
        params.maps = MapSource::Merged(args.map_topic.trim_matches('/').to_string());
    }
    params.global_frame = args.global_frame.trim_matches('/').to_string();
    params.base_frame = args.base_frame.trim_matches('/').to_string();
    let in_unit = |flag: &str, v: f64| {
        if (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(bad(format!(
                "--{flag} {v}: expected an occupancy from 0 to 1"
            )))
        }
    };
    let thresholds = Thresholds {
        free: in_unit("free-thresh", args.free_thresh)?,
        occupied: in_unit("occupied-thresh", args.occupied_thresh)?,
    };
    if thresholds.free > thresholds.occupied {
        return Err(bad(format!(
            "--free-thresh {} is above --occupied-thresh {}: expected free <= occupied",
            thresholds.free, thresholds.occupied
        )));
    }
    if !(args.robot_radius >= 0.0 && args.robot_radius.is_finite()) {
        return Err(bad(format!(
            "--robot-radius {}: expected metres, 0 or more",
            args.robot_radius
        )));
    }
    if args.downsample == 0 {
        return Err(bad("--downsample 0: expected a whole number, 1 or more"));
    }
    params.reading = Reading {
        thresholds,
        downsample: args.downsample,
        robot_radius: args.robot_radius,
    };
    if args.max_cells == 0 {
        return Err(bad("--max-cells 0: expected a whole number, 1 or more"));
    }
    params.max_cells = args.max_cells;
    params.planner_period = positive("planner-period", args.planner_period)?;
    params.progress_timeout = positive("progress-timeout", args.progress_timeout)?;
    params.progress_distance = positive("progress-distance", args.progress_distance)?;
    params.blacklist_radius = positive("blacklist-radius", args.blacklist_radius)?;
    params.blacklist_time = positive("blacklist-time", args.blacklist_time)?;
    params.pose_timeout = positive("pose-timeout", args.pose_timeout)?;
    params.return_to_init = args.return_to_init;
    Ok(params)
}

/// A flag set by SIGINT and SIGTERM, so that the loops end cleanly (and the team writes its report).
fn stop_flag() -> Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .map_err(|e| anyhow::anyhow!("cannot watch signal {signal}: {e}"))?;
    }
    Ok(stop)
}

pub fn run(args: Args) -> Result<()> {
    let params = params(&args)?;
    let config = args.config.load()?;
    let options = swarmex_ros::node::NodeOptions {
        network: args.network.network()?,
        name: "swarmex_explore".into(),
        plan_log: args.plan_log.clone(),
        exit_when_done: args.exit_when_done,
        resend_after: Duration::from_secs(2),
    };
    let ended = swarmex_ros::node::run(params, config, options, stop_flag()?)?;
    if let Some(reason) = ended {
        println!("exploration ended: {reason}");
    }
    Ok(())
}

#[derive(clap::Args)]
pub struct TeamArgs {
    #[command(flatten)]
    map: MapChoice,
    /// The robots' namespaces (comma-separated) [default: robot1, robot2, ... for `robots`].
    #[arg(long, value_name = "NS,...", value_delimiter = ',')]
    namespaces: Vec<String>,
    /// Metres a cell, where the map file gives none.
    #[arg(long, value_name = "METRES", default_value_t = 0.05)]
    resolution: f64,
    /// Publish each robot's own map on <ns>/map (frame <ns>/map at its start) instead of one on /map.
    #[arg(long)]
    per_robot_maps: bool,
    /// Where TF goes: shared (/tf, prefixed frames) or namespaced (/<ns>/tf).
    #[arg(long, value_name = "TOPICS", default_value = "shared")]
    tf: String,
    /// Seconds a move of one cell takes.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.05)]
    step_period: f64,
    /// Seconds between whole-map messages (updates go out every move).
    #[arg(long, value_name = "SECONDS", default_value_t = 1.0)]
    full_map_every: f64,
    /// Cells no robot may drive through, X0,Y0,X1,Y1 inclusive as the map file shows them (a blocked
    /// door): a goal that needs them is aborted. Repeatable.
    #[arg(long, value_name = "X0,Y0,X1,Y1")]
    refuse: Vec<String>,
    /// A robot that stops answering (no moves, no goal answers) from this second on: NS@SECONDS.
    #[arg(long, value_name = "NS@SECONDS")]
    mute: Vec<String>,
    /// Also publish malformed and out-of-order messages in the first seconds (to test a coordinator).
    #[arg(long)]
    send_bad_input: bool,
    /// Write the team's report (coverage, each robot's goals) here, every second and at the end.
    #[arg(long, value_name = "FILE.json")]
    report: Option<PathBuf>,
    #[command(flatten)]
    network: NetworkArgs,
    #[command(flatten)]
    config: ConfigArgs,
}

pub fn run_team(args: TeamArgs) -> Result<()> {
    let mut config = args.config.load()?;
    args.map.apply(&mut config)?;
    let prepared =
        swarmex_lab::prepare::prepare(&config, Path::new("")).map_err(|e| bad(e.to_string()))?;
    let world = prepared.sim.world();
    let settings = prepared.sim.config();
    let (w, h) = (world.truth.width(), world.truth.height());
    // The map file's rows (row 0 at the top) in ROS's order (row 0 at the origin, the bottom).
    let truth = flipped_rows(&world.truth);
    let starts: Vec<usize> = world
        .positions
        .iter()
        .map(|&c| flipped_cell(w, h, c))
        .collect();
    let robots = starts.len();
    let names = if args.namespaces.is_empty() {
        (1..=robots).map(|i| format!("robot{i}")).collect()
    } else {
        namespaces(&args.namespaces, "--namespaces")?
    };
    if names.len() != robots {
        return Err(bad(format!(
            "--namespaces: {} given for {robots} robots (set robots=N to match)",
            names.len()
        )));
    }
    let mut refused = Grid::new(w, h, false);
    for r in &args.refuse {
        let parts: Vec<usize> = r
            .split(',')
            .map(|p| p.trim().parse())
            .collect::<Result<_, _>>()
            .map_err(|_| bad(format!("--refuse {r}: expected X0,Y0,X1,Y1, whole numbers")))?;
        let [x0, y0, x1, y1] = parts[..] else {
            return Err(bad(format!(
                "--refuse {r}: expected X0,Y0,X1,Y1, four numbers"
            )));
        };
        if x0 > x1 || y0 > y1 || x1 >= w || y1 >= h {
            return Err(bad(format!(
                "--refuse {r}: expected X0 <= X1 < {w} and Y0 <= Y1 < {h} on this {w} x {h} map"
            )));
        }
        for y in y0..=y1 {
            for x in x0..=x1 {
                refused[flipped_cell(w, h, y * w + x)] = true;
            }
        }
    }
    let mut mute = Vec::new();
    for m in &args.mute {
        let parsed = m.split_once('@').and_then(|(ns, t)| {
            Some((
                names.iter().position(|n| n == ns.trim())?,
                t.trim().parse::<f64>().ok()?,
            ))
        });
        match parsed {
            Some((r, t)) if t >= 0.0 => mute.push((r, t)),
            _ => {
                return Err(bad(format!(
                    "--mute {m}: expected NS@SECONDS with NS one of {}",
                    names.join(", ")
                )))
            }
        }
    }
    let resolution = match prepared.map.resolution {
        Some(r) => r,
        None => positive("resolution", args.resolution)?,
    };
    let [ox, oy, oyaw] = prepared.map.origin.unwrap_or([0.0, 0.0, 0.0]);
    let placement = Placement {
        resolution,
        origin: Pose2 {
            x: ox,
            y: oy,
            yaw: oyaw,
        },
    };
    let mut sensor = swarmex_sim::sensor::Sensor::on_grid(
        settings.sensor.range.0,
        settings.sensor.line_of_sight,
        settings.sensor.sensor_shape,
        w,
        h,
    );
    sensor = sensor.with_walls(settings.sensor.sensor_walls);
    for (ns, &cell) in names.iter().zip(&starts) {
        let (x, y) = truth.xy(cell);
        let (px, py) = placement.centre(x, y);
        eprintln!("[swarmex ros-team] {ns} starts at ({px:.3}, {py:.3}) (--init-pose {ns}={px:.3},{py:.3})");
    }
    let setup = TeamSetup {
        namespaces: names,
        world: TeamWorld::new(truth, &starts, sensor, refused),
        placement,
        maps: if args.per_robot_maps {
            TeamMaps::PerRobot
        } else {
            TeamMaps::Merged
        },
        tf: match args.tf.as_str() {
            "shared" => TfTopics::Shared,
            "namespaced" => TfTopics::Namespaced,
            other => return Err(bad(format!("--tf {other}: expected shared or namespaced"))),
        },
        mute,
        step_period: Duration::from_secs_f64(positive("step-period", args.step_period)?),
        full_map_every: Duration::from_secs_f64(positive("full-map-every", args.full_map_every)?),
        network: args.network.network()?,
        report: args.report,
        send_bad_input: args.send_bad_input,
    };
    let report = swarmex_ros::team::run(setup, stop_flag()?)?;
    println!(
        "{} steps, {} of {} reachable free cells known",
        report.steps, report.known, report.reachable
    );
    Ok(())
}
