//! [`World`]: the agents, the obstacles and the neighbour index, owned together, for users
//! who just want `world.step()`.

use crate::agents::AgentColumns;
use crate::grid::Grid;
use crate::handle::{next_world_id, AgentHandle, HandleMap, NoSuchAgent};
use crate::math::abs_sq;
use crate::obstacles::{
    ObstacleEditError, ObstacleError, ObstacleHandle, ObstacleKind, ObstacleSet,
};
use crate::params::{limits, AgentParams, ParamError, StepParams};
use crate::pipeline::{self, Scratch, StepBuffers};
use glam::Vec2;
use std::fmt;

/// Why an agent could not be added or changed.
#[derive(Clone, Debug, PartialEq)]
pub enum AgentError {
    /// The handle is stale or foreign.
    NoSuchAgent(NoSuchAgent),
    /// A parameter is out of range.
    Param(ParamError),
    /// A position or velocity is NaN, infinite, or outside the world's range
    /// ([`limits::COORDINATE`] m, [`limits::VELOCITY`] m/s).
    NonFinite {
        /// What was given: `"position"`, `"velocity"` or `"pref_velocity"`.
        what: &'static str,
    },
    /// A value given for many agents at once is NaN, infinite, or outside the world's range
    /// for one of them (the first, in the order of [`World::handles`]).
    NonFiniteAt {
        /// What was given: `"pref_velocity"`.
        what: &'static str,
        /// The agent's position in the order of [`World::handles`].
        index: usize,
        /// The agent.
        handle: AgentHandle,
    },
    /// The position given for a new agent is inside a solid obstacle, or outside a
    /// boundary ([`ObstacleSet::contains_point`]): the step could never get it out.
    InsideObstacle {
        /// The position, m.
        position: Vec2,
    },
    /// Values for agents `first..first + len` (in the order of [`World::handles`]) were given,
    /// but the world has fewer.
    BeyondLast {
        /// The first agent's position.
        first: usize,
        /// How many values were given.
        len: usize,
        /// How many agents the world has.
        agents: usize,
    },
}

impl fmt::Display for AgentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AgentError::NoSuchAgent(e) => e.fmt(f),
            AgentError::Param(e) => e.fmt(f),
            AgentError::InsideObstacle { position } => write!(
                f,
                "position ({}, {}) is inside a solid obstacle or outside a boundary",
                position.x, position.y
            ),
            AgentError::NonFinite { what } => {
                write!(
                    f,
                    "{what} must be finite and within ±{} per component",
                    bound(what)
                )
            }
            AgentError::NonFiniteAt {
                what,
                index,
                handle,
            } => write!(
                f,
                "{what} of agent {handle} (position {index}) must be finite and within ±{} per \
                 component",
                bound(what)
            ),
            AgentError::BeyondLast { first, len, agents } => write!(
                f,
                "values for agents {first}..{} given, but the world has {agents}",
                first.saturating_add(*len)
            ),
        }
    }
}

impl std::error::Error for AgentError {}

/// The range a value named `what` must lie in, with its unit.
fn bound(what: &str) -> String {
    if what == "position" {
        format!("{} m", limits::COORDINATE)
    } else {
        format!("{} m/s", limits::VELOCITY)
    }
}

impl From<NoSuchAgent> for AgentError {
    fn from(e: NoSuchAgent) -> Self {
        AgentError::NoSuchAgent(e)
    }
}

impl From<ParamError> for AgentError {
    fn from(e: ParamError) -> Self {
        AgentError::Param(e)
    }
}

/// `Ok` when both components of `v` are finite and within `± bound`.
fn in_range(v: Vec2, bound: f32, what: &'static str) -> Result<(), AgentError> {
    if v.x.abs() <= bound && v.y.abs() <= bound {
        Ok(())
    } else {
        Err(AgentError::NonFinite { what })
    }
}

/// A position must lie within ±[`limits::COORDINATE`] m.
fn position_ok(p: Vec2) -> Result<(), AgentError> {
    in_range(p, limits::COORDINATE, "position")
}

/// A velocity must lie within ±[`limits::VELOCITY`] m/s.
fn velocity_ok(v: Vec2, what: &'static str) -> Result<(), AgentError> {
    in_range(v, limits::VELOCITY, what)
}

