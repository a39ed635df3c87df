//! The fast k-nearest query, the one the step uses.
//!
//! For an agent in cell (cx, cy) it first takes the 3 × 3 block of cells around it (three
//! contiguous runs of entries, since cells are stored row by row) and computes the squared
//! distances of all of them eight at a time from the grid's position columns. It keeps the
//! candidates below a threshold guessed from the previous query's k-th distance (agents in
//! cell order have similar neighbourhoods), widening the threshold to the whole range when
//! too few pass and narrowing it by bisection when too many do, and sorts the dozen or so
//! survivors with a sorting network (`select`). When two kept distances tie where the
//! insertion order would decide, or the list is long, it falls back to an exact selection
//! on (distance², insertion order) keys. Last, if the search circle reaches beyond the
//! block, rows outwards from the agent's are scanned scalar, each over the columns the
//! circle reaches, with margins that keep rounding from ever pruning an agent that the
//! exact search would take.
//!
//! The result is always exactly the k smallest (distance², insertion order) keys within
//! range: the same list, in the same order, as `plain`'s, which the tests check on random
//! worlds.

use super::select::{sort_short, SHORT};
use super::{key, AgentNeighbor, Grid, LANES};
use crate::math::abs_sq;
use glam::Vec2;
use wide::f32x8;

/// Working memory of [`Grid::k_nearest_with`], reused from one query to the next so that
/// queries allocate nothing once it has grown.
#[derive(Clone, Debug, Default)]
pub struct QueryScratch {
    /// Squared distances to the candidates of the 3 × 3 block, in entry order.
    dist: Vec<f32>,
    /// Positions in `dist` of the candidates below the threshold.
    picked: Vec<u32>,
    /// Candidates of the general (unbounded) selection.
    cand: Vec<AgentNeighbor>,
    /// Squared distance to the k-th neighbour found by the previous query (0: none yet). A
    /// neighbour in cell order usually has a similar one, so it seeds the next threshold.
    last_kth: f32,
}

/// The `k` smallest of a short list of candidates, sorted, into `out` (empty): each is
/// inserted into the sorted prefix, and once `k` are held only a smaller one than the
/// `k`-th gets in. Fewer moves than sorting for the score or so of a typical query.
#[inline(always)]
fn smallest_k(cand: &[AgentNeighbor], k: usize, out: &mut Vec<AgentNeighbor>) {
    let (head, tail) = cand.split_at(k.min(cand.len()));
    for &c in head {
        out.push(c);
        let list = out.as_mut_slice();
        let mut j = list.len() - 1;
        while j > 0 && list[j - 1].key > c.key {
            list[j] = list[j - 1];
            j -= 1;
        }
        list[j] = c;
    }
    let list = out.as_mut_slice();
    for &c in tail {
        if c.key >= list[k - 1].key {
            continue;
        }
        let mut j = k - 1;
        while j > 0 && list[j - 1].key > c.key {
            list[j] = list[j - 1];
            j -= 1;
        }
        list[j] = c;
    }
}

/// How far beyond the previous query's k-th squared distance the next query first looks.
const GUESS_MARGIN: f32 = 1.2;

/// The number of set bits of each 4-bit mask (without relying on a popcount instruction,
/// which the baseline x86-64 target lacks).
const PACKED_LEN: [u8; 16] = [0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4];

/// For each 4-bit mask, the positions of its set bits, packed to the front.
const PACKED: [[u32; 4]; 16] = {
    let mut table = [[0u32; 4]; 16];
    let mut mask = 0;
    while mask < 16 {
        let (mut bit, mut at) = (0, 0);
        while bit < 4 {
            if mask >> bit & 1 == 1 {
                table[mask][at] = bit as u32;
                at += 1;
            }
            bit += 1;
        }
        mask += 1;
    }
    table
};

impl Grid {
    /// The `k` nearest agents to entry `me` closer than `sqrt(range_sq)`, ordered by
    /// (squared distance, insertion order), into `out` (cleared and reused).
    ///
    /// The result does not depend on the order in which entries are visited, since the
    /// ordering key is total: it is exactly the `k` smallest keys within range.
    ///
    /// Only agents whose layers meet `mask` are considered. This form allocates its working
    /// memory on each call; loops over many agents use [`Grid::k_nearest_with`].
    pub fn k_nearest(
        &self,
        me: u32,
        k: usize,
        range_sq: f32,
        mask: u32,
        out: &mut Vec<AgentNeighbor>,
    ) {
        self.k_nearest_with(me, k, range_sq, mask, out, &mut QueryScratch::default());
    }

