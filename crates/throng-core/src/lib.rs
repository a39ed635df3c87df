//! Throng's engine: a crowd of disc-shaped agents kept in structure-of-arrays columns and
//! advanced by Optimal Reciprocal Collision Avoidance (ORCA, van den Berg et al.,
//! "Reciprocal n-body collision avoidance"), the algorithm of the RVO2 library, solved for
//! every agent in parallel with rayon and with results that do not depend on the number of
//! threads.
//!
//! The smallest program: a world, two agents walking at each other past a pillar.
//!
//! ```
//! use throng_core::{glam::Vec2, ObstacleKind, StepParams, World};
//!
//! let mut world = World::new(StepParams { time_step: 0.25, ..Default::default() })?;
//! let a = world.add_agent(Vec2::new(-20.0, 0.0))?;
//! let b = world.add_agent(Vec2::new(20.0, 0.1))?;
//! // A solid obstacle lists its vertices counter-clockwise.
//! world.add_obstacle(
//!     &[Vec2::new(-1.0, 10.0), Vec2::new(1.0, 10.0), Vec2::new(1.0, 12.0), Vec2::new(-1.0, 12.0)],
//!     ObstacleKind::Solid,
//! )?;
//! for _ in 0..200 {
//!     for (agent, goal) in [(a, Vec2::new(20.0, 0.0)), (b, Vec2::new(-20.0, 0.0))] {
//!         let to_goal = goal - world.position(agent)?;
//!         world.set_pref_velocity(agent, to_goal.clamp_length_max(1.0))?;
//!     }
//!     world.step();
//! }
//! assert!(world.position(a)?.distance(Vec2::new(20.0, 0.0)) < 1.5);
//! assert!(world.position(a)?.distance(world.position(b)?) > 3.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Layout: [`params`] (units and defaults), [`handle`] (generational handles), [`agents`]
//! (the columns), [`obstacles`] (validation, preprocessing, index), [`grid`] (neighbour
//! index, its k-nearest query, fast and plain, and radius queries), [`orca`]
//! (half-planes), [`lp`] (linear programs), [`pipeline`] (the step's stages),
//! [`separation`] (Throng mode's overlap separation) and [`world`] (everything owned
//! together).

#![warn(missing_docs)]

mod agent_map;
pub mod agents;
mod disc_index;
pub mod grid;
pub mod handle;
pub mod lp;
pub mod math;
pub mod obstacles;
pub mod orca;
mod pairs;
pub mod params;
pub mod pipeline;
pub mod separation;
pub mod world;

pub use agent_map::AgentMap;
pub use disc_index::DiscIndex;
pub use glam;
pub use handle::{AgentHandle, NoSuchAgent};
pub use obstacles::{ObstacleError, ObstacleKind, ObstacleSet, ObstacleVertex, RayHit, Winding};
pub use params::{AgentParams, ParamError, StepParams};
pub use world::{AgentError, World};
