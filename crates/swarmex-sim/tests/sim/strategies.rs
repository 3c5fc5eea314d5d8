//! The competitor strategies: each explores every paper environment completely, and hand-made
//! snapshots check each one's rule.

use swarmex_grid::{Corners, Knowledge};
use swarmex_sim::envs::PaperEnv;
use swarmex_sim::snapshot::Snapshot;
use swarmex_sim::{rng_for, strategy, Config, Plan, Simulation, StrategyKind, Stream, TeamView};

const PLANNED: [&str; 5] = [
    "nearest-frontier",
    "minpos",
    "burgard",
    "hungarian",
    "voronoi-frontier",
];

fn config(kind: &str, robots: usize) -> Config {
    Config {
        strategy: StrategyKind::named(kind).unwrap(),
        robots,
        ..Config::default()
    }
}

#[test]
fn every_frontier_strategy_explores_every_paper_environment() {
    for kind in PLANNED {
        for env in PaperEnv::ALL {
            for robots in [1, 3, 8] {
                let mut sim = Simulation::new(env.shipped(), &config(kind, robots)).unwrap();
                let r = sim.run();
                assert!(
                    r.complete,
                    "{kind:?} on {env:?} with {robots}: {:?}",
                    r.reason
                );
            }
        }
    }
}

#[test]
fn random_walk_is_seeded_and_finishes_the_empty_room() {
    let c = config("random-walk", 8);
    let a = Simulation::new(PaperEnv::Empty.shipped(), &c)
        .unwrap()
        .run();
    let b = Simulation::new(PaperEnv::Empty.shipped(), &c)
        .unwrap()
        .run();
    assert_eq!(a, b);
    assert!(a.complete);
}

#[test]
fn potential_field_explores_open_rooms_and_is_caught_in_clutter() {
    // Documented in the module: the open rooms are explored completely, and the Random maps when the team
    // is large enough to push its members out of the minima behind the blocks (or the blocks small)...
    for (map, robots) in [
        ("empty", 1),
        ("empty", 3),
        ("empty", 8),
        ("random-2026", 3),
        ("random", 8),
    ] {
        let grid = swarmex_sim::envs::builtin(map).unwrap().grid();
        let c = config("potential-field", robots);
        let r = Simulation::new(grid.clone(), &c).unwrap().run();
        assert!(r.complete, "{map} with {robots}: {:?}", r.reason);
        let again = Simulation::new(grid, &c).unwrap().run();
        assert_eq!(r, again);
    }
    // ...but in the maze and the chambers the robots end in local minima, or circle, until max_steps.
    for env in [PaperEnv::Maze, PaperEnv::Chamber] {
        let mut c = config("potential-field", 3);
        c.schedule.max_steps = Some(5000);
        let r = Simulation::new(env.shipped(), &c).unwrap().run();
        assert!(!r.complete, "{env:?} explored: update the module's docs");
    }
}

/// Plans one moment of `rows` with robots at `robots` ([x, y]) and returns each robot's target [x, y].
fn targets(kind: &str, rows: &[&str], robots: &[[i64; 2]]) -> Vec<Option<[usize; 2]>> {
    let snapshot = Snapshot {
        rows: rows.iter().map(|r| r.to_string()).collect(),
        robots: robots.to_vec(),
    };
    let (known, positions) = snapshot.to_map().unwrap();
    let view = TeamView {
        known: &known,
        positions: &positions,
        ids: &TeamView::identity(positions.len()),
        corners: Corners::Round,
        robots_share_cells: false,
        window: swarmex_sim::window::Window::whole(known.width(), known.height()),
        closed: None,
        own_sensing: None,
    };
    let settings = config(kind, robots.len())
        .resolve(known.len(), None)
        .unwrap();
    let mut planner = strategy::from_config(&settings);
    let mut plans = vec![Plan::default(); positions.len()];
    planner.plan(&view, &mut rng_for(0, Stream::Strategy), &mut plans);
    for (plan, &p) in plans.iter().zip(&positions) {
        // Every path starts next to the robot and ends at the target.
        if let Some(t) = plan.target {
            assert_eq!(plan.path.last(), Some(&t));
            let (x, y) = known.xy(plan.next(p));
            let (px, py) = known.xy(p);
            assert!(x.abs_diff(px) <= 1 && y.abs_diff(py) <= 1);
            assert_ne!(known[plan.next(p)], Knowledge::Obstacle);
        }
    }
    plans
        .iter()
        .map(|p| p.target.map(|t| known.xy(t).into()))
        .collect()
}

/// A two-row corridor with a frontier at each end; both robots nearer the left one.
const CORRIDOR: [&str; 4] = [
    "##############",
    "#?..........?#",
    "#............#",
    "##############",
];

#[test]
fn nearest_frontier_sends_everyone_to_the_nearest() {
    let t = targets("nearest-frontier", &CORRIDOR, &[[3, 1], [5, 1]]);
    assert_eq!(t, vec![Some([2, 1]), Some([2, 1])]);
}

#[test]
fn minpos_sends_the_second_robot_where_it_ranks_first() {
    // Robot 1 is second at the left frontier (robot 0 is nearer) but first at the right one.
    let t = targets("minpos", &CORRIDOR, &[[3, 1], [5, 1]]);
    assert_eq!(t, vec![Some([2, 1]), Some([11, 1])]);
}

#[test]
fn burgard_splits_two_robots_between_two_nearby_frontiers() {
    // Two frontier cells four cells apart, both nearer the robots at the left: without the utility
    // reduction both robots would take the left frontier.
    let rows = ["###########", "#?...?....#", "#.........#", "###########"];
    let t = targets("burgard", &rows, &[[2, 2], [3, 2]]);
    let nearest = targets("nearest-frontier", &rows, &[[2, 2], [3, 2]]);
    assert_eq!(
        nearest[0], nearest[1],
        "uncoordinated, both go to one frontier"
    );
    assert_ne!(t[0], t[1], "{t:?}");
    assert!(t.iter().all(Option::is_some));
}

#[test]
fn hungarian_minimises_the_total_path() {
    // Frontiers at both ends of a two-row room. Robot 1 (x=4) is nearest the left one, robot 0 (x=6)
    // too: both would go left uncoordinated. Robot 0 left and robot 1 right costs 4.4 + 8.4; robot 0
    // right and robot 1 left costs 6.4 + 2.4, the optimum.
    let rows = [
        "###############",
        "#?...........?#",
        "#.............#",
        "###############",
    ];
    let robots = [[6, 2], [4, 2]];
    let nearest = targets("nearest-frontier", &rows, &robots);
    assert!(
        nearest.iter().all(|t| t.is_some_and(|[x, _]| x < 7)),
        "{nearest:?}"
    );
    let t = targets("hungarian", &rows, &robots);
    assert!(t[0].is_some_and(|[x, _]| x > 7), "{t:?}");
    assert!(t[1].is_some_and(|[x, _]| x < 7), "{t:?}");
}

#[test]
fn voronoi_frontier_waits_without_a_frontier_in_its_region() {
    // Robot 1 sits between robot 0 and the only frontier: robot 0's region has none, so it waits.
    let rows = ["##########", "#......?.#", "##########"];
    let t = targets("voronoi-frontier", &rows, &[[2, 1], [5, 1]]);
    assert_eq!(t, vec![None, Some([6, 1])]);
}
