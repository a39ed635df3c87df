//! A resolved scene written with serde and read back is the same scene: it builds the same
//! world, agent for agent. A plan read back with impossible numbers is refused where the
//! world is built, naming the agent.

use std::path::Path;
use throng_scene::{load, Scene};

fn shipped(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name);
    load(&path).unwrap()
}

#[test]
fn a_scene_survives_json_and_builds_the_same_world() {
    for name in [
        "blocks_roadmap.toml",
        "evacuation.toml",
        "u_trap_flow_field.toml",
    ] {
        let scene = shipped(name);
        let json = serde_json::to_string(&scene).unwrap();
        let back: Scene = serde_json::from_str(&json).unwrap();
        assert_eq!(format!("{back:?}"), format!("{scene:?}"), "{name}");
        let (a, _, nav_a) = scene.build_world().unwrap();
        let (b, _, nav_b) = back.build_world().unwrap();
        assert_eq!(a.positions(), b.positions(), "{name}");
        assert_eq!(nav_a.config(), nav_b.config(), "{name}");
    }
}

#[test]
fn an_impossible_plan_read_back_is_refused_naming_the_agent() {
    let scene = shipped("evacuation.toml");
    let mut json: serde_json::Value = serde_json::to_value(&scene).unwrap();
    json["agents"][3]["plan"]["pref_speed"] = (-2.0).into();
    let back: Scene = serde_json::from_value(json).unwrap();
    let e = back.build_world().unwrap_err().to_string();
    assert!(e.contains("agent 3") && e.contains("pref_speed"), "{e}");
}