    /// [`Grid::k_nearest`] with reusable working memory. The result is the same whatever
    /// `scratch` holds; consecutive entries queried with one scratch run fastest.
    pub fn k_nearest_with(
        &self,
        me: u32,
        k: usize,
        range_sq: f32,
        mask: u32,
        out: &mut Vec<AgentNeighbor>,
        scratch: &mut QueryScratch,
    ) {
        if self.uses_layers {
            self.k_nearest_in::<true>(me, k, range_sq, mask, out, scratch)
        } else {
            self.k_nearest_in::<false>(me, k, range_sq, mask, out, scratch)
        }
    }

    fn k_nearest_in<const LAYERS: bool>(
        &self,
        me: u32,
        k: usize,
        range_sq: f32,
        mask: u32,
        out: &mut Vec<AgentNeighbor>,
        scratch: &mut QueryScratch,
    ) {
        out.clear();
        // Without layers everyone is in layer 1 only.
        let nobody = !LAYERS && mask & 1 == 0;
        if k == 0 || nobody || self.entries.is_empty() || range_sq.is_nan() || range_sq <= 0.0 {
            return;
        }
        let me_at = me as usize;
        let position = Vec2::new(self.xs[me_at], self.ys[me_at]);
        let cx = self.col_of(position.x);
        let cy = self.row_of(position.y);
        // First the 3 × 3 block around the agent, three contiguous runs of entries: the
        // cells are sized so that it usually holds the k nearest.
        let (ax0, ax1) = ((cx - 1).max(0), (cx + 1).min(self.cols - 1));
        let (ay0, ay1) = ((cy - 1).max(0), (cy + 1).min(self.rows - 1));
        let mut runs = [(0usize, 0usize); 3];
        let mut total = 0;
        for (run, y) in runs.iter_mut().zip(ay0..=ay1) {
            let row = (y * self.cols) as usize;
            *run = (
                self.cell_start[row + ax0 as usize] as usize,
                self.cell_start[row + ax1 as usize + 1] as usize,
            );
            total += run.1 - run.0;
        }
        let runs = &runs[..(ay1 - ay0 + 1) as usize];
        if scratch.dist.len() < total + LANES {
            scratch.dist.resize(total + LANES, 0.0);
            scratch.picked.resize(total + LANES, 0);
        }
        // Candidate `j` of the block is entry `j + shift[r]`, `r` the run it falls in.
        let mut run_at = [usize::MAX; 3];
        let mut shift = [0usize; 3];
        // Squared distances, a whole number of lanes at a time: the columns have a lane of
        // slack past the last entry, and what a run computes past its end the next run
        // overwrites.
        let mut at = 0;
        let (px, py) = (f32x8::splat(position.x), f32x8::splat(position.y));
        for (r, &(start, end)) in runs.iter().enumerate() {
            (run_at[r], shift[r]) = (at, start.wrapping_sub(at));
            let n = end - start;
            let padded = n.div_ceil(LANES) * LANES;
            let (xs, ys) = (
                &self.xs[start..start + padded],
                &self.ys[start..start + padded],
            );
            let dist = &mut scratch.dist[at..at + padded];
            let chunks = dist.as_chunks_mut::<LANES>().0.iter_mut().zip(
                xs.as_chunks::<LANES>()
                    .0
                    .iter()
                    .zip(ys.as_chunks::<LANES>().0),
            );
            for (d, (x, y)) in chunks {
                // Separate multiplies and adds, as the scalar expression: the same bits.
                let (dx, dy) = (px - f32x8::new(*x), py - f32x8::new(*y));
                *d = (dx * dx + dy * dy).to_array();
            }
            let dist = &mut dist[..n];
            if LAYERS {
                for (d, extra) in dist.iter_mut().zip(&self.extra[start..end]) {
                    if extra.layer & mask == 0 {
                        *d = f32::INFINITY;
                    }
                }
            }
            if (start..end).contains(&me_at) {
                dist[me_at - start] = f32::INFINITY;
            }
            at += n;
        }
        let padded = total.div_ceil(LANES) * LANES;
        scratch.dist[total..padded].fill(f32::INFINITY);
        let lanes = &scratch.dist[..padded];
        let lanes = lanes.as_chunks::<LANES>().0;
        let below_mask = |chunk: &[f32; LANES], threshold: f32| {
            f32x8::new(*chunk)
                .simd_lt(f32x8::splat(threshold))
                .to_bitmask()
        };
        // Counted in the lanes (1.0 per candidate below) and summed once.
        let below = |threshold: f32| {
            let (limit, one) = (f32x8::splat(threshold), f32x8::splat(1.0));
            let counts = lanes.iter().fold(f32x8::ZERO, |n, c| {
                n + (f32x8::new(*c).simd_lt(limit) & one)
            });
            counts.reduce_add() as usize
        };
        let dist = &scratch.dist[..total];
        let entry = |j: u32| {
            let j = j as usize;
            let r = (j >= run_at[1]) as usize + (j >= run_at[2]) as usize;
            j.wrapping_add(shift[r]) as u32
        };
        // The threshold a candidate must be below: first a little beyond the previous
        // query's k-th distance; the whole range if fewer than k pass; smaller (counts
        // grow with the area, the squared distance) if so many pass that they would not fit
        // the sorting network.
        let mut threshold = if scratch.last_kth > 0.0 {
            (GUESS_MARGIN * scratch.last_kth).min(range_sq)
        } else {
            range_sq
        };
        // The positions of the candidates below a threshold, without a branch per
        // candidate: four lanes at a time through a table of their packed positions.
        let picked = &mut scratch.picked[..padded];
        let mut pick = |threshold: f32| {
            let mut kept = 0;
            for (c, chunk) in lanes.iter().enumerate() {
                let bits = below_mask(chunk, threshold);
                for half in 0..2 {
                    let nibble = ((bits >> (4 * half)) & 0xf) as usize;
                    let base = (c * LANES + 4 * half) as u32;
                    for (slot, &lane) in picked[kept..kept + 4].iter_mut().zip(&PACKED[nibble]) {
                        *slot = base + lane;
                    }
                    kept += PACKED_LEN[nibble] as usize;
                }
            }
            kept
        };
        let mut kept = pick(threshold);
        if kept < k && threshold < range_sq {
            threshold = range_sq;
            kept = pick(threshold);
        }
        if kept > SHORT && k < SHORT {
            // First a guess from the density, then a few bisections (counting only)
            // between a threshold that keeps too few and one that keeps too many.
            let (mut few, mut many) = (0.0, threshold);
            let mut trial = threshold * (k + 2) as f32 / kept as f32;
            for _ in 0..4 {
                let c = below(trial);
                if c > SHORT {
                    many = trial;
                } else if c >= k {
                    kept = pick(trial);
                    break;
                } else {
                    few = trial;
                }
                trial = 0.5 * (few + many);
            }
        }
        let picked = &scratch.picked[..kept];
        let sorted = kept <= SHORT && {
            // Sort by (distance², entry), then check that no two
            // distances tie where the insertion order would decide.
            let mut keys = [0u64; SHORT];
            for (key, &j) in keys.iter_mut().zip(picked) {
                *key = ((dist[j as usize].to_bits() as u64) << 32) | entry(j) as u64;
            }
            sort_short(&mut keys, kept);
            let take = kept.min(k);
            let looked = (take + 1).min(kept);
            let ties = keys[..looked].windows(2).any(|w| w[0] >> 32 == w[1] >> 32);
            if !ties {
                for &key in &keys[..take] {
                    let e = (key & 0xffff_ffff) as u32;
                    out.push(AgentNeighbor {
                        key: (key & !0xffff_ffff) | self.orders[e as usize] as u64,
                        entry: e,
                    });
                }
            }
            !ties
        };
        if !sorted {
            let cand = &mut scratch.cand;
            cand.clear();
            cand.extend(picked.iter().map(|&j| {
                let e = entry(j);
                AgentNeighbor {
                    key: key(dist[j as usize], self.orders[e as usize]),
                    entry: e,
                }
            }));
            if kept > 4 * k + 16 {
                cand.select_nth_unstable(k - 1);
                cand.truncate(k);
                cand.sort_unstable();
                out.extend_from_slice(cand);
            } else {
                smallest_k(cand, k, out);
            }
        }
        // Everything strictly inside the range, until k are known; then strictly before
        // the k-th key.
        let mut limit = if out.len() == k {
            out[k - 1].key
        } else {
            key(range_sq, 0)
        };
        scratch.last_kth = f32::from_bits((limit >> 32) as u32);
        // Done if nothing outside the block can be nearer than the limit: the block
        // reaches one cell plus the agent's distance to its own cell's nearest side beyond
        // it in every direction (where the grid continues).
        let lo = self.origin + Vec2::new(cx as f32, cy as f32) * self.cell;
        let inner = position - lo;
        let reach = |has_more: bool, gap: f32| {
            if has_more {
                self.cell + gap
            } else {
                f32::INFINITY
            }
        };
        let slack = self.rounding_slack(position);
        let clear = (reach(cx > 0, inner.x)
            .min(reach(cx < self.cols - 1, self.cell - inner.x))
            .min(reach(cy > 0, inner.y))
            .min(reach(cy < self.rows - 1, self.cell - inner.y))
            - slack)
            .max(0.0)
            * (1.0 - 1e-5);
        if clear * clear > f32::from_bits((limit >> 32) as u32) {
            return;
        }
        // Then rows outwards from the agent's, each over the columns the search circle
        // reaches, skipping the block already scanned. The margins keep rounding from
        // ever pruning an agent the exact search would take.
        let seeker = Seeker {
            position,
            me,
            mask,
            k,
        };
        let mut d = 0;
        loop {
            let rows = [cy - d, cy + d];
            let mut reached = false;
            for &y in &rows[..if d == 0 { 1 } else { 2 }] {
                if y < 0 || y >= self.rows {
                    continue;
                }
                let band_lo = self.origin.y + y as f32 * self.cell;
                let gap = ((band_lo - position.y).max(position.y - (band_lo + self.cell)) - slack)
                    .max(0.0);
                let reach_sq = f32::from_bits((limit >> 32) as u32) * (1.0 + 1e-5);
                let room = reach_sq - gap * gap;
                if room < 0.0 {
                    continue;
                }
                reached = true;
                let half = room.sqrt() * (1.0 + 1e-5) + slack;
                let (x0, x1) = (
                    self.col_of(position.x - half),
                    self.col_of(position.x + half),
                );
                if (ay0..=ay1).contains(&y) {
                    if x0 < ax0 {
                        self.collect::<LAYERS>((y, x0, ax0 - 1), &seeker, &mut limit, out);
                    }
                    if x1 > ax1 {
                        self.collect::<LAYERS>((y, ax1 + 1, x1), &seeker, &mut limit, out);
                    }
                } else {
                    self.collect::<LAYERS>((y, x0, x1), &seeker, &mut limit, out);
                }
            }
            // Rows farther out are farther away: stop at the first pair out of reach.
            if !reached || (cy - d <= 0 && cy + d >= self.rows - 1) {
                break;
            }
            d += 1;
        }
    }

