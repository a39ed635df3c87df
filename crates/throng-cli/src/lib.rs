//! The `throng` command line: run a scene file and find out what happened.
//!
//! `throng run SCENE` loads a scene (TOML, JSON, or a SteerSuite test case; see
//! `throng-scene`), steps its world until everyone has arrived or a step limit is reached,
//! measures the run and writes `summary.json`, `trajectories.csv` and, on request, a
//! JuPedSim/PedPy `trajectories.sqlite`, a `trajectories.svg` and a viewer page (all of it
//! `throng-sim`'s work).
//! `throng validate SCENE` only checks a scene; `throng bench` times the world step
//! ([`mod@bench`], on the scenes of `throng_sim::bench_scenes`).
//!
//! Everything but the arguments, the progress bar and the terminal output lives in
//! `throng-sim` (the run loop, spawners, metrics and files) and `throng-scene` (the scene
//! files): this crate is the command around them.
//!
//! Modules: [`cli`] (arguments and commands), [`progress`] (the progress bar),
//! [`mod@bench`] (`throng bench`), [`error`] (exit codes), [`signals`] (Ctrl-C).

#![warn(missing_docs)]

/// Prints a line on stdout, ignoring a closed pipe (`throng run … | head` must not panic:
/// the files are written by then, and nobody is left to read the rest).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

pub mod bench;
pub mod cli;
pub mod error;
pub mod progress;
pub mod signals;
