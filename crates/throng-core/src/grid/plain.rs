//! The k-nearest query written the obvious way: the reference that [`Grid::k_nearest`]
//! must agree with, entry for entry and in the same order.
//!
//! It follows RVO2's `insertAgentNeighbor`: every candidate closer than the range goes into
//! a list kept sorted by a strict `<` comparison, by moving larger ones one place up; once
//! the list holds `k`, a candidate must be strictly nearer than the last to get in, and the
//! last falls off. Where RVO2 compares distances only (so that ties go to whoever the
//! kd-tree visits first), this compares (distance², insertion order), the tie rule of the
//! fast query, so that the result does not depend on the order in which entries are seen.
//! It scans every entry: O(n) per query, for tests only.

use super::{key, AgentNeighbor, Grid};
use crate::math::abs_sq;
use glam::Vec2;

impl Grid {
    /// The same neighbours as [`Grid::k_nearest`], found by scanning every entry: the `k`
    /// nearest agents to entry `me` closer than `sqrt(range_sq)` (m²), ordered by
    /// (squared distance, insertion order), into `out` (cleared and reused). Only agents
    /// whose layers meet `mask` count. Reads the positions of the last rebuild, like the
    /// fast query. O(number of agents) per call: a reference for tests, not for the step.
    pub fn k_nearest_plain(
        &self,
        me: u32,
        k: usize,
        range_sq: f32,
        mask: u32,
        out: &mut Vec<AgentNeighbor>,
    ) {
        out.clear();
        if k == 0 {
            return;
        }
        let me_at = me as usize;
        let here = Vec2::new(self.xs[me_at], self.ys[me_at]);
        // (distance², insertion order): a before b when strictly nearer, or as near and
        // inserted earlier.
        let before = |a: (f32, u32), b: (f32, u32)| a.0 < b.0 || (a.0 == b.0 && a.1 < b.1);
        let mut list: Vec<(f32, u32, u32)> = Vec::with_capacity(k);
        for e in 0..self.entries.len() {
            // Without layers every agent is in layer 1 only.
            let layer = if self.uses_layers {
                self.extra[e].layer
            } else {
                1
            };
            if e == me_at || layer & mask == 0 {
                continue;
            }
            let dist_sq = abs_sq(here - Vec2::new(self.xs[e], self.ys[e]));
            let order = self.entries[e].order;
            let in_range = dist_sq < range_sq;
            if !in_range {
                continue;
            }
            if list.len() == k {
                let last = list[k - 1];
                if !before((dist_sq, order), (last.0, last.1)) {
                    continue;
                }
                list.pop();
            }
            // Insert, moving every later neighbour one place up.
            let mut at = list.len();
            while at > 0 && before((dist_sq, order), (list[at - 1].0, list[at - 1].1)) {
                at -= 1;
            }
            list.insert(at, (dist_sq, order, e as u32));
        }
        out.extend(list.iter().map(|&(dist_sq, order, e)| AgentNeighbor {
            key: key(dist_sq, order),
            entry: e,
        }));
    }
}

#[cfg(test)]
mod tests {
    use crate::agents::AgentColumns;
    use crate::grid::{Grid, QueryScratch};
    use crate::AgentParams;
    use glam::Vec2;
    use proptest::prelude::*;

