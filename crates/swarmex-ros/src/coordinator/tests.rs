use super::*;
use crate::msgs::{Header, MapMetaData, Point, Pose, Quaternion, Transform, TransformStamped};
use crate::params::{MapSource, Mode, Params};
use ros2_client::builtin_interfaces::Time;

/// An occupancy grid of ASCII rows (`#` 100, `.` 0, `?` -1), 1 m cells, origin (0, 0), row 0 first (at
/// the origin).
fn grid(rows: &[&str]) -> OccupancyGrid {
    let data = rows
        .iter()
        .flat_map(|r| r.chars())
        .map(|c| match c {
            '#' => 100,
            '.' => 0,
            _ => -1,
        })
        .collect();
    OccupancyGrid {
        header: Header::now("map"),
        info: MapMetaData {
            map_load_time: Time::now(),
            resolution: 1.0,
            width: rows[0].len() as u32,
            height: rows.len() as u32,
            origin: Pose {
                position: Point::default(),
                orientation: Quaternion::from_yaw(0.0),
            },
        },
        data,
    }
}

/// `/tf`: `map` -> `<ns>/base_link` at the centre of cell (x, y).
fn at(ns: &str, x: usize, y: usize) -> TfMessage {
    TfMessage {
        transforms: vec![TransformStamped {
            header: Header::now("map"),
            child_frame_id: format!("{ns}/base_link"),
            transform: Transform {
                translation: Point {
                    x: x as f64 + 0.5,
                    y: y as f64 + 0.5,
                    z: 0.0,
                },
                rotation: Quaternion::from_yaw(0.0),
            },
        }],
    }
}

const ROOM: [&str; 7] = [
    "##########",
    "#........#",
    "#........#",
    "#...??...#",
    "#........#",
    "#?.......#",
    "##########",
];

fn coordinator(robots: &[&str], mode: Mode) -> Coordinator {
    let mut params = Params::new(robots.iter().map(|r| r.to_string()).collect());
    params.mode = mode;
    params.reading.robot_radius = 0.0;
    params.planner_period = 1.0;
    params.progress_timeout = 10.0;
    let mut c = Coordinator::new(params, Config::default());
    c.keep_records();
    c
}

fn navigations(out: &[Command]) -> Vec<(usize, Pose2)> {
    out.iter()
        .filter_map(|c| match c {
            Command::Navigate { robot, pose } => Some((*robot, *pose)),
            _ => None,
        })
        .collect()
}

#[test]
fn every_robot_is_sent_to_its_strategy_target_from_one_snapshot() {
    let mut c = coordinator(&["a", "b"], Mode::Drive);
    c.on_map(None, &grid(&ROOM));
    c.on_tf(None, &at("a", 1, 1));
    c.on_tf(None, &at("b", 8, 4));
    let out = c.tick(0.0);
    let records = c.take_records();
    assert_eq!(records.len(), 1);
    let record = &records[0];
    assert_eq!(record.snapshot.robots, vec![[1, 1], [8, 4]]);
    assert_eq!(record.snapshot.rows[3], "#...??...#");
    // The same snapshot through `plan_once` gives the same targets, and each robot is sent to its
    // target's centre.
    let snapshot = swarmex_sim::snapshot::Snapshot {
        rows: record.snapshot.rows.clone(),
        robots: vec![[1, 1], [8, 4]],
    };
    let (known, positions) = snapshot.to_map().unwrap();
    let settings = Config::default().resolve(known.len(), Some(1.0)).unwrap();
    let plans = swarmex_lab::plan_once(&settings, &known, &positions);
    let sent = navigations(&out);
    for (robot, plan) in plans.iter().enumerate() {
        let (x, y) = known.xy(plan.target.expect("both robots have a target"));
        assert_eq!(record.targets[robot], Some([x, y]));
        let pose = sent.iter().find(|(r, _)| *r == robot).unwrap().1;
        assert_eq!((pose.x, pose.y), (x as f64 + 0.5, y as f64 + 0.5));
    }
    // Nothing changed: no new goals at the next planning.
    assert!(navigations(&c.tick(1.5)).is_empty());
    assert!(out
        .iter()
        .any(|c| matches!(c, Command::Show(p) if !p.frontiers.is_empty())));
}

