//! Generational handles: adding and removing agents between steps.

use throng_core::glam::Vec2;
use throng_core::{AgentError, AgentHandle, NoSuchAgent, World};

/// A 10 × 10 lattice of agents (many exact distance ties) walking right.
fn lattice(world: &mut World) -> Vec<AgentHandle> {
    let mut handles = Vec::new();
    for i in 0..10 {
        for j in 0..10 {
            let h = world
                .add_agent(Vec2::new(i as f32 * 4.0, j as f32 * 4.0))
                .unwrap();
            world.set_pref_velocity(h, Vec2::X).unwrap();
            handles.push(h);
        }
    }
    handles
}

#[test]
fn stale_handles_are_refused_after_removal_and_slot_reuse() {
    let mut world = World::default();
    let hs = lattice(&mut world);
    world.step();
    world.remove_agent(hs[17]).unwrap();
    assert_eq!(world.remove_agent(hs[17]), Err(NoSuchAgent(hs[17])));
    assert!(matches!(
        world.set_pref_velocity(hs[17], Vec2::Y),
        Err(AgentError::NoSuchAgent(_))
    ));
    // A newcomer may reuse the slot but never answers to the old handle.
    let newcomer = world.add_agent(Vec2::new(100.0, 100.0)).unwrap();
    assert_eq!(newcomer.into_raw_parts().0, hs[17].into_raw_parts().0);
    assert!(world.position(hs[17]).is_err());
    assert_eq!(world.position(newcomer).unwrap(), Vec2::new(100.0, 100.0));
    assert_eq!(world.len(), 100);
    // Every other handle still finds its own agent.
    for (k, h) in hs.iter().enumerate().filter(|(k, _)| *k != 17) {
        let p = world.position(*h).unwrap();
        let start = Vec2::new((k / 10) as f32 * 4.0, (k % 10) as f32 * 4.0);
        assert!(
            (p.y - start.y).abs() < 1.0 && p.x >= start.x,
            "agent {k} at {p}"
        );
    }
}

#[test]
fn adding_and_removing_while_stepping_keeps_everyone_consistent() {
    let mut world = World::default();
    let mut live = lattice(&mut world);
    for step in 0..60 {
        if step % 3 == 0 {
            let h = live.remove(step % live.len());
            world.remove_agent(h).unwrap();
        }
        if step % 4 == 0 {
            let h = world
                .add_agent(Vec2::new(-30.0, step as f32 * 2.0))
                .unwrap();
            world.set_pref_velocity(h, Vec2::X).unwrap();
            live.push(h);
        }
        world.step();
        assert_eq!(world.len(), live.len());
        let listed: std::collections::BTreeSet<_> = world.handles().collect();
        let expected: std::collections::BTreeSet<_> = live.iter().copied().collect();
        assert_eq!(listed, expected);
    }
}

#[test]
fn neighbours_after_removals_equal_those_of_a_fresh_world() {
    let mut world = World::default();
    let hs = lattice(&mut world);
    let removed: Vec<usize> = vec![0, 5, 11, 12, 13, 44, 45, 46, 99, 50, 51];
    for &k in &removed {
        world.remove_agent(hs[k]).unwrap();
    }
    let mut fresh = World::default();
    let mut fresh_of = std::collections::HashMap::new();
    for (k, h) in hs.iter().enumerate() {
        if removed.contains(&k) {
            continue;
        }
        let f = fresh.add_agent(world.position(*h).unwrap()).unwrap();
        fresh_of.insert(*h, f);
    }
    let mut compared = 0;
    for (k, h) in hs.iter().enumerate() {
        if removed.contains(&k) {
            continue;
        }
        let got: Vec<AgentHandle> = world
            .agent_neighbors(*h)
            .unwrap()
            .iter()
            .map(|n| fresh_of[n])
            .collect();
        let want = fresh.agent_neighbors(fresh_of[h]).unwrap();
        assert_eq!(got, want, "neighbours of agent {k}");
        assert_eq!(got.len(), 10);
        compared += 1;
    }
    assert_eq!(compared, 89);
}

