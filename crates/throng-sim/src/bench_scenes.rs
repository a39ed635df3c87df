//! The two standard benchmark scenes of Throng, shared by `throng bench` and the criterion
//! benchmarks so that both measure exactly the same worlds.
//!
//! Both use RVO2's Circle parameters ([`PARAMS`], [`TIME_STEP`]) and send every agent to
//! its mirror point through the origin, steering straight at it with RVO2's examples' rule
//! (`goal − position`, shortened to 1 m/s when longer):
//!
//! - [`ring`]: `N` agents evenly spaced on a circle of radius `200 · N / 250` m (RVO2's
//!   Circle example scaled so that the spacing stays that of 250 agents on radius 200),
//!   each heading to the antipode. Measure it after [`RING_WARMUP`] steps.
//! - [`dense`]: `N` agents on a square grid of spacing 5 m centred on the origin (rows
//!   filled in order, so the last row may be partial), each moved by a seeded uniform
//!   jitter of ±1 m per coordinate, each heading to its mirror point.
//!
//! ```
//! use throng_sim::bench_scenes;
//!
//! let mut scene = bench_scenes::dense(400, 1)?;
//! for _ in 0..3 {
//!     scene.set_pref_velocities()?;
//!     scene.world.step();
//! }
//! assert_eq!(scene.world.len(), 400);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use glam::Vec2;
use throng_core::{AgentError, AgentParams, ParamError, StepParams, World};
use throng_nav::direct_velocity;
use throng_scene::rng::Rng;

/// RVO2's Circle example's agent parameters ([`AgentParams::RVO2_CIRCLE`]): radius 1.5 m,
/// max speed 2 m/s, neighbour distance 15 m, 10 neighbours, time horizons 10 s.
pub const PARAMS: AgentParams = AgentParams::RVO2_CIRCLE;

/// RVO2's Circle example's time step, s.
pub const TIME_STEP: f32 = 0.25;

/// Steps to take on [`ring`] before measuring, so that agents are moving and have met.
pub const RING_WARMUP: u64 = 10;

/// Spacing of the [`dense`] grid, m.
pub const DENSE_SPACING: f32 = 5.0;

/// Jitter of the [`dense`] grid, m (each coordinate moves by up to ± this much).
pub const DENSE_JITTER: f32 = 1.0;

/// Preferred speed of the scenes' agents, m/s (RVO2's examples).
pub const PREF_SPEED: f32 = 1.0;

/// Why a benchmark scene could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum BenchSceneError {
    /// Bad step parameters.
    Param(ParamError),
    /// An agent was refused.
    Agent(AgentError),
}

