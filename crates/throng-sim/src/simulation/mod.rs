//! The run loop: a scene's world, stepped until it stops, measured and recorded.
//!
//! A [`Simulation`] handles one state `s` at a time (state 0 is the initial one), in this
//! order:
//!
//! 1. **spawn**: spawners release the agents due at time `s · time_step`
//!    (see [`crate::spawn`]);
//! 2. **navigate**: [`Navigator::update`] records arrivals, advances goal sequences,
//!    removes agents that reached an exit, reports stalled agents and sets every preferred
//!    velocity;
//! 3. **measure**: separation, collisions and obstacle contact of state `s` (see
//!    [`crate::metrics`]);
//! 4. **check**: every position and velocity of state `s` must be finite; the first agent
//!    (lowest id) with one that is not ends the run with [`RunError::NonFinite`], before
//!    anything of state `s` is recorded;
//! 5. **record**: state `s` goes to the recorder and the sinks if `s` is a multiple of
//!    `record_every`;
//! 6. **stop?**: by the scene's stop rule or the step limit ([`crate::stop`]); the last
//!    state is always recorded, and the output files are published as one set
//!    ([`crate::output::publish`]);
//! 7. **step**: [`World::step`] on the run's thread pool, `s += 1`, and every agent that has
//!    not arrived yet adds its movement to its walked distance.
//!
//! Before each step, and once more before the files are published, the run asks its
//! cancellation hook, if it has one ([`Simulation::cancel_when`]), whether to stop.
//!
//! Everything but the world step runs on the calling thread in a fixed order, and the step
//! itself does not depend on the thread count, so a run's outputs are identical for any
//! number of threads.

mod summarize;

use crate::agents::{AgentRecord, Records};
use crate::metrics::{self, SeparationTracker};
use crate::output::publish::OutputError;
use crate::output::{FrameAgent, FrameSink, OutputOptions, Recorder, RunOutcome};
use crate::spawn::Spawners;
use crate::stop::{self, StopReason, StopRule};
use crate::{RunError, Summary};
use glam::Vec2;
use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use std::time::Instant;
use throng_core::World;
use throng_nav::{NavEvents, Navigator};
use throng_scene::{Scene, SceneError};

/// `x` as the decimal number it was written as: `0.1f32` becomes `0.1f64`, not
/// `0.10000000149011612` (for simulated times and frame rates that read as in the scene).
pub(crate) fn decimal_f64(x: f32) -> f64 {
    x.to_string().parse().unwrap_or(x as f64)
}

/// How to run a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RunOptions {
    /// Step limit replacing the scene's `max_steps` (`--steps N` on the command line).
    pub steps: Option<u64>,
    /// Threads for the world step; `None` steps on the current rayon pool (the global one,
    /// with one thread per core, unless called inside another pool). Results do not depend
    /// on it.
    pub threads: Option<usize>,
    /// Record every K-th state (≥ 1; 0 counts as 1), plus the last.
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

/// How far a run has come.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// World steps taken so far (the current state).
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

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Stopped {
    reason: StopReason,
    /// Every remaining agent with a goal was at it and no spawner had agents left.
    all_arrived: bool,
}

