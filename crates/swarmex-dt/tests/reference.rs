//! The bucket-queue DT must equal a plain binary-heap Dijkstra on random grids, sources and blocked cells.

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use swarmex_dt::{
    step_cost, Dist, DistanceTransform, Field, Mask, NearestBits, NearestLabels, NearestSets, Node,
};
use swarmex_grid::{step, Corners, Grid, Knowledge, Passable, NEIGHBOURS};

/// Textbook Dijkstra over the same move rule, written independently of the kernel.
fn dijkstra<T: Passable>(
    grid: &Grid<T>,
    sources: &[usize],
    blocked: &[usize],
    corners: Corners,
) -> Vec<Dist> {
    let mut dist = vec![Dist::UNREACHABLE; grid.len()];
    let mut heap = BinaryHeap::new();
    for &s in sources {
        dist[s] = Dist::ZERO;
        heap.push(Reverse((Dist::ZERO, s)));
    }
    while let Some(Reverse((d, c))) = heap.pop() {
        if d > dist[c] {
            continue;
        }
        for &(dx, dy) in &NEIGHBOURS {
            let Some(n) = step(grid, c, dx, dy, corners) else {
                continue;
            };
            if blocked.contains(&n) && !sources.contains(&n) {
                continue;
            }
            let nd = Dist(d.0 + step_cost(dx, dy));
            if nd < dist[n] {
                dist[n] = nd;
                heap.push(Reverse((nd, n)));
            }
        }
    }
    dist
}

/// Any of the three move rules: round corners, cut corners, or 4-connected.
fn corner_rule() -> impl Strategy<Value = Corners> {
    prop_oneof![
        Just(Corners::Round),
        Just(Corners::Cut),
        Just(Corners::NoDiagonals)
    ]
}

/// A breadth-first search over the four orthogonal neighbours, sharing nothing with the move rule of
/// the grid crate: the 4-connected reference (every step one cell).
fn four_connected_bfs<T: Passable>(
    grid: &Grid<T>,
    sources: &[usize],
    blocked: &[usize],
) -> Vec<Dist> {
    let (w, h) = (grid.width() as isize, grid.height() as isize);
    let mut dist = vec![Dist::UNREACHABLE; grid.len()];
    let mut queue = std::collections::VecDeque::new();
    for &s in sources {
        dist[s] = Dist::ZERO;
        queue.push_back(s);
    }
    while let Some(c) = queue.pop_front() {
        let (x, y) = ((c % grid.width()) as isize, (c / grid.width()) as isize);
        for (nx, ny) in [(x, y - 1), (x - 1, y), (x + 1, y), (x, y + 1)] {
            if nx < 0 || ny < 0 || nx >= w || ny >= h {
                continue;
            }
            let n = (ny * w + nx) as usize;
            if !grid[n].is_passable() || blocked.contains(&n) || dist[n].is_reachable() {
                continue;
            }
            dist[n] = Dist(dist[c].0 + swarmex_dt::UNIT);
            queue.push_back(n);
        }
    }
    dist
}

