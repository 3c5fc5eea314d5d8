//! `swarmex plan`: one planning moment from a JSON snapshot, for debugging and cross-checking.

use crate::input::{apply_flag, bad, read_text, ConfigArgs};
use anyhow::Result;
use serde::Serialize;
use std::path::PathBuf;
use swarmex_sim::snapshot::Snapshot;
use swarmex_sim::{rng_for, strategy, Plan, Stream, TeamView};

#[derive(clap::Args)]
pub struct Args {
    /// The snapshot: {"rows": ["#####", "#.?.#", ...], "robots": [[x, y], ...]} with '#' obstacle,
    /// '.' known free, '?' unknown.
    #[arg(value_name = "SNAPSHOT.json")]
    snapshot: PathBuf,
    /// What a robot with no candidate does [default: energy].
    #[arg(long, value_parser = ["energy", "time"])]
    criterion: Option<String>,
    /// Which candidate the planner takes [default: max-gap].
    #[arg(long, value_parser = ["max-gap", "nearest-own"])]
    selection: Option<String>,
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
    let text = read_text(&args.snapshot, "snapshot")?;
    let snapshot: Snapshot = serde_json::from_str(&text)
        .map_err(|e| bad(format!("snapshot {}: {e}", args.snapshot.display())))?;
    let (known, positions) = snapshot
        .to_map()
        .map_err(|e| bad(format!("snapshot {}: {e}", args.snapshot.display())))?;
    let view = TeamView {
        known: &known,
        positions: &positions,
        corner_cutting: config.corner_cutting,
    };
    let mut planner = strategy::from_config(&config);
    let mut plans = vec![Plan::default(); positions.len()];
    planner.plan(
        &view,
        &mut rng_for(config.seed, Stream::Strategy),
        &mut plans,
    );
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
