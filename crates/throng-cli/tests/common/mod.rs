//! Helpers shared by the command-line tests: paths, the built binary, and output files.

#![allow(dead_code)]

use assert_cmd::Command;
use std::path::{Path, PathBuf};

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `scenes/` of the repository.
pub fn scenes_dir() -> PathBuf {
    repo_root().join("scenes")
}

/// A scene of the repository's shared test data (`testdata/scenes/`).
pub fn shared_scene(name: &str) -> PathBuf {
    repo_root().join("testdata/scenes").join(name)
}

/// The repository's bad-input corpus (`testdata/bad_scenes/`).
pub fn bad_scenes_dir() -> PathBuf {
    repo_root().join("testdata/bad_scenes")
}

/// This crate's own test scenes (`tests/scenes/`).
pub fn test_scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes")
        .join(name)
}

/// The SteerSuite samples beside the repository (`../shared/steersuite`), if present.
pub fn steersuite_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/steersuite");
    dir.is_dir().then_some(dir)
}

/// The `throng` binary, run from a fresh temporary directory so that nothing lands in the
/// tree (the default output directory is relative).
pub fn throng(cwd: &Path) -> Command {
    let mut cmd = Command::cargo_bin("throng").expect("the throng binary is built");
    cmd.current_dir(cwd);
    cmd
}

/// Every file in `dir` with extension `ext`, sorted.
pub fn files_with_extension(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .collect();
    files.sort();
    files
}

/// `summary.json` of an output directory.
pub fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json exists");
    serde_json::from_str(&text).expect("summary.json is JSON")
}

/// The names of the entries of `dir`, sorted.
pub fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Data rows of `trajectories.csv` (header checked), split into fields.
pub fn csv_rows(dir: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(dir.join("trajectories.csv")).expect("CSV exists");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("step,id,x,y,vx,vy"), "CSV header");
    lines
        .map(|l| l.split(',').map(str::to_owned).collect::<Vec<_>>())
        .inspect(|row| assert_eq!(row.len(), 6, "CSV row {row:?}"))
        .collect()
}

/// The names of the entries of `dir` that are Throng's temporaries or staging folders (with
/// `.throng-` in their name) or its lock files.
pub fn leftovers(dir: &Path) -> Vec<String> {
    entries(dir)
        .into_iter()
        .filter(|n| n.contains(".throng-") || n.ends_with(".throng.lock") || n.ends_with(".tmp"))
        .collect()
}

/// Every file of `dir` with its bytes, by name.
pub fn snapshot(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

/// The staging folder of a run into `out` that is going on, once its trajectories have
/// started to reach the disk (polls for up to `secs` seconds).
pub fn wait_for_staging(out: &Path, secs: u64) -> Option<PathBuf> {
    let parent = out.parent()?;
    let prefix = format!(".{}.throng-", out.file_name()?.to_string_lossy());
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(secs);
    while std::time::Instant::now() < deadline {
        for entry in std::fs::read_dir(parent).into_iter().flatten().flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if !(name.starts_with(&prefix) && name.ends_with(".staging")) {
                continue;
            }
            let started = std::fs::read_dir(entry.path())
                .into_iter()
                .flatten()
                .flatten()
                .any(|f| {
                    f.file_name()
                        .to_string_lossy()
                        .starts_with(".trajectories.csv")
                        && f.metadata().is_ok_and(|m| m.len() > 0)
                });
            if started {
                return Some(entry.path());
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    None
}

/// Starts `throng run` on the 10 000-agent dense scene (minutes of work) into `out`,
/// recording every 10th step, and waits until it has started writing.
pub fn start_long_run(cwd: &Path, out: &Path) -> std::process::Child {
    let bin = Path::new(env!("CARGO_BIN_EXE_throng"));
    let mut child = std::process::Command::new(bin)
        .current_dir(cwd)
        .args(["run", "--quiet", "--record-every", "10", "--out"])
        .arg(out)
        .arg(scenes_dir().join("dense.toml"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("throng starts");
    if wait_for_staging(out, 120).is_none() {
        let _ = child.kill();
        let output = child.wait_with_output().unwrap();
        panic!(
            "the run never started writing: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    child
}

/// Sends `signal` to `child`.
#[cfg(unix)]
pub fn send_signal(child: &std::process::Child, signal: i32) {
    let pid = libc::pid_t::try_from(child.id()).expect("a pid");
    // SAFETY: kill(2) with a pid this test started and has not yet waited for.
    let r = unsafe { libc::kill(pid, signal) };
    assert_eq!(r, 0, "kill failed: {}", std::io::Error::last_os_error());
}
