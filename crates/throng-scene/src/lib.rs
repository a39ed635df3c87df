//! Throng's scene files: a crowd, its obstacles and its goals described in TOML or JSON
//! (or imported from a SteerSuite test case), checked with errors that name the file, the
//! line and the field, and turned into a [`World`](throng_core::World) ready to step.
//!
//! ```
//! use std::path::Path;
//! use throng_scene::{parse_str, Format, Goal};
//!
//! let text = r#"
//! [simulation]
//! time_step = 0.25
//!
//! [defaults]
//! radius = 1.5
//! pref_speed = 1.0
//!
//! [[agents]]
//! position = [200.0, 0.0]
//! goal = [-200.0, 0.0]
//!
//! [[groups]]
//! kind = "circle"
//! center = [0.0, 0.0]
//! radius = 100.0
//! count = 8
//! "#;
//! let scene = parse_str(text, Format::Toml, Path::new("example.toml"))?;
//! assert_eq!(scene.name, "example");
//! assert_eq!(scene.agents.len(), 9);
//! // Circle agents head for the antipode.
//! assert_eq!(scene.agents[1].position, throng_core::glam::Vec2::new(100.0, 0.0));
//! assert_eq!(scene.agents[1].plan.goals, [Goal::Point(throng_core::glam::Vec2::new(-100.0, 0.0))]);
//!
//! let (mut world, handles, mut navigator) = scene.build_world()?;
//! let mut events = Default::default();
//! navigator.update(&mut world, &mut events);
//! world.step();
//! assert_eq!(handles.len(), 9);
//!
//! // Mistakes are reported with the file, the line and the field.
//! let err = parse_str("[defaults]\nradus = 2\n", Format::Toml, Path::new("bad.toml"))
//!     .unwrap_err();
//! assert_eq!(
//!     err.to_string(),
//!     "bad.toml:2:1: defaults.radus: unknown field `radus` in defaults, did you mean `radius`?"
//! );
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # The format
//!
//! All lengths are in metres, times in seconds, speeds in m/s. JSON files (`.json`) use the
//! same schema as TOML files (`.toml`); `.xml` files are SteerSuite test cases (see
//! [`steersuite`]). Unknown keys are errors.
//!
//! - `[simulation]`: `time_step` (s, default 0.25), `max_steps` (default 20 000),
//!   `stop = "all_arrived" | "max_steps"` (default `all_arrived`), `seed` (default 0, for
//!   random placement), `allow_overlap` (default false: agents may not start overlapping each
//!   other or an obstacle's edge), `rvo2_compatible` (default false; true steps exactly as
//!   RVO2 does, without Throng's improvements), `nav_memory_mib` (default 1024: the memory
//!   roadmaps and flow fields may hold; beyond it unused fields are dropped and flow-field
//!   agents whose field does not fit follow the roadmap), `roadmap_replan` (s, default 1:
//!   how often roadmap agents look at every roadmap node again for the best one in sight;
//!   in between they follow their shortest path; 0 looks every step, as RVO2's Roadmap
//!   example does).
//! - `[defaults]`: the agent fields `radius` (1.5), `max_speed` (2), `pref_speed` (1),
//!   `neighbor_dist` (15), `max_neighbors` (10), `time_horizon` (10), `time_horizon_obst`
//!   (10), `goal_radius` (the agent's radius: a point goal is reached within it),
//!   `navigation = "direct" | "roadmap" | "flow_field"` (direct), `on_arrival = "stop" |
//!   "next" | "remove"` (stop), `priority` (1: of two agents the higher takes the smaller
//!   share of the avoidance), `layer` (1, a bit set), `avoid_mask` (all layers: agents
//!   in none of them are walked through), `locked` (false; true moves the agent exactly
//!   at its preferred velocity, never yielding: the others take all of the avoidance),
//!   `kinematic` (false; true leaves the agent where the program puts it, each frame) and
//!   `paused` (false; true keeps it standing, avoided as a static agent). The built-in
//!   values are RVO2's Circle example's.
//!   Every field of [`AgentParams`] is an agent field by its own name (the list is
//!   [`AgentParams::FIELDS`]); the other four describe the agent's plan.
//! - `[[agents]]`: `position = [x, y]` and `goal` (one goal) or `goals` (visited in order;
//!   `goals = []` stands still), plus any agent field. A goal is `[x, y]`,
//!   `{ circle = { center = [x, y], radius = r } }` or `{ rect = { min = [x, y], max = [x, y] } }`.
//! - `[[groups]]`, by `kind` (the agents' radius is `agent_radius` here, since `radius` is
//!   the circle's; every other agent field keeps its name):
//!   - `"circle"`: `center`, `radius`, `count`; agent k at angle `(k·2π)/count` (f32), heading
//!     for the antipode unless `goal`/`goals`/`goal_offset` is given.
//!   - `"grid"`: `origin` (lower-left agent), `columns`, `rows`, `spacing`, optional `jitter`
//!     (each axis moved uniformly by up to this much, from the seed); agents row by row from
//!     the bottom. Goals: `goal`/`goals` for all, `goal_offset = [dx, dy]` added to each
//!     start, or `mirror_goal = true` with `center`: each start reflected through it.
//!   - `"random"`: `min`, `max`, `count`: uniformly random in the rectangle from the seed,
//!     refusing spots that overlap earlier agents (unless `allow_overlap`) or obstacles, with
//!     at most 1000 tries per agent; goals as for grids.
//! - `[[obstacles]]`: `vertices = [[x, y], …]` (no crossing edges) and
//!   `kind = "solid"` (default; counter-clockwise, agents outside) or `"boundary"`
//!   (clockwise, agents inside, at least 3 vertices). The winding is checked, never
//!   silently flipped. Two vertices make a wall: a solid segment that agents keep off on
//!   both sides.
//! - `[[spawners]]`: `region` (a circle or rect goal form), `rate` (agents/s) or
//!   `relay = true` (one agent at a time, the next once the previous has arrived), `count`,
//!   `start_time` (s, default 0), `goal`/`goals`, and agent fields.
//!
//! ## Ranges
//!
//! Every number has a physical range ([`limits`]; the agent and step parameters take the
//! world's own, `throng_core::limits`), and a value outside it is refused with
//! the value as the file writes it (`1e39`, not `inf`; `1e-46`, not `0`):
//!
//! | field | range |
//! |---|---|
//! | every coordinate: positions, goals, vertices, region corners, `center`, `origin`, `goal_offset`, and every generated start and goal | within ±10⁷ m |
//! | `radius` (`agent_radius` in groups) | 0.001 to 1000 m |
//! | `max_speed`, `pref_speed` | 0 to 1000 m/s |
//! | `neighbor_dist` | 0 to 10⁵ m |
//! | `goal_radius`, `jitter` | 0 to 10⁷ m |
//! | circle `radius` (of a group or a goal), `spacing` | > 0 and ≤ 10⁷ m |
//! | `time_horizon`, `time_horizon_obst` | 0.001 to 10 000 s |
//! | `time_step` | 0.0001 to 10 s |
//! | `max_steps` | 1 to 10⁹ |
//! | `nav_memory_mib` | 1 to 1 048 576 MiB (default 1024) |
//! | `roadmap_replan` | 0 to 10 000 s (default 1) |
//! | `max_neighbors` | 0 to 1024 |
//! | `priority` | 0 to 10³⁰ |
//! | `count` (groups, spawners), `columns × rows` | 1 to 10⁷ agents in the scene |
//! | spawner `rate` | > 0 and ≤ 10⁶ agents/s |
//! | spawner `start_time` | 0 to 10⁷ s |
//! | `seed`, `layer`, `avoid_mask` | any whole number of their type |
//!
//! Within these ranges every product and square the step forms stays finite in single
//! precision, and the world is small enough for an `f32` to resolve a metre everywhere.
//!
//! ## Targets that can never be reached
//!
//! A goal, or a spawner's region, that lies wholly inside a solid obstacle or outside the
//! enclosing boundary is refused where the file writes it. A goal in free space that no
//! way wide enough for its agents leads to (walled off from where they start, or reached
//! only through gaps narrower than they are) gives a warning in [`Scene::warnings`], in
//! every format: one per goal key of an entry (per region or agent in SteerSuite files),
//! with the number of agents it strands. The test rasters the scene at half the smallest
//! agent radius, or coarser in a large scene (at most 4 M cells; 32 MiB while it runs, in
//! time linear in the cells near edges and in the goals' areas), and errs one way only: a
//! goal it warns of is truly out of reach, while a gap a little narrower than an agent may
//! pass for open, and a scene too large to raster that finely, or so far from the origin
//! that `f32` cannot tell its agents' width, is not judged.
//!
//! Agents get ids 0, 1, 2, … in file order: `[[agents]]` first, then each group in order.
//! Preferred velocities, arrival and removal are the [`Navigator`](throng_nav::Navigator)'s
//! business: a scene only fills in each agent's [`AgentPlan`].

