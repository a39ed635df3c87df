//! Removing and reshaping obstacles: the polygon's vertices are spliced out of (or into) the
//! vertex list, the vertices after it move along, and only the changed edges go in and out
//! of the indexes. The set is then, vertex for vertex, the one a fresh build of the same
//! obstacles in the same order would give.

use super::{
    bounds_of, edge_of, next_revision, validate_polygon, vertex_records, ObstacleEditError,
    ObstacleHandle, ObstacleSet, FREE_LEAF,
};
use glam::Vec2;
use parry2d::bounding_volume::Aabb;
use parry2d::partitioning::Bvh;

impl ObstacleSet {
    /// Removes the obstacle `handle` names. The obstacles after it move down one index;
    /// every other handle stays valid, and this one is refused from now on.
    pub fn remove(&mut self, handle: ObstacleHandle) -> Result<(), ObstacleEditError> {
        let k = self
            .index_of(handle)
            .ok_or(ObstacleEditError::NoSuchObstacle(handle))?;
        let (kind, was) = (self.polygons[k].0, self.bounds[k]);
        self.splice(k, &[]);
        let slot = self.polygon_slot.remove(k);
        if let Some(solids) = &mut self.solids {
            solids.remove(slot);
        }
        self.polygons.remove(k);
        self.bounds.remove(k);
        // Dense indices after `k` move down one: in the handles, the vertices' owner and
        // the list of boundaries.
        self.handles
            .remove(handle.0)
            .map_err(|_| ObstacleEditError::NoSuchObstacle(handle))?;
        for (dense, &slot) in self.polygon_slot.iter().enumerate().skip(k) {
            self.handles.relocate(slot, dense as u32);
        }
        let start = self
            .polygons
            .get(k)
            .map_or(self.vertices.len(), |p| p.1.start as usize);
        for v in &mut self.vertices[start..] {
            v.obstacle -= 1;
        }
        let k = k as u32;
        self.boundaries.retain(|&b| b != k);
        for b in &mut self.boundaries {
            if *b > k {
                *b -= 1;
            }
        }
        self.revision = next_revision();
        self.log_change(kind, was);
        Ok(())
    }

    /// Gives the obstacle `handle` names a new outline (a door swinging, a wall moved),
    /// checked as [`ObstacleSet::add`] checks one, for the same kind. It keeps its index
    /// and its handle.
    pub fn set_vertices(
        &mut self,
        handle: ObstacleHandle,
        vertices: &[Vec2],
    ) -> Result<(), ObstacleEditError> {
        let k = self
            .index_of(handle)
            .ok_or(ObstacleEditError::NoSuchObstacle(handle))?;
        let kind = self.polygons[k].0;
        validate_polygon(vertices, kind).map_err(ObstacleEditError::Invalid)?;
        let was = self.bounds[k];
        self.splice(k, vertices);
        self.bounds[k] = bounds_of(vertices);
        let slot = self.polygon_slot[k];
        if let Some(solids) = &mut self.solids {
            solids.remove(slot);
        }
        if let Some(leaf) = self.solid_leaf(k as u32) {
            self.solids.get_or_insert_with(Bvh::new).insert(leaf, slot);
        }
        self.revision = next_revision();
        let now = self.bounds[k];
        self.log_change(kind, (was.0.min(now.0), was.1.max(now.1)));
        Ok(())
    }

