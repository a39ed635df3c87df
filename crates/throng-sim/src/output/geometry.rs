//! The walkable area of a scene, as a polygon with holes and as WKT, for trajectory files
//! that analysis tools (PedPy) read.
//!
//! - The outer ring is the scene's first enclosing boundary obstacle if it has one; otherwise
//!   a rectangle around everything the scene contains (agents' starts and goals, spawner
//!   regions, obstacles, recorded positions) with a margin of 5 % of its size, at least 2 m.
//! - Solid obstacles are cut out of it. Obstacles that touch or overlap are merged first, and
//!   a two-vertex wall becomes a 2 cm-wide strip, so the result is a valid polygon. Parts of
//!   obstacles outside the outer ring are simply clipped.
//! - Should the obstacles cut the area in pieces, the largest piece is kept (PedPy needs one
//!   connected polygon).

use geo::{unary_union, Area, BooleanOps, Coord, LineString, Polygon};
use glam::Vec2;
use std::fmt::Write;
use throng_core::ObstacleKind;

/// An axis-aligned box that grows to cover points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Lower-left corner, m.
    pub min: Vec2,
    /// Upper-right corner, m.
    pub max: Vec2,
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds::EMPTY
    }
}

impl Bounds {
    /// Covers nothing.
    pub const EMPTY: Bounds = Bounds {
        min: Vec2::splat(f32::INFINITY),
        max: Vec2::splat(f32::NEG_INFINITY),
    };

    /// Grows to cover `p` (non-finite points are ignored).
    pub fn add(&mut self, p: Vec2) {
        if p.is_finite() {
            self.min = self.min.min(p);
            self.max = self.max.max(p);
        }
    }

    /// Grows to cover `other`.
    pub fn merge(&mut self, other: Bounds) {
        if !other.is_empty() {
            self.add(other.min);
            self.add(other.max);
        }
    }

    /// Whether no point was added.
    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y)
    }

    /// The box grown by `margin` on every side (an empty box becomes one around the origin).
    pub fn expanded(&self, margin: f32) -> Bounds {
        let (min, max) = if self.is_empty() {
            (Vec2::ZERO, Vec2::ZERO)
        } else {
            (self.min, self.max)
        };
        Bounds {
            min: min - Vec2::splat(margin),
            max: max + Vec2::splat(margin),
        }
    }

    /// Width and height, m (zero when empty).
    pub fn size(&self) -> Vec2 {
        if self.is_empty() {
            Vec2::ZERO
        } else {
            self.max - self.min
        }
    }
}

fn ring(points: impl IntoIterator<Item = Vec2>) -> LineString<f64> {
    LineString::from(
        points
            .into_iter()
            .map(|p| Coord {
                x: p.x as f64,
                y: p.y as f64,
            })
            .collect::<Vec<_>>(),
    )
}

/// A 2 cm-wide strip around segment `a–b`, counter-clockwise.
fn strip(a: Vec2, b: Vec2) -> Vec<Vec2> {
    let d = (b - a).normalize_or_zero();
    let n = Vec2::new(-d.y, d.x) * 0.01;
    vec![a - n, b - n, b + n, a + n]
}

/// The walkable area: see the module docs. `content` covers everything that should lie
/// inside when there is no boundary obstacle.
pub fn walkable_area(obstacles: &[(ObstacleKind, Vec<Vec2>)], content: Bounds) -> Polygon<f64> {
    let mut all = content;
    for (_, vertices) in obstacles {
        for &v in vertices {
            all.add(v);
        }
    }
    let outer = obstacles
        .iter()
        .find(|(kind, v)| *kind == ObstacleKind::Boundary && v.len() >= 3)
        .map(|(_, v)| Polygon::new(ring(v.iter().copied()), vec![]))
        .unwrap_or_else(|| {
            let size = all.size();
            let b = all.expanded((0.05 * size.x.max(size.y)).max(2.0));
            Polygon::new(
                ring([
                    b.min,
                    Vec2::new(b.max.x, b.min.y),
                    b.max,
                    Vec2::new(b.min.x, b.max.y),
                ]),
                vec![],
            )
        });
    let solids: Vec<Polygon<f64>> = obstacles
        .iter()
        .filter(|(kind, _)| *kind == ObstacleKind::Solid)
        .filter_map(|(_, v)| match v.len() {
            0 | 1 => None,
            2 => Some(Polygon::new(ring(strip(v[0], v[1])), vec![])),
            _ => Some(Polygon::new(ring(v.iter().copied()), vec![])),
        })
        .collect();
    if solids.is_empty() {
        return outer;
    }
    let holes = unary_union(&solids);
    outer
        .difference(&holes)
        .into_iter()
        .max_by(|a, b| a.unsigned_area().total_cmp(&b.unsigned_area()))
        .unwrap_or(outer)
}

/// The polygon as WKT: `POLYGON ((x y, …), (hole), …)`, every ring closed.
pub fn to_wkt(polygon: &Polygon<f64>) -> String {
    let mut out = String::from("POLYGON (");
    let rings = std::iter::once(polygon.exterior()).chain(polygon.interiors());
    for (i, r) in rings.enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        out.push('(');
        let coords: Vec<Coord<f64>> = r.coords().copied().collect();
        for (k, c) in coords.iter().enumerate() {
            if k > 0 {
                out.push_str(", ");
            }
            let _ = write!(out, "{} {}", c.x, c.y);
        }
        // geo keeps rings closed; make sure of it anyway.
        if coords.len() > 1 && coords.first() != coords.last() {
            let _ = write!(out, ", {} {}", coords[0].x, coords[0].y);
        }
        out.push(')');
    }
    out.push(')');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x: f32, y: f32, s: f32) -> Vec<Vec2> {
        vec![
            Vec2::new(x, y),
            Vec2::new(x + s, y),
            Vec2::new(x + s, y + s),
            Vec2::new(x, y + s),
        ]
    }

    #[test]
    fn solids_become_merged_holes_of_the_bounding_rectangle() {
        let mut content = Bounds::EMPTY;
        content.add(Vec2::new(-50.0, -50.0));
        content.add(Vec2::new(50.0, 50.0));
        let obstacles = vec![
            (ObstacleKind::Solid, square(0.0, 0.0, 10.0)),
            // Overlaps the first: the two must merge into one hole.
            (ObstacleKind::Solid, square(5.0, 5.0, 10.0)),
            (ObstacleKind::Solid, square(-30.0, -30.0, 5.0)),
        ];
        let area = walkable_area(&obstacles, content);
        assert_eq!(area.interiors().len(), 2);
        let expected = 110.0f64 * 110.0 - (100.0 + 100.0 - 25.0) - 25.0;
        assert!((area.unsigned_area() - expected).abs() < 1e-6);
        let wkt = to_wkt(&area);
        assert!(wkt.starts_with("POLYGON (("));
        assert_eq!(wkt.matches('(').count(), 4);
    }

    #[test]
    fn a_boundary_is_the_outer_ring() {
        let room: Vec<Vec2> = square(0.0, 0.0, 20.0).into_iter().rev().collect();
        let obstacles = vec![
            (ObstacleKind::Boundary, room),
            (
                ObstacleKind::Solid,
                vec![Vec2::new(5.0, 0.0), Vec2::new(5.0, 10.0)],
            ),
        ];
        let area = walkable_area(&obstacles, Bounds::EMPTY);
        assert!((area.unsigned_area() - (400.0 - 0.2)).abs() < 1e-3);
    }
}
