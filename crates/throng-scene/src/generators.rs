//! Where generated agents start: evenly on a circle, on a (jittered) grid, or uniformly at
//! random in a rectangle.

use crate::rng::Rng;
use std::f32::consts::TAU;
use throng_core::glam::Vec2;

/// `count` points evenly on the circle of `radius` (m) around `center`, counter-clockwise
/// from the positive x axis: point k at angle `(k · 2π) / count`, computed in f32 exactly
/// so, as RVO2's Circle example places its agents.
pub(crate) fn circle(center: Vec2, radius: f32, count: u32) -> impl Iterator<Item = Vec2> {
    (0..count).map(move |k| {
        let angle = (k as f32 * TAU) / count as f32;
        center + radius * Vec2::new(angle.cos(), angle.sin())
    })
}

/// A block of `columns × rows` points `spacing` metres apart with its lower-left point at
/// `origin`, row by row from the bottom (x fastest), each moved by up to `jitter` metres
/// along each axis, uniformly at random from `rng`.
pub(crate) fn grid(
    origin: Vec2,
    columns: u32,
    rows: u32,
    spacing: f32,
    jitter: f32,
    mut rng: Rng,
) -> impl Iterator<Item = Vec2> {
    (0..rows)
        .flat_map(move |row| (0..columns).map(move |col| (col, row)))
        .map(move |(col, row)| {
            let p = origin + Vec2::new(col as f32 * spacing, row as f32 * spacing);
            if jitter > 0.0 {
                p + Vec2::new(rng.range(-jitter, jitter), rng.range(-jitter, jitter))
            } else {
                p
            }
        })
}

/// A point uniformly at random in the rectangle `min`–`max`.
pub(crate) fn random_point(rng: &mut Rng, min: Vec2, max: Vec2) -> Vec2 {
    Vec2::new(rng.range(min.x, max.x), rng.range(min.y, max.y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_matches_rvo2_placement() {
        let points: Vec<Vec2> = circle(Vec2::ZERO, 200.0, 250).collect();
        assert_eq!(points.len(), 250);
        assert_eq!(points[0], Vec2::new(200.0, 0.0));
        let a = 1.0f32 * TAU / 250.0;
        assert_eq!(points[1], Vec2::new(200.0 * a.cos(), 200.0 * a.sin()));
        assert!(points.iter().all(|p| (p.length() - 200.0).abs() < 1e-3));
    }

    #[test]
    fn grid_runs_row_by_row_and_jitter_stays_bounded() {
        let points: Vec<Vec2> = grid(Vec2::new(1.0, 2.0), 3, 2, 0.5, 0.0, Rng::new(0, 0)).collect();
        assert_eq!(
            points,
            [
                Vec2::new(1.0, 2.0),
                Vec2::new(1.5, 2.0),
                Vec2::new(2.0, 2.0),
                Vec2::new(1.0, 2.5),
                Vec2::new(1.5, 2.5),
                Vec2::new(2.0, 2.5)
            ]
        );
        let jittered: Vec<Vec2> = grid(Vec2::ZERO, 10, 10, 1.0, 0.1, Rng::new(3, 0)).collect();
        let plain: Vec<Vec2> = grid(Vec2::ZERO, 10, 10, 1.0, 0.0, Rng::new(3, 0)).collect();
        assert!(jittered
            .iter()
            .zip(&plain)
            .all(|(a, b)| (*a - *b).abs().max_element() <= 0.1));
        assert!(jittered.iter().zip(&plain).any(|(a, b)| a != b));
    }
}
