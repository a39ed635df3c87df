//! The dynamic window: it reaches goals among obstacles on admissible arcs only, escapes
//! the stuck case, and carries PythonRobotics' preset.

mod common;

use common::*;
use glam::DVec2;
use throng_robot::planner::dwa::{Dwa, DwaObjective, DwaParams};
use throng_robot::planner::geometry::{motion_free_length, scan_points};
use throng_robot::planner::{Observation, Planner};
use throng_robot::sensor::{CrowdView, Lidar, LidarDesc, Scan, ScanKey};
use throng_robot::Pose;

#[test]
fn it_reaches_the_goal_through_posts() {
    let set = obstacles(&[
        rect(-0.4, -0.4, 0.4, 0.4),
        rect(1.0, 1.5, 1.6, 2.1),
        rect(-1.8, 1.2, -1.2, 1.8),
    ]);
    let mut robot = unicycle(Pose::new(0.0, -4.0, std::f64::consts::FRAC_PI_2));
    let mut dwa = Dwa::new(DwaParams::default()).unwrap();
    let t = drive(&mut dwa, &mut robot, DVec2::new(0.1, 4.0), &set, 0.1, 600);
    assert!(
        t.reached && !t.collided,
        "last {} gap {}",
        t.last(),
        t.min_gap
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn every_chosen_arc_is_admissible_and_in_the_window() {
    let set = obstacles(&[
        rect(-0.4, -0.4, 0.4, 0.4),
        rect(-3.0, 1.0, -0.8, 1.4),
        rect(0.8, 2.0, 3.0, 2.4),
    ]);
    let mut robot = unicycle(Pose::new(0.0, -3.0, 1.2));
    let mut dwa = Dwa::new(DwaParams::default()).unwrap();
    let lidar = Lidar::new(LidarDesc {
        beams: 360,
        range: 8.0,
        ..LidarDesc::default()
    })
    .unwrap();
    let (mut scan, mut pts) = (Scan::new(), Vec::new());
    let dt = 0.1;
    let (accel, turn_accel) = (2.0, 6.0);
    let mut checked = 0;
    for _ in 0..300 {
        lidar.scan(
            &robot.pose(),
            Some(&set),
            &CrowdView::empty(),
            ScanKey::default(),
            &mut scan,
        );
        let obs = Observation {
            goal: Some(DVec2::new(0.0, 4.0)),
            scan: Some(&scan),
            ..Observation::new(&robot, dt)
        };
        let (vc, wc) = robot.twist();
        let (v, w, stuck) = dwa.choose(&obs);
        if !stuck {
            // V_d: reachable within the interval.
            assert!(
                (v - vc).abs() <= accel * dt + 1e-9 && (w - wc).abs() <= turn_accel * dt + 1e-9
            );
            // V_a: the robot can stop on the arc before the nearest obstacle.
            scan_points(&scan, &mut pts);
            let pose = robot.pose();
            let free = pts
                .iter()
                .map(|p| motion_free_length(v, w, pose.to_local(*p), 0.35))
                .fold(f64::INFINITY, f64::min);
            assert!(
                v * dt + v * v / (2.0 * accel) <= free + 1e-9,
                "v {v} w {w} free {free}"
            );
            checked += 1;
        }
        let cmd = dwa.plan(&obs);
        robot.set_command(cmd).unwrap();
        robot.step(dt).unwrap();
        if robot.position().distance(DVec2::new(0.0, 4.0)) < 0.2 {
            break;
        }
    }
    assert!(checked > 50);
    assert!(
        robot.position().distance(DVec2::new(0.0, 4.0)) < 0.2,
        "{}",
        robot.position()
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn the_stuck_case_is_escaped() {
    // Facing a wall, the goal straight behind it: no heading error to gain by turning, every
    // forward arc blocked, so the best velocity is (0, 0).
    let set = obstacles(&[rect(-1.5, 0.0, 1.5, 0.3)]);
    let start = Pose::new(0.0, -0.9, std::f64::consts::FRAC_PI_2);
    let goal = DVec2::new(0.0, 3.0);
    let mut robot = unicycle(start);
    let mut dwa = Dwa::new(DwaParams {
        stuck_escape: false,
        ..DwaParams::default()
    })
    .unwrap();
    let t = drive(&mut dwa, &mut robot, goal, &set, 0.1, 600);
    assert!(
        !t.reached && t.length() < 0.2,
        "without the escape it stays: moved {}",
        t.length()
    );
    let mut robot = unicycle(start);
    let mut dwa = Dwa::new(DwaParams::default()).unwrap();
    let t = drive(&mut dwa, &mut robot, goal, &set, 0.1, 600);
    assert!(
        t.reached && !t.collided,
        "with it, it goes round: at {}",
        t.last()
    );
}

#[test]
fn the_python_robotics_preset_is_theirs_and_drives_within_it() {
    let p = DwaParams::python_robotics();
    let deg = std::f64::consts::PI / 180.0;
    assert_eq!(
        (p.max_speed, p.min_speed, p.max_accel),
        (Some(1.0), Some(-0.5), Some(0.2))
    );
    assert_eq!(
        (p.max_yaw_rate, p.max_yaw_accel),
        (Some(40.0 * deg), Some(40.0 * deg))
    );
    assert_eq!(
        (p.v_resolution, p.yaw_rate_resolution, p.interval),
        (0.01, 0.1 * deg, Some(0.1))
    );
    assert_eq!(
        p.objective,
        DwaObjective::PythonRobotics {
            to_goal: 0.15,
            speed: 1.0,
            obstacle: 1.0,
            predict_time: 3.0
        }
    );
    let mut dwa = Dwa::new(p).unwrap();
    assert_eq!(dwa.name(), "dwa_python_robotics");
    // Scattered posts well off the line, as in PythonRobotics' demo.
    let set = obstacles(&[
        rect(2.8, 0.5, 3.2, 0.9),
        rect(1.0, 4.0, 1.4, 4.4),
        rect(5.3, 2.3, 5.7, 2.7),
        rect(6.5, 7.5, 6.9, 7.9),
    ]);
    let mut robot = unicycle(Pose::new(0.0, 0.0, std::f64::consts::FRAC_PI_8));
    let goal = DVec2::new(7.0, 6.0);
    // PythonRobotics counts the goal reached within its robot's radius, 1 m in its demo:
    // at full speed under 40°/s the preset cannot turn tighter than 1.4 m.
    let t = drive_within(&mut dwa, &mut robot, (goal, 1.0), &set, 0.1, 1500, |_| {
        Vec::new()
    });
    assert!(
        t.reached && !t.collided,
        "at {} gap {}",
        t.last(),
        t.min_gap
    );
    let speeds: Vec<f64> = t
        .positions
        .windows(2)
        .map(|w| w[0].distance(w[1]) / 0.1)
        .collect();
    assert!(speeds.iter().all(|v| *v <= 1.0 + 1e-9));
    assert!(
        speeds
            .windows(2)
            .all(|w| (w[1] - w[0]).abs() <= 0.2 * 0.1 + 0.01),
        "accelerations within 0.2 m/s²"
    );
}
