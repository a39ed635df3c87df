//! RVO2's and the HRVO library's Circle: 250 agents of radius 1.5 m on a circle of 200 m,
//! each walking to the antipode at 1 m/s (top speed 2 m/s), 0.25 s steps, 10 neighbours
//! within 15 m; done when every agent is within 1.5 m of its goal. Run by HRVO robots
//! (this crate's planner) and by ORCA (Throng's core, in Throng mode and in RVO2 mode).
//!
//! ```text
//! cargo run --release -p throng-robot --example hrvo_circle [-- AGENTS]
//! ```

use glam::DVec2;
use std::time::Instant;
use throng_core::glam::Vec2;
use throng_core::{AgentParams, StepParams, World};
use throng_robot::planner::{Observation, PlannerDesc};
use throng_robot::sensor::{CrowdView, NeighborSensor};
use throng_robot::{Command, Holonomic, Model, Pose, Robot, RobotDesc};

const RADIUS: f64 = 1.5;
const DT: f64 = 0.25;
const MAX_STEPS: usize = 20_000;

struct Outcome {
    steps: usize,
    min_gap: f64,
    overlap_steps: usize,
    secs: f64,
}

fn starts(n: usize) -> Vec<DVec2> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            DVec2::new(200.0 * a.cos(), 200.0 * a.sin())
        })
        .collect()
}

/// The smallest gap between discs, and whether any two overlap (a grid would be faster;
/// this is the measurement, not the simulation).
fn gaps(pos: &[DVec2]) -> (f64, bool) {
    let mut min = f64::INFINITY;
    for i in 0..pos.len() {
        for j in i + 1..pos.len() {
            min = min.min(pos[i].distance(pos[j]) - 2.0 * RADIUS);
        }
    }
    (min, min < 0.0)
}

fn hrvo(n: usize, name: &str) -> Outcome {
    let model = Model::Holonomic(Holonomic {
        max_speed: 2.0,
        max_accel: f64::INFINITY,
    });
    let s = starts(n);
    let mut robots: Vec<Robot> = s
        .iter()
        .map(|p| {
            Robot::new(&RobotDesc {
                model,
                radius: RADIUS,
                preferred_speed: 1.0,
                start: Pose::new(p.x, p.y, 0.0),
                ..RobotDesc::default()
            })
            .unwrap()
        })
        .collect();
    let goals: Vec<DVec2> = s.iter().map(|p| -*p).collect();
    let mut planners: Vec<_> = (0..n)
        .map(|_| PlannerDesc::from_name(name).unwrap().build().unwrap())
        .collect();
    let sensor = NeighborSensor {
        range: 15.0,
        max_neighbors: 10,
    };
    let radii = vec![RADIUS as f32; n];
    let mut seen = Vec::new();
    let (mut min_gap, mut overlap_steps, mut secs) = (f64::INFINITY, 0, 0.0);
    for step in 0..MAX_STEPS {
        let t0 = Instant::now();
        let pos: Vec<Vec2> = robots.iter().map(|r| r.position().as_vec2()).collect();
        let vel: Vec<Vec2> = robots.iter().map(|r| r.velocity().as_vec2()).collect();
        let mut commands: Vec<Command> = Vec::with_capacity(n);
        for i in 0..n {
            let view = CrowdView {
                positions: &pos,
                radii: &radii,
                velocities: &vel,
                skip: Some(i),
            };
            sensor.sense(robots[i].position(), &view, &mut seen);
            let obs = Observation {
                goal: Some(goals[i]),
                neighbors: &seen,
                step: step as u64,
                robot_id: i as u64,
                ..Observation::new(&robots[i], DT)
            };
            commands.push(planners[i].plan(&obs));
        }
        for (r, c) in robots.iter_mut().zip(commands) {
            r.set_command(c).unwrap();
            r.step(DT).unwrap();
        }
        secs += t0.elapsed().as_secs_f64();
        let p: Vec<DVec2> = robots.iter().map(|r| r.position()).collect();
        let (g, o) = gaps(&p);
        min_gap = min_gap.min(g);
        overlap_steps += o as usize;
        if p.iter().zip(&goals).all(|(a, b)| a.distance(*b) < RADIUS) {
            return Outcome {
                steps: step + 1,
                min_gap,
                overlap_steps,
                secs,
            };
        }
    }
    Outcome {
        steps: MAX_STEPS,
        min_gap,
        overlap_steps,
        secs,
    }
}

fn orca(n: usize, rvo2: bool) -> Outcome {
    let params = if rvo2 {
        StepParams::rvo2(DT as f32)
    } else {
        StepParams {
            time_step: DT as f32,
            ..StepParams::default()
        }
    };
    let mut world = World::new(params).unwrap();
    world.set_agent_defaults(AgentParams::RVO2_CIRCLE).unwrap();
    let s = starts(n);
    for p in &s {
        world.add_agent(p.as_vec2()).unwrap();
    }
    let goals: Vec<Vec2> = s.iter().map(|p| (-*p).as_vec2()).collect();
    let (mut min_gap, mut overlap_steps, mut secs) = (f64::INFINITY, 0, 0.0);
    for step in 0..MAX_STEPS {
        let t0 = Instant::now();
        let prefs: Vec<Vec2> = world
            .positions()
            .iter()
            .zip(&goals)
            .map(|(p, g)| {
                let to = *g - *p;
                // RVO2's Circle: the unit vector towards the goal, or the rest of the way.
                if to.length_squared() > 1.0 {
                    to.normalize()
                } else {
                    to
                }
            })
            .collect();
        world
            .set_pref_velocities(0, &prefs)
            .expect("finite preferred velocities");
        world.step();
        secs += t0.elapsed().as_secs_f64();
        let p: Vec<DVec2> = world.positions().iter().map(|p| p.as_dvec2()).collect();
        let (g, o) = gaps(&p);
        min_gap = min_gap.min(g);
        overlap_steps += o as usize;
        if p.iter()
            .zip(&goals)
            .all(|(a, b)| a.distance(b.as_dvec2()) < RADIUS)
        {
            return Outcome {
                steps: step + 1,
                min_gap,
                overlap_steps,
                secs,
            };
        }
    }
    Outcome {
        steps: MAX_STEPS,
        min_gap,
        overlap_steps,
        secs,
    }
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(250);
    println!("Circle: {n} agents, radius {RADIUS} m, 200 m circle, {DT} s steps");
    println!(
        "| method | steps | time s | min gap m | steps with overlap | compute s | µs/agent-step |"
    );
    println!("|---|---|---|---|---|---|---|");
    let runs = [
        ("HRVO (throng-robot)", hrvo(n, "hrvo")),
        ("ORCA (Throng mode)", orca(n, false)),
        ("ORCA (RVO2 mode)", orca(n, true)),
    ];
    for (name, o) in runs {
        let us = o.secs * 1e6 / (o.steps * n) as f64;
        println!(
            "| {name} | {} | {:.2} | {:.3} | {} | {:.2} | {:.2} |",
            o.steps,
            o.steps as f64 * DT,
            o.min_gap,
            o.overlap_steps,
            o.secs,
            us
        );
    }
}
