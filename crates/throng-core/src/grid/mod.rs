//! The neighbour index: a uniform grid rebuilt every step by a counting sort, and the
//! queries on it.
//!
//! The grid covers the bounding box of the agents with square cells sized for the query
//! (about `1.3 k / π` agents per cell at the mean density, so that the 3 × 3 block around
//! an agent usually holds its k nearest), and never more cells than a small multiple of the
//! agent count (so a sparse world costs no more memory than a dense one). Each cell's agents
//! lie contiguously in [`Grid::entries`], and their positions also as separate columns, so
//! a query reads neighbouring memory instead of chasing indices.
//!
//! This module holds the cells and their rebuild; the queries live beside it:
//! - `fast`: the k-nearest query the step uses (eight distances per instruction, a
//!   guessed threshold and `select`, a sorting network);
//! - `plain`: the same query written the obvious way, the reference the fast one is tested
//!   against;
//! - `radius`: everyone within a distance (the separation stage's queries).

mod fast;
mod plain;
mod radius;
mod select;

pub use fast::QueryScratch;

use crate::agents::AgentColumns;
use crate::math::abs_sq;
use glam::Vec2;
use rayon::prelude::*;
use wide::f32x8;

/// One agent as stored in the grid: everything another agent's ORCA line needs, so that the
/// velocity stage reads neighbours from memory laid out in cell order rather than gathering
/// from the columns.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GridEntry {
    /// Position, m.
    pub position: Vec2,
    /// Velocity, m/s.
    pub velocity: Vec2,
    /// Radius, m.
    pub radius: f32,
    /// Insertion order of the agent (the distance tie-breaker).
    pub order: u32,
}

/// What neighbour queries and half-planes read less often: priority and layers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EntryExtra {
    /// Avoidance priority.
    pub priority: f32,
    /// Avoidance layers (bit set).
    pub layer: u32,
    /// Layers this agent avoids.
    pub avoid_mask: u32,
}

/// An agent neighbour found by a query.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct AgentNeighbor {
    /// The ordering key: the bits of the squared distance above the insertion order.
    /// Squared distances are never negative, so their bit patterns order like the values,
    /// and one integer comparison orders by (distance², insertion order).
    pub key: u64,
    /// Position of the neighbour in [`Grid::entries`].
    pub entry: u32,
}

impl AgentNeighbor {
    /// Squared centre distance, m².
    #[inline(always)]
    pub fn dist_sq(&self) -> f32 {
        f32::from_bits((self.key >> 32) as u32)
    }
}

#[inline(always)]
fn key(dist_sq: f32, order: u32) -> u64 {
    ((dist_sq.to_bits() as u64) << 32) | order as u64
}

/// Candidates whose distances are computed together (two SSE or one AVX register).
const LANES: usize = 8;

/// The bounding box of the finite coordinates of `points` (infinite and NaN ones are left
/// out), as (lower, upper) corners; infinite corners when there are none. Four points per
/// eight-lane register, x and y in alternate lanes.
fn finite_bounds(points: &[Vec2]) -> (Vec2, Vec2) {
    let (inf, neg_inf) = (f32x8::splat(f32::INFINITY), f32x8::splat(f32::NEG_INFINITY));
    let (mut lo, mut hi) = (inf, neg_inf);
    let quads = points.as_chunks::<4>();
    for q in quads.0 {
        let v = f32x8::new([
            q[0].x, q[0].y, q[1].x, q[1].y, q[2].x, q[2].y, q[3].x, q[3].y,
        ]);
        // |v| < ∞ is false for infinities and NaN: those lanes count as empty.
        let finite = v.abs().simd_lt(inf);
        lo = lo.fast_min(finite.bitselect(v, inf));
        hi = hi.fast_max(finite.bitselect(v, neg_inf));
    }
    let (lo, hi) = (lo.to_array(), hi.to_array());
    let mut low = Vec2::new(
        lo[0].min(lo[2]).min(lo[4]).min(lo[6]),
        lo[1].min(lo[3]).min(lo[5]).min(lo[7]),
    );
    let mut high = Vec2::new(
        hi[0].max(hi[2]).max(hi[4]).max(hi[6]),
        hi[1].max(hi[3]).max(hi[5]).max(hi[7]),
    );
    for p in quads.1 {
        for (v, low, high) in [
            (p.x, &mut low.x, &mut high.x),
            (p.y, &mut low.y, &mut high.y),
        ] {
            if v.is_finite() {
                *low = low.min(v);
                *high = high.max(v);
            }
        }
    }
    (low, high)
}

