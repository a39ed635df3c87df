//! Unit tests of `flow_field`.

use super::*;

fn walled_box() -> ObstacleSet {
    // A 20 m × 10 m room with a pillar in the middle.
    let mut set = ObstacleSet::new();
    set.add(
        &[
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 10.0),
            Vec2::new(20.0, 10.0),
            Vec2::new(20.0, 0.0),
        ],
        ObstacleKind::Boundary,
    )
    .unwrap();
    set.add(
        &[
            Vec2::new(9.0, 2.0),
            Vec2::new(11.0, 2.0),
            Vec2::new(11.0, 8.0),
            Vec2::new(9.0, 8.0),
        ],
        ObstacleKind::Solid,
    )
    .unwrap();
    set
}

fn grid() -> FlowGrid {
    FlowGrid::new(
        &walled_box(),
        Vec2::new(-1.0, -1.0),
        Vec2::new(21.0, 11.0),
        0.25,
        0.5,
    )
}

#[test]
fn walls_pillar_and_outside_are_blocked() {
    let g = grid();
    let blocked = |p: Vec2| {
        let (ix, iy) = g.cell_at(p).unwrap();
        g.is_blocked(ix, iy)
    };
    assert!(blocked(Vec2::new(-0.5, 5.0)), "outside the room");
    assert!(blocked(Vec2::new(0.3, 5.0)), "within the radius of a wall");
    assert!(!blocked(Vec2::new(0.7, 5.0)));
    assert!(blocked(Vec2::new(10.0, 5.0)), "inside the pillar");
    assert!(blocked(Vec2::new(8.7, 5.0)), "next to the pillar");
    assert!(!blocked(Vec2::new(5.0, 5.0)));
}

#[test]
fn distance_grows_away_from_the_goal_and_blocked_cells_are_unreachable() {
    let g = grid();
    let goal = Goal::Point(Vec2::new(18.0, 5.0));
    let f = FlowField::new(&g, &goal);
    let d = |p: Vec2| {
        let (ix, iy) = g.cell_at(p).unwrap();
        f.distance(&g, ix, iy)
    };
    assert!(d(Vec2::new(18.0, 5.0)) < 0.25);
    assert!(d(Vec2::new(16.0, 5.0)) < d(Vec2::new(14.0, 5.0)));
    assert!(d(Vec2::new(14.0, 5.0)) < d(Vec2::new(12.0, 9.0)));
    // Straight-line distances where nothing is in the way, within 5 %.
    let straight = d(Vec2::new(13.0, 5.0));
    assert!((straight - 5.0).abs() < 0.25, "{straight}");
    // Round the pillar (9..11 × 2..8, inflated by 0.5) the distance exceeds the
    // straight line.
    let behind = d(Vec2::new(5.0, 5.0));
    assert!(behind > 13.0 + 0.5, "{behind}");
    for iy in 0..g.height() {
        for ix in 0..g.width() {
            if g.is_blocked(ix, iy) {
                assert!(f.distance(&g, ix, iy).is_infinite());
            } else {
                assert!(f.distance(&g, ix, iy).is_finite(), "({ix}, {iy})");
            }
        }
    }
}

#[test]
fn gradient_points_round_the_pillar() {
    let g = grid();
    let f = FlowField::new(&g, &Goal::Point(Vec2::new(18.0, 5.0)));
    // Straight behind the pillar the direct heading (+x) runs into it: the field turns
    // the agent up or down to go round.
    let s = f.sample(&g, Vec2::new(7.0, 5.0)).unwrap();
    assert!(s.direction.y.abs() > 0.5, "{:?}", s.direction);
    // Off to the side, the field heads forward.
    let s = f.sample(&g, Vec2::new(7.0, 9.0)).unwrap();
    assert!(s.direction.x > 0.5, "{:?}", s.direction);
    // Following the field from behind the pillar reaches the goal without entering a
    // blocked cell.
    let mut p = Vec2::new(3.0, 5.0);
    for _ in 0..400 {
        let Some(s) = f.sample(&g, p) else { break };
        if s.distance < 0.3 {
            break;
        }
        p += 0.1 * s.direction;
        let (ix, iy) = g.cell_at(p).unwrap();
        assert!(!g.is_blocked(ix, iy), "walked into a blocked cell at {p}");
    }
    assert!(p.distance(Vec2::new(18.0, 5.0)) < 0.5, "{p}");
}

#[test]
fn region_goals_seed_every_free_cell_inside() {
    let g = grid();
    let goal = Goal::Rect {
        min: Vec2::new(15.0, 0.0),
        max: Vec2::new(20.0, 10.0),
    };
    let f = FlowField::new(&g, &goal);
    let (ix, iy) = g.cell_at(Vec2::new(17.0, 5.0)).unwrap();
    assert_eq!(f.distance(&g, ix, iy), 0.0);
    let (ix, iy) = g.cell_at(Vec2::new(13.0, 9.0)).unwrap();
    assert!((f.distance(&g, ix, iy) - 2.0).abs() < 0.2);
}

#[test]
fn cell_size_follows_the_radius_and_the_cell_budget() {
    let c = FlowFieldConfig::default();
    assert_eq!(c.cell_for(0.3, Vec2::splat(10.0)), 0.15);
    assert_eq!(c.cell_for(2.0, Vec2::splat(10.0)), 1.0);
    let coarse = FlowFieldConfig {
        max_cells: 100,
        ..c
    };
    assert!((coarse.cell_for(0.3, Vec2::splat(10.0)) - 1.0).abs() < 1e-6);
}
