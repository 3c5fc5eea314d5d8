//! What RViz is shown: the frontiers, each robot's target and the blacklisted places, as one
//! `visualization_msgs/MarkerArray` on `explore/frontiers`.

use crate::msgs::{Color, Marker, MarkerArray, Point};

/// What RViz is shown: the frontier cells, each robot's target and the blacklisted places, in the
/// global frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Picture {
    /// A cell's size, metres.
    pub cell: f64,
    /// Centres of the unknown cells next to known free ones.
    pub frontiers: Vec<(f64, f64)>,
    /// Each robot's target, where it has one.
    pub targets: Vec<(usize, (f64, f64))>,
    /// Blacklisted places: centre and radius.
    pub blacklist: Vec<(f64, f64, f64)>,
}

/// The colour of robot `i`'s target (a few distinct hues, repeating).
fn robot_color(i: usize) -> Color {
    const HUES: [(f32, f32, f32); 6] = [
        (0.90, 0.16, 0.16),
        (0.16, 0.47, 0.90),
        (0.16, 0.70, 0.30),
        (0.95, 0.60, 0.10),
        (0.60, 0.25, 0.80),
        (0.10, 0.70, 0.75),
    ];
    let (r, g, b) = HUES[i % HUES.len()];
    Color { r, g, b, a: 1.0 }
}

/// The markers of a picture: namespace `frontiers` (a cube list of the frontier cells), `targets` (a
/// sphere a robot, in its colour) and `blacklist` (a cylinder a place), after a `DELETEALL` so that
/// what is gone disappears.
pub fn markers(picture: &Picture, frame: &str) -> MarkerArray {
    let point = |(x, y): (f64, f64)| Point { x, y, z: 0.0 };
    let mut clear = Marker::new(frame, "", 0, Marker::CUBE_LIST, 1.0, robot_color(0));
    clear.action = Marker::DELETE_ALL;
    let mut frontiers = Marker::new(
        frame,
        "frontiers",
        0,
        Marker::CUBE_LIST,
        picture.cell,
        Color {
            r: 0.1,
            g: 0.4,
            b: 1.0,
            a: 0.8,
        },
    );
    frontiers.points = picture.frontiers.iter().map(|&p| point(p)).collect();
    let mut markers = vec![clear, frontiers];
    for (k, &(robot, at)) in picture.targets.iter().enumerate() {
        let mut m = Marker::new(
            frame,
            "targets",
            k as i32,
            Marker::SPHERE,
            (picture.cell * 4.0).max(0.2),
            robot_color(robot),
        );
        m.pose.position = point(at);
        markers.push(m);
    }
    for (k, &(x, y, radius)) in picture.blacklist.iter().enumerate() {
        let mut m = Marker::new(
            frame,
            "blacklist",
            k as i32,
            Marker::CYLINDER,
            radius * 2.0,
            Color {
                r: 0.1,
                g: 0.1,
                b: 0.1,
                a: 0.5,
            },
        );
        m.scale.z = 0.05;
        m.pose.position = point((x, y));
        markers.push(m);
    }
    MarkerArray { markers }
}
