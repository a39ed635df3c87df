//! [`AgentMap`]: data of any type kept beside a world's agents, keyed by their handles.

use crate::handle::AgentHandle;
use rayon::prelude::*;

/// A side table: one value per agent, keyed by [`AgentHandle`], in O(1) (a vector indexed
/// by the handle's index, which checks the generation). A stale handle, or one whose slot
/// now holds a newer agent, finds nothing. Navigation plans, per-agent records and a
/// game's own data all live in one of these beside the world, instead of in maps of their
/// own.
///
/// Iteration goes by handle index, so it is the same on every run.
///
/// ```
/// use throng_core::{glam::Vec2, AgentMap, World};
///
/// let mut world = World::default();
/// let a = world.add_agent(Vec2::ZERO)?;
/// let mut names = AgentMap::new();
/// names.insert(a, "Ada");
/// assert_eq!(names.get(a), Some(&"Ada"));
/// world.remove_agent(a)?;
/// let b = world.add_agent(Vec2::ONE)?; // reuses a's slot, with a new generation
/// assert_eq!(names.get(b), None);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        from = "Vec<Option<(u32, T)>>",
        into = "Vec<Option<(u32, T)>>",
        bound(
            serialize = "T: Clone + serde::Serialize",
            deserialize = "T: serde::Deserialize<'de>"
        )
    )
)]
pub struct AgentMap<T> {
    /// By handle index: the generation the value belongs to, and the value.
    slots: Vec<Option<(u32, T)>>,
    len: usize,
}

/// Written as its slots alone; the count is recomputed when read.
impl<T> From<Vec<Option<(u32, T)>>> for AgentMap<T> {
    fn from(slots: Vec<Option<(u32, T)>>) -> Self {
        let len = slots.iter().filter(|s| s.is_some()).count();
        AgentMap { slots, len }
    }
}

impl<T> From<AgentMap<T>> for Vec<Option<(u32, T)>> {
    fn from(map: AgentMap<T>) -> Self {
        map.slots
    }
}

impl<T> Default for AgentMap<T> {
    fn default() -> Self {
        AgentMap {
            slots: Vec::new(),
            len: 0,
        }
    }
}

impl<T> AgentMap<T> {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the table holds nothing.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Sets the value of `agent`, returning the one it replaces (of the same agent).
    pub fn insert(&mut self, agent: AgentHandle, value: T) -> Option<T> {
        let (index, generation) = agent.into_raw_parts();
        let index = index as usize;
        if self.slots.len() <= index {
            self.slots.resize_with(index + 1, || None);
        }
        let old = self.slots[index].replace((generation, value));
        match old {
            Some((g, v)) if g == generation => Some(v),
            Some(_) => None,
            None => {
                self.len += 1;
                None
            }
        }
    }

    /// The value of `agent`, if it has one.
    pub fn get(&self, agent: AgentHandle) -> Option<&T> {
        let (index, generation) = agent.into_raw_parts();
        match self.slots.get(index as usize) {
            Some(Some((g, v))) if *g == generation => Some(v),
            _ => None,
        }
    }

    /// The value of `agent`, mutably.
    pub fn get_mut(&mut self, agent: AgentHandle) -> Option<&mut T> {
        let (index, generation) = agent.into_raw_parts();
        match self.slots.get_mut(index as usize) {
            Some(Some((g, v))) if *g == generation => Some(v),
            _ => None,
        }
    }

    /// Whether `agent` has a value.
    pub fn contains(&self, agent: AgentHandle) -> bool {
        self.get(agent).is_some()
    }

    /// Removes and returns the value of `agent`.
    pub fn remove(&mut self, agent: AgentHandle) -> Option<T> {
        let (index, generation) = agent.into_raw_parts();
        let slot = self.slots.get_mut(index as usize)?;
        match slot {
            Some((g, _)) if *g == generation => {
                self.len -= 1;
                slot.take().map(|(_, v)| v)
            }
            _ => None,
        }
    }

    /// Every (handle, value), by handle index.
    pub fn iter(&self) -> impl Iterator<Item = (AgentHandle, &T)> + '_ {
        self.slots.iter().enumerate().filter_map(|(i, s)| {
            s.as_ref()
                .map(|(g, v)| (AgentHandle::from_raw_parts(i as u32, *g), v))
        })
    }

    /// Every (handle, value), by handle index, mutably.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = (AgentHandle, &mut T)> + '_ {
        self.slots.iter_mut().enumerate().filter_map(|(i, s)| {
            s.as_mut()
                .map(|(g, v)| (AgentHandle::from_raw_parts(i as u32, *g), v))
        })
    }

    /// Every (handle, value), mutably, as a parallel iterator (rayon): each value is
    /// visited once, on whatever thread, so what is done to one must not depend on another.
    pub fn par_iter_mut(&mut self) -> impl ParallelIterator<Item = (AgentHandle, &mut T)> + '_
    where
        T: Send,
    {
        self.slots.par_iter_mut().enumerate().filter_map(|(i, s)| {
            s.as_mut()
                .map(|(g, v)| (AgentHandle::from_raw_parts(i as u32, *g), v))
        })
    }

    /// Keeps only the values for which `keep` says so.
    pub fn retain(&mut self, mut keep: impl FnMut(AgentHandle, &mut T) -> bool) {
        for (i, slot) in self.slots.iter_mut().enumerate() {
            if let Some((g, v)) = slot {
                if !keep(AgentHandle::from_raw_parts(i as u32, *g), v) {
                    *slot = None;
                    self.len -= 1;
                }
            }
        }
    }

    /// Removes everything, keeping the memory.
    pub fn clear(&mut self) {
        self.slots.iter_mut().for_each(|s| *s = None);
        self.len = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn h(index: u32, generation: u32) -> AgentHandle {
        AgentHandle::from_raw_parts(index, generation)
    }

    #[test]
    fn values_follow_their_handle_and_never_a_newer_agent() {
        let mut m = AgentMap::new();
        assert_eq!(m.insert(h(3, 1), 'a'), None);
        assert_eq!(m.insert(h(0, 1), 'b'), None);
        assert_eq!(m.len(), 2);
        assert_eq!(m.insert(h(3, 1), 'c'), Some('a'));
        assert_eq!(m.get(h(3, 1)), Some(&'c'));
        // The slot's next agent is somebody else.
        assert_eq!(m.get(h(3, 2)), None);
        assert_eq!(m.remove(h(3, 2)), None);
        assert_eq!(m.insert(h(3, 2), 'd'), None, "not the same agent");
        assert_eq!(m.len(), 2);
        assert_eq!(m.get(h(3, 1)), None);
        let all: Vec<_> = m.iter().map(|(k, v)| (k.into_raw_parts(), *v)).collect();
        assert_eq!(all, [((0, 1), 'b'), ((3, 2), 'd')]);
        m.retain(|_, v| *v != 'b');
        assert_eq!(m.len(), 1);
        assert_eq!(m.remove(h(3, 2)), Some('d'));
        assert!(m.is_empty());
        assert_eq!(m.get(AgentHandle::invalid()), None);
    }
}
