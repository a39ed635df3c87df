//! Bottleneck evacuation: 500 agents leave a 26 m × 22 m room through a 2 m door, guided
//! by one shared flow field to a region beyond the door, and leave the world there
//! (`on_arrival = remove`). Acceptance: all leave; the flow (agents per second through the
//! door) is reported.

mod common;

use std::time::Instant;
use throng_nav::{AgentPlan, Goal, NavEvents, Navigation, Navigator, OnArrival};

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn five_hundred_leave_through_a_two_metre_door() {
    let (mut world, agents) = common::evacuation();
    let (min, max) = common::exit_region();
    let mut nav = Navigator::new();
    for &h in &agents {
        nav.set_plan(
            h,
            AgentPlan {
                goals: vec![Goal::Rect { min, max }],
                on_arrival: OnArrival::Remove,
                navigation: Navigation::FlowField,
                pref_speed: 1.3,
                goal_radius: 0.5,
            },
        );
    }
    let dt = world.step_params().time_step as f64;
    let mut events = NavEvents::default();
    let mut removed = 0;
    let mut through_door: Vec<f64> = Vec::new();
    let mut outside = vec![false; agents.len()];
    let mut max_inside_walls = 0usize;
    let started = Instant::now();
    let mut steps = 0u64;
    while removed < agents.len() && steps < 20_000 {
        events.clear();
        nav.update(&mut world, &mut events);
        removed += events.removed.len();
        if removed == agents.len() {
            break;
        }
        world.step();
        steps += 1;
        let mut inside_walls = 0;
        for (k, &h) in agents.iter().enumerate() {
            let Ok(p) = world.position(h) else { continue };
            if !outside[k] && p.x > common::ROOM.x + 0.5 {
                outside[k] = true;
                through_door.push(world.time());
            }
            if world.obstacles().contains_point(p) {
                inside_walls += 1;
            }
        }
        max_inside_walls = max_inside_walls.max(inside_walls);
    }
    let wall = started.elapsed();
    assert_eq!(removed, agents.len(), "all leave within {steps} steps");
    assert!(world.is_empty());
    assert_eq!(max_inside_walls, 0, "no agent's centre inside a wall");
    // Flow through the door while the queue lasts: between the 10th and the 490th exit.
    through_door.sort_by(f64::total_cmp);
    let (a, b) = (through_door[9], through_door[489]);
    let flow = 480.0 / (b - a);
    eprintln!(
        "evacuation: 500 agents out in {steps} steps ({:.1} s simulated, {:.2} s wall); \
         flow {flow:.2} agents/s through the 2 m door ({:.2} agents/(m·s)); \
         first out at {:.1} s, last at {:.1} s; stalled agents {}",
        steps as f64 * dt,
        wall.as_secs_f64(),
        flow / 2.0,
        through_door[0],
        through_door[499],
        nav.stalled_count()
    );
    assert!(flow > 0.5, "{flow}");
}
