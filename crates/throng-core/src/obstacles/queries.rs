//! Queries of an [`ObstacleSet`] beyond the step's obstacle neighbours: line of sight with a
//! clearance, rays, and discs against obstacles.

use super::{point_in_polygon, segment_distance_sq, ObstacleHandle, ObstacleSet};
use crate::math::{abs_sq, det, dot, segment_meets_box};
use glam::Vec2;
use parry2d::bounding_volume::Aabb;
use parry2d::query::Ray;

/// Whether the edge `p–q` cuts the line of sight `a–b`, as RVO2's `queryVisibility` judges
/// with radius 0: `a` and `b` lie strictly on opposite sides of the edge's line, and the
/// edge's ends do not lie strictly on one side of the sight line. So an edge whose end the
/// sight line passes exactly through (a corner grazed, or crossed from corner to corner)
/// blocks it; one the sight only ends on, or runs along, does not.
fn edge_cuts(a: Vec2, b: Vec2, p: Vec2, q: Vec2) -> bool {
    let d1 = det(q - p, a - p);
    let d2 = det(q - p, b - p);
    let d3 = det(b - a, p - a);
    let d4 = det(b - a, q - a);
    d1 * d2 < 0.0 && d3 * d4 <= 0.0
}

/// Squared distance between two segments that do not cross.
fn segment_segment_distance_sq(a: Vec2, b: Vec2, p: Vec2, q: Vec2) -> f32 {
    segment_distance_sq(a, p, q)
        .min(segment_distance_sq(b, p, q))
        .min(segment_distance_sq(p, a, b))
        .min(segment_distance_sq(q, a, b))
}

impl ObstacleSet {
    /// Whether the segment `a–b` keeps at least `clearance` (m) from every obstacle edge: no
    /// edge cuts it, none comes nearer than `clearance`, and it does not lie inside a solid
    /// obstacle (or outside a boundary). With `clearance = 0` this is plain line of sight,
    /// as RVO2's `queryVisibility` with radius 0: an edge the segment only ends on or runs
    /// along does not block it, a corner it passes exactly through does. Unlike RVO2, a
    /// segment wholly inside a solid (a diagonal from corner to corner, say) is blocked.
    /// Only the edges whose boxes the widened segment meets are tested.
    pub fn segment_clear(&self, a: Vec2, b: Vec2, clearance: f32) -> bool {
        self.segment_blocker(a, b, clearance).is_none()
    }

    /// An edge that keeps the segment `a–b` from being clear with `clearance` (m), as
    /// [`ObstacleSet::segment_clear`] judges: the index of its first vertex in
    /// [`ObstacleSet::vertices`]; `None` when the segment is clear. Which blocking edge is
    /// returned when several block is fixed by the set's contents, but otherwise
    /// unspecified. Callers testing many segments from one point test the last blockers
    /// first ([`ObstacleSet::edge_blocks`]), which is much cheaper than a search.
    pub fn segment_blocker(&self, a: Vec2, b: Vec2, clearance: f32) -> Option<u32> {
        let bvh = self.bvh.as_ref()?;
        if self.vertices.is_empty() {
            return None;
        }
        let c = clearance.max(0.0);
        let pad = Vec2::splat(c);
        bvh.leaves(|node| segment_meets_box(a, b, node.mins() - pad, node.maxs() + pad))
            .map(|leaf| self.leaf_vertex(leaf))
            .find(|&edge| self.edge_blocks(edge, a, b, c))
            .or_else(|| self.inside_edge(a, b))
    }

    /// For a segment no edge blocks: the first edge of the obstacle it lies inside (on the
    /// solid side of), if it does. No edge cuts it, so its midpoint says where it lies.
    fn inside_edge(&self, a: Vec2, b: Vec2) -> Option<u32> {
        let id = self.obstacle_at((a + b) * 0.5)?;
        Some(self.polygons[id].1.start)
    }

