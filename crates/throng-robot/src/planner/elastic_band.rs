//! The elastic band (Quinlan & Khatib, "Elastic bands: connecting path planning and
//! control", ICRA 1993): a path from the roadmap, deformed in real time by internal and
//! external forces, and tracked by the path follower.
//!
//! The band is a chain of *bubbles* `(bᵢ, ρᵢ)`: `ρ(b)` is the free-space distance at `b`
//! for the robot's centre (the gap between the robot's disc at `b` and the nearest static
//! edge of the known map or perceived pedestrian, capped at `bubble_cap`), so the whole
//! bubble is free space. Consecutive bubbles overlap (`|bᵢ − bᵢ₊₁| < λ·(ρᵢ + ρᵢ₊₁)`), so
//! the band is a collision-free path. Each plan:
//! 1. the first bubble moves to the robot; bubbles the robot has passed are dropped (the
//!    robot is nearer the second bubble than the first one is);
//! 2. `iterations` times, every interior bubble moves by `α·ρᵢ·f`, with the contraction
//!    force `f_c = k_c·(u(bᵢ₋₁ − bᵢ) + u(bᵢ₊₁ − bᵢ))` (unit vectors: a tension that
//!    shortens and straightens the band) and the repulsion `f_r = k_r·(ρ₀ − ρ)·∇ρ` for
//!    `ρ < ρ₀` (`∇ρ` by central differences of step `h = ρ/2`), less the component of `f`
//!    along the band (which would only slide bubbles along it). A move is clamped inside
//!    the bubble it starts from and refused if the new bubble would be smaller than
//!    `min_bubble`;
//! 3. bubbles are inserted between neighbours that no longer overlap enough (or are more
//!    than `max_spacing` apart) and removed where the neighbours on both sides overlap.
//!
//! If a bubble is smaller than `min_bubble` (a pedestrian stands on the band), the band is
//! broken: the robot waits while the repulsion pushes the bubble out (a bubble that small
//! moves by at least 5 cm a step, and any move that enlarges it is kept), and after
//! `replan_every` plans still broken the band is planned again from the roadmap. The band's centres become a [`Path`] followed by the crate's
//! [`PathFollower`] with pure pursuit; the speed is capped so that the robot stays within
//! its own bubble over `safety_time`.
//!
//! The initial path is the observation's path if it has one, else the shortest path on a
//! [`Roadmap`] of the known obstacles for the robot's radius, else the straight segment.

use super::geometry::cruise_speed;
use super::{Observation, Planner};
use crate::command::Command;
use crate::control::{FollowerParams, PathFollower, PathLaw, PurePursuit};
use crate::error::ParamError;
use crate::math::{non_negative, positive};
use crate::path::Path;
use crate::profile::SpeedLimits;
use glam::DVec2;
use throng_core::ObstacleSet;
use throng_nav::Roadmap;

/// Parameters of [`ElasticBand`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct ElasticBandParams {
    /// Contraction gain `k_c`. Default 0.5.
    pub contraction: f64,
    /// Repulsion gain `k_r`, 1/m. Default 1.
    pub repulsion: f64,
    /// Bubbles smaller than this are repelled, `ρ₀`, m. Default 1.
    pub influence: f64,
    /// Step gain `α` (a move is `α·ρ·f`). Default 0.5.
    pub step: f64,
    /// Deformation iterations per plan. Default 4.
    pub iterations: u32,
    /// The smallest bubble kept, m. Default 0.02.
    pub min_bubble: f64,
    /// The overlap factor `λ`. Default 0.8.
    pub overlap: f64,
    /// Bubbles are at most this far apart, m. Default 0.8.
    pub max_spacing: f64,
    /// Free space beyond this is not measured, m. Default 2.
    pub bubble_cap: f64,
    /// The roadmap's margin, m. Default 0.1.
    pub roadmap_margin: f64,
    /// Look-ahead of the pure-pursuit tracker at standstill, m. Default 1.
    pub lookahead: f64,
    /// The robot stays within its bubble over this time, s. Default 0.5.
    pub safety_time: f64,
    /// A broken band is replanned at most once every this many plans. Default 8.
    pub replan_every: u32,
    /// The most bubbles. Default 200.
    pub max_bubbles: u32,
}

