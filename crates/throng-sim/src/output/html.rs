//! `viewer.html` (`--html`): the run in a self-contained page (see `throng-view`), with
//! `view.json` beside it: the page's header (scene geometry, every agent's radius, group,
//! goals and arrival, the summary), from which `throng view DIR` writes the page again out of
//! `view.json` and `trajectories.csv`.

use super::{FrameAgent, FrameSink, RunOutcome};
use std::collections::BTreeMap;
use std::io::{self, BufRead};
use std::path::{Path, PathBuf};
use throng_core::{ObstacleKind, World};
use throng_nav::{Goal, OnArrival};
use throng_scene::{Release, Scene};
use throng_view::{
    AgentInfo, Budget, Frame, GoalInfo, Header, Polygon, PolygonKind, Recording, Region, SpawnInfo,
};

/// Collects the recorded frames of a run for its page.
#[derive(Debug)]
pub struct HtmlSink {
    recording: Recording,
    /// By agent id: its index in the frames, in order of first appearance.
    index: Vec<Option<u32>>,
    /// Agent ids in index order.
    order: Vec<u32>,
}

impl HtmlSink {
    /// An empty sink whose memory stays near twice the default budget.
    pub fn new() -> Self {
        HtmlSink {
            recording: Recording::new(&Budget::DEFAULT),
            index: Vec::new(),
            order: Vec::new(),
        }
    }

    fn index_of(&mut self, id: u32) -> usize {
        let slot = id as usize;
        if self.index.len() <= slot {
            self.index.resize(slot + 1, None);
        }
        let next = self.order.len() as u32;
        let i = *self.index[slot].get_or_insert(next);
        if i == next {
            self.order.push(id);
        }
        i as usize
    }

    /// Writes `viewer.html` and `view.json` into `dir`; returns their paths.
    pub fn commit(
        mut self,
        dir: &Path,
        scene: &Scene,
        world: &World,
        outcome: &RunOutcome<'_>,
    ) -> io::Result<Vec<PathBuf>> {
        // Agents never seen in a recorded frame still count in the page's plots.
        for a in outcome.agents {
            self.index_of(a.id);
        }
        let header = header(scene, world, outcome, &self.order);
        let json = serde_json::to_vec(&header).map_err(io::Error::other)?;
        let view = crate::atomic::write_atomic(&dir.join("view.json"), &json)?;
        let page = write_page(dir, &header, &self.recording, &Budget::DEFAULT)?;
        Ok(vec![page, view])
    }
}

impl Default for HtmlSink {
    fn default() -> Self {
        Self::new()
    }
}

impl FrameSink for HtmlSink {
    fn frame(&mut self, step: u64, agents: &[FrameAgent]) -> io::Result<()> {
        let nan = [f32::NAN; 2];
        let mut positions = vec![nan; self.order.len()];
        let mut velocities = vec![nan; self.order.len()];
        for a in agents {
            let i = self.index_of(a.id);
            if positions.len() <= i {
                positions.resize(i + 1, nan);
                velocities.resize(i + 1, nan);
            }
            positions[i] = a.position.to_array();
            velocities[i] = a.velocity.to_array();
        }
        self.recording.push(Frame {
            step,
            positions,
            velocities: Some(velocities),
            robots: Vec::new(),
        });
        Ok(())
    }
}

/// Writes `dir/viewer.html` atomically.
pub fn write_page(
    dir: &Path,
    header: &Header,
    recording: &Recording,
    budget: &Budget,
) -> io::Result<PathBuf> {
    let mut file = crate::atomic::AtomicFile::create(&dir.join("viewer.html"))?;
    throng_view::write_html(&mut file, header, recording, budget)?;
    file.commit()
}

fn region(goal: &Goal) -> Region {
    match *goal {
        Goal::Point(p) => Region::Point(p.to_array()),
        Goal::Circle { center, radius } => Region::Circle {
            center: center.to_array(),
            radius,
        },
        Goal::Rect { min, max } => Region::Rect {
            min: min.to_array(),
            max: max.to_array(),
        },
    }
}