/// A uniform grid over the agents.
#[derive(Clone, Debug, Default)]
pub struct Grid {
    origin: Vec2,
    cell: f32,
    inv_cell: f32,
    cols: i32,
    rows: i32,
    /// `cell_start[c]..cell_start[c + 1]` are the entries of cell `c` (row-major), so the
    /// cells `x0..=x1` of one row are one contiguous slice.
    cell_start: Vec<u32>,
    entries: Vec<GridEntry>,
    /// Positions and insertion orders of the entries as separate columns, which the query
    /// scans several candidates at a time.
    xs: Vec<f32>,
    ys: Vec<f32>,
    orders: Vec<u32>,
    /// Column index of the agent of each entry.
    agent_of_entry: Vec<u32>,
    /// Entry of each agent (the inverse of `agent_of_entry`).
    entry_of_agent: Vec<u32>,
    extra: Vec<EntryExtra>,
    /// Whether any agent uses layers other than the default (all in layer 1, avoiding all).
    uses_layers: bool,
    cell_of: Vec<u32>,
    /// See [`Grid::moved`].
    moved: f32,
    /// The displacement bound when [`Grid::advance`] last ran.
    advanced: f32,
    /// Radius of each entry, with a lane of slack like the positions.
    radii: Vec<f32>,
}

/// The slices of one chunk of entries that the rebuild's gather writes: entries, extras,
/// x, y, radius and insertion order.
type GatherChunk<'a> = (
    &'a mut [GridEntry],
    &'a mut [EntryExtra],
    &'a mut [f32],
    &'a mut [f32],
    &'a mut [f32],
    &'a mut [u32],
);

/// Grids of fewer agents are rebuilt on the calling thread.
const PARALLEL_REBUILD: usize = 32_768;

/// Agents per parallel task of the rebuild.
const REBUILD_CHUNK: usize = 8192;

