//! What a run measures: separation and collisions between agents, agents inside obstacles,
//! arrivals, times to goal and path lengths.
//!
//! Definitions (they are also the meaning of the fields of `summary.json`):
//!
//! - **separation** of a pair: centre distance minus the sum of the radii, m. Negative means
//!   the discs overlap. `min_separation` is the minimum over every observed state (the initial
//!   one and the state after every step) and every pair.
//! - **penetration ratio** of an overlapping pair: overlap / sum of radii (0 = touching,
//!   1 = concentric). `max_penetration_ratio` is its maximum (0 when nothing ever overlapped).
//! - **collision**: counted as SteerBench does, one event each time a pair *starts*
//!   overlapping: its discs overlap by more than [`COLLISION_TOLERANCE`] (1 mm) in a state
//!   where they did not in the previous observed state. A pair that stays overlapping for
//!   many steps is one event. The tolerance keeps agents that ORCA leaves exactly touching
//!   (separation 0 up to rounding, ±10⁻⁶ m) from counting a new event at every flicker of
//!   the last bit; `min_separation` and `max_penetration_ratio` use no tolerance.
//! - **inside an obstacle**: an agent's disc overlaps the solid side of an obstacle by more
//!   than [`INSIDE_TOLERANCE`] (1 mm): its centre is on the solid side (inside a solid
//!   polygon, or outside an enclosing boundary), or an obstacle edge is closer to its centre
//!   than `radius − 1 mm`. For a two-vertex wall the segment itself is the solid side.
//!   `agents_inside_obstacle` counts agents that were inside in at least one observed state.
//!
//! Pairs are found through a [`DiscIndex`] of each state ([`SeparationTracker`]), not by
//! comparing all pairs, and edges through the obstacles' own spatial index ([`disc_inside`]).

use glam::Vec2;
use throng_core::{DiscIndex, ObstacleSet};

/// How far (m) a disc may reach into an obstacle before the agent counts as inside it.
pub const INSIDE_TOLERANCE: f32 = 1e-3;

/// How far (m) two discs must overlap to count as colliding.
pub const COLLISION_TOLERANCE: f32 = 1e-3;

/// Separation, penetration and collision events between agents over a run.
#[derive(Clone, Debug, Default)]
pub struct SeparationTracker {
    /// The discs of the state being observed.
    index: DiscIndex,
    previous: Vec<(u32, u32)>,
    current: Vec<(u32, u32)>,
    min_separation: Option<f32>,
    max_penetration_ratio: f32,
    collisions: u64,
}

impl SeparationTracker {
    /// A tracker that has observed nothing.
    pub fn new() -> Self {
        Self::default()
    }

    /// Observes one state: agent `k` is at `positions[k]` with radius `radii[k]` and the
    /// stable identity `ids[k]` (pairs are recognised from state to state by their ids).
    pub fn observe(&mut self, positions: &[Vec2], radii: &[f32], ids: &[u32]) {
        debug_assert!(positions.len() == radii.len() && radii.len() == ids.len());
        let r_max = radii.iter().copied().fold(0.0f32, f32::max);
        self.index.rebuild(positions, radii);
        let mut best = self.min_separation.unwrap_or(f32::INFINITY);
        self.current.clear();
        for (i, (&p, &r)) in positions.iter().zip(radii).enumerate() {
            // The neighbours within a cell or so: every pair that overlaps (counted once,
            // from its lower column) and most often the smallest separation too.
            let (current, max_pen) = (&mut self.current, &mut self.max_penetration_ratio);
            let reach = self.index.cell_side().max(r + r_max);
            let mut nearest = best;
            self.index.for_each_within(p, reach, |j, _| {
                let j = j as usize;
                if j == i {
                    return;
                }
                let sum = r + radii[j];
                let sep = p.distance(positions[j]) - sum;
                nearest = nearest.min(sep);
                if sep < 0.0 && j > i {
                    *max_pen = max_pen.max(-sep / sum);
                    if sep < -COLLISION_TOLERANCE {
                        current.push((ids[i].min(ids[j]), ids[i].max(ids[j])));
                    }
                }
            });
            best = nearest;
            // Every disc further than `reach` is more than `reach − r − r_max` apart (with a
            // margin for rounding); only when that could beat the best, look further.
            if best + r + r_max >= reach * (1.0 - 1e-4) {
                if let Some((_, gap)) = self.index.nearest_gap_below(p, r, Some(i as u32), best) {
                    best = gap;
                }
            }
        }
        if best.is_finite() {
            self.min_separation = Some(best);
        }
        self.current.sort_unstable();
        self.current.dedup();
        self.collisions += count_new(&self.previous, &self.current);
        std::mem::swap(&mut self.previous, &mut self.current);
    }

