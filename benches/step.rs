//! One world step on the two standard scenes (see `throng_sim::bench_scenes`) at 1 000,
//! 10 000 and 100 000 agents, on 1 and 2 threads, in Throng's default mode; and the dense
//! scene at 100 000 agents in RVO2-compatible mode. Throughput is in agent-steps per second.
//!
//! Every iteration steps a copy of the same world, taken after the 10 warm-up steps (the
//! copy is not timed), so that all samples measure the same state.
//!
//! `cargo bench --bench step`

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use std::time::Duration;
use throng::core::{StepParams, World};
use throng_sim::bench_scenes::{self, BenchScene, RING_WARMUP};

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

/// The world of a scene after the warm-up, preferred velocities set for the next step.
fn snapshot(name: &str, n: usize, rvo2: bool) -> World {
    let mut s = scene(name, n, rvo2);
    s.set_pref_velocities().expect("preferred velocities");
    s.world
}

fn scene(name: &str, n: usize, rvo2: bool) -> BenchScene {
    let mut s = match name {
        "ring" => bench_scenes::ring(n),
        _ => bench_scenes::dense(n, 1),
    }
    .expect("benchmark scene");
    if rvo2 {
        s.world
            .set_step_params(StepParams::rvo2(bench_scenes::TIME_STEP))
            .unwrap();
    }
    s.advance(RING_WARMUP).expect("warm-up");
    s
}

/// Times one step of a fresh copy of `world` per iteration.
fn step_copies(b: &mut criterion::Bencher, world: &World) {
    b.iter_batched(
        || world.clone(),
        |mut w| {
            w.step();
            w
        },
        BatchSize::LargeInput,
    )
}

fn bench_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for name in ["ring", "dense"] {
        for n in [1_000usize, 10_000, 100_000] {
            group.throughput(Throughput::Elements(n as u64));
            for threads in [1usize, 2] {
                let world = snapshot(name, n, false);
                let pool = pool(threads);
                group.bench_function(BenchmarkId::new(format!("{name}/{threads}t"), n), |b| {
                    pool.install(|| step_copies(b, &world))
                });
            }
        }
    }
    let n = 100_000;
    group.throughput(Throughput::Elements(n as u64));
    for threads in [1usize, 2] {
        let world = snapshot("dense", n, true);
        let pool = pool(threads);
        group.bench_function(BenchmarkId::new(format!("dense-rvo2/{threads}t"), n), |b| {
            pool.install(|| step_copies(b, &world))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
