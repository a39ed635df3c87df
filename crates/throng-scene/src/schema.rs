//! The file schema of TOML and JSON scenes, as serde types. Every table refuses unknown
//! keys; every field that may be absent is an `Option`, filled in later from `[defaults]`
//! and the documented defaults (see the crate documentation for the format).

use serde::de::{self, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use throng_core::glam::Vec2;
use throng_core::ObstacleKind;
use throng_nav::Goal;

use crate::scene::Stop;

/// A point `[x, y]`, m: exactly two numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct P2(pub Vec2);

struct P2Visitor;

impl<'de> Visitor<'de> for P2Visitor {
    type Value = P2;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a point [x, y] of two numbers")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<P2, A::Error> {
        let x: f32 = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(0, &self))?;
        let y: f32 = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(1, &self))?;
        let mut extra = 0;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            extra += 1;
        }
        if extra > 0 {
            return Err(de::Error::invalid_length(2 + extra, &self));
        }
        Ok(P2(Vec2::new(x, y)))
    }
}

impl<'de> Deserialize<'de> for P2 {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(P2Visitor)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CircleDef {
    center: P2,
    radius: f32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RectDef {
    min: P2,
    max: P2,
}

/// A goal in a file: `[x, y]`, `{ circle = { center, radius } }` or `{ rect = { min, max } }`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct GoalDef(pub Goal);

struct GoalVisitor;

const GOAL_KINDS: &[&str] = &["circle", "rect"];

impl<'de> Visitor<'de> for GoalVisitor {
    type Value = GoalDef;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(
            "a goal: a point [x, y], { circle = { center = [x, y], radius = r } } \
             or { rect = { min = [x, y], max = [x, y] } }",
        )
    }

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<GoalDef, A::Error> {
        P2Visitor.visit_seq(seq).map(|p| GoalDef(Goal::Point(p.0)))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<GoalDef, A::Error> {
        let Some(key) = map.next_key::<String>()? else {
            return Err(de::Error::invalid_length(0, &self));
        };
        let goal = match key.as_str() {
            "circle" => {
                let c: CircleDef = map.next_value()?;
                Goal::Circle {
                    center: c.center.0,
                    radius: c.radius,
                }
            }
            "rect" => {
                let r: RectDef = map.next_value()?;
                Goal::Rect {
                    min: r.min.0,
                    max: r.max.0,
                }
            }
            other => return Err(de::Error::unknown_variant(other, GOAL_KINDS)),
        };
        if map.next_key::<IgnoredAny>()?.is_some() {
            return Err(de::Error::custom(
                "a goal table has exactly one key: `circle` or `rect`",
            ));
        }
        Ok(GoalDef(goal))
    }
}

impl<'de> Deserialize<'de> for GoalDef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(GoalVisitor)
    }
}

/// A whole scene file.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScene {
    #[serde(default)]
    pub simulation: RawSimulation,
    #[serde(default)]
    pub defaults: RawDefaults,
    #[serde(default)]
    pub agents: Vec<RawAgent>,
    #[serde(default)]
    pub groups: Vec<RawGroup>,
    #[serde(default)]
    pub obstacles: Vec<RawObstacle>,
    #[serde(default)]
    pub spawners: Vec<RawSpawner>,
}

/// `[simulation]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSimulation {
    pub time_step: Option<f32>,
    pub max_steps: Option<u64>,
    pub stop: Option<Stop>,
    pub seed: Option<u64>,
    pub allow_overlap: Option<bool>,
    pub rvo2_compatible: Option<bool>,
    pub nav_memory_mib: Option<u64>,
    pub roadmap_replan: Option<f32>,
}

with_agent_fields! { "radius";
    /// `[defaults]`.
    #[derive(Default)]
    pub(crate) struct RawDefaults {}
}

with_agent_fields! { "radius";
    /// One `[[agents]]` entry.
    pub(crate) struct RawAgent {
        pub position: P2,
        pub goal: Option<GoalDef>,
        pub goals: Option<Vec<GoalDef>>,
    }
}

/// The generator of a `[[groups]]` entry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum GroupKind {
    /// Agents evenly spaced on a circle, heading for the antipode.
    Circle,
    /// A rectangular block.
    Grid,
    /// Uniformly random positions in a rectangle.
    Random,
}

impl GroupKind {
    pub fn name(self) -> &'static str {
        match self {
            GroupKind::Circle => "circle",
            GroupKind::Grid => "grid",
            GroupKind::Random => "random",
        }
    }
}

with_agent_fields! { "agent_radius";
    /// One `[[groups]]` entry; which fields apply depends on `kind`.
    pub(crate) struct RawGroup {
        pub kind: GroupKind,
        pub center: Option<P2>,
        /// The circle's radius, m (the agents' is `agent_radius`).
        #[serde(rename = "radius")]
        pub circle_radius: Option<f32>,
        pub count: Option<u32>,
        pub origin: Option<P2>,
        pub columns: Option<u32>,
        pub rows: Option<u32>,
        pub spacing: Option<f32>,
        pub jitter: Option<f32>,
        pub min: Option<P2>,
        pub max: Option<P2>,
        pub goal: Option<GoalDef>,
        pub goals: Option<Vec<GoalDef>>,
        pub goal_offset: Option<P2>,
        pub mirror_goal: Option<bool>,
    }
}

/// One `[[obstacles]]` entry.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObstacle {
    pub vertices: Vec<P2>,
    pub kind: Option<ObstacleKind>,
}

with_agent_fields! { "radius";
    /// One `[[spawners]]` entry.
    pub(crate) struct RawSpawner {
        pub region: GoalDef,
        pub rate: Option<f32>,
        pub relay: Option<bool>,
        pub count: u32,
        pub start_time: Option<f32>,
        pub goal: Option<GoalDef>,
        pub goals: Option<Vec<GoalDef>>,
    }
}
