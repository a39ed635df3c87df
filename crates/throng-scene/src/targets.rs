//! Targets that can never be reached: a goal (or a spawner's region) that lies wholly on
//! the solid side of an obstacle, inside a solid polygon or outside an enclosing boundary.
//! Such a scene is refused where the goal is written, naming the obstacle.
//!
//! A region counts as wholly blocked when its centre is on the solid side and no obstacle
//! edge comes within the circle round it: a region cut by an edge is partly free, and left
//! alone.

use crate::error::SceneError;
use crate::reach::Reach;
use crate::scene::{AgentSpec, GroupSummary, ObstacleSpec, SpawnerSpec};
use crate::schema::RawScene;
use std::collections::HashMap;
use throng_core::glam::Vec2;
use throng_core::{ObstacleKind, ObstacleSet};
use throng_nav::Goal;

/// The obstacle whose solid side holds all of `goal`, if one does.
fn blocking(set: &ObstacleSet, goal: &Goal) -> Option<usize> {
    let (center, reach) = match *goal {
        Goal::Point(p) => return set.obstacle_at(p),
        Goal::Circle { center, radius } => (center, radius),
        Goal::Rect { min, max } => ((min + max) * 0.5, (max - min).length() * 0.5),
    };
    let k = set.obstacle_at(center)?;
    (set.distance_to_edges_near(center, reach) > reach).then_some(k)
}

/// `goal` in words: a point, or the circle or rectangle.
fn describe(goal: &Goal) -> String {
    match *goal {
        Goal::Point(p) => format!("({}, {})", p.x, p.y),
        Goal::Circle { center, radius } => {
            format!(
                "the circle of radius {radius} m round ({}, {})",
                center.x, center.y
            )
        }
        Goal::Rect { min, max } => format!(
            "the rectangle from ({}, {}) to ({}, {})",
            min.x, min.y, max.x, max.y
        ),
    }
}

/// Where `goal` lies, in words, against obstacle `k`.
fn where_it_lies(what: &str, goal: &Goal, k: usize, obstacles: &[ObstacleSpec]) -> String {
    let at = describe(goal);
    let side = match obstacles.get(k).map(|o| o.kind) {
        Some(ObstacleKind::Boundary) => "outside the enclosing boundary",
        _ => "inside the solid",
    };
    format!(
        "{what} {at} lies wholly {side} obstacles[{k}], so it can never be reached; move it \
         into the free space"
    )
}

/// The path of an entry's goals in the file: the key it wrote them with.
fn goal_key(prefix: &str, goal: bool, goals: bool, offset: bool, mirror: bool, k: usize) -> String {
    if goal {
        format!("{prefix}.goal")
    } else if goals {
        format!("{prefix}.goals[{k}]")
    } else if offset {
        format!("{prefix}.goal_offset")
    } else if mirror {
        format!("{prefix}.mirror_goal")
    } else {
        prefix.to_owned()
    }
}

/// The path in the file of goal `k` of agent `a`: the key of its entry that gave it.
fn agent_goal_path(raw: &RawScene, groups: &[GroupSummary], a: &AgentSpec, k: usize) -> String {
    match (a.id as usize).checked_sub(raw.agents.len()) {
        None => {
            let r = &raw.agents[a.id as usize];
            let p = format!("agents[{}]", a.id);
            goal_key(&p, r.goal.is_some(), r.goals.is_some(), false, false, k)
        }
        Some(_) => match groups.iter().position(|g| g.ids.contains(&a.id)) {
            Some(g) if g < raw.groups.len() => {
                let r = &raw.groups[g];
                let p = format!("groups[{g}]");
                let (offset, mirror) = (r.goal_offset.is_some(), r.mirror_goal.is_some());
                let (goal, goals) = (r.goal.is_some(), r.goals.is_some());
                goal_key(&p, goal, goals, offset, mirror, k)
            }
            _ => format!("agent {}", a.id),
        },
    }
}

/// The path in the file of goal `k` of spawner `i`.
fn spawner_goal_path(raw: &RawScene, i: usize, k: usize) -> String {
    let r = raw.spawners.get(i);
    goal_key(
        &format!("spawners[{i}]"),
        r.is_some_and(|r| r.goal.is_some()),
        r.is_some_and(|r| r.goals.is_some()),
        false,
        false,
        k,
    )
}

/// Refuses the first goal or spawner region that can never be reached; `err` places an
/// error at a field path.
pub(crate) fn check(
    set: &ObstacleSet,
    obstacles: &[ObstacleSpec],
    raw: &RawScene,
    agents: &[AgentSpec],
    groups: &[GroupSummary],
    spawners: &[SpawnerSpec],
    err: impl Fn(&str, String) -> SceneError,
) -> Result<(), SceneError> {
    if set.is_empty() {
        return Ok(());
    }
    for a in agents {
        for (k, goal) in a.plan.goals.iter().enumerate() {
            let Some(b) = blocking(set, goal) else {
                continue;
            };
            let path = agent_goal_path(raw, groups, a, k);
            let what = format!("agent {}'s goal", a.id);
            return Err(err(&path, where_it_lies(&what, goal, b, obstacles)));
        }
    }
    for (i, s) in spawners.iter().enumerate() {
        let p = format!("spawners[{i}]");
        if let Some(b) = blocking(set, &s.region) {
            let m = where_it_lies("the spawner's region", &s.region, b, obstacles)
                .replace("can never be reached", "can never release an agent");
            return Err(err(&format!("{p}.region"), m));
        }
        for (k, goal) in s.plan.goals.iter().enumerate() {
            if let Some(b) = blocking(set, goal) {
                let path = spawner_goal_path(raw, i, k);
                let what = "the spawner's goal";
                return Err(err(&path, where_it_lies(what, goal, b, obstacles)));
            }
        }
    }
    Ok(())
}

