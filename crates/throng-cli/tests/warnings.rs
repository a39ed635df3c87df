//! `validate`, `run` and `bench` print a scene's warnings alike, so that `validate` tells
//! everything a run would: here a goal walled off from its agent, and a preferred speed
//! above the maximum.

mod common;

use common::*;

const SCENE: &str = r#"
[defaults]
radius = 0.4
[[obstacles]]
vertices = [[-2, 8], [2, 8]]
[[obstacles]]
vertices = [[2, 8], [2, 12]]
[[obstacles]]
vertices = [[2, 12], [-2, 12]]
[[obstacles]]
vertices = [[-2, 12], [-2, 8]]
[[agents]]
position = [0, 0]
goal = [0, 10]
pref_speed = 3.0
"#;

/// The lines of `stderr` that are warnings.
fn warnings(stderr: &[u8]) -> Vec<String> {
    String::from_utf8_lossy(stderr)
        .lines()
        .filter(|l| l.starts_with("warning:"))
        .map(str::to_owned)
        .collect()
}

#[test]
fn validate_run_and_bench_warn_of_the_same_things() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("pocket.toml");
    std::fs::write(&path, SCENE).unwrap();
    let validate = throng(tmp.path())
        .arg("validate")
        .arg(&path)
        .output()
        .unwrap();
    assert!(validate.status.success());
    let said = warnings(&validate.stderr);
    assert_eq!(said.len(), 2, "{said:?}");
    assert!(said
        .iter()
        .any(|w| w.contains("pref_speed 3 m/s is above max_speed")));
    assert!(said
        .iter()
        .any(|w| w.contains("agents[0].goal: agent 0 can never reach its goal (0, 10)")));
    let run = throng(tmp.path())
        .args(["run", "--quiet", "--steps", "2", "--out"])
        .arg(tmp.path().join("out"))
        .arg(&path)
        .output()
        .unwrap();
    assert!(run.status.success());
    assert_eq!(warnings(&run.stderr), said);
    let bench = throng(tmp.path())
        .args(["bench", "--warmup", "0", "--steps", "1", "--scene"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        bench.status.success(),
        "{}",
        String::from_utf8_lossy(&bench.stderr)
    );
    assert_eq!(warnings(&bench.stderr), said);
}
