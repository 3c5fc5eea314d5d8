//! `swarmex plan`: one planning moment from a JSON snapshot, for debugging and cross-checking.

use crate::input::{apply_flag, bad, load_map, read_text, ConfigArgs, MapArgs};
use anyhow::Result;
use serde::Serialize;
use std::path::{Path, PathBuf};
use swarmex_grid::{Grid, Knowledge};
use swarmex_maps::MapCell;
use swarmex_sim::snapshot::Snapshot;

#[derive(clap::Args)]
pub struct Args {
    /// The snapshot: {"rows": ["#####", "#.?.#", ...], "robots": [[x, y], ...]} with '#' obstacle,
    /// '.' known free, '?' unknown; `-` reads it from standard input.
    #[arg(
        value_name = "SNAPSHOT.json",
        required_unless_present = "map",
        conflicts_with = "map"
    )]
    snapshot: Option<PathBuf>,
    /// Instead of a snapshot: a map file as the robots' knowledge, its unknown cells (ROS -1, ASCII
    /// '?') unknown, the rest known; with the robots given by --robot.
    #[arg(long, value_name = "FILE", requires = "robot")]
    map: Option<PathBuf>,
    /// A robot's cell on --map, as X,Y (repeat for each robot).
    #[arg(long, value_name = "X,Y")]
    robot: Vec<String>,
    #[command(flatten)]
    resample: MapArgs,
    /// What a robot with no candidate does.
    #[arg(long)]
    criterion: Option<String>,
    /// Which candidate the planner takes.
    #[arg(long)]
    selection: Option<String>,
    /// How the Tang-Jarvis planner finds each cell's nearest robots: one two-label sweep for the team,
    /// or one Self-Map per robot (the reference; same results, slower).
    #[arg(long)]
    kernel: Option<String>,
    #[command(flatten)]
    config: ConfigArgs,
}

#[derive(Serialize)]
struct RobotPlan {
    target: Option<[usize; 2]>,
    next: [usize; 2],
    fallback: bool,
}

#[derive(Serialize)]
struct PlanJson {
    robots: Vec<RobotPlan>,
}

pub fn run(args: Args) -> Result<()> {
    let mut config = args.config.load()?;
    apply_flag(&mut config, "criterion", "criterion", args.criterion)?;
    apply_flag(&mut config, "selection", "selection", args.selection)?;
    apply_flag(&mut config, "kernel", "kernel", args.kernel)?;
    let (known, positions, resolution) = match &args.snapshot {
        Some(path) => {
            let text = if path.as_os_str() == "-" {
                let mut text = String::new();
                std::io::Read::read_to_string(&mut std::io::stdin(), &mut text).map_err(|e| {
                    bad(format!("cannot read the snapshot from standard input: {e}"))
                })?;
                text
            } else {
                read_text(path, "snapshot")?
            };
            let snapshot: Snapshot = serde_json::from_str(&text)
                .map_err(|e| bad(format!("snapshot {}: {e}", path.display())))?;
            let (known, positions) = snapshot
                .to_map()
                .map_err(|e| bad(format!("snapshot {}: {e}", path.display())))?;
            (known, positions, None)
        }
        None => {
            args.resample.apply(&mut config, args.map.as_deref())?;
            knowledge_from_map(&config, &args.robot)?
        }
    };
    let config = config
        .resolve(known.len(), resolution)
        .map_err(|e| bad(format!("map {}: {e}", config.map)))?;
    let plans = swarmex_lab::plan_once(&config, &known, &positions);
    let xy = |c: usize| {
        let (x, y) = known.xy(c);
        [x, y]
    };
    let doc = PlanJson {
        robots: plans
            .iter()
            .zip(&positions)
            .map(|(plan, &pos)| RobotPlan {
                target: plan.target.map(xy),
                next: xy(plan.next(pos)),
                fallback: plan.fallback,
            })
            .collect(),
    };
    println!("{}", serde_json::to_string(&doc)?);
    Ok(())
}

/// The knowledge a map file stands for (its unknown cells unknown, the rest known) and the robots'
/// cells, each given as `X,Y` on a free cell.
fn knowledge_from_map(
    config: &swarmex_sim::Config,
    robots: &[String],
) -> Result<(Grid<Knowledge>, Vec<usize>, Option<f64>)> {
    let loaded = load_map(config, Path::new(""))?;
    let known = loaded.map.cells.map(|c| match c {
        MapCell::Free => Knowledge::Free,
        MapCell::Obstacle => Knowledge::Obstacle,
        MapCell::Unknown => Knowledge::Unknown,
    });
    let mut positions = Vec::new();
    for r in robots {
        let parsed = r
            .split_once(',')
            .and_then(|(x, y)| Some((x.trim().parse().ok()?, y.trim().parse().ok()?)));
        let Some((x, y)) = parsed else {
            return Err(bad(format!("--robot {r}: expected X,Y, two whole numbers")));
        };
        let at = known
            .checked_index(x, y)
            .filter(|&i| known[i] == Knowledge::Free)
            .ok_or_else(|| {
                bad(format!(
                    "--robot {r}: expected a known free cell of the {} x {} map",
                    known.width(),
                    known.height()
                ))
            })?;
        if positions.contains(&at) {
            return Err(bad(format!("--robot {r}: two robots on one cell")));
        }
        positions.push(at);
    }
    Ok((known, positions, loaded.map.resolution))
}
