//! A static world for the planners' tests: obstacles, a robot with a lidar, and a loop
//! that drives a planner and records what happened.
#![allow(dead_code)]

use glam::DVec2;
use throng_core::{glam::Vec2, ObstacleKind, ObstacleSet};
use throng_robot::planner::{Observation, Planner};
use throng_robot::sensor::{CrowdView, Lidar, LidarDesc, Neighbor, Scan, ScanKey};
use throng_robot::{Holonomic, Model, Pose, Robot, RobotDesc, Unicycle};

/// A rectangle as a counter-clockwise polygon, m.
pub fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<DVec2> {
    vec![
        DVec2::new(x0, y0),
        DVec2::new(x1, y0),
        DVec2::new(x1, y1),
        DVec2::new(x0, y1),
    ]
}

/// An obstacle set of solid polygons.
pub fn obstacles(polys: &[Vec<DVec2>]) -> ObstacleSet {
    let mut set = ObstacleSet::new();
    for p in polys {
        let pts: Vec<Vec2> = p.iter().map(|q| q.as_vec2()).collect();
        set.add(&pts, ObstacleKind::Solid).unwrap();
    }
    set
}

/// A holonomic robot of radius 0.3 m at `start`, 1 m/s.
pub fn holonomic(start: Pose) -> Robot {
    Robot::new(&RobotDesc {
        model: Model::Holonomic(Holonomic::default()),
        start,
        ..RobotDesc::default()
    })
    .unwrap()
}

/// A unicycle of radius 0.3 m at `start`: 1 m/s, 2 rad/s, 2 m/s², 6 rad/s².
pub fn unicycle(start: Pose) -> Robot {
    let model = Model::Unicycle(Unicycle {
        max_speed: 1.0,
        min_speed: 0.0,
        max_angular_speed: 2.0,
        max_accel: 2.0,
        max_angular_accel: 6.0,
    });
    Robot::new(&RobotDesc {
        model,
        start,
        ..RobotDesc::default()
    })
    .unwrap()
}

/// What a drive did.
pub struct Trace {
    /// Positions, one per step from the start, m.
    pub positions: Vec<DVec2>,
    /// Whether the robot's disc touched an obstacle.
    pub collided: bool,
    /// Whether it came within 0.2 m of the goal (it stops being driven then).
    pub reached: bool,
    /// The smallest gap to an obstacle, m.
    pub min_gap: f64,
}

impl Trace {
    pub fn length(&self) -> f64 {
        self.positions.windows(2).map(|w| w[0].distance(w[1])).sum()
    }

    pub fn last(&self) -> DVec2 {
        *self.positions.last().unwrap()
    }
}

/// Drives `planner` for at most `steps` steps of `dt` among `set` with a 360-beam, 8 m
/// lidar and the (moving) neighbours returned by `crowd(step)`, until it comes within
/// 0.2 m of the goal.
pub fn drive_with(
    planner: &mut dyn Planner,
    robot: &mut Robot,
    goal: DVec2,
    set: &ObstacleSet,
    dt: f64,
    steps: usize,
    crowd: impl FnMut(usize) -> Vec<Neighbor>,
) -> Trace {
    drive_within(planner, robot, (goal, 0.2), set, dt, steps, crowd)
}

/// [`drive_with`] with its own goal tolerance: `(goal, tolerance)`, m.
pub fn drive_within(
    planner: &mut dyn Planner,
    robot: &mut Robot,
    (goal, tolerance): (DVec2, f64),
    set: &ObstacleSet,
    dt: f64,
    steps: usize,
    mut crowd: impl FnMut(usize) -> Vec<Neighbor>,
) -> Trace {
    let lidar = Lidar::new(LidarDesc {
        beams: 360,
        range: 8.0,
        ..LidarDesc::default()
    })
    .unwrap();
    let mut scan = Scan::new();
    let mut trace = Trace {
        positions: vec![robot.position()],
        collided: false,
        reached: false,
        min_gap: f64::INFINITY,
    };
    for step in 0..steps {
        let neighbors = crowd(step);
        let pos: Vec<Vec2> = neighbors.iter().map(|n| n.position.as_vec2()).collect();
        let radii: Vec<f32> = neighbors.iter().map(|n| n.radius as f32).collect();
        lidar.scan(
            &robot.pose(),
            Some(set),
            &CrowdView::new(&pos, &radii),
            ScanKey {
                seed: 1,
                robot: 0,
                step: step as u64,
            },
            &mut scan,
        );
        let obs = Observation {
            goal: Some(goal),
            neighbors: &neighbors,
            scan: Some(&scan),
            obstacles: Some(set),
            step: step as u64,
            ..Observation::new(robot, dt)
        };
        let cmd = planner.plan(&obs);
        robot.set_command(cmd).unwrap();
        robot.step(dt).unwrap();
        let p = robot.position();
        trace.positions.push(p);
        let gap = if set.contains_point(p.as_vec2()) {
            -1.0
        } else {
            f64::from(set.distance_to_edges(p.as_vec2())) - robot.radius()
        };
        trace.min_gap = trace.min_gap.min(gap);
        if gap < 0.0 {
            trace.collided = true;
        }
        if p.distance(goal) < tolerance {
            trace.reached = true;
            break;
        }
    }
    trace
}

/// [`drive_with`] without pedestrians.
pub fn drive(
    planner: &mut dyn Planner,
    robot: &mut Robot,
    goal: DVec2,
    set: &ObstacleSet,
    dt: f64,
    steps: usize,
) -> Trace {
    drive_with(planner, robot, goal, set, dt, steps, |_| Vec::new())
}