fn knowledge_grid() -> impl Strategy<Value = Grid<Knowledge>> {
    (1usize..24, 1usize..24, 0u32..60).prop_flat_map(|(w, h, wall_pct)| {
        proptest::collection::vec(0u32..100, w * h).prop_map(move |rolls| {
            let cells = rolls
                .iter()
                .map(|&r| {
                    if r < wall_pct {
                        Knowledge::Obstacle
                    } else if r % 3 == 0 {
                        Knowledge::Unknown
                    } else {
                        Knowledge::Free
                    }
                })
                .collect();
            Grid::from_vec(w, h, cells).unwrap()
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn equals_dijkstra(
        grid in knowledge_grid(),
        picks in proptest::collection::vec(any::<proptest::sample::Index>(), 1..6),
        blocks in proptest::collection::vec(any::<proptest::sample::Index>(), 0..8),
        corners in corner_rule(),
    ) {
        let sources: Vec<usize> = picks.iter().map(|p| p.index(grid.len())).collect();
        let blocked: Vec<usize> = blocks.iter().map(|p| p.index(grid.len())).collect();
        let mut dt = DistanceTransform::new();
        let mut out = Grid::new(1, 1, Dist::ZERO);
        // Run twice with the same transform to check that reused buffers leave no trace.
        dt.compute(&grid, &blocked, &sources, corners, &mut out);
        dt.compute(&grid, &sources, &blocked, corners, &mut out);
        let expected = dijkstra(&grid, &sources, &blocked, corners);
        prop_assert_eq!(out.cells(), &expected[..], "{:?}", grid);
    }

    /// With no diagonal moves the DT is a breadth-first search over the four orthogonal neighbours.
    #[test]
    fn four_connected_equals_a_breadth_first_search(
        grid in knowledge_grid(),
        picks in proptest::collection::vec(any::<proptest::sample::Index>(), 1..6),
        blocks in proptest::collection::vec(any::<proptest::sample::Index>(), 0..8),
    ) {
        let sources: Vec<usize> = picks.iter().map(|p| p.index(grid.len())).collect();
        let blocked: Vec<usize> = blocks
            .iter()
            .map(|p| p.index(grid.len()))
            .filter(|b| !sources.contains(b))
            .collect();
        let mut dt = DistanceTransform::new();
        let mut out = Grid::new(1, 1, Dist::ZERO);
        dt.compute(&grid, &sources, &blocked, Corners::NoDiagonals, &mut out);
        let expected = four_connected_bfs(&grid, &sources, &blocked);
        prop_assert_eq!(out.cells(), &expected[..], "{:?}", grid);
    }
}

#[test]
fn large_open_grid_matches_octile_distance() {
    // On an empty grid the geodesic distance is the octile distance: max - min orthogonal steps, min diagonals.
    let g = Grid::new(300, 200, Knowledge::Unknown);
    let mut dt = DistanceTransform::new();
    let mut out = g.same_size(Dist::ZERO);
    let src = g.index(17, 140);
    dt.compute(&g, &[src], &[], Corners::Round, &mut out);
    for i in 0..g.len() {
        let (x, y) = g.xy(i);
        let dx = x.abs_diff(17) as u64;
        let dy = y.abs_diff(140) as u64;
        assert_eq!(out[i], Dist::cells(dx.max(dy) - dx.min(dy), dx.min(dy)));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4))]

    /// On a grid too large for words with sixteen source bits, small teams take the words that
    /// number their sources; and both kernels, packed or not, still equal one DT per source.
    #[test]
    fn large_grids_give_the_same_labels(
        walls in proptest::collection::vec(any::<proptest::sample::Index>(), 6000),
        picks in proptest::collection::vec(any::<proptest::sample::Index>(), 2..40),
        corners in corner_rule(),
    ) {
        let mut grid = Grid::new(250, 250, Knowledge::Unknown);
        for w in &walls {
            let len = grid.len();
            grid[w.index(len)] = Knowledge::Obstacle;
        }
        let (mask, sources, per_source) = sources_and_fields(&grid, &picks, corners);
        check_bits_and_sets(&grid, &mask, &sources, &per_source)?;
    }
}

/// Checks both single-label-wave kernels, with and without packed words, on every cell against one DT
/// per source.
fn check_bits_and_sets(
    grid: &Grid<Knowledge>,
    mask: &Mask,
    sources: &[Node],
    per_source: &[Field],
) -> Result<(), TestCaseError> {
    for packing in [true, false] {
        let mut bits = NearestBits::new().packing(packing);
        bits.run(mask, sources);
        check_labels(&bits, grid, mask, per_source)?;
        let mut sets = NearestSets::new().packing(packing);
        sets.run(mask, sources);
        check_labels(&sets, grid, mask, per_source)?;
    }
    Ok(())
}

/// Checks a two-label kernel's labels on every cell against one DT per source.
fn check_labels(
    labels: &dyn NearestLabels,
    grid: &Grid<Knowledge>,
    mask: &Mask,
    per_source: &[Field],
) -> Result<(), TestCaseError> {
    let all: Vec<usize> = (0..grid.len()).collect();
    check_labels_at(labels, grid, mask, per_source, &all)
}

/// Checks a two-label kernel's labels on the cells `cells` against one DT per source.
fn check_labels_at(
    labels: &dyn NearestLabels,
    grid: &Grid<Knowledge>,
    mask: &Mask,
    per_source: &[Field],
    cells: &[usize],
) -> Result<(), TestCaseError> {
    for &i in cells {
        let p = mask.node(i);
        let mut all: Vec<(Dist, u32)> = per_source
            .iter()
            .enumerate()
            .map(|(j, d)| (d[p], j as u32))
            .collect();
        all.sort();
        let min = all[0].0;
        let (first, second) = (labels.first(p), labels.second(p));
        prop_assert_eq!(first.dist, min, "cell {} of {:?}", i, grid);
        let second_expected = all.get(1).map_or(Dist::UNREACHABLE, |x| x.0);
        prop_assert_eq!(second.dist, second_expected, "cell {}", i);
        if !min.is_reachable() {
            continue;
        }
        let mut nearest: Vec<u32> = all.iter().filter(|x| x.0 == min).map(|x| x.1).collect();
        nearest.sort();
        let mut got = vec![first.source];
        if second.dist == min {
            got.push(second.source);
        }
        labels.for_each_extra_tie(p, &mut |j| got.push(j));
        got.sort();
        prop_assert_eq!(&got, &nearest, "tied sources at cell {}", i);
        for &j in &nearest {
            prop_assert_eq!(labels.dist_from(p, j), min);
        }
    }
    Ok(())
}

/// Blocks the distinct cells `picks` name in a mask of `grid` (as robots are) and returns them with
/// one DT per source, every other source blocked: the reference every two-label kernel must equal.
fn sources_and_fields(
    grid: &Grid<Knowledge>,
    picks: &[proptest::sample::Index],
    corners: Corners,
) -> (Mask, Vec<Node>, Vec<Field>) {
    let mut mask = Mask::new();
    mask.build(grid, corners);
    let mut sources: Vec<Node> = Vec::new();
    for p in picks {
        let s = mask.block(p.index(grid.len()));
        if !sources.contains(&s) {
            sources.push(s);
        }
    }
    let mut dt = DistanceTransform::new();
    let per_source = sources
        .iter()
        .map(|&s| {
            let mut d = Field::new();
            dt.run(&mask, &[s], &mut d);
            d
        })
        .collect();
    (mask, sources, per_source)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Both two-label kernels must give what one DT per source (every other source blocked) gives.
    #[test]
    fn two_label_kernels_equal_one_dt_per_source(
        grid in knowledge_grid(),
        // Up to 16 sources the bit-set kernel packs distance and ties in one word; beyond, distance and
        // one source (and without packing, as on grids too large for one word, neither).
        picks in proptest::collection::vec(any::<proptest::sample::Index>(), 1..30),
        corners in corner_rule(),
        ties in any::<bool>(),
    ) {
        // Optionally an obstacle-free grid, where ties between sources are everywhere.
        let grid = if ties { grid.map(|_| Knowledge::Unknown) } else { grid };
        let (mask, sources, per_source) = sources_and_fields(&grid, &picks, corners);
        check_bits_and_sets(&grid, &mask, &sources, &per_source)?;
    }

    /// A wave that stops once it has covered a set of targets is exact on them and on every cell
    /// nearer than the farthest.
    #[test]
    fn covering_waves_are_exact_up_to_their_farthest_target(
        grid in knowledge_grid(),
        source in any::<proptest::sample::Index>(),
        targets in proptest::collection::vec(any::<proptest::sample::Index>(), 0..6),
        corners in corner_rule(),
    ) {
        let mut mask = Mask::new();
        mask.build(&grid, corners);
        let s = mask.node(source.index(grid.len()));
        let mut is_target = vec![false; grid.len()];
        for t in &targets {
            is_target[t.index(grid.len())] = true;
        }
        let count = is_target.iter().filter(|&&t| t).count();
        let mut dt = DistanceTransform::new();
        let mut full = Field::new();
        dt.run(&mask, &[s], &mut full);
        let mut part = Field::new();
        let target = |n| is_target[mask.cell(n)];
        let settled = dt.run_covering(&mask, &[s], &mut part, target, count);
        let reachable: Vec<usize> = (0..grid.len())
            .filter(|&c| is_target[c] && full.at(&mask, c).is_reachable())
            .collect();
        if count > 0 {
            prop_assert_eq!(settled, reachable.len());
        }
        let farthest = reachable.iter().map(|&c| full.at(&mask, c)).max();
        for (c, &target) in is_target.iter().enumerate() {
            let (whole, covered) = (full.at(&mask, c), part.at(&mask, c));
            if target {
                prop_assert_eq!(covered, whole, "target {}", c);
            }
            if farthest.is_some_and(|f| whole < f) {
                prop_assert_eq!(covered, whole, "cell {} nearer than the farthest target", c);
            }
        }
    }

    /// A wave swept out a radius at a time is exact within each, visits each cell it settles once, in
    /// order of whole distance, and says whether cells may be left beyond.
    #[test]
    fn waves_swept_radius_by_radius_are_exact_inside_each(
        grid in knowledge_grid(),
        picks in proptest::collection::vec(any::<proptest::sample::Index>(), 1..4),
        radii in proptest::collection::vec(0.0f64..30.0, 1..4),
        corners in corner_rule(),
    ) {
        let mut mask = Mask::new();
        mask.build(&grid, corners);
        let sources: Vec<Node> = picks.iter().map(|p| mask.node(p.index(grid.len()))).collect();
        let mut dt = DistanceTransform::new();
        let mut full = Field::new();
        dt.run(&mask, &sources, &mut full);
        let (mut part, mut visited) = (Field::new(), Vec::new());
        let mut radii = radii;
        radii.sort_by(f64::total_cmp);
        dt.start(&mask, &sources, &mut part);
        for radius in radii {
            let limit = Dist::from_cells(radius);
            let left = dt.sweep_to(&mask, &mut part, limit, |n, d| {
                visited.push((mask.cell(n), d));
                true
            });
            let whole_limit = limit.floor_cells();
            let mut inside = Vec::new();
            for c in 0..grid.len() {
                let d = full.at(&mask, c);
                if d.is_reachable() && d.floor_cells() <= whole_limit {
                    prop_assert_eq!(part.at(&mask, c), d, "cell {}", c);
                    inside.push(c);
                }
            }
            for &(c, d) in &visited {
                prop_assert_eq!(d, full.at(&mask, c), "visited {}", c);
            }
            let whole: Vec<u64> = visited.iter().map(|&(c, _)| full.at(&mask, c).floor_cells()).collect();
            prop_assert!(whole.windows(2).all(|w| w[0] <= w[1]), "out of order: {:?}", whole);
            let mut cells: Vec<usize> = visited.iter().map(|v| v.0).collect();
            cells.sort_unstable();
            prop_assert_eq!(&cells, &inside);
            let beyond = (0..grid.len()).any(|c| {
                let d = full.at(&mask, c);
                d.is_reachable() && d.floor_cells() > whole_limit
            });
            prop_assert!(left || !beyond, "cells beyond the radius, but the wave says none");
        }
    }

    /// Stopping the second distances once a set of targets has them leaves those targets' labels exact,
    /// for teams of either kernel.
    #[test]
    fn target_runs_are_exact_on_their_targets(
        grid in knowledge_grid(),
        picks in proptest::collection::vec(any::<proptest::sample::Index>(), 1..80),
        targets in proptest::collection::vec(any::<proptest::sample::Index>(), 0..12),
        corners in corner_rule(),
        ties in any::<bool>(),
    ) {
        let grid = if ties { grid.map(|_| Knowledge::Unknown) } else { grid };
        let (mask, sources, per_source) = sources_and_fields(&grid, &picks, corners);
        let cells: Vec<usize> = targets.iter().map(|t| t.index(grid.len())).collect();
        let nodes: Vec<Node> = cells.iter().map(|&c| mask.node(c)).collect();
        for packing in [true, false] {
            let mut sets = NearestSets::new().packing(packing);
            sets.run_for(&mask, &sources, &nodes);
            check_labels_at(&sets, &grid, &mask, &per_source, &cells)?;
            if sources.len() <= 64 {
                let mut bits = NearestBits::new().packing(packing);
                bits.run_for(&mask, &sources, &nodes);
                check_labels_at(&bits, &grid, &mask, &per_source, &cells)?;
            }
        }
    }

    /// The general kernel with more sources than a bit set holds, ties everywhere on open grids.
    #[test]
    fn the_set_kernel_equals_one_dt_per_source_for_large_teams(
        grid in knowledge_grid(),
        picks in proptest::collection::vec(any::<proptest::sample::Index>(), 60..140),
        corners in corner_rule(),
        ties in any::<bool>(),
    ) {
        let grid = if ties { grid.map(|_| Knowledge::Unknown) } else { grid };
        let (mask, sources, per_source) = sources_and_fields(&grid, &picks, corners);
        for packing in [true, false] {
            let mut sets = NearestSets::new().packing(packing);
            sets.run(&mask, &sources);
            check_labels(&sets, &grid, &mask, &per_source)?;
        }
    }
}
