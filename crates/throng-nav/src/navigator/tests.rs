//! The navigator's unit tests: goal sequences, events, guidance, builds, paths.

use super::*;

#[test]
fn goal_sequence_is_visited_in_order_and_remove_leaves_the_world() {
    let mut world = World::default();
    let a = world.add_agent(Vec2::ZERO).unwrap();
    let mut nav = Navigator::new();
    nav.set_plan(
        a,
        AgentPlan {
            goals: vec![
                Goal::Point(Vec2::new(5.0, 0.0)),
                Goal::Point(Vec2::new(5.0, 5.0)),
            ],
            on_arrival: OnArrival::Remove,
            navigation: Navigation::Direct,
            pref_speed: 1.0,
            goal_radius: 0.5,
        },
    );
    let mut events = NavEvents::default();
    let mut visited_first = false;
    for _ in 0..200 {
        nav.update(&mut world, &mut events);
        if nav.current_goal(a) == Some(Goal::Point(Vec2::new(5.0, 5.0))) {
            visited_first = true;
        }
        if !events.removed.is_empty() {
            break;
        }
        world.step();
    }
    assert!(visited_first);
    assert_eq!(events.finished, [a]);
    assert_eq!(events.removed, [a]);
    assert!(!world.contains(a));
}

#[test]
fn goals_reached_are_events_with_their_step() {
    let mut world = World::default();
    let patrol = world.add_agent(Vec2::ZERO).unwrap();
    let stop = world.add_agent(Vec2::new(0.0, -20.0)).unwrap();
    let mut nav = Navigator::new();
    let plan = |goals: Vec<Goal>, on_arrival| AgentPlan {
        goals,
        on_arrival,
        navigation: Navigation::Direct,
        pref_speed: 1.0,
        goal_radius: 0.5,
    };
    let square = vec![
        Goal::Point(Vec2::new(3.0, 0.0)),
        Goal::Point(Vec2::new(3.0, 3.0)),
    ];
    nav.set_plan(patrol, plan(square, OnArrival::Next));
    nav.set_plan(
        stop,
        plan(vec![Goal::Point(Vec2::new(2.0, -20.0))], OnArrival::Stop),
    );
    let mut events = NavEvents::default();
    let mut log: Vec<(u64, AgentHandle, usize)> = Vec::new();
    for _ in 0..150 {
        events.clear();
        nav.update(&mut world, &mut events);
        assert_eq!(events.step, world.steps());
        log.extend(events.reached.iter().map(|&(h, k)| (events.step, h, k)));
        world.step();
    }
    // The patrol reaches 0, 1, 0, 1, … at rising steps; the other reaches its goal once.
    let laps: Vec<usize> = log.iter().filter(|e| e.1 == patrol).map(|e| e.2).collect();
    assert!(laps.len() >= 4, "{log:?}");
    assert!(
        laps.iter().enumerate().all(|(i, &k)| k == i % 2),
        "{laps:?}"
    );
    assert_eq!(log.iter().filter(|e| e.1 == stop).count(), 1, "{log:?}");
    assert!(log.windows(2).all(|w| w[0].0 <= w[1].0));
}

/// A world of 0.5 m agents, 0.1 s steps, short horizons.
fn small_world() -> World {
    let mut world = World::with_time_step(0.1).unwrap();
    world
        .set_agent_defaults(throng_core::AgentParams {
            radius: 0.5,
            max_speed: 1.5,
            neighbor_dist: 4.0,
            max_neighbors: 10,
            time_horizon: 2.0,
            time_horizon_obst: 1.0,
            ..Default::default()
        })
        .unwrap();
    world
}

fn wall() -> [Vec2; 4] {
    [
        Vec2::new(4.0, -4.0),
        Vec2::new(5.0, -4.0),
        Vec2::new(5.0, 4.0),
        Vec2::new(4.0, 4.0),
    ]
}

