//! The Tang-Jarvis planner on hand-made snapshots, and against a literal reading of SPEC 5.

use proptest::prelude::*;
use proptest::strategy::Strategy as PropStrategy;
use swarmex_grid::{Corners, Grid, Knowledge};
use swarmex_sim::snapshot::Snapshot;
use swarmex_sim::{
    Criterion, Kernel, Plan, Selection, Strategy, TangJarvis, TangJarvisConfig, TeamView,
};

fn params(criterion: Criterion, selection: Selection) -> TangJarvisConfig {
    TangJarvisConfig {
        criterion,
        selection,
        tie_epsilon: 1e-9,
        kernel: Kernel::TwoLabel,
    }
}

/// Plans one moment drawn as rows of `#`, `.`, `?` and robot letters (`A` is robot 0, `B` robot 1, ...,
/// each on a known free cell) and returns, per robot, (target, next, fallback) as coordinates.
fn plan(rows: &[&str], p: TangJarvisConfig) -> Vec<(Option<[usize; 2]>, [usize; 2], bool)> {
    let mut robots: Vec<(char, [i64; 2])> = Vec::new();
    for (y, row) in rows.iter().enumerate() {
        for (x, ch) in row.chars().enumerate() {
            if ch.is_ascii_uppercase() {
                robots.push((ch, [x as i64, y as i64]));
            }
        }
    }
    robots.sort();
    let snapshot = Snapshot {
        rows: rows
            .iter()
            .map(|r| {
                r.chars()
                    .map(|c| if c.is_ascii_uppercase() { '.' } else { c })
                    .collect()
            })
            .collect(),
        robots: robots.iter().map(|r| r.1).collect(),
    };
    let (known, positions) = snapshot.to_map().unwrap();
    let plans = plan_map(&known, &positions, p);
    let reference_kernel = TangJarvisConfig {
        kernel: Kernel::PerRobot,
        ..p
    };
    assert_eq!(
        plans,
        plan_map(&known, &positions, reference_kernel),
        "the kernels disagree"
    );
    let xy = |c: usize| {
        let (x, y) = known.xy(c);
        [x, y]
    };
    plans
        .iter()
        .zip(&positions)
        .map(|(plan, &pos)| (plan.target.map(xy), xy(plan.next(pos)), plan.fallback))
        .collect()
}

fn plan_map(known: &Grid<Knowledge>, positions: &[usize], p: TangJarvisConfig) -> Vec<Plan> {
    plan_team(known, positions, positions.len(), p)
}

const PAPER: (Criterion, Selection) = (Criterion::Energy, Selection::MaxGap);

#[test]
fn lone_robot_takes_the_nearest_unknown_cell() {
    let rows = ["#########", "#?...A.?#", "#########"];
    let got = plan(&rows, params(PAPER.0, PAPER.1));
    // Every cell is the lone robot's (O = +infinity): the tie goes to the smallest S.
    assert_eq!(got, vec![(Some([7, 1]), [6, 1], false)]);
    // With the unknown cells at equal distance, the smaller index wins.
    let rows = ["#######", "#?.A.?#", "#######"];
    assert_eq!(
        plan(&rows, params(PAPER.0, PAPER.1)),
        vec![(Some([1, 1]), [2, 1], false)]
    );
}

#[test]
fn two_robots_in_a_corridor_head_opposite_ways() {
    let rows = [
        "##############",
        "#???......???#",
        "#???..AB..???#",
        "#???......???#",
        "##############",
    ];
    for selection in [Selection::MaxGap, Selection::NearestOwn] {
        let got = plan(&rows, params(Criterion::Energy, selection));
        let (a, b) = (got[0], got[1]);
        assert!(a.0.unwrap()[0] <= 3 && b.0.unwrap()[0] >= 10, "{got:?}");
        assert_eq!(a.1[0], 5, "A steps left: {got:?}");
        assert_eq!(b.1[0], 8, "B steps right: {got:?}");
    }
}

