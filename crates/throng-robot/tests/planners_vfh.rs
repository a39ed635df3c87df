//! VFH and VFH+: both reach goals among posts; VFH's known limitation in narrow passages,
//! where no threshold both opens the passage and keeps it clear, is what VFH+ fixes.

mod common;

use common::*;
use glam::DVec2;
use throng_robot::planner::vfh::{Vfh, VfhParams, VfhPlus, VfhPlusParams};
use throng_robot::planner::Planner;
use throng_robot::Pose;

#[test]
fn the_defaults_are_the_papers() {
    let p = VfhPlusParams::default();
    assert_eq!((p.sectors, p.weights, p.s_max), (72, [5.0, 2.0, 2.0], 16));
    assert!(p.weights[0] > p.weights[1] + p.weights[2]);
    let v = VfhParams::default();
    assert_eq!((v.sectors, v.smoothing, v.s_max), (72, 5, 18));
    assert_eq!((v.grid.cell_size, v.grid.window_cells), (0.1, 33));
}

#[test]
fn both_reach_the_goal_among_posts() {
    let set = obstacles(&[
        rect(-0.4, -0.4, 0.4, 0.4),
        rect(1.0, 1.5, 1.6, 2.1),
        rect(-1.8, 1.2, -1.2, 1.8),
    ]);
    let planners: [Box<dyn Planner>; 2] = [
        Box::new(Vfh::new(VfhParams::default()).unwrap()),
        Box::new(VfhPlus::new(VfhPlusParams::default()).unwrap()),
    ];
    for mut p in planners {
        let mut robot = unicycle(Pose::new(0.0, -4.0, std::f64::consts::FRAC_PI_2));
        let t = drive(p.as_mut(), &mut robot, DVec2::new(0.1, 4.0), &set, 0.1, 600);
        assert!(
            t.reached && !t.collided,
            "{}: at {} gap {}",
            p.name(),
            t.last(),
            t.min_gap
        );
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn vfh_cannot_pass_a_narrow_passage_that_vfh_plus_passes() {
    // A passage 0.9 m wide and 3 m long (0.15 m to spare on each side of the robot),
    // approached obliquely.
    let set = obstacles(&[rect(-10.0, 0.0, 1.05, 3.0), rect(1.95, 0.0, 10.0, 3.0)]);
    let start = Pose::new(-2.0, -1.0, 0.0);
    let goal = DVec2::new(2.5, 5.0);
    // VFH: a threshold low enough to keep clear of the walls closes the passage; one
    // high enough to open it lets the robot into the walls.
    for threshold in [100.0, 150.0, 200.0, 300.0, 400.0] {
        let mut vfh = Vfh::new(VfhParams {
            threshold,
            ..VfhParams::default()
        })
        .unwrap();
        let mut robot = unicycle(start);
        let t = drive(&mut vfh, &mut robot, goal, &set, 0.1, 600);
        assert!(
            !t.reached || t.collided,
            "τ = {threshold}: VFH passed cleanly (gap {})",
            t.min_gap
        );
    }
    let mut plus = VfhPlus::new(VfhPlusParams::default()).unwrap();
    let mut robot = unicycle(start);
    let t = drive(&mut plus, &mut robot, goal, &set, 0.1, 600);
    assert!(
        t.reached && !t.collided,
        "VFH+ at {} gap {}",
        t.last(),
        t.min_gap
    );
}

#[test]
fn bad_parameters_are_refused() {
    assert!(Vfh::new(VfhParams {
        sectors: 3,
        ..VfhParams::default()
    })
    .is_err());
    assert!(VfhPlus::new(VfhPlusParams {
        tau_high: 1.0,
        tau_low: 2.0,
        ..VfhPlusParams::default()
    })
    .is_err());
    let mut grid = VfhParams::default().grid;
    grid.window_cells = 32;
    assert!(Vfh::new(VfhParams {
        grid,
        ..VfhParams::default()
    })
    .is_err());
}
