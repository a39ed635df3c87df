//! Flow-field navigation: a grid distance field to a goal, shared by every agent with that
//! goal, whose descent direction is each agent's preferred heading.
//!
//! A [`FlowGrid`] covers the world's extent with square cells for agents of one radius: a
//! cell is *blocked* when its centre lies inside a solid obstacle, outside an enclosing
//! boundary, or nearer than the radius to an obstacle edge (so free cells are exactly where
//! an agent's centre can be). A [`FlowField`] solves the eikonal equation `|∇T| = 1` over the
//! free cells by fast marching (first-order upwind, four neighbours, so the front never
//! leaks between two diagonally touching blocked cells), from every free cell inside a goal
//! region or from the cells round a goal point; `T` is the walking distance to the goal, m.
//! Each cell also stores the unit direction of steepest descent of `T` (upwind
//! differences), and an agent follows the bilinear blend of the four cell directions round
//! it ([`FlowField::sample`]); where all four are blocked (an agent squeezed against a wall)
//! it heads for the best free cell nearby ([`FlowField::best_nearby`]).
//!
//! Fast marching pops cells in order of (distance, cell index), so the field is the same on
//! every run.

use crate::goal::Goal;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use throng_core::glam::Vec2;
use throng_core::ObstacleKind;
use throng_core::{segment_distance_sq, ObstacleSet};

/// How flow-field grids are laid out.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct FlowFieldConfig {
    /// Side of a cell, m. `None` (the default) derives it from the agent radius: half the
    /// radius, kept between 0.1 and 1 m (0.15 m for a 0.3 m pedestrian, 1 m for RVO2's
    /// 2 m agents).
    pub cell_size: Option<f32>,
    /// Most cells one grid may have; a coarser cell is used beyond it. Default 4 000 000
    /// (about 50 MB of fields per goal).
    pub max_cells: usize,
    /// Free space added round the extent of obstacles, agents and goals, m. Default 2.
    pub margin: f32,
}

impl Default for FlowFieldConfig {
    fn default() -> Self {
        FlowFieldConfig {
            cell_size: None,
            max_cells: 4_000_000,
            margin: 2.0,
        }
    }
}

impl FlowFieldConfig {
    /// The cell side for agents of `radius` over an extent of `size` (m), m.
    pub fn cell_for(&self, radius: f32, size: Vec2) -> f32 {
        let mut cell = self
            .cell_size
            .filter(|c| c.is_finite() && *c > 0.0)
            .unwrap_or((0.5 * radius).clamp(0.1, 1.0));
        let area = size.x.max(cell) * size.y.max(cell);
        let max_cells = self.max_cells.max(1) as f32;
        if area / (cell * cell) > max_cells {
            cell = (area / max_cells).sqrt();
        }
        cell
    }
}

/// Free and blocked cells over a rectangle, for agents of one radius.
#[derive(Clone, Debug, PartialEq)]
pub struct FlowGrid {
    origin: Vec2,
    cell: f32,
    width: usize,
    height: usize,
    radius: f32,
    blocked: Vec<bool>,
}

/// A rectangle of cells, inclusive: columns `x.0..=x.1`, rows `y.0..=y.1`.
#[derive(Clone, Copy, Debug)]
struct Window {
    x: (usize, usize),
    y: (usize, usize),
}

impl Window {
    /// The part of the cells `x`, `y` (inclusive ranges) inside the window, if any.
    #[allow(clippy::type_complexity)]
    fn clip(
        &self,
        x: (usize, usize),
        y: (usize, usize),
    ) -> Option<((usize, usize), (usize, usize))> {
        let x = (x.0.max(self.x.0), x.1.min(self.x.1));
        let y = (y.0.max(self.y.0), y.1.min(self.y.1));
        (x.0 <= x.1 && y.0 <= y.1).then_some((x, y))
    }
}

/// A distance field to one goal over a [`FlowGrid`], and its descent directions.
#[derive(Clone, Debug)]
pub struct FlowField {
    dist: Vec<f32>,
    dir: Vec<Vec2>,
}