#[test]
fn a_cell_only_i_can_reach_counts_as_mine() {
    // A stands between (1,1) and B, so B cannot reach (1,1): O_A is +infinity there, which ranks above the
    // nearer (6,1) where A's gap is finite.
    let rows = ["###########", "#?..A.?..B#", "###########"];
    let got = plan(&rows, params(Criterion::Energy, Selection::MaxGap));
    assert_eq!(got[0], (Some([1, 1]), [3, 1], false));
    // With nearest-own, A takes its nearest candidate instead.
    let got = plan(&rows, params(Criterion::Energy, Selection::NearestOwn));
    assert_eq!(got[0], (Some([6, 1]), [5, 1], false));
}

#[test]
fn energy_stays_and_time_moves_when_nothing_qualifies() {
    // B can reach only (6,1), and A is nearer to it: B has no candidate.
    let rows = ["###########", "#?..A.?..B#", "###########"];
    let energy = plan(&rows, params(Criterion::Energy, Selection::MaxGap));
    assert_eq!(energy[1], (None, [9, 1], true));
    let time = plan(&rows, params(Criterion::Time, Selection::MaxGap));
    assert_eq!(time[1], (Some([6, 1]), [8, 1], true));
    // No reachable unknown at all: stay under either criterion.
    let closed = ["#####", "#.A.#", "#####"];
    for criterion in [Criterion::Energy, Criterion::Time] {
        let got = plan(&closed, params(criterion, Selection::MaxGap));
        assert_eq!(got, vec![(None, [2, 1], true)]);
    }
}

#[test]
fn tied_robots_share_a_candidate() {
    let rows = ["#######", "#A.?.B#", "#######"];
    let got = plan(&rows, params(PAPER.0, PAPER.1));
    assert_eq!(
        got,
        vec![(Some([3, 1]), [2, 1], false), (Some([3, 1]), [4, 1], false)]
    );
}

#[test]
fn paths_go_round_known_walls_and_never_cut_corners() {
    let rows = ["######", "#A#??#", "#...?#", "######"];
    let got = plan(&rows, params(PAPER.0, PAPER.1));
    // (1,1) -> (2,2) would cut the corner of (2,1); the only way is down first.
    assert_eq!(got[0].1, [1, 2]);
}

// ---- Against SPEC 5 read literally (`swarmex_sim::audit::reference`, which `check = true` uses). ----

fn reference(
    known: &Grid<Knowledge>,
    positions: &[usize],
    p: TangJarvisConfig,
) -> Vec<(Option<usize>, usize, bool)> {
    swarmex_sim::audit::reference::reference_plans(known, positions, &p, Corners::Round)
        .into_iter()
        .map(|r| (r.target, r.next, r.fallback))
        .collect()
}

/// The planner's parameters a property test drew: the criterion, the selection, narrow or wide ties.
fn drawn(time: bool, nearest: bool, wide_ties: bool, kernel: Kernel) -> TangJarvisConfig {
    TangJarvisConfig {
        criterion: if time {
            Criterion::Time
        } else {
            Criterion::Energy
        },
        selection: if nearest {
            Selection::NearestOwn
        } else {
            Selection::MaxGap
        },
        tie_epsilon: if wide_ties { 0.5 } else { 1e-9 },
        kernel,
    }
}

fn snapshot_strategy() -> impl PropStrategy<Value = (Grid<Knowledge>, Vec<usize>)> {
    snapshots(2..14, 1..6, 20..21, 40..41)
}

