//! Importing SteerSuite (SteerBench) test cases: the `.xml` files of its `testcases/`
//! folder, read with the element names of its `TestCaseSchema.xsd` and, where the schema is
//! silent, with the meaning SteerSuite's own reader and engine give them.
//!
//! # Mapping
//!
//! SteerSuite's ground plane is x–z with y up: Throng's `(x, y)` is SteerSuite's `(x, z)`.
//!
//! - `obstacle` (an axis-aligned box `xmin/xmax/zmin/zmax`; y ignored) becomes a solid
//!   counter-clockwise rectangle. SteerSuite 2's `circleObstacle` becomes a regular polygon
//!   circumscribing the circle (so the true circle is never entered), `orientedBoxObstacle`
//!   a box of `size` turned by `thetaY` degrees about the vertical, and `polygonObstacle` its
//!   vertex list, put in counter-clockwise order whatever its winding in the file.
//! - `obstacleRegion` places `numObstacles` squares of side `obstacleSize` at random inside
//!   `regionBounds` as SteerSuite does, after every fixed obstacle: each centre is drawn
//!   uniformly in the region shrunk by `obstacleSize`, and again while a disc of radius
//!   `obstacleSize` about it touches an obstacle already placed, so no box overlaps another
//!   or a fixed obstacle. (SteerSuite's reader means exactly this, but as its region's boxes
//!   share one record it only tests the latest; Throng tests them all.)
//! - `agent`: `initialConditions` gives `position` (or `random`: in the world bounds) and
//!   `radius`; its `direction` and initial `speed` are not used (agents start at rest).
//!   `agentRegion` places `numAgents` agents at random in `regionBounds`. A random start is
//!   drawn as SteerSuite draws it — uniformly in the region shrunk by the agent's radius,
//!   again while the disc touches an obstacle or an earlier agent — with at most
//!   [`PLACEMENT_TRIES`] draws, SteerSuite's own limit.
//! - `agentEmitter`: SteerSuite's engine creates one agent at the emitter's position and,
//!   each time an emitted agent has completed its goals, a new one there, for as long as the
//!   run goes on. Throng makes it a relay spawner ([`Release::Relay`](crate::Release)) of
//!   [`EMITTER_COUNT`] agents at that point, and says so in the warnings. An emitter with a
//!   random position is ignored, as SteerSuite's reader ignores it.
//! - `goalSequence`: `seekStaticTarget` targets (`targetLocation`, or `random`: a point of
//!   the world bounds [`RANDOM_TARGET_CLEARANCE`] m clear of obstacles, as SteerSuite's RVO
//!   agents draw it) and `seekAxisAlignedBoxRegion` goals (the rectangle `goalRegionBounds`,
//!   reached on entering it) are visited in order; an agent whose sequence is only `idle`
//!   stands still. Dynamic targets, flee goals and flow goals have no Throng equivalent, nor
//!   do curves through a target (`targetTangent`, `targetTime`): they are skipped (the curve
//!   becomes a straight seek) with a note in [`Scene::warnings`](crate::Scene::warnings),
//!   and an agent left without any goal stands still (as does an agent without a
//!   `goalSequence`). A file whose goals are all of unsupported types is an error.
//!   SteerSuite disables an agent that has completed its goals, so agents leave the world on
//!   arrival ([`OnArrival::Remove`](crate::OnArrival::Remove)).
//! - Random placement uses the scene seed: `<seed>` in the `header` if the file has one,
//!   else 0, each element drawing from its own stream.
//!
//! # Navigation
//!
//! SteerSuite's AIs plan a route before they steer (an A* search on a grid of the world,
//! then local avoidance along it), so an imported agent navigates round obstacles with
//! Throng's roadmap ([`Navigation::Roadmap`](crate::Navigation::Roadmap)): the shortest path
//! along a visibility graph of the obstacles' corners, inflated by its radius. A visibility
//! graph gives the same shortest routes as a fine grid search, without a grid's staircase,
//! and one graph serves every goal; a flow field would cost a grid per goal, and most
//! SteerSuite agents have goals of their own. The graph's cost grows with the number of
//! obstacle corners: a case with thousands of scattered boxes (`scenarioSpace` has 5 004,
//! 20 016 corners) steps slowly, while walking straight would leave agents caught between
//! boxes, which SteerSuite's placement may set closer together than an agent is wide.
//!
//! # Agent parameters
//!
//! Radius from the file (default [`DEFAULT_RADIUS`] = 0.5 m, SteerSuite's); preferred speed
//! the first followed goal's `desiredSpeed` (default [`DEFAULT_SPEED`] = 1.33 m/s); max
//! speed [`MAX_SPEED_FACTOR`] × the preferred speed; a point goal is reached within
//! [`GOAL_RADIUS_FACTOR`] = 2.5 radii, as SteerSuite's RVO2D agents reach theirs (a crowd
//! heading for one point otherwise rings it, each agent waiting for the exact spot);
//! neighbour distance [`NEIGHBOR_DIST`] = 10 m, [`MAX_NEIGHBORS`] = 10, time
//! horizons [`TIME_HORIZON`] = [`TIME_HORIZON_OBST`] = 2 s (SteerSuite's RVO2D defaults).
//! The time step is [`TIME_STEP`] = 0.05 s (SteerSuite's default 20 frames per second).
//!
//! A goal's `<Behaviour>` may set its steering algorithm's parameters. Those of
//! SteerSuite's RVO2D AI that Throng's agents have too replace the defaults:
//! `rvo_max_speed`, `rvo_preferred_speed`, `rvo_neighbor_distance`, `rvo_max_neighbors`,
//! `rvo_time_horizon` and `rvo_time_horizon_obstacles`. Throng keeps one set per agent, the
//! first followed goal's; every other parameter (`next_waypoint_distance`, the `ped_*`
//! parameters of other AIs, ...) is dropped with a note naming it.
//!
//! SteerSuite lets agents start overlapping each other or an obstacle, and its own
//! `polygons1.xml` starts an agent inside one, so these scenes have `allow_overlap = true`
//! and an agent given a position inside an obstacle is noted in the warnings rather than
//! refused. Random placements always keep clear of obstacles and earlier agents.
//!
//! Every number is checked against its range (see [`crate::limits`]) and reported, when
//! outside it, with the element's path as the file spells it
//! (`agent[2].goalSequence[0].desiredSpeed`), its line, and its text as written.
//!
//! Files may carry comments before the XML declaration, which strict XML forbids; such a
//! misplaced declaration is skipped.

