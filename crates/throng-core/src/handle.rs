//! Generational agent handles and the map from handles to column slots.

use std::fmt;

/// A handle to an agent: an index and a generation, and the identity of the world that
/// gave it out.
///
/// When an agent is removed its index may be given to a later agent, but with a new
/// generation, so the old handle is refused (never aliased to the newcomer). A world
/// refuses the handles other worlds gave out (a clone or a restored snapshot of a world is
/// the same world). Handles compare, hash and print by index and generation alone, so the
/// same scene built twice gives equal handles; a handle made from raw parts (read back
/// from a file, say) names no world and is taken by any.
#[derive(Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AgentHandle {
    index: u32,
    generation: u32,
    /// The world that gave it out (0: none in particular).
    #[cfg_attr(feature = "serde", serde(skip))]
    world: u32,
}

impl PartialEq for AgentHandle {
    fn eq(&self, other: &Self) -> bool {
        self.into_raw_parts() == other.into_raw_parts()
    }
}

impl Eq for AgentHandle {}

impl std::hash::Hash for AgentHandle {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.into_raw_parts().hash(state);
    }
}

impl PartialOrd for AgentHandle {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for AgentHandle {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.into_raw_parts().cmp(&other.into_raw_parts())
    }
}

impl fmt::Debug for AgentHandle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("AgentHandle")
            .field("index", &self.index)
            .field("generation", &self.generation)
            .finish()
    }
}

/// A world identity no world of this process has had (never 0).
pub(crate) fn next_world_id() -> u32 {
    static NEXT: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
        .max(1)
}

impl AgentHandle {
    /// Builds a handle from its parts, e.g. after a round trip through a file. It names no
    /// world in particular: any world takes it.
    pub const fn from_raw_parts(index: u32, generation: u32) -> Self {
        AgentHandle {
            index,
            generation,
            world: 0,
        }
    }

    /// The index and the generation.
    pub const fn into_raw_parts(self) -> (u32, u32) {
        (self.index, self.generation)
    }

    /// A handle that no world ever gives out.
    pub const fn invalid() -> Self {
        AgentHandle::from_raw_parts(u32::MAX, 0)
    }
}

impl fmt::Display for AgentHandle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "agent {}v{}", self.index, self.generation)
    }
}

/// The handle is stale (its agent was removed) or was never given out by this world.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NoSuchAgent(pub AgentHandle);

impl fmt::Display for NoSuchAgent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // (Removed, or given out by another world.)
        write!(
            f,
            "no such agent: {} (removed, or from another world)",
            self.0
        )
    }
}

impl std::error::Error for NoSuchAgent {}

const FREE: u32 = u32::MAX;

#[derive(Clone, Copy, Debug)]
struct Slot {
    generation: u32,
    /// Position in the columns, or `FREE`.
    dense: u32,
}

/// Maps handles to positions in the agent columns; O(1) insert, remove and lookup.
#[derive(Clone, Debug, Default)]
pub(crate) struct HandleMap {
    slots: Vec<Slot>,
    free: Vec<u32>,
    /// The identity stamped on the handles given out, and required of those taken (0:
    /// none; handles of any world are taken).
    world: u32,
}

impl HandleMap {
    /// An empty map for the world `world` (0 for none in particular).
    pub fn for_world(world: u32) -> Self {
        HandleMap {
            world,
            ..HandleMap::default()
        }
    }

    /// The world identity the map stamps and checks.
    #[cfg(feature = "serde")]
    pub fn world(&self) -> u32 {
        self.world
    }

    /// Allocates a handle for an agent stored at `dense`.
    pub fn insert(&mut self, dense: u32) -> AgentHandle {
        if let Some(index) = self.free.pop() {
            let slot = &mut self.slots[index as usize];
            slot.dense = dense;
            AgentHandle {
                index,
                generation: slot.generation,
                world: self.world,
            }
        } else {
            let index = self.slots.len() as u32;
            self.slots.push(Slot {
                generation: 1,
                dense,
            });
            AgentHandle {
                index,
                generation: 1,
                world: self.world,
            }
        }
    }

    /// The column position of a live handle.
    pub fn get(&self, handle: AgentHandle) -> Result<usize, NoSuchAgent> {
        let foreign = handle.world != 0 && self.world != 0 && handle.world != self.world;
        if foreign {
            return Err(NoSuchAgent(handle));
        }
        match self.slots.get(handle.index as usize) {
            Some(slot) if slot.dense != FREE && slot.generation == handle.generation => {
                Ok(slot.dense as usize)
            }
            _ => Err(NoSuchAgent(handle)),
        }
    }

