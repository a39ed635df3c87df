//! Overlap separation (Throng mode): after the velocity step, agents whose discs still
//! overlap are pushed apart, never into an obstacle and never faster than they can walk.
//!
//! ORCA only guarantees collision-free motion to first order and within its time step; at
//! RVO2's large time steps dense crowds overlap by a fifth of a radius. This stage queries
//! the step's grid, whose entries the integration moved to the new positions (no second
//! rebuild), and finds, in parallel, every agent that overlaps another: the active agents.
//!
//! They are then projected apart in sweeps of a coloured Gauss–Seidel iteration. The plane
//! is cut into square tiles at least as wide as any two agents can reach, coloured like a
//! chessboard of 2 × 2 colours, so that no agent of one tile can touch an agent of another
//! tile of its colour. A sweep takes the colours in turn; the tiles of a colour run in
//! parallel, and within a tile the agents, in the grid's order (cells, then insertion order
//! within a cell), each move by their over-relaxed priority shares of their
//! overlaps (as in the half-planes), seeing every move made before theirs. What an agent
//! sees is therefore fixed by the state and the tiling alone, so the result depends neither
//! on the number of threads nor on where agents sit in the columns, and the sweeps that
//! used to run on one thread now use all of them. A crowd without overlaps pays only the
//! parallel detection.
//!
//! Pushes stay physical: over a step an agent is moved by at most `max_speed · time_step`
//! (a file that starts agents on top of each other is untangled over several steps), and an
//! agent that a wall or that limit stops, or that is not active (it overlaps nobody else),
//! holds still while its partners take the whole of their overlap with it.

use crate::agents::AgentColumns;
use crate::grid::Grid;
use crate::math::{abs_sq, scale};
use crate::obstacles::ObstacleSet;
use crate::pairs::{responsibility, separating_direction};
use crate::params::StepParams;
use glam::Vec2;
use rayon::prelude::*;

const CHUNK: usize = 512;

/// Overlaps smaller than this fraction of the radius sum are left alone.
const TOLERANCE: f32 = 1e-4;

/// An agent moves by the sum of its shares of its overlaps, each shallow one (below
/// [`SHALLOW`] of the radius sum) over-relaxed by this factor: over-relaxed Gauss–Seidel
/// converges in a fraction of the sweeps.
const SHALLOW_RELAXATION: f32 = 1.6;

/// The factor for deeper overlaps.
const DEEP_RELAXATION: f32 = 1.15;

/// Overlaps below this fraction of the radius sum count as shallow.
const SHALLOW: f32 = 0.05;

/// Sweeps stop once no overlap exceeds this fraction of the radius sum.
const GOOD_ENOUGH: f32 = 2e-3;

/// Sweeps stop once this many in a row have not reduced the worst overlap by this fraction.
const STALL_SWEEPS: u32 = 3;
const STALL_PROGRESS: f32 = 0.02;

/// One active agent during the sweeps.
#[derive(Clone, Copy, Debug, Default)]
struct Mover {
    /// Its grid entry.
    entry: u32,
    /// The tile it belongs to (tiles of one colour are numbered consecutively).
    tile: u32,
    /// Where it is now, m.
    position: Vec2,
    /// How far the sweeps have moved it this step, m.
    pushed: Vec2,
    /// The most it may be moved this step, m.
    cap: f32,
    /// Whether a wall or its limit held it back when it last moved.
    held: bool,
}

/// Working memory of the separation stage, kept between steps.
#[derive(Clone, Debug, Default)]
pub struct SeparationScratch {
    overlapping: Vec<bool>,
    /// Agents next to an overlapping one (see `mark_ring`).
    ring: Vec<bool>,
    /// The overlapping entries, ascending, and the ring's working list.
    overlapping_list: Vec<u32>,
    near: Vec<u32>,
    /// The active agents, ordered by (colour, tile, entry).
    movers: Vec<Mover>,
    /// Per entry, its index in `movers`, or `u32::MAX` (reset after every step).
    slot: Vec<u32>,
    /// Where each colour's movers start in `movers` (and the end).
    colour_start: [usize; 5],
}