    /// Minimum separation seen so far, m (`None` before two agents were ever observed).
    pub fn min_separation(&self) -> Option<f32> {
        self.min_separation
    }

    /// Largest overlap / sum of radii seen so far (0 when nothing overlapped).
    pub fn max_penetration_ratio(&self) -> f32 {
        self.max_penetration_ratio
    }

    /// Collision events so far: each time a pair started overlapping by more than
    /// [`COLLISION_TOLERANCE`].
    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// Pairs (by id, smaller first) overlapping by more than [`COLLISION_TOLERANCE`] in the
    /// last observed state.
    pub fn overlapping_pairs(&self) -> &[(u32, u32)] {
        &self.previous
    }
}

/// Number of entries of sorted `current` that are not in sorted `previous`.
fn count_new(previous: &[(u32, u32)], current: &[(u32, u32)]) -> u64 {
    let (mut i, mut new) = (0, 0);
    for pair in current {
        while i < previous.len() && previous[i] < *pair {
            i += 1;
        }
        if i >= previous.len() || previous[i] != *pair {
            new += 1;
        }
    }
    new
}

/// Whether a disc at `p` with radius `radius` reaches into an obstacle of `obstacles` by
/// more than [`INSIDE_TOLERANCE`]: its centre is on the solid side, or an edge is nearer
/// than `radius − INSIDE_TOLERANCE` (found through the obstacles' own spatial index).
pub fn disc_inside(obstacles: &ObstacleSet, p: Vec2, radius: f32) -> bool {
    if obstacles.is_empty() {
        return false;
    }
    if obstacles.contains_point(p) {
        return true;
    }
    let reach = radius - INSIDE_TOLERANCE;
    reach > 0.0 && obstacles.distance_to_edges_near(p, reach) < reach
}

/// The step by which `fraction` (0–1] of `total` agents had arrived: the
/// `⌈fraction · total⌉`-th smallest arrival step, or `None` if fewer arrived.
///
/// `arrivals` must be sorted ascending.
pub fn arrival_step_at(arrivals: &[u64], total: usize, fraction: f64) -> Option<u64> {
    if total == 0 {
        return None;
    }
    let k = ((fraction * total as f64).ceil() as usize).clamp(1, total);
    arrivals.get(k - 1).copied()
}

/// Walked distance over straight-line distance, or `None` when the straight line is
/// shorter than 1 mm (the ratio would mean nothing).
pub fn path_length_ratio(walked: f64, straight: f64) -> Option<f64> {
    (straight >= 1e-3).then(|| walked / straight)
}

#[cfg(test)]
mod tests {
    use super::*;
    use throng_core::ObstacleKind;

    fn brute_min_separation(positions: &[Vec2], radii: &[f32]) -> f32 {
        let mut best = f32::INFINITY;
        for i in 0..positions.len() {
            for j in i + 1..positions.len() {
                best = best.min(positions[i].distance(positions[j]) - radii[i] - radii[j]);
            }
        }
        best
    }

