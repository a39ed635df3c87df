//! Building guidance round many obstacles: the roadmap of 400 square pillars (1 600
//! corners), the same roadmap rebuilt after one pillar moved, its shortest paths to one
//! goal, and a flow field over the same 106 m square.
//!
//! `cargo bench -p throng-nav --bench guidance`

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use throng_core::glam::Vec2;
use throng_core::{ObstacleKind, ObstacleSet};
use throng_nav::{FlowField, FlowGrid, Goal, Roadmap};

/// `n` × `n` square pillars of side 2 m, 5 m apart.
fn pillars(n: usize) -> ObstacleSet {
    let mut set = ObstacleSet::new();
    for i in 0..n {
        for j in 0..n {
            let c = Vec2::new(5.0 * i as f32, 5.0 * j as f32);
            let (lo, hi) = (c - 1.0, c + 1.0);
            set.add(
                &[lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)],
                ObstacleKind::Solid,
            )
            .expect("a valid square");
        }
    }
    set
}

fn bench_guidance(c: &mut Criterion) {
    let set = pillars(20);
    let goal = Vec2::new(97.5, 97.5);
    let mut group = c.benchmark_group("guidance_400_pillars");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    group.bench_function("roadmap_build", |b| {
        b.iter(|| Roadmap::build(black_box(&set), 0.3, 0.1))
    });
    let map = Roadmap::build(&set, 0.3, 0.1);
    // A door: one pillar in the middle slides by 1 m; the roadmap is rebuilt testing again
    // only the links near it.
    let mut moved = set.clone();
    let before = moved.revision();
    let middle = moved.handle_of(210);
    let c = Vec2::new(5.0 * 10.0 + 1.0, 5.0 * 10.0);
    moved
        .set_vertices(
            middle,
            &[
                c - 1.0,
                Vec2::new(c.x + 1.0, c.y - 1.0),
                c + 1.0,
                Vec2::new(c.x - 1.0, c.y + 1.0),
            ],
        )
        .expect("a valid square");
    let changed = moved.changed_since(before).expect("a solid moved");
    group.bench_function("roadmap_rebuild_one_pillar_moved", |b| {
        b.iter(|| map.rebuild(black_box(&moved), changed))
    });
    group.bench_function("roadmap_field", |b| {
        b.iter(|| map.field(black_box(&set), goal))
    });
    group.bench_function("flow_grid_and_field", |b| {
        b.iter(|| {
            let grid = FlowGrid::new(&set, Vec2::splat(-5.0), Vec2::splat(101.0), 0.15, 0.3);
            FlowField::new(&grid, &Goal::Point(goal))
        })
    });
    group.finish();
}

criterion_group!(benches, bench_guidance);
criterion_main!(benches);
