//! How much a run will write, known before it starts.
//!
//! A run records every agent in every recorded state, so its trajectory files grow as
//! *agents × recorded states × bytes per row*. The estimate takes the most a scene can hold:
//! every scene agent and every agent its spawners will release, all of them present in every
//! recorded state up to the step limit (state 0, every K-th, and the last). A run whose agents
//! arrive early, or leave through exits, writes less; one never writes much more. The bytes
//! per row were measured on the shipped scenes:
//!
//! | file | bytes per row | measured |
//! |---|---|---|
//! | `trajectories.csv` | digits of the step and the id, 4 numbers of about 10 characters, 6 separators | 51–54 on `circle` and `dense` |
//! | `trajectories.sqlite` | [`SQLITE_ROW_BYTES`] | 48 |
//! | `trajectories.svg` | at most [`SVG_POINT_BYTES`] (it keeps only the points a path needs) | |
//! | `viewer.html` | at most the page's frame budget, 50 MB, plus a header per agent | |
//!
//! [`SIZE_LIMIT`] is the size past which `throng run` refuses to start without `--force`.

use super::OutputOptions;
use throng_scene::Scene;
use throng_view::Budget;

/// Estimates past this size are refused by `throng run` unless `--force` is given: 20 GiB.
pub const SIZE_LIMIT: u64 = 20 << 30;

/// Characters of one recorded coordinate or velocity component in `trajectories.csv`, on
/// average (Rust's shortest round-trip form of an `f32`: `-12.345678`, `0.0123456`).
pub const CSV_NUMBER_CHARS: u64 = 10;

/// Bytes of one row of `trajectory_data` in `trajectories.sqlite`: two integers and four
/// reals in SQLite's record format, with the b-tree's cell and page overhead.
pub const SQLITE_ROW_BYTES: u64 = 48;

/// Bytes of one point of a path in `trajectories.svg`, at most (`123.456,-78.912 `).
pub const SVG_POINT_BYTES: u64 = 16;

/// Bytes of one agent's entry in `view.json` and in the page's header, about.
pub const VIEW_AGENT_BYTES: u64 = 300;

/// Bytes of the viewer page without its data: its code and styles, about.
pub const PAGE_BYTES: u64 = 200_000;

/// Bytes of `summary.json`, at most.
pub const SUMMARY_BYTES: u64 = 4_096;

/// The estimated size of each file of a run, bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SizeEstimate {
    /// Agents the scene can hold: its own and every one its spawners release.
    pub agents: u64,
    /// States recorded: the initial one, every K-th, and the last.
    pub states: u64,
    /// `trajectories.csv`, bytes.
    pub csv: u64,
    /// `trajectories.sqlite`, bytes.
    pub sqlite: u64,
    /// `trajectories.svg`, bytes (at most).
    pub svg: u64,
    /// `viewer.html` and `view.json`, bytes (at most).
    pub html: u64,
}

impl SizeEstimate {
    /// The estimate for a run of `scene` to step `step_limit`, recording every
    /// `record_every`-th state (0 counts as 1).
    pub fn new(scene: &Scene, step_limit: u64, record_every: u64) -> Self {
        let spawned: u64 = scene.spawners.iter().map(|s| u64::from(s.count)).sum();
        let agents = (scene.agents.len() as u64).saturating_add(spawned);
        let states = recorded_states(step_limit, record_every);
        let rows = agents.saturating_mul(states);
        let csv_row =
            digits(step_limit) + digits(agents.saturating_sub(1)) + 4 * CSV_NUMBER_CHARS + 6;
        let header = super::csv::HEADER.len() as u64 + 1;
        let frames = rows.saturating_mul(8);
        let budget = Budget::DEFAULT.max_embedded_bytes as u64;
        SizeEstimate {
            agents,
            states,
            csv: rows.saturating_mul(csv_row).saturating_add(header),
            sqlite: rows.saturating_mul(SQLITE_ROW_BYTES),
            svg: rows.saturating_mul(SVG_POINT_BYTES),
            html: frames
                .min(budget)
                .saturating_add(agents.saturating_mul(2 * VIEW_AGENT_BYTES))
                .saturating_add(PAGE_BYTES),
        }
    }

    /// Everything a run with `outputs` writes, bytes.
    pub fn total(&self, outputs: OutputOptions) -> u64 {
        let pick = |on: bool, bytes: u64| if on { bytes } else { 0 };
        self.csv
            .saturating_add(SUMMARY_BYTES)
            .saturating_add(pick(outputs.sqlite, self.sqlite))
            .saturating_add(pick(outputs.svg, self.svg))
            .saturating_add(pick(outputs.html, self.html))
    }
}

/// States recorded in a run to `step_limit` recording every `record_every`-th: 0, K, 2K, …
/// and the last.
pub fn recorded_states(step_limit: u64, record_every: u64) -> u64 {
    let k = record_every.max(1);
    let multiples = (step_limit / k).saturating_add(1);
    multiples.saturating_add(u64::from(!step_limit.is_multiple_of(k)))
}

/// Decimal digits of `n`.
fn digits(n: u64) -> u64 {
    u64::from(n.checked_ilog10().unwrap_or(0)) + 1
}

/// `bytes` for a person, in binary units: `512 B`, `3.3 KiB`, `12.0 MiB`, `25.3 GiB`.
pub fn human_bytes(bytes: u64) -> String {
    const UNITS: [&str; 6] = ["KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    if bytes < 1024 {
        return format!("{bytes} B");
    }
    let mut value = bytes as f64;
    let mut unit = "B";
    for u in UNITS {
        if value < 1024.0 {
            break;
        }
        value /= 1024.0;
        unit = u;
    }
    format!("{value:.1} {unit}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recorded_states_count_the_first_every_kth_and_the_last() {
        assert_eq!(recorded_states(23, 5), 6); // 0 5 10 15 20 23
        assert_eq!(recorded_states(20, 5), 5); // 0 5 10 15 20
        assert_eq!(recorded_states(0, 1), 1);
        assert_eq!(recorded_states(10, 0), 11);
        assert_eq!(recorded_states(u64::MAX, 1), u64::MAX);
    }

    #[test]
    fn digits_and_sizes_read_well() {
        assert_eq!(digits(0), 1);
        assert_eq!(digits(9), 1);
        assert_eq!(digits(10), 2);
        assert_eq!(digits(u64::MAX), 20);
        assert_eq!(human_bytes(512), "512 B");
        assert_eq!(human_bytes(3_400), "3.3 KiB");
        assert_eq!(human_bytes(SIZE_LIMIT), "20.0 GiB");
        assert_eq!(human_bytes(u64::MAX), "16.0 EiB");
    }
}
