//! Every scene in `scenes/` validates and runs; Circle and Blocks run to the end with every
//! agent arrived, and their outputs have the promised shape.

mod common;

use common::*;
use predicates::prelude::*;
use std::collections::BTreeSet;
use std::path::Path;

fn shipped_scenes() -> Vec<std::path::PathBuf> {
    let dir = scenes_dir();
    let mut scenes = files_with_extension(&dir, "toml");
    scenes.extend(files_with_extension(&dir, "json"));
    scenes.extend(files_with_extension(&dir, "xml"));
    scenes
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn every_shipped_scene_validates_and_runs_fifty_steps() {
    let scenes = shipped_scenes();
    assert!(
        scenes.len() >= 6,
        "scenes/ holds the six promised scenes: {scenes:?}"
    );
    let tmp = tempfile::tempdir().unwrap();
    for scene in &scenes {
        let name = scene.file_stem().unwrap().to_string_lossy().into_owned();
        throng(tmp.path())
            .arg("validate")
            .arg(scene)
            .assert()
            .success()
            .stdout(predicate::str::contains(format!("Scene `{name}`")));
        let out = tmp.path().join(&name);
        throng(tmp.path())
            .args(["run", "--quiet", "--steps", "50", "--out"])
            .arg(&out)
            .arg(scene)
            .assert()
            .success()
            .stderr(predicate::str::contains("panicked").not());
        let s = summary(&out);
        assert_eq!(s["scene"], name.as_str());
        assert!(s["steps"].as_u64().unwrap() <= 50, "{name}: {s}");
        assert!(s["agents"].as_u64().unwrap() > 0, "{name}");
        assert_eq!(
            entries(&out),
            ["summary.json", "trajectories.csv"],
            "{name}: only finished files, no temporaries"
        );
    }
}

/// Runs `scene` to its end into `out`, recording every `k`-th step.
fn run_to_end(cwd: &Path, scene: &Path, out: &Path, k: u64) -> serde_json::Value {
    throng(cwd)
        .args(["run", "--quiet", "--record-every", &k.to_string(), "--out"])
        .arg(out)
        .arg(scene)
        .assert()
        .success()
        .stdout(predicate::str::contains("stopped: all arrived"));
    summary(out)
}

/// Checks that the CSV holds `agents` rows for each of the states 0, k, 2k, … and the last.
fn check_csv(out: &Path, agents: usize, steps: u64, k: u64) {
    let rows = csv_rows(out);
    let mut expected_steps: BTreeSet<u64> = (0..=steps).step_by(k as usize).collect();
    expected_steps.insert(steps);
    assert_eq!(rows.len(), agents * expected_steps.len(), "CSV row count");
    let mut seen = BTreeSet::new();
    for chunk in rows.chunks(agents) {
        let step: u64 = chunk[0][0].parse().unwrap();
        assert!(
            chunk.iter().all(|r| r[0] == chunk[0][0]),
            "rows grouped by step"
        );
        let ids: Vec<u32> = chunk.iter().map(|r| r[1].parse().unwrap()).collect();
        assert_eq!(ids, (0..agents as u32).collect::<Vec<_>>(), "ids sorted");
        for r in chunk {
            for v in &r[2..] {
                assert!(v.parse::<f32>().unwrap().is_finite());
            }
        }
        seen.insert(step);
    }
    assert_eq!(seen, expected_steps);
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn circle_runs_until_all_250_agents_arrive() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("circle");
    let s = run_to_end(tmp.path(), &scenes_dir().join("circle.toml"), &out, 10);
    assert_eq!(s["agents"], 250);
    assert_eq!(s["spawned"], 0);
    assert_eq!(s["arrived"], 250);
    assert_eq!(s["all_arrived"], true);
    assert_eq!(s["stop_reason"], "all_arrived");
    let steps = s["steps"].as_u64().unwrap();
    assert!(steps > 1000 && steps < 20000, "steps {steps}");
    let (a50, a90, a100) = (
        s["arrival_step_50"].as_u64().unwrap(),
        s["arrival_step_90"].as_u64().unwrap(),
        s["arrival_step_100"].as_u64().unwrap(),
    );
    // The run stops when everyone is at their goal at once: an agent that arrived can be
    // nudged off its goal by those still passing, so that moment may come a little after
    // the last first arrival.
    assert!(a50 <= a90 && a90 <= a100 && a100 <= steps && steps - a100 < 200);
    // The 400 m crossing at 1 m/s takes at least 400 s less the goal radius.
    let t = s["mean_time_to_goal"].as_f64().unwrap();
    assert!(t > 398.0 && t < steps as f64 * 0.25, "mean time {t}");
    let ratio = s["mean_path_length_ratio"].as_f64().unwrap();
    assert!((0.99..1.5).contains(&ratio), "path ratio {ratio}");
    let min_sep = s["min_separation"].as_f64().unwrap();
    assert!(min_sep > -1.5 && min_sep < 2.1, "min separation {min_sep}");
    assert!(s["max_penetration_ratio"].as_f64().unwrap() >= 0.0);
    assert!(s["collisions"].is_u64());
    assert_eq!(s["agents_inside_obstacle"], 0);
    assert_eq!(s["removed"], 0);
    assert!(s["flow"].is_null());
    assert!(s["threads"].as_u64().unwrap() >= 1);
    assert!(s["wall_seconds"].as_f64().unwrap() > 0.0);
    assert!(s["agent_steps_per_second"].as_f64().unwrap() > 0.0);
    assert_eq!(s["sim_time"].as_f64().unwrap(), steps as f64 * 0.25);
    check_csv(&out, 250, steps, 10);
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn blocks_runs_until_all_100_agents_arrive() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("blocks");
    let s = run_to_end(tmp.path(), &scenes_dir().join("blocks.toml"), &out, 1);
    assert_eq!(s["agents"], 100);
    assert_eq!(s["arrived"], 100);
    assert_eq!(s["all_arrived"], true);
    assert_eq!(s["agents_inside_obstacle"], 0);
    let steps = s["steps"].as_u64().unwrap();
    assert_eq!(s["arrival_step_100"].as_u64(), Some(steps));
    check_csv(&out, 100, steps, 1);
}