/// The scene's goals, each once (compared bit for bit), with whether agents leave there.
#[derive(Default)]
struct Goals {
    list: Vec<GoalInfo>,
    index: BTreeMap<Vec<u32>, u32>,
}

impl Goals {
    fn add(&mut self, goal: &Goal, exit: bool) -> u32 {
        let key: Vec<u32> = match region(goal) {
            Region::Point(p) => vec![0, p[0].to_bits(), p[1].to_bits()],
            Region::Circle { center, radius } => {
                vec![
                    1,
                    center[0].to_bits(),
                    center[1].to_bits(),
                    radius.to_bits(),
                ]
            }
            Region::Rect { min, max } => vec![
                2,
                min[0].to_bits(),
                min[1].to_bits(),
                max[0].to_bits(),
                max[1].to_bits(),
            ],
        };
        let next = self.list.len() as u32;
        let k = *self.index.entry(key).or_insert(next);
        if k == next {
            self.list.push(GoalInfo {
                region: region(goal),
                exit,
            });
        }
        self.list[k as usize].exit |= exit;
        k
    }

    fn plan(&mut self, goals: &[Goal], on_arrival: OnArrival) -> Vec<u32> {
        let last = goals.len().saturating_sub(1);
        goals
            .iter()
            .enumerate()
            .map(|(k, g)| self.add(g, k == last && on_arrival == OnArrival::Remove))
            .collect()
    }
}

/// The page's header of a finished run; `order` lists agent ids in frame order.
pub fn header(scene: &Scene, world: &World, outcome: &RunOutcome<'_>, order: &[u32]) -> Header {
    let mut groups = vec!["agents".to_owned()];
    // A generator's kind names its group, numbered when the scene has several of a kind.
    let kinds = |kind: &str| scene.groups.iter().filter(|g| g.kind == kind).count();
    groups.extend(scene.groups.iter().enumerate().map(|(k, g)| {
        if kinds(&g.kind) > 1 {
            format!("{} {}", g.kind, k + 1)
        } else {
            g.kind.clone()
        }
    }));
    let first_spawner_group = groups.len() as u32;
    groups.extend((0..scene.spawners.len()).map(|k| format!("spawner {}", k + 1)));
    let mut goals = Goals::default();
    let records: BTreeMap<u32, _> = outcome.agents.iter().map(|a| (a.id, a)).collect();
    let agents = order
        .iter()
        .filter_map(|id| records.get(id))
        .map(|a| {
            let mut info = AgentInfo::new(a.id, a.radius);
            info.spawn_step = a.spawn_step;
            info.arrival_step = a.arrival_step;
            info.removed_step = a.removed_step;
            let spawner = || {
                scene
                    .spawners
                    .iter()
                    .position(|s| s.params.radius == a.radius && s.plan.goals == a.goals)
            };
            let plan = if let Some(spec) = scene
                .agents
                .get(a.id as usize)
                .filter(|_| a.spawn_step == 0)
            {
                info.group = scene
                    .groups
                    .iter()
                    .position(|g| g.ids.contains(&a.id))
                    .map_or(0, |k| k as u32 + 1);
                Some(&spec.plan)
            } else if let Some(s) = spawner() {
                info.group = first_spawner_group + s as u32;
                Some(&scene.spawners[s].plan)
            } else {
                None
            };
            let on_arrival = plan.map_or(OnArrival::Stop, |p| p.on_arrival);
            info.goals = goals.plan(&a.goals, on_arrival);
            if let Some(p) = plan {
                info.pref_speed = p.pref_speed;
                info.goal_radius = p.goal_radius;
            }
            info
        })
        .collect();
    let obstacles = super::obstacle_polygons(world)
        .into_iter()
        .map(|(kind, vertices)| Polygon {
            kind: match kind {
                ObstacleKind::Solid => PolygonKind::Solid,
                ObstacleKind::Boundary => PolygonKind::Boundary,
            },
            vertices: vertices.iter().map(|v| v.to_array()).collect(),
        })
        .collect();
    let spawns = scene
        .spawners
        .iter()
        .map(|s| SpawnInfo {
            region: region(&s.region),
            // A relay releases each agent once the previous one arrived: it has no rate.
            rate: match s.release {
                Release::Rate(rate) => rate,
                Release::Relay => 0.0,
            },
            count: s.count,
            start_time: s.start_time,
        })
        .collect();
    Header {
        scene: scene.name.clone(),
        time_step: scene.simulation.time_step,
        record_interval: outcome.summary.record_every,
        agents,
        groups,
        obstacles,
        goals: goals.list,
        spawns,
        robots: Vec::new(),
        // As summary.json reads (f32 fields in their shortest form, not widened to f64).
        summary: serde_json::from_str(&outcome.summary.to_json()).unwrap_or_default(),
    }
}

