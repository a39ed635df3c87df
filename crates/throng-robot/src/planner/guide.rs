//! Global guidance for the velocity-space planners: RVO2's roadmap rule. The velocity
//! obstacle methods and ORCA avoid collisions but do not plan; among static obstacles their
//! preferred velocity points at the next waypoint of a [`Roadmap`] of the known obstacles
//! (the goal itself when it is in sight) instead of straight at the goal, as in RVO2's
//! Roadmap example.

use super::Observation;
use glam::DVec2;
use throng_nav::{Roadmap, RoadmapField, WaypointQuery};

/// A roadmap and its field towards the current goal, built when first needed and rebuilt
/// when the obstacles (by vertex count), the radius or the goal change.
#[derive(Clone, Debug, Default)]
pub struct RoadmapGuide {
    built: Option<(Roadmap, RoadmapField)>,
    key: (u64, usize, u32, [u64; 2]),
    scratch: throng_nav::WaypointScratch,
}

impl RoadmapGuide {
    /// Where a robot of `radius` (m) should head now (m): the observation's target when
    /// there is no known obstacle, else the roadmap's waypoint towards it (the target
    /// itself when no waypoint is found).
    pub fn target(
        &mut self,
        observation: &Observation<'_>,
        radius: f64,
        margin: f64,
    ) -> Option<DVec2> {
        let goal = observation.target()?;
        let Some(set) = observation.obstacles.filter(|s| !s.is_empty()) else {
            return Some(goal);
        };
        let key = (
            set.revision(),
            set.vertices().len(),
            (radius as f32).to_bits(),
            [goal.x.to_bits(), goal.y.to_bits()],
        );
        if self.built.is_none() || self.key != key {
            let map = Roadmap::build(set, radius as f32, margin as f32);
            let field = map.field(set, goal.as_vec2());
            self.built = Some((map, field));
            self.key = key;
        }
        let (map, field) = self.built.as_ref()?;
        let p = observation.robot.body_center().as_vec2();
        Some(
            map.waypoint(
                field,
                set,
                WaypointQuery {
                    from: p,
                    target: goal.as_vec2(),
                    clearance: radius as f32,
                    avoid: None,
                },
                &mut self.scratch,
            )
            .map_or(goal, |w| w.point.as_dvec2()),
        )
    }
}
