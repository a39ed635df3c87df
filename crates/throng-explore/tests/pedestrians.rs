//! People walking through the lobby are not burnt into the map as walls: beams that end on
//! a tracked person's disc are transient, so the map never holds a wrongly occupied cell,
//! whereas a map that takes every hit for a wall fills with ghosts, and keeps for good the
//! outline of someone standing still.

use throng_core::glam::Vec2;
use throng_explore::worlds::{lobby, Pedestrian};
use throng_explore::{
    Completion, DynamicHits, Exploration, ExploreConfig, ExploreResult, StrategyConfig, STRATEGIES,
};
use throng_map::CellClass;

fn run(people: usize, strategy: &str, robots: usize, dynamic: DynamicHits) -> ExploreResult {
    let mut config = ExploreConfig {
        strategy: StrategyConfig::named(strategy),
        dynamic_hits: dynamic,
        ..ExploreConfig::default()
    };
    config.robots.count = robots;
    config.completion.step_limit = 5_000;
    Exploration::new(&lobby(people), &config).unwrap().run()
}

/// The most wrongly occupied cells the map held at any step.
fn worst_ghosts(r: &ExploreResult) -> usize {
    r.records
        .rows()
        .iter()
        .map(|row| row.wrongly_occupied)
        .max()
        .unwrap_or(0)
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn tracked_pedestrians_leave_no_ghost_walls() {
    for people in [6, 12] {
        for strategy in STRATEGIES {
            for robots in [1, 3] {
                let r = run(people, strategy, robots, DynamicHits::IgnoreTracked);
                let s = &r.summary;
                let name = format!("{people} people, {strategy} ×{robots}");
                assert_eq!(s.stop_reason, Completion::Coverage, "{name}");
                assert!(worst_ghosts(&r) <= 2, "{name}: {} ghosts", worst_ghosts(&r));
                assert_eq!(s.map_accuracy.wrongly_occupied, 0, "{name}");
                assert_eq!(s.pedestrian_contacts, 0, "{name}: a robot touched someone");
                assert_eq!(s.collision_steps, 0, "{name}");
            }
        }
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn untracked_pedestrians_are_burnt_in_until_beams_clear_them() {
    for strategy in STRATEGIES {
        for robots in [1, 3] {
            let tracked = run(12, strategy, robots, DynamicHits::IgnoreTracked);
            let burnt = run(12, strategy, robots, DynamicHits::MarkOccupied);
            let name = format!("{strategy} ×{robots}");
            // Every person met leaves a trail of occupied cells behind.
            assert!(worst_ghosts(&tracked) <= 2, "{name}");
            assert!(
                worst_ghosts(&burnt) >= 20,
                "{name}: {}",
                worst_ghosts(&burnt)
            );
        }
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn a_person_standing_still_is_a_wall_only_without_tracking() {
    let mut world = lobby(0);
    let at = Vec2::new(7.0, 3.8);
    world.pedestrians.push(Pedestrian {
        start: at,
        route: vec![at],
        speed: 1.0,
        radius: 0.25,
    });
    for dynamic in [DynamicHits::IgnoreTracked, DynamicHits::MarkOccupied] {
        let config = ExploreConfig {
            dynamic_hits: dynamic,
            ..ExploreConfig::default()
        };
        let mut run = Exploration::new(&world, &config).unwrap();
        let s = run.run().summary;
        assert_eq!(s.stop_reason, Completion::Coverage, "{dynamic:?}");
        // The cells of the person's disc, as the map holds them at the end.
        let map = run.map();
        let spec = *map.spec();
        let occupied = (0..spec.len() as u32)
            .filter(|&i| spec.center_of(i).distance(at) < 0.4)
            .filter(|&i| map.class(i) == CellClass::Occupied)
            .count();
        match dynamic {
            DynamicHits::IgnoreTracked => {
                assert_eq!(occupied, 0);
                assert_eq!(s.map_accuracy.wrongly_occupied, 0);
            }
            DynamicHits::MarkOccupied => {
                // The side of the disc's outline the robot saw (a 0.25 m disc spans five
                // cells across), in the map for good: no beam ever passes through it.
                assert!(occupied >= 4, "{occupied}");
                assert!(s.map_accuracy.wrongly_occupied >= occupied);
            }
        }
    }
}
