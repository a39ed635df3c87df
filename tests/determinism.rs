//! The same scene gives bitwise the same trajectories on any number of threads and on
//! every run.

mod common;
use common::*;
use throng::core::StepParams;

/// Every position of the Circle example, bit patterns, over `steps` steps on `threads`
/// threads, with the parallel path forced on (the world is below the serial threshold).
fn circle_bits(threads: usize, steps: usize, rvo2_compatible: bool) -> Vec<u32> {
    let r = reference("circle");
    let mut scene = circle_scene(&r.steps[&0]);
    scene
        .world
        .set_step_params(StepParams {
            serial_below: 0,
            rvo2_compatible,
            ..*scene.world.step_params()
        })
        .unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut bits = Vec::new();
    pool.install(|| {
        for _ in 0..steps {
            scene.set_pref_velocities();
            scene.world.step();
            for p in scene.positions() {
                bits.push(p.x.to_bits());
                bits.push(p.y.to_bits());
            }
        }
    });
    bits
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn circle_is_bitwise_identical_on_1_2_and_4_threads_and_across_runs() {
    for rvo2 in [true, false] {
        let steps = 600;
        let one = circle_bits(1, steps, rvo2);
        assert_eq!(one.len(), steps * 250 * 2);
        assert!(
            one == circle_bits(2, steps, rvo2),
            "2 threads differ from 1"
        );
        assert!(
            one == circle_bits(4, steps, rvo2),
            "4 threads differ from 1"
        );
        assert!(one == circle_bits(1, steps, rvo2), "a second run differs");
    }
}

#[test]
fn serial_and_parallel_paths_agree() {
    let r = reference("circle");
    let mut serial = circle_scene(&r.steps[&0]);
    let mut parallel = circle_scene(&r.steps[&0]);
    parallel
        .world
        .set_step_params(StepParams {
            serial_below: 0,
            ..*parallel.world.step_params()
        })
        .unwrap();
    for _ in 0..300 {
        serial.set_pref_velocities();
        parallel.set_pref_velocities();
        serial.world.step();
        parallel.world.step();
    }
    assert_eq!(serial.positions(), parallel.positions());
}

/// A crowd of 1 500 pedestrians in two blocks walking through each other (overlaps and
/// separation happen), built with every agent added in the same order, after an unrelated
/// agent was added first (or not) and removed once the others are in, which moves the last
/// agent into its column. Returns every agent's position bits after `steps` steps, in the
/// order the agents were added.
fn crossing_blocks(add_and_remove_first: bool, rvo2_compatible: bool, steps: usize) -> Vec<u32> {
    use throng::core::glam::Vec2;
    use throng::core::{AgentParams, World};
    let mut world = World::new(StepParams {
        time_step: 0.1,
        rvo2_compatible,
        ..StepParams::default()
    })
    .unwrap();
    world
        .set_agent_defaults(AgentParams {
            radius: 0.3,
            max_speed: 2.0,
            neighbor_dist: 5.0,
            max_neighbors: 10,
            time_horizon: 3.0,
            time_horizon_obst: 2.0,
            ..Default::default()
        })
        .unwrap();
    let stranger = add_and_remove_first.then(|| world.add_agent(Vec2::new(500.0, 500.0)).unwrap());
    let mut agents = Vec::new();
    for block in [-1.0f32, 1.0] {
        for k in 0..750 {
            let p = Vec2::new(block * (4.0 + (k % 25) as f32 * 0.8), (k / 25) as f32 * 0.8);
            agents.push((world.add_agent(p).unwrap(), Vec2::new(-p.x, p.y)));
        }
    }
    if let Some(s) = stranger {
        world.remove_agent(s).unwrap();
    }
    for _ in 0..steps {
        for &(h, goal) in &agents {
            let to_goal = goal - world.position(h).unwrap();
            world
                .set_pref_velocity(h, to_goal.clamp_length_max(1.3))
                .unwrap();
        }
        world.step();
    }
    agents
        .iter()
        .flat_map(|&(h, _)| {
            let p = world.position(h).unwrap();
            [p.x.to_bits(), p.y.to_bits()]
        })
        .collect()
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn results_do_not_depend_on_agents_added_and_removed_before() {
    for rvo2 in [true, false] {
        let plain = crossing_blocks(false, rvo2, 300);
        let churned = crossing_blocks(true, rvo2, 300);
        let differ = plain
            .chunks(2)
            .zip(churned.chunks(2))
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            differ, 0,
            "rvo2 mode {rvo2}: {differ} of 1500 agents differ"
        );
    }
}
