//! `summary.json`: what happened in a run, in numbers.

use crate::stop::StopReason;
use serde::Serialize;
use std::io;
use std::path::{Path, PathBuf};

/// The contents of `summary.json`. Every metric is defined in [`crate::metrics`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Scene name.
    pub scene: String,
    /// Agents that took part, spawned ones included.
    pub agents: usize,
    /// Of those, agents that entered through a spawner.
    pub spawned: usize,
    /// World steps taken.
    pub steps: u64,
    /// Simulated time step, s.
    pub time_step: f32,
    /// Simulated time, s (`steps · time_step`).
    pub sim_time: f64,
    /// Why the run ended.
    pub stop_reason: StopReason,
    /// Agents that reached their final goal at least once (agents that left through an exit
    /// included).
    pub arrived: usize,
    /// Whether, in the final state, every remaining agent with a goal was at its final goal
    /// and no spawner had agents left.
    pub all_arrived: bool,
    /// Step by which 50 % of the agents had arrived (`null` if they never did).
    pub arrival_step_50: Option<u64>,
    /// Step by which 90 % of the agents had arrived.
    pub arrival_step_90: Option<u64>,
    /// Step by which every agent had arrived.
    pub arrival_step_100: Option<u64>,
    /// Mean over arrived agents of the time from entering the scene to arriving, s.
    pub mean_time_to_goal: Option<f64>,
    /// Mean over arrived agents of walked distance (until arrival) / straight-line distance
    /// from the start to the final goal (its nearest point for a region goal). It can be a
    /// little below 1, since a point goal counts as reached within its `goal_radius`.
    pub mean_path_length_ratio: Option<f64>,
    /// Minimum over all observed states and pairs of centre distance − sum of radii, m;
    /// negative means overlap (`null` with fewer than two agents).
    pub min_separation: Option<f32>,
    /// Maximum over all observed states and pairs of overlap / sum of radii.
    pub max_penetration_ratio: f32,
    /// The fastest any agent moved over one step, m/s: the longest step between two
    /// consecutive states over the time step, the overlap separation's pushes included.
    pub max_observed_speed: f64,
    /// Collision events: each time a pair started overlapping by more than 1 mm.
    pub collisions: u64,
    /// Agents whose disc ever reached more than 1 mm into an obstacle.
    pub agents_inside_obstacle: usize,
    /// Agents the navigator ever reported as stalled (far from their goal and making too
    /// little progress).
    pub stalled: usize,
    /// The most memory navigation's roadmaps, flow grids and fields held at once, bytes
    /// (within the scene's `nav_memory_mib`, but for the roadmap fallback's small fields).
    pub nav_cache_peak_bytes: usize,
    /// Flow-field agents switched to the roadmap because their field did not fit in the
    /// navigation memory budget.
    pub nav_over_budget: usize,
    /// Agents that left the world through an exit (`on_arrival = "remove"`).
    pub removed: usize,
    /// Exit flow, agents/s: (removed − 1) / (time of the last removal − time of the first);
    /// `null` with fewer than two removals.
    pub flow: Option<f64>,
    /// Wall-clock time of the run loop (navigation, steps, metrics and recording), s.
    pub wall_seconds: f64,
    /// Wall-clock time spent in the world's step alone, s.
    pub step_seconds: f64,
    /// Sum over steps of the number of agents stepped.
    pub agent_steps: u64,
    /// `agent_steps / wall_seconds`.
    pub agent_steps_per_second: f64,
    /// Threads of the pool the world was stepped on.
    pub threads: usize,
    /// Every K-th step was recorded (plus the last).
    pub record_every: u64,
}

impl Summary {
    /// The summary as pretty-printed JSON, with a final newline.
    pub fn to_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).unwrap_or_else(|e| {
            // Serialising plain numbers and strings cannot fail; keep a valid file anyway.
            format!("{{\"error\": {:?}}}", e.to_string())
        });
        text.push('\n');
        text
    }

    /// Writes `summary.json` into `dir`, atomically.
    pub fn write(&self, dir: &Path) -> io::Result<PathBuf> {
        crate::atomic::write_atomic(&dir.join("summary.json"), self.to_json().as_bytes())
    }
}
