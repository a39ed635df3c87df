//! Property test of obstacle edits: any sequence of additions (one by one and in bulk),
//! removals and reshapes leaves a set that answers every query exactly as a set freshly
//! built from the remaining obstacles, in order, would; a world stepping among edited
//! obstacles steps as one built without the edits.

use proptest::prelude::*;
use throng_core::glam::Vec2;
use throng_core::{ObstacleKind, ObstacleSet, StepParams, World};

/// One of a few shapes, placed at `(x, y)`: a box, a triangle, a wall, a thin sliver.
fn shape(kind: u8, x: f32, y: f32) -> Vec<Vec2> {
    let at = |points: &[(f32, f32)]| {
        points
            .iter()
            .map(|&(a, b)| Vec2::new(x + a, y + b))
            .collect()
    };
    match kind % 4 {
        0 => at(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]),
        1 => at(&[(0.0, 0.0), (2.0, 0.0), (1.0, 1.5)]),
        2 => at(&[(0.0, 0.0), (2.5, 1.0)]),
        _ => at(&[(0.0, 0.0), (3.0, 0.0), (3.0, 0.2), (0.0, 0.2)]),
    }
}

#[derive(Clone, Debug)]
enum Edit {
    Add(u8, f32, f32),
    AddAll(Vec<(u8, f32, f32)>),
    Remove(usize),
    Reshape(usize, u8, f32, f32),
}

fn edit() -> impl Strategy<Value = Edit> {
    let place = (any::<u8>(), -10.0f32..10.0, -10.0f32..10.0);
    prop_oneof![
        3 => place.clone().prop_map(|(k, x, y)| Edit::Add(k, x, y)),
        1 => prop::collection::vec(place.clone(), 1..4).prop_map(Edit::AddAll),
        2 => any::<usize>().prop_map(Edit::Remove),
        2 => (any::<usize>(), place).prop_map(|(i, (k, x, y))| Edit::Reshape(i, k, x, y)),
    ]
}

/// Everything the queries tell of `set` at a grid of probes.
fn answers(set: &ObstacleSet) -> Vec<String> {
    let mut out = Vec::new();
    let mut said = Vec::new();
    for i in 0..64 {
        let p = Vec2::new((i % 8) as f32 * 3.1 - 11.0, (i / 8) as f32 * 3.1 - 11.0);
        set.neighbors(p, 9.0, &mut out);
        said.push(format!(
            "{:?} {:?} {:?} {:?} {} {} {:?}",
            out,
            set.obstacle_at(p),
            set.disc_contact(p, 1.1),
            set.cast_ray(p, Vec2::new(0.6, 0.8), 15.0),
            set.contains_point(p),
            set.segment_clear(p, Vec2::new(1.0, -2.0), 0.3),
            set.nearest_obstacle(p)
                .map(|n| (n.index, n.point, n.distance)),
        ));
    }
    for k in 0..set.len() {
        let (kind, points) = set.polygon(k).unwrap();
        said.push(format!("{kind:?} {:?}", points.collect::<Vec<_>>()));
    }
    said.push(format!("{:?}", set.vertices()));
    said
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn edits_leave_the_set_a_fresh_build_would_give(edits in prop::collection::vec(edit(), 1..25)) {
        let mut set = ObstacleSet::new();
        // What should be left, in order: (shape, kind).
        let mut kept: Vec<Vec<Vec2>> = Vec::new();
        let mut revision = set.revision();
        for e in edits {
            let changed = match e {
                Edit::Add(k, x, y) => set.add(&shape(k, x, y), ObstacleKind::Solid).map(|_| kept.push(shape(k, x, y))).is_ok(),
                Edit::AddAll(places) => {
                    let shapes: Vec<Vec<Vec2>> = places.iter().map(|&(k, x, y)| shape(k, x, y)).collect();
                    let ok = set.add_all(shapes.iter().map(|s| (s.as_slice(), ObstacleKind::Solid))).is_ok();
                    if ok {
                        kept.extend(shapes);
                    }
                    ok
                }
                Edit::Remove(i) if !kept.is_empty() => {
                    let i = i % kept.len();
                    set.remove(set.handle_of(i)).unwrap();
                    kept.remove(i);
                    true
                }
                Edit::Reshape(i, k, x, y) if !kept.is_empty() => {
                    let i = i % kept.len();
                    set.set_vertices(set.handle_of(i), &shape(k, x, y)).unwrap();
                    kept[i] = shape(k, x, y);
                    true
                }
                _ => false,
            };
            if changed {
                prop_assert!(set.revision() > revision);
                revision = set.revision();
            }
        }
        let mut fresh = ObstacleSet::new();
        for s in &kept {
            fresh.add(s, ObstacleKind::Solid).unwrap();
        }
        prop_assert_eq!(answers(&set), answers(&fresh));
    }
}

#[test]
fn a_world_among_edited_obstacles_steps_as_one_built_without_the_edits() {
    let build = |edited: bool| {
        let mut w = World::new(StepParams {
            time_step: 0.1,
            ..StepParams::default()
        })
        .unwrap();
        let a = w
            .add_obstacle(&shape(0, -3.0, -1.0), ObstacleKind::Solid)
            .unwrap();
        if edited {
            let gone = w
                .add_obstacle(&shape(1, 5.0, 5.0), ObstacleKind::Solid)
                .unwrap();
            w.remove_obstacle(gone).unwrap();
            w.set_obstacle_vertices(a, &shape(3, -4.0, 2.0)).unwrap();
        } else {
            w.remove_obstacle(a).unwrap();
            w.add_obstacle(&shape(3, -4.0, 2.0), ObstacleKind::Solid)
                .unwrap();
        }
        w.add_obstacle(&shape(2, 2.0, -3.0), ObstacleKind::Solid)
            .unwrap();
        for k in 0..40 {
            let h = w
                .add_agent(Vec2::new(
                    (k % 8) as f32 * 3.0 - 12.0,
                    (k / 8) as f32 * 3.0 - 8.0,
                ))
                .unwrap();
            w.set_pref_velocity(h, Vec2::new(if k % 2 == 0 { 1.0 } else { -1.0 }, 0.3))
                .unwrap();
        }
        for _ in 0..200 {
            w.step();
        }
        w.positions()
            .iter()
            .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
            .collect::<Vec<u32>>()
    };
    assert_eq!(build(true), build(false));
}
