//! RVO2's Blocks example with roadmap navigation: 100 agents cross four square blocks to
//! the opposite corners. Straight lines to the goals run through the blocks; the roadmap
//! takes every agent round them. Acceptance: all arrive (within RVO2's own 20 m), and no
//! agent's centre is ever inside a block.

mod common;

use throng_nav::{AgentPlan, NavEvents, Navigation, Navigator};

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn blocks_with_roadmap_all_arrive_and_none_enters_a_block() {
    let (mut world, agents) = common::blocks();
    let mut nav = Navigator::new();
    for &(h, goal) in &agents {
        let mut plan = AgentPlan::to_point(goal, 1.0, 20.0);
        plan.navigation = Navigation::Roadmap;
        nav.set_plan(h, plan);
    }
    let mut events = NavEvents::default();
    let mut arrived_at = None;
    let mut min_clearance = f32::INFINITY;
    for step in 0..10_000u32 {
        nav.update(&mut world, &mut events);
        if agents
            .iter()
            .all(|&(h, g)| world.position(h).unwrap().distance(g) <= 20.0)
        {
            arrived_at = Some(step);
            break;
        }
        world.step();
        for &(h, _) in &agents {
            let p = world.position(h).unwrap();
            assert!(
                !world.obstacles().contains_point(p),
                "step {step}: agent at {p} is inside a block"
            );
            min_clearance = min_clearance.min(world.obstacles().distance_to_edges(p));
        }
    }
    let steps = arrived_at.expect("every agent within 20 m of its goal");
    let worst = agents
        .iter()
        .map(|&(h, g)| world.position(h).unwrap().distance(g))
        .fold(0.0f32, f32::max);
    eprintln!(
        "blocks/roadmap: all 100 within 20 m after {steps} steps ({:.1} s); farthest {worst:.2} m; \
         closest approach to a block {min_clearance:.3} m (radius 2); stalled {}",
        steps as f32 * 0.25,
        nav.stalled_count()
    );
    assert!(min_clearance > 1.5, "{min_clearance}");
}
