//! Measuring one state of a crowd: separations, overlaps and collisions of 10 000 agents,
//! packed as a dense crowd (about 1.5 agents per m²) and scattered (one per 100 m²).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use throng_core::glam::Vec2;
use throng_scene::rng::Rng;
use throng_sim::metrics::SeparationTracker;

fn crowd(n: usize, side: f32) -> (Vec<Vec2>, Vec<f32>, Vec<u32>) {
    let mut rng = Rng::new(3, 0);
    let positions = (0..n)
        .map(|_| Vec2::new(rng.range(0.0, side), rng.range(0.0, side)))
        .collect();
    (positions, vec![0.3; n], (0..n as u32).collect())
}

fn observe(c: &mut Criterion) {
    let mut group = c.benchmark_group("separation_observe");
    for (name, side) in [("dense", 80.0f32), ("scattered", 1000.0)] {
        let (positions, radii, ids) = crowd(10_000, side);
        let mut tracker = SeparationTracker::new();
        group.bench_function(BenchmarkId::new(name, 10_000), |b| {
            b.iter(|| {
                tracker.observe(&positions, &radii, &ids);
                black_box(tracker.min_separation())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, observe);
criterion_main!(benches);