/// A goal of the scene that some agents may never reach: goal `k` of an agent, or of a
/// spawner's agents.
pub(crate) enum Stranded<'a> {
    /// Goal `.1` of this agent.
    Agent(&'a AgentSpec, usize),
    /// Goal `.1` of spawner `.0`.
    Spawner(usize, usize),
}

/// The unreachable goals of one entry, gathered for one warning.
struct Unreached {
    path: String,
    agents: u64,
    /// The first agent stranded, or `None` for a spawner's.
    first: Option<u32>,
    /// The goal, in words.
    goal: String,
}

/// The paths of a TOML or JSON scene's goals: the keys that wrote them.
pub(crate) fn file_goal_path<'a>(
    raw: &'a RawScene,
    groups: &'a [GroupSummary],
) -> impl Fn(Stranded<'_>) -> String + 'a {
    move |s| match s {
        Stranded::Agent(a, k) => agent_goal_path(raw, groups, a, k),
        Stranded::Spawner(i, k) => spawner_goal_path(raw, i, k),
    }
}

/// Warns of every goal that lies in free space but where no agent of its entry can go: the
/// goal is walled off from where they start, or reached only through gaps narrower than
/// they are (see [`crate::reach`], which never calls a reachable goal unreachable). One
/// warning per goal path (`path` names it in the file), saying how many agents it strands.
pub(crate) fn unreachable_warnings(
    set: &ObstacleSet,
    agents: &[AgentSpec],
    spawners: &[SpawnerSpec],
    path: impl Fn(Stranded<'_>) -> String,
) -> Vec<String> {
    let radii = agents
        .iter()
        .map(|a| a.params.radius)
        .chain(spawners.iter().map(|s| s.params.radius));
    let (smallest, largest) = radii.fold((f32::INFINITY, 0.0f32), |(lo, hi), r| {
        (lo.min(r), hi.max(r))
    });
    let Some(mut reach) =
        extent(agents, spawners).and_then(|(min, max)| Reach::new(set, min, max, smallest))
    else {
        return Vec::new();
    };
    let mut found: Vec<Unreached> = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    let mut note =
        |path: String, first: Option<u32>, goal: &Goal, agents: u64| match index.get(&path) {
            Some(&i) => found[i].agents += agents,
            None => {
                index.insert(path.clone(), found.len());
                found.push(Unreached {
                    path,
                    agents,
                    first,
                    goal: goal_phrase(goal),
                });
            }
        };
    for a in agents {
        if a.plan.goals.is_empty() {
            continue;
        }
        let Some(piece) = reach.start_piece(a.position) else {
            continue;
        };
        for (k, goal) in a.plan.goals.iter().enumerate() {
            if !reach.reaches(&[piece], goal, a.plan.goal_radius) {
                note(path(Stranded::Agent(a, k)), Some(a.id), goal, 1);
            }
        }
    }
    for (i, s) in spawners.iter().enumerate() {
        let pieces = reach.pieces_in(&s.region);
        if pieces.is_empty() {
            continue;
        }
        for (k, goal) in s.plan.goals.iter().enumerate() {
            if !reach.reaches(&pieces, goal, s.plan.goal_radius) {
                note(path(Stranded::Spawner(i, k)), None, goal, s.count as u64);
            }
        }
    }
    let radius = if smallest < largest {
        format!("{smallest} m, the scene's smallest")
    } else {
        format!("{smallest} m")
    };
    found
        .into_iter()
        .map(|u| {
            let (who, their, start) = match (u.first, u.agents) {
                (Some(id), 1) => (format!("agent {id}"), "its", "it starts"),
                (Some(id), n) => (
                    format!("{n} agents (agent {id} and {} more)", n - 1),
                    "their",
                    "they start",
                ),
                (None, n) => (
                    format!("the spawner's {n} agents"),
                    "their",
                    "they are released",
                ),
            };
            format!(
                "{}: {who} can never reach {their} {}: no way through the free space wide \
                 enough for an agent of radius {radius} leads there from where {start} (the \
                 goal is walled off, or only gaps narrower than an agent lead to it)",
                u.path, u.goal
            )
        })
        .collect()
}

/// `goal` in words, after "its" or "their": "goal (3, 4)", "goal circle of …".
fn goal_phrase(goal: &Goal) -> String {
    match goal {
        Goal::Point(_) => format!("goal {}", describe(goal)),
        _ => format!("goal, {}", describe(goal)),
    }
}

/// The box round every start, spawner region and goal, m; `None` without agents.
fn extent(agents: &[AgentSpec], spawners: &[SpawnerSpec]) -> Option<(Vec2, Vec2)> {
    let point = |p: Vec2| (p, p);
    let boxes = agents
        .iter()
        .flat_map(|a| {
            std::iter::once(point(a.position)).chain(a.plan.goals.iter().map(Goal::bounds))
        })
        .chain(spawners.iter().flat_map(|s| {
            std::iter::once(s.region.bounds()).chain(s.plan.goals.iter().map(Goal::bounds))
        }));
    let (lo, hi) = boxes.fold(
        (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
        |(lo, hi), (a, b)| (lo.min(a), hi.max(b)),
    );
    (lo.x <= hi.x && lo.y <= hi.y).then_some((lo, hi))
}
