//! What the simulated team publishes: TF, the maps (whole and as updates), and on request malformed
//! messages beside them.

use super::{pose_of, Served, TeamMaps, TeamSetup, TfTopics};
use crate::dds::{self, qos, DdsError};
use crate::frames::Pose2;
use crate::msgs::*;
use crate::occupancy::occupancy_of;
use ros2_client::builtin_interfaces::Time;
use ros2_client::Publisher;
use swarmex_grid::Knowledge;

/// A transform stamped now.
fn transform(parent: &str, child: &str, pose: Pose2) -> TransformStamped {
    TransformStamped::planar(parent, child, Time::now(), pose)
}

/// `map` (or `<ns>/map`) -> `<ns>/odom` once on `/tf_static` (or `/<ns>/tf`), `<ns>/odom` ->
/// `<ns>/base_link` every move.
pub(super) fn publish_tf(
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
        data: known.cells().iter().map(|&k| occupancy_of(k)).collect(),
    }
}

pub(super) fn publish_full(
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
pub(super) fn publish_updates(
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
                data.push(occupancy_of(known[y * known.width() + x]));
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
pub(super) struct BadInput {
    maps: Publisher<OccupancyGrid>,
    updates: Publisher<OccupancyGridUpdate>,
    tf: Publisher<TfMessage>,
}

impl BadInput {
    pub(super) fn new(node: &mut ros2_client::Node) -> Result<BadInput, DdsError> {
        Ok(BadInput {
            maps: dds::publisher(node, "/map", qos::map())?,
            updates: dds::publisher(node, "/map_updates", qos::stream())?,
            tf: dds::publisher(node, "/tf", qos::stream())?,
        })
    }

    pub(super) fn send(&self, setup: &TeamSetup) {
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
