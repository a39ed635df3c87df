//! From the file schema to a [`Scene`]: defaults merged into every agent, generators
//! expanded, and every value, obstacle and start position checked.

use crate::error::SceneError;
use crate::generators;
use crate::locate::Source;
use crate::rng::Rng;
use crate::scene::{
    AgentSpec, Avoidance, GroupSummary, ObstacleSpec, Scene, Simulation, SpawnerSpec,
};
use crate::schema::{
    AgentFields, GoalDef, GroupKind, RawAgent, RawDefaults, RawGroup, RawScene, RawSpawner, P2,
};
use crate::validate::{self, check_goal, check_polygon, Placer, MAX_AGENTS};
use std::path::Path;
use throng_core::glam::Vec2;
use throng_core::{AgentParams, ObstacleKind};
use throng_nav::{AgentPlan, Goal, Navigation, OnArrival};

/// Most attempts to find a free spot for one randomly placed agent.
pub(crate) const PLACEMENT_TRIES: u32 = 1000;

/// The built-in agent defaults: RVO2's Circle example (radius 1.5 m, max_speed 2 m/s,
/// pref_speed 1 m/s, neighbor_dist 15 m, 10 neighbours, horizons 10 s); the goal radius
/// defaults to the agent's radius.
fn builtin() -> AgentFields {
    let p = AgentParams::default();
    AgentFields {
        radius: Some(p.radius),
        max_speed: Some(p.max_speed),
        pref_speed: Some(1.0),
        neighbor_dist: Some(p.neighbor_dist),
        max_neighbors: Some(p.max_neighbors),
        time_horizon: Some(p.time_horizon),
        time_horizon_obst: Some(p.time_horizon_obst),
        goal_radius: None,
        navigation: Some(Navigation::Direct),
        on_arrival: Some(OnArrival::Stop),
        priority: None,
        layer: None,
        avoid_mask: None,
    }
}

/// What an agent of a resolved entry is, short of where it starts and where it goes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Kind {
    pub params: AgentParams,
    pub pref_speed: f32,
    pub goal_radius: f32,
    pub navigation: Navigation,
    pub on_arrival: OnArrival,
    pub avoidance: Avoidance,
}

impl Kind {
    /// `fields` over the built-in defaults.
    pub fn from_fields(fields: AgentFields) -> Kind {
        let f = fields.over(builtin());
        let b = AgentParams::default();
        let radius = f.radius.unwrap_or(b.radius);
        Kind {
            params: AgentParams {
                radius,
                max_speed: f.max_speed.unwrap_or(b.max_speed),
                neighbor_dist: f.neighbor_dist.unwrap_or(b.neighbor_dist),
                max_neighbors: f.max_neighbors.unwrap_or(b.max_neighbors),
                time_horizon: f.time_horizon.unwrap_or(b.time_horizon),
                time_horizon_obst: f.time_horizon_obst.unwrap_or(b.time_horizon_obst),
            },
            pref_speed: f.pref_speed.unwrap_or(1.0),
            goal_radius: f.goal_radius.unwrap_or(radius),
            navigation: f.navigation.unwrap_or_default(),
            on_arrival: f.on_arrival.unwrap_or_default(),
            avoidance: Avoidance {
                priority: f.priority.unwrap_or(Avoidance::default().priority),
                layer: f.layer.unwrap_or(Avoidance::default().layer),
                avoid_mask: f.avoid_mask.unwrap_or(Avoidance::default().avoid_mask),
            },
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
enum GoalRule {
    /// The same goals for every agent.
    Fixed(Vec<Goal>),
    /// The start moved by this offset, m.
    Offset(Vec2),
    /// The start reflected through this point (the antipode, for a circle's centre).
    Mirror(Vec2),
}

impl GoalRule {
    fn goals(&self, start: Vec2) -> Vec<Goal> {
        match self {
            GoalRule::Fixed(goals) => goals.clone(),
            GoalRule::Offset(d) => vec![Goal::Point(start + *d)],
            GoalRule::Mirror(c) => vec![Goal::Point(*c - (start - *c))],
        }
    }
}

struct Resolver<'s, 't> {
    src: &'s Source<'t>,
    warnings: Vec<String>,
}

impl Resolver<'_, '_> {
    fn err(&self, path: &str, message: impl Into<String>) -> SceneError {
        self.src.error(path, message)
    }

    fn check(&self, path: &str, r: Result<(), String>) -> Result<(), SceneError> {
        r.map_err(|m| self.err(path, m))
    }

    /// Checks the agent fields set in one table (`prefix` is its path).
    fn check_fields(
        &self,
        prefix: &str,
        f: &AgentFields,
        radius_key: &str,
    ) -> Result<(), SceneError> {
        let at = |key: &str| {
            if prefix.is_empty() {
                key.to_string()
            } else {
                format!("{prefix}.{key}")
            }
        };
        let positive = [
            (radius_key, f.radius),
            ("time_horizon", f.time_horizon),
            ("time_horizon_obst", f.time_horizon_obst),
        ];
        let non_negative = [
            ("max_speed", f.max_speed),
            ("pref_speed", f.pref_speed),
            ("neighbor_dist", f.neighbor_dist),
            ("goal_radius", f.goal_radius),
            ("priority", f.priority),
        ];
        for (key, v) in positive {
            if let Some(v) = v {
                self.check(&at(key), validate::positive(v))?;
            }
        }
        for (key, v) in non_negative {
            if let Some(v) = v {
                self.check(&at(key), validate::non_negative(v))?;
            }
        }
        Ok(())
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
                check_goal(&g.0).map_err(|(part, m)| {
                    let mut p = if single {
                        path.to_string()
                    } else {
                        format!("{path}[{i}]")
                    };
                    if !part.is_empty() {
                        p = format!("{p}.{part}");
                    }
                    self.err(&p, m)
                })?;
                Ok(g.0)
            })
            .collect()
    }

    /// The goal rule of an entry from its `goal`, `goals`, `goal_offset` and `mirror_goal`
    /// (those it may have); `None` when none is given.
    #[allow(clippy::too_many_arguments)]
    fn goal_rule(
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
            self.check(&format!("{path}.goal_offset"), validate::finite_point(d.0))?;
            return Ok(Some(GoalRule::Offset(d.0)));
        }
        Ok(mirror.map(GoalRule::Mirror))
    }
}

