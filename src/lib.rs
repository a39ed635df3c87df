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
//!
//! # Live levels
//!
//! A game's level changes while the crowd walks: doors close, visitors arrive and leave,
//! a player pushes through. `examples/live_level.rs` is such a level (`cargo run --release
//! --example live_level`); its parts, in the order a frame uses them:
//!
//! - **Obstacles are objects.** [`World::add_obstacle`] returns an
//!   [`ObstacleHandle`](core::ObstacleHandle); [`World::set_obstacle_vertices`] moves a
//!   door and [`World::remove_obstacle`] removes it, at the cost of the change (see
//!   BENCHMARKS.md). The navigator sees every change through the obstacles' revision and
//!   rebuilds its roadmaps and fields on its next update; agents re-route.
//! - **Spawning and despawning.** Add agents whenever you like and give each a plan; an
//!   [`OnArrival::Remove`](nav::OnArrival::Remove) plan leaves the world at its goal.
//! - **Agents of the game's size.** [`World::add_agent`] uses the world's defaults,
//!   RVO2's Circle example's (radius 1.5 m, which fits no 2 m door); set your own with
//!   [`World::set_agent_defaults`] first, as the example does (0.3 m).
//! - **A player the crowd gives way to.** An agent with [`AgentParams::locked`] never
//!   yields: it walks its preferred velocity exactly, and everyone else takes all of the
//!   avoidance. A [`kinematic`](AgentParams::kinematic) one stays wherever the game puts it
//!   each frame, with the velocity the game gives it; [`World::set_paused`] stops one where
//!   it stands (avoided as a static agent, its plan kept) until it is let go.
//! - **Events, not polling.** [`Navigator::update`](nav::Navigator::update) fills
//!   [`NavEvents`](nav::NavEvents): goals reached, arrivals, removals, stalls, each with
//!   its step.
//! - **Navigation that keeps up.** The update steers agents in parallel and follows each
//!   agent's path between looks; [`Navigator::prepare`](nav::Navigator::prepare) builds a
//!   level's guidance before play, and [`Navigator::path`](nav::Navigator::path) gives an
//!   agent's path for debug drawing.
//! - **Save and load** (feature `serde`, on by default). A [`World`] serializes with serde,
//!   and so does a [`Navigator::snapshot`](nav::Navigator::snapshot); restoring both and
//!   going on is bitwise the run that never stopped.
//!
//! ```
//! use throng::core::{ObstacleKind, StepParams};
//! use throng::nav::{AgentPlan, Goal, NavEvents, Navigation, Navigator, OnArrival};
//! use throng::prelude::*;
//!
//! let mut world = World::new(StepParams { time_step: 0.1, ..StepParams::default() })?;
//! let square = |x: f32| [
//!     Vec2::new(x, -1.0), Vec2::new(x + 1.0, -1.0), Vec2::new(x + 1.0, 1.0), Vec2::new(x, 1.0),
//! ];
//! let door = world.add_obstacle(&square(4.0), ObstacleKind::Solid)?;
//! let mut nav = Navigator::new();
//! let visitor = world.add_agent(Vec2::ZERO)?;
//! let mut plan = AgentPlan::to_point(Vec2::new(10.0, 0.0), 1.3, 0.5);
//! plan.navigation = Navigation::Roadmap;
//! plan.on_arrival = OnArrival::Remove;
//! nav.set_plan(visitor, plan);
//! let player = world.add_agent_with(
//!     Vec2::new(8.0, -3.0),
//!     &AgentParams { locked: true, ..*world.agent_defaults() },
//! )?;
//! let mut events = NavEvents::default();
//! let mut saved = None;
//! for frame in 0..400 {
//!     if frame == 50 {
//!         world.set_obstacle_vertices(door, &square(6.0))?; // the door moves
//!     }
//!     if frame == 100 {
//!         saved = Some((serde_json::to_string(&world)?, serde_json::to_string(&nav.snapshot())?));
//!     }
//!     world.set_pref_velocity(player, Vec2::new(0.0, 0.5))?;
//!     events.clear();
//!     nav.update(&mut world, &mut events);
//!     if events.removed.contains(&visitor) {
//!         break; // it reached the goal and left
//!     }
//!     world.step();
//! }
//! assert!(!world.contains(visitor));
//! let (w, n) = saved.unwrap();
//! let restored: World = serde_json::from_str(&w)?;
//! let _nav = Navigator::restore(serde_json::from_str(&n)?, &restored)?;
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
    pub use throng_core::ObstacleHandle;
    pub use throng_core::{
        AgentHandle, AgentMap, AgentParams, ObstacleKind, ObstacleSet, StepParams, World,
    };
    pub use throng_nav::{AgentPlan, Goal, NavConfig, NavEvents, Navigation, Navigator, OnArrival};
    #[cfg(feature = "scene")]
    pub use throng_scene::{Scene, SceneError};
    #[cfg(feature = "sim")]
    pub use throng_sim::{RunError, RunOptions, Simulation, StopReason, Summary};
}