    /// Line of sight with a margin: `Ok(m)` when the segment `a–b` is clear with
    /// `clearance` (m), where `m` is how much farther than `clearance` it keeps from every
    /// edge, m, capped at `limit` (so a segment with one end moved by less than `m` is still
    /// clear, up to rounding); `Err(edge)` with a blocking edge otherwise, as
    /// [`ObstacleSet::segment_blocker`] finds one. Only edges within `clearance + limit`
    /// of the segment are tested.
    pub fn segment_sight(&self, a: Vec2, b: Vec2, clearance: f32, limit: f32) -> Result<f32, u32> {
        let limit = limit.max(0.0);
        let Some(bvh) = self.bvh.as_ref() else {
            return Ok(limit);
        };
        let c = clearance.max(0.0);
        let pad = Vec2::splat(c + limit);
        let reach_sq = (c + limit) * (c + limit);
        let mut nearest_sq = f32::INFINITY;
        for leaf in bvh.leaves(|node| segment_meets_box(a, b, node.mins() - pad, node.maxs() + pad))
        {
            let edge = self.leaf_vertex(leaf);
            let v = &self.vertices[edge as usize];
            let (p, q) = (v.point, self.vertices[v.next as usize].point);
            if edge_cuts(a, b, p, q) {
                return Err(edge);
            }
            let d_sq = segment_segment_distance_sq(a, b, p, q);
            if c > 0.0 && d_sq < c * c {
                return Err(edge);
            }
            if d_sq < reach_sq {
                nearest_sq = nearest_sq.min(d_sq);
            }
        }
        if let Some(edge) = self.inside_edge(a, b) {
            return Err(edge);
        }
        Ok((nearest_sq.sqrt() - c).clamp(0.0, limit))
    }

    /// Whether the edge from vertex `edge` (an index into [`ObstacleSet::vertices`]) to
    /// the next keeps the segment `a–b` from being clear with `clearance` (m): it cuts the
    /// segment (as [`ObstacleSet::segment_clear`] says), or comes nearer than `clearance`.
    /// `false` for an index out of range. (A segment inside an obstacle is blocked by no
    /// edge in particular: only [`ObstacleSet::segment_clear`] sees that.)
    pub fn edge_blocks(&self, edge: u32, a: Vec2, b: Vec2, clearance: f32) -> bool {
        let Some(v) = self.vertices.get(edge as usize) else {
            return false;
        };
        let c = clearance.max(0.0);
        let (p, q) = (v.point, self.vertices[v.next as usize].point);
        edge_cuts(a, b, p, q) || (c > 0.0 && segment_segment_distance_sq(a, b, p, q) < c * c)
    }
}

/// Where a ray first meets an obstacle edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// Distance from the ray's origin to the hit, m.
    pub distance: f32,
    /// The edge hit: the index of its first vertex in [`ObstacleSet::vertices`].
    pub edge: u32,
}

/// Distance along the ray `origin + t · dir` (`dir` a unit vector) to segment `a–b`, if it
/// meets it for `0 ≤ t ≤ max`. A ray that runs along a segment hits it where it first touches.
fn ray_segment(origin: Vec2, dir: Vec2, max: f32, a: Vec2, b: Vec2) -> Option<f32> {
    let ab = b - a;
    let denom = det(dir, ab);
    let ao = a - origin;
    if denom.abs() <= f32::EPSILON * abs_sq(ab).sqrt() {
        // Parallel: a hit only when collinear, at the nearer end ahead (or 0 if inside).
        if det(ao, dir).abs() > 1e-6 * (1.0 + abs_sq(ao).sqrt()) {
            return None;
        }
        let (ta, tb) = (dot(ao, dir), dot(b - origin, dir));
        let (lo, hi) = (ta.min(tb), ta.max(tb));
        let t = if lo <= 0.0 { 0.0 } else { lo };
        return (hi >= 0.0 && t <= max).then_some(t);
    }
    let t = det(ao, ab) / denom;
    let s = det(ao, dir) / denom;
    ((0.0..=max).contains(&t) && (0.0..=1.0).contains(&s)).then_some(t)
}