/// Entries per parallel task of [`Grid::advance`].
const ADVANCE_CHUNK: usize = 2048;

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

    /// The column index of the agent of each entry.
    pub fn agent_of_entry(&self) -> &[u32] {
        &self.agent_of_entry
    }

    /// The entry of each agent, by column index.
    pub fn entry_of_agent(&self) -> &[u32] {
        &self.entry_of_agent
    }

    /// The farthest any entry has moved since the rebuild, m: [`Grid::for_each_within`]
    /// widens its cell range by it, so moved entries are still found where they are now.
    /// (The k-nearest query reads the positions of the rebuild.)
    pub fn moved(&self) -> f32 {
        self.moved
    }

    /// Moves every entry by its new velocity, `p += v * dt` (the same arithmetic as the
    /// agents' columns), position columns included, and records the displacement; in
    /// parallel unless `serial`. The k-nearest query needs a rebuild after this.
    pub(crate) fn advance(&mut self, new_velocity: &[Vec2], time_step: f32, serial: bool) {
        let n = self.entries.len();
        type Chunk<'a> = (
            ((&'a mut [GridEntry], &'a [Vec2]), &'a mut [f32]),
            &'a mut [f32],
        );
        let chunk = |(((entries, velocity), xs), ys): Chunk| {
            let mut far = 0.0f32;
            for (((entry, &v), x), y) in entries.iter_mut().zip(velocity).zip(xs).zip(ys) {
                entry.velocity = v;
                entry.position += v * time_step;
                far = far.max(abs_sq(entry.position - Vec2::new(*x, *y)));
                (*x, *y) = (entry.position.x, entry.position.y);
            }
            far
        };
        let (entries, xs, ys) = (&mut self.entries, &mut self.xs[..n], &mut self.ys[..n]);
        let far_sq = if serial {
            chunk((((entries, new_velocity), xs), ys))
        } else {
            entries
                .par_chunks_mut(ADVANCE_CHUNK)
                .zip(new_velocity.par_chunks(ADVANCE_CHUNK))
                .zip(xs.par_chunks_mut(ADVANCE_CHUNK))
                .zip(ys.par_chunks_mut(ADVANCE_CHUNK))
                .map(chunk)
                .reduce(|| 0.0, f32::max)
        };
        self.advanced = self.moved.max(far_sq.sqrt() * (1.0 + 1e-5));
        self.moved = self.advanced;
    }

    /// The cell (row-major index) agent `i` (a column index) was put in at the last
    /// rebuild.
    pub(crate) fn cell_of_agent(&self, i: usize) -> u32 {
        self.cell_of[i]
    }

    /// Moves entry `e` by `step` (the separation stage's pushes) and records the
    /// displacement.
    pub(crate) fn nudge(&mut self, e: u32, step: Vec2) {
        let e = e as usize;
        let entry = &mut self.entries[e];
        entry.position += step;
        // Position columns hold where `advance` left the entry.
        let far = abs_sq(entry.position - Vec2::new(self.xs[e], self.ys[e])).sqrt();
        self.moved = self.moved.max(self.advanced + far * (1.0 + 1e-5));
    }

    /// Whether any agent uses layers other than the default (all in layer 1, avoiding
    /// all).
    pub fn uses_layers(&self) -> bool {
        self.uses_layers
    }

    /// Priority and layers of each entry.
    pub(crate) fn extra(&self) -> &[EntryExtra] {
        &self.extra
    }

    /// An absolute bound on the rounding of cell-edge positions near `position` (the
    /// relative margins alone fail far from the origin, where an ulp is centimetres).
    #[inline(always)]
    fn rounding_slack(&self, position: Vec2) -> f32 {
        let scale = position
            .abs()
            .max_element()
            .max(self.origin.abs().max_element());
        4.0 * f32::EPSILON * (scale + self.cell)
    }

    #[inline(always)]
    fn col_of(&self, x: f32) -> i32 {
        // Clamped as a float, then truncated: a wild position cannot index out of range
        // (NaN becomes 0), and the conversion vectorises.
        ((x - self.origin.x) * self.inv_cell).clamp(0.0, (self.cols - 1) as f32) as i32
    }

    #[inline(always)]
    fn row_of(&self, y: f32) -> i32 {
        ((y - self.origin.y) * self.inv_cell).clamp(0.0, (self.rows - 1) as f32) as i32
    }

    /// Rebuilds the grid from the agents' columns. `max_cell` (m) is the largest cell worth
    /// having (the query range: a 3 × 3 block of such cells always holds every agent in
    /// range); below it the cell is sized to hold about `per_cell` agents at the mean
    /// density of the bounding box, and grows in sparse worlds so that there are never more
    /// than about four cells per agent. Reuses its buffers: no allocation once they have
    /// grown to the agent count.
    pub fn rebuild(
        &mut self,
        agents: &AgentColumns,
        max_cell: f32,
        per_cell: f32,
        uses_layers: bool,
    ) {
        let positions = &agents.position;
        let n = positions.len();
        let serial = n < PARALLEL_REBUILD;
        // Minimum and maximum are exact whatever the order, so the parallel bounds equal
        // the serial ones.
        let empty = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        let (mut lo, mut hi) = if serial {
            finite_bounds(positions)
        } else {
            positions
                .par_chunks(REBUILD_CHUNK)
                .map(finite_bounds)
                .reduce(|| empty, |a, b| (a.0.min(b.0), a.1.max(b.1)))
        };
        if !lo.is_finite() {
            lo = Vec2::ZERO;
            hi = Vec2::ZERO;
        }
        let extent = hi - lo;
        let count = n.max(1) as f32;
        let spacing = (extent.x * extent.y / count).sqrt();
        let mut cell = (per_cell.max(0.01).sqrt() * spacing).min(max_cell.max(1e-3));
        cell = cell
            .max(extent.x.max(extent.y) / (4.0 * count))
            .max(1e-3 * (1.0 + extent.x.max(extent.y)));
        if !cell.is_finite() || !extent.is_finite() {
            // Agents spread over more than f32 can measure: one cell holds them all, which
            // is slow but still exact.
            cell = f32::MAX;
        }
        loop {
            let cols = ((extent.x / cell) as u64).saturating_add(1);
            let rows = ((extent.y / cell) as u64).saturating_add(1);
            if cols.saturating_mul(rows) <= 4 * n as u64 + 16 || cell == f32::MAX {
                self.cols = cols.clamp(1, 1 << 20) as i32;
                self.rows = rows.clamp(1, 1 << 20) as i32;
                if cell == f32::MAX {
                    self.cols = 1;
                    self.rows = 1;
                }
                break;
            }
            cell = (cell * 1.25).min(f32::MAX);
        }
        self.origin = lo;
        self.moved = 0.0;
        self.advanced = 0.0;
        self.cell = cell;
        self.inv_cell = 1.0 / cell;

        let cells = (self.cols * self.rows) as usize;
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        self.cell_of.clear();
        self.cell_of.resize(n, 0);
        {
            let mut out = std::mem::take(&mut self.cell_of);
            let grid = &*self;
            let cell_of = |p: &Vec2| (grid.row_of(p.y) * grid.cols + grid.col_of(p.x)) as u32;
            // Four points per register, with the arithmetic of `col_of` and `row_of`:
            // subtract, scale, clamp (NaN to 0) and truncate.
            let (ox, oy) = (grid.origin.x, grid.origin.y);
            let origin = f32x8::new([ox, oy, ox, oy, ox, oy, ox, oy]);
            let inv_cell = f32x8::splat(grid.inv_cell);
            let (cx, cy) = ((grid.cols - 1) as f32, (grid.rows - 1) as f32);
            let last = f32x8::new([cx, cy, cx, cy, cx, cy, cx, cy]);
            let chunk = |(out, positions): (&mut [u32], &[Vec2])| {
                let (quads, rest) = positions.as_chunks::<4>();
                let (out_quads, out_rest) = out.split_at_mut(quads.len() * 4);
                for (o, q) in out_quads.chunks_exact_mut(4).zip(quads) {
                    let v = f32x8::new([
                        q[0].x, q[0].y, q[1].x, q[1].y, q[2].x, q[2].y, q[3].x, q[3].y,
                    ]);
                    let t = (v - origin) * inv_cell;
                    let t = t.simd_eq(t).bitselect(t, f32x8::ZERO); // NaN to 0
                    let t = t.fast_max(f32x8::ZERO).fast_min(last);
                    let c = t.fast_trunc_int().to_array();
                    for (l, o) in o.iter_mut().enumerate() {
                        *o = (c[2 * l + 1] * grid.cols + c[2 * l]) as u32;
                    }
                }
                out_rest
                    .iter_mut()
                    .zip(rest)
                    .for_each(|(c, p)| *c = cell_of(p));
            };
            if serial {
                chunk((&mut out, positions));
            } else {
                out.par_chunks_mut(REBUILD_CHUNK)
                    .zip(positions.par_chunks(REBUILD_CHUNK))
                    .for_each(chunk);
            }
            self.cell_of = out;
        }
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        // Every element below is overwritten, so the buffers only change length (no
        // clearing pass). The position columns have a lane of slack past the last entry,
        // for the query's whole-lane distance loop (its value never matters).
        self.entries.resize(n, GridEntry::default());
        self.xs.resize(n + LANES, f32::INFINITY);
        self.ys.resize(n + LANES, f32::INFINITY);
        self.radii.resize(n + LANES, 0.0);
        // The slack of a shrunk grid held entries: make it infinitely far again.
        self.xs[n..].fill(f32::INFINITY);
        self.ys[n..].fill(f32::INFINITY);
        self.orders.resize(n, 0);
        self.agent_of_entry.resize(n, 0);
        self.entry_of_agent.resize(n, 0);
        self.extra.resize(n, EntryExtra::default());
        self.uses_layers = uses_layers;
        // Stable placement: within a cell, entries keep column order. Only the indices are
        // placed one agent after another (`cell_start[c]` is the running insertion point,
        // restored afterwards); the entries are then gathered in parallel.
        for (i, &c) in self.cell_of.iter().enumerate() {
            let at = self.cell_start[c as usize];
            self.entry_of_agent[i] = at;
            self.agent_of_entry[at as usize] = i as u32;
            self.cell_start[c as usize] = at + 1;
        }
        for c in (1..=cells).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
        if agents.out_of_seq_order {
            // Within a cell, entries follow insertion order, not column order: a removal
            // moves the newest agent into the hole, and what depends on the entries' order
            // (the separation stage) must not see that.
            self.order_cells_by_insertion(&agents.seq);
        }
        // One pass per chunk of entries writes the entry, its extras and its columns.
        let agent_of_entry = &self.agent_of_entry;
        let gather = |c: usize, chunk: GatherChunk| {
            let (entries, extra, xs, ys, radii, orders) = chunk;
            let first = c * REBUILD_CHUNK;
            for (k, entry) in entries.iter_mut().enumerate() {
                let i = agent_of_entry[first + k] as usize;
                let position = positions[i];
                *entry = GridEntry {
                    position,
                    velocity: agents.velocity[i],
                    radius: agents.radius[i],
                    order: agents.seq[i],
                };
                extra[k] = EntryExtra {
                    priority: agents.params[i].priority,
                    layer: agents.params[i].layer,
                    // A locked, kinematic or paused agent avoids nobody: its partners take
                    // all of the avoidance (the half-planes, the separation), in both modes.
                    avoid_mask: if agents.params[i].fixed() {
                        0
                    } else {
                        agents.params[i].avoid_mask
                    },
                };
                (xs[k], ys[k]) = (position.x, position.y);
                (radii[k], orders[k]) = (entry.radius, entry.order);
            }
        };
        let (entries, extra) = (&mut self.entries, &mut self.extra);
        let (xs, ys, radii) = (&mut self.xs[..n], &mut self.ys[..n], &mut self.radii[..n]);
        let orders = &mut self.orders;
        if serial {
            entries
                .chunks_mut(REBUILD_CHUNK)
                .zip(extra.chunks_mut(REBUILD_CHUNK))
                .zip(xs.chunks_mut(REBUILD_CHUNK))
                .zip(ys.chunks_mut(REBUILD_CHUNK))
                .zip(radii.chunks_mut(REBUILD_CHUNK))
                .zip(orders.chunks_mut(REBUILD_CHUNK))
                .enumerate()
                .for_each(|(c, (((((a, b), x), y), r), o))| gather(c, (a, b, x, y, r, o)));
        } else {
            entries
                .par_chunks_mut(REBUILD_CHUNK)
                .zip(extra.par_chunks_mut(REBUILD_CHUNK))
                .zip(xs.par_chunks_mut(REBUILD_CHUNK))
                .zip(ys.par_chunks_mut(REBUILD_CHUNK))
                .zip(radii.par_chunks_mut(REBUILD_CHUNK))
                .zip(orders.par_chunks_mut(REBUILD_CHUNK))
                .enumerate()
                .for_each(|(c, (((((a, b), x), y), r), o))| gather(c, (a, b, x, y, r, o)));
        }
    }

    /// Sorts each cell's agents by insertion order `seq` (an insertion sort: cells hold a
    /// few agents, nearly in order) and updates the inverse map.
    fn order_cells_by_insertion(&mut self, seq: &[u32]) {
        let cells = self.cell_start.len() - 1;
        for c in 0..cells {
            let (start, end) = (self.cell_start[c] as usize, self.cell_start[c + 1] as usize);
            let run = &mut self.agent_of_entry[start..end];
            for k in 1..run.len() {
                let agent = run[k];
                let key = seq[agent as usize];
                let mut j = k;
                while j > 0 && seq[run[j - 1] as usize] > key {
                    run[j] = run[j - 1];
                    j -= 1;
                }
                run[j] = agent;
            }
            for (e, &agent) in run.iter().enumerate() {
                self.entry_of_agent[agent as usize] = (start + e) as u32;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shrunk_grid_leaves_no_entry_in_its_slack() {
        let agents = |n: u32| {
            let mut a = AgentColumns::default();
            for i in 0..n {
                a.push(
                    Vec2::new(i as f32, 0.0),
                    &crate::AgentParams::default(),
                    i,
                    i,
                );
            }
            a
        };
        let mut grid = Grid::new();
        grid.rebuild(&agents(40), 15.0, 4.0, false);
        grid.rebuild(&agents(10), 15.0, 4.0, false);
        // The lanes past the last entry are infinitely far, never a stale neighbour.
        assert!(grid.xs[10..]
            .iter()
            .chain(&grid.ys[10..])
            .all(|v| v.is_infinite()));
    }

    #[test]
    fn cells_of_wild_positions_are_those_of_the_scalar_rule() {
        let wild = [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -1.5,
            57.25,
            0.0,
            -0.0,
            1e-40,
        ];
        let mut agents = AgentColumns::default();
        for (i, &x) in wild.iter().enumerate() {
            for (j, &y) in wild.iter().enumerate() {
                let seq = (i * wild.len() + j) as u32;
                agents.push(Vec2::new(x, y), &crate::AgentParams::default(), seq, seq);
            }
        }
        // Ordinary agents around them, so the grid has many cells.
        for k in 0..200 {
            let p = Vec2::new((k % 20) as f32 * 3.0, (k / 20) as f32 * 3.0);
            agents.push(p, &crate::AgentParams::default(), 1000 + k, 1000 + k);
        }
        let mut grid = Grid::new();
        grid.rebuild(&agents, 15.0, 4.0, false);
        assert!(grid.cols > 4 && grid.rows > 4, "{:?}", grid.dims());
        for (i, p) in agents.position.iter().enumerate() {
            let want = (grid.row_of(p.y) * grid.cols + grid.col_of(p.x)) as u32;
            assert_eq!(grid.cell_of[i], want, "agent {i} at {p}");
        }
    }
}
