//! Scale: `cargo bench -p swarmex-lab`. The same workloads as `swarmex bench`, under criterion:
//!
//! - `dt/<kind>/<side>`: the single-source DT sweep (mask built once) on empty, random and maze grids
//!   of 50, 256, 1024 and 2048 cells a side, throughput in cells;
//! - `planner/<kernel>/<n>`: one Tang-Jarvis planning step of n robots on den520d upscaled 4x
//!   (1024 x 1028), the two-label kernel for n up to 1024 and the per-robot reference up to 64 (beyond,
//!   one step takes seconds; `swarmex bench` times it once).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::time::Duration;
use swarmex_lab::bench::{self, GridKind};
use swarmex_sim::Kernel;

fn bench_dt(c: &mut Criterion) {
    let mut group = c.benchmark_group("dt");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(2));
    for kind in GridKind::ALL {
        for side in [50usize, 256, 1024, 2048] {
            let grid = bench::bench_grid(kind, side);
            group.throughput(Throughput::Elements(grid.len() as u64));
            group.bench_function(format!("{}/{side}", kind.name()), |b| {
                b.iter_custom(|iters| {
                    (0..iters)
                        .map(|_| bench::time_dt(&grid, 1, Duration::ZERO).best)
                        .sum()
                })
            });
        }
    }
    group.finish();
}

fn bench_planner(c: &mut Criterion) {
    let map = bench::den520d_x4();
    let mut group = c.benchmark_group("planner");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(3));
    for n in [1usize, 4, 16, 64, 256, 1024] {
        group.bench_function(format!("two-label/{n}"), |b| {
            b.iter_custom(|iters| {
                (0..iters)
                    .map(|_| bench::time_plan(&map, n, Kernel::TwoLabel, 1).unwrap().0)
                    .sum()
            })
        });
        if n <= 64 {
            group.bench_function(format!("per-robot/{n}"), |b| {
                b.iter_custom(|iters| {
                    (0..iters)
                        .map(|_| bench::time_plan(&map, n, Kernel::PerRobot, 1).unwrap().0)
                        .sum()
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_dt, bench_planner);
criterion_main!(benches);
