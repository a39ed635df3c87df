//! Line of sight among static obstacles.
//!
//! [`EdgeIndex`] puts every obstacle edge into a parry2d bounding volume hierarchy, so that
//! "does the segment `a–b` pass within `clearance` of an edge?" visits only the edges whose
//! boxes the (widened) segment crosses instead of every edge of the scene. The roadmap uses
//! it to connect its nodes and to find the waypoints an agent can see; the flow field uses it
//! for its shortcut straight at a visible goal.

use parry2d::bounding_volume::Aabb;
use parry2d::partitioning::{Bvh, BvhBuildStrategy};
use std::fmt;
use throng_core::glam::Vec2;
use throng_core::math::det;
use throng_core::obstacles::{segment_distance_sq, ObstacleSet};

/// The edges of an [`ObstacleSet`] in a bounding volume hierarchy.
#[derive(Clone)]
pub struct EdgeIndex {
    /// Edge `i` runs from `segments[i].0` to `segments[i].1` (m).
    segments: Vec<(Vec2, Vec2)>,
    bvh: Bvh,
}

impl fmt::Debug for EdgeIndex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("EdgeIndex")
            .field("edges", &self.segments.len())
            .finish()
    }
}

impl EdgeIndex {
    /// Indexes every edge of `obstacles` (edge `i` leaves vertex `i`).
    pub fn new(obstacles: &ObstacleSet) -> Self {
        let vertices = obstacles.vertices();
        let segments: Vec<(Vec2, Vec2)> = vertices
            .iter()
            .map(|v| (v.point, vertices[v.next as usize].point))
            .collect();
        let leaves: Vec<Aabb> = segments
            .iter()
            .map(|&(a, b)| Aabb::new(a.min(b), a.max(b)))
            .collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves);
        EdgeIndex { segments, bvh }
    }

    /// Number of edges.
    pub fn len(&self) -> usize {
        self.segments.len()
    }

    /// Whether there are no edges.
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// The edges, as (start, end) in m.
    pub fn segments(&self) -> &[(Vec2, Vec2)] {
        &self.segments
    }

    /// Whether the segment `a–b` keeps at least `clearance` (m) from every edge: no edge
    /// crosses it and none comes nearer than `clearance`. With `clearance = 0` this is plain
    /// line of sight (an edge that only touches the segment does not block it).
    pub fn segment_clear(&self, a: Vec2, b: Vec2, clearance: f32) -> bool {
        if self.segments.is_empty() {
            return true;
        }
        let c = clearance.max(0.0);
        let c_sq = c * c;
        let pad = Vec2::splat(c);
        let mut candidates = self
            .bvh
            .leaves(|node| segment_meets_box(a, b, node.mins() - pad, node.maxs() + pad));
        !candidates.any(|leaf| {
            let (p, q) = self.segments[leaf as usize];
            if segments_cross(a, b, p, q) {
                return true;
            }
            c > 0.0 && segment_segment_distance_sq(a, b, p, q) < c_sq
        })
    }

    /// Distance from `p` to the nearest edge, m, or `max` when every edge is farther than
    /// `max` (m).
    pub fn distance_to_edges(&self, p: Vec2, max: f32) -> f32 {
        if self.segments.is_empty() {
            return max;
        }
        let query = Aabb::new(p - Vec2::splat(max), p + Vec2::splat(max));
        let mut best = max * max;
        for leaf in self.bvh.intersect_aabb(&query) {
            let (a, b) = self.segments[leaf as usize];
            best = best.min(segment_distance_sq(p, a, b));
        }
        best.sqrt()
    }
}

/// Whether the segment `a–b` meets the box `[lo, hi]` (slab test).
fn segment_meets_box(a: Vec2, b: Vec2, lo: Vec2, hi: Vec2) -> bool {
    let d = b - a;
    let mut t0 = 0.0f32;
    let mut t1 = 1.0f32;
    for (o, dd, l, h) in [(a.x, d.x, lo.x, hi.x), (a.y, d.y, lo.y, hi.y)] {
        if dd == 0.0 {
            if o < l || o > h {
                return false;
            }
        } else {
            let inv = 1.0 / dd;
            let (mut ta, mut tb) = ((l - o) * inv, (h - o) * inv);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Whether segments `a–b` and `p–q` cross properly (each strictly separates the other's
/// endpoints).
fn segments_cross(a: Vec2, b: Vec2, p: Vec2, q: Vec2) -> bool {
    let d1 = det(q - p, a - p);
    let d2 = det(q - p, b - p);
    let d3 = det(b - a, p - a);
    let d4 = det(b - a, q - a);
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// Squared distance between two segments that do not cross.
fn segment_segment_distance_sq(a: Vec2, b: Vec2, p: Vec2, q: Vec2) -> f32 {
    segment_distance_sq(a, p, q)
        .min(segment_distance_sq(b, p, q))
        .min(segment_distance_sq(p, a, b))
        .min(segment_distance_sq(q, a, b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use throng_core::ObstacleKind;

    fn unit_square() -> ObstacleSet {
        let mut set = ObstacleSet::new();
        set.add(
            &[
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(1.0, 1.0),
                Vec2::new(0.0, 1.0),
            ],
            ObstacleKind::Solid,
        )
        .unwrap();
        set
    }

    #[test]
    fn walls_block_and_clearance_widens_them() {
        let index = EdgeIndex::new(&unit_square());
        assert_eq!(index.len(), 4);
        assert!(!index.segment_clear(Vec2::new(-1.0, 0.5), Vec2::new(2.0, 0.5), 0.0));
        assert!(index.segment_clear(Vec2::new(-1.0, 1.5), Vec2::new(2.0, 1.5), 0.0));
        assert!(index.segment_clear(Vec2::new(-1.0, 1.5), Vec2::new(2.0, 1.5), 0.4));
        assert!(!index.segment_clear(Vec2::new(-1.0, 1.5), Vec2::new(2.0, 1.5), 0.6));
        // Diagonal past the corner (1, 1) at distance √2 / 2 ≈ 0.707.
        assert!(index.segment_clear(Vec2::new(1.0, 2.0), Vec2::new(2.0, 1.0), 0.7));
        assert!(!index.segment_clear(Vec2::new(1.0, 2.0), Vec2::new(2.0, 1.0), 0.71));
        assert!(EdgeIndex::new(&ObstacleSet::new()).segment_clear(Vec2::ZERO, Vec2::X, 1.0));
    }

    #[test]
    fn agrees_with_the_core_line_of_sight() {
        let set = unit_square();
        let index = EdgeIndex::new(&set);
        for i in 0..40 {
            for j in 0..40 {
                let a = Vec2::new(-2.0 + 0.1 * i as f32, -1.3);
                let b = Vec2::new(2.0 - 0.1 * j as f32, 2.7);
                assert_eq!(
                    index.segment_clear(a, b, 0.0),
                    throng_core::obstacles::visible(&set, a, b),
                    "{a} → {b}"
                );
            }
        }
    }

    #[test]
    fn distance_to_edges_is_capped() {
        let index = EdgeIndex::new(&unit_square());
        assert!((index.distance_to_edges(Vec2::new(0.5, -0.5), 3.0) - 0.5).abs() < 1e-6);
        assert_eq!(index.distance_to_edges(Vec2::new(10.0, 10.0), 3.0), 3.0);
    }
}
