//! Snapshots of a [`World`] with serde (feature `serde`): everything that decides its
//! future — parameters, agents in column order with their handles and insertion order,
//! obstacles with their handles, the handles' free lists, the step count and the time — and
//! nothing that is rebuilt (the neighbour grid, the obstacle indexes, working memory).
//!
//! A restored world steps bitwise as the saved one would have: agents keep their column
//! positions and insertion order, obstacles their order (so their vertex numbers), and
//! every query whose answer could depend on an index's shape breaks ties by number.
//!
//! Reading a snapshot validates it as building the world would: parameters and positions
//! in range, obstacles valid polygons, handles consistent. A snapshot that is not the
//! image of a world is refused with the reason, never half-loaded.

use crate::handle::{AgentHandle, HandleMap};
use crate::obstacles::{ObstacleHandle, ObstacleKind, ObstacleSet};
use crate::params::{AgentParams, StepParams};
use crate::world::World;
use glam::Vec2;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// One agent of a snapshot.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct AgentData {
    handle: AgentHandle,
    seq: u32,
    position: Vec2,
    velocity: Vec2,
    pref_velocity: Vec2,
    params: AgentParams,
}

/// One obstacle of a snapshot: its handle, kind and outline as stored.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstacleData {
    handle: ObstacleHandle,
    kind: ObstacleKind,
    vertices: Vec<Vec2>,
}

/// A handle map's slots (their generations) and free list.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct HandleData {
    generations: Vec<u32>,
    free: Vec<u32>,
    /// The identity the handles carry: a restored world (or obstacle set) is the same,
    /// and takes the handles it gave out before it was saved.
    world: u32,
}

/// Everything a world is, in a form serde writes and reads.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WorldData {
    params: StepParams,
    defaults: AgentParams,
    agents: Vec<AgentData>,
    agent_handles: HandleData,
    obstacles: Vec<ObstacleData>,
    obstacle_handles: HandleData,
    next_seq: u32,
    steps: u64,
    /// The time and the step count when the time step last changed, s.
    time_base: (f64, u64),
}

impl Serialize for World {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        WorldData::of(self).serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for World {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let data = WorldData::deserialize(deserializer)?;
        data.into_world().map_err(serde::de::Error::custom)
    }
}

impl WorldData {
    fn of(world: &World) -> Self {
        let a = world.columns();
        let agents = (0..a.len())
            .map(|i| AgentData {
                handle: world.handle_at(i),
                seq: a.seq[i],
                position: a.position[i],
                velocity: a.velocity[i],
                pref_velocity: a.pref_velocity[i],
                params: a.params[i],
            })
            .collect();
        let set = world.obstacles();
        let obstacles = (0..set.len())
            .filter_map(|i| {
                let (kind, vertices) = set.polygon(i)?;
                Some(ObstacleData {
                    handle: set.handle_of(i),
                    kind,
                    vertices: vertices.collect(),
                })
            })
            .collect();
        let (generations, free, id) = world.handle_parts();
        let (obstacle_generations, obstacle_free, obstacle_world) = set.handle_parts();
        let (next_seq, steps, time_base) = world.clock_parts();
        WorldData {
            params: *world.step_params(),
            defaults: *world.agent_defaults(),
            agents,
            agent_handles: HandleData {
                generations,
                free,
                world: id,
            },
            obstacles,
            obstacle_handles: HandleData {
                generations: obstacle_generations,
                free: obstacle_free,
                world: obstacle_world,
            },
            next_seq,
            steps,
            time_base,
        }
    }

    fn into_world(self) -> Result<World, String> {
        let mut world = World::new(self.params).map_err(|e| format!("params: {e}"))?;
        world
            .set_agent_defaults(self.defaults)
            .map_err(|e| format!("defaults: {e}"))?;
        // Obstacles in order, validated as added; then their handles.
        let mut set = ObstacleSet::new();
        for (i, o) in self.obstacles.iter().enumerate() {
            set.add(&o.vertices, o.kind)
                .map_err(|e| format!("obstacles[{i}]: {e}"))?;
        }
        let live: Vec<AgentHandle> = self
            .obstacles
            .iter()
            .map(|o| {
                let (index, generation) = o.handle.into_raw_parts();
                AgentHandle::from_raw_parts(index, generation)
            })
            .collect();
        let handles = HandleMap::from_parts(
            self.obstacle_handles.generations,
            self.obstacle_handles.free,
            &live,
            self.obstacle_handles.world,
        )
        .map_err(|e| format!("obstacle handles: {e}"))?;
        set.restore_handles(handles, &live);
        // Agents in column order, validated as added; then their handles and order.
        let live: Vec<AgentHandle> = self.agents.iter().map(|a| a.handle).collect();
        let (generations, free) = (self.agent_handles.generations, self.agent_handles.free);
        let handles = HandleMap::from_parts(generations, free, &live, self.agent_handles.world)
            .map_err(|e| format!("agent handles: {e}"))?;
        let mut seqs: Vec<u32> = self.agents.iter().map(|a| a.seq).collect();
        seqs.sort_unstable();
        if seqs.windows(2).any(|w| w[0] == w[1]) || seqs.last().is_some_and(|&s| s >= self.next_seq)
        {
            return Err("agents' insertion numbers repeat, or reach next_seq".into());
        }
        let agents = self
            .agents
            .iter()
            .map(|a| {
                let slot = a.handle.into_raw_parts().0;
                (
                    a.position,
                    a.velocity,
                    a.pref_velocity,
                    a.params,
                    a.seq,
                    slot,
                )
            })
            .collect();
        let clock = (self.next_seq, self.steps, self.time_base);
        world.restore(set, handles, agents, clock)?;
        Ok(world)
    }
}
