//! Radius queries: everyone within a distance of an agent or a point, at the entries'
//! current positions (the separation stage's queries, after the integration moved the
//! entries).

use super::{Grid, LANES};
use crate::math::abs_sq;
use glam::Vec2;
use wide::f32x8;

impl Grid {
    /// Whether entry `me` overlaps another entry it avoids or that avoids it, by more than
    /// the fraction `1 - sqrt(factor_sq)` of their radius sum: centre distance² below
    /// `(r_me + r_other)² · factor_sq`. Reads the position columns, so it must come
    /// before any [`Grid::nudge`]; `widest` is the largest radius.
    pub(crate) fn overlaps_any(&self, me: u32, widest: f32, factor_sq: f32) -> bool {
        debug_assert_eq!(self.moved, self.advanced, "overlaps_any after a nudge");
        let me_at = me as usize;
        let mine = self.entries[me_at];
        if self.uses_layers {
            let layers = self.extra[me_at];
            let mut any = false;
            self.for_each_within(me, mine.radius + widest, |j, dist_sq| {
                let sum = mine.radius + self.entries[j as usize].radius;
                let theirs = self.extra[j as usize];
                let related =
                    layers.avoid_mask & theirs.layer != 0 || theirs.avoid_mask & layers.layer != 0;
                any |= related && dist_sq < sum * sum * factor_sq;
            });
            return any;
        }
        let position = Vec2::new(self.xs[me_at], self.ys[me_at]);
        let (x0, x1, y0, y1) = self.cells_within(position, mine.radius + widest);
        let (px, py) = (f32x8::splat(position.x), f32x8::splat(position.y));
        let (radius, factor) = (f32x8::splat(mine.radius), f32x8::splat(factor_sq));
        for y in y0..=y1 {
            let row = (y * self.cols) as usize;
            let start = self.cell_start[row + x0 as usize] as usize;
            let end = self.cell_start[row + x1 as usize + 1] as usize;
            let padded = (end - start).div_ceil(LANES) * LANES;
            fn lanes(column: &[f32], start: usize, padded: usize) -> &[[f32; LANES]] {
                column[start..start + padded].as_chunks::<LANES>().0
            }
            let chunks = lanes(&self.xs, start, padded)
                .iter()
                .zip(lanes(&self.ys, start, padded))
                .zip(lanes(&self.radii, start, padded));
            for (c, ((x, y), r)) in chunks.enumerate() {
                let (dx, dy) = (px - f32x8::new(*x), py - f32x8::new(*y));
                let sum = radius + f32x8::new(*r);
                let mut close = (dx * dx + dy * dy).simd_lt(sum * sum * factor).to_bitmask();
                // Not with itself. Lanes past the run are other real entries (or the slack,
                // infinitely far): any of them overlapping counts as well.
                let base = start + c * LANES;
                if (base..base + LANES).contains(&me_at) {
                    close &= !(1 << (me_at - base));
                }
                if close != 0 {
                    return true;
                }
            }
        }
        false
    }

    /// The columns `x0..=x1` and rows `y0..=y1` of the cells that may hold an entry now
    /// within `radius` of `position`, widened by how far entries moved since the rebuild
    /// and by the rounding of positions.
    fn cells_within(&self, position: Vec2, radius: f32) -> (i32, i32, i32, i32) {
        let reach = (radius + self.moved) * (1.0 + 1e-5) + self.rounding_slack(position);
        (
            self.col_of(position.x - reach),
            self.col_of(position.x + reach),
            self.row_of(position.y - reach),
            self.row_of(position.y + reach),
        )
    }

    /// Calls `f(first, last)` for each run `first..last` of entries in the cells that may
    /// hold an entry within `radius` (m) of `position`, allowing for every entry having
    /// moved by up to `also_moved` (m) beyond what the grid itself tracks. Row by row, in
    /// cell order.
    pub(crate) fn for_each_run_near(
        &self,
        position: Vec2,
        radius: f32,
        also_moved: f32,
        mut f: impl FnMut(usize, usize),
    ) {
        if self.entries.is_empty() {
            return;
        }
        let (x0, x1, y0, y1) = self.cells_within(position, radius + also_moved);
        for y in y0..=y1 {
            let row = (y * self.cols) as usize;
            let start = self.cell_start[row + x0 as usize] as usize;
            let end = self.cell_start[row + x1 as usize + 1] as usize;
            f(start, end);
        }
    }

    /// Calls `f(entry, distance²)` for every other entry closer to entry `me` than
    /// `radius` (m), in cell order, at the entries' current positions.
    pub fn for_each_within(&self, me: u32, radius: f32, mut f: impl FnMut(u32, f32)) {
        if self.entries.is_empty() {
            return;
        }
        let position = self.entries[me as usize].position;
        let (x0, x1, y0, y1) = self.cells_within(position, radius);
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
}
