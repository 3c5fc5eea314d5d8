//! Recorded runs: `swarmex replay` (what each strategy would have chosen, moment by moment), `swarmex
//! diagnose` (why exploration stops on the recorded map) and `swarmex score` (against a ground truth).

use crate::input::{bad, ConfigArgs};
use anyhow::Result;
use serde::Serialize;
use std::path::PathBuf;
use swarmex_bag::diagnose::{self, Assumptions, WhyNot};
use swarmex_bag::score::{Scorer, Truth};
use swarmex_bag::{follow, Bag, BagError, Event, Reading, Recording};
use swarmex_grid::{Grid, Knowledge, Terrain};
use swarmex_lab::prepare::MomentPlanner;
use swarmex_render::animation::{Animation, AnimationOptions};
use swarmex_ros::frames::Pose2;
use swarmex_ros::occupancy::{Placement, PlanningMap, Reading as MapReading, Thresholds};
use swarmex_sim::Plan;

/// Which recording, and how it is read.
#[derive(clap::Args)]
pub struct Source {
    /// The recording: a rosbag2 folder, or its .mcap or .db3 file.
    #[arg(value_name = "BAG")]
    bag: PathBuf,
    /// The map's topic (its updates on <topic>_updates).
    #[arg(long, value_name = "TOPIC", default_value = "/map")]
    map_topic: String,
    /// The frame of the map and of the robots' poses.
    #[arg(long, value_name = "FRAME", default_value = "map")]
    global_frame: String,
    /// Each robot's base frame, under its namespace.
    #[arg(long, value_name = "FRAME", default_value = "base_link")]
    base_frame: String,
    /// The robots' namespaces (comma-separated) [default: every <ns>/<base-frame> in TF and every
    /// odometry].
    #[arg(long = "robot", value_name = "NS,...", value_delimiter = ',')]
    robots: Vec<String>,
}

impl Source {
    fn open(&self) -> Result<(Bag, Recording)> {
        let bag = Bag::open(&self.bag).map_err(bad)?;
        let topic = format!("/{}", self.map_topic.trim_start_matches('/'));
        let recording = Recording::new(Reading {
            map_topic: topic,
            global_frame: self.global_frame.trim_matches('/').to_string(),
            base_frame: self.base_frame.trim_matches('/').to_string(),
            ..Reading::default()
        });
        Ok((bag, recording))
    }

    /// The robots of the moment and their poses: the given namespaces, else those the recording names.
    fn poses(&self, rec: &Recording) -> Result<Vec<(String, Pose2)>, BagError> {
        let names = if self.robots.is_empty() {
            rec.robots()
        } else {
            self.robots.clone()
        };
        names
            .into_iter()
            .map(|ns| {
                rec.pose(&ns)
                    .map(|p| (ns.clone(), p))
                    .map_err(|why| BagError::NoPose {
                        robot: ns,
                        frame: rec.reading.global_frame.clone(),
                        why,
                    })
            })
            .collect()
    }
}

/// How the recorded map is read for planning.
#[derive(clap::Args)]
pub struct MapFlags {
    /// An occupancy below this (0-1) is free.
    #[arg(long, value_name = "P", default_value_t = 0.196)]
    free_thresh: f64,
    /// An occupancy above this (0-1) is an obstacle.
    #[arg(long, value_name = "P", default_value_t = 0.65)]
    occupied_thresh: f64,
    /// The robots' radius in metres: obstacles grow by it.
    #[arg(long, value_name = "METRES", default_value_t = 0.0)]
    robot_radius: f64,
}

impl MapFlags {
    fn thresholds(&self) -> Result<Thresholds> {
        let ok = |v: f64| (0.0..=1.0).contains(&v);
        if !ok(self.free_thresh)
            || !ok(self.occupied_thresh)
            || self.free_thresh > self.occupied_thresh
        {
            return Err(bad(format!(
                "--free-thresh {} --occupied-thresh {}: expected occupancies from 0 to 1, free <= occupied",
                self.free_thresh, self.occupied_thresh
            )));
        }
        if !(self.robot_radius >= 0.0 && self.robot_radius.is_finite()) {
            return Err(bad(format!(
                "--robot-radius {}: expected metres, 0 or more",
                self.robot_radius
            )));
        }
        Ok(Thresholds {
            free: self.free_thresh,
            occupied: self.occupied_thresh,
        })
    }
}

