//! Property test of the whole step: random finite worlds (agents and obstacles within the
//! documented limits, both modes, one and two threads) step 50 times without a panic and
//! without a non-finite position or velocity, and give the same bits on both thread counts.

use proptest::prelude::*;
use throng_core::glam::Vec2;
use throng_core::{AgentParams, ObstacleKind, StepParams, World};

/// One agent: position offset, parameters and preferred velocity.
#[derive(Clone, Debug)]
struct AgentSeed {
    position: Vec2,
    params: AgentParams,
    pref: Vec2,
}

fn agent_params() -> impl Strategy<Value = AgentParams> {
    (
        (
            prop_oneof![0.001f32..0.01, 0.1f32..2.0, 5.0f32..50.0],
            prop_oneof![Just(0.0f32), 0.1f32..5.0, 50.0f32..1000.0],
            prop_oneof![Just(0.0f32), 1.0f32..30.0],
            0u32..16,
            prop_oneof![0.001f32..0.01, 0.5f32..20.0, 1000.0f32..10000.0],
            prop_oneof![0.001f32..0.01, 0.5f32..20.0, 1000.0f32..10000.0],
        ),
        // Mostly the default priority and layers; sometimes others.
        prop_oneof![3 => Just(1.0f32), 1 => 0.0f32..5.0],
        prop_oneof![3 => Just((1u32, u32::MAX)), 1 => (1u32..4, 0u32..4)],
        // Now and then a locked, kinematic or paused agent.
        prop_oneof![12 => Just(0u8), 2 => Just(1u8), 1 => Just(2u8), 1 => Just(4u8)],
    )
        .prop_map(
            |(
                (radius, max_speed, neighbor_dist, max_neighbors, th, tho),
                priority,
                (layer, avoid_mask),
                fixed,
            )| {
                AgentParams {
                    radius,
                    max_speed,
                    neighbor_dist,
                    max_neighbors,
                    time_horizon: th,
                    time_horizon_obst: tho,
                    priority,
                    layer,
                    avoid_mask,
                    locked: fixed & 1 != 0,
                    kinematic: fixed & 2 != 0,
                    paused: fixed & 4 != 0,
                }
            },
        )
}

fn agent() -> impl Strategy<Value = AgentSeed> {
    (
        // Spread out, or piled almost on top of each other.
        prop_oneof![
            (-30.0f32..30.0, -30.0f32..30.0),
            (-1e-29f32..1e-29, -1e-29f32..1e-29),
            (-0.01f32..0.01, -0.01f32..0.01),
        ],
        agent_params(),
        (-5.0f32..5.0, -5.0f32..5.0),
    )
        .prop_map(|((x, y), params, (px, py))| AgentSeed {
            position: Vec2::new(x, y),
            params,
            pref: Vec2::new(px, py),
        })
}

/// A convex polygon (counter-clockwise) or a two-vertex wall around a centre.
fn obstacle() -> impl Strategy<Value = Vec<Vec2>> {
    (
        (-30.0f32..30.0, -30.0f32..30.0),
        prop::collection::vec(0.0f32..std::f32::consts::TAU, 2..8),
        0.2f32..10.0,
    )
        .prop_map(|((cx, cy), mut angles, size)| {
            angles.sort_by(f32::total_cmp);
            angles.dedup_by(|a, b| (*a - *b).abs() < 0.05);
            angles
                .iter()
                .map(|a| Vec2::new(cx, cy) + Vec2::from_angle(*a) * size)
                .collect()
        })
}

fn run(world: &World, threads: usize, prefs: &[Vec2]) -> World {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut w = world.clone();
    for _ in 0..50 {
        w.set_pref_velocities(0, prefs).unwrap();
        pool.install(|| w.step());
    }
    w
}

fn bits(w: &World) -> Vec<u32> {
    w.positions()
        .iter()
        .chain(w.velocities())
        .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(160))]

    #[test]
    #[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
    fn random_worlds_step_without_panics_or_non_finite_state(
        agents in prop::collection::vec(agent(), 1..40),
        obstacles in prop::collection::vec(obstacle(), 0..6),
        rvo2 in any::<bool>(),
        time_step in prop_oneof![0.0001f32..0.001, 0.01f32..0.5, 1.0f32..10.0],
        offset in prop_oneof![Just(Vec2::ZERO), Just(Vec2::new(-9.9e6, 9.9e6))],
        serial in any::<bool>(),
    ) {
        let mut world = World::new(StepParams {
            time_step,
            rvo2_compatible: rvo2,
            // Both the serial and the parallel paths of every stage.
            serial_below: if serial { usize::MAX } else { 0 },
            ..StepParams::default()
        })
        .unwrap();
        for o in &obstacles {
            let vertices: Vec<Vec2> = o.iter().map(|v| *v + offset).collect();
            // Degenerate draws (repeated or collinear vertices) are refused; that is fine.
            let _ = world.add_obstacle(&vertices, ObstacleKind::Solid);
        }
        for a in &agents {
            // Anywhere, even inside an obstacle: the step must cope with a teleport there.
            world.add_agent_anywhere(a.position + offset, &a.params).unwrap();
        }
        let prefs: Vec<Vec2> = agents.iter().map(|a| a.pref).collect();
        let one = run(&world, 1, &prefs);
        for (p, v) in one.positions().iter().zip(one.velocities()) {
            prop_assert!(p.is_finite() && v.is_finite(), "position {p}, velocity {v}");
        }
        let two = run(&world, 2, &prefs);
        prop_assert_eq!(bits(&one), bits(&two));
    }
}
