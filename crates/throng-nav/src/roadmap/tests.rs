//! Unit tests of `roadmap`.

use super::*;
use throng_core::ObstacleKind;

fn square(set: &mut ObstacleSet, min: Vec2, max: Vec2) {
    set.add(
        &[min, Vec2::new(max.x, min.y), max, Vec2::new(min.x, max.y)],
        ObstacleKind::Solid,
    )
    .unwrap();
}

fn length(path: &[Vec2]) -> f32 {
    path.windows(2).map(|w| w[0].distance(w[1])).sum()
}

#[test]
fn square_gets_four_mitre_nodes_linked_round_its_sides() {
    let mut set = ObstacleSet::new();
    square(&mut set, Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0));
    let map = Roadmap::build(&set, 0.5, 0.1);
    assert_eq!(map.nodes().len(), 4);
    for n in map.nodes() {
        assert!((n.abs() - Vec2::splat(1.6)).length() < 1e-5, "{n}");
    }
    // Each corner sees its two neighbours; the diagonals cross the square.
    assert_eq!(map.link_count(), 4);
}

#[test]
fn path_goes_round_a_square_not_through_it() {
    let mut set = ObstacleSet::new();
    square(&mut set, Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0));
    let map = Roadmap::build(&set, 0.5, 0.1);
    let goal = Vec2::new(5.0, 0.0);
    let field = map.field(&set, goal);
    let from = Vec2::new(-5.0, 0.0);
    let path = field.path(&map, &set, from).unwrap();
    // Round one side: from, two corners, goal.
    assert_eq!(path.len(), 4, "{path:?}");
    assert_eq!(path[0], from);
    assert_eq!(*path.last().unwrap(), goal);
    for w in path.windows(2) {
        assert!(set.segment_clear(w[0], w[1], 0.5), "{} → {}", w[0], w[1]);
    }
    let shortest = 2.0 * Vec2::new(-5.0, 0.0).distance(Vec2::new(-1.6, 1.6)) + 3.2;
    assert!((length(&path) - shortest).abs() < 1e-4, "{}", length(&path));
    // Symmetric choice resolved by node index, the same every time.
    assert_eq!(field.path(&map, &set, from).unwrap(), path);
}

#[test]
fn no_path_through_walls() {
    // A closed room (boundary) with a solid pillar inside; a goal outside the room is
    // unreachable, a goal behind the pillar is reached round it.
    let mut set = ObstacleSet::new();
    set.add(
        &[
            Vec2::new(-10.0, -10.0),
            Vec2::new(-10.0, 10.0),
            Vec2::new(10.0, 10.0),
            Vec2::new(10.0, -10.0),
        ],
        ObstacleKind::Boundary,
    )
    .unwrap();
    square(&mut set, Vec2::new(-2.0, -2.0), Vec2::new(2.0, 2.0));
    let map = Roadmap::build(&set, 0.5, 0.1);
    // The room's corners are not convex from inside: only the pillar's four nodes.
    assert_eq!(map.nodes().len(), 4);
    let outside = map.field(&set, Vec2::new(20.0, 0.0));
    assert!((0..4).all(|i| outside.distance(i).is_infinite()));
    assert!(outside.path(&map, &set, Vec2::new(-5.0, 0.0)).is_none());
    let behind = map.field(&set, Vec2::new(5.0, 0.0));
    let path = behind.path(&map, &set, Vec2::new(-5.0, 0.0)).unwrap();
    assert_eq!(path.len(), 4);
    assert!(path.iter().all(|p| p.x.abs() < 10.0 && p.y.abs() < 10.0));
}

#[test]
fn thin_wall_is_walked_round_its_ends() {
    let mut set = ObstacleSet::new();
    set.add(
        &[Vec2::new(0.0, -3.0), Vec2::new(0.0, 3.0)],
        ObstacleKind::Solid,
    )
    .unwrap();
    let map = Roadmap::build(&set, 0.5, 0.1);
    assert_eq!(map.nodes().len(), 4);
    let field = map.field(&set, Vec2::new(4.0, 0.0));
    let path = field.path(&map, &set, Vec2::new(-4.0, 0.0)).unwrap();
    assert_eq!(path.len(), 4, "{path:?}");
    assert!(path[1].y.abs() > 3.0 && path[2].y.abs() > 3.0);
    assert!(path[1].x < 0.0 && path[2].x > 0.0);
}
