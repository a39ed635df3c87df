//! Targets that can never be reached: a goal (or a spawner's region) that lies wholly on
//! the solid side of an obstacle, inside a solid polygon or outside an enclosing boundary.
//! Such a scene is refused where the goal is written, naming the obstacle.
//!
//! A region counts as wholly blocked when its centre is on the solid side and no obstacle
//! edge comes within the circle round it: a region cut by an edge is partly free, and left
//! alone.

use crate::error::SceneError;
use crate::scene::{AgentSpec, GroupSummary, ObstacleSpec, SpawnerSpec};
use crate::schema::RawScene;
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

/// Where `goal` lies, in words, against obstacle `k`.
fn where_it_lies(what: &str, goal: &Goal, k: usize, obstacles: &[ObstacleSpec]) -> String {
    let at = match *goal {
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
    };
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
            let path = match (a.id as usize).checked_sub(raw.agents.len()) {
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
            };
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
                let r = raw.spawners.get(i);
                let path = goal_key(
                    &p,
                    r.is_some_and(|r| r.goal.is_some()),
                    r.is_some_and(|r| r.goals.is_some()),
                    false,
                    false,
                    k,
                );
                let what = "the spawner's goal";
                return Err(err(&path, where_it_lies(what, goal, b, obstacles)));
            }
        }
    }
    Ok(())
}