#[test]
fn an_aborted_goal_is_blacklisted_for_its_robot() {
    let mut c = coordinator(&["a"], Mode::Drive);
    c.on_map(None, &grid(&ROOM));
    c.on_tf(None, &at("a", 1, 1));
    let first = navigations(&c.tick(0.0))[0].1;
    c.on_goal_end(0, GoalEnd::Aborted, 0.5);
    let out = c.tick(0.6);
    let second = navigations(&out)[0].1;
    assert!(
        (second.x - first.x).hypot(second.y - first.y) > 0.5,
        "{first:?} then {second:?}"
    );
    assert!(c
        .take_logs()
        .iter()
        .any(|l| l.contains("aborted: blacklisted")));
    assert!(out
        .iter()
        .any(|c| matches!(c, Command::Show(p) if p.blacklist.len() == 1)));
}

#[test]
fn a_robot_without_progress_is_cancelled_then_left_out() {
    let mut c = coordinator(&["a"], Mode::Drive);
    c.on_map(None, &grid(&ROOM));
    c.on_tf(None, &at("a", 1, 1));
    c.tick(0.0);
    // The robot stands still: each goal times out, is cancelled and blacklisted.
    let mut cancelled = 0;
    for t in 1..=30 {
        let out = c.tick(f64::from(t));
        cancelled += out
            .iter()
            .filter(|c| matches!(c, Command::Cancel { robot: 0 }))
            .count();
    }
    assert_eq!(cancelled, 2);
    assert!(c.robots()[0].unresponsive());
    let logs = c.take_logs();
    assert_eq!(
        logs.iter().filter(|l| l.contains("a: no progress")).count(),
        2,
        "{logs:?}"
    );
    assert!(
        logs.iter().any(|l| l.contains("planned without it")),
        "{logs:?}"
    );
    assert!(
        logs.iter().any(|l| l.contains("1 not answering")),
        "{logs:?}"
    );
    // Once it moves again it is planned again.
    c.take_records();
    c.on_tf(None, &at("a", 2, 2));
    c.tick(31.0);
    assert!(!c.robots()[0].unresponsive());
    // Planned again (a second snapshot, with its blacklist closed, when the first sends it back).
    let records = c.take_records();
    assert!(!records.is_empty());
    assert!(records.iter().all(|r| r.namespaces == ["a"]));
}

#[test]
fn pause_cancels_and_resume_plans_again() {
    let mut c = coordinator(&["a"], Mode::Drive);
    c.on_map(None, &grid(&ROOM));
    c.on_tf(None, &at("a", 1, 1));
    c.tick(0.0);
    let mut out = Vec::new();
    c.on_resume(false, &mut out);
    assert!(out.contains(&Command::Cancel { robot: 0 }));
    assert!(out.contains(&Command::Status("paused".into())));
    assert!(c.tick(5.0).is_empty());
    let mut out = Vec::new();
    c.on_resume(true, &mut out);
    assert_eq!(navigations(&c.tick(5.1)).len(), 1);
}

#[test]
fn a_boundary_keeps_targets_inside_it() {
    let mut c = coordinator(&["a"], Mode::Drive);
    c.on_map(None, &grid(&ROOM));
    c.on_tf(None, &at("a", 1, 4));
    // Only the left part of the room: the unknown cell (1, 5) is in it, the pair (4..5, 3) is not.
    let corner = |x: f32, y: f32| crate::msgs::Point32 { x, y, z: 0.0 };
    c.on_boundary(&PolygonStamped {
        header: Header::now("map"),
        points: vec![
            corner(0.0, 0.0),
            corner(3.0, 0.0),
            corner(3.0, 7.0),
            corner(0.0, 7.0),
        ],
    });
    let goal = navigations(&c.tick(0.0))[0].1;
    assert_eq!((goal.x, goal.y), (1.5, 5.5));
    // With (1, 5) known, nothing the robot may reach is left.
    let mut rows = ROOM;
    rows[5] = "#........#";
    c.on_map(None, &grid(&rows));
    let out = c.tick(2.0);
    let ended = c.ended().expect("ended").to_string();
    assert_eq!(ended, "explored: no frontier left within the boundary");
    assert!(out.contains(&Command::Status(format!("ended: {ended}"))));
}

