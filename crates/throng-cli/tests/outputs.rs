//! The files of a run: CSV, JuPedSim SQLite (loaded by the real PedPy), SVG and summary, on
//! a small scene with a spawner, an exit, a boundary and a pillar.

mod common;

use common::*;
use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command as Process;

/// Runs `testdata/scenes/spawn_exit.toml` with `extra` arguments into `out`.
fn run_spawn_exit(cwd: &Path, out: &Path, extra: &[&str]) -> serde_json::Value {
    throng(cwd)
        .args(["run", "--quiet", "--out"])
        .arg(out)
        .args(extra)
        .arg(shared_scene("spawn_exit.toml"))
        .assert()
        .success();
    summary(out)
}

#[test]
fn spawners_add_agents_with_new_ids_and_exits_remove_them() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("se");
    let s = run_spawn_exit(tmp.path(), &out, &[]);
    assert_eq!(s["agents"], 31);
    assert_eq!(s["spawned"], 30);
    assert_eq!(s["arrived"], 31);
    assert_eq!(s["removed"], 31);
    assert_eq!(s["all_arrived"], true);
    assert!(s["flow"].as_f64().unwrap() > 0.0);
    assert_eq!(s["agents_inside_obstacle"], 0);
    let rows = csv_rows(&out);
    let ids: BTreeSet<u32> = rows.iter().map(|r| r[1].parse().unwrap()).collect();
    assert_eq!(
        ids,
        (0..31).collect(),
        "scene agent 0, spawned agents 1..=30"
    );
    // The spawner starts at 0.5 s = step 5: before it, only agent 0 is there.
    let at_step = |step: &str| rows.iter().filter(|r| r[0] == step).count();
    assert_eq!(at_step("4"), 1);
    assert!(at_step("5") >= 2);
    // Spawned agents start inside the spawner's region.
    let mut first_seen = std::collections::BTreeMap::new();
    for r in &rows {
        first_seen
            .entry(r[1].clone())
            .or_insert((r[2].clone(), r[3].clone()));
    }
    for (id, (x, y)) in first_seen.iter().filter(|(id, _)| *id != "0") {
        let (x, y): (f32, f32) = (x.parse().unwrap(), y.parse().unwrap());
        assert!(
            (0.5..=3.0).contains(&x) && (1.0..=7.0).contains(&y),
            "agent {id} at {x},{y}"
        );
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn sqlite_trajectories_load_in_pedpy() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("se");
    run_spawn_exit(tmp.path(), &out, &["--sqlite", "--record-every", "2"]);
    let db = out.join("trajectories.sqlite");
    assert!(db.is_file());
    assert!(entries(&out).iter().all(|n| !n.ends_with(".tmp")));

    // Frames that hold agents: every even step with a CSV row (the CSV's extra last step,
    // if odd, is not on the frame clock).
    let rows = csv_rows(&out);
    let frames: BTreeSet<u64> = rows
        .iter()
        .map(|r| r[0].parse::<u64>().unwrap())
        .filter(|s| s % 2 == 0)
        .collect();

    let probe = Process::new("python3")
        .args(["-c", "import pedpy"])
        .output();
    match probe {
        Err(e) => {
            println!("skipped the PedPy check: python3 is not available ({e})");
            return;
        }
        Ok(o) if !o.status.success() => {
            println!(
                "skipped the PedPy check: pedpy is not installed (pip install pedpy): {}",
                String::from_utf8_lossy(&o.stderr)
                    .lines()
                    .last()
                    .unwrap_or("")
            );
            return;
        }
        Ok(_) => {}
    }
    let script = "
import sys, pathlib, pedpy
p = pathlib.Path(sys.argv[1])
t = pedpy.load_trajectory_from_jupedsim_sqlite(trajectory_file=p)
w = pedpy.load_walkable_area_from_jupedsim_sqlite(trajectory_file=p)
print(t.data.frame.nunique(), t.frame_rate, len(w.polygon.interiors), round(w.area, 3))
";
    let output = Process::new("python3")
        .args(["-c", script])
        .arg(&db)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "pedpy failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    println!("pedpy loaded {}: {stdout}", db.display());
    let fields: Vec<&str> = stdout.split_whitespace().collect();
    assert_eq!(fields[0].parse::<usize>().unwrap(), frames.len(), "frames");
    assert_eq!(
        fields[1].parse::<f64>().unwrap(),
        5.0,
        "fps = 1 / (0.1 s · 2)"
    );
    assert_eq!(fields[2], "1", "the pillar is a hole in the walkable area");
    assert_eq!(
        fields[3].parse::<f64>().unwrap(),
        20.0 * 8.0 - 4.0,
        "area, m²"
    );
}

#[test]
fn svg_is_a_to_scale_picture_with_obstacles_paths_starts_and_goals() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("se");
    run_spawn_exit(tmp.path(), &out, &["--svg"]);
    let svg = std::fs::read_to_string(out.join("trajectories.svg")).unwrap();
    assert!(svg.starts_with("<?xml"));
    assert!(svg.trim_end().ends_with("</svg>"));
    for group in ["obstacles", "paths", "starts", "goals"] {
        assert!(svg.contains(&format!("<g id=\"{group}\"")), "{group}");
    }
    assert_eq!(svg.matches("<polyline").count(), 31, "one path per agent");
    // The pillar, with y flipped (SVG's y points down): 9,-3 11,-3 11,-5 9,-5.
    assert!(svg.contains(r#"<polygon points="9,-3 11,-3 11,-5 9,-5"/>"#));
    assert_eq!(
        entries(&out),
        ["summary.json", "trajectories.csv", "trajectories.svg"]
    );
}
