//! A test case's obstacles: the fixed shapes (`obstacle`, `circleObstacle`,
//! `orientedBoxObstacle`, `polygonObstacle`) as counter-clockwise polygons, and the boxes of
//! each `obstacleRegion`, placed as SteerSuite places them.
//!
//! SteerSuite's reader first puts every fixed obstacle in a spatial database, then places
//! each box of a region in turn: its centre is drawn uniformly from the region shrunk by
//! the box's side `obstacleSize` on every side, and drawn again while a disc of radius
//! `obstacleSize` about it touches an obstacle already in the database; after 10 000 draws
//! it gives up. The disc reaches `obstacleSize` from the centre while a box's corner reaches
//! only `obstacleSize / √2`, so boxes never overlap one another or a fixed obstacle. (In
//! SteerSuite's code the boxes of one region share one record, whose bounds are those of the
//! latest box, so only that one is tested; Throng tests every box placed before, which is
//! what the placement means.) Agents are not in the database then, so boxes may land on
//! agents placed at fixed positions, as in SteerSuite.

use super::xml::{elements, Reader, XResult};
use super::PLACEMENT_TRIES;
use crate::generators::random_point;
use crate::limits::{self, Limit};
use crate::rng::Rng;
use crate::scene::ObstacleSpec;
use crate::validate::{check_polygon, contact, obstacle_set};
use roxmltree::Node;
use std::f32::consts::PI;
use throng_core::glam::Vec2;
use throng_core::{DiscIndex, ObstacleKind};

/// Angles (`thetaY`), degrees.
const ANGLE: Limit = Limit {
    min: -1e6,
    min_open: false,
    max: 1e6,
    unit: "degrees",
};

/// Most boxes one `obstacleRegion` may place.
const MAX_REGION_BOXES: u64 = 1_000_000;

/// The obstacles read so far, with the names messages give them.
#[derive(Default)]
pub(crate) struct Obstacles {
    pub specs: Vec<ObstacleSpec>,
    pub names: Vec<String>,
}

impl Obstacles {
    fn push(
        &mut self,
        r: &Reader<'_>,
        node: Node<'_, '_>,
        field: &str,
        vertices: Vec<Vec2>,
        name: String,
    ) -> XResult<()> {
        check_polygon(&vertices, ObstacleKind::Solid).map_err(|m| r.err(node, field, m))?;
        self.specs.push(ObstacleSpec {
            vertices,
            kind: ObstacleKind::Solid,
        });
        self.names.push(name);
        Ok(())
    }
}

/// An `obstacleRegion`, read but not yet placed.
pub(crate) struct Region<'n, 'i> {
    node: Node<'n, 'i>,
    field: String,
    count: u64,
    size: f32,
    min: Vec2,
    max: Vec2,
    /// The random stream of its boxes.
    stream: u64,
}

fn rect(min: Vec2, max: Vec2) -> Vec<Vec2> {
    vec![min, Vec2::new(max.x, min.y), max, Vec2::new(min.x, max.y)]
}

/// Twice the signed area (positive for counter-clockwise).
fn area2(v: &[Vec2]) -> f32 {
    (0..v.len())
        .map(|i| v[i].perp_dot(v[(i + 1) % v.len()]))
        .sum()
}

/// Reads a fixed obstacle element into `out`; `false` when `node` is not one.
pub(crate) fn read_fixed(
    r: &Reader<'_>,
    node: Node<'_, '_>,
    field: &str,
    out: &mut Obstacles,
) -> XResult<bool> {
    let name = node.tag_name().name();
    let label = format!("the {name} at line {}", r.line(node));
    let vertices = match name {
        "obstacle" => {
            let (min, max) = r.bounds(node, field, true)?;
            rect(min, max)
        }
        "circleObstacle" => circle(r, node, field)?,
        "orientedBoxObstacle" => oriented_box(r, node, field)?,
        "polygonObstacle" => polygon(r, node, field)?,
        _ => return Ok(false),
    };
    out.push(r, node, field, vertices, label)?;
    Ok(true)
}

/// A fixed position for an obstacle.
fn position(r: &Reader<'_>, node: Node<'_, '_>, field: &str) -> XResult<Vec2> {
    let pos = r.req(node, "position", field)?;
    let name = node.tag_name().name();
    r.xz(pos, &format!("{field}.position"))?
        .ok_or_else(|| r.err(pos, field, format!("a {name} needs a fixed position")))
}