mod agents;
mod obstacles;
mod placement;
mod xml;

use crate::error::SceneError;
use crate::resolve::scene_name;
use crate::scene::{Scene, Simulation, Stop};
use crate::targets::{unreachable_warnings, Stranded};
use crate::validate::{obstacle_set, Placer};
use agents::{Dropped, Maker};
use obstacles::{Obstacles, Region};
use placement::{Placed, Placement};
use roxmltree::{Document, Node};
use std::collections::BTreeMap;
use std::path::Path;
use throng_core::glam::Vec2;
use xml::{child, elements, text_of, Reader, XResult};

/// Time step of imported scenes, s (SteerSuite's default of 20 frames per second).
pub const TIME_STEP: f32 = 0.05;
/// Agent radius when the file gives none, m.
pub const DEFAULT_RADIUS: f32 = 0.5;
/// Preferred speed when the file gives no `desiredSpeed`, m/s.
pub const DEFAULT_SPEED: f32 = 1.33;
/// Max speed as a multiple of the preferred speed.
pub const MAX_SPEED_FACTOR: f32 = 1.33;
/// Neighbour distance of imported agents, m.
pub const NEIGHBOR_DIST: f32 = 10.0;
/// Most neighbours an imported agent avoids.
pub const MAX_NEIGHBORS: u32 = 10;
/// Time horizon for other agents, s.
pub const TIME_HORIZON: f32 = 2.0;
/// Time horizon for obstacles, s.
pub const TIME_HORIZON_OBST: f32 = 2.0;
/// A point goal counts as reached within this many agent radii: the distance at which
/// SteerSuite's RVO2D agents (`REACHED_GOAL_MULTIPLIER`), Throng's counterpart among its
/// AIs, count a target as reached.
pub const GOAL_RADIUS_FACTOR: f32 = 2.5;
/// Agents an `agentEmitter` releases in all, one after another.
pub const EMITTER_COUNT: u32 = 10;
/// Step limit of imported scenes (1000 s at [`TIME_STEP`], SteerSuite's usual
/// `timeDuration`).
pub const MAX_STEPS: u64 = 20_000;
/// Most draws for one random position (an agent's start, a target, a region's box) before
/// the import gives up: SteerSuite's own limit.
pub const PLACEMENT_TRIES: u32 = 10_000;
/// A random target keeps this far from every obstacle (and from the world's edge), m: the
/// radius SteerSuite's RVO agents draw their random targets with.
pub const RANDOM_TARGET_CLEARANCE: f32 = 1.0;

