//! From the file schema to a [`Scene`]: defaults merged into every agent, generators
//! expanded, and every value, obstacle and start position checked.

use crate::agent_fields::AgentFields;
use crate::error::SceneError;
use crate::groups;
use crate::limits::{self, Limit};
use crate::locate::Source;
use crate::scene::{AgentSpec, ObstacleSpec, Release, Scene, Simulation, SpawnerSpec};
use crate::schema::{GoalDef, RawAgent, RawDefaults, RawGroup, RawScene, RawSpawner, P2};
use crate::validate::{check_polygon, obstacle_set, Placer, MAX_AGENTS};
use std::path::Path;
use throng_core::glam::Vec2;
use throng_core::{AgentParams, ObstacleKind};
use throng_nav::{AgentPlan, Goal, Navigation, OnArrival};

/// Most attempts to find a free spot for one randomly placed agent.
pub(crate) const PLACEMENT_TRIES: u32 = 1000;

/// What an agent of a resolved entry is, short of where it starts and where it goes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Kind {
    pub params: AgentParams,
    pub pref_speed: f32,
    pub goal_radius: f32,
    pub navigation: Navigation,
    pub on_arrival: OnArrival,
}

impl Kind {
    /// `fields` over the built-in defaults: RVO2's Circle example for the avoidance
    /// ([`AgentParams::default`]), 1 m/s walking, direct to a goal, which counts as
    /// reached within the agent's radius, stopping there.
    pub fn from_fields(f: AgentFields) -> Kind {
        let params = f.params();
        Kind {
            params,
            pref_speed: f.pref_speed.unwrap_or(1.0),
            goal_radius: f.goal_radius.unwrap_or(params.radius),
            navigation: f.navigation.unwrap_or_default(),
            on_arrival: f.on_arrival.unwrap_or_default(),
        }
    }

    /// The plan of an agent of this kind heading for `goals`.
    pub fn plan(&self, goals: Vec<Goal>) -> AgentPlan {
        AgentPlan {
            goals,
            on_arrival: self.on_arrival,
            navigation: self.navigation,
            pref_speed: self.pref_speed,
            goal_radius: self.goal_radius,
        }
    }
}

/// Where the agents of an entry go.
pub(crate) enum GoalRule {
    /// The same goals for every agent.
    Fixed(Vec<Goal>),
    /// The start moved by this offset, m.
    Offset(Vec2),
    /// The start reflected through this point (the antipode, for a circle's centre); the
    /// key that asked for it (`mirror_goal`, or `center` for a circle's default).
    Mirror(Vec2, &'static str),
}

impl GoalRule {
    fn goals(&self, start: Vec2) -> Vec<Goal> {
        match self {
            GoalRule::Fixed(goals) => goals.clone(),
            GoalRule::Offset(d) => vec![Goal::Point(start + *d)],
            GoalRule::Mirror(c, _) => vec![Goal::Point(*c - (start - *c))],
        }
    }

    /// The key of the entry that derives goals from starts, and how, for messages.
    fn derived(&self) -> Option<(&'static str, &'static str)> {
        match self {
            GoalRule::Fixed(_) => None,
            GoalRule::Offset(_) => Some(("goal_offset", "its start moved by goal_offset")),
            GoalRule::Mirror(_, key) => Some((key, "its start reflected through the centre")),
        }
    }
}

/// The agents of one entry being placed: where errors point, what they are, where they go.
pub(crate) struct Entry<'a> {
    /// The entry's path (`agents[2]`, `groups[0]`).
    pub path: &'a str,
    pub kind: &'a Kind,
    pub rule: &'a GoalRule,
}

/// The agents placed so far, and the checker of new start positions.
pub(crate) struct Crowd {
    pub placer: Placer,
    pub agents: Vec<AgentSpec>,
}

pub(crate) struct Resolver<'s, 't> {
    src: &'s Source<'t>,
    warnings: Vec<String>,
}

impl Resolver<'_, '_> {
    pub fn err(&self, path: &str, message: impl Into<String>) -> SceneError {
        self.src.error(path, message)
    }

