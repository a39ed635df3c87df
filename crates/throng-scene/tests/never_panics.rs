//! Bad input never panics: every truncation of a scene using every feature of each format,
//! and every single-character corruption of it, is either loaded or refused with an error
//! naming the file.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use throng_scene::{parse_str, Format};

const TOML: &str = r#"# Every table, with few agents so that thousands of variants parse quickly.
[simulation]
time_step = 0.1
seed = 2
[defaults]
radius = 0.3
navigation = "direct"
[[agents]]
position = [0.0, 0.0]
goals = [[5, 0], { circle = { center = [5, 5], radius = 1 } }]
[[groups]]
kind = "circle"
center = [30, 0]
radius = 5
count = 4
[[groups]]
kind = "grid"
origin = [-30, 0]
columns = 2
rows = 2
spacing = 1
jitter = 0.1
mirror_goal = true
center = [0, 0]
[[groups]]
kind = "random"
min = [0, 20]
max = [5, 25]
count = 3
goal_offset = [0, 5]
[[obstacles]]
kind = "boundary"
vertices = [[-50, -50], [-50, 50], [50, 50], [50, -50]]
[[spawners]]
region = { rect = { min = [-5, -40], max = [5, -35] } }
rate = 1
count = 3
goal = [0, 40]
"#;

const JSON: &str = r#"{
  "simulation": { "time_step": 0.1, "seed": 3 },
  "defaults": { "radius": 0.3, "pref_speed": 1.3 },
  "agents": [ { "position": [0, 0], "goals": [[5, 0], { "rect": { "min": [6, -1], "max": [8, 1] } }] } ],
  "groups": [ { "kind": "random", "min": [-20, -20], "max": [-10, -10], "count": 5, "goal": [0, 30] } ],
  "obstacles": [ { "vertices": [[2, 2], [4, 2], [3, 4]] } ]
}"#;

const XML: &str = r#"<!-- comment -->
<?xml version="1.0"?>
<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header><version>1.0</version><name>x</name>
    <worldBounds><xmin>-9</xmin><xmax>9</xmax><ymin>0</ymin><ymax>0</ymax><zmin>-9</zmin><zmax>9</zmax></worldBounds>
  </header>
  <obstacle><xmin>1</xmin><xmax>2</xmax><ymin>0</ymin><ymax>1</ymax><zmin>1</zmin><zmax>2</zmax></obstacle>
  <obstacleRegion><numObstacles>3</numObstacles><obstacleSize>1</obstacleSize><obstacleHeight>1</obstacleHeight>
    <regionBounds><xmin>-8</xmin><xmax>-2</xmax><ymin>0</ymin><ymax>0</ymax><zmin>-8</zmin><zmax>-2</zmax></regionBounds></obstacleRegion>
  <agentRegion><numAgents>4</numAgents>
    <regionBounds><xmin>3</xmin><xmax>8</xmax><ymin>0</ymin><ymax>0</ymax><zmin>3</zmin><zmax>8</zmax></regionBounds>
    <initialConditions><direction><random>true</random></direction><radius>0.5</radius><speed>0</speed></initialConditions>
    <goalSequence><seekStaticTarget><targetLocation><random>true</random></targetLocation>
      <desiredSpeed>1.3</desiredSpeed><timeDuration>9</timeDuration></seekStaticTarget></goalSequence>
  </agentRegion>
</SteerBenchTestCase>"#;

fn exercise(name: &str, text: &str, format: Format) -> usize {
    let origin = Path::new(name);
    if let Err(e) = parse_str(text, format, origin) {
        panic!("the uncorrupted scene must load: {e}");
    }
    let try_one = |candidate: &str| {
        let result = catch_unwind(AssertUnwindSafe(|| parse_str(candidate, format, origin)));
        match result {
            Err(_) => panic!("{name}: panicked on input:\n{candidate}"),
            Ok(Err(e)) => assert!(e.to_string().starts_with(name), "{e}"),
            Ok(Ok(_)) => {}
        }
    };
    let mut runs = 0;
    let cuts: Vec<usize> = (0..=text.len())
        .filter(|&i| text.is_char_boundary(i))
        .collect();
    for &cut in &cuts {
        try_one(&text[..cut]);
        runs += 1;
    }
    for &at in &cuts[..cuts.len() - 1] {
        let next = cuts
            .iter()
            .find(|&&c| c > at)
            .copied()
            .unwrap_or(text.len());
        for replacement in ["", "[", "\"", "-", "9e9", "x", "\n", "}", "<", "="] {
            let candidate = format!("{}{replacement}{}", &text[..at], &text[next..]);
            try_one(&candidate);
            runs += 1;
        }
    }
    runs
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
fn corrupted_scenes_never_panic() {
    let mut runs = 0;
    runs += exercise("scene.toml", TOML, Format::Toml);
    runs += exercise("scene.json", JSON, Format::Json);
    runs += exercise("case.xml", XML, Format::SteerSuiteXml);
    assert!(runs > 10_000, "{runs}");
}