#[derive(clap::Args)]
pub struct ReplayArgs {
    #[command(flatten)]
    source: Source,
    #[command(flatten)]
    map: MapFlags,
    /// The strategies asked (comma-separated).
    #[arg(
        long,
        value_name = "NAME,...",
        value_delimiter = ',',
        default_value = "tang-jarvis"
    )]
    strategy: Vec<String>,
    /// A moment every this many seconds of the recording [default: every map message and update].
    #[arg(long, value_name = "SECONDS")]
    every: Option<f64>,
    /// Only the moment at this second (the first map message at or after it), explained in full.
    #[arg(long, value_name = "SECONDS")]
    at: Option<f64>,
    /// With --at: write the moment's pictures here (snapshot, and the Tang-Jarvis Self-Map, Others-Map,
    /// candidates and gaps of each robot) and its snapshot for `swarmex plan`.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Also draw the recorded map and poses with the first strategy's targets as an animated GIF, a
    /// frame a moment.
    #[arg(long, value_name = "FILE.gif")]
    gif: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    config: ConfigArgs,
}

/// One replayed moment.
#[derive(Serialize)]
struct Moment {
    t: f64,
    robots: Vec<RobotAt>,
    /// For each strategy, each robot's target cell `[x, y]` (from the map's top-left, as `swarmex plan`
    /// numbers them), or null.
    targets: Vec<(String, Vec<Option<[usize; 2]>>)>,
}

#[derive(Serialize)]
struct RobotAt {
    robot: String,
    pose: [f64; 2],
    /// Its cell, or none when it is off the map or on another robot's cell.
    cell: Option<[usize; 2]>,
}

/// The planning map with row 0 at the top (as map files and `swarmex plan` have it) and the robots'
/// cells on it; the robots off the map or on another's cell are left out.
fn top_first(
    planning: &PlanningMap,
    poses: &[(String, Pose2)],
) -> (Grid<Knowledge>, Vec<usize>, Vec<usize>) {
    let (w, h) = (planning.known.width(), planning.known.height());
    let flip = |c: usize| (h - 1 - c / w) * w + c % w;
    let mut known = planning.known.clone();
    let mut cells = Vec::new();
    let mut kept = Vec::new();
    for (i, (_, p)) in poses.iter().enumerate() {
        if let Some(c) = planning.cell_at(p.x, p.y) {
            if !cells.contains(&c) {
                planning.clear_around(&mut known, c);
                cells.push(c);
                kept.push(i);
            }
        }
    }
    for &c in &cells {
        known[c] = Knowledge::Free;
    }
    let mut top = known.clone();
    for c in 0..known.len() {
        top[flip(c)] = known[c];
    }
    (top, cells.into_iter().map(flip).collect(), kept)
}

