//! Goals and spawner regions that can never be reached (wholly inside a solid, or outside
//! the enclosing boundary) are refused where the file writes them, naming the obstacle; a
//! region that an edge cuts is partly free and accepted. Goals in free space that no way
//! wide enough for the agents leads to are warned of, and goals that one does are not.

use std::path::Path;
use throng_scene::{parse_str, Format};

const WORLD: &str = r#"
[defaults]
radius = 0.3
[[obstacles]]
vertices = [[10, -2], [14, -2], [14, 2], [10, 2]]
[[obstacles]]
kind = "boundary"
vertices = [[-20, -20], [-20, 20], [20, 20], [20, -20]]
"#;

fn refused(entries: &str) -> String {
    let text = format!("{WORLD}{entries}");
    parse_str(&text, Format::Toml, Path::new("goals.toml"))
        .expect_err("refused")
        .to_string()
}

fn loads(entries: &str) -> Vec<String> {
    let text = format!("{WORLD}{entries}");
    parse_str(&text, Format::Toml, Path::new("goals.toml"))
        .unwrap_or_else(|e| panic!("{e}"))
        .warnings
}

#[test]
fn a_point_goal_inside_a_solid_or_outside_the_boundary_is_refused() {
    let entry = "[[agents]]\nposition = [0, 0]\ngoal = [12, 0]\n";
    let m = refused(entry);
    let line = format!("{WORLD}{entry}")
        .lines()
        .position(|l| l.starts_with("goal"))
        .unwrap()
        + 1;
    assert!(m.contains(&format!("goals.toml:{line}:")), "{m}");
    assert!(m.contains("agents[0].goal"), "{m}");
    assert!(m.contains("inside the solid obstacles[0]"), "{m}");
    let m = refused("[[agents]]\nposition = [0, 0]\ngoals = [[5, 5], [30, 0]]\n");
    assert!(m.contains("agents[0].goals[1]"), "{m}");
    assert!(
        m.contains("outside the enclosing boundary obstacles[1]"),
        "{m}"
    );
    // Generated goals: the key that made them.
    let m = refused(
        "[[groups]]\nkind = \"grid\"\norigin = [0, 0]\ncolumns = 2\nrows = 1\nspacing = 1\n\
         goal_offset = [12, 0]\n",
    );
    assert!(m.contains("groups[0].goal_offset"), "{m}");
    assert!(m.contains("agent 0's goal (12, 0)"), "{m}");
}

#[test]
fn a_region_wholly_blocked_is_refused_and_one_cut_by_an_edge_is_not() {
    let m = refused(
        "[[agents]]\nposition = [0, 0]\ngoal = { circle = { center = [12, 0], radius = 1 } }\n",
    );
    assert!(m.contains("agents[0].goal"), "{m}");
    assert!(m.contains("circle of radius 1 m"), "{m}");
    loads("[[agents]]\nposition = [0, 0]\ngoal = { circle = { center = [12, 0], radius = 3 } }\n");
    let m = refused(
        "[[spawners]]\nregion = { rect = { min = [11, -1], max = [13, 1] } }\ncount = 3\n\
         rate = 1\ngoal = [0, 0]\n",
    );
    assert!(m.contains("spawners[0].region"), "{m}");
    assert!(m.contains("can never release an agent"), "{m}");
    let m = refused(
        "[[spawners]]\nregion = { rect = { min = [-1, -1], max = [1, 1] } }\ncount = 3\n\
         rate = 1\ngoal = [12, 1]\n",
    );
    assert!(m.contains("spawners[0].goal"), "{m}");
    loads(
        "[[spawners]]\nregion = { rect = { min = [-1, -1], max = [1, 1] } }\ncount = 3\n\
         rate = 1\ngoal = [5, 5]\n",
    );
}

/// A room of 20 m by 20 m split by a wall at x = 5 with a door of `door` m round y = 0,
/// and a closed pocket (a square of thin walls round (-10, 10)).
fn split_room(door: f32, entries: &str) -> Result<Vec<String>, String> {
    let (lo, hi) = (-door / 2.0, door / 2.0);
    let text = format!(
        r#"
[simulation]
allow_overlap = true
[defaults]
radius = 0.4
goal_radius = 0.2
[[obstacles]]
kind = "boundary"
vertices = [[-15, -15], [-15, 15], [15, 15], [15, -15]]
[[obstacles]]
vertices = [[4.9, -15], [5.1, -15], [5.1, {lo}], [4.9, {lo}]]
[[obstacles]]
vertices = [[4.9, {hi}], [5.1, {hi}], [5.1, 15], [4.9, 15]]
[[obstacles]]
vertices = [[-12, 8], [-8, 8]]
[[obstacles]]
vertices = [[-8, 8], [-8, 12]]
[[obstacles]]
vertices = [[-8, 12], [-12, 12]]
[[obstacles]]
vertices = [[-12, 12], [-12, 8]]
{entries}"#
    );
    parse_str(&text, Format::Toml, Path::new("room.toml"))
        .map(|s| s.warnings)
        .map_err(|e| e.to_string())
}

