//! Throng's global guidance: where each agent is going and which way it should walk.
//!
//! ORCA (in `throng-core`) is local: it avoids collisions but walks straight at whatever
//! preferred velocity it is given. This crate sets those preferred velocities: straight at
//! a goal ([`Navigation::Direct`]), along a roadmap around obstacles, or down a flow field,
//! and tracks goal sequences and arrivals.
//!
//! ```
//! use throng_nav::{direct_velocity, Goal};
//! use throng_core::glam::Vec2;
//!
//! let goal = Goal::Point(Vec2::new(10.0, 0.0));
//! let v = direct_velocity(Vec2::ZERO, goal.target(), 1.0);
//! assert_eq!(v, Vec2::new(1.0, 0.0));
//! assert!(goal.reached(Vec2::new(9.0, 0.0), 1.5));
//! ```

#![warn(missing_docs)]

pub mod config;
pub mod flow_field;
pub mod goal;
mod guidance;
pub mod navigator;
pub mod roadmap;
pub mod stall;
pub mod visibility;

pub use config::NavConfig;
pub use flow_field::{FlowField, FlowFieldConfig, FlowGrid};
pub use goal::{direct_velocity, Goal, Navigation, OnArrival};
pub use navigator::{AgentPlan, NavEvents, Navigator};
pub use roadmap::{Roadmap, RoadmapConfig, RoadmapField};
pub use stall::{StallConfig, StallTracker};
pub use visibility::EdgeIndex;