#[test]
fn obstacles_added_later_are_walked_round() {
    let mut world = small_world();
    let a = world.add_agent(Vec2::ZERO).unwrap();
    let mut nav = Navigator::new();
    let mut plan = AgentPlan::to_point(Vec2::new(10.0, 0.0), 1.2, 0.3);
    plan.navigation = Navigation::Roadmap;
    nav.set_plan(a, plan);
    let mut events = NavEvents::default();
    nav.update(&mut world, &mut events);
    world.step();
    // Nothing in the way yet: straight at the goal.
    assert!(world.pref_velocity(a).unwrap().y.abs() < 1e-6);
    world
        .add_obstacle(&wall(), throng_core::ObstacleKind::Solid)
        .unwrap();
    for _ in 0..400 {
        nav.update(&mut world, &mut events);
        if nav.finished(a) {
            break;
        }
        world.step();
        assert!(!world.obstacles().contains_point(world.position(a).unwrap()));
    }
    assert!(nav.finished(a), "at {}", world.position(a).unwrap());
    assert_eq!(nav.stalled_count(), 0);
}

#[test]
fn guidance_built_on_workers_arrives_after_the_delay_and_the_same_every_time() {
    let run = |delay: u32| {
        let mut world = small_world();
        world
            .add_obstacle(&wall(), throng_core::ObstacleKind::Solid)
            .unwrap();
        let mut nav = Navigator::with_config(NavConfig {
            build_delay: delay,
            ..NavConfig::default()
        });
        let mut agents = Vec::new();
        for (k, navigation) in [Navigation::Roadmap, Navigation::FlowField]
            .into_iter()
            .enumerate()
        {
            let a = world.add_agent(Vec2::new(0.0, k as f32 - 0.5)).unwrap();
            let mut plan = AgentPlan::to_point(Vec2::new(10.0, 2.0 * k as f32 - 1.0), 1.2, 0.3);
            plan.navigation = navigation;
            nav.set_plan(a, plan);
            agents.push(a);
        }
        let mut events = NavEvents::default();
        let mut prefs = Vec::new();
        for _ in 0..250 {
            events.clear();
            nav.update(&mut world, &mut events);
            let row: Vec<(Vec2, Vec2)> = agents
                .iter()
                .map(|&a| (world.position(a).unwrap(), world.pref_velocity(a).unwrap()))
                .collect();
            prefs.push(row);
            world.step();
        }
        let bits: Vec<_> = world
            .positions()
            .iter()
            .map(|p| (p.x.to_bits(), p.y.to_bits()))
            .collect();
        (prefs, bits, agents.iter().all(|&a| nav.finished(a)))
    };
    let (inline, _, arrived) = run(0);
    assert!(arrived);
    let (first, bits, arrived) = run(4);
    assert!(arrived, "guided round the wall once the builds arrived");
    // Straight at the goal while the roadmap and the flow grid are built (four
    // updates), then their fields (four more)…
    for (update, row) in first.iter().enumerate().take(8) {
        for (k, &(p, v)) in row.iter().enumerate() {
            let goal = Vec2::new(10.0, 2.0 * k as f32 - 1.0);
            assert_eq!(
                v,
                direct_velocity(p, goal, 1.2),
                "update {update}, agent {k}"
            );
        }
    }
    // … then guided, as with inline builds from the start: the roadmap agent heads
    // for a corner of the wall, not at its goal.
    let goal = Vec2::new(10.0, -1.0);
    let (p, v) = first[8][0];
    assert_ne!(v, direct_velocity(p, goal, 1.2));
    assert_ne!(inline[0][0].1, direct_velocity(inline[0][0].0, goal, 1.2));
    // The same every time, however fast the workers.
    for _ in 0..3 {
        let (again, again_bits, _) = run(4);
        assert_eq!(again, first);
        assert_eq!(again_bits, bits);
    }
}

