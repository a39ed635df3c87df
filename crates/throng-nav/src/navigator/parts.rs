//! A navigator taken apart and put together again, for its snapshots
//! (`crate::snapshot`), and the check that a restored plan could be an agent's.

use super::{Guidance, NavConfig, Navigator, PlanState};
use throng_core::{AgentHandle, AgentMap};

/// A navigator's state, borrowed for a snapshot.
pub(crate) struct NavParts<'a> {
    pub config: &'a NavConfig,
    pub states: &'a AgentMap<PlanState>,
    pub stalled_total: usize,
    pub over_budget_total: usize,
    pub planned: &'a [AgentHandle],
    pub guidance: &'a Guidance,
}

impl Navigator {
    /// The settings, plans, figures and guidance, for a snapshot.
    pub(crate) fn parts(&self) -> NavParts<'_> {
        NavParts {
            config: &self.config,
            states: &self.states,
            stalled_total: self.stalled_total,
            over_budget_total: self.over_budget_total,
            planned: &self.planned,
            guidance: &self.guidance,
        }
    }

    /// The navigator of a snapshot's parts.
    pub(crate) fn from_parts(
        config: NavConfig,
        states: AgentMap<PlanState>,
        (stalled_total, over_budget_total): (usize, usize),
        planned: Vec<AgentHandle>,
        guidance: Guidance,
    ) -> Self {
        Navigator {
            states,
            gone: Vec::new(),
            planned,
            config,
            guidance,
            stalled_total,
            over_budget_total,
        }
    }
}

impl PlanState {
    /// Why this state could not be an agent's, if it could not.
    pub(crate) fn check(&self) -> Result<(), String> {
        let plan = &self.plan;
        for (k, goal) in plan.goals.iter().enumerate() {
            let (lo, hi) = goal.bounds();
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(format!("goal {k} is not finite"));
            }
        }
        if self.current > plan.goals.len() || (self.current == plan.goals.len() && self.current > 0)
        {
            return Err(format!(
                "current goal {} of {}",
                self.current,
                plan.goals.len()
            ));
        }
        let speed_ok = plan.pref_speed.is_finite() && plan.pref_speed >= 0.0;
        let radius_ok = plan.goal_radius.is_finite() && plan.goal_radius >= 0.0;
        if !(speed_ok && radius_ok) {
            return Err("pref_speed and goal_radius must be finite and not negative".into());
        }
        Ok(())
    }
}
