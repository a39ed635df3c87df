//! What a run knows about each agent that took part: where and when it entered, when it
//! arrived or left, how far it walked, and whether it ever stalled or touched an obstacle.

use glam::Vec2;
use throng_core::{AgentHandle, World};
use throng_nav::Goal;
use throng_scene::Scene;

/// What the simulation knows about one agent, spawned or from the scene.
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

/// Maps world handles to indices into the records.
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

/// Every agent's record, in order of appearance, and which world handle is which record.
#[derive(Clone, Debug, Default)]
pub(crate) struct Records {
    index: HandleIndex,
    agents: Vec<AgentRecord>,
    /// The id the next spawned agent gets.
    next_id: u32,
}

impl Records {
    /// The records of a scene's agents, whose world handles are `handles` (in id order).
    pub(crate) fn of_scene(scene: &Scene, handles: &[AgentHandle]) -> Self {
        let mut records = Records {
            next_id: scene.agents.iter().map(|a| a.id + 1).max().unwrap_or(0),
            ..Records::default()
        };
        for (spec, &handle) in scene.agents.iter().zip(handles) {
            records.index.insert(handle, records.agents.len());
            records.agents.push(AgentRecord::new(
                spec.id,
                spec.position,
                spec.params.radius,
                spec.plan.goals.clone(),
                0,
            ));
        }
        records
    }

    /// Records a spawned agent, with the next free id, entering in state `step`; returns
    /// its record's index.
    pub(crate) fn push_spawned(
        &mut self,
        handle: AgentHandle,
        start: Vec2,
        radius: f32,
        goals: Vec<Goal>,
        step: u64,
    ) -> usize {
        let k = self.agents.len();
        self.index.insert(handle, k);
        self.agents
            .push(AgentRecord::new(self.next_id, start, radius, goals, step));
        self.next_id += 1;
        k
    }

    /// Every record, in order of appearance.
    pub(crate) fn all(&self) -> &[AgentRecord] {
        &self.agents
    }

    /// The record at `index` (in order of appearance).
    pub(crate) fn at(&self, index: usize) -> Option<&AgentRecord> {
        self.agents.get(index)
    }

    /// The record of the agent with `handle`, if it is one of the run's.
    pub(crate) fn get(&self, handle: AgentHandle) -> Option<&AgentRecord> {
        self.index.get(handle).and_then(|r| self.agents.get(r))
    }

    /// The record of the agent with `handle`, to update.
    pub(crate) fn get_mut(&mut self, handle: AgentHandle) -> Option<&mut AgentRecord> {
        self.index.get(handle).and_then(|r| self.agents.get_mut(r))
    }

    /// Forgets `handle` (its agent left the world); its record stays.
    pub(crate) fn forget(&mut self, handle: AgentHandle) {
        self.index.remove(handle);
    }

    /// Adds the last step's movement to the walked distance of every agent that had not
    /// arrived before it (so the step that brings an agent to its goal, or to an exit that
    /// removes it, still counts). Returns the fastest any agent moved over the step, m/s.
    pub(crate) fn track_walking(&mut self, world: &World, time_step: f64) -> f64 {
        let mut fastest = 0.0f64;
        for (h, &p) in world.handles().zip(world.positions()) {
            if let Some(agent) = self.get_mut(h) {
                let moved = p.distance(agent.last_position) as f64;
                if agent.arrival_step.is_none() {
                    agent.walked += moved;
                }
                fastest = fastest.max(moved / time_step);
                agent.last_position = p;
            }
        }
        fastest
    }
}