#[test]
fn a_known_map_ends_exploration_and_sends_the_robots_home() {
    let mut c = coordinator(&["a"], Mode::Drive);
    c.params.return_to_init = true;
    c.on_map(None, &grid(&ROOM));
    c.on_tf(None, &at("a", 1, 1));
    c.tick(0.0);
    c.on_tf(None, &at("a", 5, 4));
    let known: Vec<String> = ROOM.iter().map(|r| r.replace('?', ".")).collect();
    let rows: Vec<&str> = known.iter().map(String::as_str).collect();
    c.on_map(None, &grid(&rows));
    let out = c.tick(2.0);
    assert_eq!(c.ended(), Some("explored: no frontier left"));
    let home = navigations(&out);
    assert_eq!(home.len(), 1);
    assert_eq!((home[0].1.x, home[0].1.y), (1.5, 1.5));
    assert!(c.robots()[0].goal.as_ref().unwrap().home);
}

#[test]
fn advise_mode_publishes_targets_and_never_cancels() {
    let mut c = coordinator(&["a"], Mode::Advise);
    c.on_map(None, &grid(&ROOM));
    c.on_tf(None, &at("a", 1, 1));
    let out = c.tick(0.0);
    assert!(out
        .iter()
        .any(|c| matches!(c, Command::Advise { robot: 0, .. })));
    assert!(navigations(&out).is_empty());
    // No progress is asked of an advised robot.
    let later = c.tick(100.0);
    assert!(!later.iter().any(|c| matches!(c, Command::Cancel { .. })));
}

#[test]
fn bad_maps_and_robots_without_poses_are_said_once_and_planned_around() {
    let mut c = coordinator(&["a", "ghost"], Mode::Drive);
    c.on_map(None, &grid(&ROOM));
    let mut bad = grid(&ROOM);
    bad.data.pop();
    c.on_map(None, &bad);
    c.on_map(None, &bad);
    c.on_tf(None, &at("a", 1, 1));
    for t in 0..8 {
        c.tick(t as f64);
    }
    let logs = c.take_logs();
    let said = |needle: &str| logs.iter().filter(|l| l.contains(needle)).count();
    assert_eq!(said("not taken: 10 x 7 cells but 69 values"), 1, "{logs:?}");
    assert_eq!(said("ghost: no pose"), 1, "{logs:?}");
    let last = c.take_records().pop().unwrap();
    assert_eq!(last.namespaces, vec!["a".to_string()]);
}

#[test]
fn per_robot_maps_merge_by_start_pose_and_place_the_robots() {
    let mut params = Params::new(vec!["a".into(), "b".into()]);
    params.reading.robot_radius = 0.0;
    // b's map frame starts 4 m to the right of a's.
    params.maps = MapSource::PerRobot(vec![
        Pose2::IDENTITY,
        Pose2 {
            x: 4.0,
            y: 0.0,
            yaw: 0.0,
        },
    ]);
    let mut c = Coordinator::new(params, Config::default());
    c.keep_records();
    c.on_map(Some(0), &grid(&["######", "#....?", "######"]));
    c.on_map(Some(1), &grid(&["######", "?....#", "######"]));
    // Each robot's own TF on `/<ns>/tf`: `map` (its own) -> `base_link`.
    let own = |x: f64| TfMessage {
        transforms: vec![TransformStamped {
            header: Header::now("map"),
            child_frame_id: "base_link".into(),
            transform: Transform {
                translation: Point { x, y: 1.5, z: 0.0 },
                rotation: Quaternion::from_yaw(0.0),
            },
        }],
    };
    c.on_tf(Some("a"), &own(1.5));
    c.on_tf(Some("b"), &own(4.5));
    c.tick(0.0);
    let record = c.take_records().pop().unwrap();
    assert_eq!(record.snapshot.rows[1], "#........#");
    assert_eq!(record.snapshot.robots, vec![[1, 1], [8, 1]]);
}
