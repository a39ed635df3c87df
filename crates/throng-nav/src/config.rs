//! [`NavConfig`]: how roadmaps and flow fields are built, and how stalls are handled.

use crate::flow_field::FlowFieldConfig;
use crate::roadmap::RoadmapConfig;
use crate::stall::StallConfig;

/// Settings of a [`Navigator`](crate::Navigator). The defaults suit both RVO2's examples
/// (2 m agents) and pedestrian scenes (0.2–0.4 m agents).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct NavConfig {
    /// How visibility graphs are built.
    pub roadmap: RoadmapConfig,
    /// How flow-field grids are laid out.
    pub flow_field: FlowFieldConfig,
    /// When an agent counts as stalled.
    pub stall: StallConfig,
    /// Whether stalled *direct* agents are helped: they follow the roadmap until they see
    /// their goal again. Default false: direct navigation is RVO2's, and a direct agent
    /// stuck behind a wall is reported (as stalled), not rescued. Roadmap and flow-field
    /// agents are always re-planned when they stall.
    pub help_stalled: bool,
    /// Agents whose radii round up to the same multiple of this share roadmaps and flow
    /// fields, which are inflated by that rounded radius, m. Default 0.05.
    pub radius_quantum: f32,
    /// An agent sees a waypoint or its goal when the segment to it keeps this fraction of
    /// the (rounded) radius from every obstacle edge. A little under 1, so that an agent
    /// ORCA has pressed against a wall still sees along it. Default 0.9.
    pub sight_clearance: f32,
    /// Most heap memory the roadmaps, flow grids and per-goal fields may hold together,
    /// bytes. Default 1 GiB. A flow field costs 12 bytes a cell (a 200 m square at 0.15 m
    /// cells: 21 MB), a roadmap field 8 bytes a node. When a new field would not fit, the
    /// fields not used in the current update are dropped, least recently used first (and
    /// rebuilt, bit for bit the same, if needed again). A flow-field agent whose field
    /// still does not fit follows the roadmap instead, and is reported in
    /// [`NavEvents::over_budget`](crate::NavEvents::over_budget). Roadmap fields needed in
    /// the current update are always kept, so the roadmap fallback can pass the budget by
    /// 8 bytes a node for each distinct goal.
    pub memory_budget: usize,
    /// Whether roadmaps, flow grids and fields are built on worker threads, and how many
    /// navigator updates after the one that needs one it is swapped in (the update waits
    /// for it then if it is not done). Agents waiting for guidance walk straight at their
    /// goals meanwhile (a roadmap or grid first, then its fields: twice the delay). The
    /// delay is counted in updates, never in time, so results do not depend on how fast
    /// the workers are. Default 0: built at once, in the update that
    /// needs it (which then takes as long as the build).
    pub build_delay: u32,
}

impl Default for NavConfig {
    fn default() -> Self {
        NavConfig {
            roadmap: RoadmapConfig::default(),
            flow_field: FlowFieldConfig::default(),
            stall: StallConfig::default(),
            help_stalled: false,
            radius_quantum: 0.05,
            sight_clearance: 0.9,
            memory_budget: 1 << 30,
            build_delay: 0,
        }
    }
}

impl NavConfig {
    /// The radius class of an agent of `radius` (m): its index, and the rounded radius (m)
    /// its roadmap and flow fields are inflated by.
    pub fn radius_class(&self, radius: f32) -> (u32, f32) {
        let q = if self.radius_quantum.is_finite() && self.radius_quantum > 0.0 {
            self.radius_quantum
        } else {
            0.05
        };
        // The small allowance keeps 0.3 / 0.05 = 6.0000005 in class 6.
        let class = ((radius / q) - 1e-3).ceil().max(1.0) as u32;
        (class, class as f32 * q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radius_classes_round_up() {
        let c = NavConfig::default();
        assert_eq!(c.radius_class(0.3).0, 6);
        assert_eq!(c.radius_class(2.0).0, 40);
        let (k, r) = c.radius_class(0.31);
        assert_eq!(k, 7);
        assert!(r >= 0.31);
        assert_eq!(c.radius_class(0.0001).0, 1);
    }
}
