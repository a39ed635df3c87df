//! The run loop: a scene's world, stepped until it stops, measured and recorded.
//!
//! Each iteration handles one state `s` (state 0 is the initial one) in this order:
//!
//! 1. **spawn**: spawners release the agents due at time `s · time_step`
//!    (see [`crate::spawn`]);
//! 2. **navigate**: [`Navigator::update`] records arrivals, advances goal sequences,
//!    removes agents that reached an exit, reports stalled agents and sets every preferred
//!    velocity;
//! 3. **measure**: separation, collisions and obstacle contact of state `s` (see
//!    [`crate::metrics`]);
//! 4. **record**: state `s` goes to the [`FrameSink`] if `s` is a multiple of
//!    `record_every`;
//! 5. **check**: every position and velocity of state `s` must be finite; the first agent
//!    (lowest id) with one that is not ends the run with [`RunError::NonFinite`], before
//!    anything of state `s` is recorded;
//! 6. **stop?**: with `stop = "all_arrived"`, when every agent that has a goal is at its final
//!    goal right now ([`Navigator::at_final_goal`]) and no spawner has agents left — the
//!    reason is [`StopReason::AllArrived`] if every agent has arrived, else
//!    [`StopReason::AllSettled`] (some never had a goal to reach); in any case when `s`
//!    reaches the step limit (`--steps N`, else the scene's `max_steps`). The last state is
//!    always recorded.
//! 7. **step**: [`World::step`] on the run's thread pool, `s += 1`, and every agent that has
//!    not arrived yet adds its movement to its walked distance.
//!
//! Everything but the world step runs on the calling thread in a fixed order, and the step
//! itself does not depend on the thread count, so a run's outputs are identical for any
//! `--threads`.

use crate::metrics::{self, SeparationTracker};
use crate::output::summary::{StopReason, Summary};
use crate::spawn::{self, SpawnerState};
use glam::Vec2;
use std::fmt;
use std::io;
use std::time::Instant;
use throng_core::{AgentError, AgentHandle, World};
use throng_nav::{Goal, NavEvents, Navigator};
use throng_scene::{Release, Scene, SceneError, Stop};

/// `x` as the decimal number it was written as: `0.1f32` becomes `0.1f64`, not
/// `0.10000000149011612` (for simulated times and frame rates that read as in the scene).
pub fn decimal_f64(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(x as f64)
}

/// How to run a scene.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Step limit replacing the scene's `max_steps` (`--steps N`).
    pub steps: Option<u64>,
    /// Threads for the world step (`--threads T`); `None` uses rayon's default (one per core).
    pub threads: Option<usize>,
    /// Record every K-th state (≥ 1), plus the last.
    pub record_every: u64,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            steps: None,
            threads: None,
            record_every: 1,
        }
    }
}

/// How far a run has come, told to its observer after every world step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunProgress {
    /// World steps taken so far.
    pub step: u64,
    /// The step limit of the run.
    pub limit: u64,
    /// Agents that have arrived at their final goal so far.
    pub arrived: usize,
    /// Agents that have taken part so far, spawned ones included.
    pub agents: usize,
    /// Sum over the steps taken of the number of agents stepped.
    pub agent_steps: u64,
    /// Wall-clock time spent in the world's step so far, s.
    pub step_seconds: f64,
}

/// One agent in a recorded frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameAgent {
    /// The agent's scene id.
    pub id: u32,
    /// Position, m.
    pub position: Vec2,
    /// Velocity, m/s.
    pub velocity: Vec2,
}

/// Receives the recorded states of a run, in step order, each sorted by agent id.
pub trait FrameSink {
    /// State `step` (0 = initial).
    fn frame(&mut self, step: u64, agents: &[FrameAgent]) -> io::Result<()>;
}

/// A sink that records nothing.
impl FrameSink for () {
    fn frame(&mut self, _step: u64, _agents: &[FrameAgent]) -> io::Result<()> {
        Ok(())
    }
}

