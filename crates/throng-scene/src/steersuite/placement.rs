//! Turning the agent-making elements into agents and spawners: fixed and random starts,
//! regions of random agents, random targets, emitters, and each agent's parameters and plan.
//!
//! Random starts follow SteerSuite's reader: a centre uniformly in the region (the world
//! bounds for a single agent) shrunk by the agent's radius, drawn again while the disc
//! touches an obstacle or an agent placed before, at most [`PLACEMENT_TRIES`] times. A
//! random target follows its RVO agent: a point of the world bounds shrunk by
//! [`RANDOM_TARGET_CLEARANCE`], that far from every obstacle.

use super::agents::{GoalSpec, Maker, MakerKind};
use super::obstacles::shrink;
use super::xml::{Reader, XResult};
use super::{
    EMITTER_COUNT, GOAL_RADIUS_FACTOR, MAX_NEIGHBORS, MAX_SPEED_FACTOR, NEIGHBOR_DIST,
    PLACEMENT_TRIES, RANDOM_TARGET_CLEARANCE, TIME_HORIZON, TIME_HORIZON_OBST,
};
use crate::generators::random_point;
use crate::limits;
use crate::rng::Rng;
use crate::scene::{AgentSpec, GroupSummary, Release, SpawnerSpec};
use crate::validate::{num, point, Placer, MAX_AGENTS};
use throng_core::glam::Vec2;
use throng_core::AgentParams;
use throng_nav::{AgentPlan, Goal, Navigation, OnArrival};

/// What the makers produced.
#[derive(Default)]
pub(crate) struct Placed {
    pub agents: Vec<AgentSpec>,
    pub spawners: Vec<SpawnerSpec>,
    pub groups: Vec<GroupSummary>,
}

/// Places makers one after another, each clear of the agents placed before it.
pub(crate) struct Placement<'r, 'a> {
    r: &'r Reader<'a>,
    placer: Placer,
    /// The header's world bounds, (min, max) in x–z.
    world: Option<(Vec2, Vec2)>,
    seed: u64,
    out: Placed,
}

/// The collision-avoidance parameters of a maker's agents.
fn params(m: &Maker<'_, '_>) -> AgentParams {
    let t = &m.tuning;
    let pref = t.pref_speed.unwrap_or(m.pref_speed);
    AgentParams {
        radius: m.radius,
        max_speed: t
            .max_speed
            .unwrap_or((MAX_SPEED_FACTOR * pref).min(limits::MAX_SPEED)),
        neighbor_dist: t.neighbor_dist.unwrap_or(NEIGHBOR_DIST),
        max_neighbors: t.max_neighbors.unwrap_or(MAX_NEIGHBORS),
        time_horizon: t.time_horizon.unwrap_or(TIME_HORIZON),
        time_horizon_obst: t.time_horizon_obst.unwrap_or(TIME_HORIZON_OBST),
        ..Default::default()
    }
}

impl<'r, 'a> Placement<'r, 'a> {
    /// A placement checked by `placer` (the obstacles, overlaps allowed).
    pub fn new(r: &'r Reader<'a>, placer: Placer, world: Option<(Vec2, Vec2)>, seed: u64) -> Self {
        Placement {
            r,
            placer,
            world,
            seed,
            out: Placed::default(),
        }
    }

    /// The agents and spawners placed.
    /// What was placed, and the checker that placed it (holding the obstacles).
    pub fn finish(self) -> (Placed, Placer) {
        (self.out, self.placer)
    }

    fn world(&self, m: &Maker<'_, '_>) -> XResult<(Vec2, Vec2)> {
        self.world.ok_or_else(|| {
            self.r.err(
                m.node,
                &m.field,
                "a random position or target needs <worldBounds> in the <header>",
            )
        })
    }

    /// A random target for a maker's agent.
    fn random_target(&self, m: &Maker<'_, '_>, rng: &mut Rng) -> XResult<Vec2> {
        let clearance = RANDOM_TARGET_CLEARANCE.max(m.radius);
        let (lo, hi) = self.world(m)?;
        let (lo, hi) = shrink(lo, hi, clearance);
        (0..PLACEMENT_TRIES)
            .map(|_| random_point(rng, lo, hi))
            .find(|p| self.placer.clear_of_obstacles(*p, clearance))
            .ok_or_else(|| {
                self.r.err(
                    m.node,
                    &m.field,
                    format!(
                        "found no random target {} m clear of obstacles after \
                         {PLACEMENT_TRIES} tries",
                        num(clearance)
                    ),
                )
            })
    }

    /// The plan of one of a maker's agents (random targets drawn from `rng`).
    fn plan(&self, m: &Maker<'_, '_>, rng: &mut Rng) -> XResult<AgentPlan> {
        let mut goals = Vec::with_capacity(m.goals.len());
        for g in &m.goals {
            goals.push(match *g {
                GoalSpec::Point(p) => Goal::Point(p),
                GoalSpec::RandomPoint => Goal::Point(self.random_target(m, rng)?),
                GoalSpec::Rect(min, max) => Goal::Rect { min, max },
            });
        }
        Ok(AgentPlan {
            goals,
            on_arrival: OnArrival::Remove,
            navigation: Navigation::Roadmap,
            pref_speed: m.tuning.pref_speed.unwrap_or(m.pref_speed),
            goal_radius: GOAL_RADIUS_FACTOR * m.radius,
        })
    }