pub fn replay(args: ReplayArgs) -> Result<()> {
    let thresholds = args.map.thresholds()?;
    let base = args.config.load()?;
    let mut configs = Vec::new();
    for s in &args.strategy {
        let mut c = base.clone();
        c.set("strategy", s)
            .map_err(|e| bad(format!("--strategy {s}: {e}")))?;
        configs.push((s.clone(), c));
    }
    if let Some(e) = args.every.filter(|e| e.is_nan() || *e <= 0.0) {
        return Err(bad(format!("--every {e}: expected seconds above 0")));
    }
    let (bag, mut rec) = args.source.open()?;
    let reading = MapReading {
        thresholds,
        downsample: 1,
        robot_radius: args.map.robot_radius,
    };
    let mut planners: Vec<Option<(usize, MomentPlanner)>> = configs.iter().map(|_| None).collect();
    let mut moments: Vec<Moment> = Vec::new();
    let mut next = 0.0;
    let mut waiting: Option<BagError> = None;
    let mut explained: Option<(Grid<Knowledge>, Vec<usize>, Vec<Plan>)> = None;
    let mut plans = Vec::new();
    let mut animation: Option<Animation> = None;
    let mut frames = 0u64;
    follow(&bag, &mut rec, None, |rec, event| {
        let t = rec.seconds();
        let due = match args.every {
            Some(step) => {
                let due = rec.map.is_some() && t >= next;
                if due {
                    next = (t / step).floor() * step + step;
                }
                due
            }
            None => matches!(event, Event::Map | Event::Update),
        };
        if !due || args.at.is_some_and(|at| t < at) {
            return Ok(true);
        }
        let poses = match args.source.poses(rec) {
            Ok(p) if !p.is_empty() => p,
            Ok(_) => {
                waiting = Some(BagError::NoPose {
                    robot: "(none)".into(),
                    frame: rec.reading.global_frame.clone(),
                    why: format!(
                        "no <ns>/{} frame and no odometry in the recording",
                        rec.reading.base_frame
                    ),
                });
                return Ok(true);
            }
            Err(e) => {
                waiting = Some(e);
                return Ok(true);
            }
        };
        waiting = None;
        let map = rec.map.as_ref().expect("a map moment has a map");
        let planning = PlanningMap::read(map, &reading);
        let (known, cells, kept) = top_first(&planning, &poses);
        let width = known.width();
        let xy = |c: usize| [c % width, c / width];
        let mut targets = Vec::new();
        for (k, (name, config)) in configs.iter().enumerate() {
            let settings = config
                .resolve(known.len(), Some(planning.placement.resolution))
                .map_err(|e| BagError::Message {
                    topic: rec.reading.map_topic.clone(),
                    time_ns: rec.now_ns,
                    why: format!("strategy {name}: {e}"),
                })?;
            let planner = match &mut planners[k] {
                Some((cells_of, p)) if *cells_of == known.len() => p,
                slot => {
                    *slot = Some((known.len(), MomentPlanner::new(&settings)));
                    &mut slot.as_mut().expect("just set").1
                }
            };
            planner.plan_into(&known, &cells, &mut plans);
            let mut all = vec![None; poses.len()];
            for (j, &i) in kept.iter().enumerate() {
                all[i] = plans[j].target.map(xy);
            }
            targets.push((name.clone(), all));
            if k == 0 && args.at.is_some() {
                explained = Some((known.clone(), cells.clone(), plans.clone()));
            }
            if k == 0 && args.gif.is_some() {
                let a = animation.get_or_insert_with(|| {
                    Animation::new(known.width(), known.height(), AnimationOptions::default())
                });
                if a.grid_size() == (known.width(), known.height()) {
                    let aims: Vec<Option<usize>> = plans.iter().map(|p| p.target).collect();
                    let share = known.cells().iter().filter(|c| !c.is_unknown()).count() as f64
                        / known.len() as f64;
                    a.observe(frames, &known, &cells, &aims, share, &Default::default());
                    frames += 1;
                }
            }
        }
        let robots = poses
            .iter()
            .enumerate()
            .map(|(i, (ns, p))| RobotAt {
                robot: ns.clone(),
                pose: [p.x, p.y],
                cell: kept.iter().position(|&k| k == i).map(|j| xy(cells[j])),
            })
            .collect();
        moments.push(Moment { t, robots, targets });
        Ok(args.at.is_none())
    })
    .map_err(bad)?;
    if moments.is_empty() {
        return Err(bad(match waiting {
            Some(e) => format!("{}: no moment to replay: {e}", args.source.bag.display()),
            None => format!("{}: no map moment to replay", args.source.bag.display()),
        }));
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string(&serde_json::json!({ "moments": moments }))?
        );
    } else {
        print_moments(&moments);
    }
    if let (Some(path), Some(a)) = (&args.gif, animation) {
        eprintln!("{}", super::run::write_gif(path, a)?);
    }
    if let (Some(dir), Some((known, cells, plans))) = (&args.out, explained) {
        explain_moment(dir, &known, &cells, &plans, &configs[0])?;
    }
    Ok(())
}