impl std::fmt::Display for BenchSceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BenchSceneError::Param(e) => e.fmt(f),
            BenchSceneError::Agent(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for BenchSceneError {}

impl From<ParamError> for BenchSceneError {
    fn from(e: ParamError) -> Self {
        BenchSceneError::Param(e)
    }
}

impl From<AgentError> for BenchSceneError {
    fn from(e: AgentError) -> Self {
        BenchSceneError::Agent(e)
    }
}

/// A benchmark world and where each of its agents is going.
#[derive(Debug)]
pub struct BenchScene {
    /// The world, ready to step.
    pub world: World,
    /// Goal of each agent, indexed by the agent's handle index.
    goals: Vec<Vec2>,
}

impl BenchScene {
    fn build(points: impl IntoIterator<Item = Vec2>) -> Result<Self, BenchSceneError> {
        let mut world = World::new(StepParams {
            time_step: TIME_STEP,
            ..StepParams::default()
        })?;
        world.set_agent_defaults(PARAMS)?;
        let mut goals = Vec::new();
        for p in points {
            let handle = world.add_agent(p)?;
            let index = handle.into_raw_parts().0 as usize;
            if goals.len() <= index {
                goals.resize(index + 1, Vec2::ZERO);
            }
            goals[index] = -p;
        }
        let mut scene = BenchScene { world, goals };
        scene.set_pref_velocities()?;
        Ok(scene)
    }

    /// Number of agents.
    pub fn len(&self) -> usize {
        self.world.len()
    }

    /// Whether the scene has no agents.
    pub fn is_empty(&self) -> bool {
        self.world.is_empty()
    }

    /// Sets every agent's preferred velocity straight at its goal (call before each step;
    /// it is not part of what the benchmarks time). Works in chunks through a small stack
    /// buffer, so it allocates nothing and adds nothing to the measured peak memory.
    ///
    /// # Errors
    ///
    /// The world's refusal of a velocity (never, for positions within the world's range).
    pub fn set_pref_velocities(&mut self) -> Result<(), AgentError> {
        const CHUNK: usize = 1024;
        let mut buf = [Vec2::ZERO; CHUNK];
        let n = self.world.len();
        let mut start = 0;
        while start < n {
            let end = (start + CHUNK).min(n);
            // The scenes never remove agents: column k is the k-th agent added.
            let positions = self.world.positions();
            for k in start..end {
                buf[k - start] = direct_velocity(positions[k], self.goals[k], PREF_SPEED);
            }
            self.world.set_pref_velocities(start, &buf[..end - start])?;
            start = end;
        }
        Ok(())
    }

    /// Steps the world `steps` times, setting preferred velocities before each step.
    ///
    /// # Errors
    ///
    /// As [`BenchScene::set_pref_velocities`].
    pub fn advance(&mut self, steps: u64) -> Result<(), AgentError> {
        for _ in 0..steps {
            self.set_pref_velocities()?;
            self.world.step();
        }
        Ok(())
    }
}

/// `n` agents on a circle of radius `200 · n / 250` m, each heading to the antipode.
pub fn ring(n: usize) -> Result<BenchScene, BenchSceneError> {
    let radius = 200.0 * n as f32 / 250.0;
    BenchScene::build((0..n).map(|i| {
        let angle = i as f32 * std::f32::consts::TAU / n as f32;
        radius * Vec2::new(angle.cos(), angle.sin())
    }))
}

/// `n` agents on a jittered square grid of spacing 5 m around the origin, each heading to
/// its mirror point through the origin; the jitter is drawn from `seed`.
pub fn dense(n: usize, seed: u64) -> Result<BenchScene, BenchSceneError> {
    let side = (n as f64).sqrt().ceil().max(1.0) as usize;
    let offset = (side as f32 - 1.0) * 0.5;
    let mut rng = Rng::new(seed, 0);
    BenchScene::build((0..n).map(move |i| {
        let (col, row) = ((i % side) as f32, (i / side) as f32);
        let jitter = Vec2::new(
            rng.range(-DENSE_JITTER, DENSE_JITTER),
            rng.range(-DENSE_JITTER, DENSE_JITTER),
        );
        DENSE_SPACING * (Vec2::new(col, row) - Vec2::splat(offset)) + jitter
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ring_keeps_rvo2_spacing_and_dense_is_a_jittered_grid() {
        let r = ring(1000).unwrap();
        let p = r.world.positions();
        assert!((p[0].length() - 800.0).abs() < 1e-3);
        let spacing = p[0].distance(p[1]);
        assert!((spacing - 200.0 * std::f32::consts::TAU / 250.0).abs() < 0.01);

        let d = dense(100, 7).unwrap();
        let p = d.world.positions();
        assert_eq!(p.len(), 100);
        // 10 × 10 grid from -22.5 to 22.5, jittered by at most 1.
        assert!(p.iter().all(|q| q.x.abs() <= 23.5 && q.y.abs() <= 23.5));
        let again = dense(100, 7).unwrap();
        assert_eq!(p, again.world.positions());
        assert_ne!(p, dense(100, 8).unwrap().world.positions());
    }

    #[test]
    fn agents_head_for_their_mirror_point() {
        let mut d = dense(9, 1).unwrap();
        d.set_pref_velocities().unwrap();
        for (k, &p) in d.world.positions().iter().enumerate() {
            let v = d
                .world
                .handles()
                .nth(k)
                .map(|h| d.world.pref_velocity(h).unwrap());
            let v = v.unwrap();
            if p.length() > 0.5 {
                assert!((v.length() - 1.0).abs() < 1e-5);
                assert!(v.dot(-p) > 0.0);
            }
        }
    }
}
