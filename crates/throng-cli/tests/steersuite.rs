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
