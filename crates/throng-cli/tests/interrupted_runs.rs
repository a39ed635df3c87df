//! A run stopped by a signal: `SIGINT`, `SIGTERM` and `SIGHUP` stop it between two steps, leave
//! no temporary file and the previous outputs intact, and exit 128 + the signal with one line
//! on stderr; after `SIGKILL` the next run into the folder removes what was left.

#![cfg(unix)]

mod common;

use common::*;
use std::path::Path;

/// A short run of the dense scene into `out`: the "previous complete outputs".
fn previous_run(cwd: &Path, out: &Path) {
    throng(cwd)
        .args(["run", "--quiet", "--steps", "2", "--sqlite", "--out"])
        .arg(out)
        .arg(scenes_dir().join("dense.toml"))
        .assert()
        .success();
}

fn interrupt(signal: i32, name: &str, code: i32) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("dense");
    previous_run(tmp.path(), &out);
    let before = snapshot(&out);
    assert_eq!(before.len(), 3, "{:?}", before.keys());

    let child = start_long_run(tmp.path(), &out);
    send_signal(&child, signal);
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(code), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {stderr}");
    assert!(
        lines[0].starts_with(&format!("error: interrupted by {name} at step ")),
        "{stderr}"
    );
    assert!(lines[0].contains("nothing was written"), "{stderr}");
    assert!(output.stdout.is_empty(), "no summary");
    assert_eq!(entries(tmp.path()), ["dense"], "no staging folder or lock");
    assert_eq!(snapshot(&out), before, "the previous outputs are intact");
}

#[test]
fn sigint_stops_the_run_cleanly_with_code_130() {
    interrupt(libc::SIGINT, "SIGINT", 130);
}

#[test]
fn sigterm_stops_the_run_cleanly_with_code_143() {
    interrupt(libc::SIGTERM, "SIGTERM", 143);
}

#[test]
fn sighup_stops_the_run_cleanly_with_code_129() {
    interrupt(libc::SIGHUP, "SIGHUP", 129);
}

#[test]
fn an_interrupted_run_into_new_folders_removes_them_all() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("a/b/c");
    let child = start_long_run(tmp.path(), &out);
    send_signal(&child, libc::SIGINT);
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(130));
    assert_eq!(
        entries(tmp.path()),
        Vec::<String>::new(),
        "a/b/c and a/b and a are gone"
    );
}

#[test]
fn after_sigkill_the_next_run_removes_what_was_left() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("dense");
    previous_run(tmp.path(), &out);
    let before = snapshot(&out);
    let mut child = start_long_run(tmp.path(), &out);
    send_signal(&child, libc::SIGKILL);
    let status = child.wait().unwrap();
    assert_eq!(status.code(), None, "killed");
    let left = leftovers(tmp.path());
    assert!(
        left.iter().any(|n| n.ends_with(".staging")),
        "a killed run cannot clean up: {left:?}"
    );
    assert_eq!(
        snapshot(&out),
        before,
        "the previous outputs are still intact"
    );

    throng(tmp.path())
        .args(["run", "--quiet", "--steps", "1", "--out"])
        .arg(&out)
        .arg(scenes_dir().join("dense.toml"))
        .assert()
        .success();
    assert_eq!(entries(tmp.path()), ["dense"], "the leftovers are gone");
    assert_eq!(entries(&out), ["summary.json", "trajectories.csv"]);
    assert_eq!(summary(&out)["steps"], 1);
}

#[test]
fn a_second_run_into_a_folder_in_use_fails_with_a_clear_message() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("dense");
    let child = start_long_run(tmp.path(), &out);
    let second = throng(tmp.path())
        .args(["run", "--quiet", "--steps", "1", "--out"])
        .arg(&out)
        .arg(scenes_dir().join("dense.toml"))
        .output()
        .unwrap();
    send_signal(&child, libc::SIGINT);
    let first = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("another run is writing to"), "{stderr}");
    assert!(stderr.contains("choose another --out"), "{stderr}");
    assert_eq!(first.status.code(), Some(130));
    assert_eq!(entries(tmp.path()), Vec::<String>::new());
}
