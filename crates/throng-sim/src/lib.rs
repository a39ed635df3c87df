//! Throng's simulation runs.
//!
//! [`bench_scenes`]: the two standard benchmark worlds, shared by the criterion benchmarks
//! and `throng bench` so that both measure exactly the same thing.

#![warn(missing_docs)]

pub mod bench_scenes;
