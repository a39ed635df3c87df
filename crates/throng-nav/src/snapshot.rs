//! Snapshots of a [`Navigator`] with serde (feature `serde`): every agent's plan and its
//! progress (goal reached, stall window, detour, the roadmap node it follows), the figures,
//! and which roadmaps, flow grids and fields were built. [`Navigator::snapshot`] writes one;
//! [`Navigator::restore`] rebuilds the navigator over the restored world, caches bit for
//! bit, so that navigating on is bitwise what it would have been.
//!
//! Non-finite numbers that mean "never" or "not yet" are written as `null`, so that JSON
//! can carry them.

use crate::config::NavConfig;
use crate::guidance::{Guidance, GuidanceData};
use crate::navigator::{Navigator, PlanState};
use serde::{Deserialize, Serialize};
use throng_core::{AgentHandle, AgentMap, World};

/// A navigator's state, as [`Navigator::snapshot`] writes it and [`Navigator::restore`]
/// reads it.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavigatorSnapshot {
    config: NavConfig,
    states: AgentMap<PlanState>,
    stalled_total: usize,
    over_budget_total: usize,
    /// Agents given a plan since the last update (reported by the next).
    planned: Vec<AgentHandle>,
    guidance: GuidanceData,
}

/// Why [`Navigator::restore`] refused a snapshot: the reason, naming the plan or cache.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RestoreError(pub String);

impl std::fmt::Display for RestoreError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "navigator snapshot refused: {}", self.0)
    }
}

impl std::error::Error for RestoreError {}

impl From<String> for RestoreError {
    fn from(reason: String) -> Self {
        RestoreError(reason)
    }
}

impl Navigator {
    /// Everything that decides how this navigator goes on, for serde.
    pub fn snapshot(&self) -> NavigatorSnapshot {
        let parts = self.parts();
        NavigatorSnapshot {
            config: *parts.config,
            states: parts.states.clone(),
            stalled_total: parts.stalled_total,
            over_budget_total: parts.over_budget_total,
            planned: parts.planned.to_vec(),
            guidance: parts.guidance.data(),
        }
    }

    /// The navigator `snapshot` describes, over `world` (the world restored from the same
    /// moment): its roadmaps, grids and fields are rebuilt from `world`'s obstacles, bit for
    /// bit those it had. Refused, with the reason, if a plan is impossible (a goal that is
    /// not finite, a current goal past the end, a negative speed or radius) or the guidance
    /// names impossible caches.
    pub fn restore(snapshot: NavigatorSnapshot, world: &World) -> Result<Navigator, RestoreError> {
        let NavigatorSnapshot {
            config,
            states,
            stalled_total,
            over_budget_total,
            planned,
            guidance,
        } = snapshot;
        for (handle, state) in states.iter() {
            state
                .check()
                .map_err(|e| format!("the plan of {handle}: {e}"))?;
        }
        let guidance = Guidance::restore(guidance, world, &config)?;
        Ok(Navigator::from_parts(
            config,
            states,
            (stalled_total, over_budget_total),
            planned,
            guidance,
        ))
    }
}

/// `f64` fields whose only non-finite value is −∞ ("never"), written as `null`.
pub(crate) mod never {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        match v.is_finite() {
            true => s.serialize_some(v),
            false => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?
            .filter(|v| v.is_finite())
            .unwrap_or(f64::NEG_INFINITY))
    }
}

/// `f32` fields whose only non-finite value is NaN ("not yet"), written as `null`.
pub(crate) mod unknown {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f32, s: S) -> Result<S::Ok, S::Error> {
        match v.is_finite() {
            true => s.serialize_some(v),
            false => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f32, D::Error> {
        Ok(Option::<f32>::deserialize(d)?
            .filter(|v| v.is_finite())
            .unwrap_or(f32::NAN))
    }
}
