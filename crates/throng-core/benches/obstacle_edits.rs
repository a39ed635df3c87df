//! Editing the obstacles of a live level: 10 000 boxes added one by one, and one box
//! removed, moved or reshaped among 10 000 (the first, so that every vertex after it moves
//! along: the worst case).
//!
//! `cargo bench -p throng-core --bench obstacle_edits`

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use std::hint::black_box;
use throng_core::glam::Vec2;
use throng_core::{ObstacleKind, ObstacleSet};

/// Box `k` of a 100 × 100 lattice, 1 m boxes 3 m apart.
fn lattice_box(k: usize) -> [Vec2; 4] {
    let (x, y) = ((k % 100) as f32 * 3.0, (k / 100) as f32 * 3.0);
    [
        Vec2::new(x, y),
        Vec2::new(x + 1.0, y),
        Vec2::new(x + 1.0, y + 1.0),
        Vec2::new(x, y + 1.0),
    ]
}

fn lattice(n: usize) -> ObstacleSet {
    let mut set = ObstacleSet::new();
    for k in 0..n {
        set.add(&lattice_box(k), ObstacleKind::Solid).unwrap();
    }
    set
}

fn edits(c: &mut Criterion) {
    let mut group = c.benchmark_group("obstacle_edits");
    group.sample_size(10);
    group.bench_function("add_10000_one_by_one", |b| {
        b.iter(|| black_box(lattice(10_000)))
    });
    let set = lattice(10_000);
    group.sample_size(50);
    group.bench_function("remove_first_of_10000", |b| {
        b.iter_batched_ref(
            || set.clone(),
            |s| s.remove(s.handle_of(0)).unwrap(),
            BatchSize::LargeInput,
        )
    });
    let moved = lattice_box(0).map(|v| v + Vec2::new(0.5, 1.5));
    group.bench_function("move_first_of_10000", |b| {
        b.iter_batched_ref(
            || set.clone(),
            |s| s.set_vertices(s.handle_of(0), &moved).unwrap(),
            BatchSize::LargeInput,
        )
    });
    let triangle = [Vec2::ZERO, Vec2::new(1.0, 0.0), Vec2::new(0.5, 1.0)];
    group.bench_function("reshape_first_of_10000", |b| {
        b.iter_batched_ref(
            || set.clone(),
            |s| s.set_vertices(s.handle_of(0), &triangle).unwrap(),
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(benches, edits);
criterion_main!(benches);