/// Reads `dir/trajectories.csv` into frames for the agents of `header` (rows of other ids are
/// ignored), thinned to stay within `budget` as they are read, and ending with the run's last
/// step (`summary.steps`) even when no agent was left in it.
pub fn read_trajectories(
    dir: &Path,
    header: &Header,
    budget: &Budget,
) -> Result<Recording, String> {
    let path = dir.join("trajectories.csv");
    let file =
        std::fs::File::open(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let index: BTreeMap<u32, usize> = header
        .agents
        .iter()
        .enumerate()
        .map(|(i, a)| (a.id, i))
        .collect();
    let mut recording = Recording::new(budget);
    let mut frame: Option<Frame> = None;
    let bad = |line: usize, what: &str| format!("{}:{line}: {what}", path.display());
    for (n, line) in io::BufReader::new(file).lines().enumerate() {
        let line = line.map_err(|e| bad(n + 1, &e.to_string()))?;
        if n == 0 {
            if line.trim() != super::csv::HEADER {
                return Err(bad(
                    1,
                    &format!("expected the header {}", super::csv::HEADER),
                ));
            }
            continue;
        }
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split(',').collect();
        let (Some(step), Some(id), Some(x), Some(y), Some(vx), Some(vy)) = (
            cells.first().and_then(|s| s.parse::<u64>().ok()),
            cells.get(1).and_then(|s| s.parse::<u32>().ok()),
            cells.get(2).and_then(|s| s.parse::<f32>().ok()),
            cells.get(3).and_then(|s| s.parse::<f32>().ok()),
            cells.get(4).and_then(|s| s.parse::<f32>().ok()),
            cells.get(5).and_then(|s| s.parse::<f32>().ok()),
        ) else {
            return Err(bad(n + 1, "expected step,id,x,y,vx,vy"));
        };
        if frame.as_ref().is_some_and(|f| f.step != step) {
            if let Some(done) = frame.take() {
                if step < done.step {
                    return Err(bad(n + 1, "steps must not decrease"));
                }
                recording.push(done);
            }
        }
        let f = frame.get_or_insert_with(|| Frame {
            step,
            positions: vec![[f32::NAN; 2]; header.agents.len()],
            velocities: Some(vec![[f32::NAN; 2]; header.agents.len()]),
            robots: Vec::new(),
        });
        if let Some(&i) = index.get(&id) {
            f.positions[i] = [x, y];
            if let Some(v) = &mut f.velocities {
                v[i] = [vx, vy];
            }
        }
    }
    let last_csv_step = frame.as_ref().map(|f| f.step);
    if let Some(done) = frame {
        recording.push(done);
    }
    // The last state is always recorded; with nobody left in it, it has no row in the CSV.
    if let Some(last) = header.summary["steps"].as_u64() {
        if last_csv_step.is_none_or(|s| s < last) {
            recording.push(Frame {
                step: last,
                positions: Vec::new(),
                velocities: Some(Vec::new()),
                robots: Vec::new(),
            });
        }
    }
    Ok(recording)
}