/// Separates overlapping agents in up to `params.separation_passes` sweeps. Returns whether
/// any agent moved.
///
/// `clearance` holds, per grid entry, a squared distance (m²) within which nobody was
/// before this step's integration (0: unknown), so that agents that far from everyone are
/// not searched; any other length than the number of agents means none is known.
pub fn separate_overlaps(
    agents: &mut AgentColumns,
    obstacles: &ObstacleSet,
    grid: &mut Grid,
    params: &StepParams,
    clearance: &[f32],
    scratch: &mut SeparationScratch,
) -> bool {
    let n = agents.len();
    if n < 2 || params.separation_passes == 0 {
        return false;
    }
    let serial = n < params.serial_below;
    let summary = agents.summary();
    let widest = summary.widest_radius;
    detect(grid, widest, clearance, serial, scratch);
    if !scratch.overlapping.iter().any(|&o| o) {
        return false;
    }
    let max_push = summary.fastest * params.time_step;
    mark_ring(grid, widest, max_push, serial, scratch);
    if !collect_movers(agents, grid, widest, max_push, params.time_step, scratch) {
        return false;
    }

    let mut moved_any = false;
    let mut far = 0.0f32;
    let (mut best, mut stale) = (f32::INFINITY, 0);
    for _ in 0..params.separation_passes {
        let mut worst = 0.0f32;
        let mut any = false;
        for c in 0..4 {
            let (start, end) = (scratch.colour_start[c], scratch.colour_start[c + 1]);
            let (before, rest) = scratch.movers.split_at_mut(start);
            let (colour, after) = rest.split_at_mut(end - start);
            let sweep = Sweep {
                grid,
                obstacles,
                slot: &scratch.slot,
                before,
                after,
                colour_range: start..end,
                widest,
                far,
            };
            let tile = |tile: &mut [Mover]| sweep.tile(tile);
            let (w, a) = if serial {
                colour
                    .chunk_by_mut(|a, b| a.tile == b.tile)
                    .map(tile)
                    .fold((0.0f32, false), |x, y| (x.0.max(y.0), x.1 | y.1))
            } else {
                colour
                    .par_chunk_by_mut(|a, b| a.tile == b.tile)
                    .map(tile)
                    .reduce(|| (0.0f32, false), |x, y| (x.0.max(y.0), x.1 | y.1))
            };
            worst = worst.max(w);
            any |= a;
        }
        far = scratch
            .movers
            .iter()
            .fold(0.0f32, |m, v| m.max(abs_sq(v.pushed)))
            .sqrt()
            * (1.0 + 1e-5);
        moved_any |= any;
        if !any || worst <= GOOD_ENOUGH {
            break;
        }
        // A packed jam that sweeps cannot untangle (no room to spread into) is left to the
        // next steps once a few sweeps bring no progress.
        if worst < best * (1.0 - STALL_PROGRESS) {
            (best, stale) = (worst, 0);
        } else {
            stale += 1;
            if stale >= STALL_SWEEPS {
                break;
            }
        }
    }
    for m in &scratch.movers {
        scratch.slot[m.entry as usize] = u32::MAX;
        if m.pushed != Vec2::ZERO {
            let e = m.entry as usize;
            grid.nudge(m.entry, m.position - grid.entries()[e].position);
            agents.position[grid.agent_of_entry()[e] as usize] = m.position;
        }
    }
    moved_any
}

/// Detection, in parallel: which agents overlap anyone? Into `scratch.overlapping`.
fn detect(
    grid: &Grid,
    widest: f32,
    clearance: &[f32],
    serial: bool,
    scratch: &mut SeparationScratch,
) {
    let n = grid.entries().len();
    // Every flag is written below: only the length changes.
    scratch.overlapping.resize(n, false);
    let clearance: &[f32] = if clearance.len() == n { clearance } else { &[] };
    let moved = grid.moved();
    let detect = |c: usize, out: &mut [bool]| {
        for (k, flag) in out.iter_mut().enumerate() {
            let e = (c * CHUNK + k) as u32;
            // Nobody was nearer than the clearance before the step and both ends of a
            // pair moved at most `moved` since: no overlap possible.
            let reach = (grid.entries()[e as usize].radius + widest + 2.0 * moved) * 1.001;
            let clear = clearance
                .get(e as usize)
                .is_some_and(|&c| c > reach * reach);
            *flag = !clear && grid.overlaps_any(e, widest, (1.0 - TOLERANCE).powi(2));
        }
    };
    if serial {
        scratch
            .overlapping
            .chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(c, s)| detect(c, s));
    } else {
        scratch
            .overlapping
            .par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(c, s)| detect(c, s));
    }
}

