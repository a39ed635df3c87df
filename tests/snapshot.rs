//! Snapshots: a world saved after 100 steps and loaded again (as JSON and as a compact
//! binary) steps on bitwise as the world that never stopped, with agents added and removed
//! and obstacles moved before the save; a snapshot that is not a world's image is refused.

use throng::core::glam::Vec2;
use throng::core::{AgentParams, ObstacleKind, StepParams, World};

/// A crossing with a door that moves, agents added and removed as it goes.
fn world() -> World {
    let mut world = World::new(StepParams {
        time_step: 0.1,
        ..StepParams::default()
    })
    .unwrap();
    world
        .set_agent_defaults(AgentParams {
            radius: 0.3,
            max_speed: 1.5,
            neighbor_dist: 4.0,
            max_neighbors: 8,
            time_horizon: 2.0,
            time_horizon_obst: 1.0,
            ..Default::default()
        })
        .unwrap();
    for k in 0..3 {
        let x = 4.0 * k as f32 - 4.0;
        world
            .add_obstacle(
                &[
                    Vec2::new(x, 1.0),
                    Vec2::new(x + 1.0, 1.0),
                    Vec2::new(x + 1.0, 2.0),
                    Vec2::new(x, 2.0),
                ],
                ObstacleKind::Solid,
            )
            .unwrap();
    }
    world
}

fn walk(world: &mut World, from: u64, to: u64) {
    for step in from..to {
        if step % 7 == 0 {
            let t = step as f32 * 0.37;
            let a = world
                .add_agent(Vec2::new(-8.0 + t.sin(), -6.0 + t.cos()))
                .unwrap();
            world.set_pref_velocity(a, Vec2::new(1.0, 1.2)).unwrap();
        }
        if step % 11 == 5 {
            let victim = world.handles().nth(step as usize % 3);
            if let Some(h) = victim {
                world.remove_agent(h).unwrap();
            }
        }
        if step == 40 {
            // The middle box moves (a door), and the first is removed.
            let middle = world.obstacles().handle_of(1);
            world
                .set_obstacle_vertices(
                    middle,
                    &[
                        Vec2::new(0.5, 1.0),
                        Vec2::new(1.5, 1.0),
                        Vec2::new(1.5, 2.5),
                        Vec2::new(0.5, 2.5),
                    ],
                )
                .unwrap();
            let first = world.obstacles().handle_of(0);
            world.remove_obstacle(first).unwrap();
        }
        world.step();
    }
}

fn bits(world: &World) -> Vec<(u32, u32, u32, u32)> {
    world
        .positions()
        .iter()
        .zip(world.velocities())
        .map(|(p, v)| (p.x.to_bits(), p.y.to_bits(), v.x.to_bits(), v.y.to_bits()))
        .collect()
}

#[test]
fn a_restored_world_steps_on_bitwise_as_if_it_had_never_stopped() {
    let mut straight = world();
    walk(&mut straight, 0, 200);

    let mut first = world();
    walk(&mut first, 0, 100);
    let json = serde_json::to_string(&first).unwrap();
    let binary = postcard::to_allocvec(&first).unwrap();
    assert!(
        binary.len() < json.len() / 2,
        "{} vs {}",
        binary.len(),
        json.len()
    );
    for mut resumed in [
        serde_json::from_str::<World>(&json).unwrap(),
        postcard::from_bytes::<World>(&binary).unwrap(),
    ] {
        assert_eq!(resumed.steps(), 100);
        assert_eq!(resumed.time().to_bits(), first.time().to_bits());
        assert_eq!(
            resumed.handles().collect::<Vec<_>>(),
            first.handles().collect::<Vec<_>>()
        );
        walk(&mut resumed, 100, 200);
        assert_eq!(resumed.steps(), straight.steps());
        assert_eq!(
            resumed.handles().collect::<Vec<_>>(),
            straight.handles().collect::<Vec<_>>()
        );
        assert!(
            bits(&resumed) == bits(&straight),
            "trajectories differ after the restore"
        );
        assert_eq!(resumed.time().to_bits(), straight.time().to_bits());
    }
}

