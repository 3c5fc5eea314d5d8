//! Frames as TF gives them (REP 105): a tree of transforms, each the latest the coordinator has heard
//! of a child in its parent, and the planar pose of one frame in another found by walking it.

use crate::msgs::{Header, Point, Quaternion, Transform, TransformStamped};
use ros2_client::builtin_interfaces::Time;
use std::collections::HashMap;
use thiserror::Error;

/// A pose in the plane: metres and radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose2 {
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
    /// Heading, radians from the x axis.
    pub yaw: f64,
}

impl Pose2 {
    /// The pose at the origin, facing x.
    pub const IDENTITY: Pose2 = Pose2 {
        x: 0.0,
        y: 0.0,
        yaw: 0.0,
    };

    /// `other` (a pose in this pose's frame) in the frame this pose is in.
    pub fn compose(&self, other: &Pose2) -> Pose2 {
        let (s, c) = self.yaw.sin_cos();
        Pose2 {
            x: self.x + c * other.x - s * other.y,
            y: self.y + s * other.x + c * other.y,
            yaw: self.yaw + other.yaw,
        }
    }

    /// The pose that composed with this one gives the identity.
    pub fn inverse(&self) -> Pose2 {
        let (s, c) = self.yaw.sin_cos();
        Pose2 {
            x: -(c * self.x + s * self.y),
            y: s * self.x - c * self.y,
            yaw: -self.yaw,
        }
    }

    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.yaw.is_finite()
    }

    /// Parses `X,Y` or `X,Y,YAW` (metres, radians).
    pub fn parse(text: &str) -> Option<Pose2> {
        let parts: Vec<f64> = text
            .split(',')
            .map(|p| p.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .ok()?;
        let pose = match parts[..] {
            [x, y] => Pose2 { x, y, yaw: 0.0 },
            [x, y, yaw] => Pose2 { x, y, yaw },
            _ => return None,
        };
        pose.is_finite().then_some(pose)
    }
}

impl TransformStamped {
    /// The planar pose `pose` of `child` in `parent`, stamped `stamp`.
    pub fn planar(parent: &str, child: &str, stamp: Time, pose: Pose2) -> TransformStamped {
        TransformStamped {
            header: Header {
                stamp,
                frame_id: parent.into(),
            },
            child_frame_id: child.into(),
            transform: Transform {
                translation: Point {
                    x: pose.x,
                    y: pose.y,
                    z: 0.0,
                },
                rotation: Quaternion::from_yaw(pose.yaw),
            },
        }
    }
}

/// Why a frame's pose cannot be had.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum FrameError {
    /// No transform has `frame` as its child, and it is not the frame asked for.
    #[error("no transform reaches {frame} (the chain from {from} stops there, short of {to})")]
    Unconnected {
        /// Where the chain stopped.
        frame: String,
        /// Where it started.
        from: String,
        /// Where it was going.
        to: String,
    },
    /// The chain of parents comes back to a frame it passed.
    #[error("the transforms from {from} loop back to {frame}")]
    Loop {
        /// Where it started.
        from: String,
        /// The frame met twice.
        frame: String,
    },
}

/// Why a transform was not taken.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum TransformRejected {
    /// A number in it is NaN or infinite.
    #[error("transform {parent} -> {child} holds a number that is not finite")]
    NotFinite {
        /// The parent frame.
        parent: String,
        /// The child frame.
        child: String,
    },
    /// A frame with no name, or its own parent.
    #[error("transform {parent:?} -> {child:?}: expected two different, named frames")]
    BadFrames {
        /// The parent frame.
        parent: String,
        /// The child frame.
        child: String,
    },
    /// Older than the transform already held for the child.
    #[error("transform {parent} -> {child} is older than the one held; kept the newer")]
    OutOfOrder {
        /// The parent frame.
        parent: String,
        /// The child frame.
        child: String,
    },
}

#[derive(Clone, Debug)]
struct Edge {
    parent: String,
    pose: Pose2,
    stamp: i64,
}

/// The frame tree: for every child frame, its latest transform in its parent.
#[derive(Clone, Debug, Default)]
pub struct FrameTree {
    edges: HashMap<String, Edge>,
}

/// A frame's name without the leading `/` that ROS 1 habits add.
pub fn frame_name(name: &str) -> &str {
    name.trim_start_matches('/')
}

impl FrameTree {
    /// Takes one transform. `prefix` names frames of a per-namespace `/<ns>/tf` topic that carry no
    /// prefix of their own (`base_link` published on `/robot1/tf` is `robot1/base_link`); `shared`, the
    /// global frame when there is one map for all (`map`), is never prefixed.
    pub fn insert(
        &mut self,
        transform: &TransformStamped,
        prefix: Option<&str>,
        shared: Option<&str>,
    ) -> Result<(), TransformRejected> {
        let name = |f: &str| {
            let f = frame_name(f);
            match prefix {
                Some(p) if Some(f) != shared && !f.starts_with(&format!("{p}/")) => {
                    format!("{p}/{f}")
                }
                _ => f.to_string(),
            }
        };
        let (parent, child) = (
            name(&transform.header.frame_id),
            name(&transform.child_frame_id),
        );
        if parent.is_empty() || child.is_empty() || parent == child {
            return Err(TransformRejected::BadFrames { parent, child });
        }
        let t = &transform.transform;
        let pose = Pose2 {
            x: t.translation.x,
            y: t.translation.y,
            yaw: t.rotation.yaw(),
        };
        let finite = [t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w]
            .iter()
            .all(|v| v.is_finite())
            && pose.is_finite()
            && t.translation.z.is_finite();
        if !finite {
            return Err(TransformRejected::NotFinite { parent, child });
        }
        let stamp = transform.header.stamp.to_nanos();
        if let Some(held) = self.edges.get(&child) {
            if held.parent == parent && stamp < held.stamp {
                return Err(TransformRejected::OutOfOrder { parent, child });
            }
        }
        self.edges.insert(
            child,
            Edge {
                parent,
                pose,
                stamp,
            },
        );
        Ok(())
    }