    /// Replaces polygon `k`'s vertices with `new` (already validated; empty to remove
    /// them), moving the vertices after it along and updating the edge index for exactly
    /// the edges that changed.
    fn splice(&mut self, k: usize, new: &[Vec2]) {
        let range = self.polygons[k].1.clone();
        let (start, old_n, new_n) = (range.start, range.len() as u32, new.len() as u32);
        // Out with the old edges.
        for v in range.clone() {
            let leaf = self.vertex_leaf[v as usize];
            if let Some(bvh) = &mut self.bvh {
                bvh.remove(leaf);
            }
            self.leaf_vertex[leaf as usize] = FREE_LEAF;
            self.free_leaves.push(leaf);
        }
        // In with the new vertices, the ones after them moving by the difference.
        let records: Vec<_> = vertex_records(new, start, k as u32).collect();
        let (lo, hi) = (range.start as usize, range.end as usize);
        self.vertices.splice(lo..hi, records);
        let leaves: Vec<u32> = (start..start + new_n).map(|v| self.take_leaf(v)).collect();
        self.vertex_leaf.splice(lo..hi, leaves);
        if new_n != old_n {
            let shift = |i: &mut u32| *i = (*i + new_n) - old_n;
            for v in (start + new_n) as usize..self.vertices.len() {
                let vertex = &mut self.vertices[v];
                shift(&mut vertex.next);
                shift(&mut vertex.prev);
                self.leaf_vertex[self.vertex_leaf[v] as usize] = v as u32;
            }
            for p in &mut self.polygons[k + 1..] {
                shift(&mut p.1.start);
                shift(&mut p.1.end);
            }
        }
        self.polygons[k].1 = start..start + new_n;
        let bvh = self.bvh.get_or_insert_with(Bvh::new);
        for e in start..start + new_n {
            let (a, b) = edge_of(&self.vertices, e);
            bvh.insert(Aabb::new(a.min(b), a.max(b)), self.vertex_leaf[e as usize]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacles::{ObstacleKind, ObstacleVertex};

    fn square(x: f32, y: f32, side: f32) -> [Vec2; 4] {
        [
            Vec2::new(x, y),
            Vec2::new(x + side, y),
            Vec2::new(x + side, y + side),
            Vec2::new(x, y + side),
        ]
    }

    /// Everything a query can see of a set: its vertices, polygons and boundaries, and the
    /// answers of the indexed queries at a few probes.
    fn seen(set: &ObstacleSet) -> (Vec<ObstacleVertex>, Vec<String>) {
        let mut answers = Vec::new();
        let mut out = Vec::new();
        for i in 0..40 {
            let p = Vec2::new(i as f32 * 0.7 - 3.0, (i * 7 % 11) as f32 - 2.0);
            set.neighbors(p, 16.0, &mut out);
            answers.push(format!(
                "{:?} {:?} {:?} {:?} {} {}",
                out,
                set.obstacle_at(p),
                set.disc_contact(p, 0.8),
                set.cast_ray(p, Vec2::X, 20.0),
                set.contains_point(p),
                set.segment_clear(p, Vec2::new(4.0, 4.0), 0.2),
            ));
        }
        for k in 0..set.len() {
            let (kind, points) = set.polygon(k).unwrap();
            answers.push(format!("{kind:?} {:?}", points.collect::<Vec<_>>()));
        }
        (set.vertices().to_vec(), answers)
    }

    #[test]
    fn an_edited_set_is_the_set_built_from_what_is_left() {
        let shapes: Vec<Vec<Vec2>> = vec![
            square(0.0, 0.0, 1.0).to_vec(),
            vec![Vec2::new(2.0, -1.0), Vec2::new(2.0, 3.0)],
            square(3.0, 1.0, 0.5).to_vec(),
            vec![
                Vec2::new(-5.0, -5.0),
                Vec2::new(-5.0, 9.0),
                Vec2::new(9.0, 9.0),
                Vec2::new(9.0, -5.0),
            ],
            square(-2.0, 2.0, 1.5).to_vec(),
        ];
        let kind = |s: &[Vec2]| {
            if s[0] == Vec2::new(-5.0, -5.0) {
                ObstacleKind::Boundary
            } else {
                ObstacleKind::Solid
            }
        };
        let mut set = ObstacleSet::new();
        let handles: Vec<ObstacleHandle> = shapes
            .iter()
            .map(|s| set.add(s, kind(s)).unwrap())
            .collect();
        let before = set.revision();
        // Remove the wall, reshape the first square into a triangle and the last square
        // into a bigger one.
        set.remove(handles[1]).unwrap();
        let triangle = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.5, 1.0),
        ];
        set.set_vertices(handles[0], &triangle).unwrap();
        let bigger = square(-2.5, 2.0, 2.0);
        set.set_vertices(handles[4], &bigger).unwrap();
        assert!(set.revision() > before);
        let mut fresh = ObstacleSet::new();
        fresh.add(&triangle, ObstacleKind::Solid).unwrap();
        fresh.add(&shapes[2], ObstacleKind::Solid).unwrap();
        fresh.add(&shapes[3], ObstacleKind::Boundary).unwrap();
        fresh.add(&bigger, ObstacleKind::Solid).unwrap();
        assert_eq!(seen(&set), seen(&fresh));
        // Handles: the removed one is refused, the others follow their obstacles.
        assert_eq!(set.index_of(handles[1]), None);
        assert_eq!(
            set.remove(handles[1]),
            Err(ObstacleEditError::NoSuchObstacle(handles[1]))
        );
        let now: Vec<Option<usize>> = handles.iter().map(|&h| set.index_of(h)).collect();
        assert_eq!(now, [Some(0), None, Some(1), Some(2), Some(3)]);
        assert_eq!(set.handle_of(3), handles[4]);
        // A bad outline changes nothing.
        let flat = [Vec2::ZERO, Vec2::X, Vec2::new(2.0, 0.0)];
        assert!(matches!(
            set.set_vertices(handles[2], &flat),
            Err(ObstacleEditError::Invalid(_))
        ));
        assert_eq!(seen(&set), seen(&fresh));
        // New obstacles reuse the freed leaves and still agree with a fresh build.
        let late = square(5.0, 5.0, 1.0);
        set.add(&late, ObstacleKind::Solid).unwrap();
        fresh.add(&late, ObstacleKind::Solid).unwrap();
        assert_eq!(seen(&set), seen(&fresh));
        let all = [shapes[0].as_slice(), shapes[2].as_slice()];
        set.add_all(all.iter().map(|s| (*s, ObstacleKind::Solid)))
            .unwrap();
        fresh
            .add_all(all.iter().map(|s| (*s, ObstacleKind::Solid)))
            .unwrap();
        assert_eq!(seen(&set), seen(&fresh));
        // Removing everything leaves an empty set that answers like one.
        for h in (0..set.len()).map(|i| set.handle_of(i)).collect::<Vec<_>>() {
            set.remove(h).unwrap();
        }
        assert!(set.is_empty() && set.vertices().is_empty());
        assert_eq!(seen(&set), seen(&ObstacleSet::new()));
    }

    #[test]
    fn the_nearest_obstacle_is_the_one_a_search_of_every_edge_finds() {
        let mut set = ObstacleSet::new();
        let mut handles = Vec::new();
        for k in 0..30 {
            let (x, y) = ((k % 6) as f32 * 4.0, (k / 6) as f32 * 4.0);
            handles.push(set.add(&square(x, y, 1.0), ObstacleKind::Solid).unwrap());
        }
        set.remove(handles[7]).unwrap();
        let mut seed = 7u32;
        let mut next = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1u32 << 24) as f32
        };
        for _ in 0..500 {
            let p = Vec2::new(next() * 60.0 - 20.0, next() * 60.0 - 20.0);
            let found = set.nearest_obstacle(p).unwrap();
            let brute = set.distance_to_edges(p);
            assert!(
                (found.distance - brute).abs() <= 1e-4 * (1.0 + brute),
                "{p}"
            );
            assert!((found.point.distance(p) - found.distance).abs() < 1e-3);
            assert_eq!(set.index_of(found.handle), Some(found.index));
        }
        // Far away it still finds one; an empty set finds none.
        assert!(set.nearest_obstacle(Vec2::splat(1e6)).is_some());
        assert!(ObstacleSet::new().nearest_obstacle(Vec2::ZERO).is_none());
    }

    #[test]
    fn a_ray_through_a_corner_names_the_lowest_edge_however_the_set_was_built() {
        let one_by_one = {
            let mut set = ObstacleSet::new();
            set.add(&square(0.0, 0.0, 1.0), ObstacleKind::Solid)
                .unwrap();
            set
        };
        let mut at_once = ObstacleSet::new();
        let s = square(0.0, 0.0, 1.0);
        at_once
            .add_all([(s.as_slice(), ObstacleKind::Solid)])
            .unwrap();
        let mut edited = ObstacleSet::new();
        let first = edited
            .add(&square(5.0, 5.0, 1.0), ObstacleKind::Solid)
            .unwrap();
        edited.add(&s, ObstacleKind::Solid).unwrap();
        edited.remove(first).unwrap();
        for set in [&one_by_one, &at_once, &edited] {
            let hit = set.cast_ray(Vec2::new(-9.0, 0.0), Vec2::X, 20.0).unwrap();
            assert_eq!((hit.edge, hit.distance), (0, 9.0));
        }
        // A ray starting on an edge reports a distance of plain 0.
        let hit = one_by_one
            .cast_ray(Vec2::new(0.5, 0.0), Vec2::Y, 5.0)
            .unwrap();
        assert!(hit.distance == 0.0 && hit.distance.is_sign_positive());
        // Adding nothing changes nothing.
        let before = at_once.revision();
        at_once.add_all(std::iter::empty()).unwrap();
        assert_eq!(at_once.revision(), before);
    }
}