/// A crowd: agents in columns, static obstacles, and the step that moves them.
///
/// Agents are added and removed between steps in O(1) and addressed by [`AgentHandle`].
/// Internally they live in dense columns whose order is an implementation detail; the
/// slices returned by [`World::positions`] and friends are in the order of
/// [`World::handles`].
///
/// A world can be cloned (a snapshot): the clone steps exactly as the original would.
#[derive(Clone, Debug)]
pub struct World {
    params: StepParams,
    defaults: AgentParams,
    agents: AgentColumns,
    handles: HandleMap,
    obstacles: ObstacleSet,
    grid: Grid,
    buffers: StepBuffers,
    next_seq: u32,
    steps: u64,
    /// Whether agents were added, removed or moved since the grid last indexed them (the
    /// grid then no longer answers [`World::agents_within`]).
    index_stale: bool,
    /// The neighbour index of the agents as they are now, built by the first query that
    /// needs it after a change or a step, so that queries between steps share one build.
    query_index: std::sync::OnceLock<Grid>,
    /// The simulated time and the step count when the time step last changed: the time is
    /// that plus the steps since at the current time step, exact whatever came before.
    time_base: (f64, u64),
}

impl Default for World {
    fn default() -> Self {
        World::new(StepParams::default()).expect("default parameters are valid")
    }
}

impl World {
    /// An empty world with the given step parameters and RVO2's Circle defaults for agents.
    pub fn new(params: StepParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(World {
            params,
            defaults: AgentParams::default(),
            agents: AgentColumns::default(),
            handles: HandleMap::for_world(next_world_id()),
            obstacles: ObstacleSet::new(),
            grid: Grid::new(),
            buffers: StepBuffers::default(),
            next_seq: 0,
            steps: 0,
            index_stale: true,
            query_index: std::sync::OnceLock::new(),
            time_base: (0.0, 0),
        })
    }

    /// An empty world stepping by `time_step` seconds.
    pub fn with_time_step(time_step: f32) -> Result<Self, ParamError> {
        World::new(StepParams {
            time_step,
            ..StepParams::default()
        })
    }

    /// The step parameters.
    pub fn step_params(&self) -> &StepParams {
        &self.params
    }

    /// Replaces the step parameters.
    pub fn set_step_params(&mut self, params: StepParams) -> Result<(), ParamError> {
        params.validate()?;
        if params.time_step != self.params.time_step {
            self.time_base = (self.time(), self.steps);
        }
        self.params = params;
        Ok(())
    }

    /// The parameters given to agents added with [`World::add_agent`].
    pub fn agent_defaults(&self) -> &AgentParams {
        &self.defaults
    }

    /// Sets the parameters given to agents added from now on with [`World::add_agent`]
    /// (RVO2's `setAgentDefaults`).
    pub fn set_agent_defaults(&mut self, defaults: AgentParams) -> Result<(), ParamError> {
        defaults.validate()?;
        self.defaults = defaults;
        Ok(())
    }

    /// Adds an agent at `position` (m) with the world's default parameters, at rest.
    /// Refused ([`AgentError::InsideObstacle`]) inside a solid obstacle or outside a
    /// boundary.
    pub fn add_agent(&mut self, position: Vec2) -> Result<AgentHandle, AgentError> {
        let defaults = self.defaults;
        self.add_agent_with(position, &defaults)
    }

    /// Adds an agent at `position` (m) with its own parameters, at rest. Refused
    /// ([`AgentError::InsideObstacle`]) inside a solid obstacle or outside a boundary.
    pub fn add_agent_with(
        &mut self,
        position: Vec2,
        params: &AgentParams,
    ) -> Result<AgentHandle, AgentError> {
        if self.obstacles.contains_point(position) {
            return Err(AgentError::InsideObstacle { position });
        }
        self.add_agent_anywhere(position, params)
    }

    /// [`World::add_agent_with`] without the obstacle check: the agent may start inside a
    /// solid obstacle or outside a boundary, where the step keeps it. Only for imported
    /// cases that start agents there on purpose (SteerSuite's `polygons1.xml` does; the
    /// scene layer reports it in its warnings).
    pub fn add_agent_anywhere(
        &mut self,
        position: Vec2,
        params: &AgentParams,
    ) -> Result<AgentHandle, AgentError> {
        position_ok(position)?;
        params.validate()?;
        let dense = self.agents.len() as u32;
        let handle = self.handles.insert(dense);
        if self.next_seq == u32::MAX {
            self.renumber_insertion_order();
        }
        let seq = self.next_seq;
        self.next_seq += 1;
        self.agents
            .push(position, params, seq, handle.into_raw_parts().0);
        self.agents_changed();
        Ok(handle)
    }