/// Marks the agents that overlap nobody but lie within `margin` (m) of contact with one
/// that does, into `scratch.ring`: the sweeps may push them, so that a packed group can
/// spread out instead of being walled in by its still neighbours. The overlapping agents
/// look round themselves, in parallel when there are many.
fn mark_ring(grid: &Grid, widest: f32, margin: f32, serial: bool, scratch: &mut SeparationScratch) {
    let n = grid.entries().len();
    scratch.ring.clear();
    scratch.ring.resize(n, false);
    scratch.overlapping_list.clear();
    scratch
        .overlapping_list
        .extend((0..n as u32).filter(|&e| scratch.overlapping[e as usize]));
    let overlapping = &scratch.overlapping;
    let around = |e: u32, out: &mut Vec<u32>| {
        let me = &grid.entries()[e as usize];
        grid.for_each_within(e, me.radius + widest + margin, |j, dist_sq| {
            let reach = me.radius + grid.entries()[j as usize].radius + margin;
            if !overlapping[j as usize] && dist_sq < reach * reach {
                out.push(j);
            }
        });
    };
    let list = &scratch.overlapping_list;
    if serial || list.len() < PARALLEL_RING {
        let mut near = std::mem::take(&mut scratch.near);
        near.clear();
        for &e in list {
            around(e, &mut near);
        }
        for &j in &near {
            scratch.ring[j as usize] = true;
        }
        scratch.near = near;
    } else {
        let found: Vec<Vec<u32>> = list
            .par_chunks(CHUNK)
            .map(|chunk| {
                let mut out = Vec::new();
                chunk.iter().for_each(|&e| around(e, &mut out));
                out
            })
            .collect();
        for j in found.into_iter().flatten() {
            scratch.ring[j as usize] = true;
        }
    }
}

/// Overlapping agents from which [`mark_ring`] looks round in parallel.
const PARALLEL_RING: usize = 4096;

/// Gathers the active agents into `scratch.movers`, ordered by colour, tile and entry, with
/// their slots; `false` when nobody overlaps.
///
/// Tiles are squares of whole grid cells at least as wide as two of the widest agents plus
/// twice the farthest anyone can have moved since the grid was built (the integration's
/// displacement and a whole step's push), so that agents of two tiles of one colour, a tile
/// apart, never come within reach of each other.
fn collect_movers(
    agents: &AgentColumns,
    grid: &Grid,
    widest: f32,
    max_push: f32,
    time_step: f32,
    scratch: &mut SeparationScratch,
) -> bool {
    scratch.movers.clear();
    let reach = (2.0 * widest + 2.0 * (grid.moved() + max_push)) * 1.01;
    let (cols, rows) = grid.dims();
    let cell = grid.cell_size();
    let span = if cell > 0.0 && cell.is_finite() {
        ((reach / cell).ceil() as usize).clamp(1, cols.max(rows).max(1))
    } else {
        cols.max(rows).max(1)
    };
    let tiles_x = cols.div_ceil(span).max(1);
    for (e, (&overlapping, &ring)) in scratch.overlapping.iter().zip(&scratch.ring).enumerate() {
        if !(overlapping || ring) {
            continue;
        }
        let i = grid.agent_of_entry()[e] as usize;
        let c = grid.cell_of_agent(i) as usize;
        let (tx, ty) = ((c % cols.max(1)) / span, (c / cols.max(1)) / span);
        let colour = (tx & 1) + 2 * (ty & 1);
        let tile = (ty * tiles_x + tx) as u32;
        scratch.movers.push(Mover {
            entry: e as u32,
            // The colour goes in the top bits, so that one sort orders colour, tile, entry.
            tile: tile | (colour as u32) << 30,
            position: grid.entries()[e].position,
            pushed: Vec2::ZERO,
            cap: agents.params[i].max_speed * time_step,
            held: false,
        });
    }
    if scratch.movers.is_empty() {
        return false;
    }
    scratch.movers.sort_unstable_by_key(|m| (m.tile, m.entry));
    for (c, start) in scratch.colour_start.iter_mut().enumerate() {
        *start = scratch
            .movers
            .partition_point(|m| ((m.tile >> 30) as usize) < c);
    }
    scratch.slot.resize(grid.entries().len(), u32::MAX);
    for (k, m) in scratch.movers.iter().enumerate() {
        scratch.slot[m.entry as usize] = k as u32;
    }
    true
}

/// What the tiles of one colour read during a sweep.
struct Sweep<'a> {
    grid: &'a Grid,
    obstacles: &'a ObstacleSet,
    slot: &'a [u32],
    /// The movers of the colours before and after this one (as they stand).
    before: &'a [Mover],
    after: &'a [Mover],
    /// Where this colour's movers lie in the full list.
    colour_range: std::ops::Range<usize>,
    /// Largest radius, m.
    widest: f32,
    /// Farthest any agent has been pushed this step, m.
    far: f32,
}

