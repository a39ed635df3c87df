//! The navigation and robustness scenes of `scenes/`, run to their end through the binary:
//! what each is there to show is read back from its `summary.json`.

mod common;

use common::*;
use predicates::prelude::*;
use serde_json::Value;

/// Runs a shipped scene to its end; returns the summary and the human summary on stdout.
fn run(name: &str) -> (Value, String) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join(name);
    let assert = throng(tmp.path())
        .args(["run", "--quiet", "--record-every", "1000", "--out"])
        .arg(&out)
        .arg(scenes_dir().join(format!("{name}.toml")))
        .assert()
        .success()
        .stderr(predicate::str::contains("panicked").not());
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).into_owned();
    (summary(&out), stdout)
}

fn u64_of(s: &Value, key: &str) -> u64 {
    s[key].as_u64().unwrap_or_else(|| panic!("{key} in {s}"))
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn blocks_with_a_roadmap_all_arrive_and_nobody_enters_a_block() {
    let (s, _) = run("blocks_roadmap");
    assert_eq!(s["all_arrived"], true, "{s}");
    assert_eq!(u64_of(&s, "arrived"), 100);
    assert_eq!(u64_of(&s, "agents_inside_obstacle"), 0, "{s}");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn the_evacuation_empties_the_room_through_the_door_and_reports_the_flow() {
    let (s, _) = run("evacuation");
    assert_eq!(u64_of(&s, "agents"), 500);
    assert_eq!(u64_of(&s, "removed"), 500, "everyone left: {s}");
    let flow = s["flow"].as_f64().expect("a flow with 500 removals");
    eprintln!(
        "evacuation: {flow:.2} agents/s through the 2 m door, {} steps",
        s["steps"]
    );
    // A 2 m door passes roughly 1-2 pedestrians per metre and second.
    assert!((1.0..=6.0).contains(&flow), "flow {flow} agents/s");
    assert_eq!(u64_of(&s, "agents_inside_obstacle"), 0, "{s}");
}

#[test]
fn the_u_trap_stalls_direct_navigation_and_the_summary_says_so() {
    let (direct, text) = run("u_trap_direct");
    assert_eq!(direct["all_arrived"], false, "{direct}");
    assert_eq!(u64_of(&direct, "arrived"), 0);
    assert!(u64_of(&direct, "stalled") > 0, "{direct}");
    assert!(
        text.contains("stalled"),
        "the human summary mentions stalls:\n{text}"
    );
    for name in ["u_trap_roadmap", "u_trap_flow_field"] {
        let (s, _) = run(name);
        assert_eq!(s["all_arrived"], true, "{name}: {s}");
        assert_eq!(u64_of(&s, "agents_inside_obstacle"), 0, "{name}");
    }
}

#[test]
fn symmetric_encounters_resolve_the_same_way_every_run() {
    for name in ["head_on", "crossing4"] {
        let (first, _) = run(name);
        assert_eq!(first["all_arrived"], true, "{name}: {first}");
        assert!(
            first["min_separation"].as_f64().unwrap() > -0.01,
            "{name}: {first}"
        );
        let (second, _) = run(name);
        for key in [
            "steps",
            "mean_time_to_goal",
            "min_separation",
            "mean_path_length_ratio",
        ] {
            assert_eq!(
                first[key], second[key],
                "{name}: {key} differs between runs"
            );
        }
    }
}
