//! Spawners: agents that enter a scene over time.
//!
//! A spawner emits `rate` agents per second from `start_time` on (the first at `start_time`
//! itself), `count` in all; a rate that is zero, negative or not finite emits all `count` at
//! `start_time`. Each agent is placed at a random point of the spawner's region (a disc or a
//! rectangle), drawn from a [`Rng`] stream seeded with the scene's seed and the
//! spawner's index, so placements are the same on every run and thread count. A point where
//! the new disc would overlap an agent or an obstacle is rejected and another is drawn; after
//! [`ATTEMPTS`] rejections the agent waits for the next step, when the crowd has moved.

use glam::Vec2;
use throng_nav::Goal;
use throng_scene::rng::Rng;

/// Positions drawn per agent and step before the agent is postponed to the next step.
pub const ATTEMPTS: u32 = 32;

/// How many agents a spawner has released by time `t` (s).
pub fn due(t: f64, start_time: f32, rate: f32, count: u32) -> u32 {
    // A tolerance of a microsecond keeps `start_time = k · time_step` on the step it names.
    let since = t - start_time as f64 + 1e-6;
    if since < 0.0 {
        return 0;
    }
    if !(rate.is_finite() && rate > 0.0) {
        return count;
    }
    let released = (since * rate as f64).floor() + 1.0;
    if released >= count as f64 {
        count
    } else {
        released as u32
    }
}

/// How many agents a relay spawner has released by time `t` (s), having released
/// `emitted` so far: the first at `start_time`, then one more once the previous one is
/// `previous_done` (arrived, or left the world). The caller caps it at the spawner's count.
pub fn relay_due(t: f64, start_time: f32, emitted: u32, previous_done: bool) -> u32 {
    if t - start_time as f64 + 1e-6 < 0.0 {
        0
    } else if emitted == 0 || previous_done {
        emitted + 1
    } else {
        emitted
    }
}

/// A uniformly random point of `region` (a point region always gives the point).
pub fn sample(region: &Goal, rng: &mut Rng) -> Vec2 {
    match *region {
        Goal::Point(p) => p,
        Goal::Circle { center, radius } => {
            let r = radius * rng.unit().sqrt();
            let a = std::f32::consts::TAU * rng.unit();
            center + r * Vec2::new(a.cos(), a.sin())
        }
        Goal::Rect { min, max } => Vec2::new(rng.range(min.x, max.x), rng.range(min.y, max.y)),
    }
}

/// The state of one spawner during a run.
#[derive(Clone, Debug)]
pub struct SpawnerState {
    /// Index of the spawner in the scene.
    pub index: usize,
    /// Agents emitted so far.
    pub emitted: u32,
    /// Index (in the runner's records) of the last agent emitted.
    pub last: Option<usize>,
    /// Its placement stream.
    pub rng: Rng,
}

impl SpawnerState {
    /// The state of spawner `index` of a scene with seed `seed`, before it emitted anything.
    pub fn new(index: usize, seed: u64) -> Self {
        SpawnerState {
            index,
            emitted: 0,
            last: None,
            rng: Rng::new(seed, index as u64),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn release_schedule_follows_rate_from_start_time() {
        assert_eq!(due(0.0, 1.0, 2.0, 10), 0);
        assert_eq!(due(1.0, 1.0, 2.0, 10), 1);
        assert_eq!(due(1.25, 1.0, 2.0, 10), 1);
        assert_eq!(due(1.5, 1.0, 2.0, 10), 2);
        assert_eq!(due(100.0, 1.0, 2.0, 10), 10);
        assert_eq!(due(0.0, 0.0, 0.0, 7), 7);
    }

    #[test]
    fn a_relay_waits_for_the_previous_agent() {
        assert_eq!(relay_due(0.0, 1.0, 0, true), 0);
        assert_eq!(relay_due(1.0, 1.0, 0, false), 1);
        assert_eq!(relay_due(5.0, 1.0, 1, false), 1);
        assert_eq!(relay_due(5.0, 1.0, 1, true), 2);
    }

    #[test]
    fn samples_stay_in_their_region() {
        let mut rng = Rng::new(1, 0);
        let disc = Goal::Circle {
            center: Vec2::new(5.0, 5.0),
            radius: 2.0,
        };
        let rect = Goal::Rect {
            min: Vec2::new(-1.0, 0.0),
            max: Vec2::new(1.0, 3.0),
        };
        for _ in 0..1000 {
            assert!(sample(&disc, &mut rng).distance(Vec2::new(5.0, 5.0)) <= 2.0 + 1e-5);
            let p = sample(&rect, &mut rng);
            assert!(p.x >= -1.0 && p.x <= 1.0 && p.y >= 0.0 && p.y <= 3.0);
        }
    }
}
