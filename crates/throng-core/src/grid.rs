//! The neighbour index: a uniform grid rebuilt every step by a counting sort, and the
//! k-nearest-agents query on it.
//!
//! The grid covers the bounding box of the agents with square cells sized so that a cell
//! holds about one agent on average, and never more cells than a small multiple of the
//! agent count (so a sparse world costs no more memory than a dense one). Each cell's agents
//! lie contiguously in [`Grid::entries`] together with their positions, so a query reads
//! neighbouring memory instead of chasing indices.

use crate::math::abs_sq;
use glam::Vec2;

/// One agent as stored in the grid: its position and its column index.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GridEntry {
    /// Position, m.
    pub position: Vec2,
    /// Column index of the agent.
    pub index: u32,
}

/// An agent neighbour found by a query: squared distance, insertion order, column index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AgentNeighbor {
    /// Squared centre distance, m².
    pub dist_sq: f32,
    /// Insertion order of the neighbour (the tie-breaker).
    pub seq: u64,
    /// Column index of the neighbour.
    pub index: u32,
}

impl AgentNeighbor {
    #[inline(always)]
    fn before(&self, other: &AgentNeighbor) -> bool {
        self.dist_sq < other.dist_sq || (self.dist_sq == other.dist_sq && self.seq < other.seq)
    }
}

/// A uniform grid over the agents.
#[derive(Clone, Debug, Default)]
pub struct Grid {
    origin: Vec2,
    cell: f32,
    inv_cell: f32,
    cols: i32,
    rows: i32,
    /// `cell_start[c]..cell_start[c + 1]` are the entries of cell `c` (row-major).
    cell_start: Vec<u32>,
    entries: Vec<GridEntry>,
    cell_of: Vec<u32>,
}

impl Grid {
    /// An empty grid.
    pub fn new() -> Self {
        Self::default()
    }

    /// Side of a cell, m.
    pub fn cell_size(&self) -> f32 {
        self.cell
    }

    /// Number of columns and rows.
    pub fn dims(&self) -> (usize, usize) {
        (self.cols as usize, self.rows as usize)
    }

    /// Entries in cell order.
    pub fn entries(&self) -> &[GridEntry] {
        &self.entries
    }

    #[inline(always)]
    fn cell_coords(&self, p: Vec2) -> (i32, i32) {
        // `as` saturates (and maps NaN to 0), so a wild position cannot index out of range.
        let cx = ((p.x - self.origin.x) * self.inv_cell) as i32;
        let cy = ((p.y - self.origin.y) * self.inv_cell) as i32;
        (cx.clamp(0, self.cols - 1), cy.clamp(0, self.rows - 1))
    }

