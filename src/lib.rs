//! Throng: multi-agent crowd navigation.
//!
//! This facade re-exports the member crates: [`core`] is the engine (agents in columns,
//! the parallel, deterministic ORCA step).
//!
//! ```
//! use throng::core::{glam::Vec2, World};
//!
//! let mut world = World::default();
//! let a = world.add_agent(Vec2::ZERO)?;
//! world.set_pref_velocity(a, Vec2::X)?;
//! world.step();
//! assert!(world.position(a)?.x > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub use throng_core as core;
pub use throng_core::{glam, AgentHandle, AgentParams, ObstacleKind, StepParams, World};