fn print_moments(moments: &[Moment]) {
    let names: Vec<&str> = moments[0].targets.iter().map(|(n, _)| n.as_str()).collect();
    print!("{:>9}  {:<12} {:>12}", "t (s)", "robot", "cell");
    for n in &names {
        print!("  {n:>16}");
    }
    println!();
    let cell =
        |c: Option<[usize; 2]>| c.map_or("stays".to_string(), |[x, y]| format!("({x}, {y})"));
    for m in moments {
        for (i, r) in m.robots.iter().enumerate() {
            let at = r.cell.map_or("not planned".to_string(), |c| cell(Some(c)));
            print!("{:>9.3}  {:<12} {:>12}", m.t, r.robot, at);
            for (_, t) in &m.targets {
                print!("  {:>16}", cell(t[i]));
            }
            println!();
        }
    }
}

/// The moment's snapshot (for `swarmex plan`) and pictures.
fn explain_moment(
    dir: &std::path::Path,
    known: &Grid<Knowledge>,
    cells: &[usize],
    plans: &[Plan],
    (strategy, config): &(String, swarmex_sim::Config),
) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("{}: {e}", dir.display()))?;
    let w = known.width();
    let rows: Vec<String> = (0..known.height())
        .map(|y| {
            (0..w)
                .map(|x| match known[y * w + x] {
                    Knowledge::Free => '.',
                    Knowledge::Obstacle => '#',
                    Knowledge::Unknown => '?',
                })
                .collect()
        })
        .collect();
    let robots: Vec<[usize; 2]> = cells.iter().map(|&c| [c % w, c / w]).collect();
    let targets: Vec<Option<[usize; 2]>> = plans
        .iter()
        .map(|p| p.target.map(|c| [c % w, c / w]))
        .collect();
    let snapshot = serde_json::json!({ "rows": rows, "robots": robots });
    let moment =
        serde_json::json!({ "snapshot": snapshot, "strategy": strategy, "targets": targets });
    crate::output::write_atomic(&dir.join("moment.json"), moment.to_string().as_bytes())?;
    crate::output::write_atomic(&dir.join("snapshot.json"), snapshot.to_string().as_bytes())?;
    let settings = config
        .resolve(known.len(), None)
        .map_err(|e| bad(e.to_string()))?;
    let px = (500 / w.max(known.height()).max(1)).clamp(1, 16) as u32;
    for (name, img) in super::figures::planner_figures(known, cells, &settings, px) {
        crate::output::write_png(&dir.join(name), &img)?;
    }
    Ok(())
}

#[derive(clap::Args)]
pub struct DiagnoseArgs {
    #[command(flatten)]
    source: Source,
    #[command(flatten)]
    map: MapFlags,
    /// The moment diagnosed: the recording's state at this second [default: its end].
    #[arg(long, value_name = "SECONDS")]
    at: Option<f64>,
    /// explore_lite's min_frontier_size, metres.
    #[arg(long, value_name = "METRES", default_value_t = 0.75)]
    min_frontier_size: f64,
    /// explore_lite's potential_scale.
    #[arg(long, value_name = "K", default_value_t = 3.0)]
    potential_scale: f64,
    /// explore_lite's gain_scale.
    #[arg(long, value_name = "K", default_value_t = 1.0)]
    gain_scale: f64,
    /// A boundary, its corners as X,Y;X,Y;... in metres.
    #[arg(long, value_name = "X,Y;X,Y;...")]
    boundary: Option<String>,
    /// A blacklisted goal, X,Y in metres (repeatable).
    #[arg(long, value_name = "X,Y")]
    blacklist: Vec<String>,
    /// Print JSON instead of a report.
    #[arg(long)]
    json: bool,
}

fn point(flag: &str, text: &str) -> Result<(f64, f64)> {
    Pose2::parse(text)
        .filter(|p| p.yaw == 0.0 && text.split(',').count() == 2)
        .map(|p| (p.x, p.y))
        .ok_or_else(|| bad(format!("{flag} {text}: expected X,Y in metres")))
}