/// A scene's world with its navigator, spawners and metrics, and optionally the files it
/// records: everything a run of a scene needs.
///
/// [`run`](Simulation::run) goes to the end and returns the [`Summary`];
/// [`step`](Simulation::step) goes one world step at a time, for whoever wants to look at or
/// change the world between steps ([`world`](Simulation::world),
/// [`world_mut`](Simulation::world_mut)).
///
/// ```
/// use std::path::Path;
/// use throng_sim::{RunOptions, Simulation, StopReason};
///
/// let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/head_on.toml");
/// let scene = throng_scene::load(&path)?;
/// let options = RunOptions { steps: Some(30), ..RunOptions::default() };
/// let mut sim = Simulation::with_options(&scene, options)?;
/// // Step by step, looking at the world in between.
/// while sim.step()?.is_none() {
///     assert!(sim.world().positions().iter().all(|p| p.is_finite()));
/// }
/// assert_eq!(sim.stop_reason(), Some(StopReason::StepLimit));
/// assert_eq!(sim.world().steps(), 30);
/// let summary = sim.summary().expect("a stopped run has a summary");
/// assert_eq!(summary.collisions, 0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct Simulation {
    scene: Scene,
    world: World,
    navigator: Navigator,
    records: Records,
    spawners: Spawners,
    separation: SeparationTracker,
    rule: StopRule,
    record_every: u64,
    threads: Option<usize>,
    pool: Option<rayon::ThreadPool>,
    recorder: Option<Recorder>,
    sinks: Vec<Box<dyn FrameSink + Send>>,
    should_stop: Option<Box<dyn Fn() -> bool + Send>>,
    written: Vec<PathBuf>,
    /// The current state (world steps taken).
    step: u64,
    /// Whether the current state has been handled (spawned, navigated, measured, recorded).
    observed: bool,
    stopped: Option<Stopped>,
    /// An error ended the run.
    halted: bool,
    summary: Option<Summary>,
    /// The fastest any agent has moved over one step, m/s.
    fastest: f64,
    agent_steps: u64,
    step_seconds: f64,
    wall_seconds: f64,
    events: NavEvents,
    frame: Vec<FrameAgent>,
    ids: Vec<u32>,
}

impl fmt::Debug for Simulation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Simulation")
            .field("scene", &self.scene.name)
            .field("agents", &self.world.len())
            .field("step", &self.step)
            .field("stopped", &self.stopped)
            .finish_non_exhaustive()
    }
}

impl Simulation {
    /// Builds the scene's world with default [`RunOptions`] (every check of the scene happens
    /// here or in [`throng_scene::load`]).
    ///
    /// # Errors
    ///
    /// The scene's world cannot be built (see [`Scene::build_world`]).
    pub fn new(scene: &Scene) -> Result<Self, SceneError> {
        Self::with_options(scene, RunOptions::default())
    }

    /// Builds the scene's world, to be run with `options`.
    ///
    /// # Errors
    ///
    /// The scene's world cannot be built (see [`Scene::build_world`]).
    pub fn with_options(scene: &Scene, options: RunOptions) -> Result<Self, SceneError> {
        let (world, handles, navigator) = scene.build_world()?;
        Ok(Simulation {
            records: Records::of_scene(scene, &handles),
            spawners: Spawners::new(scene),
            rule: StopRule::new(scene, options.steps),
            scene: scene.clone(),
            world,
            navigator,
            separation: SeparationTracker::new(),
            record_every: options.record_every.max(1),
            threads: options.threads,
            pool: None,
            recorder: None,
            sinks: Vec::new(),
            should_stop: None,
            written: Vec::new(),
            step: 0,
            observed: false,
            stopped: None,
            halted: false,
            summary: None,
            fastest: 0.0,
            agent_steps: 0,
            step_seconds: 0.0,
            wall_seconds: 0.0,
            events: NavEvents::default(),
            frame: Vec::new(),
            ids: Vec::new(),
        })
    }

    /// Writes the run's files for `dir`: `trajectories.csv` always, the others as `outputs`
    /// asks. They are written into a fresh staging folder beside `dir` and, once the run
    /// stops, published into `dir` as one set, replacing whatever an earlier run left there
    /// (see [`crate::output::publish`]); `dir` and its parents are created if missing. Until
    /// then the folder is locked against other runs. Call it before the first
    /// [`step`](Simulation::step): states handled before are not in the files.
    ///
    /// # Errors
    ///
    /// The folder cannot be used: it cannot be created, another run is writing into it, or
    /// it holds files a run did not write ([`OutputError`]).
    pub fn record_to(&mut self, dir: &Path, outputs: OutputOptions) -> Result<(), OutputError> {
        // A second call replaces the first recorder, which deletes its staging folder first.
        self.recorder = None;
        let recorder = Recorder::create(dir, &self.scene, &self.world, self.record_every, outputs)?;
        self.recorder = Some(recorder);
        Ok(())
    }