#[test]
fn many_preferred_velocities_at_once_are_checked_and_name_the_bad_agent() {
    let mut world = World::default();
    let hs = lattice(&mut world);
    // A removal moves the last agent into the hole: positions follow `handles()`.
    world.remove_agent(hs[3]).unwrap();
    let order: Vec<AgentHandle> = world.handles().collect();
    let mut prefs = vec![Vec2::new(0.5, -0.5); order.len()];
    world.set_pref_velocities(0, &prefs).unwrap();
    for h in &order {
        assert_eq!(world.pref_velocity(*h).unwrap(), Vec2::new(0.5, -0.5));
    }
    // One bad value anywhere refuses the whole slice and names that agent.
    for bad in [f32::NAN, f32::INFINITY, 2.0e4] {
        prefs[41] = Vec2::new(0.0, bad);
        let before = world.pref_velocities().to_vec();
        match world.set_pref_velocities(10, &prefs[10..60]) {
            Err(AgentError::NonFiniteAt { index, handle, .. }) => {
                assert_eq!((index, handle), (41, order[41]));
            }
            other => panic!("{bad}: {other:?}"),
        }
        assert_eq!(world.pref_velocities(), &before[..]);
    }
    // A range past the last agent is refused, even an empty one.
    let n = order.len();
    assert!(matches!(
        world.set_pref_velocities(n - 1, &[Vec2::X, Vec2::X]),
        Err(AgentError::BeyondLast { first, len: 2, agents }) if first == n - 1 && agents == n
    ));
    assert!(world.set_pref_velocities(n + 1, &[]).is_err());
    assert!(world.set_pref_velocities(usize::MAX, &[Vec2::X]).is_err());
    world.step();
    assert!(world.positions().iter().all(|p| p.is_finite()));
}

#[test]
fn agents_within_a_disc_are_found_from_the_index_and_without_it_alike() {
    use throng_core::glam::Vec2;
    use throng_core::World;
    // A crowd that has stepped (the index answers), then an agent added and one moved by
    // hand (a scan answers): both agree with a brute-force search.
    let mut w = World::with_time_step(0.25).unwrap();
    let mut handles = Vec::new();
    for k in 0..200 {
        let p = Vec2::new((k % 20) as f32 * 3.3 - 30.0, (k / 20) as f32 * 3.1 - 15.0);
        let h = w.add_agent(p).unwrap();
        w.set_pref_velocity(
            h,
            Vec2::new(((k * 7) % 5) as f32 - 2.0, ((k * 3) % 5) as f32 - 2.0),
        )
        .unwrap();
        handles.push(h);
    }
    let brute = |w: &World, c: Vec2, r: f32| {
        let mut all: Vec<_> = w
            .handles()
            .map(|h| (w.position(h).unwrap().distance_squared(c), h))
            .filter(|(d, _)| *d <= r * r)
            .collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        all.into_iter().map(|(_, h)| h).collect::<Vec<_>>()
    };
    let probes = [
        (Vec2::ZERO, 7.0),
        (Vec2::new(-20.0, 5.0), 12.5),
        (Vec2::new(50.0, 50.0), 3.0),
    ];
    for _ in 0..20 {
        w.step();
        for (c, r) in probes {
            assert_eq!(w.agents_within(c, r), brute(&w, c, r));
        }
    }
    let extra = w.add_agent(Vec2::new(0.5, 0.5)).unwrap();
    w.set_position(handles[3], Vec2::new(-0.5, 0.0)).unwrap();
    for (c, r) in probes {
        assert_eq!(w.agents_within(c, r), brute(&w, c, r));
    }
    assert!(w.agents_within(Vec2::ZERO, 7.0).contains(&extra));
}

