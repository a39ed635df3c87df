//! Static polygonal obstacles: validation, RVO2's vertex preprocessing, and a spatial index.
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

use crate::math::{abs_sq, det, dot, left_of, normalize, scale};
use crate::params::limits;
use glam::Vec2;
use parry2d::bounding_volume::Aabb;
use parry2d::partitioning::{Bvh, BvhBuildStrategy};
use parry2d::query::Ray;
use std::fmt;

/// Which side of a polygon agents keep to.
///
/// A solid obstacle (a pillar, a block) lists its vertices counter-clockwise; an enclosing
/// boundary (the walls of a room, agents inside) lists them clockwise, as in RVO2. Agents
/// are repelled from the right-hand side of every edge, so the wrong winding would turn an
/// obstacle inside out: a polygon whose winding disagrees with its kind is refused
/// ([`ObstacleError`]). A two-vertex obstacle is a thin wall, repulsive on both sides.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum ObstacleKind {
    /// Agents stay outside; vertices counter-clockwise.
    Solid,
    /// Agents stay inside; vertices clockwise.
    Boundary,
}

impl ObstacleKind {
    /// The winding this kind requires.
    pub fn winding(self) -> Winding {
        match self {
            ObstacleKind::Solid => Winding::CounterClockwise,
            ObstacleKind::Boundary => Winding::Clockwise,
        }
    }
}

/// The orientation of a polygon's vertex list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Winding {
    /// Positive signed area.
    CounterClockwise,
    /// Negative signed area.
    Clockwise,
}

impl fmt::Display for Winding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Winding::CounterClockwise => "counter-clockwise",
            Winding::Clockwise => "clockwise",
        })
    }
}

/// Why a polygon cannot be an obstacle.
#[derive(Clone, Debug, PartialEq)]
pub enum ObstacleError {
    /// Fewer than two vertices (or fewer than three for a boundary).
    TooFewVertices {
        /// Vertices given.
        got: usize,
        /// Vertices needed.
        min: usize,
    },
    /// A coordinate is NaN or infinite.
    NonFiniteVertex {
        /// Index of the vertex.
        index: usize,
    },
    /// A coordinate lies beyond ±[`limits::COORDINATE`](crate::params::limits::COORDINATE) m.
    VertexOutOfRange {
        /// Index of the vertex.
        index: usize,
    },
    /// An edge is shorter than [`limits::MIN_EDGE`](crate::params::limits::MIN_EDGE) m.
    ShortEdge {
        /// Index of the edge's first vertex.
        index: usize,
    },
    /// A vertex appears twice.
    RepeatedVertex {
        /// First occurrence.
        first: usize,
        /// Repetition.
        second: usize,
    },
    /// The polygon has (numerically) zero area.
    ZeroArea,
    /// The winding disagrees with the kind of obstacle.
    WrongWinding {
        /// The winding the kind requires.
        expected: Winding,
        /// The winding of the vertex list.
        got: Winding,
    },
    /// Two edges cross.
    SelfIntersecting {
        /// Index of the first vertex of one crossing edge.
        edge_a: usize,
        /// Index of the first vertex of the other.
        edge_b: usize,
    },
}

impl fmt::Display for ObstacleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ObstacleError::TooFewVertices { got, min } => {
                write!(f, "an obstacle needs at least {min} vertices, got {got}")
            }
            ObstacleError::NonFiniteVertex { index } => {
                write!(f, "vertex {index} is not finite")
            }
            ObstacleError::VertexOutOfRange { index } => write!(
                f,
                "vertex {index} lies beyond ±{} m, the extent of a world",
                limits::COORDINATE
            ),
            ObstacleError::ShortEdge { index } => {
                write!(f, "edge {index} is shorter than {} m", limits::MIN_EDGE)
            }
            ObstacleError::RepeatedVertex { first, second } => {
                write!(f, "vertex {second} repeats vertex {first}")
            }
            ObstacleError::ZeroArea => write!(f, "the polygon has zero area"),
            ObstacleError::WrongWinding { expected, got } => write!(
                f,
                "the vertices run {got}; this obstacle must be {expected} \
                 (solid obstacles counter-clockwise, enclosing boundaries clockwise)"
            ),
            ObstacleError::SelfIntersecting { edge_a, edge_b } => {
                write!(
                    f,
                    "edges {edge_a} and {edge_b} cross (self-intersecting polygon)"
                )
            }
        }
    }
}

