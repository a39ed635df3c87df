//! Why a run could not go on.

use glam::Vec2;
use std::fmt;
use std::io;
use throng_core::AgentError;

/// Why a run could not go on.
#[derive(Debug)]
pub enum RunError {
    /// Writing a recorded state to an output failed.
    Io(io::Error),
    /// Putting the output files in place at the end of the run failed.
    Commit(io::Error),
    /// The thread pool could not be built.
    Threads(String),
    /// A spawner's agent was refused by the world.
    Spawn(AgentError),
    /// The world produced a position or velocity that is not a finite number.
    NonFinite {
        /// The agent's id (the lowest, if several).
        id: u32,
        /// The state in which it was found (0 = initial).
        step: u64,
        /// `"position"` or `"velocity"`.
        quantity: &'static str,
        /// The value, m or m/s.
        value: Vec2,
    },
    /// The run's cancellation hook asked it to stop ([`crate::Simulation::cancel_when`]): it
    /// stopped between two steps, deleted its unfinished files and left its output folder as
    /// it was.
    Cancelled {
        /// The state the run had reached (world steps taken).
        step: u64,
    },
    /// An earlier error ended the run; it cannot go on.
    Halted,
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::Io(e) => write!(f, "writing outputs failed: {e}"),
            RunError::Commit(e) => write!(f, "putting the output files in place failed: {e}"),
            RunError::Threads(e) => write!(f, "cannot start the thread pool: {e}"),
            RunError::Spawn(e) => write!(f, "a spawner's agent was refused: {e}"),
            RunError::NonFinite {
                id,
                step,
                quantity,
                value,
            } => write!(
                f,
                "agent {id} has a {quantity} that is not a finite number, [{}, {}], at step \
                 {step}",
                value.x, value.y
            ),
            RunError::Cancelled { step } => write!(
                f,
                "the run was cancelled at step {step}; no output was written"
            ),
            RunError::Halted => f.write_str("the run was ended by an earlier error"),
        }
    }
}

impl std::error::Error for RunError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            RunError::Io(e) | RunError::Commit(e) => Some(e),
            RunError::Spawn(e) => Some(e),
            _ => None,
        }
    }
}

impl From<io::Error> for RunError {
    fn from(e: io::Error) -> Self {
        RunError::Io(e)
    }
}