    /// Checks the number at `path` (`v`, as parsed) against `limit`; the message shows the
    /// value as the file writes it.
    pub fn number(&self, path: &str, v: f32, limit: &Limit) -> Result<(), SceneError> {
        limits::check(v, self.src.written(path), limit).map_err(|m| self.err(path, m))
    }

    /// Checks that the point at `path` lies within the world.
    pub fn point(&self, path: &str, p: Vec2) -> Result<(), SceneError> {
        let coordinates = [
            self.src.written(&format!("{path}[0]")),
            self.src.written(&format!("{path}[1]")),
        ];
        limits::check_point(p, self.src.written(path), coordinates).map_err(|m| self.err(path, m))
    }

    /// Checks the agent fields set in one table (`prefix` is its path, `radius_key` the
    /// key of its agents' radius).
    fn check_fields(
        &self,
        prefix: &str,
        f: &AgentFields,
        radius_key: &'static str,
    ) -> Result<(), SceneError> {
        f.check(self, |key| {
            let key = if key == "radius" { radius_key } else { key };
            if prefix.is_empty() {
                key.to_string()
            } else {
                format!("{prefix}.{key}")
            }
        })
    }

    /// The kind of agent an entry makes: its own fields over `[defaults]`.
    fn kind(&mut self, path: &str, own: AgentFields, defaults: AgentFields) -> Kind {
        let kind = Kind::from_fields(own.over(defaults));
        if kind.pref_speed > kind.params.max_speed {
            self.warnings.push(format!(
                "{path}: pref_speed {} m/s is above max_speed {} m/s, so these agents walk at \
                 {} m/s at most",
                kind.pref_speed, kind.params.max_speed, kind.params.max_speed
            ));
        }
        kind
    }

    /// Checks one goal at `path`: its points within the world, a circle's radius, a
    /// rectangle's corners in order.
    pub fn goal(&self, path: &str, goal: &Goal) -> Result<(), SceneError> {
        match *goal {
            Goal::Point(p) => self.point(path, p),
            Goal::Circle { center, radius } => {
                self.point(&format!("{path}.circle.center"), center)?;
                self.number(
                    &format!("{path}.circle.radius"),
                    radius,
                    &limits::POSITIVE_LENGTH,
                )
            }
            Goal::Rect { min, max } => {
                self.point(&format!("{path}.rect.min"), min)?;
                self.point(&format!("{path}.rect.max"), max)?;
                if min.x < max.x && min.y < max.y {
                    Ok(())
                } else {
                    Err(self.err(
                        &format!("{path}.rect"),
                        format!(
                            "min [{}, {}] must be below and to the left of max [{}, {}]",
                            min.x, min.y, max.x, max.y
                        ),
                    ))
                }
            }
        }
    }

    fn check_goals(
        &self,
        path: &str,
        goals: &[GoalDef],
        single: bool,
    ) -> Result<Vec<Goal>, SceneError> {
        goals
            .iter()
            .enumerate()
            .map(|(i, g)| {
                let p = if single {
                    path.to_string()
                } else {
                    format!("{path}[{i}]")
                };
                self.goal(&p, &g.0)?;
                Ok(g.0)
            })
            .collect()
    }

    /// The goal rule of an entry from its `goal`, `goals`, `goal_offset` and `mirror_goal`
    /// (those it may have); `None` when none is given.
    pub fn goal_rule(
        &self,
        path: &str,
        goal: Option<&GoalDef>,
        goals: Option<&Vec<GoalDef>>,
        goal_offset: Option<P2>,
        mirror: Option<Vec2>,
    ) -> Result<Option<GoalRule>, SceneError> {
        let given: Vec<&str> = [
            goal.map(|_| "goal"),
            goals.map(|_| "goals"),
            goal_offset.map(|_| "goal_offset"),
            mirror.map(|_| "mirror_goal"),
        ]
        .into_iter()
        .flatten()
        .collect();
        if given.len() > 1 {
            return Err(self.err(
                &format!("{path}.{}", given[1]),
                format!(
                    "give only one of {}: each says where the agents go",
                    given
                        .iter()
                        .map(|g| format!("`{g}`"))
                        .collect::<Vec<_>>()
                        .join(" and ")
                ),
            ));
        }
        if let Some(g) = goal {
            let goals = self.check_goals(&format!("{path}.goal"), std::slice::from_ref(g), true)?;
            return Ok(Some(GoalRule::Fixed(goals)));
        }
        if let Some(gs) = goals {
            return Ok(Some(GoalRule::Fixed(self.check_goals(
                &format!("{path}.goals"),
                gs,
                false,
            )?)));
        }
        if let Some(d) = goal_offset {
            self.point(&format!("{path}.goal_offset"), d.0)?;
            return Ok(Some(GoalRule::Offset(d.0)));
        }
        Ok(mirror.map(|c| GoalRule::Mirror(c, "mirror_goal")))
    }

