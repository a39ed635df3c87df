//! `throng run --html` and `throng view`: the page and the header it is made from, on a
//! small scene with a spawner, an exit, a boundary and a pillar. (The page itself is tested
//! in a browser by crates/throng-view/js-tests.)

mod common;

use common::*;
use std::collections::BTreeSet;
use std::path::Path;
use throng_view::{Header, PolygonKind, Region};

fn run_spawn_exit(cwd: &Path, out: &Path, extra: &[&str]) {
    throng(cwd)
        .args(["run", "--quiet", "--out"])
        .arg(out)
        .args(extra)
        .arg(shared_scene("spawn_exit.toml"))
        .assert()
        .success();
}

/// The JSON header embedded in a page.
fn page_header(page: &str) -> serde_json::Value {
    let start = page.find("id=\"throng-header\">").expect("a header") + 19;
    let len = page[start..].find("</script>").expect("closed");
    serde_json::from_str(&page[start..start + len]).expect("JSON")
}

#[test]
fn html_writes_the_page_and_a_header_that_matches_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("se");
    run_spawn_exit(tmp.path(), &out, &["--html"]);
    assert_eq!(
        entries(&out),
        [
            "summary.json",
            "trajectories.csv",
            "view.json",
            "viewer.html"
        ]
    );
    let header: Header =
        serde_json::from_str(&std::fs::read_to_string(out.join("view.json")).unwrap()).unwrap();
    assert_eq!(header.scene, "spawn_exit");
    assert_eq!(header.summary, summary(&out));
    let ids: Vec<u32> = header.agents.iter().map(|a| a.id).collect();
    assert_eq!(ids, (0..31).collect::<Vec<_>>());
    // Everyone left through the exit, and the exit is marked as one.
    assert!(header.agents.iter().all(|a| a.removed_step.is_some()));
    assert!(header
        .agents
        .iter()
        .all(|a| a.arrival_step == a.removed_step));
    let exits: Vec<_> = header.goals.iter().filter(|g| g.exit).collect();
    assert_eq!(exits.len(), 1);
    assert!(matches!(exits[0].region, Region::Rect { .. }));
    let last_goal = |i: usize| *header.agents[i].goals.last().unwrap() as usize;
    assert!(header.goals[last_goal(0)].exit && header.goals[last_goal(30)].exit);
    // The spawned agents are in the spawner's group.
    let spawner = header.groups.iter().position(|g| g == "spawner 1").unwrap() as u32;
    assert!(header.agents[1..].iter().all(|a| a.group == spawner));
    assert_ne!(header.agents[0].group, spawner);
    assert_eq!(header.spawns.len(), 1);
    let kinds: BTreeSet<_> = header
        .obstacles
        .iter()
        .map(|o| format!("{:?}", o.kind))
        .collect();
    assert!(kinds.contains(&format!("{:?}", PolygonKind::Boundary)));
    assert!(kinds.contains(&format!("{:?}", PolygonKind::Solid)));
    // The page embeds every recorded step of trajectories.csv, and the last step, when
    // everyone had left (so it has no row).
    let page = std::fs::read_to_string(out.join("viewer.html")).unwrap();
    let embedded = page_header(&page);
    let mut steps: BTreeSet<u64> = csv_rows(&out)
        .iter()
        .map(|r| r[0].parse().unwrap())
        .collect();
    assert!(steps.insert(summary(&out)["steps"].as_u64().unwrap()));
    let embedded_steps: Vec<u64> = serde_json::from_value(embedded["steps"].clone()).unwrap();
    assert_eq!(embedded_steps, steps.into_iter().collect::<Vec<_>>());
    assert_eq!(embedded["decimation"]["velocities_dropped"], false);
}

#[test]
fn view_writes_the_same_page_again_from_the_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("se");
    run_spawn_exit(tmp.path(), &out, &["--html", "--record-every", "3"]);
    let first = std::fs::read(out.join("viewer.html")).unwrap();
    std::fs::remove_file(out.join("viewer.html")).unwrap();
    throng(tmp.path())
        .arg("view")
        .arg(&out)
        .assert()
        .success()
        .stdout(predicates::str::contains("viewer.html"));
    let again = std::fs::read(out.join("viewer.html")).unwrap();
    assert!(first == again, "the page differs from the run's");
}

#[test]
fn view_needs_view_json_and_says_what_writes_it() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("se");
    run_spawn_exit(tmp.path(), &out, &[]);
    throng(tmp.path())
        .arg("view")
        .arg(&out)
        .assert()
        .code(2)
        .stderr(predicates::str::contains("view.json"))
        .stderr(predicates::str::contains("throng run --html"));
    assert!(!out.join("viewer.html").exists());
}
