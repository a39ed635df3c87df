//! The same scene gives byte-identical trajectories on one and on two threads, for a crowd
//! large enough (more than 1 024 agents) that the world really steps in parallel.

mod common;

use common::*;

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn one_and_two_threads_write_identical_trajectories() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = scenes_dir().join("dense.toml");
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let out = tmp.path().join(format!("t{threads}"));
        throng(tmp.path())
            .args([
                "run",
                "--quiet",
                "--steps",
                "20",
                "--threads",
                threads,
                "--out",
            ])
            .arg(&out)
            .arg(&scene)
            .assert()
            .success();
        let s = summary(&out);
        assert!(
            s["agents"].as_u64().unwrap() > 1024,
            "a parallel-sized crowd"
        );
        assert_eq!(s["threads"].as_u64().unwrap().to_string(), threads);
        outputs.push((std::fs::read(out.join("trajectories.csv")).unwrap(), s));
    }
    let (a, sa) = &outputs[0];
    let (b, sb) = &outputs[1];
    assert!(a == b, "trajectories.csv differs between 1 and 2 threads");
    for field in [
        "steps",
        "arrived",
        "min_separation",
        "collisions",
        "max_penetration_ratio",
    ] {
        assert_eq!(sa[field], sb[field], "{field}");
    }
}