    /// Offers every entry of cells `x0..=x1` of row `y` (one contiguous run) to the sorted
    /// list `out` of at most `seeker.k` neighbours; `limit` is the key an entry must be
    /// below (the range while the list is not full, then its last key).
    #[inline(always)]
    fn collect<const LAYERS: bool>(
        &self,
        (y, x0, x1): (i32, i32, i32),
        seeker: &Seeker,
        limit: &mut u64,
        out: &mut Vec<AgentNeighbor>,
    ) {
        let Seeker {
            position,
            me,
            mask,
            k,
        } = *seeker;
        let row = (y * self.cols) as usize;
        let start = self.cell_start[row + x0 as usize] as usize;
        let end = self.cell_start[row + x1 as usize + 1] as usize;
        let candidates = self.xs[start..end]
            .iter()
            .zip(&self.ys[start..end])
            .zip(&self.orders[start..end]);
        for (e, ((&x, &y), &order)) in candidates.enumerate() {
            let key = key(abs_sq(position - Vec2::new(x, y)), order);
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

/// The agent whose neighbours a search collects.
#[derive(Clone, Copy)]
struct Seeker {
    /// Its position, m.
    position: Vec2,
    /// Its own entry, never its own neighbour.
    me: u32,
    /// The layers it avoids.
    mask: u32,
    /// The most neighbours it keeps.
    k: usize,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::agents::AgentColumns;

    /// A seeded sequence of numbers in [0, 1) (a 64-bit linear congruential generator).
    fn uniform(seed: u64) -> impl FnMut() -> f32 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32
        }
    }

    /// A `side` × `side` square lattice of `spacing`, row by row from `origin`.
    fn lattice(side: usize, spacing: f32, origin: Vec2) -> Vec<Vec2> {
        (0..side * side)
            .map(|i| origin + Vec2::new((i % side) as f32, (i / side) as f32) * spacing)
            .collect()
    }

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
        // Cells from a fraction of an agent to many agents each, so that both the block
        // and the wider scan decide results.
        for per_cell in [0.3, 1.0, 2.25, 4.0, 30.0] {
            let mut grid = Grid::new();
            grid.rebuild(&agents, range, per_cell, false);
            let mut out = Vec::new();
            let mut scratch = QueryScratch::default();
            for e in 0..points.len() as u32 {
                let i = grid.agent_of_entry()[e as usize] as usize;
                grid.k_nearest_with(e, k, range * range, u32::MAX, &mut out, &mut scratch);
                let got: Vec<u32> = out
                    .iter()
                    .map(|n| grid.agent_of_entry()[n.entry as usize])
                    .collect();
                let want = brute(points, i, k, range * range, &seq);
                assert_eq!(got, want, "agent {i}, {per_cell} per cell");
            }
        }
    }

