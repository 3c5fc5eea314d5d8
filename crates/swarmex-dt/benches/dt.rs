//! Distance transforms per cell: `cargo bench -p swarmex-dt`.
//!
//! - `dt_random`: the single-source DT on random grids (20% known obstacles, the rest unknown), through the
//!   `Grid` API (mask build and copy-out included);
//! - `team_50x50`: the Self-Map minima of a team of robots on a 50 x 50 random grid, by one DT per robot,
//!   by the two-label wave and by the two-wave bit-set kernel, in the same run;
//! - `team_1024x1024`: the two-wave kernels on a 1024 x 1024 random grid, with phase 1's packed words
//!   and without (the layout of grids too large for them), in the same run.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use swarmex_dt::{
    Dist, DistanceTransform, Field, Mask, NearestBits, NearestLabels, NearestSets, Node,
};
use swarmex_grid::{Components, Corners, Grid, Knowledge};

/// A grid with 20% known obstacles, the rest unknown, with the cells outside its largest connected region
/// walled in, so that every source reaches every open cell.
fn random_grid(side: usize) -> Grid<Knowledge> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut g = Grid::new(side, side, Knowledge::Unknown);
    for c in g.cells_mut() {
        if rng.random_bool(0.2) {
            *c = Knowledge::Obstacle;
        }
    }
    let components = Components::new(&g, Corners::Round);
    let main = components.largest();
    for i in 0..g.len() {
        if components.label(i) != main {
            g[i] = Knowledge::Obstacle;
        }
    }
    g
}

/// The first open cell at or after the centre.
fn central_open_cell(g: &Grid<Knowledge>) -> usize {
    (g.len() / 2 + g.width() / 2..g.len())
        .find(|&i| g[i] != Knowledge::Obstacle)
        .expect("an open cell")
}

fn bench_dt(c: &mut Criterion) {
    let mut group = c.benchmark_group("dt_random");
    for side in [50usize, 1024] {
        let grid = random_grid(side);
        let source = central_open_cell(&grid);
        let mut dt = DistanceTransform::new();
        let mut out = grid.same_size(Dist::ZERO);
        group.throughput(Throughput::Elements(grid.len() as u64));
        group.bench_function(format!("{side}x{side}"), |b| {
            b.iter(|| {
                dt.compute(black_box(&grid), &[source], &[], Corners::Round, &mut out);
                black_box(out[0])
            })
        });
    }
    group.finish();
}

/// Blocks `robots` random open cells of `mask` (as the planner blocks robots' cells) and returns them.
fn place(mask: &mut Mask, cells: usize, robots: usize, rng: &mut ChaCha8Rng) -> Vec<Node> {
    let mut sources = Vec::new();
    while sources.len() < robots {
        let cell = rng.random_range(0..cells);
        if mask.is_open(mask.node(cell)) {
            sources.push(mask.block(cell));
        }
    }
    sources
}

fn bench_team(c: &mut Criterion) {
    let mut group = c.benchmark_group("team_50x50");
    let grid = random_grid(50);
    let mut mask = Mask::new();
    mask.build(&grid, Corners::Round);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for robots in [1usize, 4, 10] {
        let sources = place(&mut mask, grid.len(), robots, &mut rng);
        group.throughput(Throughput::Elements(grid.len() as u64));
        let mut dt = DistanceTransform::new();
        let mut fields = vec![Field::new(); robots];
        group.bench_function(format!("per-robot/{robots}"), |b| {
            b.iter(|| {
                for (f, &s) in fields.iter_mut().zip(&sources) {
                    dt.run(&mask, &[s], f);
                }
                black_box(fields[0][sources[0]])
            })
        });
        let mut bits = NearestBits::new();
        group.bench_function(format!("two-label-bits/{robots}"), |b| {
            b.iter(|| {
                bits.run(&mask, &sources);
                black_box(bits.first(sources[0]))
            })
        });
        mask.build(&grid, Corners::Round);
    }
    group.finish();
}

fn bench_large_team(c: &mut Criterion) {
    let mut group = c.benchmark_group("team_1024x1024");
    group.sample_size(10);
    let grid = random_grid(1024);
    let mut mask = Mask::new();
    mask.build(&grid, Corners::Round);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    group.throughput(Throughput::Elements(grid.len() as u64));
    for robots in [4usize, 64] {
        let sources = place(&mut mask, grid.len(), robots, &mut rng);
        for packing in [true, false] {
            let mut bits = NearestBits::new().packing(packing);
            let layout = if packing { "packed" } else { "unpacked" };
            group.bench_function(format!("bits-{layout}/{robots}"), |b| {
                b.iter(|| {
                    bits.run(&mask, &sources);
                    black_box(bits.first(sources[0]))
                })
            });
        }
        mask.build(&grid, Corners::Round);
    }
    let sources = place(&mut mask, grid.len(), 256, &mut rng);
    for packing in [true, false] {
        let mut sets = NearestSets::new().packing(packing);
        let layout = if packing { "packed" } else { "unpacked" };
        group.bench_function(format!("sets-{layout}/256"), |b| {
            b.iter(|| {
                sets.run(&mask, &sources);
                black_box(sets.first(sources[0]))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_dt, bench_team, bench_large_team);
criterion_main!(benches);