/// The field at a point, from [`FlowField::sample`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowSample {
    /// Unit direction to walk in.
    pub direction: Vec2,
    /// Walking distance to the goal, m.
    pub distance: f32,
}

/// Where a [`FlowGrid`] lies and how fine it is: everything it is built from besides the
/// obstacles.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct FlowGeometry {
    /// Lower-left corner, m.
    pub origin: Vec2,
    /// Cell side, m.
    pub cell: f32,
    /// Cells across.
    pub width: usize,
    /// Cells up.
    pub height: usize,
    /// Agent radius the cells are blocked for, m.
    pub radius: f32,
}

impl FlowGeometry {
    /// The grid of `cell`-sized cells (m) from `min` that covers the rectangle up to `max`
    /// (m), for agents of `radius` (m): what [`FlowGrid::new`] lays out.
    pub fn covering(min: Vec2, max: Vec2, cell: f32, radius: f32) -> Self {
        let size = (max - min).max(Vec2::splat(cell));
        FlowGeometry {
            origin: min,
            cell,
            width: (size.x / cell).ceil().max(1.0) as usize,
            height: (size.y / cell).ceil().max(1.0) as usize,
            radius,
        }
    }
}

impl FlowGrid {
    /// The grid of `geometry` over `obstacles` (unchecked: from [`FlowGeometry::covering`]).
    pub(crate) fn with_geometry(obstacles: &ObstacleSet, geometry: FlowGeometry) -> Self {
        Self::build(obstacles, geometry)
    }

    /// Where the grid lies and how fine it is.
    pub fn geometry(&self) -> FlowGeometry {
        FlowGeometry {
            origin: self.origin,
            cell: self.cell,
            width: self.width,
            height: self.height,
            radius: self.radius,
        }
    }

    /// The grid of `geometry` over `obstacles`, as [`FlowGrid::new`] built it; refused
    /// (with the reason) unless its numbers are finite, the cell and the sizes positive,
    /// and it has at most `max_cells` cells.
    pub fn from_geometry(
        obstacles: &ObstacleSet,
        geometry: FlowGeometry,
        max_cells: usize,
    ) -> Result<Self, String> {
        let FlowGeometry {
            origin,
            cell,
            width,
            height,
            radius,
        } = geometry;
        let fine = origin.is_finite()
            && cell.is_finite()
            && cell > 0.0
            && radius.is_finite()
            && radius >= 0.0
            && width >= 1
            && height >= 1
            && width.checked_mul(height).is_some_and(|n| n <= max_cells);
        if !fine {
            return Err(format!(
                "flow grid {geometry:?} is not a grid of at most {max_cells} cells"
            ));
        }
        Ok(Self::build(obstacles, geometry))
    }

    /// Heap memory a grid of `cells` cells holds, bytes.
    pub fn bytes_for(cells: usize) -> usize {
        cells.saturating_mul(std::mem::size_of::<bool>())
    }

    /// Heap memory this grid holds, bytes.
    pub fn bytes(&self) -> usize {
        Self::bytes_for(self.blocked.len())
    }

    /// Heap memory one [`FlowField`] over this grid holds, bytes (known before it is built).
    pub fn field_bytes(&self) -> usize {
        FlowField::bytes_for(self.blocked.len())
    }

    /// Lays cells of side `cell` (m) over `[min, max]` (m) and marks those an agent of
    /// `radius` (m) cannot stand in.
    pub fn new(obstacles: &ObstacleSet, min: Vec2, max: Vec2, cell: f32, radius: f32) -> Self {
        Self::build(obstacles, FlowGeometry::covering(min, max, cell, radius))
    }

    /// The grid of `geometry`, its cells blocked for `obstacles`.
    fn build(obstacles: &ObstacleSet, geometry: FlowGeometry) -> Self {
        let FlowGeometry {
            origin,
            cell,
            width,
            height,
            radius,
        } = geometry;
        let mut grid = FlowGrid {
            origin,
            cell,
            width,
            height,
            radius,
            blocked: vec![false; width * height],
        };
        let all = Window {
            x: (0, grid.width - 1),
            y: (0, grid.height - 1),
        };
        grid.mark_near_edges(obstacles, all);
        grid.mark_solid_interiors(obstacles, all);
        grid
    }

