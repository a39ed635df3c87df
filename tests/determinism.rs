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
