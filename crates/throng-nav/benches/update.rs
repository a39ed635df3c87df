//! A navigation frame in a city: `Navigator::update` against `World::step` for the same
//! agents, with roadmap guidance round 12 × 12 buildings (8 m squares, 6 m streets, 576
//! roadmap corners), agents walking between 16 street corners. Both run on the default
//! thread pool (every core), after a warm-up that builds the guidance and spreads the
//! agents along their routes. The update is timed in frames that step the world between
//! updates, so that agents move, and look again for their best roadmap node (every 1 to 2
//! s by default), as in a real run.
//!
//! `cargo bench -p throng-nav --bench update`

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use std::time::{Duration, Instant};
use throng_core::glam::Vec2;
use throng_core::{AgentParams, ObstacleKind, StepParams, World};
use throng_nav::{AgentPlan, Goal, NavConfig, NavEvents, Navigation, Navigator, OnArrival};

/// Blocks per side, building side (m), street width (m).
const BLOCKS: usize = 12;
const SIDE: f32 = 8.0;
const STREET: f32 = 6.0;
const PITCH: f32 = SIDE + STREET;

/// A deterministic stream of numbers in [0, 1) for placing agents.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// A street point: the middle of the street crossing (i, j), 0 ≤ i, j ≤ BLOCKS.
fn crossing(i: usize, j: usize) -> Vec2 {
    Vec2::new(
        i as f32 * PITCH - STREET / 2.0,
        j as f32 * PITCH - STREET / 2.0,
    )
}

/// The city with `n` agents, each on a two-goal patrol between street crossings, after 50
/// frames.
fn city(n: usize) -> (World, Navigator) {
    let (mut world, mut nav) = fresh_city(n, NavConfig::default());
    let mut events = NavEvents::default();
    for _ in 0..50 {
        events.clear();
        nav.update(&mut world, &mut events);
        world.step();
    }
    (world, nav)
}

/// The city with `n` agents and a navigator of `config` that has built nothing yet.
fn fresh_city(n: usize, config: NavConfig) -> (World, Navigator) {
    let mut world = World::new(StepParams {
        time_step: 0.1,
        ..StepParams::default()
    })
    .expect("time step");
    world
        .set_agent_defaults(AgentParams {
            radius: 0.3,
            max_speed: 1.6,
            neighbor_dist: 3.0,
            max_neighbors: 8,
            time_horizon: 2.0,
            time_horizon_obst: 1.0,
            ..Default::default()
        })
        .expect("agent defaults");
    for i in 0..BLOCKS {
        for j in 0..BLOCKS {
            let lo = Vec2::new(i as f32 * PITCH, j as f32 * PITCH);
            let hi = lo + SIDE;
            world
                .add_obstacle(
                    &[lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)],
                    ObstacleKind::Solid,
                )
                .expect("a building");
        }
    }
    let goals: Vec<Vec2> = (0..16)
        .map(|k| crossing(3 * (k % 4) + (k / 4) % 2, 3 * (k / 4) + k % 2))
        .collect();
    let mut nav = Navigator::with_config(config);
    let mut rng = Lcg(7);
    let extent = BLOCKS as f32 * PITCH;
    let mut placed = 0;
    while placed < n {
        // A random point in a street, away from the buildings.
        let p = Vec2::new(rng.next(), rng.next()) * extent - STREET / 2.0;
        let local = (p + STREET / 2.0).rem_euclid(Vec2::splat(PITCH));
        let in_street = |x: f32| !(STREET / 2.0 - 0.5..=STREET / 2.0 + SIDE + 0.5).contains(&x);
        if !(in_street(local.x) || in_street(local.y)) {
            continue;
        }
        let Ok(agent) = world.add_agent(p) else {
            continue;
        };
        // Two different crossings.
        let i = (rng.next() * 16.0) as usize % 16;
        let j = (i + 1 + (rng.next() * 15.0) as usize % 15) % 16;
        let (a, b) = (goals[i], goals[j]);
        nav.set_plan(
            agent,
            AgentPlan {
                goals: vec![Goal::Point(a), Goal::Point(b)],
                on_arrival: OnArrival::Next,
                navigation: Navigation::Roadmap,
                pref_speed: 1.3,
                goal_radius: 1.0,
            },
        );
        placed += 1;
    }
    (world, nav)
}

fn bench_update(c: &mut Criterion) {
    let mut group = c.benchmark_group("city_frame");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    for n in [2_000usize, 10_000] {
        let (world, nav) = city(n);
        group.throughput(Throughput::Elements(n as u64));
        let mut stepped = world.clone();
        group.bench_function(BenchmarkId::new("world_step", n), |b| {
            b.iter(|| stepped.step())
        });
        // Frames as a game runs them, update then step; only the update is timed, so that
        // agents move and time passes between updates as in a real run.
        let (mut updated, mut nav) = (world, nav);
        let mut events = NavEvents::default();
        group.bench_function(BenchmarkId::new("navigator_update", n), |b| {
            b.iter_custom(|iters| {
                let mut spent = Duration::ZERO;
                for _ in 0..iters {
                    events.clear();
                    let start = Instant::now();
                    nav.update(&mut updated, &mut events);
                    spent += start.elapsed();
                    updated.step();
                }
                spent
            })
        });
    }
    group.finish();

    // The first update of a level, which needs the roadmap and its 16 fields: built in the
    // update (build_delay 0), or on worker threads while agents walk straight at their goals
    // (build_delay 2: swapped in two and four updates later).
    let mut group = c.benchmark_group("city_first_update");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    for delay in [0u32, 2] {
        let config = NavConfig {
            build_delay: delay,
            ..NavConfig::default()
        };
        group.bench_function(BenchmarkId::new("build_delay", delay), |b| {
            b.iter_batched(
                || fresh_city(10_000, config),
                |(mut world, mut nav)| {
                    nav.update(&mut world, &mut NavEvents::default());
                    (world, nav)
                },
                BatchSize::PerIteration,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, bench_update);
criterion_main!(benches);
