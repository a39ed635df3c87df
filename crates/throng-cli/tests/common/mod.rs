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
