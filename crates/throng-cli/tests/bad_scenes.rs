//! The bad-input corpus in `testdata/bad_scenes/`: `NN-name.EXT` is a scene that must be refused
//! and `NN-name.expected` a piece of the message it must be refused with. Each one, through
//! the real binary: exit code 2, the message and the file's name on stderr, no panic, and no
//! output directory left behind — for `run --out DIR`, `run` (default `./out/<name>`) and
//! `validate`.

mod common;

use common::*;
use std::path::PathBuf;

/// (scene, expected substring) for every `.expected` file.
fn corpus() -> Vec<(PathBuf, String)> {
    let dir = bad_scenes_dir();
    let mut cases = Vec::new();
    for expected in files_with_extension(&dir, "expected") {
        let stem = expected.file_stem().unwrap().to_owned();
        let scene = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| {
                p.file_stem() == Some(stem.as_os_str())
                    && p.extension().is_some_and(|x| x != "expected")
            })
            .unwrap_or_else(|| panic!("no scene beside {}", expected.display()));
        let text = std::fs::read_to_string(&expected).unwrap();
        cases.push((scene, text.trim_end_matches(['\n', '\r']).to_owned()));
    }
    cases
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn every_bad_scene_is_refused_with_its_message_and_leaves_nothing() {
    let cases = corpus();
    assert!(cases.len() >= 25, "the corpus has {} cases", cases.len());
    let tmp = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    for (scene, expected) in &cases {
        let file_name = scene.file_name().unwrap().to_string_lossy().into_owned();
        let out = tmp.path().join("explicit");
        for command in ["run --out", "run", "validate"] {
            let mut cmd = throng(tmp.path());
            match command {
                "run --out" => cmd.arg("run").arg("--quiet").arg("--out").arg(&out),
                "run" => cmd.arg("run").arg("--quiet"),
                _ => cmd.arg("validate"),
            };
            cmd.arg(scene);
            let output = cmd.output().unwrap();
            let stderr = String::from_utf8_lossy(&output.stderr);
            let problems = [
                (output.status.code() != Some(2), "exit code is not 2"),
                (!stderr.contains(expected.as_str()), "message missing"),
                (!stderr.contains(&file_name), "file name missing"),
                (!stderr.starts_with("error: "), "not an `error:` line"),
                (stderr.contains("panicked"), "panicked"),
                (out.exists(), "output directory left behind"),
                (tmp.path().join("out").exists(), "default ./out left behind"),
            ];
            for (bad, what) in problems {
                if bad {
                    failures.push(format!(
                        "{file_name} ({command}): {what}; exit {:?}; expected {expected:?}; \
                         stderr: {stderr}",
                        output.status.code()
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