#[test]
fn a_paused_agent_is_not_reported_stalled_and_walks_on_when_let_go() {
    let mut world = small_world();
    let a = world.add_agent(Vec2::ZERO).unwrap();
    let mut nav = Navigator::new();
    nav.set_plan(a, AgentPlan::to_point(Vec2::new(10.0, 0.0), 1.2, 0.3));
    world.set_paused(a, true).unwrap();
    let mut events = NavEvents::default();
    for _ in 0..300 {
        events.clear();
        nav.update(&mut world, &mut events);
        assert!(events.stalled.is_empty(), "step {}", events.step);
        world.step();
    }
    assert_eq!(world.position(a).unwrap(), Vec2::ZERO);
    world.set_paused(a, false).unwrap();
    for _ in 0..200 {
        nav.update(&mut world, &mut events);
        world.step();
    }
    assert!(nav.finished(a));
    assert_eq!(nav.stalled_count(), 0);
}

#[test]
fn plans_stalls_and_recoveries_are_events() {
    let mut world = small_world();
    let wall = world
        .add_obstacle(&wall(), throng_core::ObstacleKind::Solid)
        .unwrap();
    let a = world.add_agent(Vec2::ZERO).unwrap();
    let mut nav = Navigator::new();
    // Direct, and not helped: it presses against the wall and stalls.
    nav.set_plan(a, AgentPlan::to_point(Vec2::new(10.0, 0.0), 1.2, 0.3));
    let mut events = NavEvents::default();
    let mut log: Vec<(u64, &str)> = Vec::new();
    for frame in 0..400 {
        if frame == 200 {
            world.remove_obstacle(wall).unwrap();
        }
        events.clear();
        nav.update(&mut world, &mut events);
        for (list, name) in [
            (&events.planned, "planned"),
            (&events.stalled, "stalled"),
            (&events.recovered, "recovered"),
            (&events.finished, "finished"),
        ] {
            if list.contains(&a) {
                log.push((events.step, name));
            }
        }
        world.step();
    }
    let names: Vec<&str> = log.iter().map(|e| e.1).collect();
    assert_eq!(names.first(), Some(&"planned"), "{log:?}");
    assert_eq!(
        names.iter().filter(|&&n| n == "planned").count(),
        1,
        "{log:?}"
    );
    let stalled = names
        .iter()
        .position(|&n| n == "stalled")
        .expect("it stalls");
    let recovered = names
        .iter()
        .position(|&n| n == "recovered")
        .expect("it recovers");
    let finished = names
        .iter()
        .position(|&n| n == "finished")
        .expect("it arrives");
    assert!(stalled < recovered && recovered < finished, "{log:?}");
    assert!(
        log[recovered].0 > 200,
        "recovered only once the wall is gone: {log:?}"
    );
    assert_eq!(
        names.iter().filter(|&&n| n == "recovered").count(),
        1,
        "{log:?}"
    );
}

#[test]
fn prepared_guidance_is_what_the_first_update_would_build() {
    for navigation in [Navigation::Roadmap, Navigation::FlowField] {
        let run = |prepare: bool| {
            let mut world = small_world();
            world
                .add_obstacle(&wall(), throng_core::ObstacleKind::Solid)
                .unwrap();
            let mut nav = Navigator::new();
            let goals = [
                Goal::Point(Vec2::new(10.0, 0.0)),
                Goal::Point(Vec2::new(10.0, 3.0)),
            ];
            for (k, goal) in goals.iter().enumerate() {
                let a = world.add_agent(Vec2::new(0.0, k as f32)).unwrap();
                let mut plan = AgentPlan::to_point(goal.target(), 1.2, 0.3);
                plan.navigation = navigation;
                nav.set_plan(a, plan);
            }
            let mut built = 0;
            if prepare {
                nav.prepare(&world, 0.5, navigation, &goals).unwrap();
                built = nav.cache_bytes();
                assert!(built > 0);
            }
            let mut events = NavEvents::default();
            nav.update(&mut world, &mut events);
            if prepare {
                assert_eq!(
                    nav.cache_bytes(),
                    built,
                    "{navigation:?}: the update built more"
                );
            }
            for _ in 0..60 {
                world.step();
                nav.update(&mut world, &mut events);
            }
            world
                .positions()
                .iter()
                .map(|p| (p.x.to_bits(), p.y.to_bits()))
                .collect::<Vec<_>>()
        };
        assert_eq!(run(true), run(false), "{navigation:?}");
    }
}

