//! The progress bar of `throng run` on stderr: steps, arrivals and agent-steps per second.
//!
//! It is drawn only when asked for (not `--quiet`) and stderr is a terminal, so logs and
//! pipes stay clean.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};
use throng_sim::Progress as RunProgress;

/// A progress bar, or nothing.
#[derive(Debug)]
pub struct Progress {
    bar: Option<ProgressBar>,
    last_message: Instant,
}

impl Progress {
    /// A bar over `steps` steps, when `enabled` and stderr is a terminal.
    pub fn new(enabled: bool, steps: u64, scene: &str) -> Self {
        let bar = (enabled && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::with_draw_target(Some(steps), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template(
                "{prefix} [{elapsed_precise}] {bar:30} step {pos}/{len} {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            bar.set_prefix(scene.to_owned());
            bar
        });
        Progress {
            bar,
            last_message: Instant::now(),
        }
    }

    /// Shows how far the run has come: steps, arrivals and agent-steps per second of stepping.
    pub fn update(&mut self, progress: &RunProgress) {
        let Some(bar) = &self.bar else { return };
        let RunProgress {
            step,
            arrived,
            agents,
            agent_steps,
            step_seconds,
            ..
        } = *progress;
        bar.set_position(step);
        if self.last_message.elapsed() >= Duration::from_millis(100) {
            self.last_message = Instant::now();
            let rate = if step_seconds > 0.0 {
                agent_steps as f64 / step_seconds
            } else {
                0.0
            };
            bar.set_message(format!(
                "arrived {arrived}/{agents}  {} agent-steps/s",
                human_rate(rate)
            ));
        }
    }

    /// Removes the bar from the terminal.
    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

/// `1234567.0` → `"1.23 M"`.
pub fn human_rate(rate: f64) -> String {
    if rate >= 1e9 {
        format!("{:.2} G", rate / 1e9)
    } else if rate >= 1e6 {
        format!("{:.2} M", rate / 1e6)
    } else if rate >= 1e3 {
        format!("{:.1} k", rate / 1e3)
    } else {
        format!("{rate:.0}")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn rates_read_well() {
        assert_eq!(super::human_rate(1_234_567.0), "1.23 M");
        assert_eq!(super::human_rate(5_600.0), "5.6 k");
        assert_eq!(super::human_rate(12.0), "12");
    }
}
