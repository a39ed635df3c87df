//! [`DiscIndex`]: "who is near this disc", for everything outside the step.
//!
//! The step has its own neighbour grid, rebuilt every step and shaped for its k-nearest
//! query. Everything else that asks which discs lie near a point (placing a scene's
//! agents one by one without overlaps, spawning into a crowd, measuring separations and
//! collisions) asks this index: discs are put into square cells by their centres, and a
//! query visits the cells a disc of the query's reach can touch. Discs given all at once
//! ([`DiscIndex::build`], [`DiscIndex::rebuild`]) go into a dense grid sorted by cell
//! (a counting sort: two arrays, no allocation per cell); discs inserted one by one go into
//! a hash map of cells. Results never depend on the hash map's order: every query answers
//! by key (the order of insertion).

use glam::{DVec2, Vec2};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A small hasher for cell coordinates (SipHash's resistance to chosen keys buys nothing
/// here, and a query hashes a cell for every cell it visits).
#[derive(Clone, Copy, Debug, Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn finish(&self) -> u64 {
        // A final mix, so that neighbouring cells land in distant buckets.
        let mut h = self.0;
        h ^= h >> 31;
        h = h.wrapping_mul(0x9e37_79b9_7f4a_7c15);
        h ^ (h >> 29)
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u64(*b as u64);
        }
    }

    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(23) ^ v).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    }

    fn write_i64(&mut self, v: i64) {
        self.write_u64(v as u64);
    }
}

type Cells = HashMap<(i64, i64), Vec<u32>, BuildHasherDefault<CellHasher>>;

