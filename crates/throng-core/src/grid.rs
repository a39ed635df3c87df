//! The neighbour index: a uniform grid rebuilt every step by a counting sort, and the
//! k-nearest-agents query on it.
//!
//! The grid covers the bounding box of the agents with square cells sized so that a cell
//! holds about one agent on average, and never more cells than a small multiple of the
//! agent count (so a sparse world costs no more memory than a dense one). Each cell's agents
//! lie contiguously in [`Grid::entries`] together with their positions, so a query reads
//! neighbouring memory instead of chasing indices.

use crate::agents::AgentColumns;
use crate::math::abs_sq;
use glam::Vec2;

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
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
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
    /// Column index of the agent of each entry.
    agent_of_entry: Vec<u32>,
    /// Entry of each agent (the inverse of `agent_of_entry`).
    entry_of_agent: Vec<u32>,
    extra: Vec<EntryExtra>,
    /// Whether any agent uses layers other than the default (all in layer 1, avoiding all).
    uses_layers: bool,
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

    /// The column index of the agent of each entry.
    pub fn agent_of_entry(&self) -> &[u32] {
        &self.agent_of_entry
    }

    /// The entry of each agent, by column index.
    pub fn entry_of_agent(&self) -> &[u32] {
        &self.entry_of_agent
    }

    /// Entries in cell order, for in-place position updates by the separation stage (the
    /// cell assignment is not updated: queries after such updates need a margin).
    pub(crate) fn entries_mut(&mut self) -> &mut [GridEntry] {
        &mut self.entries
    }

    /// Priority and layers of each entry.
    pub fn extra(&self) -> &[EntryExtra] {
        &self.extra
    }

    #[inline(always)]
    fn col_of(&self, x: f32) -> i32 {
        // `as` saturates (and maps NaN to 0), so a wild position cannot index out of range.
        (((x - self.origin.x) * self.inv_cell) as i32).clamp(0, self.cols - 1)
    }

    #[inline(always)]
    fn row_of(&self, y: f32) -> i32 {
        (((y - self.origin.y) * self.inv_cell) as i32).clamp(0, self.rows - 1)
    }

    /// Rebuilds the grid from the agents' columns. `cell_hint` (m) is the largest cell
    /// worth having (about half the neighbour distance); the cell shrinks towards the mean
    /// agent spacing in dense crowds and grows in sparse worlds so that there are never
    /// more than about four cells per agent. Reuses its buffers: no allocation once they
    /// have grown to the agent count.
    pub fn rebuild(&mut self, agents: &AgentColumns, cell_hint: f32) {
        let positions = &agents.position;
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
        let spacing = (extent.x * extent.y / count).sqrt();
        let mut cell = (1.5 * spacing).min(cell_hint.max(1e-3));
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
        self.cell = cell;
        self.inv_cell = 1.0 / cell;

        let cells = (self.cols * self.rows) as usize;
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        self.cell_of.clear();
        for p in positions {
            let c = (self.row_of(p.y) * self.cols + self.col_of(p.x)) as u32;
            self.cell_of.push(c);
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.entries.clear();
        self.entries.resize(n, GridEntry::default());
        self.agent_of_entry.clear();
        self.agent_of_entry.resize(n, 0);
        self.entry_of_agent.clear();
        self.entry_of_agent.resize(n, 0);
        self.extra.clear();
        self.extra.resize(n, EntryExtra::default());
        self.uses_layers = agents.layer.iter().any(|&l| l != 1)
            || agents.avoid_mask.iter().any(|&m| m != u32::MAX);
        // Stable placement: within a cell, entries keep column order. `cell_start[c]` is
        // used as the running insertion point and restored afterwards.
        for (i, &position) in positions.iter().enumerate() {
            let c = self.cell_of[i] as usize;
            let at = self.cell_start[c] as usize;
            self.entries[at] = GridEntry {
                position,
                velocity: agents.velocity[i],
                radius: agents.radius[i],
                order: agents.seq[i],
            };
            self.agent_of_entry[at] = i as u32;
            self.entry_of_agent[i] = at as u32;
            self.extra[at] = EntryExtra {
                priority: agents.priority[i],
                layer: agents.layer[i],
                avoid_mask: agents.avoid_mask[i],
            };
            self.cell_start[c] += 1;
        }
        for c in (1..=cells).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
    }

    /// The `k` nearest agents to entry `me` closer than `sqrt(range_sq)`, ordered by
    /// (squared distance, insertion order), into `out` (cleared and reused).
    ///
    /// The result does not depend on the order in which entries are visited, since the
    /// ordering key is total: it is exactly the `k` smallest keys within range.
    ///
    /// Only agents whose layers meet `mask` are considered.
    pub fn k_nearest(
        &self,
        me: u32,
        k: usize,
        range_sq: f32,
        mask: u32,
        out: &mut Vec<AgentNeighbor>,
    ) {
        if self.uses_layers {
            self.k_nearest_in::<true>(me, k, range_sq, mask, out)
        } else {
            self.k_nearest_in::<false>(me, k, range_sq, mask, out)
        }
    }

    fn k_nearest_in<const LAYERS: bool>(
        &self,
        me: u32,
        k: usize,
        range_sq: f32,
        mask: u32,
        out: &mut Vec<AgentNeighbor>,
    ) {
        out.clear();
        if k == 0 || self.entries.is_empty() || range_sq.is_nan() || range_sq <= 0.0 {
            return;
        }
        let position = self.entries[me as usize].position;
        let cx = self.col_of(position.x);
        let cy = self.row_of(position.y);
        // Everything strictly inside the range, until k are known; then strictly before
        // the k-th key.
        let mut limit = key(range_sq, 0);
        // First the 3 × 3 block around the agent: it usually holds the k nearest, so the
        // search radius then shrinks to the k-th distance before the wider scan.
        let (ax0, ax1) = ((cx - 1).max(0), (cx + 1).min(self.cols - 1));
        let (ay0, ay1) = ((cy - 1).max(0), (cy + 1).min(self.rows - 1));
        // Nearest cells first (the agent's own, then its row, then the nearer row), so that
        // few candidates have to be moved down the sorted list.
        self.collect::<LAYERS>(cy, cx, cx, position, me, mask, k, &mut limit, out);
        if ax0 < cx {
            self.collect::<LAYERS>(cy, ax0, cx - 1, position, me, mask, k, &mut limit, out);
        }
        if ax1 > cx {
            self.collect::<LAYERS>(cy, cx + 1, ax1, position, me, mask, k, &mut limit, out);
        }
        let below_first = position.y - (self.origin.y + cy as f32 * self.cell) < 0.5 * self.cell;
        let rows = if below_first {
            [cy - 1, cy + 1]
        } else {
            [cy + 1, cy - 1]
        };
        for y in rows {
            if (ay0..=ay1).contains(&y) {
                self.collect::<LAYERS>(y, ax0, ax1, position, me, mask, k, &mut limit, out);
            }
        }
        // Done if nothing outside the block can be nearer than the k-th found: the block
        // reaches one cell plus the agent's distance to its own cell's nearest side beyond
        // it in every direction (where the grid continues).
        if out.len() == k {
            let lo = self.origin + Vec2::new(cx as f32, cy as f32) * self.cell;
            let inner = position - lo;
            let reach = |has_more: bool, gap: f32| {
                if has_more {
                    self.cell + gap
                } else {
                    f32::INFINITY
                }
            };
            let clear = reach(cx > 0, inner.x)
                .min(reach(cx < self.cols - 1, self.cell - inner.x))
                .min(reach(cy > 0, inner.y))
                .min(reach(cy < self.rows - 1, self.cell - inner.y))
                * (1.0 - 1e-5);
            if clear * clear > f32::from_bits((limit >> 32) as u32) {
                return;
            }
        }
        // Then rows outwards from the agent's, each over the columns the search circle
        // reaches, skipping the block already scanned. The margins keep rounding from
        // ever pruning an agent the exact search would take.
        let mut d = 0;
        loop {
            let rows = [cy - d, cy + d];
            let mut reached = false;
            for &y in &rows[..if d == 0 { 1 } else { 2 }] {
                if y < 0 || y >= self.rows {
                    continue;
                }
                let band_lo = self.origin.y + y as f32 * self.cell;
                let gap = (band_lo - position.y)
                    .max(position.y - (band_lo + self.cell))
                    .max(0.0);
                let reach_sq = f32::from_bits((limit >> 32) as u32) * (1.0 + 1e-5);
                let room = reach_sq - gap * gap;
                if room < 0.0 {
                    continue;
                }
                reached = true;
                let half = room.sqrt() * (1.0 + 1e-5);
                let (x0, x1) = (
                    self.col_of(position.x - half),
                    self.col_of(position.x + half),
                );
                if (ay0..=ay1).contains(&y) {
                    if x0 < ax0 {
                        self.collect::<LAYERS>(
                            y,
                            x0,
                            ax0 - 1,
                            position,
                            me,
                            mask,
                            k,
                            &mut limit,
                            out,
                        );
                    }
                    if x1 > ax1 {
                        self.collect::<LAYERS>(
                            y,
                            ax1 + 1,
                            x1,
                            position,
                            me,
                            mask,
                            k,
                            &mut limit,
                            out,
                        );
                    }
                } else {
                    self.collect::<LAYERS>(y, x0, x1, position, me, mask, k, &mut limit, out);
                }
            }
            // Rows farther out are farther away: stop at the first pair out of reach.
            if !reached || (cy - d <= 0 && cy + d >= self.rows - 1) {
                break;
            }
            d += 1;
        }
    }

    /// Calls `f(entry, distance²)` for every other entry closer to entry `me` than
    /// `radius` (m), in cell order.
    pub fn for_each_within(&self, me: u32, radius: f32, mut f: impl FnMut(u32, f32)) {
        if self.entries.is_empty() {
            return;
        }
        let position = self.entries[me as usize].position;
        let reach = radius * (1.0 + 1e-5);
        let (x0, x1) = (
            self.col_of(position.x - reach),
            self.col_of(position.x + reach),
        );
        let (y0, y1) = (
            self.row_of(position.y - reach),
            self.row_of(position.y + reach),
        );
        let radius_sq = radius * radius;
        for y in y0..=y1 {
            let row = (y * self.cols) as usize;
            let start = self.cell_start[row + x0 as usize] as usize;
            let end = self.cell_start[row + x1 as usize + 1] as usize;
            for (e, entry) in self.entries[start..end].iter().enumerate() {
                let d = abs_sq(position - entry.position);
                let entry = (start + e) as u32;
                if d < radius_sq && entry != me {
                    f(entry, d);
                }
            }
        }
    }

    /// Offers every entry of cells `x0..=x1` of row `y` (one contiguous run) to the sorted
    /// list `out` of at most `k` neighbours; `limit` is the key an entry must be below
    /// (the range while the list is not full, then its last key).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn collect<const LAYERS: bool>(
        &self,
        y: i32,
        x0: i32,
        x1: i32,
        position: Vec2,
        me: u32,
        mask: u32,
        k: usize,
        limit: &mut u64,
        out: &mut Vec<AgentNeighbor>,
    ) {
        let row = (y * self.cols) as usize;
        let start = self.cell_start[row + x0 as usize] as usize;
        let end = self.cell_start[row + x1 as usize + 1] as usize;
        for (e, entry) in self.entries[start..end].iter().enumerate() {
            let key = key(abs_sq(position - entry.position), entry.order);
            if key >= *limit {
                continue;
            }
            let entry = (start + e) as u32;
            if entry == me || (LAYERS && self.extra[entry as usize].layer & mask == 0) {
                continue;
            }
            let cand = AgentNeighbor { key, entry };
            if out.len() < k {
                out.push(cand);
            }
            let list = out.as_mut_slice();
            let mut i = list.len() - 1;
            while i > 0 {
                let prev = list[i - 1];
                if prev.key < key {
                    break;
                }
                list[i] = prev;
                i -= 1;
            }
            list[i] = cand;
            if list.len() == k {
                *limit = list[k - 1].key;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The k nearest by brute force, with the same key and strict range.
    fn brute(points: &[Vec2], i: usize, k: usize, range_sq: f32, seq: &[u32]) -> Vec<u32> {
        let mut all: Vec<(f32, u32, u32)> = points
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
        let seq: Vec<u32> = (0..points.len() as u32)
            .map(|s| (s * 7919) % 10007)
            .collect();
        let mut agents = AgentColumns::default();
        for (i, p) in points.iter().enumerate() {
            agents.push(*p, &crate::AgentParams::default(), seq[i], i as u32);
        }
        let mut grid = Grid::new();
        grid.rebuild(&agents, range / 2.0);
        let mut out = Vec::new();
        for e in 0..points.len() as u32 {
            let i = grid.agent_of_entry()[e as usize] as usize;
            grid.k_nearest(e, k, range * range, u32::MAX, &mut out);
            let got: Vec<u32> = out
                .iter()
                .map(|n| grid.agent_of_entry()[n.entry as usize])
                .collect();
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
    fn k_nearest_matches_brute_force_on_a_jittered_lattice() {
        // Spacing 5 and range 15, as in the dense benchmark.
        let mut state = 99u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
        };
        let points: Vec<Vec2> = (0..900)
            .map(|i| {
                Vec2::new(
                    (i % 30) as f32 * 5.0 + next(),
                    (i / 30) as f32 * 5.0 + next(),
                )
            })
            .collect();
        check(&points, 10, 15.0);
        check(&points, 25, 15.0);
        // Exact ties: the lattice without jitter.
        let exact: Vec<Vec2> = (0..900)
            .map(|i| Vec2::new((i % 30) as f32 * 5.0, (i / 30) as f32 * 5.0))
            .collect();
        check(&exact, 10, 15.0);
        check(&exact, 4, 15.0);
    }

    #[test]
    fn agents_at_the_ends_of_the_f32_range_do_not_break_the_grid() {
        let points = [
            Vec2::new(-3.0e38, -3.0e38),
            Vec2::new(3.0e38, 3.0e38),
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
        ];
        check(&points, 10, 15.0);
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