/// A regular polygon circumscribing the circle, so that the true circle is never entered.
fn circle(r: &Reader<'_>, node: Node<'_, '_>, field: &str) -> XResult<Vec<Vec2>> {
    let radius = r.number_in(node, "radius", field, &limits::POSITIVE_LENGTH)?;
    let center = position(r, node, field)?;
    let sides = ((2.0 * PI * radius / 0.25).ceil() as usize).clamp(12, 64);
    let outer = radius / (PI / sides as f32).cos();
    Ok((0..sides)
        .map(|k| {
            let a = k as f32 * 2.0 * PI / sides as f32;
            center + outer * Vec2::new(a.cos(), a.sin())
        })
        .collect())
}

/// A box of `size` turned by `thetaY` degrees about the vertical.
fn oriented_box(r: &Reader<'_>, node: Node<'_, '_>, field: &str) -> XResult<Vec<Vec2>> {
    let theta = r
        .opt_number_in(node, "thetaY", field, &ANGLE)?
        .unwrap_or(0.0)
        .to_radians();
    let size = r.req(node, "size", field)?;
    let size_field = format!("{field}.size");
    let half = Vec2::new(
        r.number_in(size, "x", &size_field, &limits::POSITIVE_LENGTH)?,
        r.number_in(size, "z", &size_field, &limits::POSITIVE_LENGTH)?,
    ) / 2.0;
    let center = position(r, node, field)?;
    // A turn by theta about +y takes (x, z) to (x cos + z sin, −x sin + z cos).
    let (s, c) = theta.sin_cos();
    let turn = |p: Vec2| center + Vec2::new(p.x * c + p.y * s, -p.x * s + p.y * c);
    let mut vertices: Vec<Vec2> = rect(-half, half).into_iter().map(turn).collect();
    if area2(&vertices) < 0.0 {
        vertices.reverse();
    }
    Ok(vertices)
}

/// The vertex list, put in counter-clockwise order whatever its winding in the file.
fn polygon(r: &Reader<'_>, node: Node<'_, '_>, field: &str) -> XResult<Vec<Vec2>> {
    let mut vertices = Vec::new();
    for (k, v) in elements(node)
        .filter(|c| c.tag_name().name() == "vertex")
        .enumerate()
    {
        let p = r
            .xz(v, &format!("{field}.vertex[{k}]"))?
            .ok_or_else(|| r.err(v, field, "polygon vertices cannot be random"))?;
        vertices.push(p);
    }
    if node.attribute("isClosed") == Some("false") {
        r.warn(format!(
            "{field} (line {}) is an open polyline; Throng closes it into a polygon",
            r.line(node)
        ));
    }
    if area2(&vertices) < 0.0 {
        vertices.reverse();
    }
    Ok(vertices)
}

/// Reads an `obstacleRegion`; its boxes are placed by [`place_regions`].
pub(crate) fn read_region<'n, 'i>(
    r: &Reader<'_>,
    node: Node<'n, 'i>,
    field: &str,
    stream: u64,
) -> XResult<Region<'n, 'i>> {
    let count = r.count_in(node, "numObstacles", field, MAX_REGION_BOXES)?;
    let size = r.number_in(node, "obstacleSize", field, &limits::POSITIVE_LENGTH)?;
    let bounds = r.req(node, "regionBounds", field)?;
    let (min, max) = r.bounds(bounds, &format!("{field}.regionBounds"), false)?;
    Ok(Region {
        node,
        field: field.to_string(),
        count,
        size,
        min,
        max,
        stream,
    })
}

/// The interval of centres `lo..hi` shrunk by `margin` at both ends; its midpoint when
/// that leaves nothing.
pub(crate) fn shrink(lo: Vec2, hi: Vec2, margin: f32) -> (Vec2, Vec2) {
    let (a, b) = (lo + margin, hi - margin);
    let mid = (lo + hi) / 2.0;
    (
        Vec2::new(
            if a.x <= b.x { a.x } else { mid.x },
            if a.y <= b.y { a.y } else { mid.y },
        ),
        Vec2::new(
            if a.x <= b.x { b.x } else { mid.x },
            if a.y <= b.y { b.y } else { mid.y },
        ),
    )
}

