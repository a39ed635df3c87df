//! Every SteerSuite sample in `../shared/steersuite/` validates and runs 100 steps.

mod common;

use common::*;
use predicates::prelude::*;

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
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
/// emitter into a box goal, an idle bystander, through the binary (the run itself is tested
/// in throng-sim's `steersuite_routes`).
#[test]
fn imported_agents_plan_round_obstacles_and_emitters_relay() {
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
}