    /// Marks again, for `obstacles`, the cells that a change of solid obstacles within the
    /// box `changed` (m, from [`ObstacleSet::changed_since`](throng_core::ObstacleSet::changed_since))
    /// can have touched: those within the radius of it. Bit for bit what a fresh grid of
    /// the same geometry would hold. Returns whether any cell was in reach.
    pub fn remark(&mut self, obstacles: &ObstacleSet, changed: (Vec2, Vec2)) -> bool {
        let pad = Vec2::splat(self.radius + self.cell);
        let (lo, hi) = (changed.0 - pad, changed.1 + pad);
        let in_reach =
            lo.cmple(hi).all() && hi.cmpge(self.origin).all() && lo.cmple(self.max()).all();
        if !in_reach {
            return false;
        }
        let ((x0, y0), (x1, y1)) = (self.cell_floor(lo), self.cell_floor(hi));
        let window = Window {
            x: (x0, x1),
            y: (y0, y1),
        };
        for iy in y0..=y1 {
            self.blocked[iy * self.width + x0..=iy * self.width + x1].fill(false);
        }
        self.mark_near_edges(obstacles, window);
        self.mark_solid_interiors(obstacles, window);
        true
    }

    /// Blocks cells of `window` whose centre is nearer than the radius to an edge.
    fn mark_near_edges(&mut self, obstacles: &ObstacleSet, window: Window) {
        let vertices = obstacles.vertices();
        let r = self.radius;
        for v in vertices {
            let (a, b) = (v.point, vertices[v.next as usize].point);
            let (x0, y0) = self.cell_floor(a.min(b) - Vec2::splat(r));
            let (x1, y1) = self.cell_floor(a.max(b) + Vec2::splat(r));
            let Some(((x0, x1), (y0, y1))) = window.clip((x0, x1), (y0, y1)) else {
                continue;
            };
            for iy in y0..=y1 {
                for ix in x0..=x1 {
                    if segment_distance_sq(self.center(ix, iy), a, b) < r * r {
                        self.blocked[iy * self.width + ix] = true;
                    }
                }
            }
        }
    }

