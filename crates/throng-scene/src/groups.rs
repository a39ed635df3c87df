//! `[[groups]]`: which fields each kind takes, and expanding a group into its agents (on a
//! circle, on a grid, or at random in a rectangle), each start and derived goal checked.

use crate::error::SceneError;
use crate::generators;
use crate::limits;
use crate::resolve::{Crowd, Entry, GoalRule, Kind, Resolver, PLACEMENT_TRIES};
use crate::rng::Rng;
use crate::scene::{GroupSummary, Simulation};
use crate::schema::{GroupKind, RawGroup};
use crate::validate::{self, MAX_AGENTS};
use throng_core::glam::Vec2;

/// Which of a group's fields its kind takes; any other set field is an error, and so is a
/// missing required one.
pub(crate) fn check_shape(
    r: &Resolver<'_, '_>,
    path: &str,
    g: &RawGroup,
) -> Result<(), SceneError> {
    let set: [(&str, bool); 10] = [
        ("center", g.center.is_some()),
        ("radius", g.circle_radius.is_some()),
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
                " (the agents' own radius is `agent_radius`)"
            } else {
                ""
            };
            return Err(r.err(
                &format!("{path}.{key}"),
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
            return Err(missing(r, path, g.kind, key));
        }
    }
    Ok(())
}

fn missing(r: &Resolver<'_, '_>, path: &str, kind: GroupKind, key: &str) -> SceneError {
    r.err(
        path,
        format!("missing required field `{key}` of a {} group", kind.name()),
    )
}

/// A field the group's kind requires (present once [`check_shape`] has passed).
fn req<T: Copy>(
    r: &Resolver<'_, '_>,
    path: &str,
    g: &RawGroup,
    key: &str,
    v: Option<T>,
) -> Result<T, SceneError> {
    v.ok_or_else(|| missing(r, path, g.kind, key))
}

/// Where a group's agents go: its own goal fields, else (circles only) the antipode.
fn goal_rule(
    r: &Resolver<'_, '_>,
    path: &str,
    g: &RawGroup,
    center: Option<Vec2>,
) -> Result<GoalRule, SceneError> {
    let at = |key: &str| format!("{path}.{key}");
    let mirror = match (g.mirror_goal, g.kind) {
        (Some(true), GroupKind::Circle) => Some(req(r, path, g, "center", center)?),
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
        path,
        g.goal.as_ref(),
        g.goals.as_ref(),
        g.goal_offset,
        mirror,
    )?;
    match (rule, g.kind) {
        (Some(rule), _) => Ok(rule),
        (None, GroupKind::Circle) => Ok(GoalRule::Mirror(
            req(r, path, g, "center", center)?,
            "center",
        )),
        (None, kind) => Err(r.err(
            path,
            format!(
                "missing required field `goal` (or `goals`, `goal_offset`, or \
                 mirror_goal = true with `center`): where are the agents of this {} \
                 group going?",
                kind.name()
            ),
        )),
    }
}

/// How many agents the group makes, checked against the scene's limit.
fn count(r: &Resolver<'_, '_>, path: &str, g: &RawGroup, placed: usize) -> Result<u64, SceneError> {
    let (count, key) = match g.kind {
        GroupKind::Grid => {
            let columns = req(r, path, g, "columns", g.columns)?;
            let rows = req(r, path, g, "rows", g.rows)?;
            let key = if columns == 0 { "columns" } else { "rows" };
            (columns as u64 * rows as u64, key)
        }
        _ => (req(r, path, g, "count", g.count)? as u64, "count"),
    };
    let at = format!("{path}.{key}");
    if count == 0 {
        return Err(r.err(&at, "a group needs at least one agent, got 0"));
    }
    if placed as u64 + count > MAX_AGENTS {
        return Err(r.err(
            &at,
            format!(
                "{count} more agents would take the scene past {MAX_AGENTS} agents, \
                 Throng's limit for one scene"
            ),
        ));
    }
    Ok(count)
}

/// Expands group `index` (its shape already checked) into agents of `kind`, added to
/// `crowd`.
pub(crate) fn expand(
    r: &Resolver<'_, '_>,
    sim: &Simulation,
    index: usize,
    g: &RawGroup,
    kind: &Kind,
    crowd: &mut Crowd,
) -> Result<GroupSummary, SceneError> {
    let path = format!("groups[{index}]");
    let at = |key: &str| format!("{path}.{key}");
    let center = g.center.map(|c| c.0);
    if let Some(c) = center {
        r.point(&at("center"), c)?;
    }
    let rule = goal_rule(r, &path, g, center)?;
    let count = count(r, &path, g, crowd.agents.len())?;
    crowd.placer.begin(path.clone());
    let first = crowd.agents.len() as u32;
    let rng = Rng::new(sim.seed, index as u64);
    let entry = Entry {
        path: &path,
        kind,
        rule: &rule,
    };
    match g.kind {
        GroupKind::Circle => {
            let radius = req(r, &path, g, "radius", g.circle_radius)?;
            r.number(&at("radius"), radius, &limits::POSITIVE_LENGTH)?;
            let center = req(r, &path, g, "center", center)?;
            for p in generators::circle(center, radius, count as u32) {
                r.place(crowd, &entry, p)?;
            }
        }
        GroupKind::Grid => {
            let origin = req(r, &path, g, "origin", g.origin)?.0;
            r.point(&at("origin"), origin)?;
            let spacing = req(r, &path, g, "spacing", g.spacing)?;
            r.number(&at("spacing"), spacing, &limits::POSITIVE_LENGTH)?;
            let jitter = g.jitter.unwrap_or(0.0);
            r.number(&at("jitter"), jitter, &limits::LENGTH)?;
            let columns = req(r, &path, g, "columns", g.columns)?;
            let rows = req(r, &path, g, "rows", g.rows)?;
            for p in generators::grid(origin, columns, rows, spacing, jitter, rng) {
                r.place(crowd, &entry, p)?;
            }
        }
        GroupKind::Random => {
            let min = req(r, &path, g, "min", g.min)?.0;
            let max = req(r, &path, g, "max", g.max)?.0;
            r.point(&at("min"), min)?;
            r.point(&at("max"), max)?;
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
                    .find(|p| crowd.placer.conflict(*p, radius).is_none());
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
                r.place(crowd, &entry, p)?;
            }
        }
    }
    Ok(GroupSummary {
        kind: g.kind.name().to_string(),
        ids: first..crowd.agents.len() as u32,
    })
}
