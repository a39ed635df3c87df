//! One episode: pedestrians as ORCA agents in a Throng world, the robot stepped by its
//! kinematics under its planner, and the metrics gathered along the way.
//!
//! Each step, in CrowdNav's order: the pedestrians' preferred velocities point at their
//! goals (shortened to `v_pref`); the robot senses (neighbours, then the lidar scan) and
//! its planner chooses a command; then the crowd and the robot move together by one step.
//! A collision is CrowdNav's: the closest approach between the robot and a pedestrian
//! during the step (their relative motion is a segment) below the sum of their radii; or
//! the robot's disc sweeping into an obstacle. The episode ends at the first collision,
//! when the robot is within the goal tolerance (success), or at the time limit (timeout).
//!
//! Distances to pedestrians are gaps between discs (centre distance less both radii),
//! like CrowdNav's discomfort distance: the intrusion ratio counts steps closer than
//! 0.2 m, and the personal-space zones (Hall's intimate, personal and social distances)
//! steps closer than 0.45, 1.2 and 3.6 m.

use super::setting::{Setting, DISCOMFORT_DISTANCE};
use super::CompareError;
use crate::math::wrap_angle;
use crate::planner::geometry::segment_distance;
use crate::planner::{Observation, PlannerDesc};
use crate::rng::KeyedRng;
use crate::robot::Robot;
use crate::sensor::{CrowdView, Lidar, Neighbor, Scan, ScanKey};
use glam::DVec2;
use std::time::Instant;
use throng_core::glam::Vec2;
use throng_core::{AgentParams, ObstacleKind, StepParams, World};

/// Hall's zones: intimate, personal and social distance, m.
pub const ZONES: [f64; 3] = [0.45, 1.2, 3.6];

/// How an episode ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Outcome {
    /// The robot reached its goal.
    Success,
    /// The robot touched a pedestrian or an obstacle.
    Collision,
    /// Time ran out.
    Timeout,
}

/// What one episode measured.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeResult {
    /// The episode's index.
    pub index: u64,
    /// How it ended.
    pub outcome: Outcome,
    /// When it ended, s.
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Length of the robot's path, m.
    pub path_length: f64,
    /// Distance from the start to the goal, m.
    pub straight_distance: f64,
    /// The smallest gap to a pedestrian or an obstacle, m (infinite if there was none).
    pub min_clearance: f64,
    /// Steps with a pedestrian closer than the discomfort distance (0.2 m).
    pub intrusion_steps: u64,
    /// Steps with a pedestrian within each of [`ZONES`].
    pub zone_steps: [u64; 3],
    /// Sum of the jerk magnitudes, m/s³, over `jerk_samples` samples.
    pub jerk_sum: f64,
    /// Jerk samples (steps from the fourth on).
    pub jerk_samples: u64,
    /// Total turning, rad: the sum of the heading changes.
    pub rotation: f64,
    /// The turn needed at the start to face the goal, rad.
    pub initial_turn: f64,
    /// Time spent in the planner, ns (a measurement: not part of the deterministic result).
    pub plan_nanos: u64,
    /// The robot's positions, one per step from the start, m (when recorded).
    pub trajectory: Vec<DVec2>,
    /// The robot's final position, m.
    pub final_position: DVec2,
}

impl EpisodeResult {
    /// Path irregularity (Guzzi et al.): the turning beyond what facing the goal needs,
    /// per metre of path, rad/m (0 for a path of no length).
    pub fn irregularity(&self) -> f64 {
        if self.path_length > 1e-9 {
            (self.rotation - self.initial_turn).max(0.0) / self.path_length
        } else {
            0.0
        }
    }
}

/// The seed of episode `index`'s own streams (planner and lidar).
pub fn episode_seed(seed: u64, index: u64) -> u64 {
    let mut g = KeyedRng::new(seed, super::PURPOSE, index, 1);
    g.next_u64()
}