    /// Rebuilds the grid over `positions`. Reuses its buffers: no allocation once they have
    /// grown to the agent count.
    pub fn rebuild(&mut self, positions: &[Vec2]) {
        let n = positions.len();
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        for p in positions.iter().filter(|p| p.is_finite()) {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        if !lo.is_finite() {
            lo = Vec2::ZERO;
            hi = Vec2::ZERO;
        }
        let extent = hi - lo;
        let count = n.max(1) as f32;
        // About one agent per cell on average, and at most ~4 n cells however sparse.
        let mut cell = (extent.x * extent.y / count).sqrt();
        cell = cell
            .max(extent.x.max(extent.y) / (4.0 * count))
            .max(1e-3 * (1.0 + extent.x.max(extent.y)));
        loop {
            let cols = (extent.x / cell) as u64 + 1;
            let rows = (extent.y / cell) as u64 + 1;
            if cols * rows <= 4 * n as u64 + 16 {
                self.cols = cols as i32;
                self.rows = rows as i32;
                break;
            }
            cell *= 1.25;
        }
        self.origin = lo;
        self.cell = cell;
        self.inv_cell = 1.0 / cell;

        let cells = (self.cols * self.rows) as usize;
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        self.cell_of.clear();
        for p in positions {
            let (cx, cy) = self.cell_coords(*p);
            let c = (cy * self.cols + cx) as u32;
            self.cell_of.push(c);
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.entries.clear();
        self.entries.resize(n, GridEntry::default());
        // Stable placement: within a cell, entries keep column order. `cell_start[c]` is
        // used as the running insertion point and restored afterwards.
        for (i, p) in positions.iter().enumerate() {
            let c = self.cell_of[i] as usize;
            let at = self.cell_start[c] as usize;
            self.entries[at] = GridEntry {
                position: *p,
                index: i as u32,
            };
            self.cell_start[c] += 1;
        }
        for c in (1..=cells).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
    }

    /// The `k` nearest agents to `position` closer than `sqrt(range_sq)`, excluding the agent
    /// `exclude`, ordered by (squared distance, insertion order).
    ///
    /// The result does not depend on the order in which cells or entries are visited: the
    /// ordering key is total. `seq` maps column index to insertion order. `out` is cleared
    /// and reused.
    pub fn k_nearest(
        &self,
        position: Vec2,
        exclude: u32,
        k: usize,
        range_sq: f32,
        seq: &[u64],
        out: &mut Vec<AgentNeighbor>,
    ) {
        out.clear();
        if k == 0 || self.entries.is_empty() {
            return;
        }
        let (cx, cy) = self.cell_coords(position);
        let local = position - self.origin - Vec2::new(cx as f32, cy as f32) * self.cell;
        let border = local
            .x
            .min(self.cell - local.x)
            .min(local.y)
            .min(self.cell - local.y)
            .max(0.0);
        let max_ring = cx.max(self.cols - 1 - cx).max(cy).max(self.rows - 1 - cy);
        let mut limit = range_sq;
        for d in 0..=max_ring {
            if d > 0 {
                // Nothing in ring `d` is nearer than this; the small margin keeps rounding
                // from ever pruning an agent the exact search would take.
                let lower = ((d - 1) as f32 * self.cell + border) * (1.0 - 1e-5);
                if lower * lower > limit {
                    break;
                }
            }
            if d == 0 {
                self.scan_cell(cx, cy, position, exclude, k, seq, &mut limit, out);
                continue;
            }
            let (x0, x1) = ((cx - d).max(0), (cx + d).min(self.cols - 1));
            for y in [cy - d, cy + d] {
                if (0..self.rows).contains(&y) {
                    for x in x0..=x1 {
                        self.scan_cell(x, y, position, exclude, k, seq, &mut limit, out);
                    }
                }
            }
            for y in (cy - d + 1).max(0)..=(cy + d - 1).min(self.rows - 1) {
                for x in [cx - d, cx + d] {
                    if (0..self.cols).contains(&x) {
                        self.scan_cell(x, y, position, exclude, k, seq, &mut limit, out);
                    }
                }
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn scan_cell(
        &self,
        x: i32,
        y: i32,
        position: Vec2,
        exclude: u32,
        k: usize,
        seq: &[u64],
        limit: &mut f32,
        out: &mut Vec<AgentNeighbor>,
    ) {
        // Skip the cell when its box is out of range.
        let lo = self.origin + Vec2::new(x as f32, y as f32) * self.cell;
        let dx = (lo.x - position.x)
            .max(position.x - (lo.x + self.cell))
            .max(0.0);
        let dy = (lo.y - position.y)
            .max(position.y - (lo.y + self.cell))
            .max(0.0);
        if dx * dx + dy * dy > *limit * (1.0 + 1e-5) {
            return;
        }
        let c = (y * self.cols + x) as usize;
        let cell = &self.entries[self.cell_start[c] as usize..self.cell_start[c + 1] as usize];
        for e in cell {
            if e.index == exclude {
                continue;
            }
            let dist_sq = abs_sq(position - e.position);
            if dist_sq > *limit {
                continue;
            }
            let cand = AgentNeighbor {
                dist_sq,
                seq: seq[e.index as usize],
                index: e.index,
            };
            if out.len() < k {
                // Not full yet: anything strictly inside the neighbour distance enters.
                if dist_sq < *limit {
                    insert(out, cand, true);
                    if out.len() == k {
                        *limit = out[k - 1].dist_sq;
                    }
                }
            } else if cand.before(&out[k - 1]) {
                insert(out, cand, false);
                *limit = out[k - 1].dist_sq;
            }
        }
    }
}

/// Inserts `cand` into the sorted list, growing it when `grow`, else dropping the last.
#[inline(always)]
fn insert(out: &mut Vec<AgentNeighbor>, cand: AgentNeighbor, grow: bool) {
    if grow {
        out.push(cand);
    }
    let mut i = out.len() - 1;
    while i > 0 && cand.before(&out[i - 1]) {
        out[i] = out[i - 1];
        i -= 1;
    }
    out[i] = cand;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The k nearest by brute force, with the same key and strict range.
    fn brute(points: &[Vec2], i: usize, k: usize, range_sq: f32, seq: &[u64]) -> Vec<u32> {
        let mut all: Vec<(f32, u64, u32)> = points
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(j, p)| (abs_sq(points[i] - *p), seq[j], j as u32))
            .filter(|e| e.0 < range_sq)
            .collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        all.truncate(k);
        all.into_iter().map(|e| e.2).collect()
    }

    fn check(points: &[Vec2], k: usize, range: f32) {
        // Insertion order unrelated to column order, to exercise the tie-breaker.
        let seq: Vec<u64> = (0..points.len() as u64)
            .map(|s| (s * 7919) % 10007)
            .collect();
        let mut grid = Grid::new();
        grid.rebuild(points);
        let mut out = Vec::new();
        for i in 0..points.len() {
            grid.k_nearest(points[i], i as u32, k, range * range, &seq, &mut out);
            let got: Vec<u32> = out.iter().map(|n| n.index).collect();
            assert_eq!(got, brute(points, i, k, range * range, &seq), "agent {i}");
        }
    }

    #[test]
    fn k_nearest_matches_brute_force_on_random_points() {
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        let points: Vec<Vec2> = (0..800)
            .map(|_| Vec2::new(next() * 200.0 - 100.0, next() * 60.0))
            .collect();
        check(&points, 10, 15.0);
        check(&points, 3, 4.0);
        check(&points, 0, 15.0);
    }

    #[test]
    fn k_nearest_matches_brute_force_on_a_lattice_full_of_ties() {
        let points: Vec<Vec2> = (0..400)
            .map(|i| Vec2::new((i % 20) as f32 * 2.0, (i / 20) as f32 * 2.0))
            .collect();
        check(&points, 10, 15.0);
        check(&points, 4, 2.5);
    }

    #[test]
    fn degenerate_layouts_do_not_break_the_grid() {
        // All on one point, all on a line, a single agent.
        check(&vec![Vec2::new(3.0, 3.0); 50], 10, 1.0);
        let line: Vec<Vec2> = (0..100).map(|i| Vec2::new(i as f32, 0.0)).collect();
        check(&line, 10, 15.0);
        check(&[Vec2::ZERO], 10, 15.0);
    }
}
