//! A swarmex run written as a bag (`swarmex bag`): what a ROS team would have recorded of it, so that a
//! reproducer needs no robots. At step k (k x `step_seconds`): the map on `/map` (whole at the start and
//! every `full_every` steps, else an update of the rectangle that changed on `/map_updates`), each robot's
//! `robotN/odom` -> `robotN/base_link` on `/tf` and its `nav_msgs/Odometry` on `/robotN/odom`;
//! `map` -> `robotN/odom` once on `/tf_static`. Rows are flipped into ROS's order (row 0 at the origin).

use crate::{BagError, BagWriter};
use swarmex_grid::{Grid, Knowledge};
use swarmex_ros::frames::Pose2;
use swarmex_ros::msgs::*;
use swarmex_ros::occupancy::{flipped_cell, occupancy_of};
use swarmex_sim::Simulation;

/// How a run is written.
#[derive(Clone, Copy, Debug)]
pub struct RunBag {
    /// Seconds a step.
    pub step_seconds: f64,
    /// Metres a cell.
    pub resolution: f64,
    /// A whole map every this many steps (updates between).
    pub full_every: u64,
}

/// What was written.
#[derive(Clone, Copy, Debug, Default)]
pub struct Written {
    /// Steps.
    pub steps: u64,
    /// Messages.
    pub messages: u64,
}

/// A message time.
pub type Stamp = ros2_client::builtin_interfaces::Time;

/// Steps `sim` to its end, writing each step to `out`.
pub fn write_run(
    sim: &mut Simulation,
    out: &mut BagWriter,
    how: RunBag,
) -> Result<Written, BagError> {
    let mut written = Written::default();
    let (w, h) = (sim.world().known.width(), sim.world().known.height());
    let flip = |c: usize| flipped_cell(w, h, c);
    let robots = sim.world().positions.len();
    let names: Vec<String> = (1..=robots).map(|i| format!("robot{i}")).collect();
    let centre = |c: usize| {
        let f = flip(c);
        Pose2 {
            x: ((f % w) as f64 + 0.5) * how.resolution,
            y: ((f / w) as f64 + 0.5) * how.resolution,
            yaw: 0.0,
        }
    };
    let mut last: Option<Grid<Knowledge>> = None;
    loop {
        let step = sim.world().steps;
        let t_ns = (step as f64 * how.step_seconds * 1e9).round() as u64;
        let stamp = Stamp::from_nanos(t_ns as i64);
        let world = sim.world();
        if step == 0 {
            let statics = names
                .iter()
                .map(|ns| {
                    TransformStamped::planar("map", &format!("{ns}/odom"), stamp, Pose2::IDENTITY)
                })
                .collect();
            out.write(
                "/tf_static",
                t_ns,
                &TfMessage {
                    transforms: statics,
                },
            )?;
            written.messages += 1;
        }
        let poses: Vec<Pose2> = world.positions.iter().map(|&c| centre(c)).collect();
        let tf = names
            .iter()
            .zip(&poses)
            .map(|(ns, &p)| {
                TransformStamped::planar(
                    &format!("{ns}/odom"),
                    &format!("{ns}/base_link"),
                    stamp,
                    p,
                )
            })
            .collect();
        out.write("/tf", t_ns, &TfMessage { transforms: tf })?;
        for (ns, &p) in names.iter().zip(&poses) {
            let odom = Odometry {
                header: Header {
                    stamp,
                    frame_id: format!("{ns}/odom"),
                },
                child_frame_id: format!("{ns}/base_link"),
                pose: PoseWithCovariance {
                    pose: Pose {
                        position: Point {
                            x: p.x,
                            y: p.y,
                            z: 0.0,
                        },
                        orientation: Quaternion::from_yaw(0.0),
                    },
                    covariance: Covariance::default(),
                },
                twist: TwistWithCovariance {
                    twist: Twist::default(),
                    covariance: Covariance::default(),
                },
            };
            out.write(&format!("/{ns}/odom"), t_ns, &odom)?;
        }
        written.messages += 1 + robots as u64;
        let known = &world.known;
        let mut rows = vec![0i8; w * h];
        for c in 0..known.len() {
            rows[flip(c)] = occupancy_of(known[c]);
        }
        let whole = last.is_none() || step.is_multiple_of(how.full_every.max(1));
        if whole {
            out.write(
                "/map",
                t_ns,
                &OccupancyGrid::at_origin("map", stamp, how.resolution, w, h, rows),
            )?;
            written.messages += 1;
        } else if let Some(before) = &last {
            let changed: Vec<usize> = (0..known.len())
                .filter(|&c| known[c] != before[c])
                .map(flip)
                .collect();
            let (x0, x1) = changed
                .iter()
                .map(|c| c % w)
                .fold((w, 0), |(a, b), x| (a.min(x), b.max(x)));
            let (y0, y1) = changed
                .iter()
                .map(|c| c / w)
                .fold((h, 0), |(a, b), y| (a.min(y), b.max(y)));
            // An update every step, empty when nothing changed, so that every step is a moment.
            let (x0, y0, uw, uh) = if changed.is_empty() {
                (0, 0, 0, 0)
            } else {
                (x0, y0, x1 - x0 + 1, y1 - y0 + 1)
            };
            let mut data = Vec::with_capacity(uw * uh);
            for y in y0..y0 + uh {
                data.extend_from_slice(&rows[y * w + x0..y * w + x0 + uw]);
            }
            out.write(
                "/map_updates",
                t_ns,
                &OccupancyGridUpdate {
                    header: Header {
                        stamp,
                        frame_id: "map".into(),
                    },
                    x: x0 as i32,
                    y: y0 as i32,
                    width: uw as u32,
                    height: uh as u32,
                    data,
                },
            )?;
            written.messages += 1;
        }
        last = Some(known.clone());
        written.steps = step;
        if sim.end().is_some() {
            break;
        }
        sim.step();
    }
    Ok(written)
}
