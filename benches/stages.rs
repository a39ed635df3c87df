//! The stages of a step on their own, so that a regression shows where it is: the grid
//! rebuild, the k-nearest neighbour query, and the half-plane construction with the linear
//! program (given the neighbours). Dense scene, 10 000 and 100 000 agents, one thread.
//!
//! `cargo bench --bench stages`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use std::time::Duration;
use throng::core::{find_neighbors, rebuild_index, solve_agent, Grid, Scratch};
use throng_sim::bench_scenes::{self, RING_WARMUP};

fn bench_stages(c: &mut Criterion) {
    let mut group = c.benchmark_group("stages");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for n in [10_000usize, 100_000] {
        let mut s = bench_scenes::dense(n, 1).expect("scene");
        s.advance(RING_WARMUP).expect("warm-up");
        let agents = s.world.columns();
        let obstacles = s.world.obstacles();
        let params = *s.world.step_params();
        let mut grid = Grid::new();
        rebuild_index(agents, &mut grid);
        group.throughput(Throughput::Elements(n as u64));

        // The rebuild is parallel inside: on a pool of one thread, like the other stages.
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("thread pool");
        group.bench_function(BenchmarkId::new("grid_rebuild", n), |b| {
            one.install(|| b.iter(|| rebuild_index(black_box(agents), &mut grid)))
        });

        let mut scratch = Scratch::default();
        group.bench_function(BenchmarkId::new("neighbor_query", n), |b| {
            b.iter(|| {
                let mut found = 0usize;
                for e in 0..n {
                    find_neighbors(agents, obstacles, &grid, e, &mut scratch);
                    found += scratch.agent_neighbors.len();
                }
                black_box(found)
            })
        });

        // Every agent's neighbours, found once, then only the half-planes and the solve.
        let lists: Vec<_> = (0..n)
            .map(|e| {
                find_neighbors(agents, obstacles, &grid, e, &mut scratch);
                (
                    scratch.agent_neighbors.clone(),
                    scratch.obstacle_neighbors.clone(),
                )
            })
            .collect();
        group.bench_function(BenchmarkId::new("half_planes_and_lp", n), |b| {
            b.iter(|| {
                let mut sum = 0.0f32;
                for (e, (an, on)) in lists.iter().enumerate() {
                    scratch.agent_neighbors.clone_from(an);
                    scratch.obstacle_neighbors.clone_from(on);
                    let v = solve_agent(agents, obstacles, &grid, &params, e, &mut scratch);
                    sum += v.x;
                }
                black_box(sum)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_stages);
criterion_main!(benches);
