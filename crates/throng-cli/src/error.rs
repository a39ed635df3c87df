//! The command's errors and their exit codes: 2 for bad input, 1 for failures while running,
//! 128 + the signal's number for a run stopped by a signal (130 for Ctrl-C, 143 for
//! `SIGTERM`, 129 for `SIGHUP`).

use std::fmt;

/// Exit code of a successful command.
pub const EXIT_OK: i32 = 0;
/// Exit code when something failed while running (e.g. an output could not be written).
pub const EXIT_FAILURE: i32 = 1;
/// Exit code for bad input: a scene that does not load or validate, or bad arguments.
pub const EXIT_BAD_INPUT: i32 = 2;

/// Why a command failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CliError {
    /// The input is wrong (the message names the file and where).
    Input(String),
    /// Running failed.
    Run(String),
    /// A signal stopped the run (the message says which and what was left).
    Interrupted {
        /// The signal's number.
        signal: i32,
        /// What happened.
        message: String,
    },
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Input(_) => EXIT_BAD_INPUT,
            CliError::Run(_) => EXIT_FAILURE,
            CliError::Interrupted { signal, .. } => 128 + signal,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(m) | CliError::Run(m) | CliError::Interrupted { message: m, .. } => {
                f.write_str(m)
            }
        }
    }
}

impl std::error::Error for CliError {}

impl From<throng_scene::SceneError> for CliError {
    fn from(e: throng_scene::SceneError) -> Self {
        CliError::Input(e.to_string())
    }
}
