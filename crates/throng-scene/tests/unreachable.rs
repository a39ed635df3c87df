//! Goals and spawner regions that can never be reached (wholly inside a solid, or outside
//! the enclosing boundary) are refused where the file writes them, naming the obstacle; a
//! region that an edge cuts is partly free and accepted.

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

fn loads(entries: &str) {
    let text = format!("{WORLD}{entries}");
    parse_str(&text, Format::Toml, Path::new("goals.toml")).unwrap_or_else(|e| panic!("{e}"));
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
