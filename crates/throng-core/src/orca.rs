//! ORCA half-planes: the permitted velocities with respect to obstacles and other agents.
//!
//! Each function returns or appends [`Line`]s whose left side is permitted. The geometry is
//! that of van den Berg et al., "Reciprocal n-body collision avoidance", as implemented by
//! RVO2, with RVO2's order of floating-point operations (see [`crate::math`]).

use crate::math::{abs_sq, det, div, dot, normalize, scale, Line, RVO_EPSILON};
use crate::obstacles::ObstacleVertex;
use crate::pairs::separating_direction;
use glam::Vec2;

/// The state of the agent whose lines are built.
#[derive(Clone, Copy, Debug)]
pub struct AgentState {
    /// Position, m.
    pub position: Vec2,
    /// Current velocity, m/s.
    pub velocity: Vec2,
    /// Radius, m.
    pub radius: f32,
    /// Insertion order (see [`GridEntry::order`](crate::grid::GridEntry::order)): decides
    /// which way two exactly coincident agents part.
    pub order: u32,
}

/// Appends the obstacle lines of an agent, one per obstacle neighbour (`(distance², vertex)`
/// pairs, nearest first) unless that neighbour is already covered by earlier lines.
///
/// The agent takes full responsibility for avoiding obstacles; `inv_time_horizon_obst` is
/// `1 / time_horizon_obst`.
pub fn obstacle_lines(
    agent: &AgentState,
    inv_time_horizon_obst: f32,
    vertices: &[ObstacleVertex],
    neighbors: &[(f32, u32)],
    lines: &mut Vec<Line>,
) {
    let position = agent.position;
    let velocity = agent.velocity;
    let radius = agent.radius;
    let inv_th = inv_time_horizon_obst;
    let radius_sq = radius * radius;

    for &(_, first) in neighbors {
        let mut obstacle1 = &vertices[first as usize];
        let mut obstacle2 = &vertices[obstacle1.next as usize];

        let rel1 = obstacle1.point - position;
        let rel2 = obstacle2.point - position;

        // Is this edge's velocity obstacle already inside the forbidden side of an earlier line?
        let covered = lines.iter().any(|l| {
            det(scale(inv_th, rel1) - l.point, l.direction) - inv_th * radius >= -RVO_EPSILON
                && det(scale(inv_th, rel2) - l.point, l.direction) - inv_th * radius >= -RVO_EPSILON
        });
        if covered {
            continue;
        }

        let dist_sq1 = abs_sq(rel1);
        let dist_sq2 = abs_sq(rel2);
        let obstacle_vector = obstacle2.point - obstacle1.point;
        let s = dot(-rel1, obstacle_vector) / abs_sq(obstacle_vector);
        let dist_sq_line = abs_sq(-rel1 - scale(s, obstacle_vector));

        // Already colliding: a line through the origin with a `1 / time_step`-like cut-off.
        if s < 0.0 && dist_sq1 <= radius_sq {
            // Collision with the left vertex; ignored when it is non-convex.
            if obstacle1.is_convex {
                lines.push(Line {
                    point: Vec2::ZERO,
                    direction: normalize(Vec2::new(-rel1.y, rel1.x)),
                });
            }
            continue;
        }
        if s > 1.0 && dist_sq2 <= radius_sq {
            // Collision with the right vertex; ignored when non-convex, or when the next
            // edge will take care of it.
            if obstacle2.is_convex && det(rel2, obstacle2.unit_dir) >= 0.0 {
                lines.push(Line {
                    point: Vec2::ZERO,
                    direction: normalize(Vec2::new(-rel2.y, rel2.x)),
                });
            }
            continue;
        }
        if (0.0..=1.0).contains(&s) && dist_sq_line <= radius_sq {
            // Collision with the edge itself.
            lines.push(Line {
                point: Vec2::ZERO,
                direction: -obstacle1.unit_dir,
            });
            continue;
        }

        // No collision: the legs of the truncated cone. Seen obliquely, both legs come from
        // one vertex; at a non-convex vertex a leg extends the cut-off line.
        let left_leg_direction;
        let right_leg_direction;
        if s < 0.0 && dist_sq_line <= radius_sq {
            // The left vertex alone defines the velocity obstacle.
            if !obstacle1.is_convex {
                continue;
            }
            obstacle2 = obstacle1;
            let leg1 = (dist_sq1 - radius_sq).sqrt();
            left_leg_direction = left_leg(rel1, leg1, radius, dist_sq1);
            right_leg_direction = right_leg(rel1, leg1, radius, dist_sq1);
        } else if s > 1.0 && dist_sq_line <= radius_sq {
            // The right vertex alone defines the velocity obstacle.
            if !obstacle2.is_convex {
                continue;
            }
            obstacle1 = obstacle2;
            let leg2 = (dist_sq2 - radius_sq).sqrt();
            left_leg_direction = left_leg(rel2, leg2, radius, dist_sq2);
            right_leg_direction = right_leg(rel2, leg2, radius, dist_sq2);
        } else {
            left_leg_direction = if obstacle1.is_convex {
                let leg1 = (dist_sq1 - radius_sq).sqrt();
                left_leg(rel1, leg1, radius, dist_sq1)
            } else {
                -obstacle1.unit_dir
            };
            right_leg_direction = if obstacle2.is_convex {
                let leg2 = (dist_sq2 - radius_sq).sqrt();
                right_leg(rel2, leg2, radius, dist_sq2)
            } else {
                obstacle1.unit_dir
            };
        }

        // A leg may not point into the neighbouring edge at a convex vertex: take that
        // edge's direction instead, and add no line if the velocity projects on it.
        let left_neighbor = &vertices[obstacle1.prev as usize];
        let mut left_leg_direction = left_leg_direction;
        let mut right_leg_direction = right_leg_direction;
        let mut left_foreign = false;
        let mut right_foreign = false;
        if obstacle1.is_convex && det(left_leg_direction, -left_neighbor.unit_dir) >= 0.0 {
            left_leg_direction = -left_neighbor.unit_dir;
            left_foreign = true;
        }
        if obstacle2.is_convex && det(right_leg_direction, obstacle2.unit_dir) <= 0.0 {
            right_leg_direction = obstacle2.unit_dir;
            right_foreign = true;
        }

        let left_cutoff = scale(inv_th, obstacle1.point - position);
        let right_cutoff = scale(inv_th, obstacle2.point - position);
        let cutoff_vec = right_cutoff - left_cutoff;
        let same_vertex = std::ptr::eq(obstacle1, obstacle2);

        let t = if same_vertex {
            0.5
        } else {
            dot(velocity - left_cutoff, cutoff_vec) / abs_sq(cutoff_vec)
        };
        let t_left = dot(velocity - left_cutoff, left_leg_direction);
        let t_right = dot(velocity - right_cutoff, right_leg_direction);

        if (t < 0.0 && t_left < 0.0) || (same_vertex && t_left < 0.0 && t_right < 0.0) {
            // Project on the left cut-off circle.
            let unit_w = normalize(velocity - left_cutoff);
            lines.push(Line {
                direction: Vec2::new(unit_w.y, -unit_w.x),
                point: left_cutoff + scale(radius * inv_th, unit_w),
            });
            continue;
        }
        if t > 1.0 && t_right < 0.0 {
            // Project on the right cut-off circle.
            let unit_w = normalize(velocity - right_cutoff);
            lines.push(Line {
                direction: Vec2::new(unit_w.y, -unit_w.x),
                point: right_cutoff + scale(radius * inv_th, unit_w),
            });
            continue;
        }

        // Project on the left leg, the right leg or the cut-off line, whichever is nearest.
        // Written as RVO2 writes it: a NaN `t` must not count as outside [0, 1].
        #[allow(clippy::manual_range_contains)]
        let outside = t < 0.0 || t > 1.0;
        let dist_sq_cutoff = if outside || same_vertex {
            f32::INFINITY
        } else {
            abs_sq(velocity - (left_cutoff + scale(t, cutoff_vec)))
        };
        let dist_sq_left = if t_left < 0.0 {
            f32::INFINITY
        } else {
            abs_sq(velocity - (left_cutoff + scale(t_left, left_leg_direction)))
        };
        let dist_sq_right = if t_right < 0.0 {
            f32::INFINITY
        } else {
            abs_sq(velocity - (right_cutoff + scale(t_right, right_leg_direction)))
        };

        let (direction, origin) =
            if dist_sq_cutoff <= dist_sq_left && dist_sq_cutoff <= dist_sq_right {
                (-obstacle1.unit_dir, left_cutoff)
            } else if dist_sq_left <= dist_sq_right {
                if left_foreign {
                    continue;
                }
                (left_leg_direction, left_cutoff)
            } else {
                if right_foreign {
                    continue;
                }
                (-right_leg_direction, right_cutoff)
            };
        lines.push(Line {
            direction,
            point: origin + scale(radius * inv_th, Vec2::new(-direction.y, direction.x)),
        });
    }
}

