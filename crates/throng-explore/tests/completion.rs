//! When a run stops, and what it says then. A run never claims to be done with reachable
//! area unexplored: where explore_lite would stop because no frontier of its minimum size
//! is left (or every one is blacklisted), the run sweeps up the small ones and clears the
//! blacklists; when it does stop short, the summary says so and how much is left.

use throng_core::glam::Vec2;
use throng_core::ObstacleKind;
use throng_explore::worlds::{office, ExploreWorld, Polygon};
use throng_explore::{builtin, Completion, Exploration, ExploreConfig, StrategyConfig};
use throng_map::CellClass;
use throng_robot::planner::Idle;
use throng_robot::Pose;

fn run(
    world: &ExploreWorld,
    config: &ExploreConfig,
) -> (Exploration, throng_explore::ExploreResult) {
    let mut run = Exploration::new(world, config).unwrap();
    let result = run.run();
    (run, result)
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn where_the_minimum_frontier_rule_says_done_at_the_start_the_run_goes_on() {
    for strategy in ["nearest", "explore_lite"] {
        let mut config = ExploreConfig {
            strategy: StrategyConfig::named(strategy),
            ..ExploreConfig::default()
        };
        // No frontier is ever 50 m long: explore_lite would find nothing to do at once.
        config.strategy.min_frontier_length = 50.0;
        let (_, r) = run(&office(4), &config);
        let s = &r.summary;
        assert_eq!(s.sweep_started_s, Some(0.0), "{strategy}");
        assert!(r.records.rows()[0].known_fraction < 0.1, "{strategy}");
        assert_eq!(s.stop_reason, Completion::Coverage, "{strategy}");
        assert!(s.complete && s.final_coverage >= 0.99, "{strategy}");
    }
}

#[test]
fn impatient_progress_timers_blacklist_targets_but_do_not_end_the_run() {
    let mut config = ExploreConfig::default();
    config.strategy.progress_timeout = 1.0;
    let (_, r) = run(&office(4), &config);
    let s = &r.summary;
    assert!(s.blacklisted_targets > 0, "{s:?}");
    assert_eq!(s.stop_reason, Completion::Coverage);
    assert!(s.complete);
}

#[test]
fn the_step_limit_stops_a_run_that_says_it_is_not_done() {
    let mut config = ExploreConfig::default();
    config.completion.step_limit = 30;
    let (_, r) = run(&office(4), &config);
    let s = &r.summary;
    assert_eq!(s.stop_reason, Completion::StepLimit);
    assert_eq!(s.steps, 30);
    assert_eq!(r.records.rows().len(), 31);
    assert!(!s.complete && s.t99_s.is_none());
    assert!(s.unexplored_reachable_m2 > 1.0);
    assert!(
        (s.unexplored_reachable_m2 - (1.0 - s.final_coverage) * s.reachable_area_m2).abs() < 1e-6
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn every_reachable_cell_can_be_known() {
    let mut config = ExploreConfig::default();
    config.completion.target = 1.0;
    for world in ["office", "cluttered_hall"] {
        let (_, r) = run(&builtin(world).unwrap(), &config);
        assert_eq!(r.summary.stop_reason, Completion::Coverage, "{world}");
        assert_eq!(r.summary.final_coverage, 1.0, "{world}");
        assert_eq!(r.summary.unexplored_reachable_m2, 0.0, "{world}");
    }
}

#[test]
fn a_sealed_room_is_not_counted_against_the_run() {
    let mut world = office(2);
    // Wall up the first lower room's door (x 1.5–2.5 in the corridor's lower wall).
    world.obstacles.push(Polygon {
        kind: ObstacleKind::Solid,
        vertices: vec![
            Vec2::new(1.5, 3.2),
            Vec2::new(2.5, 3.2),
            Vec2::new(2.5, 3.4),
            Vec2::new(1.5, 3.4),
        ],
    });
    let (sealed, r) = run(&world, &ExploreConfig::default());
    let (open, _) = run(&office(2), &ExploreConfig::default());
    assert_eq!(r.summary.stop_reason, Completion::Coverage);
    // The room (3.2 m deep, 4 m wide, less its walls and desk) is not reachable...
    let spec = *sealed.map().spec();
    let inside = spec.index_of(Vec2::new(2.0, 2.0)).unwrap();
    assert!(!sealed.reachable().contains(inside));
    assert!(open.reachable().contains(inside));
    let lost = open.tally().reachable() - sealed.tally().reachable();
    assert!(lost as f64 * spec.cell_area() > 5.0, "{lost} cells");
    // ... and stays unknown behind its wall.
    assert_eq!(sealed.map().class(inside), CellClass::Unknown);
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn a_robot_that_never_moves_from_the_only_door_ends_the_run_short_and_it_says_so() {
    // Robot 1 stands in the door of the first lower room and never moves; robot 0 cannot
    // get past it, and with a 1.5 m lidar neither sees the whole room.
    let mut world = office(2);
    world.starts[1] = Pose::new(2.0, 3.3, std::f64::consts::FRAC_PI_2);
    let mut config = ExploreConfig::default();
    config.robots.count = 2;
    config.robots.lidar.range = 1.5;
    config.strategy.progress_timeout = 10.0;
    let mut run = Exploration::new(&world, &config).unwrap();
    run.set_planner(1, Box::new(Idle));
    let s = run.run().summary;
    assert_eq!(s.stop_reason, Completion::NoReachableFrontier, "{s:?}");
    assert!(!s.complete && s.final_coverage < 0.99, "{s:?}");
    // The part of the room nobody saw is what is missing.
    assert!(s.unexplored_reachable_m2 > 1.0, "{s:?}");
    let spec = *run.map().spec();
    let corner = spec.index_of(Vec2::new(3.5, 0.5)).unwrap();
    assert!(run.reachable().contains(corner));
    assert_eq!(run.map().class(corner), CellClass::Unknown);
    // It tried again with cleared blacklists before giving up, and gave up well before
    // the step limit.
    assert!(s.rearms > 0 && s.blacklisted_targets > 0, "{s:?}");
    assert!(s.steps < config.completion.step_limit / 4, "{s:?}");
    assert_eq!(s.path_length_m[1], 0.0);
}
