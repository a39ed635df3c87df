//! Throng mode (the default): symmetric encounters resolve without randomness, overlaps stay
//! tiny at RVO2's large time step, and RVO2's Circle still arrives in about RVO2's time.

mod common;
use common::*;
use throng::core::glam::Vec2;
use throng::core::{AgentHandle, StepParams, World};

/// Largest overlap of any pair, as a fraction of the pair's radius sum.
fn max_penetration_ratio(world: &World) -> f32 {
    let p = world.positions();
    let r = world.radii();
    let mut worst = 0.0f32;
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let sum = r[i] + r[j];
            let overlap = sum - p[i].distance(p[j]);
            worst = worst.max(overlap / sum);
        }
    }
    worst
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn circle_in_throng_mode_arrives_in_rvo2_time_with_tiny_penetration() {
    let r = reference("circle");
    let mut scene = circle_scene(&r.steps[&0]);
    scene
        .world
        .set_step_params(StepParams {
            rvo2_compatible: false,
            ..StepParams::default()
        })
        .unwrap();
    let limit = (3547.0f64 * 1.1) as u64;
    let mut worst = 0.0f32;
    let mut steps = 0;
    while !scene.all_within(1.5) {
        assert!(steps < limit, "not all arrived after {steps} steps");
        scene.set_pref_velocities();
        scene.world.step();
        worst = worst.max(max_penetration_ratio(&scene.world));
        steps += 1;
    }
    let rvo2 = fact(&r, "steps_to_arrival").unwrap();
    eprintln!("Throng mode: {steps} steps (RVO2 here: {rvo2}), max penetration {worst:.4} of the radius sum");
    assert!(worst < 0.01, "max penetration {worst} of the radius sum");
}

fn symmetric_world() -> World {
    let mut w = World::new(StepParams {
        time_step: 0.1,
        ..StepParams::default()
    })
    .unwrap();
    w.set_agent_defaults(throng::AgentParams {
        radius: 0.5,
        max_speed: 2.0,
        neighbor_dist: 10.0,
        max_neighbors: 10,
        time_horizon: 3.0,
        time_horizon_obst: 3.0,
        ..Default::default()
    })
    .unwrap();
    w
}

/// Runs agents to their goals; returns the steps until all are within 0.1 m, or `None`.
fn run(w: &mut World, agents: &[(AgentHandle, Vec2)], max_steps: usize) -> Option<usize> {
    for step in 0..max_steps {
        if agents
            .iter()
            .all(|(h, g)| w.position(*h).unwrap().distance(*g) < 0.1)
        {
            return Some(step);
        }
        for (h, g) in agents {
            let to = *g - w.position(*h).unwrap();
            w.set_pref_velocity(*h, to.clamp_length_max(1.3)).unwrap();
        }
        w.step();
    }
    None
}

fn head_on(rvo2_compatible: bool) -> (Option<usize>, Vec<Vec2>) {
    let mut w = symmetric_world();
    let mut p = *w.step_params();
    p.rvo2_compatible = rvo2_compatible;
    w.set_step_params(p).unwrap();
    let a = w.add_agent(Vec2::new(-5.0, 0.0)).unwrap();
    let b = w.add_agent(Vec2::new(5.0, 0.0)).unwrap();
    let agents = [(a, Vec2::new(5.0, 0.0)), (b, Vec2::new(-5.0, 0.0))];
    let steps = run(&mut w, &agents, 600);
    (steps, w.positions().to_vec())
}

/// The most negative lateral position of the agent walking +x and the most positive of the
/// one walking −x, in the symmetric head-on encounter.
fn head_on_sides() -> (f32, f32) {
    let mut w = symmetric_world();
    let a = w.add_agent(Vec2::new(-5.0, 0.0)).unwrap();
    let b = w.add_agent(Vec2::new(5.0, 0.0)).unwrap();
    let (mut low, mut high) = (0.0f32, 0.0f32);
    for _ in 0..200 {
        for (h, g) in [(a, Vec2::new(5.0, 0.0)), (b, Vec2::new(-5.0, 0.0))] {
            let to = g - w.position(h).unwrap();
            w.set_pref_velocity(h, to.clamp_length_max(1.3)).unwrap();
        }
        w.step();
        low = low.min(w.position(a).unwrap().y);
        high = high.max(w.position(b).unwrap().y);
    }
    (low, high)
}

fn crossing(rvo2_compatible: bool) -> Option<usize> {
    let mut w = symmetric_world();
    let mut p = *w.step_params();
    p.rvo2_compatible = rvo2_compatible;
    w.set_step_params(p).unwrap();
    let starts = [
        Vec2::new(-6.0, 0.0),
        Vec2::new(0.0, -6.0),
        Vec2::new(6.0, 0.0),
        Vec2::new(0.0, 6.0),
    ];
    let agents: Vec<_> = starts
        .iter()
        .map(|s| (w.add_agent(*s).unwrap(), -*s))
        .collect();
    run(&mut w, &agents, 1000)
}

#[test]
fn a_perfectly_symmetric_head_on_pair_resolves_identically_every_run() {
    let (steps, end) = head_on(false);
    let steps = steps.expect("the pair never got past each other");
    // Nothing distinguished the two but the bias: each kept to its own right.
    let sides = head_on_sides();
    assert!(
        sides.0 < -0.1 && sides.1 > 0.1,
        "lateral excursions {sides:?}"
    );
    assert!(steps < 200, "{steps} steps for 10 m at 1.3 m/s");
    let (again, end_again) = head_on(false);
    assert_eq!(again, Some(steps));
    assert_eq!(end, end_again);
}

#[test]
fn four_agents_meeting_at_a_crossing_resolve_in_throng_mode() {
    let steps = crossing(false).expect("the crossing jammed");
    assert!(steps < 300, "{steps} steps");
    assert_eq!(crossing(false), Some(steps), "a second run differs");
}

#[test]
fn rvo2_mode_keeps_rvo2s_symmetric_deadlock() {
    // Pins that the compatible mode really is plain ORCA: four symmetric agents stop face
    // to face in the middle, as in RVO2.
    assert_eq!(crossing(true), None);
}