/// What the runner knows about one agent, spawned or from the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct AgentRecord {
    /// Scene id (spawned agents continue after the largest scene id).
    pub id: u32,
    /// Where it started, m.
    pub start: Vec2,
    /// Its disc radius, m.
    pub radius: f32,
    /// Its goals in order.
    pub goals: Vec<Goal>,
    /// The state in which it entered (0 for scene agents).
    pub spawn_step: u64,
    /// The state in which it first reached its final goal.
    pub arrival_step: Option<u64>,
    /// The state in which it left through an exit.
    pub removed_step: Option<u64>,
    /// Distance walked until arrival (or until now), m.
    pub walked: f64,
    /// Whether its disc ever reached into an obstacle.
    pub was_inside_obstacle: bool,
    /// Whether the navigator ever reported it stalled.
    pub was_stalled: bool,
    last_position: Vec2,
}

impl AgentRecord {
    fn new(id: u32, start: Vec2, radius: f32, goals: Vec<Goal>, spawn_step: u64) -> Self {
        AgentRecord {
            id,
            start,
            radius,
            goals,
            spawn_step,
            arrival_step: None,
            removed_step: None,
            walked: 0.0,
            was_inside_obstacle: false,
            was_stalled: false,
            last_position: start,
        }
    }
}

/// Why a run could not go on.
#[derive(Debug)]
pub enum RunError {
    /// Writing an output failed.
    Io(io::Error),
    /// The thread pool could not be built.
    Threads(String),
    /// A spawner's agent was refused by the world.
    Spawn(AgentError),
    /// The world produced a position or velocity that is not a finite number.
    NonFinite {
        /// The agent's id (the lowest, if several).
        id: u32,
        /// The state in which it was found (0 = initial).
        step: u64,
        /// `"position"` or `"velocity"`.
        quantity: &'static str,
        /// The value, m or m/s.
        value: Vec2,
    },
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::Io(e) => write!(f, "writing outputs failed: {e}"),
            RunError::Threads(e) => write!(f, "cannot start the thread pool: {e}"),
            RunError::Spawn(e) => write!(f, "a spawner's agent was refused: {e}"),
            RunError::NonFinite {
                id,
                step,
                quantity,
                value,
            } => write!(
                f,
                "agent {id} has a {quantity} that is not a finite number, [{}, {}], at step \
                 {step}",
                value.x, value.y
            ),
        }
    }
}

impl std::error::Error for RunError {}

impl From<io::Error> for RunError {
    fn from(e: io::Error) -> Self {
        RunError::Io(e)
    }
}

/// The end of a run: the summary, and every agent's record (in order of appearance).
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// The numbers of `summary.json`.
    pub summary: Summary,
    /// Every agent that took part.
    pub agents: Vec<AgentRecord>,
}

/// Maps world handles to indices into the runner's agent records.
#[derive(Clone, Debug, Default)]
struct HandleIndex {
    /// By handle index: (generation, record index).
    slots: Vec<Option<(u32, u32)>>,
}

impl HandleIndex {
    fn insert(&mut self, handle: AgentHandle, record: usize) {
        let (index, generation) = handle.into_raw_parts();
        let index = index as usize;
        if self.slots.len() <= index {
            self.slots.resize(index + 1, None);
        }
        self.slots[index] = Some((generation, record as u32));
    }

    fn get(&self, handle: AgentHandle) -> Option<usize> {
        let (index, generation) = handle.into_raw_parts();
        match self.slots.get(index as usize) {
            Some(Some((g, r))) if *g == generation => Some(*r as usize),
            _ => None,
        }
    }

    fn remove(&mut self, handle: AgentHandle) {
        if self.get(handle).is_some() {
            self.slots[handle.into_raw_parts().0 as usize] = None;
        }
    }
}

