//! The navigator's shared guidance: the roadmap of each radius class and its per-goal
//! shortest paths, and the flow grid of each radius class and its per-goal fields.
//! Everything is built on first use from the world's obstacles and kept until the
//! obstacles change. Maps are ordered (`BTreeMap`), so nothing depends on hash order.

use crate::config::NavConfig;
use crate::flow_field::{FlowField, FlowGrid};
use crate::goal::Goal;
use crate::roadmap::{Roadmap, RoadmapField};
use std::collections::BTreeMap;
use throng_core::glam::Vec2;
use throng_core::obstacles::ObstacleSet;
use throng_core::World;

/// A goal as an ordered key (its variant and the bits of its coordinates).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct GoalKey([u32; 5]);

impl GoalKey {
    fn of(goal: &Goal) -> Self {
        let b = f32::to_bits;
        GoalKey(match *goal {
            Goal::Point(p) => [0, b(p.x), b(p.y), 0, 0],
            Goal::Circle { center, radius } => [1, b(center.x), b(center.y), b(radius), 0],
            Goal::Rect { min, max } => [2, b(min.x), b(min.y), b(max.x), b(max.y)],
        })
    }
}

/// Which way an agent should go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Heading {
    /// Straight at a point goal (slowing down on it, as direct navigation).
    Goal(Vec2),
    /// At a waypoint, at full speed.
    Toward(Vec2),
    /// In a direction (unit), at full speed.
    Along(Vec2),
}

/// Who asks for guidance: an agent at `position` (m) of radius class `class`, whose
/// roadmaps and flow fields are inflated by `radius` (the class's rounded radius, m),
/// heading for `goal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AgentQuery {
    pub class: u32,
    pub radius: f32,
    pub goal: Goal,
    pub position: Vec2,
}

/// A heading, the remaining path length (m), and the roadmap node steered at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Steer {
    pub heading: Heading,
    pub remaining: f32,
    pub node: Option<u32>,
}

#[derive(Clone, Debug)]
struct RoadmapEntry {
    map: Roadmap,
    fields: BTreeMap<GoalKey, RoadmapField>,
}

#[derive(Clone, Debug)]
struct FlowEntry {
    grid: FlowGrid,
    fields: BTreeMap<GoalKey, FlowField>,
}

/// Caches built lazily from the world's obstacles.
#[derive(Clone, Debug, Default)]
pub(crate) struct Guidance {
    /// (obstacles, vertices) when the caches were built.
    seen: (usize, usize),
    roadmaps: BTreeMap<u32, RoadmapEntry>,
    flows: BTreeMap<u32, FlowEntry>,
    /// Bounding box of every goal ever planned, m.
    goal_bounds: Option<(Vec2, Vec2)>,
}

impl Guidance {
    /// Drops everything.
    pub fn clear(&mut self) {
        let goal_bounds = self.goal_bounds;
        *self = Guidance {
            goal_bounds,
            ..Guidance::default()
        };
    }

    /// Drops the caches if obstacles were added since they were built.
    pub fn sync(&mut self, obstacles: &ObstacleSet) {
        let now = (obstacles.len(), obstacles.vertices().len());
        if now != self.seen {
            self.clear();
            self.seen = now;
        }
    }

    /// Widens the goal bounds to cover `goals`; a flow grid that no longer covers them is
    /// dropped (and rebuilt when next needed).
    pub fn note_goals(&mut self, goals: &[Goal]) {
        for goal in goals {
            let (lo, hi) = match *goal {
                Goal::Point(p) => (p, p),
                Goal::Circle { center, radius } => (center - radius, center + radius),
                Goal::Rect { min, max } => (min, max),
            };
            if !(lo.is_finite() && hi.is_finite()) {
                continue;
            }
            let covered = self
                .flows
                .values()
                .all(|f| lo.cmpge(f.grid.origin()).all() && hi.cmplt(f.grid.max()).all());
            if !covered {
                self.flows.clear();
            }
            self.goal_bounds = Some(match self.goal_bounds {
                None => (lo, hi),
                Some((a, b)) => (a.min(lo), b.max(hi)),
            });
        }
    }