impl Sweep<'_> {
    /// Moves the agents of one tile in turn; returns the worst overlap they had (a fraction
    /// of the radius sum) and whether any moved.
    fn tile(&self, tile: &mut [Mover]) -> (f32, bool) {
        let base = self.slot[tile[0].entry as usize] as usize;
        let (mut worst, mut any) = (0.0f32, false);
        for t in 0..tile.len() {
            let (step, held, w) = self.move_of(tile, base, t);
            worst = worst.max(w);
            let m = &mut tile[t];
            m.held = held;
            if step != Vec2::ZERO {
                m.position += step;
                m.pushed += step;
                any = true;
            }
        }
        (worst, any)
    }

    /// Where entry `j` is now, and whether it can still move this sweep (it is active and
    /// was not held back when it last moved). `tile` starts at mover `base`.
    #[inline(always)]
    fn state_of(&self, j: usize, tile: &[Mover], base: usize) -> (Vec2, bool) {
        let k = self.slot[j] as usize;
        let m = if k == u32::MAX as usize {
            return (self.grid.entries()[j].position, false);
        } else if k < self.colour_range.start {
            &self.before[k]
        } else if k >= self.colour_range.end {
            &self.after[k - self.colour_range.end]
        } else if (base..base + tile.len()).contains(&k) {
            &tile[k - base]
        } else {
            // Another tile of this colour: by the tiling, out of reach.
            return (self.grid.entries()[j].position, false);
        };
        (m.position, !m.held)
    }

    /// The move of mover `t` of `tile`, whether it was held back (by a wall or its limit),
    /// and the worst overlap it has, as a fraction of the radius sum.
    fn move_of(&self, tile: &[Mover], base: usize, t: usize) -> (Vec2, bool, f32) {
        let me_mover = tile[t];
        let e = me_mover.entry as usize;
        let entries = self.grid.entries();
        let extra = self.grid.extra();
        let (me, mine) = (&entries[e], extra[e]);
        let p = me_mover.position;
        let reach = me.radius + self.widest;
        let (mut sum_push, mut count, mut worst) = (Vec2::ZERO, 0u32, 0.0f32);
        self.grid
            .for_each_run_near(p, reach, self.far, |start, end| {
                for j in start..end {
                    if j == e {
                        continue;
                    }
                    let other = &entries[j];
                    let (q, other_moves) = self.state_of(j, tile, base);
                    let sum = me.radius + other.radius;
                    let dist_sq = abs_sq(p - q);
                    if dist_sq >= sum * sum * (1.0 - TOLERANCE).powi(2) {
                        continue;
                    }
                    let theirs = extra[j];
                    let i_avoids = mine.avoid_mask & theirs.layer != 0;
                    let j_avoids = theirs.avoid_mask & mine.layer != 0;
                    let share = match (i_avoids, j_avoids) {
                        // A partner that holds still leaves the whole overlap to this one.
                        (true, _) if !other_moves => 1.0,
                        (true, true) => responsibility(mine.priority, theirs.priority),
                        (true, false) => 1.0,
                        // The other takes all of it; agents that ignore each other may overlap.
                        (false, _) => continue,
                    };
                    let overlap = sum - dist_sq.sqrt();
                    worst = worst.max(overlap / sum);
                    // Away from the other, however close; exactly coincident agents split along
                    // x, the older going left.
                    let away = separating_direction(q - p, me.order, other.order);
                    // Over-relax only shallow overlaps: pushing deep ones past contact throws
                    // agents into their other neighbours and the sweeps oscillate.
                    let omega = if overlap < SHALLOW * sum {
                        SHALLOW_RELAXATION
                    } else {
                        DEEP_RELAXATION
                    };
                    sum_push += scale(omega * overlap * share, away);
                    count += 1;
                }
            });
        if count == 0 {
            return (Vec2::ZERO, false, worst);
        }
        let want = sum_push;
        // At most `max_speed · time_step` over the whole step.
        let total = (me_mover.pushed + want).clamp_length_max(me_mover.cap);
        let step = total - me_mover.pushed;
        let limited = abs_sq(step) < abs_sq(want) * (1.0 - 1e-4);
        if step == Vec2::ZERO {
            return (Vec2::ZERO, true, worst);
        }
        if !self.obstacles.is_empty() && !keeps_clear(self.obstacles, p, p + step, me.radius) {
            return (Vec2::ZERO, true, worst);
        }
        (step, limited, worst)
    }
}