/// A scene's world, ready to run.
pub struct Runner {
    scene: Scene,
    world: World,
    navigator: Navigator,
    index: HandleIndex,
    agents: Vec<AgentRecord>,
    spawners: Vec<SpawnerState>,
    next_id: u32,
    separation: SeparationTracker,
    /// The fastest any agent has moved over one step, m/s.
    fastest: f64,
}

impl fmt::Debug for Runner {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Runner")
            .field("scene", &self.scene.name)
            .field("agents", &self.world.len())
            .finish_non_exhaustive()
    }
}

impl Runner {
    /// Builds the scene's world (every check of the scene happens here or in
    /// [`throng_scene::load`]).
    pub fn new(scene: Scene) -> Result<Self, SceneError> {
        let (world, handles, navigator) = scene.build_world()?;
        let mut index = HandleIndex::default();
        let mut agents = Vec::with_capacity(handles.len());
        for (spec, &handle) in scene.agents.iter().zip(&handles) {
            index.insert(handle, agents.len());
            agents.push(AgentRecord::new(
                spec.id,
                spec.position,
                spec.params.radius,
                spec.plan.goals.clone(),
                0,
            ));
        }
        let next_id = scene.agents.iter().map(|a| a.id + 1).max().unwrap_or(0);
        let spawners = (0..scene.spawners.len())
            .map(|i| SpawnerState::new(i, scene.simulation.seed))
            .collect();
        Ok(Runner {
            scene,
            world,
            navigator,
            index,
            agents,
            spawners,
            next_id,
            separation: SeparationTracker::new(),
            fastest: 0.0,
        })
    }

    /// The scene being run.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The world in its current state.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Runs to the end, sending recorded states to `sink` and telling `observer` how far the
    /// run has come after every world step.
    pub fn run(
        &mut self,
        options: &RunOptions,
        sink: &mut dyn FrameSink,
        observer: &mut dyn FnMut(&RunProgress),
    ) -> Result<RunOutcome, RunError> {
        let mut builder = rayon::ThreadPoolBuilder::new();
        if let Some(t) = options.threads {
            builder = builder.num_threads(t);
        }
        let pool = builder
            .build()
            .map_err(|e| RunError::Threads(e.to_string()))?;
        let threads = pool.current_num_threads();
        let record_every = options.record_every.max(1);
        let (limit, limit_reason) = match options.steps {
            Some(n) => (n, StopReason::StepLimit),
            None => (self.scene.simulation.max_steps, StopReason::MaxSteps),
        };
        let time_step = self.scene.simulation.time_step;
        let stop_when_arrived = self.scene.simulation.stop == Stop::AllArrived;
        let mut events = NavEvents::default();
        let mut frame = Vec::new();
        let mut ids = Vec::new();
        let (mut agent_steps, mut step_seconds) = (0u64, 0.0f64);
        let started = Instant::now();
        let mut step = 0u64;
        let stop_reason;
        let all_arrived;
        loop {
            self.spawn(step, step as f64 * decimal_f64(time_step))?;
            events.clear();
            self.navigator.update(&mut self.world, &mut events);
            for &h in &events.finished {
                if let Some(r) = self.index.get(h) {
                    let agent = &mut self.agents[r];
                    agent.arrival_step.get_or_insert(step);
                }
            }
            for &h in &events.stalled {
                if let Some(r) = self.index.get(h) {
                    self.agents[r].was_stalled = true;
                }
            }
            for &h in &events.removed {
                if let Some(r) = self.index.get(h) {
                    self.agents[r].removed_step = Some(step);
                }
                self.index.remove(h);
            }
            self.measure(&mut ids);
            let (positions, velocities) = (self.world.positions(), self.world.velocities());
            if let Some((id, quantity, value)) = non_finite(&ids, positions, velocities) {
                return Err(RunError::NonFinite {
                    id,
                    step,
                    quantity,
                    value,
                });
            }
            let recorded = step.is_multiple_of(record_every);
            if recorded {
                self.fill_frame(&mut frame);
                sink.frame(step, &frame)?;
            }
            let here = self.everyone_here();
            let everyone_arrived = self.agents.iter().all(|a| a.arrival_step.is_some());
            let reason = if stop_when_arrived && here {
                // Agents without a goal let a run stop but have not arrived anywhere.
                Some(if everyone_arrived {
                    StopReason::AllArrived
                } else {
                    StopReason::AllSettled
                })
            } else if step >= limit {
                Some(limit_reason)
            } else {
                None
            };
            if let Some(reason) = reason {
                if !recorded {
                    self.fill_frame(&mut frame);
                    sink.frame(step, &frame)?;
                }
                stop_reason = reason;
                all_arrived = here && everyone_arrived;
                break;
            }
            agent_steps += self.world.len() as u64;
            let t0 = Instant::now();
            pool.install(|| self.world.step());
            step_seconds += t0.elapsed().as_secs_f64();
            step += 1;
            self.track_walking();
            let arrived = self
                .agents
                .iter()
                .filter(|a| a.arrival_step.is_some())
                .count();
            observer(&RunProgress {
                step,
                limit,
                arrived,
                agents: self.agents.len(),
                agent_steps,
                step_seconds,
            });
        }
        let wall_seconds = started.elapsed().as_secs_f64();
        let summary = self.summarize(SummaryInputs {
            steps: step,
            time_step,
            stop_reason,
            all_arrived,
            wall_seconds,
            step_seconds,
            agent_steps,
            threads,
            record_every,
        });
        Ok(RunOutcome {
            summary,
            agents: self.agents.clone(),
        })
    }

