//! DT time per cell on random grids: `cargo bench -p swarmex-dt`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use swarmex_dt::{Dist, DistanceTransform};
use swarmex_grid::{Grid, Knowledge};

/// A grid with 20% known obstacles, the rest unknown, and its centre cell cleared for the source.
fn random_grid(side: usize) -> Grid<Knowledge> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut g = Grid::new(side, side, Knowledge::Unknown);
    for c in g.cells_mut() {
        if rng.random_bool(0.2) {
            *c = Knowledge::Obstacle;
        }
    }
    let centre = g.index(side / 2, side / 2);
    g[centre] = Knowledge::Free;
    g
}

fn bench_dt(c: &mut Criterion) {
    let mut group = c.benchmark_group("dt_random");
    for side in [50usize, 1024] {
        let grid = random_grid(side);
        let source = grid.index(side / 2, side / 2);
        let mut dt = DistanceTransform::new();
        let mut out = grid.same_size(Dist::ZERO);
        group.throughput(Throughput::Elements(grid.len() as u64));
        group.bench_function(format!("{side}x{side}"), |b| {
            b.iter(|| {
                dt.compute(black_box(&grid), &[source], &[], false, &mut out);
                black_box(out[0])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_dt);
criterion_main!(benches);