    /// SplitMix64: a small keyed stream for the parts of a world drawn from one seed.
    fn mix(seed: u64, i: u64) -> u64 {
        let mut z = seed ^ i.wrapping_mul(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn point(x: f32, y: f32) -> Vec2 {
        Vec2::new(x, y)
    }

    /// Agents spread evenly over a square.
    fn uniform() -> impl Strategy<Value = Vec<Vec2>> {
        prop::collection::vec((-60.0f32..60.0, -60.0f32..60.0), 1..300)
            .prop_map(|v| v.into_iter().map(|(x, y)| point(x, y)).collect())
    }

    /// Agents packed round a few centres, with empty space between.
    fn clustered() -> impl Strategy<Value = Vec<Vec2>> {
        (
            prop::collection::vec((-150.0f32..150.0, -150.0f32..150.0), 1..5),
            prop::collection::vec((0usize..5, -3.0f32..3.0, -3.0f32..3.0), 1..300),
        )
            .prop_map(|(centres, v)| {
                v.into_iter()
                    .map(|(c, dx, dy)| {
                        let (cx, cy) = centres[c % centres.len()];
                        point(cx + dx, cy + dy)
                    })
                    .collect()
            })
    }

    /// Agents on lattice points, some on the same point: many exactly equal distances.
    fn lattice(origin: Vec2) -> impl Strategy<Value = Vec<Vec2>> {
        (
            prop::sample::select(vec![0.5f32, 1.0, 1.5, 2.0, 5.0]),
            prop::collection::vec((0u8..16, 0u8..16), 1..300),
        )
            .prop_map(move |(spacing, v)| {
                v.into_iter()
                    .map(|(i, j)| origin + Vec2::new(i as f32, j as f32) * spacing)
                    .collect()
            })
    }

    /// Some world far from the origin, where an ulp is 6 cm or more.
    fn far() -> impl Strategy<Value = Vec<Vec2>> {
        (
            prop::sample::select(vec![
                point(1.0e6, 1.0e6),
                point(-1.3e6, 7.7e5),
                point(2.1e6, -4.0e6),
            ]),
            any::<bool>(),
        )
            .prop_flat_map(|(offset, on_lattice)| {
                if on_lattice {
                    lattice(offset).boxed()
                } else {
                    uniform()
                        .prop_map(move |v| v.into_iter().map(|p| p + offset).collect())
                        .boxed()
                }
            })
    }

    fn world() -> impl Strategy<Value = Vec<Vec2>> {
        prop_oneof![uniform(), clustered(), lattice(Vec2::ZERO), far()]
    }

    /// Runs every entry's query through both searches, entries in order with one scratch
    /// (as the step does, so that the fast query's guessed threshold carries over).
    fn agree(
        points: &[Vec2],
        k: usize,
        range: f32,
        per_cell: f32,
        seed: u64,
        layers: bool,
    ) -> Result<(), TestCaseError> {
        // Insertion orders unrelated to the column order, to exercise the tie rule.
        let mut seq: Vec<u32> = (0..points.len() as u32).collect();
        seq.sort_by_key(|&i| mix(seed, i as u64));
        let mut agents = AgentColumns::default();
        for (i, p) in points.iter().enumerate() {
            let mut params = AgentParams::default();
            if layers {
                let r = mix(seed ^ 1, i as u64);
                params.layer = 1 + (r % 7) as u32;
                params.avoid_mask = ((r >> 8) % 8) as u32;
            }
            agents.push(*p, &params, seq[i], i as u32);
        }
        let mut grid = Grid::new();
        grid.rebuild(&agents, range, per_cell, layers);
        let (mut fast, mut plain) = (Vec::new(), Vec::new());
        let mut scratch = QueryScratch::default();
        for e in 0..points.len() as u32 {
            let i = grid.agent_of_entry()[e as usize] as usize;
            let mask = agents.params[i].avoid_mask;
            grid.k_nearest_with(e, k, range * range, mask, &mut fast, &mut scratch);
            grid.k_nearest_plain(e, k, range * range, mask, &mut plain);
            prop_assert_eq!(&fast, &plain, "entry {} (agent {})", e, i);
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn fast_and_plain_k_nearest_find_the_same_neighbours_in_the_same_order(
            points in world(),
            k in prop_oneof![0usize..12, 12usize..40],
            // Whole ranges too, which lattice distances meet exactly.
            range in prop_oneof![
                0.5f32..4.0,
                4.0f32..40.0,
                prop::sample::select(vec![1.0f32, 2.0, 3.0, 5.0, 10.0]),
            ],
            per_cell in prop::sample::select(vec![0.3f32, 1.0, 2.25, 4.0, 30.0]),
            seed in any::<u64>(),
            layers in prop::bool::weighted(0.2),
        ) {
            agree(&points, k, range, per_cell, seed, layers)?;
        }
    }
}