    /// Roadmap guidance for the agent of `query`; `avoid` is a roadmap node it must not
    /// steer at (a stalled agent's re-plan).
    pub fn roadmap(
        &mut self,
        obstacles: &ObstacleSet,
        config: &NavConfig,
        query: &AgentQuery,
        avoid: Option<u32>,
        scratch: &mut Vec<(f32, u32)>,
    ) -> Option<Steer> {
        let AgentQuery {
            class,
            radius,
            goal,
            position: p,
        } = *query;
        let goal = &goal;
        let entry = self.roadmaps.entry(class).or_insert_with(|| RoadmapEntry {
            map: Roadmap::build(obstacles, radius, config.roadmap.margin),
            fields: BTreeMap::new(),
        });
        let target = goal.target();
        let map = &entry.map;
        let field = entry
            .fields
            .entry(GoalKey::of(&Goal::Point(target)))
            .or_insert_with(|| map.field(obstacles, target));
        let aim = steer_point(goal, p);
        let clearance = config.sight_clearance * radius;
        let wp = map.waypoint(field, obstacles, p, aim, clearance, avoid, scratch)?;
        Some(Steer {
            heading: match wp.node {
                None if wp.point == aim => goal_heading(goal, aim),
                _ => Heading::Toward(wp.point),
            },
            remaining: wp.remaining,
            node: wp.node,
        })
    }

    /// Flow-field guidance for the agent of `query`; `detour` follows the best nearby cell
    /// instead of the interpolated field (a stalled agent's re-plan). `None` off the grid or
    /// when the goal cannot be reached from the agent's position.
    pub fn flow(
        &mut self,
        world: &World,
        config: &NavConfig,
        query: &AgentQuery,
        detour: bool,
    ) -> Option<Steer> {
        let AgentQuery {
            class,
            radius,
            goal,
            position: p,
        } = *query;
        let goal = &goal;
        let obstacles = world.obstacles();
        let aim = steer_point(goal, p);
        let clearance = config.sight_clearance * radius;
        if obstacles.segment_clear(p, aim, clearance) {
            return Some(Steer {
                heading: goal_heading(goal, aim),
                remaining: p.distance(aim),
                node: None,
            });
        }
        let goal_bounds = self.goal_bounds;
        let entry = self.flows.entry(class).or_insert_with(|| {
            let (lo, hi) = world_extent(world, goal_bounds);
            let pad = Vec2::splat(config.flow_field.margin.max(0.0) + radius);
            let (lo, hi) = (lo - pad, hi + pad);
            let cell = config.flow_field.cell_for(radius, hi - lo);
            FlowEntry {
                grid: FlowGrid::new(obstacles, lo, hi, cell, radius),
                fields: BTreeMap::new(),
            }
        });
        let grid = &entry.grid;
        if !grid.contains(p) {
            return None;
        }
        let field = entry
            .fields
            .entry(GoalKey::of(goal))
            .or_insert_with(|| FlowField::new(grid, goal));
        let sample = if detour { None } else { field.sample(grid, p) };
        match sample {
            Some(s) if s.direction != throng_core::glam::Vec2::ZERO => Some(Steer {
                heading: Heading::Along(s.direction),
                remaining: s.distance,
                node: None,
            }),
            _ => {
                let rings = (2.0 * radius / grid.cell_size()).ceil() as usize + 1;
                let (c, cost) = field.best_nearby(grid, p, rings)?;
                Some(Steer {
                    heading: Heading::Toward(c),
                    remaining: cost,
                    node: None,
                })
            }
        }
    }
}

/// Straight at `aim`, a point of `goal`: slowing down on a point goal as direct
/// navigation does, but at full speed into a region, which counts as reached on entry (so
/// the agent enters it instead of creeping ever closer to its edge).
fn goal_heading(goal: &Goal, aim: Vec2) -> Heading {
    match goal {
        Goal::Point(_) => Heading::Goal(aim),
        _ => Heading::Toward(aim),
    }
}

/// The point of `goal` an agent at `p` walks straight at once it sees it: the goal point,
/// or the nearest point of a region.
fn steer_point(goal: &Goal, p: Vec2) -> Vec2 {
    match goal {
        Goal::Point(q) => *q,
        _ => goal.nearest_point(p),
    }
}

/// Bounding box of the obstacles, the agents and the goals, m.
fn world_extent(world: &World, goals: Option<(Vec2, Vec2)>) -> (Vec2, Vec2) {
    let mut lo = Vec2::INFINITY;
    let mut hi = Vec2::NEG_INFINITY;
    let points = world
        .obstacles()
        .vertices()
        .iter()
        .map(|v| v.point)
        .chain(world.positions().iter().copied())
        .chain(goals.into_iter().flat_map(|(a, b)| [a, b]));
    for q in points {
        lo = lo.min(q);
        hi = hi.max(q);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (Vec2::ZERO, Vec2::ZERO);
    }
    (lo, hi)
}
