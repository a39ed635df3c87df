//! Why a run stops, as `summary.json` and the printed line say it: `all_arrived` only when
//! every agent arrived, `all_settled` when the rest never had a goal. (Relay spawners are
//! tested in throng-sim's `spawners`.)

mod common;

use common::*;
use predicates::prelude::*;

const ONE_WALKS_ONE_STANDS: &str = r#"
[simulation]
time_step = 0.1
max_steps = 500

[defaults]
radius = 0.3
pref_speed = 1.0
max_speed = 1.5

[[agents]]
position = [0.0, 0.0]
goal = [3.0, 0.0]

[[agents]]
position = [0.0, 5.0]
goals = []
"#;

#[test]
fn a_run_whose_other_agents_have_no_goal_stops_settled_not_arrived() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("settled.toml");
    std::fs::write(&scene, ONE_WALKS_ONE_STANDS).unwrap();
    let out = tmp.path().join("out");
    throng(tmp.path())
        .args(["run", "--quiet", "--out"])
        .arg(&out)
        .arg(&scene)
        .assert()
        .success()
        .stdout(predicate::str::contains(
            "stopped: all settled (every agent with a goal arrived; 1 never had one to reach)",
        ));
    let s = summary(&out);
    assert_eq!(s["stop_reason"], "all_settled", "{s}");
    assert_eq!(s["all_arrived"], false);
    assert_eq!(s["arrived"], 1);
    assert!(s["steps"].as_u64().unwrap() < 500, "{s}");

    // With both agents heading somewhere, the same run ends with everyone arrived.
    let both = ONE_WALKS_ONE_STANDS.replace("goals = []", "goal = [3.0, 5.0]");
    std::fs::write(&scene, both).unwrap();
    throng(tmp.path())
        .args(["run", "--quiet", "--out"])
        .arg(&out)
        .arg(&scene)
        .assert()
        .success()
        .stdout(predicate::str::contains("stopped: all arrived"));
    let s = summary(&out);
    assert_eq!(s["stop_reason"], "all_arrived", "{s}");
    assert_eq!(s["all_arrived"], true);
}
