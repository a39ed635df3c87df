//! Static polygonal obstacles: validation ([`polygon`](self)'s checks), RVO2's vertex
//! preprocessing, a spatial index, and the queries asked of it (line of sight, rays, discs).
//!
//! An obstacle is a closed polygon given as a vertex list. A *solid* obstacle (a pillar, a
//! block) lists its vertices counter-clockwise; an enclosing *boundary* (the walls of a room,
//! agents inside) lists them clockwise, as in RVO2. Agents are repelled from the right-hand
//! side of every edge, so the wrong winding turns an obstacle inside out; Throng therefore
//! asks which of the two is meant and refuses a polygon whose winding disagrees, instead of
//! silently producing bad motion. A two-vertex obstacle is a thin wall, repulsive on both
//! sides.
//!
//! Each polygon is preprocessed once into [`ObstacleVertex`] records (next/prev links, unit
//! direction of the outgoing edge, convexity) and every edge is put into a parry2d bounding
//! volume hierarchy for the per-agent obstacle-neighbour query.

mod edit;
mod polygon;
mod queries;

pub use polygon::{validate_polygon, ObstacleError, ObstacleKind, Winding};
pub use queries::{DiscContact, NearestObstacle, RayHit};

use crate::handle::{AgentHandle, HandleMap};
use crate::math::{abs_sq, dot, left_of, normalize, scale};
use glam::Vec2;
use parry2d::bounding_volume::Aabb;
use parry2d::partitioning::{Bvh, BvhBuildStrategy};
use std::fmt;

/// One preprocessed obstacle vertex, and the edge that leaves it towards `next`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleVertex {
    /// Position, m.
    pub point: Vec2,
    /// Unit direction from this vertex to the next.
    pub unit_dir: Vec2,
    /// Index of the next vertex of the same polygon.
    pub next: u32,
    /// Index of the previous vertex of the same polygon.
    pub prev: u32,
    /// Whether the polygon is convex at this vertex (always true for a two-vertex wall).
    pub is_convex: bool,
    /// Which obstacle (in insertion order) the vertex belongs to.
    pub obstacle: u32,
}

/// All obstacles of a world, preprocessed and indexed.
///
/// Two bounding volume hierarchies index them: one over every edge (the obstacle-neighbour,
/// distance, line-of-sight and ray queries) and one over every solid polygon's bounding box
/// (point containment). Adding a polygon inserts its leaves into both, at a cost that grows
/// with the logarithm of the set's size; [`ObstacleSet::add_all`] builds both at once.
///
/// Obstacles can be removed and reshaped ([`ObstacleSet::remove`],
/// [`ObstacleSet::set_vertices`]) at a cost of the change plus one pass over the vertices
/// after it. Obstacles keep their order: after any edits the set holds, vertex for vertex,
/// what adding the remaining obstacles in the same order would give, so the step's results
/// are the same too. Every change bumps [`ObstacleSet::revision`].
#[derive(Clone, Default)]
pub struct ObstacleSet {
    vertices: Vec<ObstacleVertex>,
    /// Per vertex, the edge index's leaf for the edge leaving it.
    vertex_leaf: Vec<u32>,
    /// Per leaf of the edge index, the vertex whose edge it is ([`FREE_LEAF`] if unused).
    leaf_vertex: Vec<u32>,
    /// Leaves of the edge index freed by edits, reused last-freed first.
    free_leaves: Vec<u32>,
    polygons: Vec<(ObstacleKind, std::ops::Range<u32>)>,
    /// Bounding box of each polygon, (min, max) in m.
    bounds: Vec<(Vec2, Vec2)>,
    /// Per polygon, the slot of its handle, which is also its leaf in the containment index.
    polygon_slot: Vec<u32>,
    /// Handles to polygon positions, stamped with the set's own identity.
    handles: SetHandles,
    /// The edges: leaf `l` is the edge leaving vertex `leaf_vertex[l]`.
    bvh: Option<Bvh>,
    /// The solid polygons with three or more vertices, each under its handle's slot.
    solids: Option<Bvh>,
    /// The enclosing boundaries (a point outside one is in its walls, whatever its box).
    boundaries: Vec<u32>,
    /// Bumped by every change.
    revision: u64,
    /// The latest changes of solid obstacles: the revision each made, and a box holding
    /// the outlines before and after it, m (oldest first, at most [`CHANGE_LOG`]).
    changes: std::collections::VecDeque<(u64, Vec2, Vec2)>,
    /// The revision before the oldest change in `changes`: what happened up to it is not
    /// known.
    changes_floor: u64,
}