/// Strict XML allows nothing before `<?xml …?>`; SteerSuite files often put their licence
/// comment there. Blank out such a misplaced declaration, keeping every byte offset.
fn blank_misplaced_declaration(text: &str) -> String {
    let start = text.trim_start_matches('\u{feff}').trim_start();
    if start.starts_with("<?xml") {
        return text.to_string();
    }
    let Some(at) = text.find("<?xml") else {
        return text.to_string();
    };
    let Some(len) = text[at..].find("?>") else {
        return text.to_string();
    };
    let mut out = text.to_string();
    out.replace_range(at..at + len + 2, &" ".repeat(len + 2));
    out
}

/// Parses the document, with XML errors at their line and column.
fn document<'t>(text: &'t str, origin: &Path) -> Result<Document<'t>, SceneError> {
    Document::parse(text).map_err(|e| {
        let pos = e.pos();
        let full = e.to_string();
        let message = full
            .strip_suffix(&format!(" at {pos}"))
            .unwrap_or(&full)
            .to_string();
        // An element left open is reported where the text ends, which is where the file
        // was cut short, not at the root element's start.
        let (row, col) = match &e {
            roxmltree::Error::UnexpectedEndOfStream | roxmltree::Error::UnclosedRootNode => {
                let (line, last) = text.rsplit_once('\n').map_or((0, text), |(head, last)| {
                    (head.matches('\n').count() + 1, last)
                });
                (line + 1, last.chars().count() + 1)
            }
            _ => (pos.row as usize, pos.col as usize),
        };
        let message = match &e {
            roxmltree::Error::UnclosedRootNode => {
                "the file ends before its root element is closed (was it cut short?)".to_owned()
            }
            _ => message,
        };
        SceneError::new(origin, format!("XML error: {message}")).at(row, col)
    })
}

/// What the `<header>` says: the seed and the world bounds.
struct Header {
    seed: u64,
    world: Option<(Vec2, Vec2)>,
}

fn header(r: &Reader<'_>, root: Node<'_, '_>) -> XResult<Header> {
    let header = child(root, "header");
    let seed = match header.and_then(|h| child(h, "seed")) {
        Some(s) => {
            let t = text_of(s);
            t.parse::<u64>().map_err(|_| {
                r.err(
                    s,
                    "header.seed",
                    format!("expected a whole number >= 0, got `{t}`"),
                )
            })?
        }
        None => 0,
    };
    let world = match header.and_then(|h| child(h, "worldBounds")) {
        Some(b) => Some(r.bounds(b, "header.worldBounds", false)?),
        None => None,
    };
    Ok(Header { seed, world })
}

/// The root's elements, sorted by what they make.
struct Elements<'n, 'i> {
    obstacles: Obstacles,
    regions: Vec<Region<'n, 'i>>,
    makers: Vec<Maker<'n, 'i>>,
    dropped: Dropped,
}

fn read_elements<'n, 'i>(r: &Reader<'_>, root: Node<'n, 'i>) -> XResult<Elements<'n, 'i>> {
    let mut out = Elements {
        obstacles: Obstacles::default(),
        regions: Vec::new(),
        makers: Vec::new(),
        dropped: Dropped::default(),
    };
    let mut counts = BTreeMap::<&str, usize>::new();
    for (index, node) in elements(root).enumerate() {
        let name = node.tag_name().name();
        let n = counts.entry(name).or_default();
        let field = format!("{name}[{n}]");
        *n += 1;
        match name {
            "header" | "suggestedCameraView" => {}
            "obstacleRegion" => {
                let stream = index as u64 + 1;
                out.regions
                    .push(obstacles::read_region(r, node, &field, stream)?);
            }
            "agent" | "agentRegion" | "agentEmitter" => {
                let maker = agents::read_maker(r, node, field, &mut out.dropped)?;
                out.makers.push(maker);
            }
            _ => {
                if !obstacles::read_fixed(r, node, &field, &mut out.obstacles)? {
                    r.warn(format!(
                        "<{name}> at line {} is not part of SteerSuite's test-case schema and \
                         was ignored",
                        r.line(node)
                    ));
                }
            }
        }
    }
    Ok(out)
}

