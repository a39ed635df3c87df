//! The navigator steers agents in parallel: its results, and the events it reports, are
//! bitwise the same on 1, 2 and 16 threads, with roadmap, flow-field and direct agents, a
//! memory budget that drops and refuses fields, goal sequences and removals.

mod common;

use throng_core::glam::Vec2;
use throng_core::{ObstacleKind, World};
use throng_nav::{AgentPlan, Goal, NavConfig, NavEvents, Navigation, Navigator, OnArrival};

/// A 3 × 3 grid of pillars with 48 agents crossing it in every navigation mode, some
/// leaving at their goal, some patrolling, run for `steps` steps on `threads` threads.
/// Returns every position's bits after each step and every event, as text.
fn run(threads: usize, steps: usize) -> (Vec<(u32, u32)>, String) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut world: World = common::pedestrian_world(0.3);
        for i in 0..3 {
            for j in 0..3 {
                let c = Vec2::new(6.0 * i as f32, 6.0 * j as f32);
                let (lo, hi) = (c - 1.5, c + 1.5);
                world
                    .add_obstacle(
                        &[lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)],
                        ObstacleKind::Solid,
                    )
                    .unwrap();
            }
        }
        // Room for the flow grid and a few fields only: fields are dropped and refused.
        let mut nav = Navigator::with_config(NavConfig {
            memory_budget: 3_000_000,
            ..NavConfig::default()
        });
        for k in 0..48 {
            let t = k as f32 / 48.0 * std::f32::consts::TAU;
            let from = Vec2::new(6.0, 6.0) + 12.0 * Vec2::new(t.cos(), t.sin());
            let to = Vec2::new(12.0, 12.0) - from;
            let a = world.add_agent(from).unwrap();
            nav.set_plan(
                a,
                AgentPlan {
                    goals: vec![
                        Goal::Point(to),
                        Goal::Circle {
                            center: from,
                            radius: 1.0,
                        },
                    ],
                    on_arrival: [OnArrival::Remove, OnArrival::Next, OnArrival::Stop][k % 3],
                    navigation: [
                        Navigation::Roadmap,
                        Navigation::FlowField,
                        Navigation::Direct,
                    ][k % 3],
                    pref_speed: 1.3,
                    goal_radius: 0.5,
                },
            );
        }
        let mut positions = Vec::new();
        let mut log = String::new();
        let mut events = NavEvents::default();
        for _ in 0..steps {
            events.clear();
            nav.update(&mut world, &mut events);
            log.push_str(&format!("{events:?}\n"));
            world.step();
            positions.extend(
                world
                    .positions()
                    .iter()
                    .map(|p| (p.x.to_bits(), p.y.to_bits())),
            );
        }
        (positions, log)
    })
}

#[test]
#[cfg_attr(debug_assertions, ignore = "450 steps: run in release")]
fn navigation_is_the_same_on_any_number_of_threads() {
    let one = run(1, 450);
    // The scene is a real test: agents reach goals, leave and are refused fields.
    for needle in [
        "reached: [(AgentHandle",
        "finished: [AgentHandle",
        "removed: [AgentHandle",
        "over_budget: [AgentHandle",
    ] {
        assert!(one.1.contains(needle), "no {needle} in\n{}", one.1);
    }
    for threads in [2, 16] {
        let other = run(threads, 450);
        assert!(one.0 == other.0, "positions differ on {threads} threads");
        assert_eq!(one.1, other.1, "events differ on {threads} threads");
    }
}