/// How many changes [`ObstacleSet::changed_since`] remembers.
const CHANGE_LOG: usize = 256;

/// The handle map of one set: a new set has an identity of its own, so that it refuses the
/// handles of other sets (a clone is the same set).
#[derive(Clone, Debug)]
struct SetHandles(HandleMap);

impl Default for SetHandles {
    fn default() -> Self {
        SetHandles(HandleMap::for_world(crate::handle::next_world_id()))
    }
}

impl std::ops::Deref for SetHandles {
    type Target = HandleMap;
    fn deref(&self) -> &HandleMap {
        &self.0
    }
}

impl std::ops::DerefMut for SetHandles {
    fn deref_mut(&mut self) -> &mut HandleMap {
        &mut self.0
    }
}

/// A leaf of the edge index that no edge uses.
const FREE_LEAF: u32 = u32::MAX;

/// A revision no set of this process has had.
fn next_revision() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// A handle to one obstacle of a set. It stays valid, whatever is added or removed around
/// it, until its obstacle is removed; after that it is refused, never aliased to another.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ObstacleHandle(AgentHandle);

impl ObstacleHandle {
    /// The slot and generation of the handle (for storing it elsewhere).
    pub const fn into_raw_parts(self) -> (u32, u32) {
        self.0.into_raw_parts()
    }

    /// The handle with these raw parts; one that names no obstacle is refused by the set.
    pub const fn from_raw_parts(index: u32, generation: u32) -> Self {
        ObstacleHandle(AgentHandle::from_raw_parts(index, generation))
    }
}

impl fmt::Display for ObstacleHandle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (index, generation) = self.0.into_raw_parts();
        write!(f, "obstacle {index}v{generation}")
    }
}

/// What can go wrong editing an obstacle.
#[derive(Clone, Debug, PartialEq)]
pub enum ObstacleEditError {
    /// The handle names no obstacle of this set (removed, or from another set).
    NoSuchObstacle(ObstacleHandle),
    /// The new outline is not a valid polygon of the obstacle's kind.
    Invalid(ObstacleError),
}

impl fmt::Display for ObstacleEditError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ObstacleEditError::NoSuchObstacle(h) => write!(f, "{h} does not exist"),
            ObstacleEditError::Invalid(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ObstacleEditError {}

impl fmt::Debug for ObstacleSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ObstacleSet")
            .field("polygons", &self.polygons.len())
            .field("vertices", &self.vertices.len())
            .finish()
    }
}

