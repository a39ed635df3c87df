//! Shared helpers of the integration tests: RVO2 reference data and its example scenes.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::PathBuf;
use throng::core::{abs_sq, scale};
use throng::core::{glam::Vec2, AgentHandle, AgentParams, ObstacleKind, StepParams, World};

/// One recorded agent state: position and velocity.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    pub position: Vec2,
    pub velocity: Vec2,
}

/// Recorded RVO2 states: step → samples by agent id.
pub struct Reference {
    pub steps: BTreeMap<u64, Vec<Sample>>,
    pub facts: String,
}

pub fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/rvo2")
}

/// Reads `tests/data/rvo2/<name>.csv` (made by `tools/rvo2_reference/generate.py`).
pub fn reference(name: &str) -> Reference {
    let dir = data_dir();
    let text = std::fs::read_to_string(dir.join(format!("{name}.csv"))).unwrap();
    let mut steps: BTreeMap<u64, Vec<Sample>> = BTreeMap::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let step: u64 = f[0].parse().unwrap();
        let id: usize = f[1].parse().unwrap();
        let v: Vec<f32> = f[2..6].iter().map(|x| x.parse::<f32>().unwrap()).collect();
        let row = steps.entry(step).or_default();
        assert_eq!(row.len(), id, "ids in order");
        row.push(Sample {
            position: Vec2::new(v[0], v[1]),
            velocity: Vec2::new(v[2], v[3]),
        });
    }
    let facts = std::fs::read_to_string(dir.join(format!("{name}.json"))).unwrap();
    Reference { steps, facts }
}

/// A number from the reference's JSON facts.
pub fn fact(r: &Reference, key: &str) -> Option<f64> {
    let at = r.facts.find(&format!("\"{key}\""))?;
    let rest = &r.facts[at..];
    let value = rest
        .split(':')
        .nth(1)?
        .split([',', '\n', '}'])
        .next()?
        .trim();
    value.parse().ok()
}

/// RVO2's examples' preferred velocity, in f32 with RVO2's operations: towards the goal,
/// normalised when farther than 1.
pub fn rvo2_pref_velocity(position: Vec2, goal: Vec2) -> Vec2 {
    let g = goal - position;
    if abs_sq(g) > 1.0 {
        throng::core::normalize(g)
    } else {
        g
    }
}

/// A scene built from recorded initial positions, with goals and handles by agent id.
pub struct Scene {
    pub world: World,
    pub agents: Vec<AgentHandle>,
    pub goals: Vec<Vec2>,
}

impl Scene {
    pub fn set_pref_velocities(&mut self) {
        for (h, g) in self.agents.iter().zip(&self.goals) {
            let p = self.world.position(*h).unwrap();
            self.world
                .set_pref_velocity(*h, rvo2_pref_velocity(p, *g))
                .unwrap();
        }
    }

    pub fn all_within(&self, radius: f32) -> bool {
        self.agents
            .iter()
            .zip(&self.goals)
            .all(|(h, g)| abs_sq(self.world.position(*h).unwrap() - *g) <= radius * radius)
    }

    pub fn positions(&self) -> Vec<Vec2> {
        self.agents
            .iter()
            .map(|h| self.world.position(*h).unwrap())
            .collect()
    }
}

/// RVO2's Circle example from the recorded initial positions.
pub fn circle_scene(initial: &[Sample]) -> Scene {
    let mut world = World::new(StepParams::rvo2(0.25)).unwrap();
    world.set_agent_defaults(AgentParams::RVO2_CIRCLE).unwrap();
    let agents: Vec<_> = initial
        .iter()
        .map(|s| world.add_agent(s.position).unwrap())
        .collect();
    let goals = initial.iter().map(|s| scale(-1.0, s.position)).collect();
    Scene {
        world,
        agents,
        goals,
    }
}

pub fn blocks_obstacles() -> Vec<Vec<Vec2>> {
    let v = |x: f32, y: f32| Vec2::new(x, y);
    vec![
        vec![
            v(-10.0, 40.0),
            v(-40.0, 40.0),
            v(-40.0, 10.0),
            v(-10.0, 10.0),
        ],
        vec![v(10.0, 40.0), v(10.0, 10.0), v(40.0, 10.0), v(40.0, 40.0)],
        vec![
            v(10.0, -40.0),
            v(40.0, -40.0),
            v(40.0, -10.0),
            v(10.0, -10.0),
        ],
        vec![
            v(-10.0, -40.0),
            v(-10.0, -10.0),
            v(-40.0, -10.0),
            v(-40.0, -40.0),
        ],
    ]
}

/// RVO2's Blocks example (without its random perturbation) from recorded initial positions.
pub fn blocks_scene(initial: &[Sample]) -> Scene {
    let mut world = World::new(StepParams::rvo2(0.25)).unwrap();
    world.set_agent_defaults(AgentParams::RVO2_BLOCKS).unwrap();
    for o in blocks_obstacles() {
        world.add_obstacle(&o, ObstacleKind::Solid).unwrap();
    }
    let agents: Vec<_> = initial
        .iter()
        .map(|s| world.add_agent(s.position).unwrap())
        .collect();
    let goals = initial
        .iter()
        .map(|s| {
            Vec2::new(
                -75.0f32.copysign(s.position.x),
                -75.0f32.copysign(s.position.y),
            )
        })
        .collect();
    Scene {
        world,
        agents,
        goals,
    }
}
