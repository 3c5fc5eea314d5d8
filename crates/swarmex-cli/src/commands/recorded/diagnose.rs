//! `swarmex diagnose`: why exploration stops on the recorded map.

use super::{MapFlags, Source};
use crate::input::bad;
use anyhow::Result;
use swarmex_bag::diagnose::{self, Assumptions, WhyNot};
use swarmex_bag::follow;
use swarmex_ros::frames::Pose2;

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