    /// Renumbers the insertion order densely (0, 1, 2, … in the same order) once four
    /// billion insertions have used up the counter.
    fn renumber_insertion_order(&mut self) {
        let mut by_seq: Vec<u32> = (0..self.agents.len() as u32).collect();
        by_seq.sort_unstable_by_key(|&i| self.agents.seq[i as usize]);
        for (rank, i) in by_seq.into_iter().enumerate() {
            self.agents.seq[i as usize] = rank as u32;
        }
        self.next_seq = self.agents.len() as u32;
    }

    /// Removes an agent. Its handle is refused from then on.
    pub fn remove_agent(&mut self, handle: AgentHandle) -> Result<(), NoSuchAgent> {
        let dense = self.handles.remove(handle)?;
        if let Some(moved) = self.agents.swap_remove(dense) {
            self.handles.relocate(moved, dense as u32);
        }
        self.agents_changed();
        Ok(())
    }

    /// Whether the handle names a live agent of this world.
    pub fn contains(&self, handle: AgentHandle) -> bool {
        self.handles.get(handle).is_ok()
    }

    /// Number of agents.
    pub fn len(&self) -> usize {
        self.agents.len()
    }

    /// Whether the world has no agents.
    pub fn is_empty(&self) -> bool {
        self.agents.is_empty()
    }

    /// Position of an agent, m.
    pub fn position(&self, handle: AgentHandle) -> Result<Vec2, NoSuchAgent> {
        Ok(self.agents.position[self.handles.get(handle)?])
    }

    /// Moves an agent (teleport), m.
    pub fn set_position(&mut self, handle: AgentHandle, position: Vec2) -> Result<(), AgentError> {
        position_ok(position)?;
        let i = self.handles.get(handle)?;
        self.agents.position[i] = position;
        self.agents_changed();
        Ok(())
    }

    /// Velocity of an agent after the last step, m/s.
    pub fn velocity(&self, handle: AgentHandle) -> Result<Vec2, NoSuchAgent> {
        Ok(self.agents.velocity[self.handles.get(handle)?])
    }

    /// Sets an agent's current velocity, m/s.
    pub fn set_velocity(&mut self, handle: AgentHandle, velocity: Vec2) -> Result<(), AgentError> {
        velocity_ok(velocity, "velocity")?;
        let i = self.handles.get(handle)?;
        self.agents.velocity[i] = velocity;
        Ok(())
    }

    /// The velocity the agent would take without anyone around, m/s.
    pub fn pref_velocity(&self, handle: AgentHandle) -> Result<Vec2, NoSuchAgent> {
        Ok(self.agents.pref_velocity[self.handles.get(handle)?])
    }

    /// Sets the velocity the agent would take without anyone around, m/s.
    pub fn set_pref_velocity(
        &mut self,
        handle: AgentHandle,
        velocity: Vec2,
    ) -> Result<(), AgentError> {
        velocity_ok(velocity, "pref_velocity")?;
        let i = self.handles.get(handle)?;
        self.agents.pref_velocity[i] = velocity;
        Ok(())
    }

    /// The parameters of an agent.
    pub fn agent_params(&self, handle: AgentHandle) -> Result<AgentParams, NoSuchAgent> {
        Ok(self.agents.params[self.handles.get(handle)?])
    }

    /// Changes the parameters of an agent.
    pub fn set_agent_params(
        &mut self,
        handle: AgentHandle,
        params: &AgentParams,
    ) -> Result<(), AgentError> {
        params.validate()?;
        let i = self.handles.get(handle)?;
        self.agents.set_params(i, params);
        self.agents_changed();
        Ok(())
    }

