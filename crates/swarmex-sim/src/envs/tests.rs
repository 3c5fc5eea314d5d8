//! The generators' promises, over many seeds and parameters, checked on the maps they make.

use super::random::{still_connected, Search};
use super::*;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use swarmex_grid::{Components, Corners};

fn obstacle(g: &Grid<Terrain>, x: usize, y: usize) -> bool {
    g[g.index(x, y)] == Terrain::Obstacle
}

/// The free space is one region under the motion rule (no corner cutting).
fn connected(g: &Grid<Terrain>) -> bool {
    Components::new(g, Corners::Round).count() == 1
}

/// The number of holes in the free space: 8-connected groups of obstacles that do not touch the border.
/// For a free space made of corridors, that is the number of independent loops of its corridor graph.
fn holes(g: &Grid<Terrain>) -> usize {
    let inverted = g.map(|&t| match t {
        Terrain::Free => Terrain::Obstacle,
        Terrain::Obstacle => Terrain::Free,
    });
    Components::new(&inverted, Corners::Cut).count() - 1
}

fn walled(g: &Grid<Terrain>) -> bool {
    let (w, h) = (g.width(), g.height());
    (0..w).all(|x| obstacle(g, x, 0) && obstacle(g, x, h - 1))
        && (0..h).all(|y| obstacle(g, 0, y) && obstacle(g, w - 1, y))
}

/// Whether the `side x side` square at `(x, y)` is all free.
fn free_square(g: &Grid<Terrain>, x: usize, y: usize, side: usize) -> bool {
    x + side <= g.width()
        && y + side <= g.height()
        && (y..y + side).all(|yy| (x..x + side).all(|xx| !obstacle(g, xx, yy)))
}

/// The lengths of the runs of `want` cells along each row (`rows`) or column, that lie between two cells
/// of the other kind.
fn inner_runs(g: &Grid<Terrain>, rows: bool, want_obstacle: bool) -> Vec<(usize, usize, usize)> {
    let (w, h) = (g.width(), g.height());
    let (lines, len) = if rows { (h, w) } else { (w, h) };
    let at = |line: usize, i: usize| {
        if rows {
            obstacle(g, i, line)
        } else {
            obstacle(g, line, i)
        }
    };
    let mut out = Vec::new();
    for line in 0..lines {
        let mut i = 0;
        while i < len {
            if at(line, i) == want_obstacle {
                let start = i;
                while i < len && at(line, i) == want_obstacle {
                    i += 1;
                }
                if start > 0 && i < len {
                    out.push((line, start, i - start));
                }
            } else {
                i += 1;
            }
        }
    }
    out
}

#[test]
fn recipes_make_the_shipped_maps() {
    for map in &BUILTIN_MAPS {
        let recipe = map.recipe();
        let made = recipe.generate().unwrap();
        assert_eq!(
            format!("{}{}", recipe.header(), ascii::to_string(&made)),
            map.text,
            "{}",
            map.name
        );
        assert!(connected(&made) && walled(&made), "{}", map.name);
    }
    for env in PaperEnv::ALL {
        assert_eq!(env.builtin().name, env.name());
        assert_eq!((env.shipped().width(), env.shipped().height()), (50, 50));
    }
}

#[test]
fn names_are_canonical_and_round_trip() {
    let r: Recipe = "chamber?doors=2&seed=5&rows=2&doorway=2".parse().unwrap();
    assert_eq!(r.to_string(), "chamber?seed=5&rows=2&doorway=2&doors=2");
    assert_eq!(r.family(), "chamber?rows=2&doorway=2&doors=2");
    assert_eq!(r.to_string().parse::<Recipe>().unwrap(), r);
    let loops: Recipe = "maze?loops=10%".parse().unwrap();
    assert_eq!(loops.to_string(), "maze?seed=2003&loops=0.1");
    assert_eq!(
        "maze".parse::<Recipe>().unwrap(),
        Recipe::new(PaperEnv::Maze)
    );
    assert_eq!(
        "random?".parse::<Recipe>().unwrap().to_string(),
        "random?seed=2003"
    );
    assert_eq!(
        Recipe::new(PaperEnv::Chamber).with_seed(4).command(),
        "swarmex generate chamber --seed 4"
    );
    let sized: Recipe = "empty?height=9&width=12&seed=1".parse().unwrap();
    assert_eq!(
        sized.command(),
        "swarmex generate empty --seed 1 --width 12 --height 9"
    );
    assert_eq!(sized.generate().unwrap().width(), 12);
    assert!(matches!(
        NamedMap::parse("maze-loops"),
        Ok(Some(NamedMap::Builtin(_)))
    ));
    assert!(matches!(
        NamedMap::parse("maze?seed=1"),
        Ok(Some(NamedMap::Generated(_)))
    ));
    assert!(matches!(NamedMap::parse("maps/x.txt"), Ok(None)));
    assert!(matches!(NamedMap::parse("office?rooms=3"), Ok(None)));
}

