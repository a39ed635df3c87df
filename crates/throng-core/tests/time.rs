//! `World::time` is the time actually stepped, however often the time step changed.

use throng_core::glam::Vec2;
use throng_core::{StepParams, World};

#[test]
fn time_sums_the_steps_taken_at_each_time_step() {
    let mut w = World::with_time_step(0.25).unwrap();
    w.add_agent(Vec2::ZERO).unwrap();
    for _ in 0..4 {
        w.step();
    }
    assert_eq!(w.time(), 1.0);
    w.set_step_params(StepParams {
        time_step: 0.125,
        ..*w.step_params()
    })
    .unwrap();
    assert_eq!(
        w.time(),
        1.0,
        "changing the step changes no time already taken"
    );
    for _ in 0..4 {
        w.step();
    }
    assert_eq!(w.time(), 1.5);
    // Setting the same parameters again, or others, keeps the count.
    w.set_step_params(*w.step_params()).unwrap();
    w.set_step_params(StepParams {
        separation_passes: 3,
        ..*w.step_params()
    })
    .unwrap();
    assert_eq!(w.time(), 1.5);
    assert_eq!(w.steps(), 8);
    // With one time step throughout, time is steps × the step, exactly.
    let mut v = World::with_time_step(0.1).unwrap();
    for _ in 0..1000 {
        v.step();
    }
    assert_eq!(v.time(), 1000.0 * 0.1f32 as f64);
}
