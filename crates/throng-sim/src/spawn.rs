//! Spawners: agents that enter a scene over time.
//!
//! A spawner emits `rate` agents per second from `start_time` on (the first at `start_time`
//! itself), `count` in all; a rate that is zero, negative or not finite emits all `count` at
//! `start_time`. Each agent is placed at a random point of the spawner's region (a disc or a
//! rectangle), drawn from a [`Rng`] stream seeded with the scene's seed and the
//! spawner's index, so placements are the same on every run and thread count. A point where
//! the new disc would overlap an agent or an obstacle is rejected and another is drawn; after
//! [`ATTEMPTS`] rejections the agent waits for the next step, when the crowd has moved.

use crate::agents::Records;
use crate::RunError;
use glam::Vec2;
use throng_core::{DiscIndex, ObstacleSet, World};
use throng_nav::{Goal, Navigator};
use throng_scene::rng::Rng;
use throng_scene::{Release, Scene, SpawnerSpec};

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
struct SpawnerState {
    /// Agents emitted so far.
    emitted: u32,
    /// Index (in the run's records) of the last agent emitted.
    last: Option<usize>,
    /// Its placement stream.
    rng: Rng,
}

/// Every spawner of a scene during a run, in the scene's order.
#[derive(Clone, Debug)]
pub(crate) struct Spawners {
    states: Vec<SpawnerState>,
}

impl Spawners {
    /// The spawners of `scene`, before they emitted anything: spawner `i`'s placements come
    /// from the stream (scene seed, `i`).
    pub(crate) fn new(scene: &Scene) -> Self {
        let states = (0..scene.spawners.len())
            .map(|i| SpawnerState {
                emitted: 0,
                last: None,
                rng: Rng::new(scene.simulation.seed, i as u64),
            })
            .collect();
        Spawners { states }
    }

    /// Whether every spawner of `specs` (the scene's) has emitted all its agents.
    pub(crate) fn done(&self, specs: &[SpawnerSpec]) -> bool {
        self.states
            .iter()
            .zip(specs)
            .all(|(state, spec)| state.emitted >= spec.count)
    }

    /// Releases the agents due by time `t` (s) of state `step`, in spawner order, into the
    /// world, the navigator and the records. An agent with no free place after [`ATTEMPTS`]
    /// draws waits for the next step, and so do the rest of its spawner's.
    pub(crate) fn release(
        &mut self,
        specs: &[SpawnerSpec],
        (step, t): (u64, f64),
        world: &mut World,
        navigator: &mut Navigator,
        records: &mut Records,
    ) -> Result<(), RunError> {
        // The world's agents and those released so far, indexed on the first release.
        let mut crowd: Option<DiscIndex> = None;
        for (state, spec) in self.states.iter_mut().zip(specs) {
            let due = match spec.release {
                Release::Rate(rate) => due(t, spec.start_time, rate, spec.count),
                Release::Relay => {
                    let previous_done = state.last.is_none_or(|r| {
                        records
                            .at(r)
                            .is_some_and(|a| a.arrival_step.is_some() || a.removed_step.is_some())
                    });
                    relay_due(t, spec.start_time, state.emitted, previous_done).min(spec.count)
                }
            };
            while state.emitted < due {
                let radius = spec.params.radius;
                let crowd =
                    crowd.get_or_insert_with(|| DiscIndex::build(world.positions(), world.radii()));
                let mut placed = None;
                for _ in 0..ATTEMPTS {
                    let p = sample(&spec.region, &mut state.rng);
                    if is_free(world.obstacles(), crowd, p, radius) {
                        placed = Some(p);
                        break;
                    }
                }
                // No free place now: try again next step, when the crowd has moved.
                let Some(p) = placed else { break };
                let handle = world
                    .add_agent_with(p, &spec.params)
                    .map_err(RunError::Spawn)?;
                navigator.set_plan(handle, spec.plan.clone());
                state.last =
                    Some(records.push_spawned(handle, p, radius, spec.plan.goals.clone(), step));
                crowd.insert(p, radius);
                state.emitted += 1;
            }
        }
        Ok(())
    }
}

/// Whether a disc of `radius` at `p` meets no obstacle of `obstacles` and overlaps no
/// disc of `crowd` (touching is allowed).
fn is_free(obstacles: &ObstacleSet, crowd: &DiscIndex, p: Vec2, radius: f32) -> bool {
    !obstacles.disc_overlaps(p, radius) && crowd.overlapping(p, radius, 0.0).is_none()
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
    fn free_places_agree_with_every_agent_tried() {
        let mut rng = Rng::new(9, 0);
        let mut obstacles = ObstacleSet::new();
        let wall = [Vec2::new(5.0, -20.0), Vec2::new(5.0, 20.0)];
        obstacles
            .add(&wall, throng_core::ObstacleKind::Solid)
            .unwrap();
        let (mut centers, mut radii) = (Vec::new(), Vec::new());
        for _ in 0..300 {
            centers.push(Vec2::new(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0)));
            radii.push(rng.range(0.2, 0.8));
        }
        let mut crowd = DiscIndex::build(&centers[..150], &radii[..150]);
        for (c, r) in centers[150..].iter().zip(&radii[150..]) {
            crowd.insert(*c, *r);
        }
        let (mut free, mut taken) = (0, 0);
        for _ in 0..3000 {
            let p = Vec2::new(rng.range(-21.0, 21.0), rng.range(-21.0, 21.0));
            let radius = rng.range(0.2, 0.8);
            let to_wall = throng_core::segment_distance_sq(p, wall[0], wall[1]);
            let plain = to_wall.sqrt() >= radius
                && centers
                    .iter()
                    .zip(&radii)
                    .all(|(q, r)| p.distance(*q) >= radius + r);
            assert_eq!(is_free(&obstacles, &crowd, p, radius), plain, "at {p}");
            if plain {
                free += 1;
            } else {
                taken += 1;
            }
        }
        assert!(free > 100 && taken > 100, "{free} free, {taken} taken");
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