#[test]
fn a_goal_walled_off_from_the_start_is_warned_of() {
    let w = split_room(
        2.0,
        "[[agents]]\nposition = [0, 0]\ngoals = [[10, 0], [-10, 10]]\n",
    )
    .unwrap();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("agents[0].goals[1]: agent 0 can never reach its goal (-10, 10)"),
        "{w:?}"
    );
    assert!(w[0].contains("from where it starts"), "{w:?}");
    assert!(w[0].contains("radius 0.4 m"), "{w:?}");
    // The agent that starts inside the pocket can reach its goal there, and nothing else.
    let w = split_room(
        2.0,
        "[[agents]]\nposition = [-10, 10]\ngoals = [[-9, 9], [0, 0]]\n",
    )
    .unwrap();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with("agents[0].goals[1]"), "{w:?}");
}

#[test]
fn a_door_narrower_than_the_agents_is_warned_of_and_a_wide_one_is_not() {
    let crowd = "[[groups]]\nkind = \"grid\"\norigin = [-4, -4]\ncolumns = 5\nrows = 5\n\
                 spacing = 2\ngoal = { rect = { min = [10, -2], max = [12, 2] } }\n";
    // 0.5 m of door for agents 0.8 m wide.
    let w = split_room(0.5, crowd).unwrap();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with(
            "groups[0].goal: 25 agents (agent 0 and 24 more) can never reach their goal, \
             the rectangle from (10, -2) to (12, 2): no way"
        ),
        "{w:?}"
    );
    // 0.9 m of door is enough.
    assert_eq!(split_room(0.9, crowd).unwrap(), Vec::<String>::new());
    // A spawner behind the narrow door: its agents are counted.
    let spawner = "[[spawners]]\nregion = { circle = { center = [0, 0], radius = 2 } }\n\
                   count = 7\nrate = 1\ngoal = [12, 0]\n";
    let w = split_room(0.5, spawner).unwrap();
    assert!(
        w[0].starts_with(
            "spawners[0].goal: the spawner's 7 agents can never reach their goal (12, 0)"
        ),
        "{w:?}"
    );
    assert_eq!(split_room(0.9, spawner).unwrap(), Vec::<String>::new());
}

#[test]
fn a_way_round_the_outside_of_every_obstacle_counts() {
    // A wall longer than the box round start and goal: the way round its end is outside it.
    let w = loads(
        "[[obstacles]]\nvertices = [[-5, -18], [-5, 18]]\n\
         [[agents]]\nposition = [-7, 0]\ngoal = [-3, 0]\n",
    );
    assert_eq!(w, Vec::<String>::new());
}

#[test]
fn a_steersuite_goal_walled_off_is_warned_of_too() {
    // A target inside a closed ring of four wall boxes, and one outside it.
    let wall = |x0: f32, x1: f32, z0: f32, z1: f32| {
        format!(
            "<obstacle> <xmin>{x0}</xmin> <xmax>{x1}</xmax> <ymin>0</ymin> <ymax>1</ymax> \
             <zmin>{z0}</zmin> <zmax>{z1}</zmax> </obstacle>\n"
        )
    };
    let agent = |name: &str, x: f32, z: f32| {
        format!(
            "<agent> <name>{name}</name> <initialConditions> <radius>0.5</radius> \
             <position> <x>-8</x> <y>0</y> <z>0</z> </position> \
             <direction> <x>1</x> <y>0</y> <z>0</z> </direction> <speed>0</speed> \
             </initialConditions> <goalSequence> <seekStaticTarget> <targetLocation> \
             <x>{x}</x> <y>0</y> <z>{z}</z> </targetLocation> <desiredSpeed>1.3</desiredSpeed> \
             <timeDuration>1000</timeDuration> </seekStaticTarget> </goalSequence> </agent>\n"
        )
    };
    let mut text = String::from(
        r#"<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header> <version>1.0</version> <name>pocket</name>
    <worldBounds> <xmin>-20</xmin> <xmax>20</xmax> <ymin>0</ymin> <ymax>0</ymax>
      <zmin>-20</zmin> <zmax>20</zmax> </worldBounds> </header>
"#,
    );
    text += &wall(3.0, 9.0, 3.0, 3.5);
    text += &wall(3.0, 9.0, 8.5, 9.0);
    text += &wall(3.0, 3.5, 3.0, 9.0);
    text += &wall(8.5, 9.0, 3.0, 9.0);
    text += &agent("in", 6.0, 6.0);
    text += &agent("out", 12.0, 6.0);
    text += "</SteerBenchTestCase>\n";
    let scene = parse_str(&text, Format::SteerSuiteXml, Path::new("pocket.xml")).unwrap();
    let stranded: Vec<&String> = scene
        .warnings
        .iter()
        .filter(|w| w.contains("can never reach"))
        .collect();
    assert_eq!(stranded.len(), 1, "{:?}", scene.warnings);
    assert!(
        stranded[0].starts_with("agent 0, goal 1: agent 0 can never reach its goal"),
        "{stranded:?}"
    );
}