#[test]
fn bad_recipes_name_the_key_the_value_and_the_range() {
    let err = |name: &str| name.parse::<Recipe>().unwrap_err().to_string();
    assert_eq!(
        err("maze?corridor=0"),
        "corridor = \"0\": expected a width from 1 to 4094, or a range LO-HI such as 2-3"
    );
    assert!(
        err("maze?corridor=30").contains("at most 23 wide"),
        "{}",
        err("maze?corridor=30")
    );
    assert!(err("maze?wall=47").contains("wall = \"47\": expected at most"));
    assert!(err("maze?width=2").contains("width = \"2\": expected a whole number from 3 to 4096"));
    assert!(
        err("random?density=100%").contains("density = \"100%\": expected a share from 0 to 0.5")
    );
    assert!(err("random?blocks=9x9&width=8").contains("does not"));
    assert!(
        err("chamber?doorway=20").contains("doorway = \"20\""),
        "{}",
        err("chamber?doorway=20")
    );
    assert!(
        err("chamber?doorway=20").contains("at most doorway = 13"),
        "{}",
        err("chamber?doorway=20")
    );
    assert!(err("chamber?columns=20").contains("columns = \"20\": expected at most 12"));
    assert!(err("chamber?corridor=3&rows=1").contains("a corridor runs between two rows"));
    assert!(err("chamber?layout=tree&rows=2").contains("rows = \"2\""));
    assert!(err("chamber?layout=star").contains("grid or tree"));
    assert_eq!(
        err("maze?doorway=2"),
        "maze has no key \"doorway\"; its keys are seed, width, height, corridor, wall, loops"
    );
    assert!(err("maze?corridor").contains("\"corridor\" is not KEY=VALUE"));
    assert!(err("maze?seed=1&seed=2").contains("seed is given twice"));
    assert!(err("office?x=1").contains("unknown environment \"office\""));
    // A density the blocks cannot reach is refused when generating, never silently lowered.
    let dense: Recipe = "random?density=0.5&blocks=4x4&width=6&height=6"
        .parse()
        .unwrap();
    assert!(dense.generate().unwrap_err().to_string().contains("only"));
}