    /// Blocks cells of `window` inside solid obstacles and outside boundaries, row by row
    /// (even–odd crossings of each row's centre line).
    fn mark_solid_interiors(&mut self, obstacles: &ObstacleSet, window: Window) {
        let mut crossings: Vec<f32> = Vec::new();
        for index in 0..obstacles.len() {
            let Some((kind, points)) = obstacles.polygon(index) else {
                continue;
            };
            let points: Vec<Vec2> = points.collect();
            if points.len() < 3 {
                continue;
            }
            let lo = points.iter().fold(Vec2::INFINITY, |m, p| m.min(*p));
            let hi = points.iter().fold(Vec2::NEG_INFINITY, |m, p| m.max(*p));
            let ((x0, y0), (x1, y1)) = match kind {
                ObstacleKind::Solid => (self.cell_floor(lo), self.cell_floor(hi)),
                ObstacleKind::Boundary => ((0, 0), (self.width - 1, self.height - 1)),
            };
            let Some(((x0, x1), (y0, y1))) = window.clip((x0, x1), (y0, y1)) else {
                continue;
            };
            for iy in y0..=y1 {
                let y = self.center(0, iy).y;
                crossings.clear();
                for k in 0..points.len() {
                    let (a, b) = (points[k], points[(k + 1) % points.len()]);
                    if (a.y > y) != (b.y > y) {
                        crossings.push(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
                    }
                }
                crossings.sort_unstable_by(f32::total_cmp);
                let mut k = 0;
                for ix in x0..=x1 {
                    let x = self.center(ix, iy).x;
                    while k < crossings.len() && crossings[k] <= x {
                        k += 1;
                    }
                    let inside = k % 2 == 1;
                    let walls = match kind {
                        ObstacleKind::Solid => inside,
                        ObstacleKind::Boundary => !inside,
                    };
                    if walls {
                        self.blocked[iy * self.width + ix] = true;
                    }
                }
            }
        }
    }

    /// The cell containing `p`, clamped into the grid.
    fn cell_floor(&self, p: Vec2) -> (usize, usize) {
        let q = (p - self.origin) / self.cell;
        let ix = (q.x.floor().max(0.0) as usize).min(self.width - 1);
        let iy = (q.y.floor().max(0.0) as usize).min(self.height - 1);
        (ix, iy)
    }

    /// Lower-left corner of cell (0, 0), m.
    pub fn origin(&self) -> Vec2 {
        self.origin
    }

    /// Side of a cell, m.
    pub fn cell_size(&self) -> f32 {
        self.cell
    }

    /// Cells per row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The agent radius the cells were blocked for, m.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// Upper-right corner of the grid, m.
    pub fn max(&self) -> Vec2 {
        self.origin + Vec2::new(self.width as f32, self.height as f32) * self.cell
    }

    /// Whether `p` (m) lies on the grid.
    pub fn contains(&self, p: Vec2) -> bool {
        p.cmpge(self.origin).all() && p.cmplt(self.max()).all()
    }

    /// The cell containing `p` (m), if on the grid.
    pub fn cell_at(&self, p: Vec2) -> Option<(usize, usize)> {
        self.contains(p).then(|| self.cell_floor(p))
    }

    /// Centre of cell `(ix, iy)`, m.
    pub fn center(&self, ix: usize, iy: usize) -> Vec2 {
        self.origin + (Vec2::new(ix as f32, iy as f32) + 0.5) * self.cell
    }

    /// Whether an agent's centre cannot be in cell `(ix, iy)`.
    pub fn is_blocked(&self, ix: usize, iy: usize) -> bool {
        self.blocked[iy * self.width + ix]
    }

    /// Number of free cells.
    pub fn free_cells(&self) -> usize {
        self.blocked.iter().filter(|b| !**b).count()
    }

    /// Free cells from which fast marching starts for `goal`, with their initial distance
    /// (m): every free cell whose centre is inside a region, or the free cells round a
    /// point (the nearest ring of free cells when the point's own cell is blocked).
    fn seeds(&self, goal: &Goal, out: &mut Vec<(usize, f32)>) {
        out.clear();
        if !matches!(goal, Goal::Point(_)) {
            let (lo, hi) = goal.bounds();
            let (x0, y0) = self.cell_floor(lo);
            let (x1, y1) = self.cell_floor(hi);
            for iy in y0..=y1 {
                for ix in x0..=x1 {
                    if !self.is_blocked(ix, iy) && goal.reached(self.center(ix, iy), 0.0) {
                        out.push((iy * self.width + ix, 0.0));
                    }
                }
            }
            if !out.is_empty() {
                return;
            }
        }
        let target = goal.target();
        let (cx, cy) = self.cell_floor(target);
        let max_ring = self.width.max(self.height);
        for ring in 1..=max_ring {
            let (x0, y0) = (cx.saturating_sub(ring), cy.saturating_sub(ring));
            let (x1, y1) = (
                (cx + ring).min(self.width - 1),
                (cy + ring).min(self.height - 1),
            );
            for iy in y0..=y1 {
                for ix in x0..=x1 {
                    if !self.is_blocked(ix, iy) {
                        out.push((iy * self.width + ix, self.center(ix, iy).distance(target)));
                    }
                }
            }
            if !out.is_empty() {
                return;
            }
        }
    }
}

/// The upwind solution of `|∇T| = 1` at a cell whose smallest known horizontal and vertical
/// neighbour values are `a` and `b`, on cells of side `h`.
fn eikonal(a: f32, b: f32, h: f32) -> f32 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    if hi - lo >= h {
        lo + h
    } else {
        0.5 * (a + b + (2.0 * h * h - (a - b) * (a - b)).sqrt())
    }
}

