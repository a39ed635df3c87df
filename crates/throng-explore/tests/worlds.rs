//! Every built-in world is explored to 99 % of its reachable area by every strategy, alone
//! and as a team of three: the run stops because the area is known (never for want of
//! frontiers, never at the step limit), no robot touches a wall, and the map agrees with
//! the ground truth.

use throng_explore::{builtin, Completion, Exploration, ExploreConfig, StrategyConfig, STRATEGIES};

fn explore(world: &str) {
    let w = builtin(world).unwrap();
    for strategy in STRATEGIES {
        for robots in [1, 3] {
            let mut config = ExploreConfig {
                strategy: StrategyConfig::named(strategy),
                ..ExploreConfig::default()
            };
            config.robots.count = robots;
            config.completion.step_limit = 5_000;
            let mut run = Exploration::new(&w, &config).unwrap();
            let result = run.run();
            let s = &result.summary;
            let name = format!("{world} {strategy} ×{robots}");
            assert_eq!(s.stop_reason, Completion::Coverage, "{name}: {s:?}");
            assert!(s.complete && s.final_coverage >= 0.99, "{name}: {s:?}");
            assert!(s.t50_s <= s.t90_s && s.t90_s <= s.t99_s, "{name}");
            assert_eq!(
                s.t99_s,
                Some(s.time_s),
                "{name}: stops as soon as 99 % is known"
            );
            assert!(s.unexplored_reachable_m2 <= 0.01 * s.reachable_area_m2 + 1e-9);
            assert_eq!(
                s.collision_steps, 0,
                "{name}: a robot touched a wall ({} m)",
                s.max_wall_overlap_m
            );
            assert!(
                s.total_path_length_m > 2.0,
                "{name}: the robots had to move"
            );
            assert_eq!(s.path_length_m.len(), robots);
            if robots == 1 {
                assert_eq!((s.overlap_rate, s.coverage_spread), (0.0, 0.0), "{name}");
            } else {
                assert!(
                    s.path_length_m.iter().all(|&l| l > 0.5),
                    "{name}: every robot drove"
                );
                assert!(s.overlap_rate > 0.0 && s.overlap_rate < 1.0, "{name}");
            }
            // The map against the truth: no cell wrongly occupied. Wrongly free cells only
            // where a slanted face cuts a cell (the cluttered hall's turned squares: the
            // truth counts the cell occupied, a grazing beam sees through its free part),
            // and a few where a beam grazes a wall face within f32 rounding of it.
            let a = s.map_accuracy;
            assert_eq!(a.wrongly_occupied, 0, "{name}: {a:?}");
            let slanted = if world == "cluttered_hall" { 100 } else { 3 };
            assert!(a.wrongly_free <= slanted, "{name}: {a:?}");
            // The records end where the summary does.
            let last = result.records.rows().last().unwrap();
            assert_eq!(last.known_fraction, s.final_coverage);
            assert_eq!(result.records.rows().len() as u64, s.steps + 1);
            assert!(s.cells_first_seen.iter().sum::<u64>() > 0);
            if strategy == "info_gain" {
                let r = s.gain_size_correlation;
                assert!(r.pairs > 0 && r.pooled.is_some(), "{name}: {r:?}");
            } else {
                assert_eq!(s.gain_size_correlation.pairs, 0, "{name}");
            }
        }
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn the_office_is_explored() {
    explore("office");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn the_loop_is_explored() {
    explore("loop");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn the_long_corridor_is_explored() {
    explore("corridor");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn the_cluttered_hall_is_explored() {
    explore("cluttered_hall");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn the_lobby_is_explored_among_pedestrians() {
    explore("lobby");
}

/// The same shapes, bigger: `cargo test --release -p throng-explore --test worlds -- --ignored`.
#[test]
#[ignore = "some 15 s in release; the built-in sizes cover the same shapes"]
fn bigger_worlds_are_explored_too() {
    use throng_explore::worlds::{cluttered_hall, corridor, lobby, office, ring};
    for w in [
        office(8),
        ring(20.0),
        corridor(48.0),
        cluttered_hall(8, 6),
        lobby(12),
    ] {
        for strategy in STRATEGIES {
            for robots in [1, 3] {
                let mut config = ExploreConfig {
                    strategy: StrategyConfig::named(strategy),
                    ..ExploreConfig::default()
                };
                config.robots.count = robots;
                let s = Exploration::new(&w, &config).unwrap().run().summary;
                let name = format!("{} {strategy} ×{robots}", w.description);
                assert_eq!(s.stop_reason, Completion::Coverage, "{name}: {s:?}");
                assert_eq!(s.collision_steps, 0, "{name}");
                eprintln!(
                    "{name}: T99 {:?} s, {:.0} m",
                    s.t99_s, s.total_path_length_m
                );
            }
        }
    }
}
