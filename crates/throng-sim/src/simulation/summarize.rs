//! The numbers of `summary.json`, from a stopped run's records and metrics.

use super::{decimal_f64, Simulation, Stopped};
use crate::agents::AgentRecord;
use crate::metrics;
use crate::Summary;

impl Simulation {
    /// The summary of the run, which stopped as `stopped` says.
    pub(super) fn summarize(&self, stopped: Stopped) -> Summary {
        let time_step = self.scene.simulation.time_step;
        let dt = decimal_f64(time_step);
        let agents = self.records.all();
        let total = agents.len();
        let mut arrivals: Vec<u64> = agents.iter().filter_map(|a| a.arrival_step).collect();
        arrivals.sort_unstable();
        let arrived: Vec<&AgentRecord> =
            agents.iter().filter(|a| a.arrival_step.is_some()).collect();
        let mean = |values: &[f64]| {
            (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
        };
        let times: Vec<f64> = arrived
            .iter()
            .filter_map(|a| a.arrival_step.map(|s| (s - a.spawn_step) as f64 * dt))
            .collect();
        let ratios: Vec<f64> = arrived
            .iter()
            .filter_map(|a| {
                let goal = a.goals.last()?;
                let straight = goal.nearest_point(a.start).distance(a.start) as f64;
                metrics::path_length_ratio(a.walked, straight)
            })
            .collect();
        let mut removals: Vec<u64> = agents.iter().filter_map(|a| a.removed_step).collect();
        removals.sort_unstable();
        let flow = match (removals.first(), removals.last()) {
            (Some(&first), Some(&last)) if removals.len() >= 2 && last > first => {
                Some((removals.len() - 1) as f64 / ((last - first) as f64 * dt))
            }
            _ => None,
        };
        let steps = self.step;
        Summary {
            scene: self.scene.name.clone(),
            agents: total,
            spawned: total - self.scene.agents.len().min(total),
            steps,
            time_step,
            sim_time: steps as f64 * dt,
            stop_reason: stopped.reason,
            arrived: arrivals.len(),
            all_arrived: stopped.all_arrived,
            arrival_step_50: metrics::arrival_step_at(&arrivals, total, 0.5),
            arrival_step_90: metrics::arrival_step_at(&arrivals, total, 0.9),
            arrival_step_100: metrics::arrival_step_at(&arrivals, total, 1.0),
            mean_time_to_goal: mean(&times),
            mean_path_length_ratio: mean(&ratios),
            min_separation: self.separation.min_separation(),
            max_penetration_ratio: self.separation.max_penetration_ratio(),
            max_observed_speed: self.fastest,
            collisions: self.separation.collisions(),
            agents_inside_obstacle: agents.iter().filter(|a| a.was_inside_obstacle).count(),
            stalled: agents.iter().filter(|a| a.was_stalled).count(),
            nav_cache_peak_bytes: self.navigator.peak_cache_bytes(),
            nav_over_budget: self.navigator.over_budget_count(),
            removed: removals.len(),
            flow,
            wall_seconds: self.wall_seconds,
            step_seconds: self.step_seconds,
            agent_steps: self.agent_steps,
            agent_steps_per_second: if self.wall_seconds > 0.0 {
                self.agent_steps as f64 / self.wall_seconds
            } else {
                0.0
            },
            threads: self.threads(),
            record_every: self.record_every,
        }
    }
}