/// The discs given all at once: a grid of `nx × ny` cells from cell `(x0, y0)`, the keys
/// of cell `c` (row-major) at `items[start[c]..start[c + 1]]`, ascending.
#[derive(Clone, Debug, Default)]
struct Dense {
    x0: i64,
    y0: i64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Dense {
    /// The keys in cells `x0..=x1` of row `y` (all in the grid): one slice, for the cells
    /// of a row lie side by side.
    fn row(&self, y: i64, x0: i64, x1: i64) -> &[u32] {
        let row = (y - self.y0) as usize * self.nx;
        let (a, b) = (
            row + (x0 - self.x0) as usize,
            row + (x1 - self.x0) as usize + 1,
        );
        match (self.start.get(a), self.start.get(b)) {
            (Some(&a), Some(&b)) => self.items.get(a as usize..b as usize).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// Its cells' box (lower and upper cell coordinates), `None` when it has no cells.
    fn bounds(&self) -> Option<((i64, i64), (i64, i64))> {
        (self.nx > 0 && self.ny > 0).then(|| {
            (
                (self.x0, self.y0),
                (self.x0 + self.nx as i64 - 1, self.y0 + self.ny as i64 - 1),
            )
        })
    }
}

/// A set of discs (centre, radius) indexed for nearness queries. Each disc has a key, the
/// number of discs inserted before it.
#[derive(Clone, Debug, Default)]
pub struct DiscIndex {
    cell: f64,
    /// The discs of the last [`DiscIndex::rebuild`].
    dense: Dense,
    /// The discs inserted one by one since.
    cells: Cells,
    discs: Vec<(Vec2, f32)>,
    /// The largest radius, m.
    widest: f32,
    /// Lower and upper occupied cell coordinates of `cells`.
    lo: (i64, i64),
    hi: (i64, i64),
    /// Each disc's cell, while rebuilding.
    scratch: Vec<(i64, i64)>,
}

impl DiscIndex {
    /// An empty index with square cells of side `cell` (m): about the distance queries
    /// look over, for instance twice the largest radius for overlap queries. A side that is
    /// not a positive finite number becomes 1 m.
    pub fn with_cell(cell: f32) -> Self {
        let cell = if cell.is_finite() && cell > 0.0 {
            cell as f64
        } else {
            1.0
        };
        DiscIndex {
            cell,
            lo: (i64::MAX, i64::MAX),
            hi: (i64::MIN, i64::MIN),
            ..DiscIndex::default()
        }
    }

    /// All the discs at once, keys in order, with cells sized for them: at least twice the
    /// largest radius, and no more than about four cells per disc over their extent.
    pub fn build(centers: &[Vec2], radii: &[f32]) -> Self {
        let mut index = DiscIndex::default();
        index.rebuild(centers, radii);
        index
    }

    /// Replaces every disc by `centers` and `radii`, keys in order, with cells sized as
    /// [`DiscIndex::build`] sizes them: the way to index a new state of a crowd at every
    /// step without allocating anew.
    pub fn rebuild(&mut self, centers: &[Vec2], radii: &[f32]) {
        debug_assert_eq!(centers.len(), radii.len());
        let widest = radii.iter().fold(0.0f32, |m, r| m.max(*r));
        let (mut lo, mut hi) = (DVec2::INFINITY, DVec2::NEG_INFINITY);
        for c in centers.iter().filter(|c| c.is_finite()) {
            lo = lo.min(c.as_dvec2());
            hi = hi.max(c.as_dvec2());
        }
        let extent = if lo.x <= hi.x { hi - lo } else { DVec2::ZERO };
        let budget = (4 * centers.len()).max(16) as f64;
        let spread = (extent.x.max(1e-3) * extent.y.max(1e-3) / budget).sqrt();
        let cell = (2.0 * widest as f64).max(spread).max(1e-3);
        // Wider cells while the grid over the extent would hold more than the budget (a
        // crowd in a line); each doubling cuts the count about fourfold.
        let mut cell = if cell.is_finite() { cell } else { 1.0 };
        while (extent.x / cell + 1.0) * (extent.y / cell + 1.0) > budget && cell < 1e300 {
            cell *= 2.0;
        }
        self.cell = cell;
        self.cells.clear();
        self.discs.clear();
        self.lo = (i64::MAX, i64::MAX);
        self.hi = (i64::MIN, i64::MIN);
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.clear();
        let (mut c0, mut c1) = ((i64::MAX, i64::MAX), (i64::MIN, i64::MIN));
        for c in centers {
            let k = self.cell_of(*c);
            c0 = (c0.0.min(k.0), c0.1.min(k.1));
            c1 = (c1.0.max(k.0), c1.1.max(k.1));
            scratch.push(k);
        }
        let area = if centers.is_empty() {
            0
        } else {
            (c1.0 - c0.0 + 1) as u128 * (c1.1 - c0.1 + 1) as u128
        };
        let d = &mut self.dense;
        if area == 0 || area > 2 * budget as u128 {
            // No discs, or one far from the others (not a finite point, say): the hash map.
            d.nx = 0;
            d.ny = 0;
            self.widest = 0.0;
            for (c, r) in centers.iter().zip(radii) {
                self.insert(*c, *r);
            }
            self.scratch = scratch;
            return;
        }
        (d.x0, d.y0) = c0;
        d.nx = (c1.0 - c0.0 + 1) as usize;
        d.ny = (c1.1 - c0.1 + 1) as usize;
        let nx = d.nx;
        let index = |k: &(i64, i64)| (k.1 - c0.1) as usize * nx + (k.0 - c0.0) as usize;
        let cells = d.nx * d.ny;
        // A counting sort: `start[c + 1]` counts cell c, then holds where it ends; filled
        // from the end through the discs backwards, each start comes down to its place and
        // the keys of a cell ascend.
        d.start.clear();
        d.start.resize(cells + 1, 0);
        for k in &scratch {
            d.start[index(k) + 1] += 1;
        }
        for c in 0..cells {
            d.start[c + 1] += d.start[c];
        }
        d.items.clear();
        d.items.resize(centers.len(), 0);
        for (key, k) in scratch.iter().enumerate().rev() {
            let c = index(k) + 1;
            d.start[c] -= 1;
            d.items[d.start[c] as usize] = key as u32;
        }
        // `start[c + 1]` is now where cell c starts: shift down by one.
        d.start.copy_within(1.., 0);
        if let Some(last) = d.start.last_mut() {
            *last = centers.len() as u32;
        }
        self.discs
            .extend(centers.iter().copied().zip(radii.iter().copied()));
        self.widest = widest;
        self.scratch = scratch;
    }

    /// The cell of `p`: its coordinates, saturated far out (f64 holds every f32).
    fn cell_of(&self, p: Vec2) -> (i64, i64) {
        let c = |v: f32| {
            let q = (v as f64 / self.cell).floor();
            if q.is_nan() {
                0
            } else {
                q.clamp(-1e15, 1e15) as i64
            }
        };
        (c(p.x), c(p.y))
    }

    /// Adds a disc; returns its key.
    pub fn insert(&mut self, center: Vec2, radius: f32) -> u32 {
        let key = self.discs.len() as u32;
        self.discs.push((center, radius));
        self.widest = self.widest.max(radius);
        let c = self.cell_of(center);
        self.lo = (self.lo.0.min(c.0), self.lo.1.min(c.1));
        self.hi = (self.hi.0.max(c.0), self.hi.1.max(c.1));
        self.cells.entry(c).or_default().push(key);
        key
    }

    /// The side of the cells, m.
    pub fn cell_side(&self) -> f32 {
        self.cell as f32
    }

    /// Number of discs.
    pub fn len(&self) -> usize {
        self.discs.len()
    }

    /// Whether there are no discs.
    pub fn is_empty(&self) -> bool {
        self.discs.is_empty()
    }

    /// The centre and radius of the disc `key`.
    pub fn disc(&self, key: u32) -> (Vec2, f32) {
        self.discs[key as usize]
    }

    /// Calls `f(key)` for every disc whose centre may lie within `reach` of `p` (m): all
    /// the discs of the cells a circle of that radius touches (a superset: check the
    /// distance), first those of the dense grid, then those inserted one by one. When the
    /// box holds more cells than the hash map has, its occupied cells are visited instead,
    /// sorted.
    fn for_each_candidate(&self, p: Vec2, reach: f32, mut f: impl FnMut(u32)) {
        if self.discs.is_empty() {
            return;
        }
        // A little wider, so that rounding cannot hide a disc the exact test takes.
        let reach = reach.max(0.0) * (1.0 + 1e-4);
        let (a, b) = (
            self.cell_of(p - Vec2::splat(reach)),
            self.cell_of(p + Vec2::splat(reach)),
        );
        if let Some((lo, hi)) = self.dense.bounds() {
            let (x0, y0) = (a.0.max(lo.0), a.1.max(lo.1));
            let (x1, y1) = (b.0.min(hi.0), b.1.min(hi.1));
            if x0 <= x1 {
                for y in y0..=y1 {
                    self.dense.row(y, x0, x1).iter().for_each(|&k| f(k));
                }
            }
        }
        if self.cells.is_empty() {
            return;
        }
        let (x0, y0) = (a.0.max(self.lo.0), a.1.max(self.lo.1));
        let (x1, y1) = (b.0.min(self.hi.0), b.1.min(self.hi.1));
        if x0 > x1 || y0 > y1 {
            return;
        }
        let area = (x1 - x0 + 1) as u128 * (y1 - y0 + 1) as u128;
        if area <= self.cells.len() as u128 {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    if let Some(keys) = self.cells.get(&(x, y)) {
                        keys.iter().for_each(|&k| f(k));
                    }
                }
            }
        } else {
            let mut cells: Vec<&(i64, i64)> = self
                .cells
                .keys()
                .filter(|c| (x0..=x1).contains(&c.0) && (y0..=y1).contains(&c.1))
                .collect();
            cells.sort_unstable_by_key(|c| (c.1, c.0));
            for c in cells {
                if let Some(keys) = self.cells.get(c) {
                    keys.iter().for_each(|&k| f(k));
                }
            }
        }
    }

    /// Calls `f(key, distance²)` for every disc whose centre lies closer to `p` than
    /// `radius` (m), in an order that depends on the discs only.
    pub fn for_each_within(&self, p: Vec2, radius: f32, mut f: impl FnMut(u32, f32)) {
        let radius_sq = radius * radius;
        self.for_each_candidate(p, radius, |k| {
            let d = p.distance_squared(self.discs[k as usize].0);
            if d < radius_sq {
                f(k, d);
            }
        });
    }

    /// The first disc (lowest key) that a disc of `radius` at `p` would overlap by more than
    /// the fraction `tolerance` of their radius sum, with the distance between the centres
    /// (m). Touching is not overlapping.
    pub fn overlapping(&self, p: Vec2, radius: f32, tolerance: f32) -> Option<(u32, f32)> {
        let mut best: Option<(u32, f32)> = None;
        self.for_each_candidate(p, radius + self.widest, |k| {
            let (q, r) = self.discs[k as usize];
            let d = p.distance(q);
            if d < (radius + r) * (1.0 - tolerance) && best.is_none_or(|b| k < b.0) {
                best = Some((k, d));
            }
        });
        best
    }

    /// The disc nearest to `p`'s edge by gap (centre distance minus the sum of both radii,
    /// `distance − (radius + r)`, m; negative for an overlap) among all but `except`, with
    /// that gap; ties go to the lower key. `None` without another disc.
    pub fn nearest_gap(&self, p: Vec2, radius: f32, except: Option<u32>) -> Option<(u32, f32)> {
        self.nearest_gap_below(p, radius, except, f32::INFINITY)
    }

    /// As [`DiscIndex::nearest_gap`], but only a disc whose gap is below `bound` (m)
    /// counts, and the search stops as soon as no further disc can be below it: the way to
    /// find the smallest gap over a whole crowd without walking far from every disc.
    pub fn nearest_gap_below(
        &self,
        p: Vec2,
        radius: f32,
        except: Option<u32>,
        bound: f32,
    ) -> Option<(u32, f32)> {
        if self.discs.is_empty() {
            return None;
        }
        let mut best: Option<(u32, f32)> = None;
        let consider = |k: u32, best: &mut Option<(u32, f32)>| {
            if Some(k) == except {
                return;
            }
            let (q, r) = self.discs[k as usize];
            let gap = p.distance(q) - (radius + r);
            let better = match *best {
                None => gap < bound,
                Some((bk, bg)) => gap < bg || (gap == bg && k < bk),
            };
            if better {
                *best = Some((k, gap));
            }
        };
        // Look ever wider, until what lies further cannot be nearer than the best found.
        let mut reach = (self.cell as f32).max(radius + self.widest);
        // Once the reach passes every occupied cell, a wider look finds nothing more.
        let (px, py) = (p.x as f64, p.y as f64);
        let (lo, hi) = match self.dense.bounds() {
            Some((dlo, dhi)) if !self.cells.is_empty() => (
                (dlo.0.min(self.lo.0), dlo.1.min(self.lo.1)),
                (dhi.0.max(self.hi.0), dhi.1.max(self.hi.1)),
            ),
            Some(b) => b,
            None => (self.lo, self.hi),
        };
        let (x0, x1) = (lo.0 as f64 * self.cell, (hi.0 + 1) as f64 * self.cell);
        let (y0, y1) = (lo.1 as f64 * self.cell, (hi.1 + 1) as f64 * self.cell);
        let far = [px - x0, x1 - px, py - y0, y1 - py]
            .into_iter()
            .fold(self.cell, f64::max) as f32;
        loop {
            self.for_each_candidate(p, reach, |k| consider(k, &mut best));
            let limit = best.map_or(bound, |(_, g)| g);
            if limit + radius + self.widest <= reach || reach > far {
                return best;
            }
            reach *= 2.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute_overlapping(discs: &[(Vec2, f32)], p: Vec2, r: f32, tol: f32) -> Option<u32> {
        discs
            .iter()
            .position(|(q, rq)| p.distance(*q) < (r + rq) * (1.0 - tol))
            .map(|k| k as u32)
    }

    fn brute_gap(
        discs: &[(Vec2, f32)],
        p: Vec2,
        r: f32,
        except: Option<u32>,
    ) -> Option<(u32, f32)> {
        let mut best: Option<(u32, f32)> = None;
        for (k, (q, rq)) in discs.iter().enumerate() {
            if Some(k as u32) == except {
                continue;
            }
            let g = p.distance(*q) - (r + rq);
            if best.is_none_or(|(_, b)| g < b) {
                best = Some((k as u32, g));
            }
        }
        best
    }

    proptest! {
        #[test]
        fn queries_agree_with_brute_force(
            discs in prop::collection::vec(
                ((-50.0f32..50.0, -50.0f32..50.0), 0.05f32..3.0), 0..80),
            probe in ((-60.0f32..60.0, -60.0f32..60.0), 0.05f32..3.0),
            far in prop_oneof![Just(0.0f32), Just(9.0e6f32)],
            mode in 0u8..4,
            bound in prop_oneof![Just(f32::INFINITY), -2.0f32..20.0],
        ) {
            let discs: Vec<(Vec2, f32)> = discs
                .into_iter()
                .map(|((x, y), r)| (Vec2::new(x + far, y), r))
                .collect();
            let p = Vec2::new(probe.0.0 + far, probe.0.1);
            let r = probe.1;
            let (c, rs): (Vec<Vec2>, Vec<f32>) = discs.iter().copied().unzip();
            let index = match mode {
                0 => {
                    let mut i = DiscIndex::with_cell(1.7);
                    discs.iter().for_each(|(c, r)| { i.insert(*c, *r); });
                    i
                }
                1 => DiscIndex::build(&c, &rs),
                3 => {
                    // Half built at once, the rest inserted one by one.
                    let h = c.len() / 2;
                    let mut i = DiscIndex::build(&c[..h], &rs[..h]);
                    discs[h..].iter().for_each(|(c, r)| { i.insert(*c, *r); });
                    i
                }
                _ => {
                    // Reused: first another crowd, then a shifted one, then these discs.
                    let mut i = DiscIndex::build(&[Vec2::new(far, 0.0)], &[5.0]);
                    let shifted: Vec<Vec2> = c.iter().map(|v| *v + Vec2::new(0.3, 0.0)).collect();
                    i.rebuild(&shifted, &rs);
                    i.rebuild(&c, &rs);
                    i
                }
            };
            prop_assert_eq!(
                index.overlapping(p, r, 1e-4).map(|o| o.0),
                brute_overlapping(&discs, p, r, 1e-4)
            );
            let mut within: Vec<u32> = Vec::new();
            index.for_each_within(p, 7.5, |k, _| within.push(k));
            within.sort_unstable();
            let want: Vec<u32> = (0..discs.len() as u32)
                .filter(|&k| p.distance_squared(discs[k as usize].0) < 7.5 * 7.5)
                .collect();
            prop_assert_eq!(within, want);
            let except = (!discs.is_empty()).then_some(0);
            let got = index.nearest_gap(p, r, except);
            let want = brute_gap(&discs, p, r, except);
            prop_assert_eq!(got, want);
            let below = index.nearest_gap_below(p, r, except, bound);
            prop_assert_eq!(below, want.filter(|g| g.1 < bound));
        }
    }

    #[test]
    fn a_huge_query_over_a_sparse_index_visits_only_occupied_cells() {
        let mut i = DiscIndex::with_cell(1e-3);
        i.insert(Vec2::new(-9e6, 0.0), 0.5);
        i.insert(Vec2::new(9e6, 0.0), 0.5);
        let mut seen = Vec::new();
        i.for_each_within(Vec2::ZERO, 1e7, |k, _| seen.push(k));
        assert_eq!(seen, [0, 1]);
        assert_eq!(
            i.nearest_gap(Vec2::new(-9e6, 0.0), 0.5, Some(0)).unwrap().0,
            1
        );
    }
}
