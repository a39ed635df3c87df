//! Property tests of the three loaders: arbitrary bytes, and arbitrary mutations of every
//! shipped scene (and of the shared SteerSuite and JSON fixtures), are loaded or refused
//! with an error naming the file; nothing panics, and nothing small takes a second.
//!
//! The mutations delete short ranges, and insert or overwrite with tokens that break
//! syntax, types and ranges (`1e39`, `nan`, brackets, quotes, a new table). They never add
//! digits to a number, so a mutated scene is never much larger than its original and the
//! time bound stays a bound on the loader, not on the size of the crowd it describes.

use proptest::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use throng_scene::{parse_str, Format};

/// Loading anything this test makes must finish within this (a hang detector, not a speed
/// claim: the inputs are at most a few kilobytes).
const BOUND: Duration = Duration::from_secs(1);

const TOKENS: &[&str] = &[
    "1e39",
    "-1e39",
    "nan",
    "inf",
    "-",
    ".",
    ",",
    "[",
    "]",
    "{",
    "}",
    "\"",
    "'",
    "=",
    ":",
    "\n",
    "\n[[agents]]\n",
    "\n[simulation]\n",
    "<",
    ">",
    "</agent>",
    "<agent>",
    "&",
    "\u{feff}",
    "\u{0}",
    "é",
    "true",
    "null",
    "e",
];

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every shipped scene and shared fixture, with its format (read once).
fn corpus() -> &'static [(String, String, Format)] {
    static CORPUS: std::sync::OnceLock<Vec<(String, String, Format)>> = std::sync::OnceLock::new();
    CORPUS.get_or_init(read_corpus)
}

fn read_corpus() -> Vec<(String, String, Format)> {
    let mut out = Vec::new();
    for dir in ["scenes", "testdata/scenes"] {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(repo().join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        paths.sort();
        for p in paths {
            if let Some(format) = Format::from_path(&p) {
                let name = p.file_name().unwrap().to_string_lossy().into_owned();
                out.push((name, std::fs::read_to_string(&p).unwrap(), format));
            }
        }
    }
    // A JSON scene: the JSON form of the head-on scene.
    out.push((
        "head_on.json".to_owned(),
        r#"{"simulation": {"time_step": 0.25, "max_steps": 600},
            "defaults": {"radius": 0.5, "max_speed": 1.5, "pref_speed": 1.2},
            "agents": [{"position": [-5, 0], "goal": [5, 0]},
                       {"position": [5, 0], "goal": [-5, 0]}],
            "obstacles": [{"vertices": [[-1, 2], [1, 2], [1, 3], [-1, 3]]}]}"#
            .to_owned(),
        Format::Json,
    ));
    out
}

/// Loads `text`, requiring no panic, an error that names the file, and the time bound.
fn check(name: &str, text: &str, format: Format) -> Result<(), TestCaseError> {
    let origin = Path::new(name);
    let started = Instant::now();
    let result = catch_unwind(AssertUnwindSafe(|| parse_str(text, format, origin)));
    let took = started.elapsed();
    let Ok(result) = result else {
        return Err(TestCaseError::fail(format!(
            "{name}: the loader panicked on {text:?}"
        )));
    };
    prop_assert!(took < BOUND, "{name}: loading took {took:?}");
    if let Err(e) = result {
        let m = e.to_string();
        prop_assert!(
            m.starts_with(name),
            "{name}: the error does not name the file: {m}"
        );
    }
    Ok(())
}

#[derive(Clone, Debug)]
enum Edit {
    /// Delete up to 8 bytes at a fraction of the text.
    Delete(f64, usize),
    /// Insert a token there.
    Insert(f64, usize),
    /// Overwrite one character there with a token.
    Replace(f64, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0f64, 1usize..8).prop_map(|(at, n)| Edit::Delete(at, n)),
        (0.0..1.0f64, 0..TOKENS.len()).prop_map(|(at, t)| Edit::Insert(at, t)),
        (0.0..1.0f64, 0..TOKENS.len()).prop_map(|(at, t)| Edit::Replace(at, t)),
    ]
}

/// The character boundary nearest below the fraction `at` of `text`.
fn boundary(text: &str, at: f64) -> usize {
    let mut i = ((text.len() as f64) * at) as usize;
    while i > 0 && !text.is_char_boundary(i) {
        i -= 1;
    }
    i.min(text.len())
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut s = text.to_owned();
    for e in edits {
        match *e {
            Edit::Delete(at, n) => {
                let a = boundary(&s, at);
                let mut b = (a + n).min(s.len());
                while !s.is_char_boundary(b) {
                    b += 1;
                }
                s.replace_range(a..b, "");
            }
            Edit::Insert(at, t) => {
                let a = boundary(&s, at);
                s.insert_str(a, TOKENS[t]);
            }
            Edit::Replace(at, t) => {
                let a = boundary(&s, at);
                let b = s[a..].chars().next().map_or(a, |c| a + c.len_utf8());
                s.replace_range(a..b, TOKENS[t]);
            }
        }
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    #[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
    fn arbitrary_bytes_are_loaded_or_refused(
        bytes in proptest::collection::vec(any::<u8>(), 0..1024),
        which in 0usize..3,
    ) {
        let text = String::from_utf8_lossy(&bytes);
        let (name, format) = [
            ("bytes.toml", Format::Toml),
            ("bytes.json", Format::Json),
            ("bytes.xml", Format::SteerSuiteXml),
        ][which];
        check(name, &text, format)?;
    }

    #[test]
    #[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
    fn mutated_scenes_are_loaded_or_refused(
        which in any::<prop::sample::Index>(),
        edits in proptest::collection::vec(edit(), 1..6),
    ) {
        let corpus = corpus();
        let (name, text, format) = &corpus[which.index(corpus.len())];
        let mutated = apply(text, &edits);
        check(name, &mutated, *format)?;
    }
}

#[test]
fn the_corpus_loads_unmutated() {
    let corpus = corpus();
    assert!(corpus.len() >= 17, "{} scenes", corpus.len());
    for (name, text, format) in corpus {
        parse_str(text, *format, Path::new(name)).unwrap_or_else(|e| panic!("{e}"));
    }
}
