//! When a run stops: the scene's `stop` rule and the step limit.
//!
//! - With `stop = "all_arrived"` (the default), a run stops in the first state in which
//!   every agent that has a goal is at its final goal right now
//!   ([`Navigator::at_final_goal`]) and no spawner has agents left. The reason is
//!   [`StopReason::AllArrived`] if every agent that took part has arrived, else
//!   [`StopReason::AllSettled`] (some never had a goal to reach).
//! - In any case a run stops when it reaches its step limit: [`RunOptions::steps`] if set
//!   ([`StopReason::StepLimit`]), else the scene's `max_steps` ([`StopReason::MaxSteps`]).
//!
//! The arrival rule is checked first, so a run whose agents all arrive exactly at the
//! limit stops as arrived.
//!
//! [`RunOptions::steps`]: crate::RunOptions::steps

use serde::Serialize;
use throng_core::World;
use throng_nav::Navigator;
use throng_scene::{Scene, Stop};

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// Every agent had arrived at its final goal and no spawner had agents left (the
    /// scene's `stop = "all_arrived"`).
    AllArrived,
    /// Every agent that had a goal was at its final goal and no spawner had agents left,
    /// but some agents never arrived anywhere: they had no goal to go to (for example
    /// SteerSuite agents whose only goals Throng cannot follow). The run stops, as with
    /// `all_arrived`, since nobody has anywhere left to go.
    AllSettled,
    /// The scene's `max_steps` was reached.
    MaxSteps,
    /// The step limit of the run's options was reached (`--steps N` on the command line).
    StepLimit,
}

/// The stop rules of one run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct StopRule {
    /// Whether the run stops once everyone is at their final goal.
    when_arrived: bool,
    /// The last state a run may reach.
    limit: u64,
    /// Why a run that reaches `limit` stops.
    limit_reason: StopReason,
}

impl StopRule {
    /// The rules of `scene` run with a step limit of `steps` (else the scene's `max_steps`).
    pub(crate) fn new(scene: &Scene, steps: Option<u64>) -> Self {
        let (limit, limit_reason) = match steps {
            Some(n) => (n, StopReason::StepLimit),
            None => (scene.simulation.max_steps, StopReason::MaxSteps),
        };
        StopRule {
            when_arrived: scene.simulation.stop == Stop::AllArrived,
            limit,
            limit_reason,
        }
    }

    /// The last state the run may reach.
    pub(crate) fn limit(&self) -> u64 {
        self.limit
    }

    /// Whether the run stops in state `step`, and why. `everyone_here`: every agent with a
    /// goal is at its final goal and no spawner has agents left ([`everyone_here`]);
    /// `everyone_arrived`: every agent that took part has arrived at some point.
    pub(crate) fn check(
        &self,
        step: u64,
        everyone_here: bool,
        everyone_arrived: bool,
    ) -> Option<StopReason> {
        if self.when_arrived && everyone_here {
            // Agents without a goal let a run stop but have not arrived anywhere.
            Some(if everyone_arrived {
                StopReason::AllArrived
            } else {
                StopReason::AllSettled
            })
        } else if step >= self.limit {
            Some(self.limit_reason)
        } else {
            None
        }
    }
}

/// Every agent of `world` that has a goal is at its final goal now, and no spawner has
/// agents left (`spawners_done`).
pub(crate) fn everyone_here(world: &World, navigator: &Navigator, spawners_done: bool) -> bool {
    spawners_done
        && world
            .handles()
            .zip(world.positions())
            .all(|(h, &p)| navigator.current_goal(h).is_none() || navigator.at_final_goal(h, p))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;
    use throng_scene::{parse_str, Format};

    fn rule(stop: &str, steps: Option<u64>) -> StopRule {
        let text = format!("[simulation]\nmax_steps = 100\nstop = \"{stop}\"\n[[agents]]\nposition = [0, 0]\ngoal = [5, 0]\n");
        let scene = parse_str(&text, Format::Toml, Path::new("stop.toml")).unwrap();
        StopRule::new(&scene, steps)
    }

    #[test]
    fn arrival_stops_first_and_tells_arrived_from_settled() {
        let r = rule("all_arrived", None);
        assert_eq!(r.check(3, true, true), Some(StopReason::AllArrived));
        assert_eq!(r.check(3, true, false), Some(StopReason::AllSettled));
        assert_eq!(r.check(3, false, true), None);
        // At the limit, arriving still wins.
        assert_eq!(r.check(100, true, true), Some(StopReason::AllArrived));
        assert_eq!(r.check(100, false, false), Some(StopReason::MaxSteps));
    }

    #[test]
    fn max_steps_runs_to_the_limit_and_a_step_limit_replaces_it() {
        let r = rule("max_steps", None);
        assert_eq!(r.check(99, true, true), None);
        assert_eq!(r.check(100, true, true), Some(StopReason::MaxSteps));
        let r = rule("max_steps", Some(7));
        assert_eq!(r.limit(), 7);
        assert_eq!(r.check(6, false, false), None);
        assert_eq!(r.check(7, false, false), Some(StopReason::StepLimit));
    }
}