    /// Releases the spawners' agents due by time `t`.
    fn spawn(&mut self, step: u64, t: f64) -> Result<(), RunError> {
        for s in 0..self.spawners.len() {
            let spec = &self.scene.spawners[self.spawners[s].index];
            let due = match spec.release {
                Release::Rate(rate) => spawn::due(t, spec.start_time, rate, spec.count),
                Release::Relay => {
                    let previous_done = self.spawners[s].last.is_none_or(|r| {
                        let a = &self.agents[r];
                        a.arrival_step.is_some() || a.removed_step.is_some()
                    });
                    spawn::relay_due(t, spec.start_time, self.spawners[s].emitted, previous_done)
                        .min(spec.count)
                }
            };
            while self.spawners[s].emitted < due {
                let radius = spec.params.radius;
                let mut placed = None;
                for _ in 0..spawn::ATTEMPTS {
                    let p = spawn::sample(&spec.region, &mut self.spawners[s].rng);
                    if self.is_free(p, radius) {
                        placed = Some(p);
                        break;
                    }
                }
                // No free place now: try again next step, when the crowd has moved.
                let Some(p) = placed else { break };
                let handle = self
                    .world
                    .add_agent_with(p, &spec.params)
                    .and_then(|h| spec.avoidance.apply(&mut self.world, h).map(|()| h))
                    .map_err(RunError::Spawn)?;
                self.navigator.set_plan(handle, spec.plan.clone());
                self.spawners[s].last = Some(self.agents.len());
                self.index.insert(handle, self.agents.len());
                self.agents.push(AgentRecord::new(
                    self.next_id,
                    p,
                    radius,
                    spec.plan.goals.clone(),
                    step,
                ));
                self.next_id += 1;
                self.spawners[s].emitted += 1;
            }
        }
        Ok(())
    }

    /// Whether a disc of `radius` at `p` overlaps no agent and no obstacle.
    fn is_free(&self, p: Vec2, radius: f32) -> bool {
        let obstacles = self.world.obstacles();
        if !obstacles.is_empty()
            && (obstacles.contains_point(p) || obstacles.distance_to_edges_near(p, radius) < radius)
        {
            return false;
        }
        self.world
            .positions()
            .iter()
            .zip(self.world.radii())
            .all(|(q, r)| p.distance(*q) >= radius + r)
    }