#[test]
fn neighbours_on_a_read_only_world_are_the_nearest_in_range_and_follow_every_change() {
    let mut world = World::default();
    let handles = lattice(&mut world);
    for (k, &h) in handles.iter().enumerate() {
        let v = Vec2::new((k % 3) as f32 - 1.0, (k % 5) as f32 * 0.3 - 0.6);
        world.set_pref_velocity(h, v).unwrap();
    }
    world.step();
    let params = world.agent_params(handles[0]).unwrap();
    // The nearest within the neighbour distance (squared, as the search compares), up to
    // max_neighbors, ties in the order agents were added: from the positions alone.
    let expected = |world: &World, of: AgentHandle| {
        let p = world.position(of).unwrap();
        let mut near: Vec<(f32, usize, AgentHandle)> = world
            .handles()
            .enumerate()
            .filter(|&(_, h)| h != of)
            .map(|(k, h)| (world.position(h).unwrap().distance_squared(p), k, h))
            .filter(|&(d, _, _)| d < params.neighbor_dist * params.neighbor_dist)
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        near.truncate(params.max_neighbors as usize);
        near.into_iter().map(|(_, _, h)| h).collect::<Vec<_>>()
    };
    let frozen: &World = &world;
    for &h in handles.iter().step_by(7) {
        assert_eq!(
            frozen.agent_neighbors(h).unwrap(),
            expected(frozen, h),
            "{h}"
        );
    }
    // A move between queries is seen by the next query.
    let far = Vec2::new(500.0, 500.0);
    world.set_position(handles[1], far).unwrap();
    world.set_position(handles[2], far + Vec2::X).unwrap();
    assert_eq!(world.agent_neighbors(handles[1]).unwrap(), [handles[2]]);
    assert_eq!(
        world.agent_neighbors(handles[0]).unwrap(),
        expected(&world, handles[0])
    );
}

#[test]
fn an_agent_inside_a_solid_or_outside_a_boundary_is_refused() {
    use throng_core::ObstacleKind;
    let mut world = World::default();
    let square = [
        Vec2::new(0.0, 0.0),
        Vec2::new(2.0, 0.0),
        Vec2::new(2.0, 2.0),
        Vec2::new(0.0, 2.0),
    ];
    world.add_obstacle(&square, ObstacleKind::Solid).unwrap();
    let room = [
        Vec2::new(-10.0, -10.0),
        Vec2::new(-10.0, 10.0),
        Vec2::new(10.0, 10.0),
        Vec2::new(10.0, -10.0),
    ];
    world.add_obstacle(&room, ObstacleKind::Boundary).unwrap();
    for p in [Vec2::new(1.0, 1.0), Vec2::new(20.0, 0.0)] {
        assert_eq!(
            world.add_agent(p),
            Err(AgentError::InsideObstacle { position: p })
        );
    }
    assert!(world.is_empty());
    assert!(world.add_agent(Vec2::new(5.0, 5.0)).is_ok());
    assert!(world.add_agent(Vec2::new(3.0, 1.0)).is_ok());
}

#[test]
fn a_handle_from_another_world_is_refused_but_a_clone_takes_it() {
    let mut a = World::default();
    let mut b = World::default();
    let ha = a.add_agent(Vec2::ZERO).unwrap();
    let hb = b.add_agent(Vec2::ZERO).unwrap();
    // The same slot and generation: equal, yet each world takes only its own.
    assert_eq!(ha, hb);
    assert_eq!(b.position(ha), Err(NoSuchAgent(ha)));
    assert!(!b.contains(ha));
    assert_eq!(b.remove_agent(ha), Err(NoSuchAgent(ha)));
    assert!(b.contains(hb) && a.contains(ha));
    // A clone is the same world.
    let c = a.clone();
    assert!(c.contains(ha));
    // A handle made from raw parts (read back from a file) names no world.
    let (index, generation) = ha.into_raw_parts();
    assert!(b.contains(AgentHandle::from_raw_parts(index, generation)));
}

#[test]
fn an_obstacle_handle_from_another_set_is_refused_but_a_clone_takes_it() {
    use throng_core::{ObstacleKind, ObstacleSet};
    let square = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.0, 1.0),
    ];
    let mut a = ObstacleSet::new();
    let mut b = ObstacleSet::new();
    let ha = a.add(&square, ObstacleKind::Solid).unwrap();
    let hb = b.add(&square, ObstacleKind::Solid).unwrap();
    assert_eq!(ha, hb, "the same slot and generation");
    assert_eq!(b.index_of(ha), None);
    assert!(b.remove(ha).is_err());
    assert_eq!(b.index_of(hb), Some(0));
    let mut c = a.clone();
    assert_eq!(c.index_of(ha), Some(0));
    assert!(c.remove(ha).is_ok());
}
