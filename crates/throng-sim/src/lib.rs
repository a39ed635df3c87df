//! Throng's simulation runs: a scene's world stepped with its spawners until it stops,
//! measured and recorded.
//!
//! A [`Simulation`] owns everything a run needs: the world, the navigator, the spawners, the
//! metrics and, if asked, the files it writes. Load a scene, run it, read the numbers:
//!
//! ```
//! use std::path::Path;
//! use throng_sim::{Simulation, StopReason};
//!
//! let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/head_on.toml");
//! let scene = throng_scene::load(path)?;
//! let mut sim = Simulation::new(&scene)?;
//! let summary = sim.run()?;
//! assert_eq!(summary.stop_reason, StopReason::AllArrived);
//! assert_eq!(summary.arrived, 2);
//! assert_eq!(summary.collisions, 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! With [`Simulation::record_to`] the run also writes its files into a directory
//! (`trajectories.csv`, and on request JuPedSim's SQLite trajectories, an SVG picture and a
//! viewer page; `summary.json` last), published as one set when the run stops; with
//! [`Simulation::step`] it goes one step at a time, and [`Simulation::cancel_when`] stops it
//! between two steps, leaving the folder as it was.
//!
//! Modules: [`simulation`] (the run loop), [`spawn`] (spawners), [`stop`] (when a run
//! stops), [`metrics`] (what a run measures), [`output`] (the files, published as a
//! set, and their estimated size), [`atomic`] (write-then-rename), and [`bench_scenes`] (the two standard benchmark worlds, shared by
//! the criterion benchmarks and `throng bench` so that both measure exactly the same thing).

#![warn(missing_docs)]

mod agents;
pub mod atomic;
pub mod bench_scenes;
mod error;
pub mod metrics;
pub mod output;
pub mod simulation;
pub mod spawn;
pub mod stop;

pub use agents::AgentRecord;
pub use error::RunError;
pub use output::publish::OutputError;
pub use output::summary::Summary;
pub use output::{FrameAgent, FrameSink, OutputOptions};
pub use simulation::{Progress, RunOptions, Simulation};
pub use stop::StopReason;
