//! The resolved scene: what a file describes, with every default filled in, every generator
//! expanded into agents, and every value checked.

use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::PathBuf;
use throng_core::glam::Vec2;
use throng_core::{AgentParams, ObstacleKind};
use throng_nav::{AgentPlan, Goal};

/// A loaded, validated scene.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The scene's name: the file stem (`circle` for `scenes/circle.toml`).
    pub name: String,
    /// The file it was read from.
    pub source: PathBuf,
    /// How the simulation is stepped and when it stops.
    pub simulation: Simulation,
    /// The agents present at the start, with ids 0, 1, 2, … in file order: `[[agents]]`
    /// entries first, then the agents of each group in order. `agents[i].id == i`.
    pub agents: Vec<AgentSpec>,
    /// The static obstacles, in file order.
    pub obstacles: Vec<ObstacleSpec>,
    /// Sources that add agents while the simulation runs, in file order.
    pub spawners: Vec<SpawnerSpec>,
    /// Which ids each generator produced (`[[groups]]`, or a SteerSuite `agentRegion`).
    pub groups: Vec<GroupSummary>,
    /// Things the file asks for that Throng approximates or ignores (for example a SteerSuite
    /// goal type without a Throng equivalent), and goals that no way wide enough for their
    /// agents leads to. Empty for most scenes.
    pub warnings: Vec<String>,
}

/// The `[simulation]` table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Simulated time per step, s. Default 0.25 (RVO2's examples).
    pub time_step: f32,
    /// The run stops after this many steps at the latest. Default 20 000.
    pub max_steps: u64,
    /// When the run stops before `max_steps`. Default [`Stop::AllArrived`].
    pub stop: Stop,
    /// Seed of the generators that place agents or obstacles at random. Default 0.
    pub seed: u64,
    /// Whether agents may start overlapping each other or an obstacle's edge. Default false.
    /// (An agent whose centre is inside a solid obstacle is refused even then.)
    pub allow_overlap: bool,
    /// Whether the world steps exactly as RVO2 does, with Throng's improvements (right-hand
    /// bias, overlap separation, priorities) off: see `StepParams::rvo2_compatible` in
    /// throng-core. Default false.
    pub rvo2_compatible: bool,
    /// Most memory navigation may hold in roadmaps and flow fields, MiB (`nav_memory_mib`,
    /// 1 to 1 048 576). Default 1024. Fields beyond it are dropped least recently used
    /// first, and flow-field agents whose field does not fit follow the roadmap instead
    /// (see `NavConfig::memory_budget` in throng-nav).
    pub nav_memory_mib: u64,
    /// How often roadmap agents look again at every roadmap node for the best one they
    /// see, s (`roadmap_replan`, 0 to 10 000; default 1). In between they follow their
    /// shortest path; 0 looks every step, as RVO2's Roadmap example does (see
    /// `RoadmapConfig::replan_interval` in throng-nav).
    pub roadmap_replan: f32,
}

impl Default for Simulation {
    fn default() -> Self {
        Simulation {
            time_step: 0.25,
            max_steps: 20_000,
            stop: Stop::AllArrived,
            seed: 0,
            allow_overlap: false,
            rvo2_compatible: false,
            nav_memory_mib: 1024,
            roadmap_replan: 1.0,
        }
    }
}

/// When a run ends before its step limit (a setting: the simulation, `throng-sim`, applies
/// it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// As soon as every agent has reached its final goal (`"all_arrived"`, the default).
    #[default]
    AllArrived,
    /// Only at `max_steps` (`"max_steps"`).
    MaxSteps,
}

/// One agent present at the start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentSpec {
    /// The agent's id: its index in [`Scene::agents`].
    pub id: u32,
    /// Start position, m.
    pub position: Vec2,
    /// Every per-agent setting of the step (radius m, max_speed m/s, neighbor_dist m,
    /// time horizons s, priority, layers and avoid mask), as the world takes them.
    pub params: AgentParams,
    /// Goals and guidance; `plan.pref_speed` is in m/s, `plan.goal_radius` in m.
    pub plan: AgentPlan,
}

/// One static obstacle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// The polygon's vertices, m: counter-clockwise for [`ObstacleKind::Solid`], clockwise
    /// for [`ObstacleKind::Boundary`] (checked).
    pub vertices: Vec<Vec2>,
    /// Whether agents stay outside (solid) or inside (boundary).
    pub kind: ObstacleKind,
}

/// A source of agents during the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpawnerSpec {
    /// Where new agents appear: a [`Goal::Circle`] or [`Goal::Rect`] region, m (scene
    /// files give one of these; an imported SteerSuite emitter gives the [`Goal::Point`]
    /// where each of its agents appears).
    pub region: Goal,
    /// When each agent is added.
    pub release: Release,
    /// How many agents the spawner adds in all.
    pub count: u32,
    /// Simulated time of the first agent, s (≥ 0). Default 0.
    pub start_time: f32,
    /// Every per-agent setting of the agents it adds (priority and layers included).
    pub params: AgentParams,
    /// Plan of the agents it adds.
    pub plan: AgentPlan,
}

/// When a spawner adds its agents.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Release {
    /// This many agents per second of simulated time, 1/s (> 0), the first at the
    /// spawner's start time.
    Rate(f32),
    /// One agent at a time: the first at the start time, each next one in the step after
    /// the previous one reached its final goal (or left the world). SteerSuite's
    /// `agentEmitter` works so.
    Relay,
}

/// The agents one generator produced.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupSummary {
    /// The generator: `circle`, `grid`, `random`, or `agentRegion` for SteerSuite files.
    pub kind: String,
    /// Ids of its agents (consecutive).
    pub ids: Range<u32>,
}
