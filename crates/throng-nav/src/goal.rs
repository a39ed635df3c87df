//! Goals, what happens on arrival, and how an agent finds its way.

use throng_core::glam::Vec2;
use throng_core::{abs_sq, normalize, scale};

/// Where an agent is going: a point (reached within the agent's goal radius) or a region
/// (reached on entering it).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "snake_case", deny_unknown_fields)
)]
pub enum Goal {
    /// A point, m.
    Point(Vec2),
    /// A disc: centre and radius, m.
    Circle {
        /// Centre, m.
        center: Vec2,
        /// Radius, m.
        radius: f32,
    },
    /// An axis-aligned rectangle, m.
    Rect {
        /// Lower-left corner, m.
        min: Vec2,
        /// Upper-right corner, m.
        max: Vec2,
    },
}

impl Goal {
    /// The point an agent steers at: the point itself, or the region's centre.
    pub fn target(&self) -> Vec2 {
        match *self {
            Goal::Point(p) => p,
            Goal::Circle { center, .. } => center,
            Goal::Rect { min, max } => scale(0.5, min + max),
        }
    }

    /// The goal's bounding box, (min, max) in m: a point's own, a region's.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        match *self {
            Goal::Point(p) => (p, p),
            Goal::Circle { center, radius } => (center - radius, center + radius),
            Goal::Rect { min, max } => (min, max),
        }
    }

    /// The point of the goal nearest to `p` (`p` itself when inside a region).
    pub fn nearest_point(&self, p: Vec2) -> Vec2 {
        match *self {
            Goal::Point(q) => q,
            Goal::Circle { center, radius } => {
                let d = p - center;
                if abs_sq(d) <= radius * radius {
                    p
                } else {
                    center + scale(radius, normalize(d))
                }
            }
            Goal::Rect { min, max } => p.clamp(min, max),
        }
    }

    /// Whether an agent at `p` has reached the goal: within `goal_radius` of a point
    /// (`|p − goal|² ≤ goal_radius²`, RVO2's examples' test), or inside a region.
    pub fn reached(&self, p: Vec2, goal_radius: f32) -> bool {
        match *self {
            Goal::Point(q) => abs_sq(p - q) <= goal_radius * goal_radius,
            Goal::Circle { center, radius } => abs_sq(p - center) <= radius * radius,
            Goal::Rect { min, max } => p.cmpge(min).all() && p.cmple(max).all(),
        }
    }
}

/// What an agent does on reaching its current goal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum OnArrival {
    /// Stay at the goal (the default). After the last goal of a sequence, stop there.
    #[default]
    Stop,
    /// Move on to the next goal of the sequence, wrapping round after the last (patrol).
    Next,
    /// Leave the world (an exit).
    Remove,
}

/// How an agent's preferred velocity is found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Navigation {
    /// Straight at the goal, as RVO2's examples.
    #[default]
    Direct,
    /// Along shortest paths of a visibility graph over the obstacles' vertices.
    Roadmap,
    /// Down the gradient of a grid distance field to the goal.
    FlowField,
}

/// Preferred velocity straight towards `target` at up to `pref_speed` (m/s), computed as
/// RVO2's examples do: `target − position`, shortened to `pref_speed` when longer.
///
/// With `pref_speed = 1` this is bit for bit RVO2's Circle and Blocks examples.
pub fn direct_velocity(position: Vec2, target: Vec2, pref_speed: f32) -> Vec2 {
    let g = target - position;
    if abs_sq(g) > pref_speed * pref_speed {
        normalize(g) * pref_speed
    } else {
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn direct_velocity_is_clamped_to_pref_speed() {
        let v = direct_velocity(Vec2::ZERO, Vec2::new(10.0, 0.0), 1.3);
        assert!((v - Vec2::new(1.3, 0.0)).length() < 1e-6);
        let v = direct_velocity(Vec2::ZERO, Vec2::new(0.5, 0.0), 1.3);
        assert_eq!(v, Vec2::new(0.5, 0.0));
    }

    #[test]
    fn regions_are_reached_on_entry() {
        let c = Goal::Circle {
            center: Vec2::ZERO,
            radius: 2.0,
        };
        assert!(c.reached(Vec2::new(1.9, 0.0), 0.0));
        assert!(!c.reached(Vec2::new(2.1, 0.0), 0.0));
        let r = Goal::Rect {
            min: Vec2::ZERO,
            max: Vec2::ONE,
        };
        assert!(r.reached(Vec2::new(0.5, 1.0), 0.0));
        assert!(!r.reached(Vec2::new(0.5, 1.1), 0.0));
        assert_eq!(r.nearest_point(Vec2::new(3.0, 0.5)), Vec2::new(1.0, 0.5));
        let p = Goal::Point(Vec2::X);
        assert!(p.reached(Vec2::new(1.0, 1.0), 1.0));
        assert!(!p.reached(Vec2::new(1.0, 1.01), 1.0));
    }
}