    #[test]
    fn collision_events_count_each_start_of_overlap_once() {
        let mut t = SeparationTracker::new();
        let radii = [1.0, 1.0, 1.0];
        let ids = [10, 11, 12];
        let far = [
            Vec2::new(0.0, 0.0),
            Vec2::new(5.0, 0.0),
            Vec2::new(50.0, 0.0),
        ];
        let overlapping = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.5, 0.0),
            Vec2::new(50.0, 0.0),
        ];
        t.observe(&far, &radii, &ids);
        assert_eq!(t.collisions(), 0);
        // Overlap begins: one event; it lasts three states: still one event.
        for _ in 0..3 {
            t.observe(&overlapping, &radii, &ids);
        }
        assert_eq!(t.collisions(), 1);
        assert_eq!(t.overlapping_pairs(), &[(10, 11)]);
        // They part and meet again: a second event.
        t.observe(&far, &radii, &ids);
        t.observe(&overlapping, &radii, &ids);
        assert_eq!(t.collisions(), 2);
        assert!((t.max_penetration_ratio() - 0.25).abs() < 1e-6);
    }

    #[test]
    fn pairs_are_recognised_by_id_not_by_position_in_the_columns() {
        let mut t = SeparationTracker::new();
        let radii = [1.0, 1.0];
        t.observe(&[Vec2::ZERO, Vec2::new(1.0, 0.0)], &radii, &[3, 4]);
        // Same pair, columns swapped (as after a swap-remove): not a new event.
        t.observe(&[Vec2::new(1.0, 0.0), Vec2::ZERO], &radii, &[4, 3]);
        assert_eq!(t.collisions(), 1);
    }

    #[test]
    fn min_separation_is_negative_for_overlap_and_positive_for_gaps() {
        let mut t = SeparationTracker::new();
        t.observe(&[Vec2::ZERO, Vec2::new(3.5, 0.0)], &[1.5, 1.5], &[0, 1]);
        assert!((t.min_separation().unwrap() - 0.5).abs() < 1e-6);
        assert_eq!(t.collisions(), 0);
        t.observe(&[Vec2::ZERO, Vec2::new(2.0, 0.0)], &[1.5, 1.5], &[0, 1]);
        assert!((t.min_separation().unwrap() + 1.0).abs() < 1e-6);
        assert_eq!(t.collisions(), 1);
    }

    #[test]
    fn rounding_level_contact_is_no_collision_but_shows_in_min_separation() {
        let mut t = SeparationTracker::new();
        let radii = [1.5, 1.5];
        for gap in [0.1, -0.0005, 0.0, -0.0009, 0.1] {
            t.observe(&[Vec2::ZERO, Vec2::new(3.0 + gap, 0.0)], &radii, &[0, 1]);
        }
        assert_eq!(t.collisions(), 0);
        assert!(t.min_separation().unwrap() < -0.0008);
        assert!(t.max_penetration_ratio() > 0.0);
        t.observe(&[Vec2::ZERO, Vec2::new(2.99, 0.0)], &radii, &[0, 1]);
        assert_eq!(t.collisions(), 1);
    }

    #[test]
    fn min_separation_matches_brute_force_for_sparse_and_dense_crowds() {
        let mut rng = throng_scene::rng::Rng::new(5, 0);
        for (n, extent) in [(2usize, 1000.0f32), (7, 300.0), (300, 60.0), (500, 2000.0)] {
            let positions: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.range(0.0, extent), rng.range(0.0, extent * 0.3)))
                .collect();
            let radii: Vec<f32> = (0..n).map(|_| rng.range(0.2, 1.5)).collect();
            let ids: Vec<u32> = (0..n as u32).collect();
            let mut t = SeparationTracker::new();
            t.observe(&positions, &radii, &ids);
            let expected = brute_min_separation(&positions, &radii);
            assert!(
                (t.min_separation().unwrap() - expected).abs() < 1e-4,
                "n = {n}: {} vs {expected}",
                t.min_separation().unwrap()
            );
        }
    }

    #[test]
    fn a_lone_agent_has_no_separation() {
        let mut t = SeparationTracker::new();
        t.observe(&[Vec2::ZERO], &[1.0], &[0]);
        t.observe(&[], &[], &[]);
        assert_eq!(t.min_separation(), None);
    }

    #[test]
    fn discs_count_as_inside_when_they_reach_past_the_tolerance() {
        let mut set = ObstacleSet::new();
        let square = [
            Vec2::new(0.0, 0.0),
            Vec2::new(10.0, 0.0),
            Vec2::new(10.0, 10.0),
            Vec2::new(0.0, 10.0),
        ];
        set.add(&square, ObstacleKind::Solid).unwrap();
        assert!(disc_inside(&set, Vec2::new(5.0, 5.0), 0.1), "centre inside");
        assert!(
            disc_inside(&set, Vec2::new(-0.5, 5.0), 1.0),
            "disc crosses an edge"
        );
        assert!(
            !disc_inside(&set, Vec2::new(-1.0, 5.0), 1.0),
            "touching is not inside"
        );
        assert!(
            !disc_inside(&set, Vec2::new(-0.9995, 5.0), 1.0),
            "within tolerance"
        );
        assert!(!disc_inside(&set, Vec2::new(50.0, 50.0), 1.0));

        let mut room = ObstacleSet::new();
        let ring: Vec<Vec2> = square.iter().rev().copied().collect();
        room.add(&ring, ObstacleKind::Boundary).unwrap();
        assert!(!disc_inside(&room, Vec2::new(5.0, 5.0), 1.0));
        assert!(
            disc_inside(&room, Vec2::new(9.5, 5.0), 1.0),
            "into the wall"
        );
        assert!(
            disc_inside(&room, Vec2::new(20.0, 5.0), 1.0),
            "outside the room"
        );
    }

    #[test]
    fn arrival_steps_and_path_ratio() {
        let arrivals = [3, 5, 8, 13];
        assert_eq!(arrival_step_at(&arrivals, 4, 0.5), Some(5));
        assert_eq!(arrival_step_at(&arrivals, 4, 0.9), Some(13));
        assert_eq!(arrival_step_at(&arrivals, 4, 1.0), Some(13));
        assert_eq!(arrival_step_at(&arrivals, 5, 1.0), None);
        assert_eq!(arrival_step_at(&arrivals, 5, 0.5), Some(8));
        assert_eq!(arrival_step_at(&[], 0, 0.5), None);
        assert_eq!(path_length_ratio(15.0, 10.0), Some(1.5));
        assert_eq!(path_length_ratio(1.0, 0.0), None);
    }
}