    #[test]
    fn k_nearest_matches_brute_force_on_random_points() {
        let mut next = uniform(12345);
        let points: Vec<Vec2> = (0..800)
            .map(|_| Vec2::new(next() * 200.0 - 100.0, next() * 60.0))
            .collect();
        check(&points, 10, 15.0);
        check(&points, 3, 4.0);
        check(&points, 0, 15.0);
    }

    #[test]
    fn k_nearest_matches_brute_force_on_a_lattice_full_of_ties() {
        let points = lattice(20, 2.0, Vec2::ZERO);
        check(&points, 10, 15.0);
        check(&points, 4, 2.5);
    }

    #[test]
    fn k_nearest_matches_brute_force_on_a_jittered_lattice() {
        // Spacing 5 and range 15, as in the dense benchmark.
        let mut unit = uniform(99);
        let mut next = || unit() * 2.0 - 1.0;
        let points: Vec<Vec2> = lattice(30, 5.0, Vec2::ZERO)
            .into_iter()
            .map(|p| p + Vec2::new(next(), next()))
            .collect();
        check(&points, 10, 15.0);
        check(&points, 25, 15.0);
        // Exact ties: the lattice without jitter.
        let exact = lattice(30, 5.0, Vec2::ZERO);
        check(&exact, 10, 15.0);
        check(&exact, 4, 15.0);
    }

