//! Spawning a crowd: one spawner releases N agents at once into a square with a pillar, at
//! the same density for every N (about one agent per 9 m²). Each free-place test asks a
//! `DiscIndex` of the agents placed so far, so the time grows about linearly with N; it
//! includes the first observed state (navigation and metrics of the N agents).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::path::Path;
use throng_scene::{parse_str, Format};
use throng_sim::Simulation;

fn scene(n: u32) -> throng_scene::Scene {
    let side = 3.0 * (n as f32).sqrt();
    let (a, b) = (side * 0.45, side * 0.55);
    let text = format!(
        r#"
[simulation]
time_step = 0.25
max_steps = 10

[[obstacles]]
vertices = [[{a}, {a}], [{b}, {a}], [{b}, {b}], [{a}, {b}]]

[[spawners]]
region = {{ rect = {{ min = [0.0, 0.0], max = [{side}, {side}] }} }}
rate = 1000000.0
count = {n}
radius = 0.5
neighbor_dist = 2.0
max_neighbors = 4
goal = [0.0, 0.0]
"#
    );
    match parse_str(&text, Format::Toml, Path::new("spawn.toml")) {
        Ok(scene) => scene,
        Err(e) => panic!("the benchmark scene is invalid: {e}"),
    }
}

fn spawn(c: &mut Criterion) {
    let mut group = c.benchmark_group("spawn");
    group.sample_size(10);
    for n in [10_000u32, 30_000, 100_000] {
        let scene = scene(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &scene, |bench, scene| {
            bench.iter(|| {
                let mut sim = Simulation::new(scene).expect("a valid scene");
                // State 0 releases two agents; the first step releases the rest.
                sim.step().expect("a step");
                assert_eq!(sim.world().len(), n as usize);
                black_box(sim.world().len())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, spawn);
criterion_main!(benches);
