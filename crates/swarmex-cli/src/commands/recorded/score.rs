//! `swarmex score`: a recorded run against its ground truth.

use super::{MapFlags, Source};
use crate::input::bad;
use anyhow::Result;
use std::path::PathBuf;
use swarmex_bag::score::{Scorer, Truth};
use swarmex_bag::{follow, Event};

use swarmex_ros::frames::Pose2;
use swarmex_ros::occupancy::{flipped_rows, Placement};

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
    let cells = flipped_rows(&truth_top);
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
