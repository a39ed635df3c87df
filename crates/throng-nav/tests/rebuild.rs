//! A roadmap rebuilt after obstacles are added, removed or moved, testing again only the
//! links near the change, is bit for bit the roadmap built from scratch, and so is a flow
//! grid whose cells near the change are marked again; and the change
//! log says when it cannot tell what changed.

use proptest::prelude::*;
use throng_core::glam::Vec2;
use throng_core::{ObstacleKind, ObstacleSet};
use throng_nav::{FlowGrid, Roadmap};

fn square(c: Vec2, h: f32) -> [Vec2; 4] {
    [
        c + Vec2::new(-h, -h),
        c + Vec2::new(h, -h),
        c + Vec2::new(h, h),
        c + Vec2::new(-h, h),
    ]
}

fn same(a: &Roadmap, b: &Roadmap) -> Result<(), TestCaseError> {
    let bits = |m: &Roadmap| {
        m.nodes()
            .iter()
            .map(|p| (p.x.to_bits(), p.y.to_bits()))
            .collect::<Vec<_>>()
    };
    prop_assert_eq!(bits(a), bits(b));
    for i in 0..a.nodes().len() {
        let links = |m: &Roadmap| {
            m.links(i)
                .iter()
                .map(|&(j, w)| (j, w.to_bits()))
                .collect::<Vec<_>>()
        };
        prop_assert_eq!(links(a), links(b), "links of node {}", i);
    }
    Ok(())
}

#[derive(Clone, Debug)]
enum Edit {
    Add(f32, f32, f32),
    Remove(usize),
    Move(usize, f32, f32),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0f32..30.0, 0.0f32..30.0, 0.3f32..2.0).prop_map(|(x, y, h)| Edit::Add(x, y, h)),
        (0usize..32).prop_map(Edit::Remove),
        (0usize..32, -3.0f32..3.0, -3.0f32..3.0).prop_map(|(k, dx, dy)| Edit::Move(k, dx, dy)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn a_rebuilt_roadmap_is_a_fresh_one(
        start in proptest::collection::vec((0.0f32..30.0, 0.0f32..30.0, 0.3f32..2.0), 4..14),
        edits in proptest::collection::vec(edit(), 1..8),
        radius in 0.2f32..0.8,
    ) {
        let mut set = ObstacleSet::new();
        let mut shapes = Vec::new();
        for (x, y, h) in start {
            if let Ok(handle) = set.add(&square(Vec2::new(x, y), h), ObstacleKind::Solid) {
                shapes.push((handle, Vec2::new(x, y), h));
            }
        }
        let mut map = Roadmap::build(&set, radius, 0.1);
        let mut grid = FlowGrid::new(&set, Vec2::splat(-5.0), Vec2::splat(40.0), 0.25, radius);
        for e in edits {
            let seen = set.revision();
            match e {
                Edit::Add(x, y, h) => {
                    if let Ok(handle) = set.add(&square(Vec2::new(x, y), h), ObstacleKind::Solid) {
                        shapes.push((handle, Vec2::new(x, y), h));
                    }
                }
                Edit::Remove(k) if !shapes.is_empty() => {
                    let (handle, _, _) = shapes.remove(k % shapes.len());
                    set.remove(handle).unwrap();
                }
                Edit::Move(k, dx, dy) if !shapes.is_empty() => {
                    let n = shapes.len();
                    let (handle, c, h) = &mut shapes[k % n];
                    *c += Vec2::new(dx, dy);
                    set.set_vertices(*handle, &square(*c, *h)).unwrap();
                }
                _ => {}
            }
            let changed = set.changed_since(seen).expect("a solid's change is known");
            let rebuilt = map.rebuild(&set, changed);
            let fresh = Roadmap::build(&set, radius, 0.1);
            same(&rebuilt, &fresh)?;
            map = rebuilt;
            // The flow grid, marked again near the change, is a fresh one.
            grid.remark(&set, changed);
            let fresh = FlowGrid::new(&set, Vec2::splat(-5.0), Vec2::splat(40.0), 0.25, radius);
            prop_assert!(grid == fresh, "the remarked grid differs");
        }
    }
}

#[test]
fn the_change_log_knows_solids_and_not_boundaries_or_strangers() {
    let mut set = ObstacleSet::new();
    let a = set
        .add(&square(Vec2::ZERO, 1.0), ObstacleKind::Solid)
        .unwrap();
    let before = set.revision();
    assert_eq!(
        set.changed_since(before),
        Some((Vec2::INFINITY, Vec2::NEG_INFINITY))
    );
    set.set_vertices(a, &square(Vec2::new(5.0, 0.0), 1.0))
        .unwrap();
    assert_eq!(
        set.changed_since(before),
        Some((Vec2::new(-1.0, -1.0), Vec2::new(6.0, 1.0)))
    );
    // Another set's revision, or one from before a boundary changed, is not known.
    let other = ObstacleSet::new();
    let mut elsewhere = other.clone();
    elsewhere
        .add(&square(Vec2::ZERO, 1.0), ObstacleKind::Solid)
        .unwrap();
    assert_eq!(set.changed_since(elsewhere.revision()), None);
    let room = [
        Vec2::new(-20.0, -20.0),
        Vec2::new(-20.0, 20.0),
        Vec2::new(20.0, 20.0),
        Vec2::new(20.0, -20.0),
    ];
    let mid = set.revision();
    set.add(&room, ObstacleKind::Boundary).unwrap();
    assert_eq!(set.changed_since(mid), None);
    assert_eq!(set.changed_since(before), None);
}