fn maze_recipe() -> impl Strategy<Value = (Recipe, usize, usize, usize, f64)> {
    (1usize..=4, 0usize..=1, 1usize..=2, prop::sample::select(vec![0.0, 0.1, 0.3, 1.0]), any::<u64>(), 30usize..=70, 30usize..=70)
        .prop_map(|(lo, span, wall, loops, seed, w, h)| {
            let hi = lo + span;
            let corridor = if span == 0 { lo.to_string() } else { format!("{lo}-{hi}") };
            let name = format!("maze?seed={seed}&width={w}&height={h}&corridor={corridor}&wall={wall}&loops={loops}");
            (name.parse().unwrap(), lo, hi, wall, loops)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn mazes_have_the_corridors_walls_and_loops_asked_for((recipe, lo, hi, wall, loops) in maze_recipe()) {
        let g = recipe.generate().unwrap();
        let (w, h) = recipe.size();
        prop_assert!(connected(&g) && walled(&g));
        // Corridors: every free cell lies in a free lo x lo square, and no free square is wider than hi.
        for y in 0..h {
            for x in 0..w {
                if obstacle(&g, x, y) {
                    continue;
                }
                let inside = (x.saturating_sub(lo - 1)..=x).any(|x0| {
                    (y.saturating_sub(lo - 1)..=y).any(|y0| free_square(&g, x0, y0, lo))
                });
                prop_assert!(inside, "({x}, {y}) in no free {lo}x{lo} square\n{g:?}");
                prop_assert!(!free_square(&g, x, y, hi + 1), "a free {0}x{0} square at ({x}, {y})", hi + 1);
            }
        }
        // Walls: no run of obstacles between two free cells is thinner than the wall.
        for rows in [true, false] {
            let runs = inner_runs(&g, rows, true);
            prop_assert!(runs.iter().all(|r| r.2 >= wall), "a wall thinner than {wall}: {runs:?}");
            prop_assert!(runs.iter().any(|r| r.2 == wall));
        }
        // Loops: a spanning tree has none; each extra opening adds one.
        let lanes = |total: usize| 2 * (total + wall) / (lo + hi + 2 * wall);
        let (nc, nr) = (lanes(w - 2), lanes(h - 2));
        let closed = nc * (nr - 1) + nr * (nc - 1) - (nc * nr - 1);
        prop_assert_eq!(holes(&g), (closed as f64 * loops).round() as usize);
    }

    #[test]
    fn chambers_have_the_rooms_and_doorways_asked_for(
        rows in 1usize..=3, columns in 1usize..=3, doorway in 1usize..=4, doors in 1usize..=2,
        corridor in 0usize..=3, seed in any::<u64>(), w in 50usize..=80, h in 50usize..=80,
    ) {
        let corridor = if rows == 1 { 0 } else { corridor };
        let name = format!("chamber?seed={seed}&width={w}&height={h}&rows={rows}&columns={columns}&doorway={doorway}&doors={doors}&corridor={corridor}");
        let recipe: Recipe = name.parse().unwrap();
        let g = recipe.generate().unwrap();
        prop_assert!(connected(&g) && walled(&g), "{name}\n{g:?}");
        // Wall lines are the rows (columns) of which over a quarter is obstacle (inside a room, a line
        // crosses at most a few wall cells); their free runs are doorways, or the corridor where a wall
        // between rooms meets it.
        for along_rows in [true, false] {
            let (lines, len) = if along_rows { (h, w) } else { (w, h) };
            let is_wall_line = |line: usize| {
                let obstacles = (1..len - 1)
                    .filter(|&i| if along_rows { obstacle(&g, i, line) } else { obstacle(&g, line, i) })
                    .count();
                4 * obstacles > len - 2
            };
            let walls: Vec<usize> = (1..lines - 1).filter(|&l| is_wall_line(l)).collect();
            let rooms_across = if along_rows { columns } else { rows };
            for &line in &walls {
                let runs: Vec<usize> = inner_runs(&g, along_rows, false)
                    .into_iter()
                    .filter(|r| r.0 == line)
                    .map(|r| r.2)
                    .collect();
                let doorways = runs.iter().filter(|&&r| r == doorway).count();
                let crossings = if along_rows || corridor == 0 { 0 } else { rows - 1 };
                prop_assert_eq!(runs.len(), rooms_across * doors + crossings, "line {} runs {:?}\n{:?}", line, runs, g);
                prop_assert!(doorways >= rooms_across * doors, "line {line}: {runs:?}");
            }
            let expected = if along_rows {
                (rows - 1) * if corridor > 0 { 2 } else { 1 }
            } else {
                columns - 1
            };
            prop_assert_eq!(walls.len(), expected, "{}\n{:?}", name, g);
        }
    }

    #[test]
    fn random_maps_are_connected_at_the_density_asked_for(
        density in 0.0f64..0.3, seed in any::<u64>(), w in 20usize..=80, h in 20usize..=80,
        blocks in prop::sample::select(vec!["1x1", "1x1,2x2", "1x1,1x1,2x2,3x3,4x4,5x5", "2x1,1x3"]),
    ) {
        let name = format!("random?seed={seed}&width={w}&height={h}&density={density}&blocks={blocks}");
        let recipe: Recipe = name.parse().unwrap();
        let g = recipe.generate().unwrap();
        prop_assert!(connected(&g) && walled(&g));
        let interior = (w - 2) * (h - 2);
        let inside = g.cells().iter().filter(|&&t| t == Terrain::Obstacle).count() - (2 * w + 2 * h - 4);
        let largest = values::shapes("blocks", blocks, 5).unwrap().iter().map(|s| s.width * s.height).max().unwrap();
        let target = (interior as f64 * density).floor() as usize;
        prop_assert!(inside >= target && inside < target + largest.max(1), "{inside} obstacles, target {target}");
    }

    #[test]
    fn tree_chambers_are_connected_with_their_doorways(seed in any::<u64>(), doorway in 1usize..=4, side in 20usize..=80) {
        let name = format!("chamber?seed={seed}&width={side}&height={side}&layout=tree&doorway={doorway}");
        let g = name.parse::<Recipe>().unwrap().generate().unwrap();
        prop_assert!(connected(&g) && walled(&g));
    }
}

#[test]
fn the_local_connectivity_test_agrees_with_the_global_one() {
    // Random blocks on random connected maps: the local test and a full component count agree on
    // every placement, accepted or not.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut search = Search::default();
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..20 {
        let mut g = PaperEnv::Empty
            .generate(rng.random_range(8..30), rng.random_range(8..30), 1)
            .unwrap();
        for _ in 0..400 {
            let (w, h) = (g.width(), g.height());
            let (bw, bh) = (rng.random_range(1..4), rng.random_range(1..3));
            let x0 = rng.random_range(1..w - bw);
            let y0 = rng.random_range(1..h - bh);
            let block: Vec<usize> = (y0..y0 + bh)
                .flat_map(|y| (x0..x0 + bw).map(move |x| (x, y)))
                .map(|(x, y)| g.index(x, y))
                .filter(|&c| g[c] == Terrain::Free)
                .collect();
            for &c in &block {
                g[c] = Terrain::Obstacle;
            }
            let local = still_connected(&g, &block, &mut search);
            assert_eq!(
                local,
                Components::new(&g, Corners::Round).count() <= 1,
                "{g:?}"
            );
            if local {
                accepted += 1;
            } else {
                refused += 1;
                for &c in &block {
                    g[c] = Terrain::Free;
                }
            }
        }
    }
    assert!(
        accepted > 100 && refused > 100,
        "{accepted} accepted, {refused} refused"
    );
}

#[test]
fn large_random_maps_are_connected() {
    let g = PaperEnv::Random.generate(300, 200, 5).unwrap();
    assert!(connected(&g));
}

#[test]
fn names_round_trip() {
    for env in PaperEnv::ALL {
        assert_eq!(env.name().parse::<PaperEnv>(), Ok(env));
    }
    assert!("office".parse::<PaperEnv>().is_err());
}