    /// Asks `should_stop` before every step, and once more before the files are published:
    /// once it answers `true`, the run stops between two steps with
    /// [`RunError::Cancelled`], deletes its unfinished files and leaves its output folder as
    /// it was. `throng run` stops so on Ctrl-C.
    ///
    /// ```
    /// use std::path::Path;
    /// use std::sync::atomic::{AtomicBool, Ordering};
    /// use std::sync::Arc;
    /// use throng_sim::{RunError, Simulation};
    ///
    /// let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/head_on.toml");
    /// let mut sim = Simulation::new(&throng_scene::load(&path)?)?;
    /// let stop = Arc::new(AtomicBool::new(false));
    /// let flag = Arc::clone(&stop);
    /// sim.cancel_when(move || flag.load(Ordering::Relaxed));
    /// sim.step()?;
    /// stop.store(true, Ordering::Relaxed); // from a signal handler, another thread, …
    /// assert!(matches!(sim.step(), Err(RunError::Cancelled { step: 1 })));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn cancel_when(&mut self, should_stop: impl Fn() -> bool + Send + 'static) {
        self.should_stop = Some(Box::new(should_stop));
    }

    /// Also sends every recorded state to `sink` (from the next recorded state on).
    pub fn add_sink(&mut self, sink: Box<dyn FrameSink + Send>) {
        self.sinks.push(sink);
    }

    /// Takes the run one world step further: handles the current state (the first call
    /// handles the initial one first), steps the world and handles the new state. Returns
    /// why the run stopped once it has (then the last state is recorded, the files are in
    /// place and [`summary`](Simulation::summary) is ready), `None` while it goes on. A
    /// stopped run stays stopped: calling again changes nothing.
    ///
    /// # Errors
    ///
    /// A spawner's agent is refused, a recorded state cannot be written, the thread pool
    /// cannot be built, or the world holds a value that is not finite: the run ends, and
    /// its files are deleted. The cancellation hook asked the run to stop
    /// ([`RunError::Cancelled`]): the same. Either way the output folder is as it was.
    /// Publishing the files at the end can fail too ([`RunError::Commit`]); the summary is
    /// ready even then.
    pub fn step(&mut self) -> Result<Option<StopReason>, RunError> {
        if let Some(s) = self.stopped {
            return Ok(Some(s.reason));
        }
        if self.halted {
            return Err(RunError::Halted);
        }
        if self.cancelled() {
            return Err(self.halt(RunError::Cancelled { step: self.step }));
        }
        let started = Instant::now();
        let result = self.advance();
        self.wall_seconds += started.elapsed().as_secs_f64();
        match result {
            Ok(Some(_)) if self.cancelled() => {
                self.stopped = None;
                Err(self.halt(RunError::Cancelled { step: self.step }))
            }
            Ok(Some(reason)) => {
                self.finish()?;
                Ok(Some(reason))
            }
            Ok(None) => Ok(None),
            Err(e) => Err(self.halt(e)),
        }
    }

    /// Whether the cancellation hook asks the run to stop.
    fn cancelled(&self) -> bool {
        self.should_stop.as_ref().is_some_and(|stop| stop())
    }

    /// Ends the run for good with `e`.
    fn halt(&mut self, e: RunError) -> RunError {
        // Dropping the unfinished recorder deletes its staging folder.
        self.halted = true;
        self.recorder = None;
        e
    }

    /// Runs to the end and returns the summary (see [`step`](Simulation::step) for the
    /// errors).
    ///
    /// # Errors
    ///
    /// As for [`step`](Simulation::step).
    pub fn run(&mut self) -> Result<Summary, RunError> {
        self.run_with(|_| {})
    }

    /// Runs to the end, telling `observer` how far the run has come after every
    /// [`step`](Simulation::step), and returns the summary.
    ///
    /// # Errors
    ///
    /// As for [`step`](Simulation::step).
    pub fn run_with(&mut self, mut observer: impl FnMut(&Progress)) -> Result<Summary, RunError> {
        loop {
            let stopped = self.step()?;
            observer(&self.progress());
            if stopped.is_some() {
                break;
            }
        }
        self.summary.clone().ok_or(RunError::Halted)
    }

    /// The scene being run.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The world in its current state.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The world, to change between steps. Agents added here are not the run's: they are
    /// avoided and stepped, but neither recorded nor measured except as obstacles to others
    /// (add agents through the scene's spawners instead).
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// The navigator that sets every agent's preferred velocity.
    pub fn navigator(&self) -> &Navigator {
        &self.navigator
    }

    /// The navigator, to change plans between steps.
    pub fn navigator_mut(&mut self) -> &mut Navigator {
        &mut self.navigator
    }

    /// Every agent that has taken part so far, in order of appearance.
    pub fn agents(&self) -> &[AgentRecord] {
        self.records.all()
    }

    /// The last state the run may reach: its step limit.
    pub fn step_limit(&self) -> u64 {
        self.rule.limit()
    }

    /// Why the run stopped, once it has.
    pub fn stop_reason(&self) -> Option<StopReason> {
        self.stopped.map(|s| s.reason)
    }

    /// The numbers of `summary.json`, once the run has stopped.
    pub fn summary(&self) -> Option<&Summary> {
        self.summary.as_ref()
    }

    /// The files put in place when the run stopped, in the order written (`summary.json`
    /// last); empty without [`record_to`](Simulation::record_to).
    pub fn written(&self) -> &[PathBuf] {
        &self.written
    }

    /// How far the run has come.
    pub fn progress(&self) -> Progress {
        let agents = self.records.all();
        Progress {
            step: self.step,
            limit: self.rule.limit(),
            arrived: agents.iter().filter(|a| a.arrival_step.is_some()).count(),
            agents: agents.len(),
            agent_steps: self.agent_steps,
            step_seconds: self.step_seconds,
        }
    }

    /// Handles the initial state if that is still to do, then steps the world and handles
    /// the new state; says whether the run stops.
    fn advance(&mut self) -> Result<Option<StopReason>, RunError> {
        if let (None, Some(t)) = (&self.pool, self.threads) {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .map_err(|e| RunError::Threads(e.to_string()))?;
            self.pool = Some(pool);
        }
        if !self.observed {
            self.observed = true;
            if let Some(reason) = self.observe()? {
                return Ok(Some(reason));
            }
        }
        self.step_world();
        self.observe()
    }

    /// Steps 1 to 6 of the module's list for the current state.
    fn observe(&mut self) -> Result<Option<StopReason>, RunError> {
        let step = self.step;
        let t = step as f64 * decimal_f64(self.scene.simulation.time_step);
        self.spawners.release(
            &self.scene.spawners,
            (step, t),
            &mut self.world,
            &mut self.navigator,
            &mut self.records,
        )?;
        self.navigate(step);
        self.measure();
        let (positions, velocities) = (self.world.positions(), self.world.velocities());
        if let Some((id, quantity, value)) = non_finite(&self.ids, positions, velocities) {
            return Err(RunError::NonFinite {
                id,
                step,
                quantity,
                value,
            });
        }
        let recorded = step.is_multiple_of(self.record_every);
        if recorded {
            self.record_frame(step)?;
        }
        let spawners_done = self.spawners.done(&self.scene.spawners);
        let here = stop::everyone_here(&self.world, &self.navigator, spawners_done);
        let everyone_arrived = self.records.all().iter().all(|a| a.arrival_step.is_some());
        let reason = self.rule.check(step, here, everyone_arrived);
        if let Some(reason) = reason {
            if !recorded {
                self.record_frame(step)?;
            }
            self.stopped = Some(Stopped {
                reason,
                all_arrived: here && everyone_arrived,
            });
        }
        Ok(reason)
    }

    /// Sets every preferred velocity and notes arrivals, stalls and exits in state `step`.
    fn navigate(&mut self, step: u64) {
        self.events.clear();
        self.navigator.update(&mut self.world, &mut self.events);
        for &h in &self.events.finished {
            if let Some(agent) = self.records.get_mut(h) {
                agent.arrival_step.get_or_insert(step);
            }
        }
        for &h in &self.events.stalled {
            if let Some(agent) = self.records.get_mut(h) {
                agent.was_stalled = true;
            }
        }
        for &h in &self.events.removed {
            if let Some(agent) = self.records.get_mut(h) {
                agent.removed_step = Some(step);
            }
            self.records.forget(h);
        }
    }

    /// Measures the current state; fills `ids` with the id of the agent in each column
    /// (`u32::MAX` for one the run does not know).
    fn measure(&mut self) {
        self.ids.clear();
        let positions = self.world.positions();
        let radii = self.world.radii();
        for (k, h) in self.world.handles().enumerate() {
            let Some(agent) = self.records.get_mut(h) else {
                self.ids.push(u32::MAX);
                continue;
            };
            self.ids.push(agent.id);
            if !agent.was_inside_obstacle
                && metrics::disc_inside(self.world.obstacles(), positions[k], radii[k])
            {
                agent.was_inside_obstacle = true;
            }
        }
        self.separation.observe(positions, radii, &self.ids);
    }

    /// Step 7 of the module's list.
    fn step_world(&mut self) {
        self.agent_steps += self.world.len() as u64;
        let t0 = Instant::now();
        match &self.pool {
            Some(pool) => pool.install(|| self.world.step()),
            None => self.world.step(),
        }
        self.step_seconds += t0.elapsed().as_secs_f64();
        self.step += 1;
        let time_step = decimal_f64(self.scene.simulation.time_step);
        let fastest = self.records.track_walking(&self.world, time_step);
        self.fastest = self.fastest.max(fastest);
    }

    /// Sends the current state, sorted by agent id, to the recorder and the sinks.
    fn record_frame(&mut self, step: u64) -> io::Result<()> {
        if self.recorder.is_none() && self.sinks.is_empty() {
            return Ok(());
        }
        self.frame.clear();
        let (positions, velocities) = (self.world.positions(), self.world.velocities());
        for (k, h) in self.world.handles().enumerate() {
            if let Some(agent) = self.records.get(h) {
                self.frame.push(FrameAgent {
                    id: agent.id,
                    position: positions[k],
                    velocity: velocities[k],
                });
            }
        }
        self.frame.sort_unstable_by_key(|a| a.id);
        if let Some(recorder) = &mut self.recorder {
            recorder.frame(step, &self.frame)?;
        }
        for sink in &mut self.sinks {
            sink.frame(step, &self.frame)?;
        }
        Ok(())
    }

    /// Makes the summary and puts the recorder's files in place.
    fn finish(&mut self) -> Result<(), RunError> {
        let Some(stopped) = self.stopped else {
            return Ok(());
        };
        let summary = self.summarize(stopped);
        let recorder = self.recorder.take();
        let summary = self.summary.insert(summary);
        if let Some(recorder) = recorder {
            let outcome = RunOutcome {
                summary,
                agents: self.records.all(),
            };
            self.written = recorder
                .finish(&self.scene, &self.world, &outcome)
                .map_err(RunError::Commit)?;
        }
        Ok(())
    }

    /// Threads the world steps on.
    fn threads(&self) -> usize {
        self.pool
            .as_ref()
            .map_or_else(rayon::current_num_threads, |p| p.current_num_threads())
    }
}

/// The first agent, by id, whose position or velocity is not finite: its id, which of the
/// two, and the value. `ids[k]` is the id of the agent in column `k` (`u32::MAX` for one the
/// run does not know).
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

    #[test]
    fn a_simulation_can_move_to_another_thread() {
        fn send<T: Send>() {}
        send::<Simulation>();
    }
}
