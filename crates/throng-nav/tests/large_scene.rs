//! A large scene: 400 square pillars (1 600 corners). The roadmap has a node at every
//! corner, its path weaves between the pillars without touching them, and the flow field
//! agrees with it on the distance. (How long building takes: `cargo bench -p throng-nav
//! --bench guidance`.)

use throng_core::glam::Vec2;
use throng_core::ObstacleKind;
use throng_core::ObstacleSet;
use throng_nav::{FlowField, FlowGrid, Goal, Roadmap};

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
            .unwrap();
        }
    }
    set
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn four_hundred_pillars_route_sanely() {
    let set = pillars(20);
    let map = Roadmap::build(&set, 0.3, 0.1);
    let goal = Vec2::new(97.5, 97.5);
    let field = map.field(&set, goal);
    let from = Vec2::new(-2.5, -2.5);
    let path = field
        .path(&map, &set, from)
        .expect("a route through the pillars");
    let length: f32 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
    let straight = from.distance(goal);
    for w in path.windows(2) {
        assert!(set.segment_clear(w[0], w[1], 0.3));
    }
    let grid = FlowGrid::new(&set, Vec2::splat(-5.0), Vec2::splat(101.0), 0.15, 0.3);
    let flow = FlowField::new(&grid, &Goal::Point(goal));
    let s = flow.sample(&grid, from).unwrap();
    assert_eq!(map.nodes().len(), 1600);
    // The diagonal runs through a pillar every 5 m; the path weaves between them.
    assert!(length < straight * 1.05, "{length} vs {straight}");
    assert!(
        (s.distance - length).abs() < 0.05 * length,
        "{} vs {length}",
        s.distance
    );
}
