//! Obstacles wider than f32's range (finite vertices near 3e38) once made `validate`, `run`
//! and `bench` spin for ever; in every format they are now refused at once, with exit 2,
//! as lying outside the world.

mod common;

use common::*;
use predicates::prelude::*;
use std::time::Duration;

const XML_HEAD: &str = r#"<SteerBenchTestCase xmlns="http://www.magix.ucla.edu/steerbench">
  <header> <version>1.0</version> <name>huge</name> </header>
"#;
const XML_AGENT: &str = r#"  <agent> <name>a</name> <initialConditions> <radius>0.5</radius>
    <position> <x>0</x> <y>0</y> <z>0</z> </position>
    <direction> <x>1</x> <y>0</y> <z>0</z> </direction> <speed>0</speed> </initialConditions>
    <goalSequence> <seekStaticTarget> <targetLocation> <x>5</x> <y>0</y> <z>0</z>
      </targetLocation> <desiredSpeed>1.3</desiredSpeed> </seekStaticTarget> </goalSequence>
  </agent>
</SteerBenchTestCase>
"#;

#[test]
fn obstacles_wider_than_f32_are_refused_at_once_in_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let files = [
        (
            "huge.toml",
            "[[obstacles]]\nvertices = [[-3e38, 1e30], [3e38, 1e30], [3e38, 3e38], [-3e38, 3e38]]\n\
             [[agents]]\nposition = [0, 0]\ngoal = [1, 0]\n"
                .to_owned(),
        ),
        (
            "huge.json",
            r#"{"obstacles": [{"vertices": [[-3e38, 1e30], [3e38, 1e30], [3e38, 3e38], [-3e38, 3e38]]}],
                "agents": [{"position": [0, 0], "goal": [1, 0]}]}"#
                .to_owned(),
        ),
        (
            "circle.xml",
            format!(
                "{XML_HEAD}  <circleObstacle> <radius>2e38</radius> <height>1</height>\n\
                 <position> <x>0</x> <y>0</y> <z>1e30</z> </position> </circleObstacle>\n{XML_AGENT}"
            ),
        ),
        (
            "box.xml",
            format!(
                "{XML_HEAD}  <obstacle> <xmin>-3e38</xmin> <xmax>3e38</xmax> <ymin>0</ymin>\n\
                 <ymax>1</ymax> <zmin>1e30</zmin> <zmax>3e38</zmax> </obstacle>\n{XML_AGENT}"
            ),
        ),
    ];
    for (name, text) in &files {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        for command in [
            &["validate"][..],
            &["run", "--out", "out"],
            &["bench", "--scene"],
        ] {
            throng(dir.path())
                .args(command)
                .arg(&path)
                .timeout(Duration::from_secs(20))
                .assert()
                .code(2)
                .stderr(predicate::str::contains("1e7").or(predicate::str::contains("10⁷")));
        }
    }
}