impl Default for ElasticBandParams {
    fn default() -> Self {
        ElasticBandParams {
            contraction: 0.5,
            repulsion: 1.0,
            influence: 1.0,
            step: 0.5,
            iterations: 4,
            min_bubble: 0.02,
            overlap: 0.8,
            max_spacing: 0.8,
            bubble_cap: 2.0,
            roadmap_margin: 0.1,
            lookahead: 1.0,
            safety_time: 0.5,
            replan_every: 8,
            max_bubbles: 200,
        }
    }
}

impl ElasticBandParams {
    /// Checks the parameters.
    ///
    /// # Errors
    /// The first parameter out of range.
    pub fn validate(&self) -> Result<(), ParamError> {
        non_negative("elastic_band.contraction", self.contraction)?;
        non_negative("elastic_band.repulsion", self.repulsion)?;
        positive("elastic_band.influence", self.influence)?;
        positive("elastic_band.step", self.step)?;
        positive("elastic_band.min_bubble", self.min_bubble)?;
        if !(self.overlap > 0.0 && self.overlap <= 1.0) {
            return Err(ParamError::new(
                "elastic_band.overlap",
                self.overlap,
                "a number in (0, 1]",
            ));
        }
        positive("elastic_band.max_spacing", self.max_spacing)?;
        positive("elastic_band.bubble_cap", self.bubble_cap)?;
        non_negative("elastic_band.roadmap_margin", self.roadmap_margin)?;
        positive("elastic_band.lookahead", self.lookahead)?;
        positive("elastic_band.safety_time", self.safety_time)?;
        if !(2..=100_000).contains(&self.max_bubbles) {
            return Err(ParamError::new(
                "elastic_band.max_bubbles",
                self.max_bubbles as f64,
                "an integer from 2 to 100000",
            ));
        }
        Ok(())
    }
}

/// The least move (m) of a bubble that is too small, so that it can leave an obstacle.
const HEAL_STEP: f64 = 0.05;

/// A bubble: its centre (m) and free radius (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bubble {
    /// Centre, m.
    pub center: DVec2,
    /// Free-space radius, m.
    pub radius: f64,
}

/// The elastic-band planner.
#[derive(Clone, Debug)]
pub struct ElasticBand {
    params: ElasticBandParams,
    band: Vec<Bubble>,
    scratch: Vec<Bubble>,
    roadmap: Option<Roadmap>,
    roadmap_for: (u64, usize, f32),
    goal: Option<DVec2>,
    broken: bool,
    since_replan: u32,
    replans: u32,
}

/// What `ρ` is measured against.
struct Space<'a> {
    obstacles: Option<&'a ObstacleSet>,
    observation: &'a Observation<'a>,
    radius: f64,
    cap: f64,
}

impl Space<'_> {
    /// The free radius of the robot's centre at `b`, m (negative inside an obstacle).
    fn rho(&self, b: DVec2) -> f64 {
        let mut d = self.cap + self.radius;
        if let Some(set) = self.obstacles {
            let p = b.as_vec2();
            if set.contains_point(p) {
                return -1.0;
            }
            d = d.min(f64::from(set.distance_to_edges_near(p, d as f32)));
        }
        for n in self.observation.neighbors {
            d = d.min(b.distance(n.position) - n.radius);
        }
        (d - self.radius).min(self.cap)
    }

    fn gradient(&self, b: DVec2, rho: f64) -> DVec2 {
        let h = (0.5 * rho).clamp(0.01, 0.25);
        let dx = self.rho(b + DVec2::new(h, 0.0)) - self.rho(b - DVec2::new(h, 0.0));
        let dy = self.rho(b + DVec2::new(0.0, h)) - self.rho(b - DVec2::new(0.0, h));
        DVec2::new(dx, dy) / (2.0 * h)
    }
}