/// Runs episode `index` of `setting` with `planner`; `record` keeps the trajectory.
///
/// # Errors
/// A setting or planner parameter out of range, or an obstacle the core refuses.
pub fn run_episode(
    setting: &Setting,
    planner: &PlannerDesc,
    index: u64,
    record: bool,
) -> Result<EpisodeResult, CompareError> {
    setting.validate()?;
    let mut planner = planner.build()?;
    let dt = setting.time_step;
    let ped = setting.pedestrians;
    let base = if ped.rvo2_compatible {
        StepParams::rvo2(dt as f32)
    } else {
        StepParams {
            time_step: dt as f32,
            ..StepParams::default()
        }
    };
    let mut world = World::new(StepParams {
        serial_below: usize::MAX,
        ..base
    })
    .map_err(|e| CompareError::Core(e.to_string()))?;
    for (k, poly) in setting.obstacles.iter().enumerate() {
        let pts: Vec<Vec2> = poly.iter().map(|p| p.as_vec2()).collect();
        world
            .add_obstacle(&pts, ObstacleKind::Solid)
            .map_err(|e| CompareError::Core(format!("obstacles[{k}]: {e}")))?;
    }
    let (starts, mut goals) = setting.draw_crowd(index);
    let agent = AgentParams {
        radius: ped.radius as f32,
        max_speed: ped.v_pref as f32,
        neighbor_dist: ped.neighbor_dist as f32,
        max_neighbors: ped.max_neighbors,
        time_horizon: ped.time_horizon as f32,
        time_horizon_obst: ped.time_horizon_obst as f32,
        ..Default::default()
    };
    for (i, s) in starts.iter().enumerate() {
        world
            .add_agent_with(s.as_vec2(), &agent)
            .map_err(|e| CompareError::Core(format!("pedestrian {i}: {e}")))?;
    }
    let n = starts.len();
    let mut robot = Robot::new(&setting.robot)?;
    let robot_agent = if setting.visible_to_crowd {
        let params = AgentParams {
            radius: robot.radius() as f32,
            max_speed: robot.model().max_speed() as f32,
            ..agent
        };
        let h = world
            .add_agent_with(robot.body_center().as_vec2(), &params)
            .map_err(|e| CompareError::Core(e.to_string()))?;
        // The robot's agent avoids no one: it only shows the robot to the crowd.
        world
            .set_layers(h, 2, 0)
            .map_err(|e| CompareError::Core(e.to_string()))?;
        Some(h)
    } else {
        None
    };
    let lidar = setting.lidar.map(Lidar::new).transpose()?;
    let eseed = episode_seed(setting.seed, index);
    let mut goal_rng = KeyedRng::new(setting.seed, super::PURPOSE, index, 2);
    let mut scan = Scan::new();
    let mut neighbors: Vec<Neighbor> = Vec::new();
    let mut before: Vec<DVec2> = Vec::with_capacity(n);
    let goal = setting.goal;
    let start = robot.position();
    let tolerance = setting.tolerance();
    let mut res = EpisodeResult {
        index,
        outcome: Outcome::Timeout,
        time: 0.0,
        steps: 0,
        path_length: 0.0,
        straight_distance: start.distance(goal),
        min_clearance: f64::INFINITY,
        intrusion_steps: 0,
        zone_steps: [0; 3],
        jerk_sum: 0.0,
        jerk_samples: 0,
        rotation: 0.0,
        initial_turn: {
            let d = goal - start;
            wrap_angle(d.y.atan2(d.x) - robot.pose().theta).abs()
        },
        plan_nanos: 0,
        trajectory: Vec::new(),
        final_position: start,
    };
    if record {
        res.trajectory.push(start);
    }
    let mut last4: [DVec2; 4] = [start; 4];
    let max_steps = (setting.time_limit / dt).ceil() as u64;
    for step in 0..max_steps {
        // The crowd's preferred velocities.
        for (i, goal_i) in goals.iter_mut().enumerate() {
            let p = world.positions()[i].as_dvec2();
            if ped.new_goals && p.distance(*goal_i) < ped.radius {
                *goal_i = setting.new_goal(&mut goal_rng, p);
            }
            let pref = (*goal_i - p).clamp_length_max(ped.v_pref);
            world
                .set_pref_velocities(i, &[pref.as_vec2()])
                .map_err(|e| CompareError::Core(e.to_string()))?;
        }
        if let Some(h) = robot_agent {
            let v = robot.velocity().as_vec2();
            world
                .set_position(h, robot.body_center().as_vec2())
                .map_err(|e| CompareError::Core(e.to_string()))?;
            world
                .set_velocity(h, v)
                .map_err(|e| CompareError::Core(e.to_string()))?;
            world
                .set_pref_velocity(h, v)
                .map_err(|e| CompareError::Core(e.to_string()))?;
        }
        // Sense and plan.
        let crowd = match robot_agent {
            Some(_) => CrowdView::from_world(&world).skipping(n),
            None => CrowdView::from_world(&world),
        };
        setting
            .neighbor_sensor
            .sense(robot.body_center(), &crowd, &mut neighbors);
        if let Some(l) = &lidar {
            l.scan(
                &robot.pose(),
                Some(world.obstacles()),
                &crowd,
                ScanKey {
                    seed: eseed,
                    robot: 0,
                    step,
                },
                &mut scan,
            );
        }
        let obs = Observation {
            goal: Some(goal),
            neighbors: &neighbors,
            scan: lidar.as_ref().map(|_| &scan),
            obstacles: Some(world.obstacles()),
            seed: eseed,
            robot_id: 0,
            ..Observation::new(&robot, dt)
        };
        let t0 = Instant::now();
        let command = planner.plan(&obs);
        res.plan_nanos += t0.elapsed().as_nanos() as u64;
        if robot.set_command(command).is_err() {
            let stop = robot.model().stop();
            let _ = robot.set_command(stop);
        }
        // Move everyone.
        before.clear();
        before.extend(world.positions()[..n].iter().map(|p| p.as_dvec2()));
        let (p0, c0, theta0) = (robot.position(), robot.body_center(), robot.pose().theta);
        world.step();
        robot.step(dt)?;
        let (p1, c1) = (robot.position(), robot.body_center());
        res.steps = step + 1;
        res.time = res.steps as f64 * dt;
        res.path_length += p0.distance(p1);
        res.rotation += wrap_angle(robot.pose().theta - theta0).abs();
        res.final_position = p1;
        if record {
            res.trajectory.push(p1);
        }
        last4 = [last4[1], last4[2], last4[3], p1];
        if step >= 2 {
            let jerk = (last4[3] - 3.0 * last4[2] + 3.0 * last4[1] - last4[0]) / (dt * dt * dt);
            res.jerk_sum += jerk.length();
            res.jerk_samples += 1;
        }
        // Gaps to the crowd during the step, CrowdNav's way.
        let mut collided = false;
        let mut dmin = f64::INFINITY;
        for (i, b) in before.iter().enumerate() {
            let a = world.positions()[i].as_dvec2();
            let rel0 = *b - c0;
            let rel1 = a - c1;
            let r = f64::from(world.radii()[i]);
            let gap = segment_distance(DVec2::ZERO, rel0, rel1) - r - robot.radius();
            dmin = dmin.min(gap);
            if gap < 0.0 {
                collided = true;
            }
        }
        if dmin < DISCOMFORT_DISTANCE {
            res.intrusion_steps += 1;
        }
        for (z, zone) in ZONES.iter().enumerate() {
            if dmin < *zone {
                res.zone_steps[z] += 1;
            }
        }
        let set = world.obstacles();
        let mut clearance = dmin;
        if !set.is_empty() {
            let c = c1.as_vec2();
            let edge = f64::from(set.distance_to_edges_near(c, 4.0)) - robot.radius();
            let inside = set.contains_point(c);
            clearance = clearance.min(if inside { -robot.radius() } else { edge });
            if inside || edge < 0.0 || !set.segment_clear(c0.as_vec2(), c, robot.radius() as f32) {
                collided = true;
            }
        }
        res.min_clearance = res.min_clearance.min(clearance);
        if collided {
            res.outcome = Outcome::Collision;
            break;
        }
        if p1.distance(goal) < tolerance {
            res.outcome = Outcome::Success;
            break;
        }
    }
    Ok(res)
}