impl FlowField {
    /// Heap memory a field over `cells` cells holds, bytes: a distance and a direction per
    /// cell.
    pub fn bytes_for(cells: usize) -> usize {
        cells.saturating_mul(std::mem::size_of::<f32>() + std::mem::size_of::<Vec2>())
    }

    /// Heap memory this field holds, bytes.
    pub fn bytes(&self) -> usize {
        Self::bytes_for(self.dist.len())
    }

    /// Solves the distance field to `goal` over the free cells of `grid` by fast marching.
    /// Cells that cannot reach the goal keep an infinite distance.
    pub fn new(grid: &FlowGrid, goal: &Goal) -> Self {
        let (w, h) = (grid.width, grid.height);
        let n = w * h;
        let mut dist = vec![f32::INFINITY; n];
        let mut done = vec![false; n];
        let mut heap = BinaryHeap::new();
        let mut seeds = Vec::new();
        grid.seeds(goal, &mut seeds);
        for &(i, d) in &seeds {
            if d < dist[i] {
                dist[i] = d;
                heap.push(Reverse((d.to_bits(), i as u32)));
            }
        }
        let known = |dist: &[f32], done: &[bool], i: usize| {
            if done[i] {
                dist[i]
            } else {
                f32::INFINITY
            }
        };
        while let Some(Reverse((bits, i))) = heap.pop() {
            let i = i as usize;
            if done[i] || bits != dist[i].to_bits() {
                continue;
            }
            done[i] = true;
            let (x, y) = (i % w, i / w);
            let neighbours = [
                (x > 0).then(|| i - 1),
                (x + 1 < w).then(|| i + 1),
                (y > 0).then(|| i - w),
                (y + 1 < h).then(|| i + w),
            ];
            for j in neighbours.into_iter().flatten() {
                if done[j] || grid.blocked[j] {
                    continue;
                }
                let (jx, jy) = (j % w, j / w);
                let horizontal = {
                    let l = if jx > 0 {
                        known(&dist, &done, j - 1)
                    } else {
                        f32::INFINITY
                    };
                    let r = if jx + 1 < w {
                        known(&dist, &done, j + 1)
                    } else {
                        f32::INFINITY
                    };
                    l.min(r)
                };
                let vertical = {
                    let d = if jy > 0 {
                        known(&dist, &done, j - w)
                    } else {
                        f32::INFINITY
                    };
                    let u = if jy + 1 < h {
                        known(&dist, &done, j + w)
                    } else {
                        f32::INFINITY
                    };
                    d.min(u)
                };
                let t = eikonal(horizontal, vertical, grid.cell);
                if t < dist[j] {
                    dist[j] = t;
                    heap.push(Reverse((t.to_bits(), j as u32)));
                }
            }
        }
        let mut dir = vec![Vec2::ZERO; n];
        for i in 0..n {
            let here = dist[i];
            if !here.is_finite() || here == 0.0 {
                continue;
            }
            let (x, y) = (i % w, i / w);
            let at = |ok: bool, j: usize| if ok { dist[j] } else { f32::INFINITY };
            let (l, r) = (at(x > 0, i.wrapping_sub(1)), at(x + 1 < w, i + 1));
            let (d, u) = (at(y > 0, i.wrapping_sub(w)), at(y + 1 < h, i + w));
            // Upwind descent: towards the lower neighbour on each axis, if lower than here.
            let gx = if l.min(r) < here {
                if l <= r {
                    -(here - l)
                } else {
                    here - r
                }
            } else {
                0.0
            };
            let gy = if d.min(u) < here {
                if d <= u {
                    -(here - d)
                } else {
                    here - u
                }
            } else {
                0.0
            };
            let g = Vec2::new(gx, gy);
            if g != Vec2::ZERO {
                dir[i] = g.normalize();
            }
        }
        FlowField { dist, dir }
    }

    /// Walking distance from cell `(ix, iy)` to the goal, m (infinite when blocked or cut
    /// off).
    pub fn distance(&self, grid: &FlowGrid, ix: usize, iy: usize) -> f32 {
        self.dist[iy * grid.width + ix]
    }

