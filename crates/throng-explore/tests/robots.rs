//! Robots of every kinematic model the exploration drives (differential drive, unicycle,
//! holonomic) explore to the end; a car, which cannot turn on the spot, is refused with a
//! reason; a robot can be given a local planner of its own; bad set-ups are errors.

use throng_explore::{
    builtin, Completion, Exploration, ExploreConfig, ExploreError, StrategyConfig,
};
use throng_robot::planner::Idle;
use throng_robot::{Holonomic, Model, Pose, Unicycle};

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn unicycles_and_holonomic_robots_explore_too() {
    let models = [
        Model::Unicycle(Unicycle::default()),
        Model::Holonomic(Holonomic {
            max_speed: 0.8,
            max_accel: 2.0,
        }),
    ];
    for model in models {
        for world in ["office", "cluttered_hall"] {
            for robots in [1, 3] {
                let mut config = ExploreConfig {
                    strategy: StrategyConfig::named("nearest"),
                    ..ExploreConfig::default()
                };
                config.robots.model = model;
                config.robots.count = robots;
                config.completion.step_limit = 5_000;
                let s = Exploration::new(&builtin(world).unwrap(), &config)
                    .unwrap()
                    .run()
                    .summary;
                let name = format!("{} in {world} ×{robots}", model.name());
                assert_eq!(s.stop_reason, Completion::Coverage, "{name}");
                assert_eq!(s.collision_steps, 0, "{name}");
            }
        }
    }
}

#[test]
fn a_car_is_refused_with_the_reason() {
    let mut config = ExploreConfig::default();
    config.robots.model = Model::Bicycle(Default::default());
    let result = Exploration::new(&builtin("office").unwrap(), &config);
    let Err(ExploreError::Config { field, message }) = result else {
        panic!("{result:?}");
    };
    assert_eq!(field, "robots.model");
    assert!(message.contains("turn on the spot"), "{message}");
}

#[test]
fn a_robot_with_a_planner_of_its_own_follows_it() {
    let mut config = ExploreConfig::default();
    config.robots.count = 2;
    let mut run = Exploration::new(&builtin("office").unwrap(), &config).unwrap();
    run.set_planner(0, Box::new(Idle));
    run.set_planner(7, Box::new(Idle));
    let s = run.run().summary;
    assert_eq!(s.path_length_m[0], 0.0, "the idle robot stayed");
    assert!(s.path_length_m[1] > 5.0, "the other explored");
    assert_eq!(s.stop_reason, Completion::Coverage);
}

#[test]
fn bad_set_ups_are_errors_not_panics() {
    let office = builtin("office").unwrap();
    let mut config = ExploreConfig::default();
    config.robots.count = office.starts.len() + 1;
    assert!(matches!(
        Exploration::new(&office, &config),
        Err(ExploreError::World(m)) if m.contains("start poses")
    ));
    let mut walled = office.clone();
    walled.starts[0] = Pose::new(0.05, 4.0, 0.0);
    let err = Exploration::new(&walled, &ExploreConfig::default()).unwrap_err();
    assert!(err.to_string().contains("start 0"), "{err}");
    for resolution in [1e-6, 1e-3] {
        let mut config = ExploreConfig::default();
        config.map.resolution = resolution;
        let err = Exploration::new(&office, &config).unwrap_err();
        assert!(err.to_string().starts_with("map.resolution"), "{err}");
    }
    let mut broken = office;
    broken.obstacles[1].vertices.reverse();
    let err = Exploration::new(&broken, &ExploreConfig::default()).unwrap_err();
    assert!(err.to_string().contains("obstacles[1]"), "{err}");
}
