//! What two agents decide between them, in every stage that treats them as a pair: how
//! they share the avoidance (the half-planes, the contact lines, the overlap separation),
//! and which way they part when their centres coincide.

use crate::math::normalize;
use glam::Vec2;

/// The share of the avoidance an agent of priority `mine` takes on against one of priority
/// `theirs`: `theirs / (mine + theirs)`, one half between equals (RVO2's reciprocity).
#[inline(always)]
pub fn responsibility(mine: f32, theirs: f32) -> f32 {
    if mine == theirs {
        // Between equals, without a division (`p / (p + p)` is one half anyway).
        return 0.5;
    }
    let total = mine + theirs;
    if total > 0.0 {
        theirs / total
    } else {
        0.5
    }
}

/// The unit direction in which the agent should move, relative to the other, to separate
/// two discs whose centres are `relative_position` apart (the other minus the agent): away
/// from the other, however small the distance; for exactly coincident centres, along x, the
/// agent with the smaller insertion `order` going left. Deterministic, never NaN.
pub fn separating_direction(relative_position: Vec2, order: u32, other_order: u32) -> Vec2 {
    let away = normalize(-relative_position);
    if away != Vec2::ZERO {
        away
    } else if order < other_order {
        Vec2::new(-1.0, 0.0)
    } else {
        Vec2::new(1.0, 0.0)
    }
}