impl ObstacleSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Validates and adds a polygon; returns its handle. Its index among the obstacles is
    /// [`ObstacleSet::len`] before the call.
    pub fn add(
        &mut self,
        vertices: &[Vec2],
        kind: ObstacleKind,
    ) -> Result<ObstacleHandle, ObstacleError> {
        validate_polygon(vertices, kind)?;
        let id = self.push_polygon(vertices, kind);
        let edges = self.polygons[id as usize].1.clone();
        let bvh = self.bvh.get_or_insert_with(Bvh::new);
        for e in edges {
            let (a, b) = edge_of(&self.vertices, e);
            bvh.insert(Aabb::new(a.min(b), a.max(b)), self.vertex_leaf[e as usize]);
        }
        let slot = self.polygon_slot[id as usize];
        if let Some(leaf) = self.solid_leaf(id) {
            self.solids.get_or_insert_with(Bvh::new).insert(leaf, slot);
        }
        Ok(self.handle_of(id as usize))
    }

    /// Validates every polygon, then adds them all and builds the indexes once: the way to
    /// load a scene's thousands of obstacles. Returns their handles, in order; on an error,
    /// nothing is added and the error comes with the polygon's position in `polygons`.
    pub fn add_all<'a>(
        &mut self,
        polygons: impl IntoIterator<Item = (&'a [Vec2], ObstacleKind)>,
    ) -> Result<Vec<ObstacleHandle>, (usize, ObstacleError)> {
        let polygons: Vec<(&[Vec2], ObstacleKind)> = polygons.into_iter().collect();
        for (i, (vertices, kind)) in polygons.iter().enumerate() {
            validate_polygon(vertices, *kind).map_err(|e| (i, e))?;
        }
        if polygons.is_empty() {
            return Ok(Vec::new());
        }
        let first = self.polygons.len();
        for (vertices, kind) in polygons {
            self.push_polygon(vertices, kind);
        }
        self.rebuild_index();
        Ok((first..self.polygons.len())
            .map(|i| self.handle_of(i))
            .collect())
    }

    /// Appends a validated polygon's vertices and records; returns its index. The indexes
    /// are not touched.
    fn push_polygon(&mut self, vertices: &[Vec2], kind: ObstacleKind) -> u32 {
        let id = self.polygons.len() as u32;
        let base = self.vertices.len() as u32;
        let n = vertices.len() as u32;
        self.vertices.extend(vertex_records(vertices, base, id));
        for v in base..base + n {
            let leaf = self.take_leaf(v);
            self.vertex_leaf.push(leaf);
        }
        self.polygons.push((kind, base..base + n));
        self.bounds.push(bounds_of(vertices));
        let slot = self.handles.insert(id).into_raw_parts().0;
        self.polygon_slot.push(slot);
        if kind == ObstacleKind::Boundary {
            self.boundaries.push(id);
        }
        self.revision = next_revision();
        self.log_change(kind, bounds_of(vertices));
        id
    }

    /// A leaf of the edge index for the edge leaving vertex `v`: a freed one, or a new one.
    fn take_leaf(&mut self, v: u32) -> u32 {
        match self.free_leaves.pop() {
            Some(leaf) => {
                self.leaf_vertex[leaf as usize] = v;
                leaf
            }
            None => {
                self.leaf_vertex.push(v);
                self.leaf_vertex.len() as u32 - 1
            }
        }
    }

    /// The vertex whose edge is leaf `leaf` of the edge index.
    #[inline(always)]
    fn leaf_vertex(&self, leaf: u32) -> u32 {
        self.leaf_vertex[leaf as usize]
    }

    /// The polygon under leaf `slot` of the containment index.
    #[inline(always)]
    fn slot_polygon(&self, slot: u32) -> u32 {
        let (_, generation) = self.handles.handle_of(slot).into_raw_parts();
        let handle = AgentHandle::from_raw_parts(slot, generation);
        self.handles.get(handle).map_or(u32::MAX, |d| d as u32)
    }

    /// The handle of obstacle `index`.
    pub fn handle_of(&self, index: usize) -> ObstacleHandle {
        ObstacleHandle(self.handles.handle_of(self.polygon_slot[index]))
    }

    /// The index (in order) of the obstacle `handle` names, if it still exists.
    pub fn index_of(&self, handle: ObstacleHandle) -> Option<usize> {
        self.handles.get(handle.0).ok()
    }

    /// A number that every change of the set (an obstacle added, removed or reshaped)
    /// replaces with one never used before by any set of the process (0 for an empty set
    /// never changed): a cache built at one revision is stale at any other, even one kept
    /// for another set or a clone edited since. Revisions only tell states apart; they do
    /// not affect any result.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Where the solid obstacles changed since the set was at `revision`: a box (min, max,
    /// m) holding every outline added, removed or moved since, before and after the change;
    /// `((∞, ∞), (−∞, −∞))` (an empty box) if nothing changed. `None` when that is not
    /// known: `revision` is not one this set has had lately (too many changes ago, or
    /// another set's), or a boundary changed since (which moves what is outside it
    /// everywhere). Caches built from the set at `revision` need rebuilding only where
    /// they meet the box.
    pub fn changed_since(&self, revision: u64) -> Option<(Vec2, Vec2)> {
        let known =
            revision == self.changes_floor || self.changes.iter().any(|&(r, _, _)| r == revision);
        if !known {
            return None;
        }
        let empty = (Vec2::INFINITY, Vec2::NEG_INFINITY);
        Some(
            self.changes
                .iter()
                .filter(|&&(r, _, _)| r > revision)
                .fold(empty, |(lo, hi), &(_, a, b)| (lo.min(a), hi.max(b))),
        )
    }

    /// Notes the change just made (at the current revision) of an obstacle of `kind`
    /// whose outlines before and after lie in `bounds`.
    fn log_change(&mut self, kind: ObstacleKind, bounds: (Vec2, Vec2)) {
        if kind == ObstacleKind::Boundary {
            self.changes.clear();
            self.changes_floor = self.revision;
            return;
        }
        if self.changes.len() == CHANGE_LOG {
            if let Some((r, _, _)) = self.changes.pop_front() {
                self.changes_floor = r;
            }
        }
        self.changes.push_back((self.revision, bounds.0, bounds.1));
    }

    /// The containment index's leaf for polygon `id`: its box, if it is a solid with an
    /// inside (three or more vertices).
    fn solid_leaf(&self, id: u32) -> Option<Aabb> {
        let (kind, range) = &self.polygons[id as usize];
        let (lo, hi) = self.bounds[id as usize];
        (*kind == ObstacleKind::Solid && range.len() >= 3).then(|| Aabb::new(lo, hi))
    }

    /// Each slot's generation and the free slots of the obstacles' handles (see
    /// [`HandleMap::generations_and_free`]).
    #[cfg(feature = "serde")]
    pub(crate) fn handle_parts(&self) -> (Vec<u32>, Vec<u32>, u32) {
        let (generations, free) = self.handles.generations_and_free();
        (generations, free, self.handles.world())
    }

    /// Gives the obstacles, in order, the handles of `handles` (whose live handle of
    /// position `i` is obstacle `i`'s), and rebuilds the indexes under them.
    #[cfg(feature = "serde")]
    pub(crate) fn restore_handles(&mut self, handles: HandleMap, live: &[AgentHandle]) {
        self.handles = SetHandles(handles);
        self.polygon_slot = live.iter().map(|h| h.into_raw_parts().0).collect();
        self.rebuild_index();
    }

    /// Builds both indexes from scratch.
    fn rebuild_index(&mut self) {
        let edge_box = |leaf: u32| {
            let v = self.leaf_vertex[leaf as usize];
            if v == FREE_LEAF {
                // An unused leaf: a box of nothing that no query meets.
                return Aabb::new(Vec2::splat(f32::MAX), Vec2::splat(f32::MAX));
            }
            let (a, b) = edge_of(&self.vertices, v);
            Aabb::new(a.min(b), a.max(b))
        };
        let leaves: Vec<Aabb> = (0..self.leaf_vertex.len() as u32).map(edge_box).collect();
        let mut bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves);
        for &leaf in &self.free_leaves {
            bvh.remove(leaf);
        }
        self.bvh = Some(bvh);
        let mut solids = Bvh::new();
        for id in 0..self.polygons.len() as u32 {
            if let Some(leaf) = self.solid_leaf(id) {
                solids.insert(leaf, self.polygon_slot[id as usize]);
            }
        }
        self.solids = Some(solids);
    }

    /// Every preprocessed vertex; vertex `i` starts edge `i`.
    pub fn vertices(&self) -> &[ObstacleVertex] {
        &self.vertices
    }

    /// Number of obstacles (polygons).
    pub fn len(&self) -> usize {
        self.polygons.len()
    }

    /// Whether there are no obstacles.
    pub fn is_empty(&self) -> bool {
        self.polygons.is_empty()
    }

    /// The vertices and kind of obstacle `index`, as given.
    pub fn polygon(&self, index: usize) -> Option<(ObstacleKind, impl Iterator<Item = Vec2> + '_)> {
        let (kind, range) = self.polygons.get(index)?.clone();
        Some((
            kind,
            self.vertices[range.start as usize..range.end as usize]
                .iter()
                .map(|v| v.point),
        ))
    }

    /// Whether `p` is inside a solid obstacle or outside a boundary (in the walls). Solids
    /// are found through their boxes' index.
    pub fn contains_point(&self, p: Vec2) -> bool {
        let in_polygon = |id: u32| {
            let range = &self.polygons[id as usize].1;
            point_in_polygon(&self.vertices[range.start as usize..range.end as usize], p)
        };
        if self.boundaries.iter().any(|&b| !in_polygon(b)) {
            return true;
        }
        let Some(solids) = &self.solids else {
            return false;
        };
        let query = Aabb::new(p, p);
        let found = solids
            .intersect_aabb(&query)
            .any(|slot| in_polygon(self.slot_polygon(slot)));
        found
    }

    /// Distance from `p` to the nearest obstacle edge, m (infinite without obstacles).
    pub fn distance_to_edges(&self, p: Vec2) -> f32 {
        self.vertices
            .iter()
            .map(|v| segment_distance_sq(p, v.point, self.vertices[v.next as usize].point))
            .fold(f32::INFINITY, f32::min)
            .sqrt()
    }

    /// Distance from `p` to the nearest obstacle edge if one lies within `range`, m;
    /// infinite otherwise. Uses the spatial index.
    pub fn distance_to_edges_near(&self, p: Vec2, range: f32) -> f32 {
        let Some(bvh) = &self.bvh else {
            return f32::INFINITY;
        };
        let query = Aabb::new(p - Vec2::splat(range), p + Vec2::splat(range));
        let mut best = f32::INFINITY;
        for leaf in bvh.intersect_aabb(&query) {
            let v = &self.vertices[self.leaf_vertex(leaf) as usize];
            best = best.min(segment_distance_sq(
                p,
                v.point,
                self.vertices[v.next as usize].point,
            ));
        }
        best.sqrt()
    }

    /// Collects the obstacle neighbours of an agent at `position` with squared range
    /// `range_sq`, RVO2's rule: every edge that has the agent strictly on its right and lies
    /// closer than the range, ordered by (squared distance, vertex index).
    ///
    /// `out` is cleared first; entries are `(distance², vertex index)`.
    pub fn neighbors(&self, position: Vec2, range_sq: f32, out: &mut Vec<(f32, u32)>) {
        out.clear();
        let Some(bvh) = &self.bvh else { return };
        if self.vertices.is_empty() {
            return;
        }
        let range = range_sq.sqrt();
        let query = Aabb::new(position - Vec2::splat(range), position + Vec2::splat(range));
        for leaf in bvh.intersect_aabb(&query) {
            let vertex = self.leaf_vertex(leaf);
            let v1 = &self.vertices[vertex as usize];
            let p1 = v1.point;
            let p2 = self.vertices[v1.next as usize].point;
            let agent_left_of_line = left_of(p1, p2, position);
            let dist_sq_line = agent_left_of_line * agent_left_of_line / abs_sq(p2 - p1);
            if !(dist_sq_line < range_sq && agent_left_of_line < 0.0) {
                continue;
            }
            let dist_sq = rvo_segment_distance_sq(position, p1, p2);
            if dist_sq < range_sq {
                insert_sorted(out, (dist_sq, vertex));
            }
        }
    }
}