#[test]
fn paths_for_drawing_go_round_the_wall_to_the_goal() {
    for navigation in [
        Navigation::Roadmap,
        Navigation::FlowField,
        Navigation::Direct,
    ] {
        let mut world = small_world();
        world
            .add_obstacle(&wall(), throng_core::ObstacleKind::Solid)
            .unwrap();
        let a = world.add_agent(Vec2::new(0.0, 0.5)).unwrap();
        let goal = Vec2::new(10.0, 0.0);
        let mut nav = Navigator::new();
        let mut plan = AgentPlan::to_point(goal, 1.2, 0.3);
        plan.navigation = navigation;
        nav.set_plan(a, plan);
        nav.update(&mut world, &mut NavEvents::default());
        let path = nav.path(a, &world).unwrap();
        assert_eq!(path[0], world.position(a).unwrap(), "{navigation:?}");
        let end = *path.last().unwrap();
        assert!(end.distance(goal) < 0.2, "{navigation:?} ends at {end}");
        if navigation == Navigation::Direct {
            assert_eq!(path, [Vec2::new(0.0, 0.5), goal]);
            continue;
        }
        // Round the wall, not through it, and through the waypoint steered at.
        assert!(path.len() >= 3, "{navigation:?}: {path:?}");
        for w in path.windows(2) {
            assert!(
                world.obstacles().segment_clear(w[0], w[1], 0.0),
                "{navigation:?}: {w:?}"
            );
        }
        if navigation == Navigation::Roadmap {
            assert_eq!(Some(path[1]), nav.waypoint(a));
        }
    }
}

fn guided_run(navigation: Navigation) -> Vec<Vec2> {
    let mut world = small_world();
    world
        .add_obstacle(&wall(), throng_core::ObstacleKind::Solid)
        .unwrap();
    let mut nav = Navigator::new();
    for k in 0..8 {
        let y = k as f32 - 3.5;
        let a = world.add_agent(Vec2::new(0.0, y)).unwrap();
        let mut plan = AgentPlan::to_point(Vec2::new(10.0, -y), 1.2, 0.3);
        plan.navigation = navigation;
        nav.set_plan(a, plan);
    }
    let mut events = NavEvents::default();
    for _ in 0..150 {
        nav.update(&mut world, &mut events);
        world.step();
    }
    world.positions().to_vec()
}

#[test]
fn guidance_is_the_same_on_every_run() {
    for navigation in [Navigation::Roadmap, Navigation::FlowField] {
        let first = guided_run(navigation);
        let again = guided_run(navigation);
        let bits = |v: &[Vec2]| {
            v.iter()
                .map(|p| (p.x.to_bits(), p.y.to_bits()))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&first), bits(&again), "{navigation:?}");
    }
}

#[test]
fn direct_velocity_is_unchanged_by_the_navigator() {
    let mut world = small_world();
    let a = world.add_agent(Vec2::new(0.3, -0.7)).unwrap();
    let mut nav = Navigator::new();
    nav.set_plan(a, AgentPlan::to_point(Vec2::new(7.0, 3.0), 1.0, 0.1));
    nav.update(&mut world, &mut NavEvents::default());
    assert_eq!(
        world.pref_velocity(a).unwrap(),
        direct_velocity(Vec2::new(0.3, -0.7), Vec2::new(7.0, 3.0), 1.0)
    );
}