    /// Checks a start position (within the world, clear of the obstacles and of earlier
    /// agents) and the goals the entry's rule gives it, then adds the agent.
    pub fn place(&self, crowd: &mut Crowd, entry: &Entry<'_>, p: Vec2) -> Result<(), SceneError> {
        let id = crowd.agents.len() as u32;
        let radius = entry.kind.params.radius;
        if limits::check_point(p, None, [None, None]).is_err() {
            return Err(self.err(
                entry.path,
                format!(
                    "agent {id} would start at [{}, {}], outside the world (each coordinate \
                     within ±{:e} m): the group reaches too far",
                    p.x,
                    p.y,
                    limits::WORLD_EXTENT
                ),
            ));
        }
        let goals = entry.rule.goals(p);
        if let Some((key, how)) = entry.rule.derived() {
            for g in &goals {
                let q = g.target();
                if limits::check_point(q, None, [None, None]).is_err() {
                    return Err(self.err(
                        &format!("{}.{key}", entry.path),
                        format!(
                            "agent {id} would head for [{}, {}] ({how}), outside the world \
                             (each coordinate within ±{:e} m)",
                            q.x,
                            q.y,
                            limits::WORLD_EXTENT
                        ),
                    ));
                }
            }
        }
        if let Some(c) = crowd.placer.conflict(p, radius) {
            return Err(self.err(entry.path, crowd.placer.describe(id, p, radius, &c)));
        }
        crowd.placer.add(p, radius);
        crowd.agents.push(AgentSpec {
            id,
            position: p,
            params: entry.kind.params,
            plan: entry.kind.plan(goals),
        });
        Ok(())
    }
}

fn simulation(r: &Resolver<'_, '_>, raw: &RawScene) -> Result<Simulation, SceneError> {
    let d = Simulation::default();
    let s = &raw.simulation;
    let time_step = s.time_step.unwrap_or(d.time_step);
    r.number("simulation.time_step", time_step, &limits::TIME_STEP)?;
    let max_steps = s.max_steps.unwrap_or(d.max_steps);
    if max_steps == 0 {
        return Err(r.err("simulation.max_steps", "must be >= 1, got 0"));
    }
    if max_steps > limits::MAX_STEPS {
        return Err(r.err(
            "simulation.max_steps",
            format!("must be at most {}, got {max_steps}", limits::MAX_STEPS),
        ));
    }
    let nav_memory_mib = s.nav_memory_mib.unwrap_or(d.nav_memory_mib);
    if !(1..=limits::MAX_NAV_MEMORY_MIB).contains(&nav_memory_mib) {
        return Err(r.err(
            "simulation.nav_memory_mib",
            format!(
                "must be from 1 to {} (MiB), got {nav_memory_mib}",
                limits::MAX_NAV_MEMORY_MIB
            ),
        ));
    }
    let roadmap_replan = s.roadmap_replan.unwrap_or(d.roadmap_replan);
    r.number(
        "simulation.roadmap_replan",
        roadmap_replan,
        &limits::ROADMAP_REPLAN,
    )?;
    Ok(Simulation {
        time_step,
        max_steps,
        nav_memory_mib,
        roadmap_replan,
        stop: s.stop.unwrap_or(d.stop),
        seed: s.seed.unwrap_or(d.seed),
        allow_overlap: s.allow_overlap.unwrap_or(d.allow_overlap),
        rvo2_compatible: s.rvo2_compatible.unwrap_or(d.rvo2_compatible),
    })
}

fn defaults(r: &Resolver<'_, '_>, d: &RawDefaults) -> Result<AgentFields, SceneError> {
    let f = d.agent_fields();
    r.check_fields("defaults", &f, RawDefaults::RADIUS_KEY)?;
    Ok(f)
}

