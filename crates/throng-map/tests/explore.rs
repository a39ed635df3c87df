//! End to end: idealised point robots explore small hand-made maps with each strategy,
//! alone and in threes, until 99 % of the reachable area is known.
//!
//! A robot moves along its A* path by at most v·dt per step and takes an ideal scan every
//! step: 72 beams cast against the scene's polygons (the core's ray cast), each a hit at
//! the first wall within range or a max-range reading.

use glam::Vec2;
use throng_core::{ObstacleKind, ObstacleSet};
use throng_map::strategy::by_name;
use throng_map::{
    Beam, BeamEnd, Completion, CompletionRule, Coordination, Coverage, Explorer, ExplorerConfig,
    GridSpec, MapParams, OccupancyGrid, SensorSpec, TruthGrid,
};

const RESOLUTION: f64 = 0.1;
const SPEED: f32 = 1.0;
const DT: f32 = 0.2;
const SENSOR: SensorSpec = SensorSpec {
    beams: 72,
    range: 4.0,
};
const DECIDE_EVERY: u64 = 5;

/// A clockwise rectangle (an enclosing boundary).
fn boundary(x0: f32, y0: f32, x1: f32, y1: f32) -> Vec<Vec2> {
    vec![
        Vec2::new(x0, y0),
        Vec2::new(x0, y1),
        Vec2::new(x1, y1),
        Vec2::new(x1, y0),
    ]
}

/// A counter-clockwise rectangle (a solid block).
fn block(x0: f32, y0: f32, x1: f32, y1: f32) -> Vec<Vec2> {
    vec![
        Vec2::new(x0, y0),
        Vec2::new(x1, y0),
        Vec2::new(x1, y1),
        Vec2::new(x0, y1),
    ]
}

struct Scene {
    obstacles: ObstacleSet,
    extent: (Vec2, Vec2),
    starts: Vec<Vec2>,
}

/// Three rooms off a corridor: a 12 × 7 m floor, a corridor along the bottom, rooms above
/// it behind walls with 1.2 m doors.
fn rooms() -> Scene {
    let mut set = ObstacleSet::new();
    set.add(&boundary(0.0, 0.0, 12.0, 7.0), ObstacleKind::Boundary)
        .unwrap();
    // The corridor's ceiling, with three doors.
    for (x0, x1) in [(0.0, 1.5), (2.7, 5.5), (6.7, 9.5), (10.7, 12.0)] {
        set.add(&block(x0, 2.5, x1, 2.7), ObstacleKind::Solid)
            .unwrap();
    }
    // Walls between the rooms.
    for x in [4.0, 8.0] {
        set.add(&block(x, 2.7, x + 0.2, 7.0), ObstacleKind::Solid)
            .unwrap();
    }
    Scene {
        obstacles: set,
        extent: (Vec2::ZERO, Vec2::new(12.0, 7.0)),
        starts: vec![
            Vec2::new(0.75, 0.75),
            Vec2::new(1.25, 0.75),
            Vec2::new(0.75, 1.25),
        ],
    }
}

/// A loop: a 9 × 9 m square with a 5 × 5 m block in the middle and a pillar in the ring.
fn ring() -> Scene {
    let mut set = ObstacleSet::new();
    set.add(&boundary(0.0, 0.0, 9.0, 9.0), ObstacleKind::Boundary)
        .unwrap();
    set.add(&block(2.0, 2.0, 7.0, 7.0), ObstacleKind::Solid)
        .unwrap();
    set.add(&block(7.6, 4.2, 8.2, 4.8), ObstacleKind::Solid)
        .unwrap();
    Scene {
        obstacles: set,
        extent: (Vec2::ZERO, Vec2::splat(9.0)),
        starts: vec![
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 1.5),
            Vec2::new(1.5, 1.0),
        ],
    }
}

/// A long corridor (16 × 1.6 m) opening into a hall, with a slanted wall in the hall.
fn corridor() -> Scene {
    let mut set = ObstacleSet::new();
    set.add(&boundary(0.0, 0.0, 22.0, 6.0), ObstacleKind::Boundary)
        .unwrap();
    set.add(&block(0.0, 1.6, 16.0, 6.0), ObstacleKind::Solid)
        .unwrap();
    set.add(
        &[
            Vec2::new(18.0, 1.5),
            Vec2::new(18.4, 1.5),
            Vec2::new(20.4, 4.5),
            Vec2::new(20.0, 4.5),
        ],
        ObstacleKind::Solid,
    )
    .unwrap();
    Scene {
        obstacles: set,
        extent: (Vec2::ZERO, Vec2::new(22.0, 6.0)),
        starts: vec![
            Vec2::new(0.8, 0.8),
            Vec2::new(1.4, 0.8),
            Vec2::new(2.0, 0.8),
        ],
    }
}

/// An ideal scan from `origin` against the scene's polygons.
fn scan(obstacles: &ObstacleSet, origin: Vec2, beams: &mut Vec<Beam>) {
    beams.clear();
    for k in 0..SENSOR.beams {
        let angle = std::f32::consts::TAU * k as f32 / SENSOR.beams as f32;
        let beam = match obstacles.cast_ray(origin, Vec2::from_angle(angle), SENSOR.range) {
            Some(hit) => Beam {
                angle,
                range: hit.distance,
                end: BeamEnd::Hit,
            },
            None => Beam {
                angle,
                range: SENSOR.range,
                end: BeamEnd::MaxRange,
            },
        };
        beams.push(beam);
    }
}