fn insert_sorted(out: &mut Vec<(f32, u32)>, item: (f32, u32)) {
    let mut i = out.len();
    out.push(item);
    while i > 0 && (item.0 < out[i - 1].0 || (item.0 == out[i - 1].0 && item.1 < out[i - 1].1)) {
        out[i] = out[i - 1];
        i -= 1;
    }
    out[i] = item;
}

/// The end points of edge `e` (from vertex `e` to the next one of its polygon).
#[inline(always)]
fn edge_of(vertices: &[ObstacleVertex], e: u32) -> (Vec2, Vec2) {
    let v = &vertices[e as usize];
    (v.point, vertices[v.next as usize].point)
}

/// Squared distance from `p` to segment `a–b`, computed exactly as RVO2's obstacle-neighbour
/// insertion does.
fn rvo_segment_distance_sq(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let r = dot(p - a, ab) / abs_sq(ab);
    if r < 0.0 {
        abs_sq(p - a)
    } else if r > 1.0 {
        abs_sq(p - b)
    } else {
        abs_sq(p - (a + scale(r, ab)))
    }
}

/// Squared distance from `p` to segment `a–b`.
pub fn segment_distance_sq(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    rvo_segment_distance_sq(p, a, b)
}

/// The preprocessed records of a polygon whose first vertex will be vertex `base`, of
/// obstacle `obstacle`.
fn vertex_records(
    vertices: &[Vec2],
    base: u32,
    obstacle: u32,
) -> impl Iterator<Item = ObstacleVertex> + '_ {
    let n = vertices.len();
    (0..n).map(move |i| {
        let prev = if i == 0 { n - 1 } else { i - 1 };
        let next = if i == n - 1 { 0 } else { i + 1 };
        let is_convex = n == 2 || left_of(vertices[prev], vertices[i], vertices[next]) >= 0.0;
        ObstacleVertex {
            point: vertices[i],
            unit_dir: normalize(vertices[next] - vertices[i]),
            next: base + next as u32,
            prev: base + prev as u32,
            is_convex,
            obstacle,
        }
    })
}