/// Whether moving a disc of `radius` from `from` to `to` keeps it out of every obstacle:
/// the centre stays outside solids and inside boundaries, and it ends no closer to an edge
/// than its radius (or, if it already was, no closer than before).
fn keeps_clear(obstacles: &ObstacleSet, from: Vec2, to: Vec2, radius: f32) -> bool {
    if obstacles.contains_point(to) && !obstacles.contains_point(from) {
        return false;
    }
    let before = obstacles.distance_to_edges_near(from, radius + abs_sq(to - from).sqrt());
    let after = obstacles.distance_to_edges_near(to, radius);
    after >= radius.min(before)
}

#[cfg(test)]
mod tests {
    use crate::glam::Vec2;
    use crate::{ObstacleKind, StepParams, World};

    #[test]
    fn overlapping_agents_are_pushed_apart_symmetrically() {
        let mut w = World::new(StepParams::default()).unwrap();
        let a = w.add_agent(Vec2::new(0.0, 0.0)).unwrap();
        let b = w.add_agent(Vec2::new(1.0, 0.0)).unwrap();
        w.step();
        let (pa, pb) = (w.position(a).unwrap(), w.position(b).unwrap());
        // Radius 1.5 each: 3 m apart at least, centred where they were.
        assert!(pa.distance(pb) >= 3.0 * (1.0 - 1e-3), "{pa} {pb}");
        assert!((pa.x + pb.x - 1.0).abs() < 1e-4);
    }

    #[test]
    fn agents_far_apart_before_a_step_that_overlap_after_it_are_separated() {
        // Near-sighted agents (a horizon of 10 ms) rushing at each other from 12 m apart at
        // 5 m/s each, in one-second steps: they are far apart when the step begins, and
        // ORCA barely reacts, so only the separation stage keeps them from overlapping.
        let mut w = World::new(StepParams {
            time_step: 1.0,
            ..StepParams::default()
        })
        .unwrap();
        w.set_agent_defaults(crate::AgentParams {
            max_speed: 5.0,
            time_horizon: 0.01,
            ..crate::AgentParams::default()
        })
        .unwrap();
        let a = w.add_agent(Vec2::new(-6.0, 0.0)).unwrap();
        let b = w.add_agent(Vec2::new(6.0, 0.1)).unwrap();
        w.set_velocity(a, Vec2::new(5.0, 0.0)).unwrap();
        w.set_velocity(b, Vec2::new(-5.0, 0.0)).unwrap();
        w.set_pref_velocity(a, Vec2::new(5.0, 0.0)).unwrap();
        w.set_pref_velocity(b, Vec2::new(-5.0, 0.0)).unwrap();
        w.step();
        let (pa, pb) = (w.position(a).unwrap(), w.position(b).unwrap());
        assert!(pa.distance(pb) >= 3.0 * (1.0 - 1e-3), "{pa} {pb}");
    }

    #[test]
    fn a_packed_cluster_is_spread_out_and_nobody_enters_a_wall() {
        let mut w = World::new(StepParams::default()).unwrap();
        // A wall just left of the cluster, which overlaps by a sixth of the radius sum.
        w.add_obstacle(
            &[
                Vec2::new(-10.0, -20.0),
                Vec2::new(-3.0, -20.0),
                Vec2::new(-3.0, 20.0),
                Vec2::new(-10.0, 20.0),
            ],
            ObstacleKind::Solid,
        )
        .unwrap();
        for k in 0..25 {
            w.add_agent(Vec2::new((k % 5) as f32 * 2.5, (k / 5) as f32 * 2.5))
                .unwrap();
        }
        // Untangled over a few steps, never faster than walking plus one walk's worth of
        // push (2 m/s · 0.25 s each).
        let worst_after = |w: &World| {
            let p = w.positions();
            let mut worst = 0.0f32;
            for i in 0..p.len() {
                assert!(
                    w.obstacles().distance_to_edges(p[i]) >= 1.5 - 1e-3,
                    "agent {i} in the wall"
                );
                for j in i + 1..p.len() {
                    worst = worst.max((3.0 - p[i].distance(p[j])) / 3.0);
                }
            }
            worst
        };
        let mut first = None;
        for _ in 0..6 {
            let before = w.positions().to_vec();
            w.step();
            for (a, b) in before.iter().zip(w.positions()) {
                assert!(
                    a.distance(*b) <= 2.0 * 0.5 + 1e-4,
                    "moved {}",
                    a.distance(*b)
                );
            }
            first.get_or_insert(worst_after(&w));
        }
        assert!(
            first.unwrap() > 0.01,
            "one step cannot untangle it at walking speed"
        );
        let worst = worst_after(&w);
        assert!(worst < 0.01, "overlap {worst} of the radius sum remains");
    }
}
