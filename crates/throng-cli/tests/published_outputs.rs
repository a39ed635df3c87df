//! `throng run`'s files as one set: a second run replaces the first run's files whole, a
//! planted symbolic link redirects nothing, a folder holding other files is refused, and a run
//! estimated too large is refused unless forced. (Interrupted runs: `interrupted_runs.rs`.)

mod common;

use common::*;
use predicates::prelude::*;
use std::path::Path;

fn run_circle(cwd: &Path, out: &Path, extra: &[&str]) {
    throng(cwd)
        .args(["run", "--quiet", "--steps", "5", "--out"])
        .arg(out)
        .args(extra)
        .arg(scenes_dir().join("circle.toml"))
        .assert()
        .success();
}

#[test]
fn a_second_run_leaves_none_of_the_first_runs_files() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("c");
    run_circle(tmp.path(), &out, &["--sqlite", "--svg", "--html"]);
    assert_eq!(entries(&out).len(), 6);
    run_circle(tmp.path(), &out, &[]);
    assert_eq!(entries(&out), ["summary.json", "trajectories.csv"]);
    assert_eq!(entries(tmp.path()), ["c"]);
}

#[cfg(unix)]
#[test]
fn a_symbolic_link_planted_at_an_output_name_is_replaced_not_followed() {
    let tmp = tempfile::tempdir().unwrap();
    let victim = tmp.path().join("victim");
    std::fs::write(&victim, "precious").unwrap();
    let out = tmp.path().join("c");
    std::fs::create_dir(&out).unwrap();
    std::os::unix::fs::symlink(&victim, out.join("trajectories.csv")).unwrap();
    run_circle(tmp.path(), &out, &[]);
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    let meta = std::fs::symlink_metadata(out.join("trajectories.csv")).unwrap();
    assert!(meta.file_type().is_file());
    assert_eq!(csv_rows(&out).len(), 6 * 250);
}

#[test]
fn a_folder_with_other_files_is_refused_with_exit_2_and_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("c");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("thesis.tex"), "mine").unwrap();
    throng(tmp.path())
        .args(["run", "--quiet", "--steps", "5", "--out"])
        .arg(&out)
        .arg(scenes_dir().join("circle.toml"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("thesis.tex"))
        .stderr(predicate::str::contains("choose another folder"));
    assert_eq!(entries(&out), ["thesis.tex"]);
    assert_eq!(entries(tmp.path()), ["c"]);
}

#[test]
fn the_current_folder_is_refused_as_output_folder() {
    let tmp = tempfile::tempdir().unwrap();
    throng(tmp.path())
        .args(["run", "--quiet", "--steps", "5", "--out", "."])
        .arg(scenes_dir().join("circle.toml"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("current folder"));
    assert_eq!(entries(tmp.path()), Vec::<String>::new());
}

#[test]
fn a_run_estimated_over_20_gib_is_refused_unless_forced() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("c");
    let scene = scenes_dir().join("circle.toml");
    throng(tmp.path())
        .args(["run", "--quiet", "--steps", "1000000000", "--out"])
        .arg(&out)
        .arg(&scene)
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "250 agents × 1000000001 recorded states",
        ))
        .stderr(predicate::str::contains("more than the limit of 20.0 GiB"))
        .stderr(predicate::str::contains("--force"));
    assert!(!out.exists(), "nothing written");
    // The same limit through validate, with the same message.
    throng(tmp.path())
        .args(["validate", "--steps", "1000000000"])
        .arg(&scene)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("more than the limit of 20.0 GiB"));
    // Forced, it runs: everyone arrives long before the step limit.
    throng(tmp.path())
        .args([
            "run",
            "--quiet",
            "--force",
            "--record-every",
            "100",
            "--steps",
            "1000000000",
            "--out",
        ])
        .arg(&out)
        .arg(&scene)
        .assert()
        .success()
        .stderr(predicate::str::contains("going on (--force)"));
    assert_eq!(summary(&out)["stop_reason"], "all_arrived");
}

#[test]
fn validate_prints_the_estimated_output_size() {
    let tmp = tempfile::tempdir().unwrap();
    let output = throng(tmp.path())
        .args(["validate", "--record-every", "10", "--sqlite"])
        .arg(scenes_dir().join("dense.toml"))
        .output()
        .unwrap();
    assert!(output.status.success());
    let stdout = String::from_utf8_lossy(&output.stdout);
    let line = stdout
        .lines()
        .find(|l| l.starts_with("outputs: about "))
        .unwrap_or_else(|| panic!("no estimate in {stdout}"));
    // 10 000 agents, states 0, 10, …, 6000.
    assert!(
        line.contains("10000 agents × 601 recorded states"),
        "{line}"
    );
    assert!(line.contains("trajectories.sqlite"), "{line}");
    assert!(line.contains("would add: --svg"), "{line}");
    assert!(line.contains("limit without --force 20.0 GiB"), "{line}");
    // About 54 bytes per CSV row: 6 010 000 rows are some 300 MiB.
    let mib: f64 = line
        .split("trajectories.csv ")
        .nth(1)
        .and_then(|s| s.split(" MiB").next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no CSV size in {line}"));
    assert!((250.0..350.0).contains(&mib), "{mib} MiB");
}
