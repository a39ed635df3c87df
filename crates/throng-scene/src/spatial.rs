//! Uniform hash grids for the start-position checks: does a disc overlap an earlier agent,
//! or start inside or across an obstacle? Both answer in time proportional to the agents
//! and edges nearby, so a 10 000-agent scene is checked in milliseconds, not O(n²).

use crate::scene::ObstacleSpec;
use std::collections::HashMap;
use throng_core::glam::Vec2;
use throng_core::segment_distance_sq;
use throng_core::ObstacleKind;

/// Discs closer than this fraction of their radii sum (or of the radius, for an edge) are
/// taken as merely touching, so that agents placed exactly side by side are accepted.
const TOUCH: f32 = 1e-5;

fn cell_of(p: Vec2, cell: f32) -> (i32, i32) {
    // `as` saturates, so huge coordinates cannot overflow.
    ((p.x / cell).floor() as i32, (p.y / cell).floor() as i32)
}

fn cells_covering(min: Vec2, max: Vec2, cell: f32) -> impl Iterator<Item = (i32, i32)> {
    let (x0, y0) = cell_of(min, cell);
    let (x1, y1) = cell_of(max, cell);
    (y0..=y1).flat_map(move |y| (x0..=x1).map(move |x| (x, y)))
}

/// How a disc meets an obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Contact {
    /// The centre is inside a solid obstacle, or outside an enclosing boundary.
    Inside {
        /// Index of the obstacle.
        obstacle: usize,
    },
    /// The centre is clear but the disc crosses an edge.
    Overlap {
        /// Index of the obstacle.
        obstacle: usize,
        /// Distance from the centre to the nearest edge, m.
        distance: f32,
    },
}

struct Poly {
    vertices: Vec<Vec2>,
    kind: ObstacleKind,
}

/// The obstacles of a scene, bucketed by bounding box (solids) or always consulted
/// (boundaries, which enclose the agents).
pub(crate) struct ObstacleIndex {
    polys: Vec<Poly>,
    boundaries: Vec<u32>,
    cell: f32,
    cells: HashMap<(i32, i32), Vec<u32>>,
}

/// Even–odd point-in-polygon test.
pub(crate) fn point_in_polygon(vertices: &[Vec2], p: Vec2) -> bool {
    let mut inside = false;
    let n = vertices.len();
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[j]);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