    /// Every frame that has a parent.
    pub fn frames(&self) -> impl Iterator<Item = &str> {
        self.edges.keys().map(String::as_str)
    }

    /// The pose of `frame` in `target`, walking from `frame` up its parents until `target`.
    pub fn pose_in(&self, frame: &str, target: &str) -> Result<Pose2, FrameError> {
        let mut pose = Pose2::IDENTITY;
        let mut at = frame.to_string();
        let mut passed = vec![at.clone()];
        while at != target {
            let Some(edge) = self.edges.get(&at) else {
                return Err(FrameError::Unconnected {
                    frame: at,
                    from: frame.into(),
                    to: target.into(),
                });
            };
            pose = edge.pose.compose(&pose);
            at = edge.parent.clone();
            if passed.contains(&at) {
                return Err(FrameError::Loop {
                    from: frame.into(),
                    frame: at,
                });
            }
            passed.push(at.clone());
        }
        Ok(pose)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msgs::{Header, Point, Quaternion, Transform};
    use ros2_client::builtin_interfaces::Time;

    fn tf(parent: &str, child: &str, x: f64, y: f64, yaw: f64, stamp: i64) -> TransformStamped {
        TransformStamped {
            header: Header {
                stamp: Time::from_nanos(stamp),
                frame_id: parent.into(),
            },
            child_frame_id: child.into(),
            transform: Transform {
                translation: Point { x, y, z: 0.0 },
                rotation: Quaternion::from_yaw(yaw),
            },
        }
    }

    fn close(a: Pose2, b: Pose2) -> bool {
        (a.x - b.x).abs() < 1e-9 && (a.y - b.y).abs() < 1e-9 && (a.yaw - b.yaw).abs() < 1e-9
    }

    #[test]
    fn chains_compose_map_odom_base_link() {
        let mut tree = FrameTree::default();
        let half = std::f64::consts::FRAC_PI_2;
        tree.insert(&tf("map", "r1/odom", 1.0, 2.0, half, 1), None, Some("map"))
            .unwrap();
        tree.insert(
            &tf("r1/odom", "r1/base_link", 3.0, 0.0, 0.0, 1),
            None,
            Some("map"),
        )
        .unwrap();
        let pose = tree.pose_in("r1/base_link", "map").unwrap();
        assert!(
            close(
                pose,
                Pose2 {
                    x: 1.0,
                    y: 5.0,
                    yaw: half
                }
            ),
            "{pose:?}"
        );
        let back = pose.compose(&pose.inverse());
        assert!(close(back, Pose2::IDENTITY));
    }

    #[test]
    fn per_namespace_topics_prefix_their_frames_but_not_the_map() {
        let mut tree = FrameTree::default();
        tree.insert(
            &tf("/map", "odom", 1.0, 0.0, 0.0, 1),
            Some("r2"),
            Some("map"),
        )
        .unwrap();
        tree.insert(
            &tf("odom", "base_link", 0.0, 1.0, 0.0, 1),
            Some("r2"),
            Some("map"),
        )
        .unwrap();
        let pose = tree.pose_in("r2/base_link", "map").unwrap();
        assert!(close(
            pose,
            Pose2 {
                x: 1.0,
                y: 1.0,
                yaw: 0.0
            }
        ));
        assert!(tree.pose_in("base_link", "map").is_err());
        // With a map a robot, its own `map` is prefixed too.
        let mut own = FrameTree::default();
        own.insert(&tf("map", "base_link", 2.0, 0.0, 0.0, 1), Some("r3"), None)
            .unwrap();
        assert_eq!(own.pose_in("r3/base_link", "r3/map").unwrap().x, 2.0);
    }

    #[test]
    fn loops_nan_and_old_transforms_are_refused_or_named() {
        let mut tree = FrameTree::default();
        tree.insert(&tf("a", "b", 0.0, 0.0, 0.0, 1), None, Some("map"))
            .unwrap();
        tree.insert(&tf("b", "a", 0.0, 0.0, 0.0, 1), None, Some("map"))
            .unwrap();
        assert!(matches!(
            tree.pose_in("a", "map"),
            Err(FrameError::Loop { .. })
        ));
        assert!(matches!(
            tree.insert(&tf("map", "c", f64::NAN, 0.0, 0.0, 1), None, Some("map")),
            Err(TransformRejected::NotFinite { .. })
        ));
        tree.insert(&tf("map", "d", 1.0, 0.0, 0.0, 5), None, Some("map"))
            .unwrap();
        assert!(matches!(
            tree.insert(&tf("map", "d", 2.0, 0.0, 0.0, 4), None, Some("map")),
            Err(TransformRejected::OutOfOrder { .. })
        ));
        assert_eq!(tree.pose_in("d", "map").unwrap().x, 1.0);
        assert!(matches!(
            tree.insert(&tf("e", "e", 0.0, 0.0, 0.0, 1), None, Some("map")),
            Err(TransformRejected::BadFrames { .. })
        ));
        assert!(matches!(
            tree.pose_in("nowhere", "map"),
            Err(FrameError::Unconnected { .. })
        ));
    }
}
