//! Spawners in whole runs: relay spawners release each agent once the previous one has
//! arrived, and SteerSuite emitters do the same.

mod common;

use common::*;
use throng_scene::Navigation;
use throng_sim::{RunOptions, Simulation, StopReason};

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
    let scene = toml(RELAY);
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

/// The hand-made test case `testdata/scenes/steersuite_routes.xml`: a trapped agent, an
/// emitter into a box goal, an idle bystander.
#[test]
fn imported_agents_plan_round_obstacles_and_emitters_relay() {
    let scene = shared("steersuite_routes.xml");
    let mut sim = Simulation::new(&scene).unwrap();
    let summary = sim.run().unwrap();
    assert_eq!(summary.stop_reason, StopReason::AllSettled);
    // The emitter's agents (ids 2..) enter one after another, each in the state after the
    // one before it reached the box and left.
    let relayed: Vec<_> = sim.agents().iter().filter(|a| a.id >= 2).collect();
    assert_eq!(relayed.len(), 10);
    for pair in relayed.windows(2) {
        assert_eq!(pair[1].spawn_step, pair[0].removed_step.unwrap() + 1);
    }
    // Walking straight at its target, the trapped agent stays in the U.
    let mut direct = scene;
    direct.agents[0].plan.navigation = Navigation::Direct;
    let options = RunOptions {
        steps: Some(3000),
        ..RunOptions::default()
    };
    let mut sim = Simulation::with_options(&direct, options).unwrap();
    sim.run().unwrap();
    assert_eq!(sim.agents()[0].arrival_step, None);
}