    /// A random start of radius `radius` in `lo`–`hi`, clear of obstacles and agents.
    fn random_start(&self, radius: f32, lo: Vec2, hi: Vec2, rng: &mut Rng) -> Option<Vec2> {
        let (lo, hi) = shrink(lo, hi, radius);
        (0..PLACEMENT_TRIES)
            .map(|_| random_point(rng, lo, hi))
            .find(|p| self.placer.conflict_with(*p, radius, false).is_none())
    }

    fn push(&mut self, m: &Maker<'_, '_>, p: Vec2, plan: AgentPlan) {
        self.placer.add(p, m.radius);
        self.out.agents.push(AgentSpec {
            id: self.out.agents.len() as u32,
            position: p,
            params: params(m),
            plan,
        });
    }

    /// Places maker number `index`.
    pub fn place(&mut self, index: usize, m: &Maker<'_, '_>) -> XResult<()> {
        let mut rng = Rng::new(self.seed, 1_000_000 + index as u64);
        match m.kind {
            MakerKind::Agent => self.agent(m, &mut rng),
            MakerKind::Region { count, min, max } => self.region(m, count, min, max, &mut rng),
            MakerKind::Emitter => self.emitter(m, &mut rng),
        }
    }

    fn agent(&mut self, m: &Maker<'_, '_>, rng: &mut Rng) -> XResult<()> {
        let p = match m.position {
            Some(p) => p,
            None => {
                let (lo, hi) = self.world(m)?;
                self.random_start(m.radius, lo, hi, rng).ok_or_else(|| {
                    self.r.err(
                        m.node,
                        &m.field,
                        "found no free random position for the agent",
                    )
                })?
            }
        };
        let id = self.out.agents.len() as u32;
        // SteerSuite's own samples start agents inside obstacles (polygons1.xml), so that
        // is noted, not refused.
        if let Some(c) = self.placer.conflict(p, m.radius) {
            self.r.warn(format!(
                "{} (line {}): {}",
                m.field,
                self.r.line(m.node),
                self.placer.describe(id, p, m.radius, &c)
            ));
        }
        let plan = self.plan(m, rng)?;
        self.placer.begin(m.field.clone());
        self.push(m, p, plan);
        Ok(())
    }

    fn region(
        &mut self,
        m: &Maker<'_, '_>,
        count: u32,
        min: Vec2,
        max: Vec2,
        rng: &mut Rng,
    ) -> XResult<()> {
        if self.out.agents.len() as u64 + count as u64 > MAX_AGENTS {
            return Err(self.r.err(
                m.node,
                &format!("{}.numAgents", m.field),
                format!("more than {MAX_AGENTS} agents in one scene"),
            ));
        }
        self.placer.begin(m.field.clone());
        let first = self.out.agents.len() as u32;
        for k in 0..count {
            let p = self.random_start(m.radius, min, max, rng).ok_or_else(|| {
                self.r.err(
                    m.node,
                    &m.field,
                    format!(
                        "could not place agent {} of {count} (radius {} m) in {}–{} clear of \
                         obstacles and earlier agents after {PLACEMENT_TRIES} tries",
                        k + 1,
                        num(m.radius),
                        point(min),
                        point(max)
                    ),
                )
            })?;
            let plan = self.plan(m, rng)?;
            self.push(m, p, plan);
        }
        self.out.groups.push(GroupSummary {
            kind: "agentRegion".into(),
            ids: first..self.out.agents.len() as u32,
        });
        Ok(())
    }

    /// An emitter becomes a relay spawner at its position, as SteerSuite's engine runs it:
    /// one agent at a time, the next once the previous has completed its goals.
    fn emitter(&mut self, m: &Maker<'_, '_>, rng: &mut Rng) -> XResult<()> {
        let line = self.r.line(m.node);
        let Some(at) = m.position else {
            self.r.warn(format!(
                "{} (line {line}) has a random position: SteerSuite's reader creates no emitter \
                 for it, and neither does Throng",
                m.field
            ));
            return Ok(());
        };
        let plan = self.plan(m, rng)?;
        let random = if m.goals.contains(&GoalSpec::RandomPoint) {
            "; its random targets are drawn once, for all of its agents"
        } else {
            ""
        };
        self.r.warn(format!(
            "{} (line {line}) releases one agent at a time at {}, the next in the step after \
             the previous one reached its last goal, as SteerSuite's emitters do; SteerSuite \
             goes on until the run's frame limit, Throng stops after {EMITTER_COUNT} agents, \
             and waits while another agent stands on the spot{random}",
            m.field,
            point(at)
        ));
        self.out.spawners.push(SpawnerSpec {
            region: Goal::Point(at),
            release: Release::Relay,
            count: EMITTER_COUNT,
            start_time: 0.0,
            params: params(m),
            plan,
        });
        Ok(())
    }
}
