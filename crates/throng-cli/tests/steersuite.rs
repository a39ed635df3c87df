//! Every SteerSuite sample in `../shared/steersuite/` validates and runs 100 steps.

mod common;

use common::*;
use predicates::prelude::*;

#[test]
fn every_steersuite_sample_validates_and_runs_a_hundred_steps() {
    let Some(dir) = steersuite_dir() else {
        println!("skipped: no SteerSuite samples at ../shared/steersuite beside the repository");
        return;
    };
    let samples = files_with_extension(&dir, "xml");
    assert!(!samples.is_empty(), "no .xml files in {}", dir.display());
    let tmp = tempfile::tempdir().unwrap();
    for sample in &samples {
        let name = sample.file_stem().unwrap().to_string_lossy().into_owned();
        throng(tmp.path())
            .arg("validate")
            .arg(sample)
            .assert()
            .success();
        let out = tmp.path().join(&name);
        throng(tmp.path())
            .args(["run", "--quiet", "--steps", "100", "--out"])
            .arg(&out)
            .arg(sample)
            .assert()
            .success()
            .stderr(predicate::str::contains("panicked").not());
        let s = summary(&out);
        assert!(s["steps"].as_u64().unwrap() <= 100, "{name}: {s}");
        assert!(out.join("trajectories.csv").is_file(), "{name}");
    }
}

/// The hand-made test case `testdata/scenes/steersuite_routes.xml`: a trapped agent, an
/// emitter into a box goal, an idle bystander.
#[test]
fn imported_agents_plan_round_obstacles_and_emitters_relay() {
    use throng_scene::Navigation;
    use throng_sim::{RunOptions, Simulation, StopReason};

    let path = shared_scene("steersuite_routes.xml");
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("routes");
    throng(tmp.path())
        .args(["run", "--quiet", "--out"])
        .arg(&out)
        .arg(&path)
        .assert()
        .success()
        .stderr(predicate::str::contains(
            "agentEmitter[0] (line 37) releases one agent at a time",
        ));
    let s = summary(&out);
    // Everyone with a goal arrives; the idle bystander never had one.
    assert_eq!(s["stop_reason"], "all_settled", "{s}");
    assert_eq!(
        (s["agents"].as_u64(), s["spawned"].as_u64()),
        (Some(12), Some(10))
    );
    assert_eq!(s["arrived"], 11, "{s}");
    assert_eq!(s["agents_inside_obstacle"], 0, "{s}");

    let scene = throng_scene::load(&path).unwrap();
    let mut sim = Simulation::new(&scene).unwrap();
    let summary = sim.run().unwrap();
    assert_eq!(summary.stop_reason, StopReason::AllSettled);
    // The emitter's agents (ids 2..) enter one after another, each in the state after the
    // one before it reached the box and left.
    let relayed: Vec<_> = sim.agents().iter().filter(|a| a.id >= 2).collect();
    assert_eq!(relayed.len(), 10);
    for pair in relayed.windows(2) {
        assert_eq!(pair[1].spawn_step, pair[0].removed_step.unwrap() + 1);
    }
    // Walking straight at its target, the trapped agent stays in the U.
    let mut direct = scene;
    direct.agents[0].plan.navigation = Navigation::Direct;
    let options = RunOptions {
        steps: Some(3000),
        ..RunOptions::default()
    };
    let mut sim = Simulation::with_options(&direct, options).unwrap();
    sim.run().unwrap();
    assert_eq!(sim.agents()[0].arrival_step, None);
}