impl std::error::Error for ObstacleError {}

/// Twice the signed area of a polygon (positive when counter-clockwise).
pub fn signed_area2(vertices: &[Vec2]) -> f64 {
    let n = vertices.len();
    (0..n)
        .map(|i| {
            let a = vertices[i].as_dvec2();
            let b = vertices[(i + 1) % n].as_dvec2();
            a.x * b.y - a.y * b.x
        })
        .sum()
}

fn segments_cross(a0: Vec2, a1: Vec2, b0: Vec2, b1: Vec2) -> bool {
    let (a0, a1, b0, b1) = (a0.as_dvec2(), a1.as_dvec2(), b0.as_dvec2(), b1.as_dvec2());
    let orient = |p: glam::DVec2, q: glam::DVec2, r: glam::DVec2| (q - p).perp_dot(r - p);
    let d1 = orient(b0, b1, a0);
    let d2 = orient(b0, b1, a1);
    let d3 = orient(a0, a1, b0);
    let d4 = orient(a0, a1, b1);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    // Touching or collinear overlap also makes the polygon non-simple.
    let on = |p: glam::DVec2, q: glam::DVec2, r: glam::DVec2, d: f64| {
        d == 0.0
            && r.x >= p.x.min(q.x)
            && r.x <= p.x.max(q.x)
            && r.y >= p.y.min(q.y)
            && r.y <= p.y.max(q.y)
    };
    on(b0, b1, a0, d1) || on(b0, b1, a1, d2) || on(a0, a1, b0, d3) || on(a0, a1, b1, d4)
}

/// The first vertex that repeats an earlier one, as (the earliest equal vertex, it): the
/// same answer as comparing every vertex with all before it, in O(n log n).
fn first_repeat(vertices: &[Vec2]) -> Option<(usize, usize)> {
    // `+ 0.0` makes -0 and 0 one key, as `==` does.
    let key = |i: usize| {
        let v = vertices[i];
        ((v.x + 0.0).to_bits(), (v.y + 0.0).to_bits())
    };
    let mut order: Vec<usize> = (0..vertices.len()).collect();
    order.sort_unstable_by_key(|&i| (key(i), i));
    order
        .chunk_by(|&i, &j| key(i) == key(j))
        .filter(|group| group.len() > 1)
        .map(|group| (group[0], group[1]))
        .min_by_key(|&(_, second)| second)
}

