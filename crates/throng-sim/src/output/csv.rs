//! `trajectories.csv`: one row per recorded agent state, `step,id,x,y,vx,vy`.
//!
//! Rows are grouped by step (0 = the initial state, then every K-th step and the last) and
//! sorted by id within a step. Numbers are written in Rust's shortest round-trip form of the
//! `f32` values, so the file is a bit-exact record of the run.

use super::{FrameAgent, FrameSink};
use crate::atomic::AtomicFile;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The CSV header line (without newline).
pub const HEADER: &str = "step,id,x,y,vx,vy";

/// Streams frames into `trajectories.csv` (under a temporary name until [`CsvSink::commit`]).
#[derive(Debug)]
pub struct CsvSink {
    file: AtomicFile,
}

impl CsvSink {
    /// Starts `dir/trajectories.csv`.
    pub fn create(dir: &Path) -> io::Result<Self> {
        let mut file = AtomicFile::create(&dir.join("trajectories.csv"))?;
        writeln!(file, "{HEADER}")?;
        Ok(CsvSink { file })
    }

    /// Puts the complete file in place.
    pub fn commit(self) -> io::Result<PathBuf> {
        self.file.commit()
    }
}

impl FrameSink for CsvSink {
    fn frame(&mut self, step: u64, agents: &[FrameAgent]) -> io::Result<()> {
        for a in agents {
            writeln!(
                self.file,
                "{step},{},{},{},{},{}",
                a.id, a.position.x, a.position.y, a.velocity.x, a.velocity.y
            )?;
        }
        Ok(())
    }
}
