//! A door in a wall, moved by the game while agents walk: they take it while it is open,
//! go the long way round while it is shut (also one already on its way when it shuts), and
//! take it again once it reopens. Navigation notices the move through the obstacles'
//! revision, though the door keeps its vertex count.

mod common;

use throng_core::glam::Vec2;
use throng_core::{ObstacleHandle, ObstacleKind, World};
use throng_nav::{AgentPlan, NavEvents, Navigation, Navigator};

/// A box from (x0, y0) to (x1, y1), counter-clockwise.
fn block(x0: f32, y0: f32, x1: f32, y1: f32) -> [Vec2; 4] {
    [
        Vec2::new(x0, y0),
        Vec2::new(x1, y0),
        Vec2::new(x1, y1),
        Vec2::new(x0, y1),
    ]
}

/// The door's leaf across its gap (y from −1 to 1), or slid into the wall below it.
fn door(shut: bool) -> [Vec2; 4] {
    if shut {
        block(-0.2, -1.0, 0.2, 1.0)
    } else {
        block(-0.2, -3.0, 0.2, -1.0)
    }
}

/// A 20 m room split at x = 0 by a wall with the door round y = 0 and a far gap from y = 7
/// to 9; the door starts open.
fn level() -> (World, ObstacleHandle) {
    let mut world = common::pedestrian_world(0.3);
    let room = [
        Vec2::new(-10.0, -10.0),
        Vec2::new(-10.0, 10.0),
        Vec2::new(10.0, 10.0),
        Vec2::new(10.0, -10.0),
    ];
    world.add_obstacle(&room, ObstacleKind::Boundary).unwrap();
    for (y0, y1) in [(-10.0, -1.0), (1.0, 7.0), (9.0, 10.0)] {
        world
            .add_obstacle(&block(-0.2, y0, 0.2, y1), ObstacleKind::Solid)
            .unwrap();
    }
    let door = world
        .add_obstacle(&door(false), ObstacleKind::Solid)
        .unwrap();
    (world, door)
}

/// Walks one agent from (−6, 0) to (6, 0) by the roadmap; `during(step, world)` may move
/// the door. Returns where it crossed the wall (y at x = 0).
fn walk(world: &mut World, nav: &mut Navigator, mut during: impl FnMut(u32, &mut World)) -> f32 {
    let h = world.add_agent(Vec2::new(-6.0, 0.0)).unwrap();
    let mut plan = AgentPlan::to_point(Vec2::new(6.0, 0.0), 1.2, 0.3);
    plan.navigation = Navigation::Roadmap;
    nav.set_plan(h, plan);
    let mut events = NavEvents::default();
    let mut crossed = None;
    for step in 0..2000 {
        during(step, world);
        events.clear();
        nav.update(world, &mut events);
        if nav.finished(h) {
            break;
        }
        let before = world.position(h).unwrap();
        world.step();
        let after = world.position(h).unwrap();
        assert!(
            !world.obstacles().contains_point(after),
            "inside a wall at {after}"
        );
        if before.x < 0.0 && after.x >= 0.0 {
            crossed = Some(after.y);
        }
    }
    assert!(nav.finished(h), "the agent did not arrive");
    nav.remove(h);
    world.remove_agent(h).unwrap();
    crossed.expect("the agent crossed the wall")
}

#[test]
fn agents_take_a_door_while_it_is_open_and_go_round_while_it_is_shut() {
    let (mut world, handle) = level();
    let mut nav = Navigator::new();
    let through_door = |y: f32| y.abs() < 1.0;
    let round_the_end = |y: f32| (7.0..9.0).contains(&y);

    let y = walk(&mut world, &mut nav, |_, _| {});
    assert!(through_door(y), "open: crossed at y = {y}");

    world.set_obstacle_vertices(handle, &door(true)).unwrap();
    let y = walk(&mut world, &mut nav, |_, _| {});
    assert!(round_the_end(y), "shut: crossed at y = {y}");
    // What a game would draw: the first waypoint of a walk round the wall is a node by the
    // far gap, not the goal.
    let h = world.add_agent(Vec2::new(-6.0, 0.0)).unwrap();
    let mut plan = AgentPlan::to_point(Vec2::new(6.0, 0.0), 1.2, 0.3);
    plan.navigation = Navigation::Roadmap;
    nav.set_plan(h, plan);
    assert_eq!(nav.waypoint(h), None, "no update yet");
    nav.update(&mut world, &mut NavEvents::default());
    let w = nav.waypoint(h).expect("a waypoint");
    assert!(w.y > 5.0 && w.x < 0.5, "first waypoint {w}");
    nav.remove(h);
    world.remove_agent(h).unwrap();
    assert_eq!(nav.waypoint(h), None);

    world.set_obstacle_vertices(handle, &door(false)).unwrap();
    let y = walk(&mut world, &mut nav, |_, _| {});
    assert!(through_door(y), "reopened: crossed at y = {y}");

    // Shut in the face of an agent already heading for it.
    let y = walk(&mut world, &mut nav, |step, w| {
        if step == 20 {
            w.set_obstacle_vertices(handle, &door(true)).unwrap();
        }
    });
    assert!(round_the_end(y), "shut on the way: crossed at y = {y}");

    // Removed altogether, the gap is open again.
    world.remove_obstacle(handle).unwrap();
    let y = walk(&mut world, &mut nav, |_, _| {});
    assert!(through_door(y), "removed: crossed at y = {y}");
    assert!(world.remove_obstacle(handle).is_err());
}