impl ElasticBand {
    /// A planner with `params`.
    ///
    /// # Errors
    /// A parameter out of range.
    pub fn new(params: ElasticBandParams) -> Result<ElasticBand, ParamError> {
        params.validate()?;
        Ok(ElasticBand {
            params,
            band: Vec::new(),
            scratch: Vec::new(),
            roadmap: None,
            roadmap_for: (u64::MAX, usize::MAX, 0.0),
            goal: None,
            broken: false,
            since_replan: 0,
            replans: 0,
        })
    }

    /// The band after the last plan.
    pub fn band(&self) -> &[Bubble] {
        &self.band
    }

    /// How many times the band was planned (the first time included).
    pub fn plans(&self) -> u32 {
        self.replans
    }

    /// The initial path from `from` to `goal`: the observation's, the roadmap's, or a
    /// segment.
    fn initial_path(
        &mut self,
        observation: &Observation<'_>,
        from: DVec2,
        goal: DVec2,
    ) -> Vec<DVec2> {
        if let Some(path) = observation.path {
            if self.replans == 0 {
                let mut pts = vec![from];
                let start = path.project(from).segment + 1;
                pts.extend_from_slice(&path.points()[start.min(path.points().len())..]);
                return pts;
            }
        }
        if let Some(set) = observation.obstacles.filter(|s| !s.is_empty()) {
            let radius = observation.robot.radius() as f32;
            let key = (set.revision(), set.vertices().len(), radius);
            if self.roadmap.is_none() || self.roadmap_for != key {
                self.roadmap = Some(Roadmap::build(
                    set,
                    radius,
                    self.params.roadmap_margin as f32,
                ));
                self.roadmap_for = key;
            }
            if let Some(map) = &self.roadmap {
                let field = map.field(set, goal.as_vec2());
                if let Some(pts) = field.path(map, set, from.as_vec2()) {
                    return pts.into_iter().map(|p| p.as_dvec2()).collect();
                }
            }
        }
        vec![from, goal]
    }

    fn plan_band(
        &mut self,
        observation: &Observation<'_>,
        space: &Space<'_>,
        from: DVec2,
        goal: DVec2,
    ) {
        let pts = self.initial_path(observation, from, goal);
        self.replans += 1;
        self.since_replan = 0;
        self.band.clear();
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let n = ((a.distance(b) / self.params.max_spacing).ceil() as usize).max(1);
            for k in 0..n {
                let c = a + (b - a) * (k as f64 / n as f64);
                self.band.push(Bubble {
                    center: c,
                    radius: space.rho(c),
                });
            }
        }
        self.band.push(Bubble {
            center: goal,
            radius: space.rho(goal),
        });
        self.band.truncate(self.params.max_bubbles as usize);
        self.broken = false;
    }

    fn deform(&mut self, space: &Space<'_>) {
        let prm = self.params;
        let n = self.band.len();
        for _ in 0..prm.iterations {
            for i in 1..n.saturating_sub(1) {
                let (prev, cur, next) = (
                    self.band[i - 1].center,
                    self.band[i],
                    self.band[i + 1].center,
                );
                let unit = |v: DVec2| v.normalize_or_zero();
                let mut f = prm.contraction * (unit(prev - cur.center) + unit(next - cur.center));
                let rho = cur.radius;
                if rho < prm.influence {
                    f += prm.repulsion * (prm.influence - rho) * space.gradient(cur.center, rho);
                }
                let tangent = unit(next - prev);
                f -= tangent * f.dot(tangent);
                // A bubble too small (a pedestrian stepped on the band) is pushed out by
                // the repulsion at least `HEAL_STEP` at a time.
                let scale = rho.max(HEAL_STEP);
                let mut delta = f * (prm.step * scale);
                let limit = 0.9 * scale;
                if delta.length() > limit {
                    delta = delta.normalize_or_zero() * limit;
                }
                let moved = cur.center + delta;
                let r = space.rho(moved);
                let better = r >= prm.min_bubble || (rho < prm.min_bubble && r > rho);
                if better && moved.is_finite() {
                    self.band[i] = Bubble {
                        center: moved,
                        radius: r,
                    };
                } else {
                    self.band[i].radius = space.rho(cur.center);
                }
            }
        }
    }

    /// Inserts and removes bubbles; `false` if the band cannot be kept free.
    fn maintain(&mut self, space: &Space<'_>) -> bool {
        let prm = self.params;
        self.scratch.clear();
        let mut ok = true;
        for i in 0..self.band.len() {
            let b = self.band[i];
            if i > 0 && b.radius < prm.min_bubble && i + 1 < self.band.len() {
                ok = false;
            }
            self.scratch.push(b);
            if let Some(next) = self.band.get(i + 1) {
                let gap = b.center.distance(next.center);
                if gap > prm.overlap * (b.radius + next.radius) || gap > prm.max_spacing {
                    let c = 0.5 * (b.center + next.center);
                    let r = space.rho(c);
                    if r < prm.min_bubble {
                        ok = false;
                    }
                    if self.scratch.len() < prm.max_bubbles as usize {
                        self.scratch.push(Bubble {
                            center: c,
                            radius: r,
                        });
                    }
                }
            }
        }
        // Remove redundant bubbles: both neighbours overlap without them.
        self.band.clear();
        let mut i = 0;
        while i < self.scratch.len() {
            let b = self.scratch[i];
            self.band.push(b);
            if i + 2 < self.scratch.len() {
                let c = self.scratch[i + 2];
                let gap = b.center.distance(c.center);
                if gap < prm.overlap * (b.radius + c.radius) && gap < prm.max_spacing {
                    i += 2;
                    continue;
                }
            }
            i += 1;
        }
        ok
    }
}