    fn spawners_done(&self) -> bool {
        self.spawners
            .iter()
            .all(|s| s.emitted >= self.scene.spawners[s.index].count)
    }

    /// Every agent that has a goal is at its final goal now, and no spawner has agents left.
    fn everyone_here(&self) -> bool {
        self.spawners_done()
            && self
                .world
                .handles()
                .zip(self.world.positions())
                .all(|(h, &p)| {
                    self.navigator.current_goal(h).is_none() || self.navigator.at_final_goal(h, p)
                })
    }

    /// Adds the last step's movement to the walked distance of every agent that had not
    /// arrived before it (so the step that brings an agent to its goal, or to an exit that
    /// removes it, still counts).
    /// Also records the fastest any agent moved over the step, m/s.
    fn track_walking(&mut self) {
        let time_step = decimal_f64(self.scene.simulation.time_step);
        for (h, &p) in self.world.handles().zip(self.world.positions()) {
            if let Some(r) = self.index.get(h) {
                let agent = &mut self.agents[r];
                let moved = p.distance(agent.last_position) as f64;
                if agent.arrival_step.is_none() {
                    agent.walked += moved;
                }
                self.fastest = self.fastest.max(moved / time_step);
                agent.last_position = p;
            }
        }
    }

    /// Measures the current state.
    fn measure(&mut self, ids: &mut Vec<u32>) {
        ids.clear();
        let positions = self.world.positions();
        let radii = self.world.radii();
        for (k, h) in self.world.handles().enumerate() {
            let Some(r) = self.index.get(h) else {
                ids.push(u32::MAX);
                continue;
            };
            let agent = &mut self.agents[r];
            ids.push(agent.id);
            let p = positions[k];
            if !agent.was_inside_obstacle
                && metrics::disc_inside(self.world.obstacles(), p, radii[k])
            {
                agent.was_inside_obstacle = true;
            }
        }
        self.separation.observe(positions, radii, ids);
    }

    /// The current state, sorted by agent id.
    fn fill_frame(&self, frame: &mut Vec<FrameAgent>) {
        frame.clear();
        let (positions, velocities) = (self.world.positions(), self.world.velocities());
        for (k, h) in self.world.handles().enumerate() {
            if let Some(r) = self.index.get(h) {
                frame.push(FrameAgent {
                    id: self.agents[r].id,
                    position: positions[k],
                    velocity: velocities[k],
                });
            }
        }
        frame.sort_unstable_by_key(|a| a.id);
    }