#![warn(missing_docs)]

#[macro_use]
mod agent_fields;
mod error;
mod generators;
mod groups;
pub mod limits;
mod locate;
mod parse;
mod reach;
mod read;
mod resolve;
pub mod rng;
mod scene;
mod schema;
pub mod steersuite;
mod targets;
mod validate;
mod world;

pub use error::SceneError;
pub use read::MAX_FILE_BYTES;
pub use scene::{
    AgentSpec, GroupSummary, ObstacleSpec, Release, Scene, Simulation, SpawnerSpec, Stop,
};
pub use throng_core::{AgentParams, ObstacleKind};
pub use throng_nav::{AgentPlan, Goal, Navigation, OnArrival};

use std::path::Path;

/// The syntax of a scene file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// Throng's scene schema in TOML (`.toml`).
    Toml,
    /// Throng's scene schema in JSON (`.json`).
    Json,
    /// A SteerSuite (SteerBench) test case (`.xml`).
    SteerSuiteXml,
}

impl Format {
    /// The format a file's extension names (case-insensitive), if any.
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "toml" => Some(Format::Toml),
            "json" => Some(Format::Json),
            "xml" => Some(Format::SteerSuiteXml),
            _ => None,
        }
    }
}

/// Reads, parses and validates the scene at `path` (a `&str`, a `Path` or a `PathBuf`); the
/// format follows the extension (`.toml`, `.json`, `.xml`).
///
/// # Errors
///
/// The path is not a regular file or is over [`MAX_FILE_BYTES`], the file cannot be read,
/// is not UTF-8, has an unknown extension, or its scene is not valid: the error names the
/// file and, where it can, the line, the column and the field.
pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
    let path = path.as_ref();
    let format = Format::from_path(path).ok_or_else(|| {
        let ext = path
            .extension()
            .map(|e| format!("`.{}`", e.to_string_lossy()))
            .unwrap_or_else(|| "no extension".into());
        SceneError::new(
            path,
            format!("cannot tell the scene format from {ext}: use .toml, .json or .xml"),
        )
    })?;
    let bytes = read::scene_bytes(path)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let text = String::from_utf8_lossy(&e.as_bytes()[..offset]).into_owned();
        let (line, column) = locate::line_col(&text, offset);
        SceneError::new(path, "the file is not valid UTF-8 text").at(line, column)
    })?;
    parse_str(&text, format, path)
}

/// Parses and validates a scene from `text`. `origin` names it in errors and gives the
/// scene its name (the file stem) and [`Scene::source`]; it is not read.
pub fn parse_str(text: &str, format: Format, origin: &Path) -> Result<Scene, SceneError> {
    // A leading byte-order mark (some editors write one) is invisible: skipped in every
    // format, so columns are counted without it.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    match format {
        Format::Toml => {
            let (raw, src) = parse::toml(origin, text)?;
            resolve::resolve(raw, &src, origin)
        }
        Format::Json => {
            let (raw, src) = parse::json(origin, text)?;
            resolve::resolve(raw, &src, origin)
        }
        Format::SteerSuiteXml => steersuite::parse(text, origin),
    }
}
