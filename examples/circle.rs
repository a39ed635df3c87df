//! RVO2's Circle example: 250 agents on a circle of radius 200, each walking to the
//! antipodal point. Prints progress and the number of steps until all have arrived.
//!
//! `cargo run --release --example circle`

use std::time::Instant;
use throng::core::{abs_sq, normalize};
use throng::{glam::Vec2, AgentParams, StepParams, World};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // RVO2's exact behaviour; `StepParams::default()` would add Throng's improvements
    // (symmetry bias, overlap separation), which arrive sooner with fewer overlaps.
    let mut world = World::new(StepParams::rvo2(0.25))?;
    world.set_agent_defaults(AgentParams::RVO2_CIRCLE)?;
    let n = 250;
    let mut agents = Vec::with_capacity(n);
    for i in 0..n {
        let angle = i as f32 * std::f32::consts::TAU / n as f32;
        let position = 200.0 * Vec2::new(angle.cos(), angle.sin());
        agents.push((world.add_agent(position)?, -position));
    }
    let start = Instant::now();
    let radius_sq = 1.5f32 * 1.5;
    loop {
        let arrived = agents
            .iter()
            .filter(|(h, goal)| abs_sq(world.position(*h).unwrap() - *goal) <= radius_sq)
            .count();
        if world.steps() % 500 == 0 || arrived == n {
            println!(
                "step {:>5}  t = {:>7.2} s  arrived {arrived:>3}/{n}",
                world.steps(),
                world.time()
            );
        }
        if arrived == n {
            break;
        }
        for (h, goal) in &agents {
            let to_goal = *goal - world.position(*h)?;
            let pref = if abs_sq(to_goal) > 1.0 {
                normalize(to_goal)
            } else {
                to_goal
            };
            world.set_pref_velocity(*h, pref)?;
        }
        world.step();
    }
    println!(
        "all {n} agents arrived after {} steps ({:.1} s simulated, {:.2} s wall clock)",
        world.steps(),
        world.time(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
