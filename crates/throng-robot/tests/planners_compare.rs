//! The comparison engine: CrowdNav's protocols and generators, results that do not depend
//! on the thread count, seeds that take effect, and the table's formats.

use glam::DVec2;
use throng_robot::compare::{
    compare, run_episode, run_planner, Crowd, Outcome, Setting, DISCOMFORT_DISTANCE,
};
use throng_robot::planner::PlannerDesc;

fn planners(names: &[&str]) -> Vec<PlannerDesc> {
    names
        .iter()
        .map(|n| PlannerDesc::from_name(n).unwrap())
        .collect()
}

#[test]
fn the_crowdnav_presets_are_crowdnavs() {
    let s = Setting::crowdnav();
    assert_eq!(
        s.crowd,
        Crowd::CircleCrossing {
            count: 5,
            radius: 4.0
        }
    );
    assert_eq!((s.robot.radius, s.robot.preferred_speed), (0.3, 1.0));
    assert_eq!((s.time_limit, s.time_step, s.episodes), (25.0, 0.25, 500));
    assert!(!s.visible_to_crowd);
    assert_eq!(
        (s.robot.start.position(), s.goal),
        (DVec2::new(0.0, -4.0), DVec2::new(0.0, 4.0))
    );
    let pp = Setting::crowdnav_plus_plus();
    assert_eq!(
        pp.crowd,
        Crowd::CircleCrossing {
            count: 20,
            radius: 6.0
        }
    );
    assert_eq!(pp.time_limit, 50.0);
    for name in [
        "crowdnav",
        "crowdnav++",
        "flow_crossing",
        "corridor",
        "forest",
    ] {
        let s = Setting::preset(name).unwrap();
        s.validate().unwrap();
        assert_eq!(s.name, name);
    }
}

#[test]
fn circle_crossing_starts_on_the_circle_and_walks_to_the_antipode() {
    let s = Setting::crowdnav();
    for episode in 0..50 {
        let (starts, goals) = s.draw_crowd(episode);
        assert_eq!(starts.len(), 5);
        for (p, g) in starts.iter().zip(&goals) {
            // Jitter of up to ±v_pref/2 in each axis.
            assert!((p.length() - 4.0).abs() <= 0.5 * 2f64.sqrt() + 1e-9, "{p}");
            assert_eq!(*g, -*p);
            assert!(p.distance(s.robot.start.position()) >= 0.6 + DISCOMFORT_DISTANCE);
        }
        for i in 0..5 {
            for j in 0..i {
                assert!(starts[i].distance(starts[j]) >= 0.6 + DISCOMFORT_DISTANCE);
            }
        }
    }
    // Square crossing: start and goal on opposite sides of the y axis, within the square.
    let sq = Setting {
        crowd: Crowd::SquareCrossing {
            count: 5,
            width: 10.0,
        },
        ..Setting::crowdnav()
    };
    for episode in 0..50 {
        let (starts, goals) = sq.draw_crowd(episode);
        for (p, g) in starts.iter().zip(&goals) {
            assert!(
                p.x * g.x <= 0.0 && p.abs().max_element() <= 5.0 && g.abs().max_element() <= 5.0,
                "{p} → {g}"
            );
        }
    }
}

#[test]
fn a_seed_takes_effect_and_an_episode_is_its_seed_and_index() {
    let s = Setting::crowdnav();
    let t = Setting {
        seed: 1,
        ..Setting::crowdnav()
    };
    assert_eq!(s.draw_crowd(3), s.draw_crowd(3));
    assert_ne!(s.draw_crowd(3), s.draw_crowd(4));
    assert_ne!(s.draw_crowd(3), t.draw_crowd(3));
    let p = PlannerDesc::from_name("rvo").unwrap();
    let a = run_episode(&s, &p, 7, true).unwrap();
    let b = run_episode(&s, &p, 7, true).unwrap();
    assert_eq!((a.trajectory.clone(), a.outcome), (b.trajectory, b.outcome));
    let c = run_episode(&t, &p, 7, true).unwrap();
    assert_ne!(a.trajectory, c.trajectory);
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn the_table_is_the_same_on_one_and_two_threads() {
    let setting = Setting {
        episodes: 24,
        ..Setting::crowdnav()
    };
    let list = planners(&["orca", "rvo", "dwa", "vfh+"]);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| compare(&setting, &list))
            .unwrap()
            .without_timing()
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(2), "and on every run");
    assert_eq!(one.rows.len(), 4);
}

#[test]
fn straight_at_the_goal_through_crossing_pedestrians_collides_and_standing_still_times_out() {
    let setting = Setting {
        episodes: 40,
        ..Setting::crowdnav()
    };
    let table = compare(&setting, &planners(&["go_to_goal", "idle", "orca", "hrvo"])).unwrap();
    let row = |name: &str| table.rows.iter().find(|r| r.planner == name).unwrap();
    assert!(row("go_to_goal").collision_rate > 0.8);
    assert_eq!(row("idle").success_rate, 0.0);
    for r in &table.rows {
        assert!((r.success_rate + r.collision_rate + r.timeout_rate - 1.0).abs() < 1e-12);
    }
    assert!(row("hrvo").success_rate > row("go_to_goal").success_rate);
    assert!(
        row("orca").time_to_goal.unwrap() > 8.0 - 0.3,
        "no faster than the straight line"
    );
    assert!(row("orca").path_ratio.unwrap() >= 0.9);
}