    #[test]
    fn k_nearest_matches_brute_force_far_from_the_origin() {
        // Where an ulp is 6 cm, cell edges are misplaced by more than a relative margin.
        let mut next = uniform(5);
        let offset = Vec2::new(-770_000.0, -539_000.0);
        let square = lattice(17, 1.5, offset);
        check(&square, 1, 2.0);
        check(&square, 10, 15.0);
        let scattered: Vec<Vec2> = (0..600)
            .map(|_| offset + Vec2::new(next() * 60.0, next() * 60.0))
            .collect();
        check(&scattered, 1, 2.0);
        check(&scattered, 10, 6.0);
    }

    #[test]
    fn a_mask_outside_the_default_layer_finds_nobody() {
        let mut agents = AgentColumns::default();
        for i in 0..10 {
            agents.push(
                Vec2::new(i as f32, 0.0),
                &crate::AgentParams::default(),
                i,
                i,
            );
        }
        let mut grid = Grid::new();
        grid.rebuild(&agents, 15.0, 4.0, false);
        let mut out = Vec::new();
        grid.k_nearest(0, 5, 225.0, 1, &mut out);
        assert_eq!(out.len(), 5);
        grid.k_nearest(0, 5, 225.0, 2, &mut out);
        assert!(out.is_empty());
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
