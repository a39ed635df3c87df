//! Every scene shipped in `scenes/` loads, builds a world and walks; the two RVO2 examples
//! are exactly what their comments say.

use std::path::{Path, PathBuf};
use throng_core::glam::Vec2;
use throng_nav::NavEvents;
use throng_scene::{load, Goal, ObstacleKind, Stop};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

fn scene(name: &str) -> throng_scene::Scene {
    load(scenes_dir().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn every_shipped_scene_loads_builds_opens_with_a_comment_and_walks() {
    let mut names: Vec<PathBuf> = std::fs::read_dir(scenes_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    names.sort();
    for required in [
        "circle.toml",
        "blocks.toml",
        "corridor.toml",
        "crossing.toml",
        "bottleneck.toml",
        "dense.toml",
    ] {
        assert!(
            names.iter().any(|p| p.ends_with(required)),
            "scenes/{required} is missing"
        );
    }
    for path in &names {
        let text = std::fs::read_to_string(path).unwrap();
        assert!(
            text.starts_with("# "),
            "{} must open with a comment saying what it shows",
            path.display()
        );
        let scene = load(path).unwrap_or_else(|e| panic!("{e}"));
        assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
        let (mut world, handles, mut nav) = scene.build_world().unwrap();
        assert_eq!(world.len(), scene.agents.len());
        assert_eq!(world.obstacles().len(), scene.obstacles.len());
        for (a, h) in scene.agents.iter().zip(&handles) {
            assert_eq!(world.position(*h).unwrap(), a.position);
        }
        // A few steps: everybody sets off towards a goal and nothing becomes NaN.
        let steps = if scene.agents.len() > 1000 { 2 } else { 10 };
        let mut events = NavEvents::default();
        for _ in 0..steps {
            nav.update(&mut world, &mut events);
            world.step();
        }
        assert!(world.positions().iter().all(|p| p.is_finite()));
        let moved = scene
            .agents
            .iter()
            .zip(&handles)
            .filter(|(a, h)| world.position(**h).unwrap().distance(a.position) > 1e-3)
            .count();
        assert!(
            moved * 2 > scene.agents.len(),
            "{}: only {moved} of {} agents moved",
            scene.name,
            scene.agents.len()
        );
    }
}

#[test]
fn circle_is_rvo2s_circle_example() {
    let s = scene("circle.toml");
    assert_eq!(s.agents.len(), 250);
    assert_eq!(s.simulation.time_step, 0.25);
    assert_eq!(s.simulation.stop, Stop::AllArrived);
    for a in &s.agents {
        assert_eq!(a.params.radius, 1.5);
        assert_eq!(a.params.max_speed, 2.0);
        assert_eq!(a.params.neighbor_dist, 15.0);
        assert_eq!(a.params.max_neighbors, 10);
        assert_eq!(a.params.time_horizon, 10.0);
        assert_eq!(a.params.time_horizon_obst, 10.0);
        assert_eq!(a.plan.pref_speed, 1.0);
        assert_eq!(a.plan.goal_radius, 1.5);
        // RVO2: position 200 (cos, sin) of i 2π / 250; goal = −position.
        let angle = (a.id as f32 * std::f32::consts::TAU) / 250.0;
        assert_eq!(a.position, 200.0 * Vec2::new(angle.cos(), angle.sin()));
        assert_eq!(a.plan.goals, [Goal::Point(-a.position)]);
    }
}

#[test]
fn blocks_is_rvo2s_blocks_example() {
    let s = scene("blocks.toml");
    assert_eq!(s.agents.len(), 100);
    let mut expected = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            let (i, j) = (i as f32, j as f32);
            expected.push((
                Vec2::new(55.0 + i * 10.0, 55.0 + j * 10.0),
                Vec2::new(-75.0, -75.0),
            ));
            expected.push((
                Vec2::new(-55.0 - i * 10.0, 55.0 + j * 10.0),
                Vec2::new(75.0, -75.0),
            ));
            expected.push((
                Vec2::new(55.0 + i * 10.0, -55.0 - j * 10.0),
                Vec2::new(-75.0, 75.0),
            ));
            expected.push((
                Vec2::new(-55.0 - i * 10.0, -55.0 - j * 10.0),
                Vec2::new(75.0, 75.0),
            ));
        }
    }
    for (a, (p, g)) in s.agents.iter().zip(&expected) {
        assert_eq!(a.position, *p, "agent {}", a.id);
        assert_eq!(a.plan.goals, [Goal::Point(*g)]);
        assert_eq!(a.params.radius, 2.0);
        assert_eq!(a.params.time_horizon, 5.0);
        assert_eq!(a.params.time_horizon_obst, 5.0);
        assert_eq!(a.plan.goal_radius, 20.0);
    }
    let blocks: Vec<Vec<Vec2>> = s.obstacles.iter().map(|o| o.vertices.clone()).collect();
    let v = |pts: &[(f32, f32)]| {
        pts.iter()
            .map(|&(x, y)| Vec2::new(x, y))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        blocks,
        [
            v(&[(-10.0, 40.0), (-40.0, 40.0), (-40.0, 10.0), (-10.0, 10.0)]),
            v(&[(10.0, 40.0), (10.0, 10.0), (40.0, 10.0), (40.0, 40.0)]),
            v(&[(10.0, -40.0), (40.0, -40.0), (40.0, -10.0), (10.0, -10.0)]),
            v(&[
                (-10.0, -40.0),
                (-10.0, -10.0),
                (-40.0, -10.0),
                (-40.0, -40.0)
            ]),
        ]
    );
    assert!(s.obstacles.iter().all(|o| o.kind == ObstacleKind::Solid));
}

#[test]
fn realistic_scenes_use_pedestrian_parameters() {
    for name in [
        "corridor.toml",
        "crossing.toml",
        "bottleneck.toml",
        "dense.toml",
    ] {
        let s = scene(name);
        assert_eq!(s.simulation.time_step, 0.1, "{name}");
        for a in &s.agents {
            assert!((0.25..=0.3).contains(&a.params.radius), "{name}");
            assert_eq!(a.plan.pref_speed, 1.3, "{name}");
            assert_eq!(a.params.max_speed, 2.0, "{name}");
            assert!((2.0..=5.0).contains(&a.params.time_horizon), "{name}");
        }
    }
    let dense = scene("dense.toml");
    assert_eq!(dense.agents.len(), 10_000);
    // Mirror goals: each agent heads for its start reflected through the origin.
    for a in &dense.agents {
        assert_eq!(a.plan.goals, [Goal::Point(-a.position)]);
    }
}