    fn summarize(&self, inputs: SummaryInputs) -> Summary {
        let dt = decimal_f64(inputs.time_step);
        let total = self.agents.len();
        let mut arrivals: Vec<u64> = self.agents.iter().filter_map(|a| a.arrival_step).collect();
        arrivals.sort_unstable();
        let arrived: Vec<&AgentRecord> = self
            .agents
            .iter()
            .filter(|a| a.arrival_step.is_some())
            .collect();
        let mean = |values: &[f64]| {
            (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
        };
        let times: Vec<f64> = arrived
            .iter()
            .filter_map(|a| a.arrival_step.map(|s| (s - a.spawn_step) as f64 * dt))
            .collect();
        let ratios: Vec<f64> = arrived
            .iter()
            .filter_map(|a| {
                let goal = a.goals.last()?;
                let straight = goal.nearest_point(a.start).distance(a.start) as f64;
                metrics::path_length_ratio(a.walked, straight)
            })
            .collect();
        let mut removals: Vec<u64> = self.agents.iter().filter_map(|a| a.removed_step).collect();
        removals.sort_unstable();
        let flow = match (removals.first(), removals.last()) {
            (Some(&first), Some(&last)) if removals.len() >= 2 && last > first => {
                Some((removals.len() - 1) as f64 / ((last - first) as f64 * dt))
            }
            _ => None,
        };
        Summary {
            scene: self.scene.name.clone(),
            agents: total,
            spawned: self.agents.len() - self.scene.agents.len().min(self.agents.len()),
            steps: inputs.steps,
            time_step: inputs.time_step,
            sim_time: inputs.steps as f64 * dt,
            stop_reason: inputs.stop_reason,
            arrived: arrivals.len(),
            all_arrived: inputs.all_arrived,
            arrival_step_50: metrics::arrival_step_at(&arrivals, total, 0.5),
            arrival_step_90: metrics::arrival_step_at(&arrivals, total, 0.9),
            arrival_step_100: metrics::arrival_step_at(&arrivals, total, 1.0),
            mean_time_to_goal: mean(&times),
            mean_path_length_ratio: mean(&ratios),
            min_separation: self.separation.min_separation(),
            max_penetration_ratio: self.separation.max_penetration_ratio(),
            max_observed_speed: self.fastest,
            collisions: self.separation.collisions(),
            agents_inside_obstacle: self.agents.iter().filter(|a| a.was_inside_obstacle).count(),
            stalled: self.agents.iter().filter(|a| a.was_stalled).count(),
            removed: removals.len(),
            flow,
            wall_seconds: inputs.wall_seconds,
            step_seconds: inputs.step_seconds,
            agent_steps: inputs.agent_steps,
            agent_steps_per_second: if inputs.wall_seconds > 0.0 {
                inputs.agent_steps as f64 / inputs.wall_seconds
            } else {
                0.0
            },
            threads: inputs.threads,
            record_every: inputs.record_every,
        }
    }
}

struct SummaryInputs {
    steps: u64,
    time_step: f32,
    stop_reason: StopReason,
    all_arrived: bool,
    wall_seconds: f64,
    step_seconds: f64,
    agent_steps: u64,
    threads: usize,
    record_every: u64,
}

/// The first agent, by id, whose position or velocity is not finite: its id, which of the
/// two, and the value. `ids[k]` is the id of the agent in column `k` (`u32::MAX` for one the
/// runner does not know).
fn non_finite(
    ids: &[u32],
    positions: &[Vec2],
    velocities: &[Vec2],
) -> Option<(u32, &'static str, Vec2)> {
    let mut worst: Option<(u32, &'static str, Vec2)> = None;
    for ((&id, p), v) in ids.iter().zip(positions).zip(velocities) {
        let bad = if !p.is_finite() {
            Some(("position", *p))
        } else if !v.is_finite() {
            Some(("velocity", *v))
        } else {
            None
        };
        if let Some((quantity, value)) = bad {
            if worst.is_none_or(|(w, _, _)| id < w) {
                worst = Some((id, quantity, value));
            }
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lowest_id_with_a_non_finite_value_is_named() {
        let ids = [7, 3, 5, 1];
        let positions = [
            Vec2::new(0.0, f32::NAN),
            Vec2::new(1.0, 1.0),
            Vec2::new(f32::INFINITY, 0.0),
            Vec2::new(2.0, 2.0),
        ];
        let mut velocities = [Vec2::ZERO; 4];
        assert_eq!(
            non_finite(&ids, &positions, &velocities).map(|(id, q, _)| (id, q)),
            Some((5, "position"))
        );
        velocities[1] = Vec2::new(f32::NEG_INFINITY, 0.0);
        assert_eq!(
            non_finite(&ids, &positions, &velocities).map(|(id, q, _)| (id, q)),
            Some((3, "velocity"))
        );
        let fine = [Vec2::ONE; 4];
        assert_eq!(non_finite(&ids, &fine, &fine), None);
        let e = RunError::NonFinite {
            id: 3,
            step: 12,
            quantity: "velocity",
            value: velocities[1],
        };
        assert_eq!(
            e.to_string(),
            "agent 3 has a velocity that is not a finite number, [-inf, 0], at step 12"
        );
    }
}
