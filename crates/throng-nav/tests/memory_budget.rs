//! The navigator's memory budget: flow fields beyond it are not built (their agents follow
//! the roadmap instead, and say so), fields no longer used are dropped first, and a field
//! dropped and rebuilt steers exactly as before.

mod common;

use throng_core::glam::Vec2;
use throng_core::{AgentHandle, ObstacleKind, World};
use throng_nav::{AgentPlan, Goal, NavConfig, NavEvents, Navigation, Navigator, OnArrival};

/// A world of 0.5 m agents with a wall between x = 4 and 5 (y from -6 to 6), so that no
/// agent on the left sees a goal on the right and every flow-field agent needs its field.
fn walled_world() -> World {
    let mut world = common::pedestrian_world(0.5);
    let wall = [
        Vec2::new(4.0, -6.0),
        Vec2::new(5.0, -6.0),
        Vec2::new(5.0, 6.0),
        Vec2::new(4.0, 6.0),
    ];
    world.add_obstacle(&wall, ObstacleKind::Solid).unwrap();
    world
}

/// `n` agents on the left, each with its own goal on the right.
fn place(world: &mut World, nav: &mut Navigator, n: usize) -> Vec<AgentHandle> {
    (0..n)
        .map(|k| {
            let y = 1.5 * k as f32 - 0.75 * (n as f32 - 1.0);
            let a = world.add_agent(Vec2::new(0.0, y)).unwrap();
            let mut plan = AgentPlan::to_point(Vec2::new(10.0, -0.9 * y), 1.2, 0.3);
            plan.navigation = Navigation::FlowField;
            nav.set_plan(a, plan);
            a
        })
        .collect()
}

/// The peak cache of `n` agents' first update, unlimited: a flow grid and `n` fields.
fn first_update_peak(n: usize) -> usize {
    let mut world = walled_world();
    let mut nav = Navigator::new();
    place(&mut world, &mut nav, n);
    nav.update(&mut world, &mut NavEvents::default());
    nav.peak_cache_bytes()
}

#[test]
fn fields_beyond_the_budget_are_not_built_and_their_agents_take_the_roadmap() {
    let one = first_update_peak(1);
    let field = first_update_peak(2) - one;
    assert!(field > 0);
    let grid = one - field;
    // Room for the grid and three fields.
    let budget = grid + 3 * field;
    let config = NavConfig {
        memory_budget: budget,
        ..NavConfig::default()
    };
    let mut world = walled_world();
    let mut nav = Navigator::with_config(config);
    let agents = place(&mut world, &mut nav, 8);
    let mut events = NavEvents::default();
    nav.update(&mut world, &mut events);
    assert_eq!(events.over_budget, agents[3..], "the first three fit");
    assert_eq!(nav.over_budget_count(), 5);
    // The roadmap that the other five follow is tiny next to a field: the caches stay
    // within the budget and that roadmap.
    let flow_part = grid + 3 * field;
    assert!(nav.peak_cache_bytes() >= flow_part);
    assert!(
        nav.peak_cache_bytes() < flow_part + field / 4,
        "peak {} bytes, budget {budget}",
        nav.peak_cache_bytes()
    );
    for _ in 0..600 {
        events.clear();
        world.step();
        nav.update(&mut world, &mut events);
        assert!(events.over_budget.is_empty(), "nobody is switched twice");
    }
    for &a in &agents {
        assert!(nav.finished(a), "agent at {}", world.position(a).unwrap());
    }
}

/// One agent visiting three goals behind the wall in turn, twice round: its trajectory and
/// the navigator's peak cache.
fn tour(budget: usize) -> (Vec<[u32; 2]>, usize, usize) {
    let mut world = walled_world();
    let mut nav = Navigator::with_config(NavConfig {
        memory_budget: budget,
        ..NavConfig::default()
    });
    let a = world.add_agent(Vec2::new(0.0, 0.0)).unwrap();
    let goals = [
        Goal::Point(Vec2::new(9.0, 3.0)),
        Goal::Point(Vec2::new(0.0, -3.0)),
        Goal::Point(Vec2::new(9.0, -3.0)),
        Goal::Point(Vec2::new(0.0, 3.0)),
    ];
    nav.set_plan(
        a,
        AgentPlan {
            goals: goals.to_vec(),
            on_arrival: OnArrival::Next,
            navigation: Navigation::FlowField,
            pref_speed: 1.2,
            goal_radius: 0.3,
        },
    );
    let mut events = NavEvents::default();
    let mut path = Vec::new();
    for _ in 0..1500 {
        nav.update(&mut world, &mut events);
        world.step();
        let p = world.position(a).unwrap();
        path.push([p.x.to_bits(), p.y.to_bits()]);
    }
    assert!(nav.finished(a), "the tour goes round at least once");
    (path, nav.peak_cache_bytes(), nav.over_budget_count())
}

#[test]
fn a_field_dropped_and_rebuilt_steers_bit_for_bit_as_before() {
    let (free, free_peak, _) = tour(usize::MAX);
    let one = first_update_peak(1);
    let field = first_update_peak(2) - one;
    // Room for the grid and one field: each new goal drops the last one's field.
    let (tight, tight_peak, switched) = tour(one);
    assert_eq!(switched, 0);
    assert!(tight_peak <= one, "{tight_peak} > {one}");
    assert!(
        free_peak >= one + 2 * field,
        "unlimited, the fields pile up"
    );
    assert_eq!(tight, free);
}
