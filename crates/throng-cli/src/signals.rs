//! Ctrl-C and termination during `throng run`.
//!
//! While a run goes on, `SIGINT` (Ctrl-C), `SIGTERM` and `SIGHUP` no longer kill the process:
//! they set a flag, which the run checks between two steps
//! ([`throng_sim::Simulation::cancel_when`]). The run then stops, deletes its unfinished
//! files, leaves the output folder as it was, and the command exits with 128 + the signal's
//! number (130 for `SIGINT`, 143 for `SIGTERM`, 129 for `SIGHUP`), as a shell expects of a
//! program ended by a signal. A second signal of the same kind ends the process at once,
//! with the same code, for a step that takes too long; what it leaves behind (a staging
//! folder) is removed by the next run into the same folder.

#[cfg(unix)]
use signal_hook::consts::signal::SIGHUP;
use signal_hook::consts::signal::{SIGINT, SIGTERM};
use signal_hook::SigId;
use std::io;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

/// The signals handled, with their names.
#[cfg(unix)]
const HANDLED: [(i32, &str); 3] = [(SIGINT, "SIGINT"), (SIGTERM, "SIGTERM"), (SIGHUP, "SIGHUP")];
/// The signals handled, with their names.
#[cfg(not(unix))]
const HANDLED: [(i32, &str); 2] = [(SIGINT, "SIGINT"), (SIGTERM, "SIGTERM")];

/// The handlers of `SIGINT`, `SIGTERM` and `SIGHUP`, removed again when dropped.
#[derive(Debug)]
pub struct Signals {
    received: Arc<AtomicUsize>,
    ids: Vec<SigId>,
}

impl Signals {
    /// Installs the handlers.
    ///
    /// # Errors
    ///
    /// A handler cannot be installed.
    pub fn install() -> io::Result<Self> {
        let received = Arc::new(AtomicUsize::new(0));
        let mut signals = Signals {
            received: Arc::clone(&received),
            ids: Vec::new(),
        };
        for (signal, _) in HANDLED {
            let again = Arc::new(AtomicBool::new(false));
            // Registered first, so it runs first: on the second signal `again` is already
            // set, and the process ends at once.
            let code = 128 + signal;
            signals
                .ids
                .push(signal_hook::flag::register_conditional_shutdown(
                    signal,
                    code,
                    Arc::clone(&again),
                )?);
            signals
                .ids
                .push(signal_hook::flag::register(signal, again)?);
            signals.ids.push(signal_hook::flag::register_usize(
                signal,
                Arc::clone(&received),
                signal as usize,
            )?);
        }
        Ok(signals)
    }

    /// The flag the handlers set: 0, or the number of the last signal received.
    pub fn flag(&self) -> Arc<AtomicUsize> {
        Arc::clone(&self.received)
    }

    /// The last signal received, if any.
    pub fn received(&self) -> Option<i32> {
        match self.received.load(Ordering::SeqCst) {
            0 => None,
            s => i32::try_from(s).ok(),
        }
    }
}

impl Drop for Signals {
    fn drop(&mut self) {
        for id in self.ids.drain(..) {
            signal_hook::low_level::unregister(id);
        }
    }
}

/// `SIGINT`, `SIGTERM`, `SIGHUP`, or `signal N`.
pub fn name(signal: i32) -> String {
    HANDLED
        .iter()
        .find(|(s, _)| *s == signal)
        .map_or_else(|| format!("signal {signal}"), |(_, n)| (*n).to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signal_names() {
        assert_eq!(name(SIGINT), "SIGINT");
        assert_eq!(name(SIGTERM), "SIGTERM");
        #[cfg(unix)]
        assert_eq!(name(SIGHUP), "SIGHUP");
        assert_eq!(name(99), "signal 99");
    }
}