impl Planner for ElasticBand {
    fn name(&self) -> &str {
        "elastic_band"
    }

    fn plan(&mut self, observation: &Observation<'_>) -> Command {
        let robot = observation.robot;
        let p = robot.position();
        let Some(goal) = observation.target() else {
            return robot.model().stop();
        };
        let space = Space {
            obstacles: observation.obstacles,
            observation,
            radius: robot.radius(),
            cap: self.params.bubble_cap,
        };
        if p.distance(goal) < 0.05 {
            return robot.model().stop();
        }
        if self.band.len() < 2 || self.goal != Some(goal) {
            self.goal = Some(goal);
            self.plan_band(observation, &space, p, goal);
        }
        // 1. The robot heads the band; passed bubbles go.
        self.band[0] = Bubble {
            center: p,
            radius: space.rho(p),
        };
        while self.band.len() > 2
            && p.distance(self.band[2].center) < self.band[1].center.distance(self.band[2].center)
        {
            self.band.remove(1);
        }
        if self.band.len() > 1 {
            let last = self.band.len() - 1;
            self.band[last].radius = space.rho(goal);
        }
        for b in self.band.iter_mut().skip(1) {
            b.radius = space.rho(b.center);
        }
        // 2–3. Deform, then keep the band connected.
        self.deform(&space);
        let ok = self.maintain(&space);
        self.since_replan += 1;
        self.broken = !ok;
        if self.broken {
            if self.since_replan >= self.params.replan_every {
                self.plan_band(observation, &space, p, goal);
            }
            return robot.model().stop();
        }
        let centers: Vec<DVec2> = self.band.iter().map(|b| b.center).collect();
        let Ok(path) = Path::new(&centers) else {
            return robot.model().stop();
        };
        let mut limits = SpeedLimits::for_model(robot.model(), cruise_speed(robot));
        let own = space.rho(p).max(0.0);
        limits.max_speed = limits
            .max_speed
            .min((own / self.params.safety_time).max(0.05));
        limits.start_speed = limits.max_speed;
        let law = PathLaw::PurePursuit(PurePursuit {
            gain: 0.1,
            min_lookahead: self.params.lookahead,
        });
        match PathFollower::new(path, &limits, law, FollowerParams::default()) {
            Ok(mut follower) => follower
                .command(robot)
                .unwrap_or_else(|_| robot.model().stop()),
            Err(_) => robot.model().stop(),
        }
    }

    fn reset(&mut self) {
        self.band.clear();
        self.goal = None;
        self.broken = false;
        self.replans = 0;
    }
}