/// The first pair of non-adjacent edges that cross or touch, as (a, b) with a < b, edge
/// `i` running from vertex `i` to the next: the same answer as testing every pair in
/// order. A sweep along x tests only edges whose x-ranges overlap, so a polygon of
/// 100 000 vertices is checked in O(n log n) plus the pairs it must test.
fn first_crossing(vertices: &[Vec2]) -> Option<(usize, usize)> {
    let n = vertices.len();
    let ends = |i: usize| (vertices[i], vertices[(i + 1) % n]);
    let x_range = |i: usize| {
        let (a, b) = ends(i);
        (a.x.min(b.x), a.x.max(b.x))
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_unstable_by(|&i, &j| x_range(i).0.total_cmp(&x_range(j).0).then(i.cmp(&j)));
    let mut active: Vec<usize> = Vec::new();
    let mut first: Option<(usize, usize)> = None;
    for &i in &order {
        let lo = x_range(i).0;
        active.retain(|&j| x_range(j).1 >= lo);
        let (p, q) = ends(i);
        let (y_lo, y_hi) = (p.y.min(q.y), p.y.max(q.y));
        for &j in &active {
            let (a, b) = (i.min(j), i.max(j));
            // Adjacent edges share a vertex by construction; skip them.
            if b == a + 1 || (a == 0 && b == n - 1) || first.is_some_and(|f| f <= (a, b)) {
                continue;
            }
            let (r, s) = ends(j);
            if r.y.max(s.y) < y_lo || r.y.min(s.y) > y_hi {
                continue;
            }
            let ((a0, a1), (b0, b1)) = (ends(a), ends(b));
            if segments_cross(a0, a1, b0, b1) {
                first = Some((a, b));
            }
        }
        active.push(i);
    }
    first
}

/// Checks a vertex list for use as an obstacle of the given kind.
pub fn validate_polygon(vertices: &[Vec2], kind: ObstacleKind) -> Result<(), ObstacleError> {
    let min = match kind {
        ObstacleKind::Solid => 2,
        ObstacleKind::Boundary => 3,
    };
    if vertices.len() < min {
        return Err(ObstacleError::TooFewVertices {
            got: vertices.len(),
            min,
        });
    }
    if let Some(index) = vertices.iter().position(|v| !v.is_finite()) {
        return Err(ObstacleError::NonFiniteVertex { index });
    }
    let bound = limits::COORDINATE;
    if let Some(index) = vertices
        .iter()
        .position(|v| v.x.abs() > bound || v.y.abs() > bound)
    {
        return Err(ObstacleError::VertexOutOfRange { index });
    }
    if let Some((first, second)) = first_repeat(vertices) {
        return Err(ObstacleError::RepeatedVertex { first, second });
    }
    let n = vertices.len();
    let edges = if n == 2 { 1 } else { n };
    if let Some(index) = (0..edges).find(|&i| {
        let (a, b) = (vertices[i].as_dvec2(), vertices[(i + 1) % n].as_dvec2());
        a.distance(b) < limits::MIN_EDGE as f64
    }) {
        return Err(ObstacleError::ShortEdge { index });
    }
    if vertices.len() == 2 {
        return Ok(());
    }
    // A bow tie is reported as crossing itself, before its winding or area say anything.
    if let Some((edge_a, edge_b)) = first_crossing(vertices) {
        return Err(ObstacleError::SelfIntersecting { edge_a, edge_b });
    }
    let area2 = signed_area2(vertices);
    let extent = vertices
        .iter()
        .fold(0.0f64, |m, v| m.max(v.x.abs() as f64).max(v.y.abs() as f64))
        .max(1.0);
    if area2.abs() <= 1e-9 * extent * extent {
        return Err(ObstacleError::ZeroArea);
    }
    let got = if area2 > 0.0 {
        Winding::CounterClockwise
    } else {
        Winding::Clockwise
    };
    if got != kind.winding() {
        return Err(ObstacleError::WrongWinding {
            expected: kind.winding(),
            got,
        });
    }
    Ok(())
}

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

/// All static obstacles of a world, preprocessed and indexed.
///
/// Two bounding volume hierarchies index them: one over every edge (the obstacle-neighbour,
/// distance, line-of-sight and ray queries) and one over every solid polygon's bounding box
/// (point containment). Adding a polygon inserts its leaves into both, at a cost that grows
/// with the logarithm of the set's size; [`ObstacleSet::add_all`] builds both at once.
#[derive(Clone, Default)]
pub struct ObstacleSet {
    vertices: Vec<ObstacleVertex>,
    polygons: Vec<(ObstacleKind, std::ops::Range<u32>)>,
    /// Bounding box of each polygon, (min, max) in m.
    bounds: Vec<(Vec2, Vec2)>,
    /// The edges: leaf `i` is the edge leaving vertex `i`.
    bvh: Option<Bvh>,
    /// The solid polygons with three or more vertices: leaf `i` is polygon `i`'s box.
    solids: Option<Bvh>,
    /// The enclosing boundaries (a point outside one is in its walls, whatever its box).
    boundaries: Vec<u32>,
}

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

    /// Validates and adds a polygon; returns its index among the obstacles.
    pub fn add(&mut self, vertices: &[Vec2], kind: ObstacleKind) -> Result<usize, ObstacleError> {
        validate_polygon(vertices, kind)?;
        let id = self.push_polygon(vertices, kind);
        let edges = self.polygons[id as usize].1.clone();
        let bvh = self.bvh.get_or_insert_with(Bvh::new);
        for e in edges {
            let (a, b) = edge_of(&self.vertices, e);
            bvh.insert(Aabb::new(a.min(b), a.max(b)), e);
        }
        if let Some(leaf) = self.solid_leaf(id) {
            self.solids.get_or_insert_with(Bvh::new).insert(leaf, id);
        }
        Ok(id as usize)
    }

    /// Validates every polygon, then adds them all and builds the indexes once: the way to
    /// load a scene's thousands of obstacles. Returns the index of the first one added; on
    /// an error, nothing is added and the error comes with the polygon's position in
    /// `polygons`.
    pub fn add_all<'a>(
        &mut self,
        polygons: impl IntoIterator<Item = (&'a [Vec2], ObstacleKind)>,
    ) -> Result<usize, (usize, ObstacleError)> {
        let polygons: Vec<(&[Vec2], ObstacleKind)> = polygons.into_iter().collect();
        for (i, (vertices, kind)) in polygons.iter().enumerate() {
            validate_polygon(vertices, *kind).map_err(|e| (i, e))?;
        }
        let first = self.polygons.len();
        for (vertices, kind) in polygons {
            self.push_polygon(vertices, kind);
        }
        self.rebuild_index();
        Ok(first)
    }

    /// Appends a validated polygon's vertices and records; returns its index. The indexes
    /// are not touched.
    fn push_polygon(&mut self, vertices: &[Vec2], kind: ObstacleKind) -> u32 {
        let id = self.polygons.len() as u32;
        let base = self.vertices.len() as u32;
        let n = vertices.len();
        for i in 0..n {
            let prev = if i == 0 { n - 1 } else { i - 1 };
            let next = if i == n - 1 { 0 } else { i + 1 };
            let is_convex = n == 2 || left_of(vertices[prev], vertices[i], vertices[next]) >= 0.0;
            self.vertices.push(ObstacleVertex {
                point: vertices[i],
                unit_dir: normalize(vertices[next] - vertices[i]),
                next: base + next as u32,
                prev: base + prev as u32,
                is_convex,
                obstacle: id,
            });
        }
        self.polygons.push((kind, base..base + n as u32));
        let lo = vertices
            .iter()
            .copied()
            .fold(Vec2::splat(f32::INFINITY), Vec2::min);
        let hi = vertices
            .iter()
            .copied()
            .fold(Vec2::splat(f32::NEG_INFINITY), Vec2::max);
        self.bounds.push((lo, hi));
        if kind == ObstacleKind::Boundary {
            self.boundaries.push(id);
        }
        id
    }

    /// The containment index's leaf for polygon `id`: its box, if it is a solid with an
    /// inside (three or more vertices).
    fn solid_leaf(&self, id: u32) -> Option<Aabb> {
        let (kind, range) = &self.polygons[id as usize];
        let (lo, hi) = self.bounds[id as usize];
        (*kind == ObstacleKind::Solid && range.len() >= 3).then(|| Aabb::new(lo, hi))
    }

    /// Builds both indexes from scratch.
    fn rebuild_index(&mut self) {
        let leaves: Vec<Aabb> = (0..self.vertices.len() as u32)
            .map(|e| {
                let (a, b) = edge_of(&self.vertices, e);
                Aabb::new(a.min(b), a.max(b))
            })
            .collect();
        self.bvh = Some(Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves));
        let mut solids = Bvh::new();
        for id in 0..self.polygons.len() as u32 {
            if let Some(leaf) = self.solid_leaf(id) {
                solids.insert(leaf, id);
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
        let found = solids.intersect_aabb(&query).any(in_polygon);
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
            let v = &self.vertices[leaf as usize];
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
            let v1 = &self.vertices[leaf as usize];
            let p1 = v1.point;
            let p2 = self.vertices[v1.next as usize].point;
            let agent_left_of_line = left_of(p1, p2, position);
            let dist_sq_line = agent_left_of_line * agent_left_of_line / abs_sq(p2 - p1);
            if !(dist_sq_line < range_sq && agent_left_of_line < 0.0) {
                continue;
            }
            let dist_sq = rvo_segment_distance_sq(position, p1, p2);
            if dist_sq < range_sq {
                insert_sorted(out, (dist_sq, leaf));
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

/// Whether the segment `a–b` meets the box `[lo, hi]` (slab test).
fn segment_meets_box(a: Vec2, b: Vec2, lo: Vec2, hi: Vec2) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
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
fn segments_cross_properly(a: Vec2, b: Vec2, p: Vec2, q: Vec2) -> bool {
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

impl ObstacleSet {
    /// Whether the segment `a–b` keeps at least `clearance` (m) from every obstacle edge: no
    /// edge crosses it and none comes nearer than `clearance`. With `clearance = 0` this is
    /// plain line of sight (an edge that only touches the segment does not block it). Only
    /// the edges whose boxes the widened segment meets are tested.
    pub fn segment_clear(&self, a: Vec2, b: Vec2, clearance: f32) -> bool {
        let Some(bvh) = &self.bvh else { return true };
        if self.vertices.is_empty() {
            return true;
        }
        let c = clearance.max(0.0);
        let c_sq = c * c;
        let pad = Vec2::splat(c);
        let mut candidates =
            bvh.leaves(|node| segment_meets_box(a, b, node.mins() - pad, node.maxs() + pad));
        !candidates.any(|leaf| {
            let v = &self.vertices[leaf as usize];
            let (p, q) = (v.point, self.vertices[v.next as usize].point);
            segments_cross_properly(a, b, p, q)
                || (c > 0.0 && segment_segment_distance_sq(a, b, p, q) < c_sq)
        })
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
            let v = &self.vertices[leaf as usize];
            let b = self.vertices[v.next as usize].point;
            let (best_t, best_edge) = best.get();
            let t = ray_segment(origin, dir, best_t, v.point, b)?;
            if t < best_t || (t == best_t && leaf < best_edge) {
                best.set((t, leaf));
            }
            Some(t)
        });
        let (distance, edge) = best.get();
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
            for id in solids.intersect_aabb(&Aabb::new(p, p)) {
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
            let v = &self.vertices[leaf as usize];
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

#[cfg(test)]
mod disc_contact_tests {
    use super::*;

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
    fn a_bow_tie_is_reported_as_crossing_itself_whatever_its_winding() {
        // More area on the clockwise side: the winding check alone would say "clockwise".
        let bowtie = [
            Vec2::new(0.0, 0.0),
            Vec2::new(4.0, 3.0),
            Vec2::new(4.0, 0.0),
            Vec2::new(0.0, 1.0),
        ];
        for kind in [ObstacleKind::Solid, ObstacleKind::Boundary] {
            assert_eq!(
                validate_polygon(&bowtie, kind),
                Err(ObstacleError::SelfIntersecting {
                    edge_a: 0,
                    edge_b: 2
                })
            );
        }
    }

    /// Every vertex against all before it: the plain form of [`first_repeat`].
    fn first_repeat_plain(vertices: &[Vec2]) -> Option<(usize, usize)> {
        (1..vertices.len()).find_map(|second| {
            vertices[..second]
                .iter()
                .position(|v| *v == vertices[second])
                .map(|first| (first, second))
        })
    }

    /// Every pair of non-adjacent edges in order: the plain form of [`first_crossing`].
    fn first_crossing_plain(v: &[Vec2]) -> Option<(usize, usize)> {
        let n = v.len();
        (0..n).find_map(|a| {
            (a + 1..n).find_map(|b| {
                let adjacent = b == a + 1 || (a == 0 && b == n - 1);
                (!adjacent && segments_cross(v[a], v[(a + 1) % n], v[b], v[(b + 1) % n]))
                    .then_some((a, b))
            })
        })
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]

        /// Random vertex lists on a small lattice (so that repeats, touching and collinear
        /// overlaps are common) and off it: the sweep and the sort find what the plain
        /// pairwise tests find.
        #[test]
        fn the_fast_polygon_checks_agree_with_the_pairwise_ones(
            points in proptest::collection::vec((-4i32..=4, -4i32..=4, 0u8..4), 3..24),
            scale in proptest::prop_oneof![proptest::strategy::Just(1.0f32), 0.001f32..1000.0],
        ) {
            let v: Vec<Vec2> = points
                .iter()
                .map(|&(x, y, jitter)| {
                    let off = if jitter == 0 { 0.37 } else { 0.0 };
                    Vec2::new(x as f32 + off, y as f32) * scale
                })
                .collect();
            proptest::prop_assert_eq!(first_repeat(&v), first_repeat_plain(&v));
            proptest::prop_assert_eq!(first_crossing(&v), first_crossing_plain(&v));
        }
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