fn bounds(vertices: &[Vec2]) -> (Vec2, Vec2) {
    vertices.iter().fold(
        (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
        |(lo, hi), v| (lo.min(*v), hi.max(*v)),
    )
}

impl ObstacleIndex {
    /// Indexes `obstacles` (already validated) with cells of at least `min_cell` metres.
    pub fn new(obstacles: &[ObstacleSpec], min_cell: f32) -> Self {
        let mut cell = min_cell.max(0.5);
        let boxes: Vec<(Vec2, Vec2)> = obstacles.iter().map(|o| bounds(&o.vertices)).collect();
        // Keep the number of cell entries bounded for very large obstacles.
        loop {
            let entries: f64 = obstacles
                .iter()
                .zip(&boxes)
                .filter(|(o, _)| o.kind == ObstacleKind::Solid)
                .map(|(_, (lo, hi))| {
                    let d = (*hi - *lo) / cell;
                    (d.x as f64 + 2.0) * (d.y as f64 + 2.0)
                })
                .sum();
            if entries <= 2.0e6 {
                break;
            }
            cell *= 2.0;
        }
        let mut index = ObstacleIndex {
            polys: Vec::with_capacity(obstacles.len()),
            boundaries: Vec::new(),
            cell,
            cells: HashMap::new(),
        };
        for (i, (o, (lo, hi))) in obstacles.iter().zip(boxes).enumerate() {
            index.polys.push(Poly {
                vertices: o.vertices.clone(),
                kind: o.kind,
            });
            match o.kind {
                ObstacleKind::Boundary => index.boundaries.push(i as u32),
                ObstacleKind::Solid => {
                    for c in cells_covering(lo, hi, cell) {
                        index.cells.entry(c).or_default().push(i as u32);
                    }
                }
            }
        }
        index
    }

    fn edge_distance(vertices: &[Vec2], p: Vec2) -> f32 {
        let n = vertices.len();
        (0..n)
            .map(|i| segment_distance_sq(p, vertices[i], vertices[(i + 1) % n]))
            .fold(f32::INFINITY, f32::min)
            .sqrt()
    }

    /// How a disc of radius `r` at `p` meets the obstacles: being inside one wins over
    /// overlapping an edge, and lower obstacle indices win ties. `None` when clear.
    pub fn contact(&self, p: Vec2, r: f32) -> Option<Contact> {
        let mut candidates: Vec<u32> =
            cells_covering(p - Vec2::splat(r), p + Vec2::splat(r), self.cell)
                .filter_map(|c| self.cells.get(&c))
                .flatten()
                .chain(&self.boundaries)
                .copied()
                .collect();
        candidates.sort_unstable();
        candidates.dedup();
        let mut overlap = None;
        for i in candidates {
            let poly = &self.polys[i as usize];
            let inside = point_in_polygon(&poly.vertices, p);
            let in_wall = match poly.kind {
                ObstacleKind::Solid => inside,
                ObstacleKind::Boundary => !inside,
            };
            if in_wall {
                return Some(Contact::Inside {
                    obstacle: i as usize,
                });
            }
            if overlap.is_none() {
                let distance = Self::edge_distance(&poly.vertices, p);
                if distance < r * (1.0 - TOUCH) {
                    overlap = Some(Contact::Overlap {
                        obstacle: i as usize,
                        distance,
                    });
                }
            }
        }
        overlap
    }
}

/// Agents placed so far, for overlap queries.
pub(crate) struct DiscHash {
    cell: f32,
    max_radius: f32,
    cells: HashMap<(i32, i32), Vec<u32>>,
    discs: Vec<(Vec2, f32)>,
}

impl DiscHash {
    /// An empty hash for discs of radius at most `max_radius` (m, > 0).
    pub fn new(max_radius: f32) -> Self {
        let max_radius = max_radius.max(1e-3);
        DiscHash {
            cell: 2.0 * max_radius,
            max_radius,
            cells: HashMap::new(),
            discs: Vec::new(),
        }
    }

    /// Adds a disc; its key is the number of discs added before it.
    pub fn insert(&mut self, p: Vec2, r: f32) {
        let key = self.discs.len() as u32;
        self.discs.push((p, r));
        self.cells
            .entry(cell_of(p, self.cell))
            .or_default()
            .push(key);
    }

    /// The earliest disc that a disc of radius `r` at `p` would overlap, with the distance
    /// between the centres (m).
    pub fn overlapping(&self, p: Vec2, r: f32) -> Option<(u32, f32)> {
        let reach = Vec2::splat(r + self.max_radius);
        cells_covering(p - reach, p + reach, self.cell)
            .filter_map(|c| self.cells.get(&c))
            .flatten()
            .filter_map(|&k| {
                let (q, rq) = self.discs[k as usize];
                let d = p.distance(q);
                (d < (r + rq) * (1.0 - TOUCH)).then_some((k, d))
            })
            .min_by_key(|(k, _)| *k)
    }
}

/// Axis-aligned boxes placed so far, for "does this disc touch any of them?" queries.
pub(crate) struct BoxHash {
    cell: f32,
    cells: HashMap<(i32, i32), Vec<u32>>,
    boxes: Vec<(Vec2, Vec2)>,
}

impl BoxHash {
    /// An empty hash with cells of `cell` metres (at least 0.5 m); a box larger than a cell
    /// is listed in every cell it covers.
    pub fn new(cell: f32) -> Self {
        BoxHash {
            cell: if cell.is_finite() { cell.max(0.5) } else { 0.5 },
            cells: HashMap::new(),
            boxes: Vec::new(),
        }
    }

    /// Adds the box `min`–`max`.
    pub fn insert(&mut self, min: Vec2, max: Vec2) {
        let key = self.boxes.len() as u32;
        self.boxes.push((min, max));
        for c in cells_covering(min, max, self.cell) {
            self.cells.entry(c).or_default().push(key);
        }
    }

    /// Whether the disc of radius `r` at `p` overlaps a box: its centre is nearer than `r`
    /// to the box (strictly, so that a disc merely touching a box does not count).
    pub fn overlaps_disc(&self, p: Vec2, r: f32) -> bool {
        cells_covering(p - Vec2::splat(r), p + Vec2::splat(r), self.cell)
            .filter_map(|c| self.cells.get(&c))
            .flatten()
            .any(|&k| {
                let (lo, hi) = self.boxes[k as usize];
                p.distance_squared(p.clamp(lo, hi)) < r * r
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(lo: f32, hi: f32) -> Vec<Vec2> {
        vec![
            Vec2::new(lo, lo),
            Vec2::new(hi, lo),
            Vec2::new(hi, hi),
            Vec2::new(lo, hi),
        ]
    }

    #[test]
    fn discs_overlap_only_when_closer_than_their_radii() {
        let mut h = DiscHash::new(0.5);
        h.insert(Vec2::ZERO, 0.5);
        h.insert(Vec2::new(3.0, 0.0), 0.5);
        // Exactly touching is accepted.
        assert_eq!(h.overlapping(Vec2::new(1.0, 0.0), 0.5), None);
        let (k, d) = h.overlapping(Vec2::new(2.2, 0.0), 0.5).unwrap();
        assert_eq!(k, 1);
        assert!((d - 0.8).abs() < 1e-6);
        // Across a cell boundary in negative coordinates.
        assert_eq!(
            h.overlapping(Vec2::new(-0.9, -0.1), 0.5).map(|o| o.0),
            Some(0)
        );
    }

    #[test]
    fn discs_touch_boxes_only_when_nearer_than_their_radius() {
        let mut h = BoxHash::new(1.0);
        h.insert(Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0));
        h.insert(Vec2::new(-10.0, 5.0), Vec2::new(10.0, 6.0));
        assert!(h.overlaps_disc(Vec2::new(0.5, 0.5), 0.1), "inside");
        assert!(h.overlaps_disc(Vec2::new(1.5, 0.5), 0.6));
        assert!(!h.overlaps_disc(Vec2::new(1.5, 0.5), 0.5), "touching only");
        assert!(
            h.overlaps_disc(Vec2::new(-9.0, 4.5), 0.6),
            "a box over many cells"
        );
        assert!(!h.overlaps_disc(Vec2::new(3.0, 3.0), 1.0));
    }

    #[test]
    fn obstacle_contacts_tell_inside_from_overlap() {
        let obstacles = vec![
            ObstacleSpec {
                vertices: square(0.0, 2.0),
                kind: ObstacleKind::Solid,
            },
            ObstacleSpec {
                vertices: {
                    let mut v = square(-10.0, 10.0);
                    v.reverse();
                    v
                },
                kind: ObstacleKind::Boundary,
            },
        ];
        let index = ObstacleIndex::new(&obstacles, 1.0);
        assert_eq!(
            index.contact(Vec2::new(1.0, 1.0), 0.3),
            Some(Contact::Inside { obstacle: 0 })
        );
        assert!(matches!(
            index.contact(Vec2::new(2.1, 1.0), 0.3),
            Some(Contact::Overlap { obstacle: 0, .. })
        ));
        assert_eq!(index.contact(Vec2::new(5.0, 5.0), 0.3), None);
        // Outside the enclosing boundary means inside its walls.
        assert_eq!(
            index.contact(Vec2::new(20.0, 0.0), 0.3),
            Some(Contact::Inside { obstacle: 1 })
        );
        assert!(matches!(
            index.contact(Vec2::new(9.9, 0.0), 0.3),
            Some(Contact::Overlap { obstacle: 1, .. })
        ));
    }
}
