//! The bad-input corpus (`testdata/bad_scenes/`, shared with the command's tests): every
//! file is refused by `load` with the message its `.expected` sidecar names, the file name,
//! and a line number wherever the problem sits at a place in the text.

use std::path::{Path, PathBuf};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/bad_scenes")
}

/// Errors about the file as a whole, which have no line to point at.
const FILE_LEVEL: &[&str] = &[
    "the scene is empty",
    "cannot read the scene file",
    "not a regular file",
    "cannot tell the scene format",
];

#[test]
fn every_bad_scene_is_refused_with_its_message() {
    let dir = corpus();
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_none_or(|e| e != "expected"))
        .collect();
    scenes.sort();
    assert!(scenes.len() >= 30, "only {} bad scenes", scenes.len());
    let mut failures = Vec::new();
    for scene in &scenes {
        let name = scene.file_name().unwrap().to_string_lossy().into_owned();
        let stem = name.split('.').next().unwrap();
        let sidecar = dir.join(format!("{stem}.expected"));
        let expected = std::fs::read_to_string(&sidecar)
            .unwrap_or_else(|_| panic!("{name} has no {stem}.expected"));
        let expected = expected.trim();
        assert!(!expected.is_empty(), "{stem}.expected is empty");
        let err = match throng_scene::load(scene) {
            Ok(_) => {
                failures.push(format!("{name}: loaded without error"));
                continue;
            }
            Err(e) => e,
        };
        let text = err.to_string();
        if !text.contains(expected) {
            failures.push(format!("{name}: expected `{expected}` in\n    {text}"));
        }
        if !text.contains(&name) {
            failures.push(format!(
                "{name}: the message does not name the file: {text}"
            ));
        }
        let file_level = FILE_LEVEL.iter().any(|f| expected.contains(f));
        if !file_level && err.line.is_none() {
            failures.push(format!("{name}: no line number in {text}"));
        }
        if err.line.is_some() && !text.contains(&format!("{name}:{}:", err.line.unwrap())) {
            failures.push(format!(
                "{name}: the line is not shown as file:line: {text}"
            ));
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn syntax_errors_point_at_the_offending_line() {
    let dir = corpus();
    let line_of = |name: &str| throng_scene::load(dir.join(name)).unwrap_err().line;
    // `[[agents]` is on line 5; the stray `,` before `]` on line 4 (serde_json reports the
    // `]` that follows it, on line 4 too).
    assert_eq!(line_of("01-toml-syntax.toml"), Some(5));
    assert_eq!(line_of("02-json-syntax.json"), Some(4));
    // Semantic errors found after parsing are placed too: `radius = -1` is on line 16.
    assert_eq!(line_of("12-negative-radius.toml"), Some(16));
    assert_eq!(line_of("40-json-negative-radius.json"), Some(5));
    // The unknown key itself.
    assert_eq!(line_of("03-unknown-field-defaults.toml"), Some(3));
    // The XML element at fault.
    assert_eq!(line_of("30-xml-bad-number.xml"), Some(11));
}