/// The bounding box of `vertices`, (min, max) in m.
fn bounds_of(vertices: &[Vec2]) -> (Vec2, Vec2) {
    vertices.iter().fold(
        (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
        |(lo, hi), &v| (lo.min(v), hi.max(v)),
    )
}

/// Even–odd point-in-polygon test.
fn point_in_polygon(verts: &[ObstacleVertex], p: Vec2) -> bool {
    let mut inside = false;
    let n = verts.len();
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (verts[i].point, verts[j].point);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(ccw: bool) -> Vec<Vec2> {
        let mut v = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        if !ccw {
            v.reverse();
        }
        v
    }

    #[test]
    fn solid_square_is_accepted_and_convex_everywhere() {
        let mut set = ObstacleSet::new();
        set.add(&square(true), ObstacleKind::Solid).unwrap();
        assert!(set.vertices().iter().all(|v| v.is_convex));
        assert_eq!(set.vertices()[0].next, 1);
        assert_eq!(set.vertices()[0].prev, 3);
        assert_eq!(set.vertices()[0].unit_dir, Vec2::X);
    }

    #[test]
    fn wrong_winding_is_refused_with_both_windings_named() {
        let mut set = ObstacleSet::new();
        let err = set.add(&square(false), ObstacleKind::Solid).unwrap_err();
        assert_eq!(
            err,
            ObstacleError::WrongWinding {
                expected: Winding::CounterClockwise,
                got: Winding::Clockwise
            }
        );
        assert!(err.to_string().contains("clockwise"));
        assert!(set.add(&square(true), ObstacleKind::Boundary).is_err());
        assert!(set.add(&square(false), ObstacleKind::Boundary).is_ok());
    }

    #[test]
    fn degenerate_polygons_are_refused() {
        let mut set = ObstacleSet::new();
        assert!(matches!(
            set.add(&[Vec2::ZERO], ObstacleKind::Solid),
            Err(ObstacleError::TooFewVertices { got: 1, .. })
        ));
        let repeated = [Vec2::ZERO, Vec2::X, Vec2::X, Vec2::Y];
        assert!(matches!(
            set.add(&repeated, ObstacleKind::Solid),
            Err(ObstacleError::RepeatedVertex {
                first: 1,
                second: 2
            })
        ));
        let nan = [Vec2::ZERO, Vec2::new(f32::NAN, 0.0), Vec2::Y];
        assert!(matches!(
            set.add(&nan, ObstacleKind::Solid),
            Err(ObstacleError::NonFiniteVertex { index: 1 })
        ));
        let line = [Vec2::ZERO, Vec2::X, Vec2::new(2.0, 0.0)];
        assert_eq!(
            set.add(&line, ObstacleKind::Solid),
            Err(ObstacleError::ZeroArea)
        );
        // Flatness is judged against the polygon's size: a thin wall far out is solid, and
        // a line far out is still a line.
        let far = Vec2::new(1e5, -3e6);
        let wall =
            [[0.0, 0.0], [0.5, 0.0], [0.5, 4.0], [0.0, 4.0]].map(|[x, y]| far + Vec2::new(x, y));
        assert!(validate_polygon(&wall, ObstacleKind::Solid).is_ok());
        let far_line = [far, far + Vec2::new(4.0, 0.0), far + Vec2::new(8.0, 0.0)];
        assert_eq!(
            set.add(&far_line, ObstacleKind::Solid),
            Err(ObstacleError::ZeroArea)
        );
        // A bow tie: edges 0 and 2 cross.
        let bowtie = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(0.0, 2.0),
            Vec2::new(2.0, 2.0),
        ];
        assert!(matches!(
            validate_polygon(&bowtie, ObstacleKind::Solid),
            Err(ObstacleError::SelfIntersecting { .. }) | Err(ObstacleError::ZeroArea)
        ));
        assert!(set.is_empty());
    }

    #[test]
    fn non_convex_vertex_is_flagged() {
        // An L shape, counter-clockwise; the inner corner (1, 1) is non-convex.
        let l = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        let mut set = ObstacleSet::new();
        set.add(&l, ObstacleKind::Solid).unwrap();
        let convex: Vec<bool> = set.vertices().iter().map(|v| v.is_convex).collect();
        assert_eq!(convex, [true, true, true, false, true, true]);
    }

    #[test]
    fn neighbours_are_edges_with_the_agent_on_their_right_within_range() {
        let mut set = ObstacleSet::new();
        set.add(&square(true), ObstacleKind::Solid).unwrap();
        let mut out = Vec::new();
        // Below the square: only the bottom edge (0 → 1) faces the agent.
        set.neighbors(Vec2::new(0.5, -1.0), 4.0, &mut out);
        assert_eq!(out.iter().map(|e| e.1).collect::<Vec<_>>(), [0]);
        assert_eq!(out[0].0, 1.0);
        // Out of range.
        set.neighbors(Vec2::new(0.5, -3.0), 4.0, &mut out);
        assert!(out.is_empty());
        // Diagonal from the corner (1, 0): both edges meeting there, tie broken by index.
        set.neighbors(Vec2::new(2.0, -1.0), 9.0, &mut out);
        assert_eq!(out.iter().map(|e| e.1).collect::<Vec<_>>(), [0, 1]);
    }

    #[test]
    fn containment_and_visibility() {
        let mut set = ObstacleSet::new();
        set.add(&square(true), ObstacleKind::Solid).unwrap();
        assert!(set.contains_point(Vec2::new(0.5, 0.5)));
        assert!(!set.contains_point(Vec2::new(1.5, 0.5)));
        assert!(!set.segment_clear(Vec2::new(-1.0, 0.5), Vec2::new(2.0, 0.5), 0.0));
        assert!(set.segment_clear(Vec2::new(-1.0, 1.5), Vec2::new(2.0, 1.5), 0.0));
        // Clearance widens the walls: the top edge lies 0.5 m below the segment.
        assert!(set.segment_clear(Vec2::new(-1.0, 1.5), Vec2::new(2.0, 1.5), 0.4));
        assert!(!set.segment_clear(Vec2::new(-1.0, 1.5), Vec2::new(2.0, 1.5), 0.6));
        // Diagonal past the corner (1, 1) at distance √2 / 2 ≈ 0.707.
        assert!(set.segment_clear(Vec2::new(1.0, 2.0), Vec2::new(2.0, 1.0), 0.7));
        assert!(!set.segment_clear(Vec2::new(1.0, 2.0), Vec2::new(2.0, 1.0), 0.71));
        assert!(ObstacleSet::new().segment_clear(Vec2::ZERO, Vec2::X, 1.0));
        // The nearest edge within a range, through the index.
        assert!((set.distance_to_edges_near(Vec2::new(0.5, -0.5), 3.0) - 0.5).abs() < 1e-6);
        assert_eq!(
            set.distance_to_edges_near(Vec2::new(10.0, 10.0), 3.0),
            f32::INFINITY
        );
    }

    #[test]
    fn rays_stop_at_the_first_edge_from_either_side() {
        let mut set = ObstacleSet::new();
        set.add(&square(true), ObstacleKind::Solid).unwrap();
        let hit = set.cast_ray(Vec2::new(-2.0, 0.5), Vec2::X, 10.0).unwrap();
        assert!((hit.distance - 2.0).abs() < 1e-6, "{hit:?}");
        assert_eq!(hit.edge, 3, "the left edge runs from vertex 3 to vertex 0");
        // From inside, the far wall.
        let hit = set.cast_ray(Vec2::new(0.5, 0.5), Vec2::X, 10.0).unwrap();
        assert!((hit.distance - 0.5).abs() < 1e-6);
        assert_eq!(hit.edge, 1);
        // Out of range, pointing away, and past the corner.
        assert_eq!(set.cast_ray(Vec2::new(-2.0, 0.5), Vec2::X, 1.5), None);
        assert_eq!(set.cast_ray(Vec2::new(-2.0, 0.5), -Vec2::X, 10.0), None);
        assert_eq!(set.cast_ray(Vec2::new(-2.0, 1.5), Vec2::X, 10.0), None);
        assert_eq!(ObstacleSet::new().cast_ray(Vec2::ZERO, Vec2::X, 10.0), None);
        // Along an edge: it is met where it begins.
        let hit = set.cast_ray(Vec2::new(-1.0, 0.0), Vec2::X, 10.0).unwrap();
        assert!((hit.distance - 1.0).abs() < 1e-6, "{hit:?}");
    }
}
