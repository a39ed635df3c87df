//! Throng's simulation runs: a scene's world stepped with its spawners until it stops,
//! measured and recorded.
//!
//! Run a scene for 20 steps and look at the numbers:
//!
//! ```
//! use std::path::Path;
//! use throng_sim::runner::{RunOptions, Runner};
//!
//! let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/circle.toml");
//! let scene = throng_scene::load(&path)?;
//! let mut runner = Runner::new(scene)?;
//! let options = RunOptions { steps: Some(20), ..RunOptions::default() };
//! let outcome = runner.run(&options, &mut (), &mut |_| {})?; // `()` records nothing
//! assert_eq!(outcome.summary.steps, 20);
//! assert_eq!(outcome.summary.agents, 250);
//! assert_eq!(outcome.summary.collisions, 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Modules: [`runner`] (the run loop), [`spawn`] (spawners), [`metrics`], [`output`] (the
//! files: CSV, JuPedSim SQLite, SVG, the viewer page, the summary), [`atomic`]
//! (write-then-rename), and [`bench_scenes`] (the two standard benchmark worlds, shared by the
//! criterion benchmarks and `throng bench` so that both measure exactly the same thing).

#![warn(missing_docs)]

pub mod atomic;
pub mod bench_scenes;
pub mod metrics;
pub mod output;
pub mod runner;
pub mod spawn;
