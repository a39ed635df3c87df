//! Every numeric field of a scene, set to extreme literals: the scene is either refused with
//! the literal as written, or it loads with every number in its documented range and its
//! world steps without a non-finite position or velocity.

use std::path::Path;
use throng_core::glam::Vec2;
use throng_nav::NavEvents;
use throng_scene::limits::{MAX_RADIUS, MAX_SPEED, WORLD_EXTENT};
use throng_scene::{parse_str, Format, Goal, Scene};

/// A scene with one of each table; `{V}` marks the field under test.
fn scene_with(field: &str, literal: &str) -> String {
    let value = |name: &str, default: &str| {
        if name == field {
            literal.to_string()
        } else {
            default.to_string()
        }
    };
    format!(
        r#"
[simulation]
time_step = {ts}
allow_overlap = true

[defaults]
radius = {radius}
max_speed = {max_speed}
pref_speed = {pref_speed}
neighbor_dist = {nd}
time_horizon = {th}
time_horizon_obst = {tho}
goal_radius = {gr}
priority = {prio}

[[agents]]
position = [{px}, 0.0]
goal = [20.0, {gy}]

[[groups]]
kind = "circle"
center = [{cx}, 50.0]
radius = {cr}
count = 3
agent_radius = 0.3

[[groups]]
kind = "grid"
origin = [100.0, 100.0]
columns = 2
rows = 2
spacing = {sp}
jitter = {jit}
goal_offset = [{ox}, 0.0]

[[obstacles]]
vertices = [[-5.0, -5.0], [{vx}, -5.0], [-4.0, -4.0]]

[[spawners]]
region = {{ circle = {{ center = [200.0, 0.0], radius = {rr} }} }}
rate = {rate}
count = 2
start_time = {st}
goal = [210.0, 0.0]
"#,
        ts = value("simulation.time_step", "0.1"),
        radius = value("defaults.radius", "0.3"),
        max_speed = value("defaults.max_speed", "1.5"),
        pref_speed = value("defaults.pref_speed", "1.0"),
        nd = value("defaults.neighbor_dist", "5.0"),
        th = value("defaults.time_horizon", "2.0"),
        tho = value("defaults.time_horizon_obst", "2.0"),
        gr = value("defaults.goal_radius", "0.3"),
        prio = value("defaults.priority", "1.0"),
        px = value("agents[0].position[0]", "0.0"),
        gy = value("agents[0].goal[1]", "0.0"),
        cx = value("groups[0].center[0]", "0.0"),
        cr = value("groups[0].radius", "10.0"),
        sp = value("groups[1].spacing", "2.0"),
        jit = value("groups[1].jitter", "0.0"),
        ox = value("groups[1].goal_offset[0]", "10.0"),
        vx = value("obstacles[0].vertices[1][0]", "-4.0"),
        rr = value("spawners[0].region.circle.radius", "1.0"),
        rate = value("spawners[0].rate", "1.0"),
        st = value("spawners[0].start_time", "0.0"),
    )
}

const FIELDS: &[&str] = &[
    "simulation.time_step",
    "defaults.radius",
    "defaults.max_speed",
    "defaults.pref_speed",
    "defaults.neighbor_dist",
    "defaults.time_horizon",
    "defaults.time_horizon_obst",
    "defaults.goal_radius",
    "defaults.priority",
    "agents[0].position[0]",
    "agents[0].goal[1]",
    "groups[0].center[0]",
    "groups[0].radius",
    "groups[1].spacing",
    "groups[1].jitter",
    "groups[1].goal_offset[0]",
    "obstacles[0].vertices[1][0]",
    "spawners[0].region.circle.radius",
    "spawners[0].rate",
    "spawners[0].start_time",
];

const LITERALS: &[&str] = &[
    "1e39", "-1e39", "3.4e38", "1e38", "1e-46", "-1e-46", "1e-30", "2e7", "-2e7", "1e7", "9.99e6",
    "1e4", "1e3", "1e-4", "0.0", "-0.0", "nan", "inf", "-inf",
];

/// The world's coordinates stay within reach of the scene's extent.
fn in_world(p: Vec2) -> bool {
    p.is_finite() && p.abs().max_element() <= WORLD_EXTENT
}

fn check_loaded(scene: &Scene, what: &str) {
    for a in &scene.agents {
        assert!(in_world(a.position), "{what}: start {}", a.position);
        assert!(
            a.params.radius > 0.0 && a.params.radius <= MAX_RADIUS,
            "{what}"
        );
        assert!(a.params.max_speed <= MAX_SPEED && a.plan.pref_speed <= MAX_SPEED);
        for g in &a.plan.goals {
            let inside = match *g {
                Goal::Point(p) => in_world(p),
                Goal::Circle { center, radius } => in_world(center) && radius <= WORLD_EXTENT,
                Goal::Rect { min, max } => in_world(min) && in_world(max),
            };
            assert!(inside, "{what}: goal {g:?}");
        }
    }
    let (mut world, handles, mut navigator) = scene.build_world().unwrap();
    let mut events = NavEvents::default();
    for _ in 0..5 {
        navigator.update(&mut world, &mut events);
        world.step();
    }
    for (p, v) in world.positions().iter().zip(world.velocities()) {
        assert!(p.is_finite() && v.is_finite(), "{what}: {p} {v}");
    }
    assert_eq!(handles.len(), scene.agents.len());
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn every_field_is_refused_as_written_or_loads_in_range() {
    let mut refused = 0;
    for field in FIELDS {
        for literal in LITERALS {
            let text = scene_with(field, literal);
            let what = format!("{field} = {literal}");
            match parse_str(&text, Format::Toml, Path::new("r.toml")) {
                Ok(scene) => check_loaded(&scene, &what),
                Err(e) => {
                    refused += 1;
                    let shown = e.to_string();
                    let named = e.field.clone().unwrap_or_default();
                    // The value itself, shown as written, at its own path (a point's
                    // coordinate is reported with the whole point)...
                    let own = shown.contains(&format!("got {literal}"))
                        || shown.contains(&format!("got [{literal}"))
                        || shown.contains(&format!(", {literal}]"));
                    let own = own && field.starts_with(named.as_str()) && !named.is_empty();
                    // ... or a start or goal the group derives from it, outside the world.
                    let derived = (shown.contains("would start at")
                        || shown.contains("would head for"))
                        && field.starts_with(named.split('.').next().unwrap_or("?"));
                    assert!(own || derived, "{what}: {shown}");
                    assert!(e.line.is_some(), "{what}: no line: {shown}");
                }
            }
        }
    }
    // Most extreme literals are out of range somewhere.
    assert!(refused > FIELDS.len() * 5, "only {refused} refused");
}

#[test]
fn json_values_are_shown_as_written_too() {
    let text = r#"{"defaults": {"pref_speed": 1e39}, "agents": [{"position": [0, 0], "goal": [1, 1e-46]}]}"#;
    let e = parse_str(text, Format::Json, Path::new("r.json")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "r.json:1:29: defaults.pref_speed: must be at most 1000 m/s, got 1e39"
    );
    // A tiny coordinate rounds to 0, which is in range: accepted.
    let text = r#"{"agents": [{"position": [0, 0], "goal": [1, 1e-46]}]}"#;
    let s = parse_str(text, Format::Json, Path::new("r.json")).unwrap();
    assert_eq!(s.agents[0].plan.goals, [Goal::Point(Vec2::new(1.0, 0.0))]);
}
