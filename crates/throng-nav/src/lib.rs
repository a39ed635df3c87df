//! Throng's global guidance: where each agent is going and which way it should walk.
//!
//! ORCA (in `throng-core`) is local: it avoids collisions but walks straight at whatever
//! preferred velocity it is given, so an agent behind a concave wall pushes into it for
//! ever. This crate sets those preferred velocities, per agent, in one of three ways
//! ([`Navigation`]):
//!
//! - **direct**: straight at the goal, exactly as RVO2's examples ([`direct_velocity`]);
//! - **roadmap**: along shortest paths of a visibility graph over the obstacles' corners,
//!   inflated by the agent radius, steering at the farthest waypoint in sight
//!   ([`roadmap`]);
//! - **flow field**: down a grid distance field to the goal, computed once per goal and
//!   shared by every agent heading there ([`flow_field`]).
//!
//! A [`Navigator`] holds each agent's [`AgentPlan`] (a goal sequence, what to do on
//! arrival), builds roadmaps and flow fields from the world's obstacles on first use, and
//! reports arrivals, removals and stalls ([`stall`]) in [`NavEvents`].
//!
//! An agent behind a wall, with a roadmap:
//!
//! ```
//! use throng_core::{glam::Vec2, ObstacleKind, StepParams, World};
//! use throng_nav::{AgentPlan, NavEvents, Navigation, Navigator};
//!
//! let mut world = World::new(StepParams { time_step: 0.1, ..Default::default() })?;
//! let agent = world.add_agent(Vec2::new(0.0, 0.0))?;
//! // A wall across the way, counter-clockwise.
//! world.add_obstacle(
//!     &[Vec2::new(5.0, -6.0), Vec2::new(6.0, -6.0), Vec2::new(6.0, 6.0), Vec2::new(5.0, 6.0)],
//!     ObstacleKind::Solid,
//! )?;
//! let mut plan = AgentPlan::to_point(Vec2::new(12.0, 0.0), 1.5, 0.5);
//! plan.navigation = Navigation::Roadmap;
//! let mut navigator = Navigator::new();
//! navigator.set_plan(agent, plan);
//! let mut events = NavEvents::default();
//! while !navigator.finished(agent) && world.time() < 60.0 {
//!     navigator.update(&mut world, &mut events);
//!     world.step();
//! }
//! assert_eq!(events.finished, [agent]);
//! assert!(events.stalled.is_empty());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Layout: [`goal`] (goals, arrival, modes), [`navigator`] (plans and the update),
//! [`config`] (settings), [`roadmap`], [`flow_field`] and [`stall`]. Line of sight is the
//! core's [`ObstacleSet::segment_clear`](throng_core::ObstacleSet::segment_clear),
//! on the obstacles' own spatial index.

#![warn(missing_docs)]

mod build;
pub mod config;
pub mod flow_field;
pub mod goal;
mod guidance;
pub mod navigator;
pub mod roadmap;
#[cfg(feature = "serde")]
mod snapshot;
pub mod stall;

pub use config::NavConfig;
pub use flow_field::{FlowField, FlowFieldConfig, FlowGeometry, FlowGrid};
pub use goal::{direct_velocity, Goal, Navigation, OnArrival};
pub use guidance::OverBudget;
pub use navigator::{AgentPlan, NavEvents, Navigator};
pub use roadmap::{
    Followed, Roadmap, RoadmapConfig, RoadmapField, Sight, Waypoint, WaypointQuery,
    WaypointScratch, TO_GOAL,
};
#[cfg(feature = "serde")]
pub use snapshot::{NavigatorSnapshot, RestoreError};
pub use stall::{StallConfig, StallTracker};
