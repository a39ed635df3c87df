//! The command line itself: exit codes, messages, where outputs go, and `throng bench`.

mod common;

use common::*;
use predicates::prelude::*;

#[test]
fn usage_errors_exit_2_and_help_exits_0() {
    let tmp = tempfile::tempdir().unwrap();
    throng(tmp.path()).assert().code(2);
    throng(tmp.path()).arg("run").assert().code(2);
    throng(tmp.path())
        .args(["run", "--threads", "0", "x.toml"])
        .assert()
        .code(2);
    throng(tmp.path())
        .args(["run", "--record-every", "0", "x.toml"])
        .assert()
        .code(2);
    throng(tmp.path())
        .args(["run", "--bogus", "x.toml"])
        .assert()
        .code(2);
    throng(tmp.path())
        .arg("--help")
        .assert()
        .success()
        .stdout(predicate::str::contains("validate"));
    assert!(!tmp.path().join("out").exists());
}

#[test]
fn a_missing_scene_file_is_bad_input() {
    let tmp = tempfile::tempdir().unwrap();
    throng(tmp.path())
        .args(["run", "no-such-scene.toml"])
        .assert()
        .code(2)
        .stderr(predicate::str::starts_with("error: "))
        .stderr(predicate::str::contains("no-such-scene.toml"));
    assert!(!tmp.path().join("out").exists());
}

#[test]
fn validate_describes_the_scene_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    throng(tmp.path())
        .arg("validate")
        .arg(scenes_dir().join("circle.toml"))
        .assert()
        .success()
        .stdout(predicate::str::contains("250 agents"));
    assert!(common::entries(tmp.path()).is_empty());
}

#[test]
fn default_output_directory_is_out_slash_scene_name() {
    let tmp = tempfile::tempdir().unwrap();
    // Without --quiet, but stderr is a pipe: no progress bar, nothing on stderr.
    throng(tmp.path())
        .args(["run", "--steps", "3"])
        .arg(shared_scene("spawn_exit.toml"))
        .assert()
        .success()
        .stdout(predicate::str::contains("spawn_exit"))
        .stderr(predicate::str::is_empty());
    let out = tmp.path().join("out/spawn_exit");
    assert_eq!(entries(&out), ["summary.json", "trajectories.csv"]);
    assert_eq!(summary(&out)["steps"], 3);
}

#[test]
fn an_unwritable_output_directory_fails_with_exit_1() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("a-file");
    std::fs::write(&file, "not a directory").unwrap();
    throng(tmp.path())
        .args(["run", "--quiet", "--steps", "3", "--out"])
        .arg(file.join("sub"))
        .arg(shared_scene("spawn_exit.toml"))
        .assert()
        .code(1)
        .stderr(predicate::str::starts_with(
            "error: cannot create output directory",
        ))
        .stderr(predicate::str::contains("panicked").not());
}

#[test]
fn record_every_k_keeps_the_first_every_kth_and_the_last_state() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("c");
    throng(tmp.path())
        .args([
            "run",
            "--quiet",
            "--steps",
            "23",
            "--record-every",
            "5",
            "--out",
        ])
        .arg(&out)
        .arg(scenes_dir().join("circle.toml"))
        .assert()
        .success();
    let steps: std::collections::BTreeSet<u64> = csv_rows(&out)
        .iter()
        .map(|r| r[0].parse().unwrap())
        .collect();
    assert_eq!(
        steps.into_iter().collect::<Vec<_>>(),
        [0, 5, 10, 15, 20, 23]
    );
    assert_eq!(csv_rows(&out).len(), 6 * 250);
}

#[test]
fn bench_reports_step_times_throughput_and_memory() {
    let tmp = tempfile::tempdir().unwrap();
    for scene in ["ring", "dense"] {
        let output = throng(tmp.path())
            .args([
                "bench", "--scene", scene, "--agents", "300", "--steps", "5", "--json",
            ])
            .output()
            .unwrap();
        assert!(output.status.success());
        let r: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        assert_eq!(r["scene"], scene);
        assert_eq!(r["agents"], 300);
        assert_eq!(r["steps"], 5);
        assert_eq!(r["warmup"], 10);
        let ms = &r["ms_per_step"];
        let (min, median, max) = (
            ms["min"].as_f64().unwrap(),
            ms["median"].as_f64().unwrap(),
            ms["max"].as_f64().unwrap(),
        );
        assert!(0.0 < min && min <= median && median <= max);
        assert!(r["agent_steps_per_second"].as_f64().unwrap() > 0.0);
        if cfg!(target_os = "linux") {
            assert!(r["peak_memory_bytes_per_agent"].is_number());
        }
    }
    throng(tmp.path())
        .args(["bench", "--steps", "2", "--warmup", "0", "--scene"])
        .arg(scenes_dir().join("blocks.toml"))
        .assert()
        .success()
        .stdout(predicate::str::contains("scene blocks"))
        .stdout(predicate::str::contains("ms per step"));
    throng(tmp.path())
        .args(["bench", "--scene", "nowhere.toml"])
        .assert()
        .code(2);
}

#[test]
fn a_closed_stdout_pipe_is_not_a_crash() {
    // `throng validate scene | head -1`: the reader goes away before the output is done.
    let tmp = tempfile::tempdir().unwrap();
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("throng"))
        .current_dir(tmp.path())
        .arg("validate")
        .arg(scenes_dir().join("circle.toml"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(output.status.code(), Some(0), "{stderr}");
}
