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
//! Everything a user needs is at the crate root: [`World`] and its parameters
//! ([`StepParams`], [`AgentParams`], [`limits`]), handles, obstacles, the columns
//! ([`AgentColumns`]), side tables keyed by handle ([`AgentMap`]), a disc index for work
//! outside the step ([`DiscIndex`]), and the few vector helpers the other crates share. The
//! stages of the step ([`rebuild_index`], [`find_neighbors`], [`solve_agent`],
//! [`keep_off_obstacles`], on a [`Grid`]) are public too, for benchmarks and tools that run
//! one stage on its own.
//!
//! Inside, one module per concept: `params` (units and defaults), `handle` (generational
//! handles), `agents` (the columns), `obstacles` (validation, preprocessing, index), `grid`
//! (neighbour index: cells, the fast k-nearest query and its plain reference, radius
//! queries), `orca` (half-planes), `lp` (linear programs), `pairs` (what two agents share),
//! `pipeline` (the step's stages), `separation` (Throng mode's overlap separation) and
//! `world` (everything owned together).

#![warn(missing_docs)]

mod agent_map;
mod agents;
mod disc_index;
mod grid;
mod handle;
mod lp;
mod math;
mod obstacles;
mod orca;
mod pairs;
mod params;
mod pipeline;
mod separation;
#[cfg(feature = "serde")]
mod snapshot;
mod world;

pub use agent_map::AgentMap;
pub use agents::AgentColumns;
pub use disc_index::DiscIndex;
pub use glam;
pub use grid::{AgentNeighbor, Grid, GridEntry, QueryScratch};
pub use handle::{AgentHandle, NoSuchAgent};
pub use math::{abs_sq, det, dot, normalize, scale, segment_distance_f64, segment_meets_box};
pub use obstacles::{
    segment_distance_sq, validate_polygon, DiscContact, NearestObstacle, ObstacleEditError,
    ObstacleError, ObstacleHandle, ObstacleKind, ObstacleSet, ObstacleVertex, RayHit, Winding,
};
pub use params::{limits, AgentParams, ParamError, StepParams};
pub use pipeline::{find_neighbors, keep_off_obstacles, rebuild_index, solve_agent, Scratch};
pub use world::{AgentError, World};