impl ObstacleSet {
    /// The first obstacle edge that the ray from `origin` along the unit vector `dir` meets
    /// within `max_distance` (m), through the edges' spatial index. Both sides of an edge
    /// stop the ray (a range sensor sees walls from inside and outside alike). Ties between
    /// edges at the same distance go to the lower edge index.
    pub fn cast_ray(&self, origin: Vec2, dir: Vec2, max_distance: f32) -> Option<RayHit> {
        let bvh = self.bvh.as_ref()?;
        if self.vertices.is_empty()
            || max_distance.is_nan()
            || max_distance < 0.0
            || !dir.is_finite()
        {
            return None;
        }
        let ray = Ray::new(origin, dir);
        let best = std::cell::Cell::new((max_distance, u32::MAX));
        let _ = bvh.cast_ray(&ray, max_distance, |leaf, _| {
            let edge = self.leaf_vertex(leaf);
            let v = &self.vertices[edge as usize];
            let b = self.vertices[v.next as usize].point;
            let (best_t, best_edge) = best.get();
            let t = ray_segment(origin, dir, best_t, v.point, b)?;
            if t < best_t || (t == best_t && edge < best_edge) {
                best.set((t, edge));
            }
            // The index visits only boxes the ray enters before the bound handed back: a
            // bound a little past `t` keeps the edges that tie with it in the search, so
            // that the lowest of them wins whatever the tree's shape.
            Some(t + t.abs() * 4.0 * f32::EPSILON + f32::MIN_POSITIVE)
        });
        let (distance, edge) = best.get();
        // No negative zero from a ray that starts on an edge.
        let distance = if distance == 0.0 { 0.0 } else { distance };
        (edge != u32::MAX).then_some(RayHit { distance, edge })
    }
}

/// How a disc meets the obstacles of a set (see [`ObstacleSet::disc_contact`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DiscContact {
    /// The centre is on the solid side of an obstacle: inside a solid polygon, or outside
    /// an enclosing boundary.
    Inside {
        /// The obstacle's index (insertion order).
        obstacle: usize,
    },
    /// The centre is clear, but an edge of the obstacle lies nearer than the radius.
    Overlap {
        /// The obstacle's index (insertion order).
        obstacle: usize,
        /// Distance from the centre to the obstacle's nearest edge, m.
        distance: f32,
    },
}

impl ObstacleSet {
    /// The lowest-indexed obstacle whose solid side holds `p`: a solid polygon (of three or
    /// more vertices) around it, or an enclosing boundary it is outside of. Solids are
    /// found through their boxes' index; a two-vertex wall has no inside.
    pub fn obstacle_at(&self, p: Vec2) -> Option<usize> {
        let in_polygon = |id: u32| {
            let range = &self.polygons[id as usize].1;
            point_in_polygon(&self.vertices[range.start as usize..range.end as usize], p)
        };
        // Boundaries are listed in index order.
        let mut best = self.boundaries.iter().copied().find(|&b| !in_polygon(b));
        if let Some(solids) = &self.solids {
            for slot in solids.intersect_aabb(&Aabb::new(p, p)) {
                let id = self.slot_polygon(slot);
                if best.is_none_or(|b| id < b) && in_polygon(id) {
                    best = Some(id);
                }
            }
        }
        best.map(|b| b as usize)
    }

    /// How a disc of `radius` (m) at `center` meets the obstacles, `None` when it is clear:
    /// a centre on the solid side of an obstacle ([`ObstacleSet::obstacle_at`]) wins over
    /// an edge nearer than `radius` (strictly: touching is clear), and of several obstacles
    /// the lowest index wins. Edges are found through the edges' index.
    pub fn disc_contact(&self, center: Vec2, radius: f32) -> Option<DiscContact> {
        if let Some(obstacle) = self.obstacle_at(center) {
            return Some(DiscContact::Inside { obstacle });
        }
        let bvh = self.bvh.as_ref()?;
        if self.vertices.is_empty() || radius.is_nan() || radius <= 0.0 {
            return None;
        }
        // A slightly wider box, so that rounding cannot hide an edge the exact test takes.
        let pad = Vec2::splat(radius * (1.0 + 1e-4));
        let mut best: Option<(u32, f32)> = None;
        for leaf in bvh.intersect_aabb(&Aabb::new(center - pad, center + pad)) {
            let v = &self.vertices[self.leaf_vertex(leaf) as usize];
            let d_sq = segment_distance_sq(center, v.point, self.vertices[v.next as usize].point);
            let better = match best {
                None => true,
                Some((o, b)) => v.obstacle < o || (v.obstacle == o && d_sq < b),
            };
            if better && d_sq.sqrt() < radius {
                best = Some((v.obstacle, d_sq));
            }
        }
        best.map(|(o, d_sq)| DiscContact::Overlap {
            obstacle: o as usize,
            distance: d_sq.sqrt(),
        })
    }

