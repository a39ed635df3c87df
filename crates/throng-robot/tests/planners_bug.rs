//! Bug1 and Bug2 on a polygonal world, sensing by the range scan: Bug2 goes round a
//! concave obstacle to the goal, Bug1's path stays within `D + 1.5·Σ pᵢ`, and both know an
//! enclosed goal for unreachable.

mod common;

use common::*;
use glam::DVec2;
use throng_robot::planner::bug::{Bug, BugMode, BugParams, BugVariant};
use throng_robot::Pose;

fn up(x: f64, y: f64) -> Pose {
    Pose::new(x, y, std::f64::consts::FRAC_PI_2)
}

#[test]
fn bug2_goes_round_a_concave_obstacle_to_the_goal() {
    // A U open towards the robot: the m-line runs into its pocket.
    let set = obstacles(&[
        rect(-1.5, 1.0, 1.5, 1.3),
        rect(-1.5, -1.0, -1.2, 1.0),
        rect(1.2, -1.0, 1.5, 1.0),
    ]);
    for mk in [holonomic as fn(Pose) -> throng_robot::Robot, unicycle] {
        let mut robot = mk(up(0.0, -4.0));
        let mut bug = Bug::new(BugVariant::Bug2, BugParams::default()).unwrap();
        let t = drive(&mut bug, &mut robot, DVec2::new(0.0, 4.0), &set, 0.1, 1500);
        assert!(
            t.reached && !t.collided,
            "at {} gap {}",
            t.last(),
            t.min_gap
        );
        assert_eq!(bug.mode(), BugMode::ToGoal);
    }
}

#[test]
fn bug1_circles_each_obstacle_and_stays_within_its_bound() {
    // Two boxes across the way: D + 1.5·Σ pᵢ, with pᵢ the perimeter of the curve followed
    // (the box grown by the robot's radius and the gap: p + 2π·(r + gap)).
    let boxes = [(-0.8, -2.0, 0.8, -1.4), (-0.5, 1.0, 1.2, 1.6)];
    let polys: Vec<_> = boxes.iter().map(|b| rect(b.0, b.1, b.2, b.3)).collect();
    let set = obstacles(&polys);
    let params = BugParams::default();
    let offset = 0.3 + params.follow_gap;
    let perimeters: f64 = boxes
        .iter()
        .map(|b| 2.0 * ((b.2 - b.0) + (b.3 - b.1)) + std::f64::consts::TAU * offset)
        .sum();
    let (start, goal) = (DVec2::new(0.0, -4.0), DVec2::new(0.0, 4.0));
    let mut robot = holonomic(up(start.x, start.y));
    let mut bug = Bug::new(BugVariant::Bug1, params).unwrap();
    let t = drive(&mut bug, &mut robot, goal, &set, 0.05, 6000);
    assert!(
        t.reached && !t.collided,
        "at {} gap {}",
        t.last(),
        t.min_gap
    );
    let bound = start.distance(goal) + 1.5 * perimeters;
    let length = t.length();
    assert!(length <= bound, "path {length} m > bound {bound} m");
    // It did circle: longer than going round each box once by the short side.
    assert!(
        length > start.distance(goal) + 0.5 * perimeters,
        "path {length} m"
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn an_enclosed_goal_is_unreachable() {
    // The goal inside a closed box.
    let walls = vec![
        rect(-1.5, 1.0, 1.5, 1.3),
        rect(-1.5, 3.7, 1.5, 4.0),
        rect(-1.5, 1.3, -1.2, 3.7),
        rect(1.2, 1.3, 1.5, 3.7),
    ];
    let set = obstacles(&walls);
    for variant in [BugVariant::Bug1, BugVariant::Bug2] {
        let mut robot = holonomic(up(0.0, -2.0));
        let mut bug = Bug::new(variant, BugParams::default()).unwrap();
        let t = drive(&mut bug, &mut robot, DVec2::new(0.0, 2.5), &set, 0.05, 6000);
        assert!(!t.reached && !t.collided);
        assert_eq!(bug.mode(), BugMode::Unreachable, "{variant:?}");
    }
}
