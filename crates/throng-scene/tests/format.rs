//! The TOML/JSON scene format: defaults and overrides, generators, goal rules, ids,
//! determinism of random placement, spawners, and the world built from a scene.

use std::path::Path;
use throng_core::glam::Vec2;
use throng_nav::NavEvents;
use throng_scene::{
    parse_str, Format, Goal, Navigation, ObstacleKind, OnArrival, Scene, SceneError, Stop,
};

fn toml(text: &str) -> Result<Scene, SceneError> {
    parse_str(text, Format::Toml, Path::new("test.toml"))
}

fn ok(text: &str) -> Scene {
    toml(text).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn built_in_defaults_are_rvo2_circle_values() {
    let s = ok("[[agents]]\nposition = [0, 0]\ngoal = [10, 0]\n");
    assert_eq!(s.simulation.time_step, 0.25);
    assert_eq!(s.simulation.max_steps, 20_000);
    assert_eq!(s.simulation.stop, Stop::AllArrived);
    assert_eq!(s.simulation.seed, 0);
    assert!(!s.simulation.allow_overlap);
    assert!(!s.simulation.rvo2_compatible);
    let a = &s.agents[0];
    assert_eq!(a.params, throng_core::AgentParams::default());
    assert_eq!(a.params.radius, 1.5);
    assert_eq!(a.plan.pref_speed, 1.0);
    assert_eq!(a.plan.goal_radius, 1.5);
    assert_eq!(a.plan.navigation, Navigation::Direct);
    assert_eq!(a.plan.on_arrival, OnArrival::Stop);
}

#[test]
fn agent_fields_override_defaults_which_override_built_ins() {
    let s = ok(r#"
[simulation]
time_step = 0.1
max_steps = 50
stop = "max_steps"
seed = 9
allow_overlap = true
rvo2_compatible = true

[defaults]
radius = 0.3
pref_speed = 1.3
navigation = "roadmap"

[[agents]]
position = [0, 0]
goal = [10, 0]

[[agents]]
position = [0, 5]
goal = [10, 5]
radius = 0.4
goal_radius = 2
max_neighbors = 3
on_arrival = "remove"
navigation = "flow_field"

[[groups]]
kind = "circle"
center = [100, 0]
radius = 10
count = 4
agent_radius = 0.5
time_horizon = 4
"#);
    let sim = s.simulation;
    assert_eq!(
        (
            sim.time_step,
            sim.max_steps,
            sim.stop,
            sim.seed,
            sim.allow_overlap,
            sim.rvo2_compatible
        ),
        (0.1, 50, Stop::MaxSteps, 9, true, true)
    );
    let (a, b, g) = (&s.agents[0], &s.agents[1], &s.agents[2]);
    assert_eq!(a.params.radius, 0.3);
    // The goal radius follows the agent's own radius unless set.
    assert_eq!(a.plan.goal_radius, 0.3);
    assert_eq!(a.plan.pref_speed, 1.3);
    assert_eq!(a.plan.navigation, Navigation::Roadmap);
    assert_eq!(b.params.radius, 0.4);
    assert_eq!(b.plan.goal_radius, 2.0);
    assert_eq!(b.params.max_neighbors, 3);
    assert_eq!(b.plan.on_arrival, OnArrival::Remove);
    assert_eq!(b.plan.navigation, Navigation::FlowField);
    assert_eq!(g.params.radius, 0.5);
    assert_eq!(g.plan.goal_radius, 0.5);
    assert_eq!(g.params.time_horizon, 4.0);
    assert_eq!(g.params.time_horizon_obst, 10.0);
    assert_eq!(g.plan.pref_speed, 1.3);
}

#[test]
fn ids_run_through_agents_then_groups_in_file_order() {
    let s = ok(r#"
[[groups]]
kind = "grid"
origin = [0, 100]
columns = 2
rows = 2
spacing = 4
goal_offset = [0, 10]

[[agents]]
position = [0, 0]
goal = [10, 0]

[[groups]]
kind = "circle"
center = [0, -100]
radius = 20
count = 3

[[agents]]
position = [0, 5]
goals = []
"#);
    assert_eq!(s.agents.len(), 9);
    assert!(s.agents.iter().enumerate().all(|(i, a)| a.id == i as u32));
    // [[agents]] first, whatever their place in the file.
    assert_eq!(s.agents[0].position, Vec2::new(0.0, 0.0));
    assert_eq!(s.agents[1].position, Vec2::new(0.0, 5.0));
    assert!(s.agents[1].plan.goals.is_empty());
    // Then the grid, row by row from the bottom, goals offset from each start.
    let grid: Vec<Vec2> = s.agents[2..6].iter().map(|a| a.position).collect();
    assert_eq!(
        grid,
        [
            Vec2::new(0.0, 100.0),
            Vec2::new(4.0, 100.0),
            Vec2::new(0.0, 104.0),
            Vec2::new(4.0, 104.0)
        ]
    );
    assert_eq!(s.agents[5].plan.goals, [Goal::Point(Vec2::new(4.0, 114.0))]);
    // Then the circle, heading for the antipodes through its centre.
    assert_eq!(s.agents[6].position, Vec2::new(20.0, -100.0));
    assert_eq!(
        s.agents[6].plan.goals,
        [Goal::Point(Vec2::new(-20.0, -100.0))]
    );
    assert_eq!(s.groups.len(), 2);
    assert_eq!(
        (s.groups[0].kind.as_str(), s.groups[0].ids.clone()),
        ("grid", 2..6)
    );
    assert_eq!(
        (s.groups[1].kind.as_str(), s.groups[1].ids.clone()),
        ("circle", 6..9)
    );
}

#[test]
fn goal_forms_and_sequences() {
    let s = ok(r#"
[[agents]]
position = [0, 0]
goals = [[5, 0], { circle = { center = [5, 5], radius = 1 } }, { rect = { min = [0, 8], max = [2, 9] } }]

[[groups]]
kind = "grid"
origin = [20, 0]
columns = 2
rows = 1
spacing = 2
agent_radius = 0.5
mirror_goal = true
center = [30, 0]

[[groups]]
kind = "circle"
center = [0, 50]
radius = 5
count = 2
goal = [0, 80]
"#);
    assert_eq!(
        s.agents[0].plan.goals,
        [
            Goal::Point(Vec2::new(5.0, 0.0)),
            Goal::Circle {
                center: Vec2::new(5.0, 5.0),
                radius: 1.0
            },
            Goal::Rect {
                min: Vec2::new(0.0, 8.0),
                max: Vec2::new(2.0, 9.0)
            }
        ]
    );
    // Mirror goals: the start reflected through `center`.
    assert_eq!(s.agents[1].plan.goals, [Goal::Point(Vec2::new(40.0, 0.0))]);
    assert_eq!(s.agents[2].plan.goals, [Goal::Point(Vec2::new(38.0, 0.0))]);
    // An explicit goal replaces the circle's antipode.
    assert_eq!(s.agents[3].plan.goals, [Goal::Point(Vec2::new(0.0, 80.0))]);
}

#[test]
fn json_is_the_same_schema() {
    let t = ok(r#"
[defaults]
radius = 0.4
[[agents]]
position = [1, 2]
goal = { circle = { center = [3, 4], radius = 1 } }
[[obstacles]]
vertices = [[10, 10], [12, 10], [11, 12]]
"#);
    let j = parse_str(
        r#"{ "defaults": { "radius": 0.4 },
             "agents": [ { "position": [1, 2], "goal": { "circle": { "center": [3, 4], "radius": 1 } } } ],
             "obstacles": [ { "vertices": [[10, 10], [12, 10], [11, 12]] } ] }"#,
        Format::Json,
        Path::new("test.json"),
    )
    .unwrap();
    assert_eq!(t.agents, j.agents);
    assert_eq!(t.obstacles, j.obstacles);
    assert_eq!(j.name, "test");
}

fn random_scene(seed: u64) -> Scene {
    ok(&format!(
        r#"
[simulation]
seed = {seed}

[[obstacles]]
vertices = [[4, 4], [6, 4], [6, 6], [4, 6]]

[[groups]]
kind = "random"
min = [0, 0]
max = [10, 10]
count = 60
agent_radius = 0.3
goal = [50, 50]

[[groups]]
kind = "grid"
origin = [20, 0]
columns = 3
rows = 3
spacing = 1
jitter = 0.2
agent_radius = 0.3
goal_offset = [0, 30]
"#
    ))
}

#[test]
fn random_placement_is_seeded_clear_and_inside_its_rectangle() {
    let a = random_scene(1);
    let b = random_scene(1);
    let c = random_scene(2);
    let positions = |s: &Scene| s.agents.iter().map(|a| a.position).collect::<Vec<_>>();
    assert_eq!(positions(&a), positions(&b));
    assert_ne!(positions(&a)[..60], positions(&c)[..60]);
    assert_ne!(positions(&a)[60..], positions(&c)[60..]);
    let random = &a.agents[..60];
    for (i, p) in random.iter().enumerate() {
        assert!(p.position.cmpge(Vec2::ZERO).all() && p.position.cmple(Vec2::splat(10.0)).all());
        // Clear of the block (its disc does not reach the square 4..6).
        let nearest = p.position.clamp(Vec2::splat(4.0), Vec2::splat(6.0));
        assert!(
            p.position.distance(nearest) >= 0.3 * (1.0 - 1e-4),
            "agent {i}"
        );
        for q in &random[..i] {
            assert!(p.position.distance(q.position) >= 0.6 * (1.0 - 1e-4));
        }
    }
    // Grid jitter: within 0.2 m of the lattice point on each axis.
    for (k, g) in a.agents[60..].iter().enumerate() {
        let lattice = Vec2::new(20.0 + (k % 3) as f32, (k / 3) as f32);
        assert!((g.position - lattice).abs().max_element() <= 0.2);
        assert_eq!(
            g.plan.goals,
            [Goal::Point(g.position + Vec2::new(0.0, 30.0))]
        );
    }
}

#[test]
fn allow_overlap_accepts_overlaps_but_never_a_start_inside_an_obstacle() {
    let base = r#"
[[agents]]
position = [0, 0]
goal = [10, 0]
[[agents]]
position = [0.5, 0]
goal = [10, 1]
"#;
    let e = toml(base).unwrap_err();
    assert!(e.message.contains("overlaps agent 0"), "{e}");
    assert_eq!(e.field.as_deref(), Some("agents[1]"));
    assert_eq!(e.line, Some(5));
    assert!(
        ok(&format!("[simulation]\nallow_overlap = true\n{base}"))
            .agents
            .len()
            == 2
    );
    let inside =
        "[simulation]\nallow_overlap = true\n[[agents]]\nposition = [5, 5]\ngoal = [0, 0]\n\
                  [[obstacles]]\nvertices = [[4, 4], [6, 4], [6, 6], [4, 6]]\n";
    let e = toml(inside).unwrap_err();
    assert!(e.message.contains("starts inside obstacles[0]"), "{e}");
}

#[test]
fn overlap_check_scales_to_large_grids() {
    // 40 000 agents touching exactly (spacing = diameter) are accepted. (How fast: the
    // `grid_40000` case of `cargo bench -p throng-scene --bench load`.)
    let s = ok(r#"
[[groups]]
kind = "grid"
origin = [0, 0]
columns = 200
rows = 200
spacing = 1.0
agent_radius = 0.5
goal_offset = [0, 500]
"#);
    assert_eq!(s.agents.len(), 40_000);
    // One agent too many, at the far end, is found.
    let e = toml(
        r#"
[[groups]]
kind = "grid"
origin = [0, 0]
columns = 200
rows = 200
spacing = 1.0
agent_radius = 0.5
goal_offset = [0, 500]
[[groups]]
kind = "circle"
center = [199.2, 199.0]
radius = 0.1
count = 1
agent_radius = 0.5
"#,
    )
    .unwrap_err();
    assert!(e.message.contains("overlaps agent 39999"), "{e}");
}

#[test]
fn spawners_and_boundaries() {
    let s = ok(r#"
[defaults]
radius = 0.3

[[obstacles]]
kind = "boundary"
vertices = [[-10, -10], [-10, 10], [10, 10], [10, -10]]

[[spawners]]
region = { rect = { min = [-9, -9], max = [-7, 9] } }
rate = 2.5
count = 40
start_time = 3
goals = [[0, 0], [8, 0]]
pref_speed = 1.2
on_arrival = "remove"
"#);
    assert!(s.agents.is_empty());
    assert_eq!(s.obstacles[0].kind, ObstacleKind::Boundary);
    let sp = &s.spawners[0];
    assert_eq!(
        (sp.release, sp.count, sp.start_time),
        (throng_scene::Release::Rate(2.5), 40, 3.0)
    );
    assert_eq!(sp.params.radius, 0.3);
    assert_eq!(sp.plan.pref_speed, 1.2);
    assert_eq!(sp.plan.on_arrival, OnArrival::Remove);
    assert_eq!(sp.plan.goals.len(), 2);
    // An agent outside the boundary is in its walls.
    let e = toml(
        r#"
[[obstacles]]
kind = "boundary"
vertices = [[-10, -10], [-10, 10], [10, 10], [10, -10]]
[[agents]]
position = [20, 0]
goal = [0, 0]
"#,
    )
    .unwrap_err();
    assert!(e.message.contains("starts inside obstacles[0]"), "{e}");
}

#[test]
fn the_built_world_follows_the_plans() {
    let s = ok(r#"
[simulation]
time_step = 0.1
[defaults]
radius = 0.3
pref_speed = 1.0
[[agents]]
position = [0, 0]
goal = [3, 0]
[[agents]]
position = [0, 5]
goals = []
[[obstacles]]
vertices = [[10, 10], [12, 10], [11, 12]]
"#);
    let (mut world, handles, mut nav) = s.build_world().unwrap();
    assert_eq!(world.step_params().time_step, 0.1);
    assert_eq!(world.obstacles().len(), 1);
    let mut events = NavEvents::default();
    for _ in 0..100 {
        nav.update(&mut world, &mut events);
        world.step();
    }
    assert!(
        world
            .position(handles[0])
            .unwrap()
            .distance(Vec2::new(3.0, 0.0))
            < 0.3
    );
    assert_eq!(world.position(handles[1]).unwrap(), Vec2::new(0.0, 5.0));
    assert_eq!(events.finished, [handles[0]]);
}

#[test]
fn describe_counts_what_the_scene_holds() {
    let s = random_scene(1);
    let d = s.describe();
    for part in [
        "Scene `test` (test.toml): 69 agents",
        "0 placed one by one, 69 from 2 groups: 60 random, 9 grid",
        "1 obstacle (1 solid, 0 enclosing)",
        "0 spawners",
        "Time step 0.25 s, at most 20000 steps (5000 s simulated)",
        "seed 1",
        "Extent: x 0.044 to 50 m, y -0.07 to 50 m.",
    ] {
        assert!(d.contains(part), "`{part}` not in: {d}");
    }
}

#[test]
fn pref_speed_above_max_speed_is_noted() {
    let s = ok("[defaults]\npref_speed = 3\n[[agents]]\nposition = [0, 0]\ngoal = [9, 0]\n");
    assert_eq!(s.warnings.len(), 1);
    assert!(s.warnings[0].contains("pref_speed 3 m/s is above max_speed 2 m/s"));
    // The description leaves warnings to whoever prints them.
    assert!(!s.describe().contains("pref_speed"));
}

#[test]
fn priority_and_layers_reach_the_world_and_bad_priorities_are_refused() {
    let scene = ok(r#"
[defaults]
priority = 2.0

[[agents]]
position = [0.0, 0.0]
goal = [10.0, 0.0]

[[agents]]
position = [0.0, 10.0]
goal = [10.0, 10.0]
priority = 0.5
layer = 2
avoid_mask = 3
"#);
    assert_eq!(scene.agents[0].params.priority, 2.0);
    assert_eq!(scene.agents[0].params.layer, 1);
    assert_eq!(scene.agents[0].params.avoid_mask, u32::MAX);
    assert_eq!(scene.agents[1].params.priority, 0.5);
    let (world, handles, _) = scene.build_world().unwrap();
    assert_eq!(world.priority(handles[0]).unwrap(), 2.0);
    assert_eq!(world.priority(handles[1]).unwrap(), 0.5);
    assert_eq!(world.layers(handles[1]).unwrap(), (2, 3));

    let err = toml(
        r#"
[[agents]]
position = [0.0, 0.0]
goal = [1.0, 0.0]
priority = -1.0
"#,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("agents[0].priority"), "{err}");
}