/// The boxes of the regions placed so far, for "does this disc touch any of them?": their
/// centres in a [`DiscIndex`], each with the radius of its circumscribed circle.
struct PlacedBoxes {
    centres: DiscIndex,
    boxes: Vec<(Vec2, Vec2)>,
    /// The largest circumscribed radius, m.
    widest: f32,
}

impl PlacedBoxes {
    /// No boxes yet; the largest will have sides of about `side` m.
    fn new(side: f32) -> Self {
        PlacedBoxes {
            centres: DiscIndex::with_cell(2.0 * side),
            boxes: Vec::new(),
            widest: 0.0,
        }
    }

    /// Adds the box `min`–`max`.
    fn insert(&mut self, min: Vec2, max: Vec2) {
        let radius = (max - min).length() / 2.0;
        self.widest = self.widest.max(radius);
        self.centres.insert((min + max) / 2.0, radius);
        self.boxes.push((min, max));
    }

    /// Whether the disc of radius `r` at `p` overlaps a box: its centre is nearer than `r`
    /// to the box (strictly, so that a disc merely touching a box does not count).
    fn overlaps_disc(&self, p: Vec2, r: f32) -> bool {
        let mut hit = false;
        // A box the disc meets has its centre within r + its circumscribed radius (a
        // little more, for rounding; the exact test follows).
        let reach = (r + self.widest) * (1.0 + 1e-4);
        self.centres.for_each_within(p, reach, |k, _| {
            if let Some(&(lo, hi)) = self.boxes.get(k as usize) {
                hit |= p.distance_squared(p.clamp(lo, hi)) < r * r;
            }
        });
        hit
    }
}

/// Places the boxes of every region, in file order, after the fixed obstacles in `out`.
pub(crate) fn place_regions(
    r: &Reader<'_>,
    regions: &[Region<'_, '_>],
    seed: u64,
    out: &mut Obstacles,
) -> XResult<()> {
    if regions.is_empty() {
        return Ok(());
    }
    let fixed = obstacle_set(&out.specs).map_err(|(i, e)| {
        r.err(
            regions[0].node,
            &regions[0].field,
            format!("{}: {e}", out.names.get(i).map_or("an obstacle", |n| n)),
        )
    })?;
    let widest = regions.iter().map(|g| g.size).fold(0.0f32, f32::max);
    let mut boxes = PlacedBoxes::new(widest);
    for region in regions {
        let line = r.line(region.node);
        let mut rng = Rng::new(seed, region.stream);
        let half = Vec2::splat(region.size / 2.0);
        let (lo, hi) = shrink(region.min, region.max, region.size);
        let clear = |c: Vec2, boxes: &PlacedBoxes| {
            contact(&fixed, c, region.size).is_none() && !boxes.overlaps_disc(c, region.size)
        };
        for k in 0..region.count {
            let Some(c) = (0..PLACEMENT_TRIES)
                .map(|_| random_point(&mut rng, lo, hi))
                .find(|c| clear(*c, &boxes))
            else {
                return Err(r.err(
                    region.node,
                    &region.field,
                    format!(
                        "could not place box {} of {} (side {} m) clear of the other \
                         obstacles after {PLACEMENT_TRIES} tries, where SteerSuite gives up \
                         too: lower numObstacles or obstacleSize, or widen regionBounds",
                        k + 1,
                        region.count,
                        region.size
                    ),
                ));
            };
            boxes.insert(c - half, c + half);
            out.push(
                r,
                region.node,
                &region.field,
                rect(c - half, c + half),
                format!("box {k} of the obstacleRegion at line {line}"),
            )?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discs_touch_boxes_only_when_nearer_than_their_radius() {
        let mut h = PlacedBoxes::new(1.0);
        h.insert(Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0));
        h.insert(Vec2::new(-10.0, 5.0), Vec2::new(10.0, 6.0));
        assert!(h.overlaps_disc(Vec2::new(0.5, 0.5), 0.1), "inside");
        assert!(h.overlaps_disc(Vec2::new(1.5, 0.5), 0.6));
        assert!(!h.overlaps_disc(Vec2::new(1.5, 0.5), 0.5), "touching only");
        assert!(
            h.overlaps_disc(Vec2::new(-9.0, 4.5), 0.6),
            "a box much wider than a cell"
        );
        assert!(!h.overlaps_disc(Vec2::new(3.0, 3.0), 1.0));
    }
}
