//! Throng reproduces RVO2 itself: positions agree with trajectories recorded from the RVO2
//! library (see `tools/rvo2_reference/generate.py`) on RVO2's Circle and Blocks examples:
//! bit for bit through step 300 (which implies any looser agreement), and in the number of
//! steps Circle takes to arrive.

mod common;
use common::*;

/// Largest position difference from the reference at every recorded step up to `until`.
fn max_errors(name: &str, build: fn(&[Sample]) -> Scene, until: u64) -> Vec<(u64, f32)> {
    let r = reference(name);
    let mut scene = build(&r.steps[&0]);
    let mut out = Vec::new();
    for step in 1..=until {
        scene.set_pref_velocities();
        scene.world.step();
        if let Some(samples) = r.steps.get(&step) {
            let err = scene
                .positions()
                .iter()
                .zip(samples)
                .map(|(p, s)| p.distance(s.position))
                .fold(0.0f32, f32::max);
            out.push((step, err));
        }
    }
    out
}

#[test]
fn circle_and_blocks_match_rvo2_bit_for_bit_through_step_300() {
    // f32 in RVO2's order of operations reproduces RVO2 exactly while neighbour distance
    // ties are broken alike; any change to the arithmetic shows up here first.
    for (name, build) in [
        ("circle", circle_scene as fn(&[Sample]) -> Scene),
        ("blocks", blocks_scene),
    ] {
        for (step, err) in max_errors(name, build, 300) {
            assert_eq!(err, 0.0, "{name} step {step}: max position error {err} m");
        }
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn circle_arrives_within_20_percent_of_rvo2_step_count() {
    let r = reference("circle");
    let rvo2_steps = fact(&r, "steps_to_arrival").expect("reference has an arrival step");
    let mut scene = circle_scene(&r.steps[&0]);
    let limit = (rvo2_steps * 1.2) as u64;
    let mut steps = 0;
    while !scene.all_within(1.5) {
        assert!(
            steps < limit,
            "not all arrived after {steps} steps (RVO2: {rvo2_steps})"
        );
        scene.set_pref_velocities();
        scene.world.step();
        steps += 1;
    }
    let ratio = steps as f64 / rvo2_steps;
    eprintln!("Throng: {steps} steps, RVO2: {rvo2_steps} ({ratio:.3})");
    assert!(
        (0.8..=1.2).contains(&ratio),
        "{steps} steps vs RVO2's {rvo2_steps}"
    );
}

#[test]
#[ignore = "diagnostic: prints the agreement at every recorded step"]
fn print_agreement() {
    for name in ["circle", "blocks"] {
        let build = if name == "circle" {
            circle_scene
        } else {
            blocks_scene
        };
        for (step, err) in max_errors(name, build, 300) {
            eprintln!("{name} step {step}: {err:e}");
        }
    }
}
