//! Command-line limits: every count has a documented range and values outside it exit 2,
//! too many threads are capped with a warning, and `throng bench` names its scenes, runs a
//! scene file's spawners and reports its peak memory.

mod common;

use common::*;
use predicates::prelude::*;
use std::path::Path;

#[test]
fn counts_outside_their_range_exit_2_before_anything_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = scenes_dir().join("head_on.toml");
    for args in [
        &["run", "--steps", "1000000001"][..],
        &["run", "--steps", "-1"],
        &["run", "--record-every", "0"],
        &["run", "--record-every", "1000000001"],
        &["run", "--threads", "0"],
        &["run", "--threads", "1025"],
        &["validate", "--steps", "18446744073709551615"],
    ] {
        throng(tmp.path())
            .args(args)
            .arg(&scene)
            .assert()
            .code(2)
            .stderr(predicate::str::contains("error:"))
            .stderr(predicate::str::contains("panicked").not());
    }
    for args in [
        &["bench", "--agents", "0"][..],
        &["bench", "--agents", "10000001"],
        &[
            "bench",
            "--agents",
            "1",
            "--warmup",
            "0",
            "--steps",
            "18446744073709551615",
        ],
        &["bench", "--steps", "1000001"],
        &["bench", "--steps", "0"],
        &["bench", "--warmup", "1000001"],
        &["bench", "--threads", "10000"],
    ] {
        throng(tmp.path())
            .args(args)
            .assert()
            .code(2)
            .stderr(predicate::str::contains("panicked").not());
    }
    assert_eq!(entries(tmp.path()), Vec::<String>::new(), "nothing written");
}

#[test]
fn the_ranges_are_in_the_help() {
    let tmp = tempfile::tempdir().unwrap();
    let help = |cmd: &str| {
        let out = throng(tmp.path()).args([cmd, "--help"]).output().unwrap();
        assert!(out.status.success());
        String::from_utf8(out.stdout).unwrap()
    };
    let run = help("run");
    for range in [
        "0 to 1000000000",
        "1 to\n          1000000000",
        "1 to 1024",
        "--force",
    ] {
        let flat = run.split_whitespace().collect::<Vec<_>>().join(" ");
        let want = range.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(flat.contains(&want), "`{want}` in {run}");
    }
    let bench = help("bench");
    for range in ["1 to 10000000", "1 to 1000000", "0 to 1000000", "1 to 1024"] {
        assert!(bench.contains(range), "`{range}` in {bench}");
    }
}

#[test]
fn threads_beyond_four_per_core_are_capped_with_a_warning() {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let most = 4 * cores;
    if most >= 1024 {
        println!("skipped: {cores} cores allow every accepted --threads value");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("h");
    throng(tmp.path())
        .args([
            "run",
            "--quiet",
            "--steps",
            "3",
            "--threads",
            "1024",
            "--out",
        ])
        .arg(&out)
        .arg(scenes_dir().join("head_on.toml"))
        .assert()
        .success()
        .stderr(predicate::str::contains(format!(
            "warning: --threads 1024 is more than 4 × the {cores} cores; using {most}"
        )));
    assert_eq!(summary(&out)["threads"], most);
    // Within the cap, no warning and the number asked for.
    throng(tmp.path())
        .args(["run", "--quiet", "--steps", "3", "--threads", "2", "--out"])
        .arg(&out)
        .arg(scenes_dir().join("head_on.toml"))
        .assert()
        .success()
        .stderr(predicate::str::is_empty());
    assert_eq!(summary(&out)["threads"], 2);
}

#[test]
fn bench_names_its_scenes_when_given_neither_one_nor_a_file() {
    let tmp = tempfile::tempdir().unwrap();
    throng(tmp.path())
        .args(["bench", "--scene", "circle"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("use ring, dense, or a scene file"))
        .stderr(predicate::str::contains("extension").not());
}

#[test]
fn bench_runs_a_scene_files_spawners_and_reports_its_peak_memory() {
    let tmp = tempfile::tempdir().unwrap();
    let output = throng(tmp.path())
        .args([
            "bench", "--json", "--warmup", "20", "--steps", "10", "--scene",
        ])
        .arg(test_scene("spawn_only.toml"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    let r: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    // 20 agents/s from t = 0 at 0.1 s a step: by the end of the timed steps (state 30)
    // 31 agents are in; without the spawner there would be none.
    let agents = r["agents"].as_u64().unwrap();
    assert!((25..=40).contains(&agents), "{agents} agents");
    assert_eq!(r["steps"], 10);
    assert!(r["ms_per_step"]["median"].as_f64().unwrap() > 0.0);
    if Path::new("/proc/self/status").exists() {
        assert!(
            r["peak_memory_bytes_per_agent"].is_number(),
            "{}",
            r["peak_memory_bytes_per_agent"]
        );
        let table = throng(tmp.path())
            .args(["bench", "--warmup", "20", "--steps", "2", "--scene"])
            .arg(test_scene("spawn_only.toml"))
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&table.stdout);
        assert!(text.contains("bytes/agent"), "{text}");
        assert!(!text.contains("n/a"), "{text}");
    }
}

#[test]
fn bench_on_a_scene_that_stops_says_how_many_steps_it_timed() {
    let tmp = tempfile::tempdir().unwrap();
    // The head-on pair arrives in well under 200 steps.
    let output = throng(tmp.path())
        .args([
            "bench", "--json", "--warmup", "0", "--steps", "1000", "--scene",
        ])
        .arg(scenes_dir().join("head_on.toml"))
        .output()
        .unwrap();
    assert!(output.status.success());
    let r: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let steps = r["steps"].as_u64().unwrap();
    assert!((1..1000).contains(&steps), "{steps}");
    assert_eq!(r["stopped_early"], "all_arrived");
    throng(tmp.path())
        .args(["bench", "--warmup", "1000", "--steps", "1", "--scene"])
        .arg(scenes_dir().join("head_on.toml"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("fewer --warmup steps"));
}
