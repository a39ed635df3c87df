//! Line of sight against RVO2's `queryVisibility` (radius 0), on the corner cases and on
//! 3 000 random segments, with RVO2's own answers (`tests/data/rvo2/visibility.csv`, made
//! by `tools/rvo2_reference/visibility.py`). Throng departs from RVO2 in one way: a
//! segment wholly inside a solid obstacle is blocked (RVO2 sees through it).

use std::path::Path;
use throng_core::glam::Vec2;
use throng_core::{ObstacleKind, ObstacleSet};

fn data(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/rvo2")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn obstacles() -> ObstacleSet {
    let mut set = ObstacleSet::new();
    for line in data("visibility_obstacles.csv").lines() {
        let points: Vec<Vec2> = line
            .split(';')
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                Vec2::new(x.parse().unwrap(), y.parse().unwrap())
            })
            .collect();
        set.add(&points, ObstacleKind::Solid).unwrap();
    }
    set
}

/// Every query: the segment, the radius and RVO2's answer.
fn queries() -> Vec<(Vec2, Vec2, f32, bool)> {
    data("visibility.csv")
        .lines()
        .skip(1)
        .map(|line| {
            let v: Vec<f32> = line.split(',').map(|x| x.parse().unwrap()).collect();
            (
                Vec2::new(v[0], v[1]),
                Vec2::new(v[2], v[3]),
                v[4],
                v[5] == 1.0,
            )
        })
        .collect()
}

#[test]
fn plain_line_of_sight_is_rvo2s_outside_obstacles_and_blocked_inside() {
    let set = obstacles();
    let (mut agreed, mut inside) = (0, 0);
    for (a, b, radius, rvo2) in queries() {
        if radius != 0.0 {
            continue;
        }
        let ours = set.segment_clear(a, b, 0.0);
        if set.contains_point((a + b) * 0.5) && !set.contains_point(a) {
            // Inside (the corner-to-corner diagonal is one): Throng blocks it.
            assert!(!ours, "{a} → {b} lies inside an obstacle");
            inside += 1;
            continue;
        }
        if set.contains_point(a) || set.contains_point(b) {
            continue;
        }
        assert_eq!(ours, rvo2, "{a} → {b}: RVO2 says {rvo2}");
        agreed += 1;
    }
    assert!(
        agreed > 1000 && inside > 0,
        "{agreed} agreed, {inside} inside"
    );
}

#[test]
fn the_corner_cases_each_as_rvo2_or_blocked_inside() {
    let set = obstacles();
    let v = |x: f32, y: f32| Vec2::new(x, y);
    // Through the square's opposite corners, both diagonals: blocked (RVO2 too).
    assert!(!set.segment_clear(v(-1.0, -1.0), v(3.0, 3.0), 0.0));
    assert!(!set.segment_clear(v(-1.0, 3.0), v(3.0, -1.0), 0.0));
    // Along its diagonal, corner to corner, and wholly inside: blocked (RVO2 sees them).
    assert!(!set.segment_clear(v(0.0, 0.0), v(2.0, 2.0), 0.0));
    assert!(!set.segment_clear(v(0.5, 1.0), v(1.5, 1.0), 0.0));
    assert!(!set.segment_clear(v(0.5, 1.0), v(1.5, 1.0), 0.25));
    // Grazing one corner from outside: blocked (RVO2 too).
    assert!(!set.segment_clear(v(-1.0, 1.0), v(1.0, -1.0), 0.0));
    // Ending on an edge, and passing clear of a corner: visible.
    assert!(set.segment_clear(v(1.0, -1.0), v(1.0, 0.0), 0.0));
    assert!(set.segment_clear(v(-1.0, -0.5), v(3.0, -0.5), 0.0));
    // Along a wall's own line: visible (RVO2 too).
    assert!(set.segment_clear(v(3.0, 3.0), v(7.0, 7.0), 0.0));
}