    /// Whether a disc of `radius` (m) at `center` meets an obstacle: its centre on a solid
    /// side, or an edge nearer than `radius`.
    pub fn disc_overlaps(&self, center: Vec2, radius: f32) -> bool {
        self.disc_contact(center, radius).is_some()
    }
}

/// The obstacle nearest a point (see [`ObstacleSet::nearest_obstacle`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NearestObstacle {
    /// The obstacle.
    pub handle: ObstacleHandle,
    /// Its index (insertion order, after any removals).
    pub index: usize,
    /// The nearest point of its outline, m.
    pub point: Vec2,
    /// The distance from the point asked about to `point`, m.
    pub distance: f32,
}

impl ObstacleSet {
    /// The obstacle whose outline passes nearest `p`, the nearest point of it and the
    /// distance, through the edges' index (a search that widens fourfold until it finds an
    /// edge within its reach, then, far beyond the world, every edge); `None` without
    /// obstacles or for a point that is not finite. Of edges equally near, the lowest
    /// vertex index wins. A point inside a solid is measured to the solid's outline.
    pub fn nearest_obstacle(&self, p: Vec2) -> Option<NearestObstacle> {
        let bvh = self.bvh.as_ref()?;
        if self.vertices.is_empty() || !p.is_finite() {
            return None;
        }
        let mut reach = 1.0f32;
        loop {
            let query = Aabb::new(p - Vec2::splat(reach), p + Vec2::splat(reach));
            let mut best: Option<(f32, u32, Vec2)> = None;
            for leaf in bvh.intersect_aabb(&query) {
                let e = self.leaf_vertex(leaf);
                let v = &self.vertices[e as usize];
                let q = closest_on_segment(p, v.point, self.vertices[v.next as usize].point);
                let d_sq = abs_sq(p - q);
                if best.is_none_or(|(b, be, _)| d_sq < b || (d_sq == b && e < be)) {
                    best = Some((d_sq, e, q));
                }
            }
            // An edge within the box may still lose to one just outside its corners: only
            // a distance within the box's inner circle is sure to be the nearest.
            match best {
                Some((d_sq, e, q)) if d_sq.sqrt() <= reach || reach >= 4e7 => {
                    let index = self.vertices[e as usize].obstacle as usize;
                    return Some(NearestObstacle {
                        handle: self.handle_of(index),
                        index,
                        point: q,
                        distance: d_sq.sqrt(),
                    });
                }
                _ if reach >= 4e7 => break,
                _ => reach *= 4.0,
            }
        }
        // Farther than any box the search tried: every edge.
        let (d_sq, e, q) = (0..self.vertices.len() as u32)
            .map(|e| {
                let v = &self.vertices[e as usize];
                let q = closest_on_segment(p, v.point, self.vertices[v.next as usize].point);
                (abs_sq(p - q), e, q)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))?;
        let index = self.vertices[e as usize].obstacle as usize;
        Some(NearestObstacle {
            handle: self.handle_of(index),
            index,
            point: q,
            distance: d_sq.sqrt(),
        })
    }
}

/// The point of segment `a`–`b` nearest `p`.
fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let len_sq = abs_sq(ab);
    if len_sq <= 0.0 {
        return a;
    }
    a + ab * (dot(p - a, ab) / len_sq).clamp(0.0, 1.0)
}

#[cfg(test)]
mod disc_contact_tests {
    use super::*;
    use crate::ObstacleKind;

    fn square(lo: f32, hi: f32) -> Vec<Vec2> {
        vec![
            Vec2::new(lo, lo),
            Vec2::new(hi, lo),
            Vec2::new(hi, hi),
            Vec2::new(lo, hi),
        ]
    }

