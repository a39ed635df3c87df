//! Following a roadmap path with remembered lines of sight gives exactly what testing
//! every line again gives, and a look bounded by a node the agent sees finds exactly what
//! a look at every node finds.

use proptest::prelude::*;
use throng_core::glam::Vec2;
use throng_core::{ObstacleKind, ObstacleSet};
use throng_nav::{Roadmap, Sight, WaypointQuery, TO_GOAL};

/// 3 × 3 square pillars of side 3 m, 6 m apart, centred on (6, 6).
fn pillars() -> ObstacleSet {
    let mut set = ObstacleSet::new();
    for i in 0..3 {
        for j in 0..3 {
            let c = Vec2::new(6.0 * i as f32, 6.0 * j as f32);
            let (lo, hi) = (c - 1.5, c + 1.5);
            set.add(
                &[lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)],
                ObstacleKind::Solid,
            )
            .unwrap();
        }
    }
    set
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn remembered_sight_and_bounded_looks_change_nothing(
        start in (-4.0f32..16.0, -4.0f32..16.0),
        goal in (-4.0f32..16.0, -4.0f32..16.0),
        walk in proptest::collection::vec((0.0f32..std::f32::consts::TAU, 0.0f32..0.6), 1..80),
    ) {
        let set = pillars();
        let radius = 0.3;
        let map = Roadmap::build(&set, radius, 0.1);
        let goal = Vec2::new(goal.0, goal.1);
        prop_assume!(!set.contains_point(goal));
        let field = map.field(&set, goal);
        let mut p = Vec2::new(start.0, start.1);
        prop_assume!(!set.contains_point(p) && set.distance_to_edges_near(p, radius) >= radius);
        let mut scratch = throng_nav::WaypointScratch::default();
        let mut memo: Option<Sight> = None;
        for (angle, step) in walk {
            let next = p + step * Vec2::new(angle.cos(), angle.sin());
            if !set.contains_point(next) && set.distance_to_edges_near(next, radius) >= radius {
                p = next;
            }
            let query = WaypointQuery { from: p, target: goal, clearance: 0.9 * radius, avoid: None };
            let full = map.waypoint(&field, &set, query, &mut scratch);
            if let Some(sight) = memo.as_mut() {
                let mut fresh = Sight::new(sight.node(), sight.plain());
                let remembered = map.follow(&field, &set, query, sight);
                let tested = map.follow(&field, &set, query, &mut fresh);
                prop_assert_eq!(remembered, tested, "at {}", p);
                prop_assert_eq!(sight.node(), fresh.node());
                match remembered {
                    None => memo = None,
                    Some(f) => {
                        if let (Some(seen), false) = (f.seen, sight.plain()) {
                            let bounded = map.waypoint_seeing(&field, &set, query, seen, &mut scratch);
                            prop_assert_eq!(bounded, full, "at {} seeing {}", p, seen);
                        }
                    }
                }
            }
            if memo.is_none() {
                memo = full.map(|w| Sight::new(w.node.unwrap_or(TO_GOAL), w.plain));
            }
        }
    }
}