/// Direction of the left tangent from the origin to a disc of `radius` at `rel`.
#[inline(always)]
fn left_leg(rel: Vec2, leg: f32, radius: f32, dist_sq: f32) -> Vec2 {
    div(
        Vec2::new(rel.x * leg - rel.y * radius, rel.x * radius + rel.y * leg),
        dist_sq,
    )
}

/// Direction of the right tangent from the origin to a disc of `radius` at `rel`.
#[inline(always)]
fn right_leg(rel: Vec2, leg: f32, radius: f32, dist_sq: f32) -> Vec2 {
    div(
        Vec2::new(rel.x * leg + rel.y * radius, -rel.x * radius + rel.y * leg),
        dist_sq,
    )
}

/// The other agent of a pair, as seen by the agent whose line is built.
#[derive(Clone, Copy, Debug)]
pub struct OtherAgent {
    /// Position, m.
    pub position: Vec2,
    /// Current velocity, m/s.
    pub velocity: Vec2,
    /// Radius, m.
    pub radius: f32,
    /// Insertion order (see [`AgentState::order`]).
    pub order: u32,
}

/// The ORCA line of `agent` with respect to `other`.
///
/// `responsibility` is the share of the avoidance the agent takes on: RVO2 uses 0.5 (each
/// agent of a pair does half). `inv_time_horizon` is `1 / time_horizon`; `inv_time_step`,
/// `1 / time_step`, is the cut-off used when the two discs already overlap.
#[inline]
pub fn agent_line(
    agent: &AgentState,
    other: &OtherAgent,
    inv_time_horizon: f32,
    inv_time_step: f32,
    responsibility: f32,
) -> Line {
    let relative_position = other.position - agent.position;
    let relative_velocity = agent.velocity - other.velocity;
    let dist_sq = abs_sq(relative_position);
    let combined_radius = agent.radius + other.radius;
    let combined_radius_sq = combined_radius * combined_radius;

    let direction;
    let u;
    if dist_sq > combined_radius_sq {
        // No collision. `w` runs from the cut-off centre to the relative velocity.
        let w = relative_velocity - scale(inv_time_horizon, relative_position);
        let w_length_sq = abs_sq(w);
        let dot_product1 = dot(w, relative_position);
        // (A zero `w` has no direction to project along: the legs take it. RVO2 divides by
        // its length here and gets infinities.)
        if dot_product1 < 0.0
            && dot_product1 * dot_product1 > combined_radius_sq * w_length_sq
            && w_length_sq > 0.0
        {
            // Project on the cut-off circle.
            let w_length = w_length_sq.sqrt();
            let unit_w = div(w, w_length);
            direction = Vec2::new(unit_w.y, -unit_w.x);
            u = scale(combined_radius * inv_time_horizon - w_length, unit_w);
        } else {
            // Project on the legs.
            let leg = (dist_sq - combined_radius_sq).sqrt();
            direction = if det(relative_position, w) > 0.0 {
                left_leg(relative_position, leg, combined_radius, dist_sq)
            } else {
                -right_leg(relative_position, leg, combined_radius, dist_sq)
            };
            let dot_product2 = dot(relative_velocity, direction);
            u = scale(dot_product2, direction) - relative_velocity;
        }
    } else {
        // Collision: project on the cut-off circle of one time step.
        let w = relative_velocity - scale(inv_time_step, relative_position);
        let w_length_sq = abs_sq(w);
        let w_length = w_length_sq.sqrt();
        let unit_w = if w_length_sq > 0.0 {
            div(w, w_length)
        } else {
            // The relative velocity is the cut-off centre itself (coincident agents at the
            // same velocity, or a distance that underflows): RVO2 divides by zero here.
            // Push straight apart instead, or, exactly coincident, along x with the older
            // agent going left, as the separation stage does.
            separating_direction(relative_position, agent.order, other.order)
        };
        direction = Vec2::new(unit_w.y, -unit_w.x);
        u = scale(combined_radius * inv_time_step - w_length, unit_w);
    }
    Line {
        point: agent.velocity + scale(responsibility, u),
        direction,
    }
}
