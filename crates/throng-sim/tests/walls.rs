//! Two-vertex walls in scene files: a wall is a solid segment, kept off on both sides by
//! the start-position checks, the spawners and the step alike.

mod common;

use common::*;
use throng_sim::Simulation;

/// A wall across the way of agents on both sides, each heading for the other side, and a
/// spawner that fills a region the wall cuts through.
const WALL: &str = r#"
[simulation]
time_step = 0.1
max_steps = 200
stop = "max_steps"

[defaults]
radius = 0.4
pref_speed = 1.3
max_speed = 1.6

[[obstacles]]
vertices = [[5.0, -40.0], [5.0, 40.0]]

[[groups]]
kind = "grid"
origin = [0.0, -2.0]
rows = 3
columns = 3
spacing = 1.2
goal_offset = [10.0, 0.0]

[[groups]]
kind = "grid"
origin = [8.0, -2.0]
rows = 3
columns = 3
spacing = 1.2
goal_offset = [-10.0, 0.0]

[[spawners]]
region = { rect = { min = [3.0, 10.0], max = [7.0, 14.0] } }
rate = 20.0
count = 8
goal = [5.0, 30.0]
"#;

#[test]
fn a_two_vertex_wall_loads_and_no_agent_crosses_it() {
    let scene = toml(WALL);
    assert_eq!(scene.obstacles.len(), 1);
    assert_eq!(scene.obstacles[0].vertices.len(), 2);
    let mut sim = Simulation::new(&scene).unwrap();
    let side = |x: f32| x < 5.0;
    let start: Vec<bool> = sim.world().positions().iter().map(|p| side(p.x)).collect();
    assert_eq!(start.len(), 18);
    let mut spawned_sides: Vec<Option<bool>> = Vec::new();
    let mut nearest = f32::INFINITY;
    while sim.step().unwrap().is_none() {
        let world = sim.world();
        for (k, (p, r)) in world.positions().iter().zip(world.radii()).enumerate() {
            // Columns keep their order here: nothing is removed.
            if k < start.len() {
                assert_eq!(
                    side(p.x),
                    start[k],
                    "agent {k} crossed the wall, now at {p}"
                );
            } else {
                let s = spawned_sides.get(k - start.len()).copied().flatten();
                match s {
                    Some(s) => assert_eq!(side(p.x), s, "spawned agent {k} crossed, at {p}"),
                    None => spawned_sides.push(Some(side(p.x))),
                }
            }
            if p.y.abs() < 40.0 {
                nearest = nearest.min((p.x - 5.0).abs() - r);
            }
        }
    }
    assert_eq!(spawned_sides.len(), 8, "every spawned agent was placed");
    // They pressed against the wall (so it was in their way), but stayed off it.
    assert!(
        nearest > -1e-2,
        "an agent reached {} m into the wall",
        -nearest
    );
    assert!(nearest < 0.3, "no agent came near the wall ({nearest} m)");
    let summary = sim.summary().unwrap();
    assert_eq!(summary.agents_inside_obstacle, 0);
}

#[test]
fn an_agent_starting_across_a_wall_is_refused() {
    let text = WALL.replace("origin = [0.0, -2.0]", "origin = [4.0, -2.0]");
    let err = throng_scene::parse_str(
        &text,
        throng_scene::Format::Toml,
        std::path::Path::new("wall.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("overlaps obstacles[0]"), "{err}");
}