#[test]
fn a_snapshot_that_is_not_a_world_is_refused_with_the_reason() {
    let mut w = world();
    walk(&mut w, 0, 30);
    let json: serde_json::Value = serde_json::to_value(&w).unwrap();
    let broken = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v = json.clone();
        edit(&mut v);
        serde_json::from_value::<World>(v).unwrap_err().to_string()
    };
    let e = broken(&|v| v["agents"][0]["params"]["radius"] = (-3.0).into());
    assert!(e.contains("radius"), "{e}");
    let e = broken(&|v| v["agents"][0]["position"] = serde_json::json!([1e30, 0.0]));
    assert!(e.contains("agents[0]") && e.contains("position"), "{e}");
    let e = broken(&|v| v["agents"][1]["handle"] = v["agents"][0]["handle"].clone());
    assert!(e.contains("agent handles"), "{e}");
    let e = broken(&|v| v["obstacles"][0]["vertices"] = serde_json::json!([[0.0, 0.0]]));
    assert!(e.contains("obstacles[0]"), "{e}");
    let e = broken(&|v| v["agent_handles"]["free"] = serde_json::json!([0]));
    assert!(e.contains("free slot 0"), "{e}");
    let e = broken(&|v| v["agents"][1]["seq"] = v["agents"][0]["seq"].clone());
    assert!(e.contains("insertion"), "{e}");
    let e = broken(&|v| v["time_base"] = serde_json::json!([-1.0, 0]));
    assert!(e.contains("time base"), "{e}");
}

/// Pillars, roadmap and flow-field agents on patrols, a door that moves at step 60.
fn navigated() -> (World, throng::nav::Navigator) {
    navigated_with(throng::nav::NavConfig::default())
}

fn navigated_with(config: throng::nav::NavConfig) -> (World, throng::nav::Navigator) {
    use throng::nav::{AgentPlan, Goal, Navigation, Navigator, OnArrival};
    let mut world = world();
    let mut nav = Navigator::with_config(config);
    for k in 0..24 {
        let t = k as f32 / 24.0 * std::f32::consts::TAU;
        let from = Vec2::new(0.0, 1.5) + 9.0 * Vec2::new(t.cos(), t.sin());
        let a = world.add_agent(from).unwrap();
        nav.set_plan(
            a,
            AgentPlan {
                goals: vec![
                    Goal::Point(Vec2::new(0.0, 3.0) - (from - Vec2::new(0.0, 1.5))),
                    Goal::Circle {
                        center: from,
                        radius: 1.0,
                    },
                ],
                on_arrival: OnArrival::Next,
                navigation: [
                    Navigation::Roadmap,
                    Navigation::FlowField,
                    Navigation::Direct,
                ][k % 3],
                pref_speed: 1.3,
                goal_radius: 0.5,
            },
        );
    }
    (world, nav)
}

fn navigate(world: &mut World, nav: &mut throng::nav::Navigator, from: u64, to: u64) -> String {
    let mut log = String::new();
    let mut events = throng::nav::NavEvents::default();
    for step in from..to {
        if step == 60 {
            let middle = world.obstacles().handle_of(1);
            world
                .set_obstacle_vertices(
                    middle,
                    &[
                        Vec2::new(0.0, 0.0),
                        Vec2::new(1.5, 0.0),
                        Vec2::new(1.5, 2.5),
                        Vec2::new(0.0, 2.5),
                    ],
                )
                .unwrap();
        }
        events.clear();
        nav.update(world, &mut events);
        log.push_str(&format!("{events:?}\n"));
        world.step();
    }
    log
}