/// Moves `position` along `path` from `next` by at most `step` metres.
fn advance(position: &mut Vec2, path: &[Vec2], next: &mut usize, step: f32) {
    let mut left = step;
    while left > 0.0 && *next < path.len() {
        let to = path[*next] - *position;
        let d = to.length();
        if d <= left {
            *position = path[*next];
            left -= d;
            *next += 1;
        } else {
            *position += to / d * left;
            left = 0.0;
        }
    }
}

#[derive(Debug)]
struct Outcome {
    stop: Completion,
    known: f64,
    steps: u64,
    path_length: f32,
    overlap: f64,
    map: Vec<f32>,
    wrong: usize,
}

fn run(scene: &Scene, strategy: &str, robots: usize, coordination: Coordination) -> Outcome {
    let spec = GridSpec::covering(scene.extent.0, scene.extent.1, RESOLUTION, 0.3).unwrap();
    let truth = TruthGrid::from_obstacles(spec, &scene.obstacles);
    let config = ExplorerConfig {
        sensor: SENSOR,
        coordination,
        seed: 7,
        ..Default::default()
    };
    let starts = &scene.starts[..robots];
    let reachable = truth.reachable(starts, config.robot_radius);
    assert!(reachable.count() > 100, "the scene has room to explore");
    let mut map = OccupancyGrid::new(spec, MapParams::default()).unwrap();
    let mut explorer = Explorer::new(config, robots);
    let mut strategy = by_name(strategy).unwrap();
    let mut coverage = Coverage::new(spec.len(), robots);
    let rule = CompletionRule {
        target: 0.99,
        step_limit: 3000,
    };
    let mut positions = starts.to_vec();
    let mut paths: Vec<(Vec<Vec2>, usize)> = vec![(Vec::new(), 0); robots];
    let mut beams = Vec::new();
    let mut path_length = 0.0;
    let mut step = 0;
    let mut reachable_frontiers = usize::MAX;
    let stop = loop {
        for (r, &p) in positions.iter().enumerate() {
            scan(&scene.obstacles, p, &mut beams);
            map.integrate_scan_with(p, &beams, |c| coverage.observe(c, r));
        }
        let idle = paths.iter().any(|(p, next)| *next >= p.len());
        if step % DECIDE_EVERY == 0 || idle {
            let report = explorer.decide(
                &map,
                &positions,
                f64::from(step as u32) * f64::from(DT),
                strategy.as_mut(),
            );
            reachable_frontiers = report.reachable_frontiers;
            for (r, plan) in explorer.plans().iter().enumerate() {
                paths[r] = (plan.path.clone(), 0);
            }
        }
        if let Some(stop) = rule.check(reachable.known_fraction(&map), reachable_frontiers, step) {
            break stop;
        }
        for (r, position) in positions.iter_mut().enumerate() {
            let before = *position;
            let (path, next) = &mut paths[r];
            advance(position, path, next, SPEED * DT);
            path_length += before.distance(*position);
            assert!(
                !scene.obstacles.contains_point(*position),
                "robot {r} drove into a wall at {position}"
            );
        }
        step += 1;
    };
    let accuracy = truth.accuracy(&map);
    Outcome {
        stop,
        known: reachable.known_fraction(&map),
        steps: step,
        path_length,
        overlap: coverage.overlap_rate(),
        map: map.log_odds().to_vec(),
        wrong: accuracy.wrongly_free + accuracy.wrongly_occupied,
    }
}

fn check(scene: fn() -> Scene, name: &str) {
    for strategy in ["nearest", "explore_lite", "info_gain"] {
        for robots in [1, 3] {
            let out = run(&scene(), strategy, robots, Coordination::default());
            eprintln!(
                "{name} {strategy} ×{robots}: {:?} after {} steps, {:.1} % known, path {:.1} m, overlap {:.2}, {} wrong cells",
                out.stop,
                out.steps,
                100.0 * out.known,
                out.path_length,
                out.overlap,
                out.wrong
            );
            assert!(
                out.known >= 0.99,
                "{name} {strategy} ×{robots}: only {:.1} % known ({:?})",
                100.0 * out.known,
                out.stop
            );
            assert_ne!(out.stop, Completion::StepLimit);
            assert!(out.path_length > 1.0, "the robots had to move");
            assert!((0.0..=1.0).contains(&out.overlap));
            if robots == 1 {
                assert_eq!(out.overlap, 0.0);
            }
        }
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn rooms_and_a_corridor_are_explored_by_every_strategy() {
    check(rooms, "rooms");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn a_loop_is_explored_by_every_strategy() {
    check(ring, "loop");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn a_long_corridor_into_a_hall_is_explored_by_every_strategy() {
    check(corridor, "corridor");
}

#[test]
fn hungarian_and_independent_teams_finish_too() {
    for how in [Coordination::Hungarian, Coordination::Independent] {
        let out = run(&rooms(), "nearest", 3, how);
        assert!(out.known >= 0.99, "{how:?}: {:.1} %", 100.0 * out.known);
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn exploration_is_deterministic() {
    let a = run(&ring(), "info_gain", 3, Coordination::default());
    let b = run(&ring(), "info_gain", 3, Coordination::default());
    assert_eq!(a.steps, b.steps);
    assert_eq!(a.path_length.to_bits(), b.path_length.to_bits());
    assert!(a
        .map
        .iter()
        .zip(&b.map)
        .all(|(x, y)| x.to_bits() == y.to_bits()));
}