fn obstacles(r: &Resolver<'_, '_>, raw: &RawScene) -> Result<Vec<ObstacleSpec>, SceneError> {
    raw.obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let path = format!("obstacles[{i}].vertices");
            for (k, v) in o.vertices.iter().enumerate() {
                r.point(&format!("{path}[{k}]"), v.0)?;
            }
            let vertices: Vec<Vec2> = o.vertices.iter().map(|p| p.0).collect();
            let kind = o.kind.unwrap_or(ObstacleKind::Solid);
            check_polygon(&vertices, kind).map_err(|m| r.err(&path, m))?;
            Ok(ObstacleSpec { vertices, kind })
        })
        .collect()
}

/// The `[[agents]]` entries, placed one by one.
fn agents(
    r: &Resolver<'_, '_>,
    raw: &RawScene,
    kinds: &[Kind],
    crowd: &mut Crowd,
) -> Result<(), SceneError> {
    for (i, (a, kind)) in raw.agents.iter().zip(kinds).enumerate() {
        let path = format!("agents[{i}]");
        r.point(&format!("{path}.position"), a.position.0)?;
        let rule = r.goal_rule(&path, a.goal.as_ref(), a.goals.as_ref(), None, None)?;
        let Some(rule) = rule else {
            return Err(r.err(
                &path,
                "missing required field `goal` (or `goals`): where is this agent going? \
                 (`goals = []` makes it stand still)",
            ));
        };
        crowd.placer.begin(path.clone());
        let entry = Entry {
            path: &path,
            kind,
            rule: &rule,
        };
        r.place(crowd, &entry, a.position.0)?;
    }
    Ok(())
}

/// One `[[spawners]]` entry.
fn spawner(
    r: &mut Resolver<'_, '_>,
    path: &str,
    s: &RawSpawner,
    defaults: AgentFields,
) -> Result<SpawnerSpec, SceneError> {
    let at = |key: &str| format!("{path}.{key}");
    let own = s.agent_fields();
    r.check_fields(path, &own, RawSpawner::RADIUS_KEY)?;
    let kind = r.kind(path, own, defaults);
    let region = s.region.0;
    if matches!(region, Goal::Point(_)) {
        return Err(r.err(
            &at("region"),
            "a spawner needs a region, { circle = { center = [x, y], radius = r } } or \
             { rect = { min = [x, y], max = [x, y] } }, not a point",
        ));
    }
    r.goal(&at("region"), &region)?;
    let release = match (s.rate, s.relay) {
        (Some(_), Some(true)) => {
            return Err(r.err(
                &at("relay"),
                "give either `rate` or relay = true: a relay releases its next agent when \
                 the previous one has arrived, at no rate",
            ))
        }
        (_, Some(true)) => Release::Relay,
        (Some(rate), _) => {
            r.number(&at("rate"), rate, &limits::RATE)?;
            Release::Rate(rate)
        }
        (None, _) => {
            return Err(r.err(
                path,
                "missing required field `rate` (agents per second), or relay = true for one \
                 agent at a time",
            ))
        }
    };
    if s.count == 0 {
        return Err(r.err(&at("count"), "a spawner needs at least one agent, got 0"));
    }
    if s.count as u64 > MAX_AGENTS {
        return Err(r.err(
            &at("count"),
            format!("must be at most {MAX_AGENTS}, got {}", s.count),
        ));
    }
    let start_time = s.start_time.unwrap_or(0.0);
    r.number(&at("start_time"), start_time, &limits::START_TIME)?;
    let rule = r.goal_rule(path, s.goal.as_ref(), s.goals.as_ref(), None, None)?;
    let Some(GoalRule::Fixed(goals)) = rule else {
        return Err(r.err(
            path,
            "missing required field `goal` (or `goals`): where do the spawned agents go?",
        ));
    };
    Ok(SpawnerSpec {
        region,
        release,
        count: s.count,
        start_time,
        params: kind.params,
        plan: kind.plan(goals),
    })
}

/// The agent kinds of the `[[agents]]` and `[[groups]]` entries, in file order.
struct Kinds {
    agents: Vec<Kind>,
    groups: Vec<Kind>,
}

