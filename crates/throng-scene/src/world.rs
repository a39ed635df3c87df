//! Turning a [`Scene`] into a running [`World`] and [`Navigator`], and describing it.

use crate::error::SceneError;
use crate::limits::WORLD_EXTENT;
use crate::scene::{Scene, Stop};
use crate::validate::num;
use throng_core::glam::Vec2;
use throng_core::{AgentHandle, ObstacleKind, StepParams, World};
use throng_nav::{AgentPlan, Goal, NavConfig, Navigator, RoadmapConfig};

impl Scene {
    /// A world stepping by `simulation.time_step` (in RVO2-compatible mode when
    /// `simulation.rvo2_compatible`) with the scene's obstacles and its agents added in id
    /// order, the handle of each agent (`handles[id]`), and a navigator holding
    /// each agent's plan.
    ///
    /// Spawners are not run here, and the scene's stop rule is not applied: adding agents as
    /// time passes and deciding when a run ends belong to the simulation (`throng-sim`).
    pub fn build_world(&self) -> Result<(World, Vec<AgentHandle>, Navigator), SceneError> {
        let err =
            |field: String, message: String| SceneError::new(&self.source, message).in_field(field);
        let mut world = World::new(StepParams {
            time_step: self.simulation.time_step,
            rvo2_compatible: self.simulation.rvo2_compatible,
            ..StepParams::default()
        })
        .map_err(|e| err("simulation.time_step".into(), e.to_string()))?;
        world
            .add_obstacles(
                self.obstacles
                    .iter()
                    .map(|o| (o.vertices.as_slice(), o.kind)),
            )
            .map_err(|(i, e)| err(format!("obstacles[{i}]"), e.to_string()))?;
        let mut handles = Vec::with_capacity(self.agents.len());
        let mut navigator = Navigator::with_config(NavConfig {
            memory_budget: usize::try_from(self.simulation.nav_memory_mib << 20)
                .unwrap_or(usize::MAX),
            roadmap: RoadmapConfig {
                replan_interval: self.simulation.roadmap_replan,
                ..RoadmapConfig::default()
            },
            ..NavConfig::default()
        });
        for a in &self.agents {
            plan_ok(&a.plan).map_err(|m| err(format!("agent {}", a.id), m))?;
            // A scene that allows overlaps (SteerSuite's) may start an agent inside an
            // obstacle, which its warnings report.
            let added = if self.simulation.allow_overlap {
                world.add_agent_anywhere(a.position, &a.params)
            } else {
                world.add_agent_with(a.position, &a.params)
            };
            let handle = added.map_err(|e| err(format!("agent {}", a.id), e.to_string()))?;
            navigator.set_plan(handle, a.plan.clone());
            handles.push(handle);
        }
        Ok((world, handles, navigator))
    }

    /// The smallest axis-aligned rectangle holding every start, goal, obstacle and spawner
    /// region, m (`None` for a scene with none of these).
    pub fn bounds(&self) -> Option<(Vec2, Vec2)> {
        let mut lo = Vec2::splat(f32::INFINITY);
        let mut hi = Vec2::splat(f32::NEG_INFINITY);
        let mut add = |p: Vec2| {
            lo = lo.min(p);
            hi = hi.max(p);
        };
        let add_goal = |g: &Goal, add: &mut dyn FnMut(Vec2)| match *g {
            Goal::Point(p) => add(p),
            Goal::Circle { center, radius } => {
                add(center - Vec2::splat(radius));
                add(center + Vec2::splat(radius));
            }
            Goal::Rect { min, max } => {
                add(min);
                add(max);
            }
        };
        for a in &self.agents {
            add(a.position);
            for g in &a.plan.goals {
                add_goal(g, &mut add);
            }
        }
        for o in &self.obstacles {
            o.vertices.iter().for_each(|v| add(*v));
        }
        for s in &self.spawners {
            add_goal(&s.region, &mut add);
            for g in &s.plan.goals {
                add_goal(g, &mut add);
            }
        }
        (lo.x <= hi.x).then_some((lo, hi))
    }

    /// One paragraph saying what the scene holds: agents (from `[[agents]]` and from each
    /// kind of group), obstacles, spawners, the time step and step limit, and the extent.
    pub fn describe(&self) -> String {
        let plural =
            |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        let in_groups: usize = self.groups.iter().map(|g| g.ids.len()).sum();
        let mut text = format!(
            "Scene `{}` ({}): {}",
            self.name,
            self.source.display(),
            plural(self.agents.len(), "agent", "agents")
        );
        if !self.groups.is_empty() {
            let kinds: Vec<String> = self
                .groups
                .iter()
                .map(|g| format!("{} {}", g.ids.len(), g.kind))
                .collect();
            text += &format!(
                " ({} placed one by one, {} from {}: {})",
                self.agents.len() - in_groups,
                in_groups,
                plural(self.groups.len(), "group", "groups"),
                kinds.join(", ")
            );
        }
        let solid = self
            .obstacles
            .iter()
            .filter(|o| o.kind == ObstacleKind::Solid)
            .count();
        text += &format!(
            ", {} ({solid} solid, {} enclosing)",
            plural(self.obstacles.len(), "obstacle", "obstacles"),
            self.obstacles.len() - solid
        );
        let spawned: u64 = self.spawners.iter().map(|s| s.count as u64).sum();
        text += &format!(", {}", plural(self.spawners.len(), "spawner", "spawners"));
        if !self.spawners.is_empty() {
            text += &format!(" adding {spawned} agents over the run");
        }
        let sim = &self.simulation;
        text += &format!(
            ". Time step {} s, at most {} steps ({} s simulated), stopping {}; seed {}; \
             overlapping starts {}.",
            sim.time_step,
            sim.max_steps,
            num((sim.max_steps as f64 * sim.time_step as f64) as f32),
            match sim.stop {
                Stop::AllArrived => "when every agent has arrived",
                Stop::MaxSteps => "only at the step limit",
            },
            sim.seed,
            if sim.allow_overlap {
                "allowed"
            } else {
                "refused"
            }
        );
        if let Some((lo, hi)) = self.bounds() {
            text += &format!(
                " Extent: x {} to {} m, y {} to {} m.",
                num(lo.x),
                num(hi.x),
                num(lo.y),
                num(hi.y)
            );
        }
        text
    }
}

/// Why a plan could not have come from a scene file, if it could not: a goal beyond the
/// world's extent, or a speed or goal radius out of range. (A parsed scene's plans always
/// pass; one read back from a snapshot is checked here, where the world is built.)
fn plan_ok(plan: &AgentPlan) -> Result<(), String> {
    for (k, goal) in plan.goals.iter().enumerate() {
        let (lo, hi) = goal.bounds();
        let inside = |v: Vec2| v.is_finite() && v.abs().max_element() <= WORLD_EXTENT;
        if !(inside(lo) && inside(hi)) {
            return Err(format!("goal {k} lies beyond ±{WORLD_EXTENT} m"));
        }
    }
    if !throng_core::limits::SPEED.contains(&plan.pref_speed) {
        return Err(format!("pref_speed {} is out of range", plan.pref_speed));
    }
    if !(plan.goal_radius.is_finite() && (0.0..=WORLD_EXTENT).contains(&plan.goal_radius)) {
        return Err(format!("goal_radius {} is out of range", plan.goal_radius));
    }
    Ok(())
}