    /// Frees a live handle's slot and returns its column position.
    pub fn remove(&mut self, handle: AgentHandle) -> Result<usize, NoSuchAgent> {
        let dense = self.get(handle)?;
        let slot = &mut self.slots[handle.index as usize];
        slot.dense = FREE;
        // A slot whose generation would wrap is retired, never handed out again: after
        // 2³² reuses a long-removed handle would otherwise name a new agent.
        if slot.generation == u32::MAX {
            return Ok(dense);
        }
        slot.generation += 1;
        self.free.push(handle.index);
        Ok(dense)
    }

    /// Records that the agent with slot `index` now lives at `dense`.
    pub fn relocate(&mut self, index: u32, dense: u32) {
        self.slots[index as usize].dense = dense;
    }

    /// Each slot's generation, and the free slots in the order they will be reused (last
    /// first): with the live handles, everything the map is.
    #[cfg(feature = "serde")]
    pub fn generations_and_free(&self) -> (Vec<u32>, Vec<u32>) {
        (
            self.slots.iter().map(|s| s.generation).collect(),
            self.free.clone(),
        )
    }

    /// The map whose slots have `generations`, whose free list is `free`, and whose live
    /// handles are `live` (the handle of column position `i` is `live[i]`). Refused, with
    /// the reason, unless every slot is exactly one of live, free or retired (generation
    /// `u32::MAX`, never reused).
    #[cfg(feature = "serde")]
    pub fn from_parts(
        generations: Vec<u32>,
        free: Vec<u32>,
        live: &[AgentHandle],
        world: u32,
    ) -> Result<HandleMap, String> {
        let mut slots: Vec<Slot> = generations
            .iter()
            .map(|&generation| Slot {
                generation,
                dense: FREE,
            })
            .collect();
        let mut state = vec![0u8; slots.len()];
        for (dense, h) in live.iter().enumerate() {
            let slot = slots
                .get_mut(h.index as usize)
                .ok_or_else(|| format!("{h} names slot {} of {}", h.index, generations.len()))?;
            if slot.generation != h.generation || state[h.index as usize] != 0 {
                return Err(format!("{h} is not the live handle of its slot"));
            }
            slot.dense = dense as u32;
            state[h.index as usize] = 1;
        }
        for &index in &free {
            match state.get(index as usize) {
                Some(0) if slots[index as usize].generation != u32::MAX => {
                    state[index as usize] = 2
                }
                _ => {
                    return Err(format!(
                        "free slot {index} is live, retired, repeated or missing"
                    ))
                }
            }
        }
        if let Some(k) =
            (0..slots.len()).find(|&k| state[k] == 0 && slots[k].generation != u32::MAX)
        {
            return Err(format!("slot {k} is neither live, free nor retired"));
        }
        Ok(HandleMap { slots, free, world })
    }

    /// The handle of a slot that is live.
    pub fn handle_of(&self, index: u32) -> AgentHandle {
        AgentHandle {
            index,
            generation: self.slots[index as usize].generation,
            world: self.world,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn removed_handle_is_refused_and_never_aliased() {
        let mut map = HandleMap::default();
        let a = map.insert(0);
        assert_eq!(map.get(a), Ok(0));
        assert_eq!(map.remove(a), Ok(0));
        assert_eq!(map.get(a), Err(NoSuchAgent(a)));
        let b = map.insert(0);
        assert_eq!(a.into_raw_parts().0, b.into_raw_parts().0, "slot reused");
        assert_ne!(a, b);
        assert!(map.get(a).is_err());
        assert_eq!(map.get(b), Ok(0));
        assert!(map.remove(a).is_err());
        assert!(map.get(AgentHandle::invalid()).is_err());
    }

    #[test]
    fn a_slot_whose_generation_would_wrap_is_retired() {
        let mut map = HandleMap::default();
        let a = map.insert(0);
        map.slots[a.into_raw_parts().0 as usize].generation = u32::MAX;
        let last = map.handle_of(a.into_raw_parts().0);
        assert_eq!(map.remove(last), Ok(0));
        assert!(map.get(last).is_err());
        // The next agent gets a fresh slot, and the retired one never comes back.
        let b = map.insert(0);
        assert_ne!(b.into_raw_parts().0, last.into_raw_parts().0);
        assert_eq!(b.into_raw_parts().1, 1);
        assert!(map.get(last).is_err());
        assert!(map.remove(last).is_err());
    }
}
