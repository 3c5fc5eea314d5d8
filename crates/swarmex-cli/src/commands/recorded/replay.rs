//! `swarmex replay`: what each strategy would have chosen for every robot, moment by moment.

use super::{MapFlags, Source};
use crate::input::{bad, ConfigArgs};
use anyhow::Result;
use serde::Serialize;
use std::path::PathBuf;
use swarmex_bag::{follow, BagError, Event};
use swarmex_grid::{Grid, Knowledge};
use swarmex_lab::prepare::MomentPlanner;
use swarmex_render::animation::{Animation, AnimationOptions};
use swarmex_ros::frames::Pose2;
use swarmex_ros::occupancy::{flipped_cell, flipped_rows, PlanningMap, Reading as MapReading};
use swarmex_sim::Plan;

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
    let top = flipped_rows(&known);
    let cells = cells.into_iter().map(|c| flipped_cell(w, h, c)).collect();
    (top, cells, kept)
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
        eprintln!("{}", super::super::run::write_gif(path, a)?);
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
    for (name, img) in super::super::figures::planner_figures(known, cells, &settings, px) {
        crate::output::write_png(&dir.join(name), &img)?;
    }
    Ok(())
}
