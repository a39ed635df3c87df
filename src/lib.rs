//! Throng: multi-agent crowd navigation, for games, crowd research and robotics.
//!
//! This facade re-exports the member crates, each under the name of its job:
//!
//! - [`core`]: the engine. Agents in columns, obstacles, the parallel, deterministic ORCA
//!   step ([`World`]).
//! - [`nav`]: getting somewhere. Goals, roadmaps and flow fields round obstacles, and the
//!   [`Navigator`](nav::Navigator) that sets each agent's preferred velocity.
//! - [`scene`] (feature `scene`): scene files in TOML, JSON and SteerSuite XML, validated.
//! - [`sim`] (feature `sim`): running a scene with its spawners, stop rules, metrics and
//!   output files.
//! - [`robot`] (feature `robot`): robots with real kinematics, trajectory following, range
//!   sensors and the classic local planners.
//! - [`map`] and [`explore`] (feature `explore`): occupancy grids and exploration.
//!
//! The features are on by default; an engine-only user depends on `throng` with
//! `default-features = false` and keeps [`core`] and [`nav`]. The [`prelude`] brings the
//! names most programs use.
//!
//! Driving the engine directly:
//!
//! ```
//! use throng::prelude::*;
//!
//! let mut world = World::default();
//! let a = world.add_agent(Vec2::ZERO)?;
//! world.set_pref_velocity(a, Vec2::X)?;
//! world.step();
//! assert!(world.position(a)?.x > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Running a scene file, with its spawners and metrics:
//!
//! ```
//! # #[cfg(feature = "sim")] {
//! # let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/head_on.toml");
//! let scene = throng::scene::load(path)?;
//! let mut sim = throng::sim::Simulation::new(&scene)?;
//! let summary = sim.run()?;
//! assert_eq!(summary.arrived, 2);
//! # }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub use throng_core as core;
pub use throng_core::{glam, AgentHandle, AgentParams, ObstacleKind, StepParams, World};
#[cfg(feature = "explore")]
pub use throng_explore as explore;
#[cfg(feature = "explore")]
pub use throng_map as map;
pub use throng_nav as nav;
#[cfg(feature = "robot")]
pub use throng_robot as robot;
#[cfg(feature = "scene")]
pub use throng_scene as scene;
#[cfg(feature = "sim")]
pub use throng_sim as sim;

/// The names most programs use: the world and its handles, navigation, and (with their
/// features) scenes and simulations.
pub mod prelude {
    pub use throng_core::glam::Vec2;
    pub use throng_core::{
        AgentHandle, AgentMap, AgentParams, ObstacleKind, ObstacleSet, StepParams, World,
    };
    pub use throng_nav::{AgentPlan, Goal, NavConfig, Navigation, Navigator, OnArrival};
    #[cfg(feature = "scene")]
    pub use throng_scene::{Scene, SceneError};
    #[cfg(feature = "sim")]
    pub use throng_sim::{RunError, RunOptions, Simulation, StopReason, Summary};
}
