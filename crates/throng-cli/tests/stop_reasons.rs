//! Why a run stops, as `summary.json` and the printed line say it: `all_arrived` only when
//! every agent arrived, `all_settled` when the rest never had a goal; and relay spawners,
//! which release each agent once the previous one has arrived.

mod common;

use common::*;
use predicates::prelude::*;
use throng_sim::{Simulation, StopReason};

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

const RELAY: &str = r#"
[simulation]
time_step = 0.1
max_steps = 2000

[defaults]
radius = 0.3
pref_speed = 1.2
max_speed = 1.5

[[spawners]]
region = { circle = { center = [0.0, 0.0], radius = 0.5 } }
relay = true
count = 4
start_time = 0.3
goal = [4.0, 0.0]
on_arrival = "remove"
"#;

#[test]
fn a_relay_spawner_releases_each_agent_after_the_previous_one_arrived() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("relay.toml");
    std::fs::write(&path, RELAY).unwrap();
    let scene = throng_scene::load(&path).unwrap();
    let mut sim = Simulation::new(&scene).unwrap();
    let summary = sim.run().unwrap();
    assert_eq!(summary.stop_reason, StopReason::AllArrived);
    let agents = sim.agents();
    assert_eq!(agents.len(), 4);
    // The first enters at its start time, 0.3 s = state 3.
    assert_eq!(agents[0].spawn_step, 3);
    for pair in agents.windows(2) {
        let arrived = pair[0].arrival_step.expect("every relay agent arrives");
        // In the state after its predecessor arrived (and left), never before.
        assert_eq!(pair[1].spawn_step, arrived + 1, "{agents:?}");
    }
    // Never two relay agents in the world at once.
    for (k, a) in agents.iter().enumerate().skip(1) {
        assert!(a.spawn_step > agents[k - 1].removed_step.unwrap());
    }
}
