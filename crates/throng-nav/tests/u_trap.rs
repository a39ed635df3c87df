//! A U-shaped trap between three agents and their goals, open towards the agents. Direct
//! navigation walks into the cup and stalls there (and says so); roadmap and flow-field
//! navigation walk round the U and arrive.

mod common;

use throng_core::glam::Vec2;
use throng_core::{AgentHandle, World};
use throng_nav::{AgentPlan, NavConfig, NavEvents, Navigation, Navigator};

struct Outcome {
    arrived_at: Option<f64>,
    stalled_events: usize,
    stalled_count: usize,
    stalled_at_end: usize,
    closest_x: f32,
}

/// Runs the U-trap for at most `seconds` of simulated time.
fn run(navigation: Navigation, config: NavConfig, seconds: f64) -> Outcome {
    let (mut world, agents) = common::u_trap();
    let mut nav = Navigator::with_config(config);
    for &(h, goal) in &agents {
        let mut plan = AgentPlan::to_point(goal, 1.2, 0.5);
        plan.navigation = navigation;
        nav.set_plan(h, plan);
    }
    let mut events = NavEvents::default();
    let mut outcome = Outcome {
        arrived_at: None,
        stalled_events: 0,
        stalled_count: 0,
        stalled_at_end: 0,
        closest_x: f32::NEG_INFINITY,
    };
    while world.time() < seconds {
        events.clear();
        nav.update(&mut world, &mut events);
        outcome.stalled_events += events.stalled.len();
        if agents.iter().all(|&(h, _)| nav.finished(h)) {
            outcome.arrived_at = Some(world.time());
            break;
        }
        world.step();
        check_outside(&world, &agents);
        for &(h, _) in &agents {
            outcome.closest_x = outcome.closest_x.max(world.position(h).unwrap().x);
        }
    }
    outcome.stalled_count = nav.stalled_count();
    outcome.stalled_at_end = agents.iter().filter(|&&(h, _)| nav.is_stalled(h)).count();
    outcome
}

fn check_outside(world: &World, agents: &[(AgentHandle, Vec2)]) {
    for &(h, _) in agents {
        let p = world.position(h).unwrap();
        assert!(
            !world.obstacles().contains_point(p),
            "agent inside the U at {p}"
        );
    }
}

#[test]
fn direct_navigation_stalls_in_the_u() {
    let out = run(Navigation::Direct, NavConfig::default(), 60.0);
    eprintln!(
        "u-trap/direct: arrived {:?}; {} stall events, {} agents stalled, {} stalled at the end; \
         farthest x {:.2} (the cup's floor is at x = 8)",
        out.arrived_at, out.stalled_events, out.stalled_count, out.stalled_at_end, out.closest_x
    );
    assert_eq!(out.arrived_at, None, "direct agents cannot leave the cup");
    assert!(out.stalled_count > 0);
    assert_eq!(out.stalled_at_end, 3);
    assert!(out.closest_x < 8.0);
}

#[test]
fn roadmap_walks_round_the_u() {
    let out = run(Navigation::Roadmap, NavConfig::default(), 60.0);
    eprintln!(
        "u-trap/roadmap: arrived after {:?} s; {} agents stalled",
        out.arrived_at, out.stalled_count
    );
    assert!(out.arrived_at.is_some());
}

#[test]
fn flow_field_walks_round_the_u() {
    let out = run(Navigation::FlowField, NavConfig::default(), 60.0);
    eprintln!(
        "u-trap/flow field: arrived after {:?} s; {} agents stalled",
        out.arrived_at, out.stalled_count
    );
    assert!(out.arrived_at.is_some());
}

#[test]
fn stalled_direct_agents_are_helped_only_when_asked() {
    let config = NavConfig {
        help_stalled: true,
        ..NavConfig::default()
    };
    let out = run(Navigation::Direct, config, 90.0);
    eprintln!(
        "u-trap/direct with help_stalled: arrived after {:?} s; {} agents stalled first",
        out.arrived_at, out.stalled_count
    );
    assert!(out.stalled_count > 0, "they stall before being helped");
    assert!(out.arrived_at.is_some(), "the roadmap detour gets them out");
}
