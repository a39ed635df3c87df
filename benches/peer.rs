//! Throng beside another ORCA implementation, the crates.io crate `dodgy_2d`: both solve the
//! same dense 100 000-agent step (half-planes and linear program) with the same neighbour
//! lists, found once by Throng's grid, on 2 threads. A full Throng step (with its own
//! neighbour search) is measured alongside for reference.
//!
//! `cargo bench --bench peer`

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use dodgy_2d::{Agent, AvoidanceOptions};
use rayon::prelude::*;
use std::borrow::Cow;
use std::hint::black_box;
use std::time::Duration;
use throng::core::{find_neighbors, rebuild_index, solve_agent, Grid, Scratch, StepParams};
use throng_sim::bench_scenes::{self, PARAMS, RING_WARMUP, TIME_STEP};

const N: usize = 100_000;

fn bench_peer(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("pool");
    let mut s = bench_scenes::dense(N, 1).expect("scene");
    // Plain ORCA on both sides.
    s.world
        .set_step_params(StepParams::rvo2(TIME_STEP))
        .unwrap();
    s.advance(RING_WARMUP).expect("warm-up");
    s.set_pref_velocities().expect("preferred velocities");

    let agents = s.world.columns();
    let obstacles = s.world.obstacles();
    let params = *s.world.step_params();
    let mut grid = Grid::new();
    rebuild_index(agents, &mut grid);
    let mut scratch = Scratch::default();
    let lists: Vec<_> = (0..N)
        .map(|e| {
            find_neighbors(agents, obstacles, &grid, e, &mut scratch);
            scratch.agent_neighbors.clone()
        })
        .collect();

    // The same agents for dodgy_2d, in grid-entry order, with flattened neighbour slices.
    let to_dodgy = |v: throng::glam::Vec2| dodgy_2d::Vec2::new(v.x, v.y);
    let dodgy_agents: Vec<Agent> = grid
        .entries()
        .iter()
        .map(|e| Agent {
            position: to_dodgy(e.position),
            velocity: to_dodgy(e.velocity),
            radius: e.radius,
            avoidance_responsibility: 1.0,
        })
        .collect();
    let mut flat: Vec<Cow<Agent>> = Vec::new();
    let mut ranges = Vec::with_capacity(N);
    for list in &lists {
        let start = flat.len();
        flat.extend(
            list.iter()
                .map(|n| Cow::Borrowed(&dodgy_agents[n.entry as usize])),
        );
        ranges.push(start..flat.len());
    }
    let prefs: Vec<dodgy_2d::Vec2> = grid
        .agent_of_entry()
        .iter()
        .map(|&i| to_dodgy(agents.pref_velocities()[i as usize]))
        .collect();
    let options = AvoidanceOptions {
        obstacle_margin: 0.0,
        time_horizon: PARAMS.time_horizon,
        obstacle_time_horizon: PARAMS.time_horizon_obst,
    };

    let mut group = c.benchmark_group("peer");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .throughput(Throughput::Elements(N as u64));

    let mut out = vec![dodgy_2d::Vec2::ZERO; N];
    group.bench_function("dodgy_2d/solve/dense/100000/2t", |b| {
        pool.install(|| {
            b.iter(|| {
                out.par_iter_mut().enumerate().for_each(|(e, v)| {
                    *v = dodgy_agents[e].compute_avoiding_velocity(
                        &flat[ranges[e].clone()],
                        &[],
                        prefs[e],
                        PARAMS.max_speed,
                        TIME_STEP,
                        &options,
                    );
                });
                black_box(&out);
            })
        })
    });

    let mut mine = vec![throng::glam::Vec2::ZERO; N];
    group.bench_function("throng/solve/dense/100000/2t", |b| {
        pool.install(|| {
            b.iter(|| {
                mine.par_chunks_mut(256).enumerate().for_each_init(
                    Scratch::default,
                    |scratch, (c, chunk)| {
                        for (k, v) in chunk.iter_mut().enumerate() {
                            let e = c * 256 + k;
                            scratch.agent_neighbors.clone_from(&lists[e]);
                            scratch.obstacle_neighbors.clear();
                            *v = solve_agent(agents, obstacles, &grid, &params, e, scratch);
                        }
                    },
                );
                black_box(&mine);
            })
        })
    });

    let world = s.world.clone();
    group.bench_function("throng/step/dense/100000/2t", |b| {
        pool.install(|| {
            b.iter_batched(
                || world.clone(),
                |mut w| {
                    w.step();
                    w
                },
                BatchSize::LargeInput,
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench_peer);
criterion_main!(benches);