    /// Unit descent direction at cell `(ix, iy)` (zero in the goal and where unreachable).
    pub fn direction(&self, grid: &FlowGrid, ix: usize, iy: usize) -> Vec2 {
        self.dir[iy * grid.width + ix]
    }

    /// The field at `p` (m): the bilinear blend of the directions and distances of the four
    /// cells whose centres surround `p`, counting only cells that reach the goal. `None`
    /// when none of them does, or off the grid.
    pub fn sample(&self, grid: &FlowGrid, p: Vec2) -> Option<FlowSample> {
        if !grid.contains(p) {
            return None;
        }
        let q = (p - grid.origin) / grid.cell - 0.5;
        let (fx, fy) = (q.x.floor(), q.y.floor());
        let (tx, ty) = (q.x - fx, q.y - fy);
        let mut direction = Vec2::ZERO;
        let mut distance = 0.0;
        let mut weight = 0.0;
        // The corner nearest the goal (ties to the first), for where the corners disagree.
        let mut lowest: Option<(f32, usize)> = None;
        let mut dir_weight = 0.0;
        for (dx, dy, wgt) in [
            (0, 0, (1.0 - tx) * (1.0 - ty)),
            (1, 0, tx * (1.0 - ty)),
            (0, 1, (1.0 - tx) * ty),
            (1, 1, tx * ty),
        ] {
            let (ix, iy) = (fx as i64 + dx, fy as i64 + dy);
            if ix < 0 || iy < 0 || ix >= grid.width as i64 || iy >= grid.height as i64 {
                continue;
            }
            let i = iy as usize * grid.width + ix as usize;
            if !self.dist[i].is_finite() {
                continue;
            }
            distance += wgt * self.dist[i];
            weight += wgt;
            if self.dir[i] != Vec2::ZERO {
                direction += wgt * self.dir[i];
                dir_weight += wgt;
            }
            if wgt > 0.0 && lowest.is_none_or(|(d, _)| self.dist[i] < d) {
                lowest = Some((self.dist[i], i));
            }
        }
        if weight <= 1e-6 {
            return None;
        }
        let len = direction.length();
        // On a ridge of the field (equal ways round an obstacle) the corner directions
        // cancel; then follow the corner nearest the goal, which breaks the tie the same way
        // every time. A corner inside the goal has no direction: head for its centre.
        let direction = if dir_weight > 1e-6 && len > 0.5 * dir_weight {
            direction / len
        } else {
            match lowest {
                Some((_, i)) if self.dir[i] != Vec2::ZERO => self.dir[i],
                Some((_, i)) => {
                    let to = grid.center(i % grid.width, i / grid.width) - p;
                    if to.length_squared() > 1e-12 {
                        to.normalize()
                    } else {
                        Vec2::ZERO
                    }
                }
                None => Vec2::ZERO,
            }
        };
        Some(FlowSample {
            direction,
            distance: distance / weight,
        })
    }

    /// The free cell within `rings` cells of `p`'s cell that minimises
    /// `|p − centre| + distance(cell)`: its centre and that sum (m). For agents squeezed
    /// into blocked cells, and for a stalled agent's detour. Ties go to the lower cell
    /// index.
    pub fn best_nearby(&self, grid: &FlowGrid, p: Vec2, rings: usize) -> Option<(Vec2, f32)> {
        let (cx, cy) = grid.cell_floor(p);
        let (x0, y0) = (cx.saturating_sub(rings), cy.saturating_sub(rings));
        let (x1, y1) = (
            (cx + rings).min(grid.width - 1),
            (cy + rings).min(grid.height - 1),
        );
        let mut best: Option<(Vec2, f32)> = None;
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                let d = self.dist[iy * grid.width + ix];
                if !d.is_finite() {
                    continue;
                }
                let c = grid.center(ix, iy);
                let cost = p.distance(c) + d;
                if best.is_none_or(|(_, b)| cost < b) {
                    best = Some((c, cost));
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests;