/// Checks every entry's agent fields (and each group's shape) and makes its kind.
fn kinds(
    r: &mut Resolver<'_, '_>,
    raw: &RawScene,
    defaults: AgentFields,
) -> Result<Kinds, SceneError> {
    let mut agents = Vec::with_capacity(raw.agents.len());
    for (i, a) in raw.agents.iter().enumerate() {
        let path = format!("agents[{i}]");
        let own = a.agent_fields();
        r.check_fields(&path, &own, RawAgent::RADIUS_KEY)?;
        agents.push(r.kind(&path, own, defaults));
    }
    let mut groups = Vec::with_capacity(raw.groups.len());
    for (i, g) in raw.groups.iter().enumerate() {
        let path = format!("groups[{i}]");
        let own = g.agent_fields();
        r.check_fields(&path, &own, RawGroup::RADIUS_KEY)?;
        groups::check_shape(r, &path, g)?;
        groups.push(r.kind(&path, own, defaults));
    }
    Ok(Kinds { agents, groups })
}

/// The checker of start positions among the scene's obstacles.
fn placer(
    r: &Resolver<'_, '_>,
    specs: &[ObstacleSpec],
    max_radius: f32,
    allow_overlap: bool,
) -> Result<Placer, SceneError> {
    let names = (0..specs.len())
        .map(|i| format!("obstacles[{i}]"))
        .collect();
    let set = obstacle_set(specs)
        .map_err(|(i, e)| r.err(&format!("obstacles[{i}].vertices"), e.to_string()))?;
    Ok(Placer::new(set, names, max_radius, allow_overlap))
}

/// Resolves a parsed file into a scene.
pub(crate) fn resolve(raw: RawScene, src: &Source<'_>, origin: &Path) -> Result<Scene, SceneError> {
    let mut r = Resolver {
        src,
        warnings: Vec::new(),
    };
    let sim = simulation(&r, &raw)?;
    let defaults = defaults(&r, &raw.defaults)?;
    let obstacle_specs = obstacles(&r, &raw)?;
    // First every entry's agent kind (values checked), for the largest radius.
    let kinds = kinds(&mut r, &raw, defaults)?;
    let max_radius = kinds
        .agents
        .iter()
        .chain(&kinds.groups)
        .map(|k| k.params.radius)
        .fold(0.0f32, f32::max);
    let mut crowd = Crowd {
        placer: placer(&r, &obstacle_specs, max_radius, sim.allow_overlap)?,
        agents: Vec::new(),
    };
    agents(&r, &raw, &kinds.agents, &mut crowd)?;
    let mut group_summaries = Vec::with_capacity(raw.groups.len());
    for (i, (g, kind)) in raw.groups.iter().zip(&kinds.groups).enumerate() {
        group_summaries.push(groups::expand(&r, &sim, i, g, kind, &mut crowd)?);
    }
    debug_assert_eq!(crowd.placer.len(), crowd.agents.len());

    let mut spawners = Vec::with_capacity(raw.spawners.len());
    for (i, s) in raw.spawners.iter().enumerate() {
        spawners.push(spawner(&mut r, &format!("spawners[{i}]"), s, defaults)?);
    }

    crate::targets::check(
        crowd.placer.obstacles(),
        &obstacle_specs,
        &raw,
        &crowd.agents,
        &group_summaries,
        &spawners,
        |path, message| r.err(path, message),
    )?;
    r.warnings.extend(crate::targets::unreachable_warnings(
        crowd.placer.obstacles(),
        &crowd.agents,
        &spawners,
        crate::targets::file_goal_path(&raw, &group_summaries),
    ));

    if crowd.agents.is_empty() && spawners.is_empty() {
        return Err(SceneError::new(
            src.file,
            "the scene is empty: it has no agents and no spawners (add [[agents]], \
             [[groups]] or [[spawners]])",
        ));
    }

    Ok(Scene {
        name: scene_name(origin),
        source: origin.to_path_buf(),
        simulation: sim,
        agents: crowd.agents,
        obstacles: obstacle_specs,
        spawners,
        groups: group_summaries,
        warnings: r.warnings,
    })
}

/// A scene's name: its file stem.
pub(crate) fn scene_name(origin: &Path) -> String {
    origin
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}