/// Maps with sides in `sides`, up to `robots` robots (on known free cells), and shares of obstacles and
/// unknown cells (percent) drawn from `walls` and `unknown` for each map.
fn snapshots(
    sides: std::ops::Range<usize>,
    robots: std::ops::Range<usize>,
    walls: std::ops::Range<u8>,
    unknown: std::ops::Range<u8>,
) -> impl PropStrategy<Value = (Grid<Knowledge>, Vec<usize>)> {
    (sides.clone(), sides, robots, walls, unknown).prop_flat_map(|(w, h, n, walls, unknown)| {
        (
            proptest::collection::vec(0u8..100, w * h),
            proptest::collection::vec(any::<proptest::sample::Index>(), n),
        )
            .prop_map(move |(rolls, picks)| {
                let cells = rolls
                    .iter()
                    .map(|&r| match r {
                        r if r < walls => Knowledge::Obstacle,
                        r if r < walls + unknown => Knowledge::Unknown,
                        _ => Knowledge::Free,
                    })
                    .collect();
                let mut grid = Grid::from_vec(w, h, cells).unwrap();
                let mut robots = Vec::new();
                for p in picks {
                    let c = p.index(grid.len());
                    if !robots.contains(&c) {
                        grid[c] = Knowledge::Free;
                        robots.push(c);
                    }
                }
                (grid, robots)
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn matches_the_literal_definition(
        (known, robots) in snapshot_strategy(),
        time in any::<bool>(),
        nearest in any::<bool>(),
        wide_ties in any::<bool>(),
        per_robot in any::<bool>(),
    ) {
        let kernel = if per_robot { Kernel::PerRobot } else { Kernel::TwoLabel };
        let p = drawn(time, nearest, wide_ties, kernel);
        let expected = reference(&known, &robots, p);
        let got: Vec<_> = plan_map(&known, &robots, p)
            .iter()
            .zip(&robots)
            .map(|(plan, &pos)| (plan.target, plan.next(pos), plan.fallback))
            .collect();
        prop_assert_eq!(got, expected, "{:?} robots {:?}", known, robots);
    }
}

#[test]
fn large_teams_use_the_general_two_label_kernel_and_agree() {
    // 70 to 210 robots: beyond the bit-set kernel's 64, so the tie-list kernel plans, and must equal
    // the per-robot reference on every robot; every other map has no obstacle, so ties abound.
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for round in 0..8 {
        let team = 70 + 20 * round;
        let mut known = Grid::new(30, 30, Knowledge::Unknown);
        for c in known.cells_mut() {
            let r = rng.random_range(0..10);
            *c = if r < 2 && round % 2 == 0 {
                Knowledge::Obstacle
            } else if r < 6 {
                Knowledge::Free
            } else {
                Knowledge::Unknown
            };
        }
        let mut robots = Vec::new();
        while robots.len() < team {
            let c = rng.random_range(0..known.len());
            if !robots.contains(&c) {
                known[c] = Knowledge::Free;
                robots.push(c);
            }
        }
        for selection in [Selection::MaxGap, Selection::NearestOwn] {
            let p = params(Criterion::Time, selection);
            let reference = TangJarvisConfig {
                kernel: Kernel::PerRobot,
                ..p
            };
            assert_eq!(
                plan_map(&known, &robots, p),
                plan_map(&known, &robots, reference)
            );
        }
    }
}

/// Plans the first `team` robots among the others, robots without plans (as a group plans with its
/// records of robots it does not talk to): their plans.
fn plan_team(
    known: &Grid<Knowledge>,
    positions: &[usize],
    team: usize,
    p: TangJarvisConfig,
) -> Vec<Plan> {
    plan_on(known, positions, team, p, None).1
}

/// Plans the first `team` robots as [`plan_team`] does, or, given `open` sides, on a part of a map
/// through `plan_in_part`: whether the planner says the part was enough, and the plans.
fn plan_on(
    known: &Grid<Knowledge>,
    positions: &[usize],
    team: usize,
    p: TangJarvisConfig,
    open: Option<swarmex_sim::strategy::OpenSides>,
) -> (bool, Vec<Plan>) {
    let view = TeamView {
        known,
        positions,
        ids: &TeamView::identity(positions.len()),
        corners: Corners::Round,
        robots_share_cells: false,
        window: swarmex_sim::window::Window::whole(known.width(), known.height()),
        closed: None,
        own_sensing: None,
    };
    let mut plans = vec![Plan::default(); team];
    let mut rng = swarmex_sim::rng_for(0, swarmex_sim::Stream::Strategy);
    let mut planner = TangJarvis::new(p);
    let enough = match open {
        Some(open) => planner.plan_in_part(&view, &mut rng, &mut plans, open),
        None => {
            planner.plan(&view, &mut rng, &mut plans);
            true
        }
    };
    (enough, plans)
}

/// Maps up to 60 cells a side with their own shares of obstacles (0-30%) and unknown cells (1-60%),
/// so that a robot's waves stop anywhere from its first cells to the far side of the map.
fn wide_snapshot() -> impl PropStrategy<Value = (Grid<Knowledge>, Vec<usize>)> {
    snapshots(3..60, 2..7, 0..30, 1..60)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// A small team among others plans each robot with its own waves, which stop at its choice: they
    /// must choose as the per-robot kernel does and as SPEC 5 read literally does, path and all.
    #[test]
    fn a_small_team_among_others_plans_as_the_literal_definition(
        (known, robots) in wide_snapshot(),
        team in 1usize..4,
        time in any::<bool>(),
        nearest in any::<bool>(),
        wide_ties in any::<bool>(),
    ) {
        let p = drawn(time, nearest, wide_ties, Kernel::TwoLabel);
        prop_assume!(robots.len() >= 2);
        let team = team.min(robots.len() - 1);
        let got = plan_team(&known, &robots, team, p);
        let per_robot = TangJarvisConfig { kernel: Kernel::PerRobot, ..p };
        prop_assert_eq!(&got, &plan_team(&known, &robots, team, per_robot), "{:?} robots {:?}", known, robots);
        let literal = &reference(&known, &robots, p)[..team];
        let plans: Vec<_> = got.iter().zip(&robots).map(|(plan, &pos)| (plan.target, plan.next(pos), plan.fallback)).collect();
        prop_assert_eq!(&plans[..], literal);
    }
}

/// On a part of the map around the robots, a small team's plans are the whole map's whenever the
/// planner says the part was enough, and it says so often.
#[test]
fn plans_on_a_part_of_the_map_are_the_whole_maps_when_the_planner_says_so() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    use swarmex_sim::strategy::OpenSides;
    let mut runner = TestRunner::deterministic();
    let (mut enough, mut cases) = (0, 0);
    while cases < 400 {
        let (known, robots) = wide_snapshot().new_tree(&mut runner).unwrap().current();
        if robots.len() < 2 {
            continue;
        }
        cases += 1;
        let team = 1 + cases % 3.min(robots.len() - 1);
        let p = params(Criterion::Time, Selection::MaxGap);
        let whole = plan_team(&known, &robots, team, p);
        // The robots' rectangle, grown by a margin that varies with the case.
        let margin = cases % 12;
        let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
        for &r in &robots {
            let (x, y) = known.xy(r);
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
        }
        let (x0, y0) = (x0.saturating_sub(margin), y0.saturating_sub(margin));
        let x1 = (x1 + margin).min(known.width() - 1);
        let y1 = (y1 + margin).min(known.height() - 1);
        let (w, h) = (x1 - x0 + 1, y1 - y0 + 1);
        let part = Grid::from_vec(
            w,
            h,
            (0..w * h)
                .map(|i| known[known.index(x0 + i % w, y0 + i / w)])
                .collect(),
        )
        .unwrap();
        let local = |c: usize| {
            let (x, y) = known.xy(c);
            (y - y0) * w + (x - x0)
        };
        let global = |c: usize| known.index(x0 + c % w, y0 + c / w);
        let positions: Vec<usize> = robots.iter().map(|&r| local(r)).collect();
        let open = OpenSides {
            west: x0 > 0,
            north: y0 > 0,
            east: x1 < known.width() - 1,
            south: y1 < known.height() - 1,
        };
        let (in_part, mut plans) = plan_on(&part, &positions, team, p, Some(open));
        if in_part {
            enough += 1;
            for plan in &mut plans {
                plan.target = plan.target.map(global);
                plan.path.iter_mut().for_each(|c| *c = global(*c));
            }
            assert_eq!(
                plans, whole,
                "{known:?} robots {robots:?} part {x0},{y0} to {x1},{y1}"
            );
        }
    }
    assert!(
        enough > 50,
        "the part was enough in only {enough} of {cases} cases"
    );
}
