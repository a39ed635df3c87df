//! Robots among Throng's crowds: a robot with real kinematics, following its path or
//! trajectory among simulated pedestrians, with a simulated range sensor and an interface
//! for local planners.
//!
//! A diff-drive robot follows a path across a flow of 200 ORCA pedestrians (it is invisible
//! to them here, as CrowdNav's robot is by default) and scans them with its lidar:
//!
//! ```
//! use throng_core::{glam::Vec2, World};
//! use throng_robot::control::{PathFollower, PathLaw};
//! use throng_robot::path::Path;
//! use throng_robot::sensor::{CrowdView, Hit, Lidar, LidarDesc, Scan, ScanKey};
//! use throng_robot::{Pose, Robot, RobotDesc};
//!
//! let mut world = World::with_time_step(0.1)?;
//! let mut goals = Vec::new();
//! for i in 0..200 {
//!     let (x, y) = (-20.0 + (i % 40) as f32, 8.0 + (i / 40) as f32 * 1.5);
//!     world.add_agent(Vec2::new(x, y))?;
//!     goals.push(Vec2::new(x, -y));
//! }
//! let corners = [Vec2::new(-15.0, 0.0), Vec2::new(0.0, 2.0), Vec2::new(15.0, 0.0)];
//! let path = Path::from_points(&corners)?.rounded(1.0);
//! let start = Pose::new(-15.0, 0.0, 0.0);
//! let mut robot = Robot::new(&RobotDesc { start, ..Default::default() })?;
//! let mut follower = PathFollower::for_robot(path, &robot, PathLaw::default())?;
//! let (lidar, mut scan, mut seen) = (Lidar::new(LidarDesc::default())?, Scan::new(), 0);
//! for step in 0..400 {
//!     let to_goal = world.positions().iter().zip(&goals).map(|(p, g)| (*g - *p).clamp_length_max(1.3));
//!     let prefs: Vec<Vec2> = to_goal.collect();
//!     world.set_pref_velocities(0, &prefs)?;
//!     world.step();
//!     let key = ScanKey { seed: 7, robot: 0, step };
//!     lidar.scan(&robot.pose(), Some(world.obstacles()), &CrowdView::from_world(&world), key, &mut scan);
//!     seen += scan.hits.iter().filter(|h| matches!(h, Hit::Agent(_))).count();
//!     robot.set_command(follower.command(&robot)?)?;
//!     robot.step(0.1)?;
//! }
//! assert!(follower.is_finished() && robot.position().distance(follower.path().end()) < 0.2);
//! assert!(seen > 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The pieces, each in its module:
//! - [`model`]: kinematic models (differential drive, unicycle, car-like bicycle,
//!   holonomic) with speed, acceleration and steering limits and exact integration over a
//!   step; [`robot`]: a robot's description and state, advanced by [`Robot::step`].
//! - [`path`], [`profile`], [`trajectory`]: polyline paths with projection and curvature,
//!   speed profiles within a robot's limits, and timed references `x_r(t)` (circle,
//!   figure-eight, cubic Hermite splines, profiled paths).
//! - [`control`]: the point-offset trajectory tracker (`u = M⁻¹(ẋ_r − K·e)`), pure pursuit,
//!   Stanley and a Frenet-frame path law, and the path follower that ties them to a path.
//! - [`sensor`]: a 2-D lidar with seeded noise and dropout, and the ideal neighbour sensor;
//!   [`rng`]: the keyed random stream behind both and behind planners.
//! - [`planner`]: the [`planner::Observation`] and [`planner::Planner`] interface for local
//!   planners, the [`planner::Idle`] and [`planner::GoToGoal`] baselines, and the classic
//!   local planners side by side (potential field, VFH, VFH+, DWA, the ego-kinematic
//!   space, VO, RVO, HRVO, ORCA, Bug1, Bug2, the elastic band), each constructible by name
//!   from a [`planner::PlannerDesc`];
//! - [`compare`]: seeded episodes of a setting (CrowdNav's protocols and others), run in
//!   parallel for each planner, and the table of their metrics.
//!
//! Units: metres, seconds, radians; angles counter-clockwise, headings from +x. Robot
//! state is in double precision; agents and obstacles come from Throng's core in single
//! precision. Everything is deterministic: no clock, no global random state; the random
//! streams are keyed by `(scene seed, purpose, robot, step)`.

#![warn(missing_docs)]

pub mod command;
pub mod compare;
pub mod control;
pub mod error;
pub mod math;
pub mod model;
pub mod path;
pub mod planner;
pub mod pose;
pub mod profile;
pub mod rng;
pub mod robot;
pub mod sensor;
pub mod trajectory;

pub use command::Command;
pub use error::{CommandError, ControlError, ParamError, PathError};
pub use model::{Actuation, Bicycle, DiffDrive, Holonomic, Model, Unicycle};
pub use pose::Pose;
pub use robot::{Footprint, Robot, RobotDesc};