pub fn diagnose(args: DiagnoseArgs) -> Result<()> {
    let thresholds = args.map.thresholds()?;
    let boundary = match &args.boundary {
        None => None,
        Some(text) => {
            let corners = text
                .split(';')
                .map(|p| point("--boundary", p))
                .collect::<Result<Vec<_>>>()?;
            if corners.len() < 3 {
                return Err(bad(format!(
                    "--boundary {text}: expected 3 corners or more"
                )));
            }
            Some(corners)
        }
    };
    let blacklist = args
        .blacklist
        .iter()
        .map(|b| point("--blacklist", b))
        .collect::<Result<Vec<_>>>()?;
    let (bag, mut rec) = args.source.open()?;
    follow(&bag, &mut rec, args.at, |_, _| Ok(true)).map_err(bad)?;
    let t = rec.seconds();
    let map = rec.map.clone().expect("follow found a map");
    let poses = args
        .source
        .poses(&rec)
        .map_err(|e| bad(format!("{}: at {t:.3} s: {e}", args.source.bag.display())))?;
    if poses.is_empty() {
        return Err(bad(format!(
            "{}: no robot frames (<ns>/{}) and no odometry in the recording",
            args.source.bag.display(),
            args.source.base_frame
        )));
    }
    let assumptions = Assumptions {
        thresholds,
        robot_radius: args.map.robot_radius,
        min_frontier_size: args.min_frontier_size,
        potential_scale: args.potential_scale,
        gain_scale: args.gain_scale,
        boundary,
        blacklist,
    };
    let d = diagnose::diagnose(&map, &poses, &assumptions);
    if args.json {
        println!(
            "{}",
            serde_json::to_string(&serde_json::json!({ "t": t, "diagnosis": d }))?
        );
        return Ok(());
    }
    let res = map.placement.resolution;
    println!(
        "At {t:.3} s: a {} x {} map at {} m, {} robot(s): {}",
        map.width,
        map.height,
        res as f32,
        poses.len(),
        poses
            .iter()
            .map(|(n, p)| format!("{n} at ({:.2}, {:.2})", p.x, p.y))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if d.graded_cells > 0 {
        println!(
            "{} cells hold values other than 0, 100 and -1 (a probability map): swarmex thresholds them \
             (free below {}, occupied above {}); explore_lite takes only 0 as free.",
            d.graded_cells, thresholds.free, thresholds.occupied
        );
    }
    println!("\nFrontier regions, largest first ({}):", d.regions.len());
    for r in &d.regions {
        let reach: Vec<String> = r
            .reach
            .iter()
            .map(|x| match (x.distance, x.with_footprint) {
                (Some(m), true) => format!("{} {m:.2} m", x.robot),
                (Some(m), false) => format!("{} {m:.2} m, not with its footprint", x.robot),
                (None, _) => format!("{} no path", x.robot),
            })
            .collect();
        let why: Vec<String> = r
            .why_not
            .iter()
            .map(|w| match w {
                WhyNot::TooSmall { size, min } => {
                    format!("too small ({size:.2} m < min_frontier_size {min} m)")
                }
                WhyNot::OutsideBoundary => "outside the boundary".into(),
                WhyNot::Footprint { radius } => {
                    format!("no robot reaches it with robot_radius = {radius} m")
                }
                WhyNot::BehindUnknown => {
                    "behind unknown cells (no path over known free cells)".into()
                }
                WhyNot::Enclosed => "walled off from every robot".into(),
                WhyNot::Blacklisted => "blacklisted".into(),
            })
            .collect();
        println!(
            "  #{:<3} {:>6} cells ({:.2} m) at ({:.2}, {:.2}): {}; {}",
            r.id,
            r.cells,
            r.size,
            r.centroid[0],
            r.centroid[1],
            reach.join(", "),
            if why.is_empty() {
                "can be a target".to_string()
            } else {
                format!("not a target: {}", why.join(", "))
            }
        );
    }
    println!("\n{}", d.verdict);
    println!(
        "\nexplore_lite, each robot alone (min_frontier_size {} m, potential_scale {}, gain_scale {}):",
        args.min_frontier_size, args.potential_scale, args.gain_scale
    );
    for e in &d.explore_lite {
        println!(
            "  {}: {} ({} frontiers found, {} at least min_frontier_size)",
            e.robot, e.says, e.found, e.kept
        );
    }
    Ok(())
}

#[derive(clap::Args)]
pub struct ScoreArgs {
    #[command(flatten)]
    source: Source,
    /// The ground truth: a map file (ROS YAML gives its resolution and origin).
    #[arg(long, value_name = "MAP")]
    truth: PathBuf,
    /// Metres a cell of a truth whose file gives none [default: the recorded map's].
    #[arg(long, value_name = "METRES")]
    truth_resolution: Option<f64>,
    /// An occupancy below this (0-1) is free.
    #[arg(long, value_name = "P", default_value_t = 0.196)]
    free_thresh: f64,
    /// An occupancy above this (0-1) is an obstacle.
    #[arg(long, value_name = "P", default_value_t = 0.65)]
    occupied_thresh: f64,
    /// Also write the coverage over time as CSV (t, coverage).
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<PathBuf>,
    /// Print JSON instead of a report.
    #[arg(long)]
    json: bool,
}

pub fn score(args: ScoreArgs) -> Result<()> {
    let read =
        swarmex_maps::read(&args.truth, &Default::default()).map_err(|e| bad(e.to_string()))?;
    let truth_top = read.truth();
    let (w, h) = (truth_top.width(), truth_top.height());
    let mut cells = Grid::new(w, h, Terrain::Obstacle);
    for c in 0..truth_top.len() {
        cells[(h - 1 - c / w) * w + c % w] = truth_top[c];
    }
    let thresholds = MapFlags {
        free_thresh: args.free_thresh,
        occupied_thresh: args.occupied_thresh,
        robot_radius: 0.0,
    }
    .thresholds()?;
    let (bag, mut rec) = args.source.open()?;
    let mut scorer: Option<Scorer> = None;
    let truth_resolution = args.truth_resolution.or(read.resolution);
    let origin = read.origin.unwrap_or([0.0, 0.0, 0.0]);
    follow(&bag, &mut rec, None, |rec, event| {
        let t = rec.seconds();
        match event {
            Event::Map | Event::Update => {
                let map = rec.map.as_ref().expect("a map event has a map");
                let s = scorer.get_or_insert_with(|| {
                    Scorer::new(
                        Truth {
                            cells: cells.clone(),
                            placement: Placement {
                                resolution: truth_resolution.unwrap_or(map.placement.resolution),
                                origin: Pose2 {
                                    x: origin[0],
                                    y: origin[1],
                                    yaw: origin[2],
                                },
                            },
                        },
                        thresholds,
                    )
                });
                s.note_map(map, rec.changed, t);
            }
            Event::Tf | Event::Odometry => {
                if let Some(s) = scorer.as_mut() {
                    for (ns, p) in args.source.poses(rec).unwrap_or_default() {
                        s.note_pose(&ns, p);
                    }
                }
            }
            Event::Other => {}
        }
        Ok(true)
    })
    .map_err(bad)?;
    let score = scorer.expect("follow found a map").finish();
    if let Some(path) = &args.csv {
        let mut text = String::from("t,coverage\n");
        for s in &score.coverage {
            text.push_str(&format!("{},{}\n", s.t, s.coverage));
        }
        crate::output::write_atomic(path, text.as_bytes())?;
    }
    if args.json {
        println!("{}", serde_json::to_string(&score)?);
        return Ok(());
    }
    let last = score.coverage.last().map_or(0.0, |s| s.coverage);
    let t = |v: Option<f64>| v.map_or("never".to_string(), |s| format!("{s:.1} s"));
    println!(
        "coverage {:.1}% of the truth's free cells at the end; T25 {}, T50 {}, T75 {}, T90 {}",
        last * 100.0,
        t(score.t25),
        t(score.t50),
        t(score.t75),
        t(score.t90)
    );
    let q = &score.quality;
    println!(
        "free cells: {} right, {} marked occupied, {} unknown; obstacle cells: {} right, {} marked free",
        q.free_right, q.free_wrong, q.free_unknown, q.occupied_right, q.occupied_wrong
    );
    println!(
        "walls: precision {:.3}, recall {:.3}, F1 {:.3}",
        q.wall_precision, q.wall_recall, q.wall_f1
    );
    for (ns, length) in &score.paths {
        println!("{ns}: path {length:.2} m");
    }
    Ok(())
}