    /// Pauses an agent, or lets it go on: a paused agent stands still whatever its
    /// preferred velocity, and the agents round it avoid it as a static one (see
    /// [`AgentParams::paused`]). Pausing stops it at once (its velocity becomes zero).
    pub fn set_paused(&mut self, handle: AgentHandle, paused: bool) -> Result<(), NoSuchAgent> {
        let i = self.handles.get(handle)?;
        let params = AgentParams {
            paused,
            ..self.agents.params[i]
        };
        self.agents.set_params(i, &params);
        if paused {
            self.agents.velocity[i] = Vec2::ZERO;
        }
        self.agents_changed();
        Ok(())
    }

    /// The avoidance priority of an agent (default 1).
    pub fn priority(&self, handle: AgentHandle) -> Result<f32, NoSuchAgent> {
        Ok(self.agents.params[self.handles.get(handle)?].priority)
    }

    /// Sets how much of the avoidance an agent takes on, in Throng mode: against another
    /// agent its share is `theirs / (mine + theirs)`, so a priority agent yields less (an
    /// agent of priority 0 yields entirely, unless the other is 0 too). Default 1.
    pub fn set_priority(&mut self, handle: AgentHandle, priority: f32) -> Result<(), AgentError> {
        let i = self.handles.get(handle)?;
        let params = AgentParams {
            priority,
            ..self.agents.params[i]
        };
        params.validate()?;
        self.agents.set_params(i, &params);
        self.agents_changed();
        Ok(())
    }

    /// The avoidance layers of an agent and the layers it avoids.
    pub fn layers(&self, handle: AgentHandle) -> Result<(u32, u32), NoSuchAgent> {
        let p = &self.agents.params[self.handles.get(handle)?];
        Ok((p.layer, p.avoid_mask))
    }

    /// Puts an agent in the avoidance layers `layer` (a bit set) and makes it avoid only
    /// agents in a layer of `avoid_mask`. Default: layer 1, avoiding every layer. Layers
    /// apply in both modes (RVO2 has none; with the defaults nothing changes).
    pub fn set_layers(
        &mut self,
        handle: AgentHandle,
        layer: u32,
        avoid_mask: u32,
    ) -> Result<(), NoSuchAgent> {
        let i = self.handles.get(handle)?;
        let params = AgentParams {
            layer,
            avoid_mask,
            ..self.agents.params[i]
        };
        self.agents.set_params(i, &params);
        self.agents_changed();
        Ok(())
    }

