//! What a valid obstacle polygon is: its kind and winding, and the checks (finite, within
//! the world, no repeated vertex, no short edge, non-zero area, the winding its kind asks
//! for, no crossing edges), each in O(n log n) beside a plain pairwise form in the tests.

use crate::params::limits;
use glam::Vec2;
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
    // Zero against the polygon's own size, not its distance from the origin: a box far out
    // is as solid as one at the origin.
    let (lo, hi) = vertices.iter().fold(
        (
            glam::DVec2::splat(f64::INFINITY),
            glam::DVec2::splat(f64::NEG_INFINITY),
        ),
        |(lo, hi), v| (lo.min(v.as_dvec2()), hi.max(v.as_dvec2())),
    );
    let extent = (hi - lo).max_element().max(1e-3);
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