#[test]
fn a_visible_robot_is_avoided_by_the_crowd() {
    // A robot standing in the middle of the circle the pedestrians cross.
    let mut hidden = Setting {
        episodes: 40,
        ..Setting::crowdnav()
    };
    hidden.robot.start = throng_robot::Pose::new(0.0, 0.0, 0.0);
    let seen = Setting {
        visible_to_crowd: true,
        ..hidden.clone()
    };
    let idle = planners(&["idle"]);
    let h = compare(&hidden, &idle).unwrap();
    let s = compare(&seen, &idle).unwrap();
    assert!(
        s.rows[0].collision_rate < h.rows[0].collision_rate,
        "{} vs {}",
        s.rows[0].collision_rate,
        h.rows[0].collision_rate
    );
}

#[test]
fn episodes_end_as_they_should() {
    let setting = Setting {
        crowd: Crowd::Fixed {
            starts: vec![],
            goals: vec![],
        },
        ..Setting::crowdnav()
    };
    let go = PlannerDesc::from_name("go_to_goal").unwrap();
    let r = run_episode(&setting, &go, 0, true).unwrap();
    assert_eq!(r.outcome, Outcome::Success);
    assert!(r.path_length >= 8.0 - 0.3 - 1e-9 && r.path_length < 8.0);
    assert!(r.min_clearance.is_infinite() && r.intrusion_steps == 0);
    let idle = PlannerDesc::from_name("idle").unwrap();
    let r = run_episode(&setting, &idle, 0, false).unwrap();
    assert_eq!((r.outcome, r.steps), (Outcome::Timeout, 100));
    // A pedestrian standing on the robot's way: a collision.
    let blocked = Setting {
        crowd: Crowd::Fixed {
            starts: vec![DVec2::new(0.0, 0.0)],
            goals: vec![DVec2::new(0.0, 0.0)],
        },
        ..Setting::crowdnav()
    };
    let r = run_episode(&blocked, &go, 0, false).unwrap();
    assert_eq!(r.outcome, Outcome::Collision);
    assert!(
        r.intrusion_steps > 0
            && r.zone_steps[2] >= r.zone_steps[1]
            && r.zone_steps[1] >= r.zone_steps[0]
    );
    let results = run_planner(
        &Setting {
            episodes: 3,
            ..blocked
        },
        &go,
    )
    .unwrap();
    assert_eq!(
        results.iter().map(|r| r.index).collect::<Vec<_>>(),
        [0, 1, 2]
    );
}

#[test]
fn the_table_writes_csv_and_json() {
    let setting = Setting {
        episodes: 6,
        ..Setting::crowdnav()
    };
    let table = compare(&setting, &planners(&["orca", "idle"])).unwrap();
    let csv = table.to_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3);
    assert!(lines
        .iter()
        .all(|l| l.split(',').count() == throng_robot::compare::COLUMNS.len()));
    assert!(lines[1].starts_with("orca,6,"));
    let json = table.to_json();
    assert!(json.starts_with("{\"setting\":\"crowdnav\",\"rows\":[{\"planner\":\"orca\""));
    assert!(
        json.contains("\"time_to_goal_s\":null"),
        "idle never arrives"
    );
    assert_eq!(json.matches('{').count(), json.matches('}').count());
    assert!(table.to_string().contains("| orca |"));
}

#[test]
fn bad_settings_are_refused() {
    let bad = Setting {
        time_step: 0.0,
        ..Setting::crowdnav()
    };
    assert!(compare(&bad, &planners(&["orca"])).is_err());
    let bad = Setting {
        crowd: Crowd::Fixed {
            starts: vec![DVec2::ZERO],
            goals: vec![],
        },
        ..Setting::crowdnav()
    };
    assert!(bad.validate().is_err());
    let bad = Setting {
        obstacles: vec![vec![
            DVec2::ZERO,
            DVec2::new(1.0, 0.0),
            DVec2::new(f64::NAN, 1.0),
        ]],
        ..Setting::crowdnav()
    };
    assert!(bad.validate().is_err());
    // A clockwise polygon is refused by the core, with its index.
    let cw = Setting {
        obstacles: vec![vec![
            DVec2::ZERO,
            DVec2::new(0.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 0.0),
        ]],
        ..Setting::crowdnav()
    };
    let err = run_episode(&cw, &PlannerDesc::Idle, 0, false).unwrap_err();
    assert!(err.to_string().contains("obstacles[0]"), "{err}");
}

#[test]
fn the_svg_draws_each_planners_path() {
    let setting = Setting::forest();
    let names = ["orca", "bug2"];
    let results: Vec<_> = names
        .iter()
        .map(|n| run_episode(&setting, &PlannerDesc::from_name(n).unwrap(), 0, true).unwrap())
        .collect();
    let runs: Vec<(&str, &_)> = names.iter().copied().zip(results.iter()).collect();
    let svg = throng_robot::compare::paths_svg(&setting, 0, &runs);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<polyline").count(), 2);
    assert_eq!(svg.matches("<polygon").count(), setting.obstacles.len());
    assert!(svg.contains("orca —") && svg.contains("bug2 —"));
    assert!(results
        .iter()
        .all(|r| r.trajectory.len() as u64 == r.steps + 1));
}