    /// Handles of all agents, in the order of [`World::positions`].
    pub fn handles(&self) -> impl ExactSizeIterator<Item = AgentHandle> + '_ {
        self.agents.slot.iter().map(|&s| self.handles.handle_of(s))
    }

    /// Positions of all agents, m, in the order of [`World::handles`].
    pub fn positions(&self) -> &[Vec2] {
        &self.agents.position
    }

    /// Velocities of all agents, m/s, in the order of [`World::handles`].
    pub fn velocities(&self) -> &[Vec2] {
        &self.agents.velocity
    }

    /// Radii of all agents, m, in the order of [`World::handles`].
    pub fn radii(&self) -> &[f32] {
        &self.agents.radius
    }

    /// Preferred velocities of all agents, m/s, in the order of [`World::handles`].
    pub fn pref_velocities(&self) -> &[Vec2] {
        &self.agents.pref_velocity
    }

    /// Sets the preferred velocities (m/s) of the agents at positions
    /// `first..first + velocities.len()` in the order of [`World::handles`]: many at once,
    /// for a navigation layer. Each is checked as by [`World::set_pref_velocity`]; all or
    /// nothing.
    ///
    /// ```
    /// use throng_core::{glam::Vec2, World};
    ///
    /// let mut world = World::default();
    /// for x in [0.0, 5.0, 10.0] {
    ///     world.add_agent(Vec2::new(x, 0.0))?;
    /// }
    /// world.set_pref_velocities(1, &[Vec2::X, Vec2::Y])?;
    /// assert_eq!(world.pref_velocities(), &[Vec2::ZERO, Vec2::X, Vec2::Y]);
    /// assert!(world.set_pref_velocities(0, &[Vec2::new(f32::NAN, 0.0)]).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`AgentError::BeyondLast`] if the range reaches past the last agent;
    /// [`AgentError::NonFiniteAt`], naming the first agent whose value is NaN, infinite or
    /// beyond ±[`limits::VELOCITY`] m/s in a component. Nothing is changed then.
    pub fn set_pref_velocities(
        &mut self,
        first: usize,
        velocities: &[Vec2],
    ) -> Result<(), AgentError> {
        let agents = self.agents.len();
        let end = first
            .checked_add(velocities.len())
            .filter(|&end| end <= agents)
            .ok_or(AgentError::BeyondLast {
                first,
                len: velocities.len(),
                agents,
            })?;
        if let Some(k) = velocities
            .iter()
            .position(|v| velocity_ok(*v, "pref_velocity").is_err())
        {
            let index = first + k;
            return Err(AgentError::NonFiniteAt {
                what: "pref_velocity",
                index,
                handle: self.handles.handle_of(self.agents.slot[index]),
            });
        }
        self.agents.pref_velocity[first..end].copy_from_slice(velocities);
        Ok(())
    }

    /// Adds an obstacle; see [`ObstacleKind`] for winding rules. The handle stays valid
    /// until the obstacle is removed.
    pub fn add_obstacle(
        &mut self,
        vertices: &[Vec2],
        kind: ObstacleKind,
    ) -> Result<ObstacleHandle, ObstacleError> {
        self.obstacles.add(vertices, kind)
    }

    /// Adds many obstacles at once, building the obstacle index once (far faster than one
    /// [`World::add_obstacle`] after another for thousands of them). Either all are added
    /// or, on an error, none: the error names the polygon's position in `polygons`.
    /// Returns their handles, in order.
    pub fn add_obstacles<'a>(
        &mut self,
        polygons: impl IntoIterator<Item = (&'a [Vec2], ObstacleKind)>,
    ) -> Result<Vec<ObstacleHandle>, (usize, ObstacleError)> {
        self.obstacles.add_all(polygons)
    }

    /// Removes an obstacle (a door opening). Agents avoid it no more from the next step.
    pub fn remove_obstacle(&mut self, obstacle: ObstacleHandle) -> Result<(), ObstacleEditError> {
        self.obstacles.remove(obstacle)
    }

    /// Gives an obstacle a new outline (a door moving), checked like a new one of the same
    /// kind; it keeps its handle.
    pub fn set_obstacle_vertices(
        &mut self,
        obstacle: ObstacleHandle,
        vertices: &[Vec2],
    ) -> Result<(), ObstacleEditError> {
        self.obstacles.set_vertices(obstacle, vertices)
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &ObstacleSet {
        &self.obstacles
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Simulated time so far, s: the sum of the time steps actually taken (steps × the
    /// time step while it has not changed).
    pub fn time(&self) -> f64 {
        let (time, steps) = self.time_base;
        time + (self.steps - steps) as f64 * self.params.time_step as f64
    }

    /// Advances the world by one time step.
    ///
    /// Runs on the current rayon thread pool; to choose the number of threads, call it
    /// inside `pool.install(|| world.step())`. The result is bitwise the same whatever the
    /// number of threads.
    pub fn step(&mut self) {
        pipeline::step(
            &mut self.agents,
            &self.obstacles,
            &mut self.grid,
            &self.params,
            &mut self.buffers,
        );
        self.steps += 1;
        self.index_stale = false;
        self.query_index = std::sync::OnceLock::new();
    }

    /// The agent neighbours that the next step will consider for `handle`, nearest first,
    /// on a read-only world. The first query after a change or a step indexes the agents
    /// (as the step does); later queries until the next change share that index.
    pub fn agent_neighbors(&self, handle: AgentHandle) -> Result<Vec<AgentHandle>, NoSuchAgent> {
        let i = self.handles.get(handle)?;
        let grid = self.query_index.get_or_init(|| {
            let mut grid = Grid::new();
            pipeline::rebuild_index(&self.agents, &mut grid);
            grid
        });
        let e = grid.entry_of_agent()[i] as usize;
        let mut scratch = Scratch::default();
        pipeline::find_neighbors(&self.agents, &self.obstacles, grid, e, &mut scratch);
        let agent_of_entry = grid.agent_of_entry();
        Ok(scratch
            .agent_neighbors
            .iter()
            .map(|n| {
                let j = agent_of_entry[n.entry as usize] as usize;
                self.handles.handle_of(self.agents.slot[j])
            })
            .collect())
    }

    /// Marks the neighbour indexes stale: agents were added, removed, moved or changed.
    fn agents_changed(&mut self) {
        self.index_stale = true;
        self.query_index = std::sync::OnceLock::new();
    }

    /// The agents whose centres lie within `radius` (m) of `center`, nearest first (ties in
    /// the order the agents were added), on a read-only world. After a step this asks the
    /// step's own neighbour index, allowing for how far agents moved since it was built;
    /// after agents were added, removed or moved by hand since, it scans every agent.
    pub fn agents_within(&self, center: Vec2, radius: f32) -> Vec<AgentHandle> {
        let mut found: Vec<(f32, u32, usize)> = Vec::new();
        if !(center.is_finite() && radius >= 0.0) {
            return Vec::new();
        }
        let radius_sq = radius * radius;
        if self.index_stale {
            for (i, p) in self.agents.position.iter().enumerate() {
                let d = abs_sq(*p - center);
                if d <= radius_sq {
                    found.push((d, self.agents.seq[i], i));
                }
            }
        } else {
            // Since the index was built an agent moved by at most its step and a capped push
            // of the same length.
            let moved = 2.0 * self.agents.summary().fastest * self.params.time_step * 1.001;
            let entries = self.grid.entries();
            let agent_of_entry = self.grid.agent_of_entry();
            self.grid
                .for_each_run_near(center, radius, moved, |start, end| {
                    for e in start..end {
                        let d = abs_sq(entries[e].position - center);
                        if d <= radius_sq {
                            let i = agent_of_entry[e] as usize;
                            found.push((d, self.agents.seq[i], i));
                        }
                    }
                });
        }
        found.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        found
            .into_iter()
            .map(|(_, _, i)| self.handles.handle_of(self.agents.slot[i]))
            .collect()
    }

    /// The handle of the agent at column position `i`.
    #[cfg(feature = "serde")]
    pub(crate) fn handle_at(&self, i: usize) -> AgentHandle {
        self.handles.handle_of(self.agents.slot[i])
    }

    /// The agent handles' slot generations and free list, and the world's identity.
    #[cfg(feature = "serde")]
    pub(crate) fn handle_parts(&self) -> (Vec<u32>, Vec<u32>, u32) {
        let (generations, free) = self.handles.generations_and_free();
        (generations, free, self.handles.world())
    }

    /// The next insertion number, the step count, and the time base (s, step).
    #[cfg(feature = "serde")]
    pub(crate) fn clock_parts(&self) -> (u32, u64, (f64, u64)) {
        (self.next_seq, self.steps, self.time_base)
    }

    /// Fills an empty world from a snapshot's parts: `obstacles`, agent `handles` (whose
    /// live handle of position `i` is agent `i`'s), the agents in column order as
    /// (position, velocity, preferred velocity, parameters, insertion number, handle slot),
    /// and the
    /// clock. Every value is checked as adding the agent would check it.
    #[cfg(feature = "serde")]
    pub(crate) fn restore(
        &mut self,
        obstacles: ObstacleSet,
        handles: HandleMap,
        agents: Vec<(Vec2, Vec2, Vec2, AgentParams, u32, u32)>,
        (next_seq, steps, time_base): (u32, u64, (f64, u64)),
    ) -> Result<(), String> {
        if !(time_base.0.is_finite() && time_base.0 >= 0.0 && time_base.1 <= steps) {
            return Err(format!(
                "time base {time_base:?} does not fit {steps} steps"
            ));
        }
        for (i, &(p, v, pref, params, seq, slot)) in agents.iter().enumerate() {
            let checked = position_ok(p)
                .and_then(|_| velocity_ok(v, "velocity"))
                .and_then(|_| velocity_ok(pref, "preferred velocity"))
                .and_then(|_| params.validate().map_err(AgentError::from));
            checked.map_err(|e| format!("agents[{i}]: {e}"))?;
            self.agents.push(p, &params, seq, slot);
            self.agents.velocity[i] = v;
            self.agents.pref_velocity[i] = pref;
        }
        self.agents.out_of_seq_order = self.agents.seq.windows(2).any(|w| w[0] > w[1]);
        self.obstacles = obstacles;
        self.handles = handles;
        self.next_seq = next_seq;
        self.steps = steps;
        self.time_base = time_base;
        self.agents_changed();
        Ok(())
    }

    /// Read access to the columns, for tools that process all agents at once.
    pub fn columns(&self) -> &AgentColumns {
        &self.agents
    }
}