/// Goals the file asks for but Throng cannot follow are skipped; if that leaves no agent
/// anywhere with something to do, the import would be meaningless.
fn check_usable(r: &Reader<'_>, makers: &[Maker<'_, '_>]) -> XResult<()> {
    if makers.iter().any(|m| !m.goals.is_empty() || m.idle) {
        return Ok(());
    }
    match makers.iter().find(|m| !m.unsupported.is_empty()) {
        Some(m) => Err(r.err(
            m.node,
            &format!("{}.goalSequence", m.field),
            format!(
                "no agent has a goal Throng can follow: only seekStaticTarget, \
                 seekAxisAlignedBoxRegion (and idle) goals are supported, and this file uses {}",
                m.unsupported.join(", ")
            ),
        )),
        None => Ok(()),
    }
}

/// Refuses a document whose root is not a SteerSuite test case.
fn check_root(r: &Reader<'_>, root: Node<'_, '_>) -> XResult<()> {
    if root.tag_name().name() == "SteerBenchTestCase" {
        return Ok(());
    }
    Err(r.err(
        root,
        "",
        format!(
            "not a SteerSuite test case: the root element is <{}>, expected \
             <SteerBenchTestCase>",
            root.tag_name().name()
        ),
    ))
}

/// Places every maker's agents among the obstacles, each clear of those before it.
fn place_makers(
    r: &Reader<'_>,
    header: &Header,
    obstacles: &Obstacles,
    makers: &[Maker<'_, '_>],
    origin: &Path,
) -> Result<Placed, SceneError> {
    let max_radius = makers
        .iter()
        .map(|m| m.radius)
        .fold(DEFAULT_RADIUS, f32::max);
    let set = obstacle_set(&obstacles.specs).map_err(|(i, e)| {
        let name = obstacles.names.get(i).map_or("an obstacle", |n| n.as_str());
        SceneError::new(origin, format!("{name}: {e}"))
    })?;
    let placer = Placer::new(set, obstacles.names.clone(), max_radius, true);
    let mut placement = Placement::new(r, placer, header.world, header.seed);
    for (index, m) in makers.iter().enumerate() {
        placement.place(index, m)?;
    }
    let (placed, placer) = placement.finish();
    if placed.agents.is_empty() && placed.spawners.is_empty() {
        return Err(SceneError::new(
            origin,
            "the test case is empty: it has no agent, agentRegion or agentEmitter",
        ));
    }
    // Goals no way wide enough leads to, named by the region or agent that made them.
    let groups = &placed.groups;
    let stranded = unreachable_warnings(
        placer.obstacles(),
        &placed.agents,
        &placed.spawners,
        |s| match s {
            Stranded::Agent(a, k) => match groups.iter().position(|g| g.ids.contains(&a.id)) {
                Some(g) => format!("{}[{g}], goal {}", groups[g].kind, k + 1),
                None => format!("agent {}, goal {}", a.id, k + 1),
            },
            Stranded::Spawner(i, k) => format!("emitter {i}, goal {}", k + 1),
        },
    );
    for w in stranded {
        r.warn(w);
    }
    Ok(placed)
}

/// Parses a SteerSuite test case.
pub(crate) fn parse(text: &str, origin: &Path) -> Result<Scene, SceneError> {
    let fixed = blank_misplaced_declaration(text);
    let doc = document(&fixed, origin)?;
    let r = Reader::new(origin, &fixed);
    let root = doc.root_element();
    check_root(&r, root)?;
    let header = header(&r, root)?;
    let Elements {
        mut obstacles,
        regions,
        makers,
        dropped,
    } = read_elements(&r, root)?;
    obstacles::place_regions(&r, &regions, header.seed, &mut obstacles)?;
    check_usable(&r, &makers)?;
    let placed = place_makers(&r, &header, &obstacles, &makers, origin)?;
    for w in dropped.warnings() {
        r.warn(w);
    }
    Ok(Scene {
        name: scene_name(origin),
        source: origin.to_path_buf(),
        simulation: Simulation {
            time_step: TIME_STEP,
            max_steps: MAX_STEPS,
            stop: Stop::AllArrived,
            seed: header.seed,
            allow_overlap: true,
            ..Simulation::default()
        },
        agents: placed.agents,
        obstacles: obstacles.specs,
        spawners: placed.spawners,
        groups: placed.groups,
        warnings: r.into_warnings(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn misplaced_declaration_is_blanked_in_place() {
        let text = "<!-- c -->\n<?xml version=\"1.0\" ?>\n<a/>";
        let fixed = blank_misplaced_declaration(text);
        assert_eq!(fixed.len(), text.len());
        assert!(!fixed.contains("<?xml"));
        assert!(Document::parse(&fixed).is_ok());
        let proper = "<?xml version=\"1.0\"?><a/>";
        assert_eq!(blank_misplaced_declaration(proper), proper);
    }
}
