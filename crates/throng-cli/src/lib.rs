//! The `throng` command line: run a scene file and find out what happened.
//!
//! `throng run SCENE` loads a scene (TOML, JSON, or a SteerSuite test case; see
//! `throng-scene`), steps its world until everyone has arrived or a step limit is reached,
//! measures the run ([`metrics`]) and writes `summary.json`, `trajectories.csv` and, on
//! request, a JuPedSim/PedPy `trajectories.sqlite` and a `trajectories.svg` ([`output`]).
//! `throng validate SCENE` only checks a scene; `throng bench` times the world step
//! ([`mod@bench`], on the scenes of `throng_sim::bench_scenes`).
//!
//! The same machinery is a library. Run a scene for 20 steps and look at the numbers:
//!
//! ```
//! use std::path::Path;
//! use throng_cli::runner::{RunOptions, Runner};
//!
//! let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/circle.toml");
//! let scene = throng_scene::load(&path)?;
//! let mut runner = Runner::new(scene)?;
//! let options = RunOptions { steps: Some(20), ..RunOptions::default() };
//! let outcome = runner.run(&options, &mut ())?; // `()` records nothing
//! assert_eq!(outcome.summary.steps, 20);
//! assert_eq!(outcome.summary.agents, 250);
//! assert_eq!(outcome.summary.collisions, 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Modules: [`cli`] (arguments and commands), [`runner`] (the run loop), [`spawn`]
//! (spawners), [`metrics`], [`output`] (the files), [`atomic`] (write-then-rename),
//! [`progress`] (the progress bar), [`mod@bench`], [`error`]
//! (exit codes).

#![warn(missing_docs)]

/// Prints a line on stdout, ignoring a closed pipe (`throng run … | head` must not panic:
/// the files are written by then, and nobody is left to read the rest).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

pub mod atomic;
pub mod bench;
pub mod cli;
pub mod error;
pub mod metrics;
pub mod output;
pub mod progress;
pub mod runner;
pub mod spawn;