#[test]
fn a_restored_navigator_navigates_on_bitwise_as_if_it_had_never_stopped() {
    use throng::nav::{Navigator, NavigatorSnapshot};
    let (mut world, mut nav) = navigated();
    let mut straight_log = navigate(&mut world, &mut nav, 0, 200);
    let straight = bits(&world);

    let (mut world, mut nav) = navigated();
    let mut log = navigate(&mut world, &mut nav, 0, 100);
    let world_json = serde_json::to_string(&world).unwrap();
    let nav_json = serde_json::to_string(&nav.snapshot()).unwrap();
    let world_bin = postcard::to_allocvec(&world).unwrap();
    let nav_bin = postcard::to_allocvec(&nav.snapshot()).unwrap();
    assert!(nav_bin.len() < nav_json.len());
    let restored = [
        (
            serde_json::from_str::<World>(&world_json).unwrap(),
            serde_json::from_str::<NavigatorSnapshot>(&nav_json).unwrap(),
        ),
        (
            postcard::from_bytes::<World>(&world_bin).unwrap(),
            postcard::from_bytes::<NavigatorSnapshot>(&nav_bin).unwrap(),
        ),
    ];
    straight_log = straight_log.split_off(log.len());
    log.clear();
    for (mut world, snapshot) in restored {
        let mut nav = Navigator::restore(snapshot, &world).unwrap();
        assert!(nav.cache_bytes() > 0);
        let resumed_log = navigate(&mut world, &mut nav, 100, 200);
        assert_eq!(resumed_log, straight_log, "events differ after the restore");
        assert!(
            bits(&world) == straight,
            "trajectories differ after the restore"
        );
    }
}

#[test]
fn an_impossible_navigator_snapshot_is_refused_with_the_reason() {
    use throng::nav::{Navigator, NavigatorSnapshot};
    let (mut world, mut nav) = navigated();
    navigate(&mut world, &mut nav, 0, 20);
    let json = serde_json::to_value(nav.snapshot()).unwrap();
    let refused = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v = json.clone();
        edit(&mut v);
        let snapshot: NavigatorSnapshot = serde_json::from_value(v).unwrap();
        Navigator::restore(snapshot, &world)
            .unwrap_err()
            .to_string()
    };
    let e = refused(&|v| v["states"][0][1]["current"] = 7.into());
    assert!(e.contains("current goal 7 of 2"), "{e}");
    let e = refused(&|v| v["states"][0][1]["plan"]["pref_speed"] = (-1.0).into());
    assert!(e.contains("pref_speed"), "{e}");
    let e = refused(&|v| v["guidance"]["roadmaps"][0][1] = (-2.0).into());
    assert!(e.contains("roadmap radius"), "{e}");
    let e = refused(&|v| v["guidance"]["flows"][0][1]["width"] = 1_000_000_000u64.into());
    assert!(e.contains("flow grid"), "{e}");
}

#[test]
fn a_navigator_saved_while_guidance_builds_on_workers_resumes_bitwise() {
    use throng::nav::{NavConfig, Navigator, NavigatorSnapshot};
    let config = NavConfig {
        build_delay: 6,
        ..NavConfig::default()
    };
    let (mut world, mut nav) = navigated_with(config);
    let mut straight_log = navigate(&mut world, &mut nav, 0, 80);
    let straight = bits(&world);
    // Saved at update 3: the first builds are under way, due at update 6.
    let (mut world, mut nav) = navigated_with(config);
    let log = navigate(&mut world, &mut nav, 0, 3);
    let snapshot = serde_json::to_string(&nav.snapshot()).unwrap();
    assert!(
        snapshot.contains("\"pending\":[["),
        "builds under way are saved"
    );
    let world: World = serde_json::from_str(&serde_json::to_string(&world).unwrap()).unwrap();
    let snapshot: NavigatorSnapshot = serde_json::from_str(&snapshot).unwrap();
    let mut world = world;
    let mut nav = Navigator::restore(snapshot, &world).unwrap();
    let resumed = navigate(&mut world, &mut nav, 3, 80);
    straight_log = straight_log.split_off(log.len());
    assert_eq!(resumed, straight_log, "events differ after the restore");
    assert!(
        bits(&world) == straight,
        "trajectories differ after the restore"
    );
}