fn simulation(r: &Resolver<'_, '_>, raw: &RawScene) -> Result<Simulation, SceneError> {
    let d = Simulation::default();
    let s = &raw.simulation;
    let time_step = s.time_step.unwrap_or(d.time_step);
    r.check("simulation.time_step", validate::positive(time_step))?;
    let max_steps = s.max_steps.unwrap_or(d.max_steps);
    if max_steps == 0 {
        return Err(r.err("simulation.max_steps", "must be >= 1, got 0"));
    }
    Ok(Simulation {
        time_step,
        max_steps,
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
            let vertices: Vec<Vec2> = o.vertices.iter().map(|p| p.0).collect();
            let kind = o.kind.unwrap_or(ObstacleKind::Solid);
            r.check(
                &format!("obstacles[{i}].vertices"),
                check_polygon(&vertices, kind),
            )?;
            Ok(ObstacleSpec { vertices, kind })
        })
        .collect()
}

/// Which of a group's fields its kind takes; any other set field is an error.
fn group_shape(g: &RawGroup) -> Result<(), (String, String)> {
    let set: [(&str, bool); 10] = [
        ("center", g.center.is_some()),
        ("radius", g.radius.is_some()),
        ("count", g.count.is_some()),
        ("origin", g.origin.is_some()),
        ("columns", g.columns.is_some()),
        ("rows", g.rows.is_some()),
        ("spacing", g.spacing.is_some()),
        ("jitter", g.jitter.is_some()),
        ("min", g.min.is_some()),
        ("max", g.max.is_some()),
    ];
    let (required, optional): (&[&str], &[&str]) = match g.kind {
        GroupKind::Circle => (&["center", "radius", "count"], &[]),
        GroupKind::Grid => (
            &["origin", "columns", "rows", "spacing"],
            &["jitter", "center"],
        ),
        GroupKind::Random => (&["min", "max", "count"], &["center"]),
    };
    let kind = g.kind.name();
    for (key, is_set) in set {
        if is_set && !required.contains(&key) && !optional.contains(&key) {
            let hint = if key == "radius" {
                " (the agents' own radius is `agent_radius`)".to_string()
            } else {
                String::new()
            };
            return Err((
                key.to_string(),
                format!(
                    "a {kind} group takes no `{key}`{hint}; it takes {}",
                    required
                        .iter()
                        .chain(optional)
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
    }
    for key in required {
        if !set.iter().any(|(k, s)| k == key && *s) {
            return Err((
                String::new(),
                format!("missing required field `{key}` of a {kind} group"),
            ));
        }
    }
    Ok(())
}

/// Reads a required group field that [`group_shape`] has checked is present.
fn req<T: Copy>(v: Option<T>) -> T {
    v.expect("checked by group_shape")
}

/// Checks a start position against the obstacles and earlier agents, then adds the agent.
fn place(
    r: &Resolver<'_, '_>,
    placer: &mut Placer,
    path: &str,
    p: Vec2,
    kind: &Kind,
    goals: Vec<Goal>,
    agents: &mut Vec<AgentSpec>,
) -> Result<(), SceneError> {
    let id = agents.len() as u32;
    if !p.is_finite() {
        return Err(r.err(
            path,
            format!(
                "agent {id} would start at [{}, {}]: the group's numbers overflow",
                p.x, p.y
            ),
        ));
    }
    if let Some(c) = placer.conflict(p, kind.params.radius) {
        return Err(r.err(path, placer.describe(id, p, kind.params.radius, &c)));
    }
    placer.add(p, kind.params.radius);
    agents.push(AgentSpec {
        id,
        position: p,
        params: kind.params,
        plan: kind.plan(goals),
        avoidance: kind.avoidance,
    });
    Ok(())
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
    let mut agent_kinds = Vec::with_capacity(raw.agents.len());
    for (i, a) in raw.agents.iter().enumerate() {
        let path = format!("agents[{i}]");
        let own = a.agent_fields();
        r.check_fields(&path, &own, RawAgent::RADIUS_KEY)?;
        agent_kinds.push(r.kind(&path, own, defaults));
    }
    let mut group_kinds = Vec::with_capacity(raw.groups.len());
    for (i, g) in raw.groups.iter().enumerate() {
        let path = format!("groups[{i}]");
        let own = g.agent_fields();
        r.check_fields(&path, &own, RawGroup::RADIUS_KEY)?;
        group_shape(g).map_err(|(key, m)| {
            let p = if key.is_empty() {
                path.clone()
            } else {
                format!("{path}.{key}")
            };
            r.err(&p, m)
        })?;
        group_kinds.push(r.kind(&path, own, defaults));
    }
    let max_radius = agent_kinds
        .iter()
        .chain(&group_kinds)
        .map(|k| k.params.radius)
        .fold(0.0f32, f32::max);

    let obstacle_names = (0..obstacle_specs.len())
        .map(|i| format!("obstacles[{i}]"))
        .collect();
    let mut placer = Placer::new(
        &obstacle_specs,
        obstacle_names,
        max_radius,
        sim.allow_overlap,
    );
    let mut agents: Vec<AgentSpec> = Vec::new();

    for (i, (a, kind)) in raw.agents.iter().zip(&agent_kinds).enumerate() {
        let path = format!("agents[{i}]");
        r.check(
            &format!("{path}.position"),
            validate::finite_point(a.position.0),
        )?;
        let rule = r.goal_rule(&path, a.goal.as_ref(), a.goals.as_ref(), None, None)?;
        let Some(rule) = rule else {
            return Err(r.err(
                &path,
                "missing required field `goal` (or `goals`): where is this agent going? \
                 (`goals = []` makes it stand still)",
            ));
        };
        placer.begin(path.clone());
        let start = a.position.0;
        place(
            &r,
            &mut placer,
            &path,
            start,
            kind,
            rule.goals(start),
            &mut agents,
        )?;
    }

    let mut groups = Vec::with_capacity(raw.groups.len());
    for (i, (g, kind)) in raw.groups.iter().zip(&group_kinds).enumerate() {
        let path = format!("groups[{i}]");
        let at = |key: &str| format!("{path}.{key}");
        let center = g.center.map(|c| c.0);
        if let Some(c) = center {
            r.check(&at("center"), validate::finite_point(c))?;
        }
        let mirror = match (g.mirror_goal, g.kind) {
            (Some(true), GroupKind::Circle) => Some(req(center)),
            (Some(true), _) => Some(center.ok_or_else(|| {
                r.err(
                    &at("mirror_goal"),
                    "mirror_goal = true needs `center`, the point the goals are reflected through",
                )
            })?),
            _ => {
                if center.is_some() && g.kind != GroupKind::Circle {
                    return Err(r.err(
                        &at("center"),
                        format!(
                            "a {} group uses `center` only with mirror_goal = true",
                            g.kind.name()
                        ),
                    ));
                }
                None
            }
        };
        let rule = r.goal_rule(
            &path,
            g.goal.as_ref(),
            g.goals.as_ref(),
            g.goal_offset,
            mirror,
        )?;
        let rule = match (rule, g.kind) {
            (Some(rule), _) => rule,
            (None, GroupKind::Circle) => GoalRule::Mirror(req(center)),
            (None, kind) => {
                return Err(r.err(
                    &path,
                    format!(
                        "missing required field `goal` (or `goals`, `goal_offset`, or \
                         mirror_goal = true with `center`): where are the agents of this {} \
                         group going?",
                        kind.name()
                    ),
                ))
            }
        };
        let count: u64 = match g.kind {
            GroupKind::Grid => req(g.columns) as u64 * req(g.rows) as u64,
            _ => req(g.count) as u64,
        };
        let count_key = match g.kind {
            GroupKind::Grid if g.columns == Some(0) => "columns",
            GroupKind::Grid => "rows",
            _ => "count",
        };
        if count == 0 {
            return Err(r.err(&at(count_key), "a group needs at least one agent, got 0"));
        }
        if agents.len() as u64 + count > MAX_AGENTS {
            return Err(r.err(
                &at(count_key),
                format!(
                    "{count} more agents would take the scene past {MAX_AGENTS} agents, \
                     Throng's limit for one scene"
                ),
            ));
        }
        placer.begin(path.clone());
        let first = agents.len() as u32;
        let rng = Rng::new(sim.seed, i as u64);
        match g.kind {
            GroupKind::Circle => {
                let radius = req(g.radius);
                r.check(&at("radius"), validate::positive(radius))?;
                for p in generators::circle(req(center), radius, count as u32) {
                    place(&r, &mut placer, &path, p, kind, rule.goals(p), &mut agents)?;
                }
            }
            GroupKind::Grid => {
                let origin = req(g.origin).0;
                r.check(&at("origin"), validate::finite_point(origin))?;
                let spacing = req(g.spacing);
                r.check(&at("spacing"), validate::positive(spacing))?;
                let jitter = g.jitter.unwrap_or(0.0);
                r.check(&at("jitter"), validate::non_negative(jitter))?;
                let points =
                    generators::grid(origin, req(g.columns), req(g.rows), spacing, jitter, rng);
                for p in points {
                    place(&r, &mut placer, &path, p, kind, rule.goals(p), &mut agents)?;
                }
            }
            GroupKind::Random => {
                let (min, max) = (req(g.min).0, req(g.max).0);
                r.check(&at("min"), validate::finite_point(min))?;
                r.check(&at("max"), validate::finite_point(max))?;
                if !(min.x < max.x && min.y < max.y) {
                    return Err(r.err(
                        &at("max"),
                        format!(
                            "must be above and to the right of min [{}, {}], got [{}, {}]",
                            min.x, min.y, max.x, max.y
                        ),
                    ));
                }
                let mut rng = rng;
                let radius = kind.params.radius;
                for k in 0..count {
                    let spot = (0..PLACEMENT_TRIES)
                        .map(|_| generators::random_point(&mut rng, min, max))
                        .find(|p| placer.conflict(*p, radius).is_none());
                    let Some(p) = spot else {
                        return Err(r.err(
                            &path,
                            format!(
                                "could not place agent {} of {count} (radius {radius} m) in \
                                 {}–{} clear of obstacles{} after {PLACEMENT_TRIES} tries: \
                                 enlarge the rectangle or lower `count`",
                                k + 1,
                                validate::point(min),
                                validate::point(max),
                                if sim.allow_overlap {
                                    ""
                                } else {
                                    " and earlier agents"
                                }
                            ),
                        ));
                    };
                    place(&r, &mut placer, &path, p, kind, rule.goals(p), &mut agents)?;
                }
            }
        }
        groups.push(GroupSummary {
            kind: g.kind.name().to_string(),
            ids: first..agents.len() as u32,
        });
    }
    debug_assert_eq!(placer.len(), agents.len());

    let mut spawners = Vec::with_capacity(raw.spawners.len());
    for (i, s) in raw.spawners.iter().enumerate() {
        let path = format!("spawners[{i}]");
        let at = |key: &str| format!("{path}.{key}");
        let own = s.agent_fields();
        r.check_fields(&path, &own, RawSpawner::RADIUS_KEY)?;
        let kind = r.kind(&path, own, defaults);
        let region = s.region.0;
        if matches!(region, Goal::Point(_)) {
            return Err(r.err(
                &at("region"),
                "a spawner needs a region, { circle = { center = [x, y], radius = r } } or \
                 { rect = { min = [x, y], max = [x, y] } }, not a point",
            ));
        }
        r.check_goals(&at("region"), std::slice::from_ref(&s.region), true)?;
        r.check(&at("rate"), validate::positive(s.rate))?;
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
        r.check(&at("start_time"), validate::non_negative(start_time))?;
        let rule = r.goal_rule(&path, s.goal.as_ref(), s.goals.as_ref(), None, None)?;
        let Some(GoalRule::Fixed(goals)) = rule else {
            return Err(r.err(
                &path,
                "missing required field `goal` (or `goals`): where do the spawned agents go?",
            ));
        };
        spawners.push(SpawnerSpec {
            region,
            rate: s.rate,
            count: s.count,
            start_time,
            params: kind.params,
            plan: kind.plan(goals),
            avoidance: kind.avoidance,
        });
    }

    if agents.is_empty() && spawners.is_empty() {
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
        agents,
        obstacles: obstacle_specs,
        spawners,
        groups,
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