    /// The plain answer: every obstacle in index order, every edge.
    fn brute(set: &ObstacleSet, p: Vec2, r: f32) -> Option<DiscContact> {
        let polygons: Vec<(ObstacleKind, Vec<Vec2>)> = (0..set.len())
            .filter_map(|i| set.polygon(i).map(|(k, v)| (k, v.collect())))
            .collect();
        for (i, (kind, v)) in polygons.iter().enumerate() {
            let n = v.len();
            let inside = n >= 3 && {
                let mut inside = false;
                for k in 0..n {
                    let (a, b) = (v[k], v[(k + n - 1) % n]);
                    if (a.y > p.y) != (b.y > p.y)
                        && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x
                    {
                        inside = !inside;
                    }
                }
                inside
            };
            let walled = match kind {
                ObstacleKind::Solid => inside,
                ObstacleKind::Boundary => !inside,
            };
            if walled {
                return Some(DiscContact::Inside { obstacle: i });
            }
        }
        for (i, (_, v)) in polygons.iter().enumerate() {
            let n = v.len();
            let d = (0..n)
                .map(|k| segment_distance_sq(p, v[k], v[(k + 1) % n]))
                .fold(f32::INFINITY, f32::min)
                .sqrt();
            if d < r {
                return Some(DiscContact::Overlap {
                    obstacle: i,
                    distance: d,
                });
            }
        }
        None
    }

    #[test]
    fn contacts_tell_inside_from_overlap_and_lowest_index_wins() {
        let mut set = ObstacleSet::new();
        set.add(&square(0.0, 2.0), ObstacleKind::Solid).unwrap();
        let mut room = square(-10.0, 10.0);
        room.reverse();
        set.add(&room, ObstacleKind::Boundary).unwrap();
        set.add(
            &[Vec2::new(5.0, -5.0), Vec2::new(5.0, 5.0)],
            ObstacleKind::Solid,
        )
        .unwrap();
        set.add(&square(1.0, 3.0), ObstacleKind::Solid).unwrap();
        let inside = |o| Some(DiscContact::Inside { obstacle: o });
        assert_eq!(set.disc_contact(Vec2::new(1.5, 1.5), 0.3), inside(0));
        assert_eq!(set.disc_contact(Vec2::new(2.5, 2.5), 0.3), inside(3));
        assert_eq!(set.disc_contact(Vec2::new(20.0, 0.0), 0.3), inside(1));
        assert_eq!(
            set.obstacle_at(Vec2::new(5.0, 0.0)),
            None,
            "a wall has no inside"
        );
        assert!(matches!(
            set.disc_contact(Vec2::new(5.2, 0.0), 0.3),
            Some(DiscContact::Overlap { obstacle: 2, distance }) if (distance - 0.2).abs() < 1e-6
        ));
        assert!(matches!(
            set.disc_contact(Vec2::new(9.9, 0.0), 0.3),
            Some(DiscContact::Overlap { obstacle: 1, .. })
        ));
        assert_eq!(set.disc_contact(Vec2::new(5.3, 0.0), 0.3), None, "touching");
        assert!(!set.disc_overlaps(Vec2::new(-5.0, -5.0), 0.3));
        assert!(set.disc_overlaps(Vec2::new(-0.1, 1.0), 0.3));
    }

    #[test]
    fn contacts_agree_with_every_obstacle_tried_in_order() {
        let mut set = ObstacleSet::new();
        let mut room = square(-20.0, 20.0);
        room.reverse();
        set.add(&room, ObstacleKind::Boundary).unwrap();
        let mut seed = 7u64;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 40) as f32 / (1u64 << 24) as f32) * 44.0 - 22.0
        };
        for _ in 0..40 {
            let (x, y, s) = (next(), next(), next().abs() / 8.0 + 0.2);
            set.add(
                &square(0.0, s)
                    .iter()
                    .map(|v| *v + Vec2::new(x, y))
                    .collect::<Vec<_>>(),
                ObstacleKind::Solid,
            )
            .unwrap();
        }
        for _ in 0..2000 {
            let (p, r) = (Vec2::new(next(), next()), next().abs() / 10.0);
            assert_eq!(
                set.disc_contact(p, r),
                brute(&set, p, r),
                "at {p} radius {r}"
            );
        }
    }
}
