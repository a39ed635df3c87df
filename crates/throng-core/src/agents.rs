//! The agent columns: the state the step moves in one `Vec` per quantity (structure of
//! arrays), and each agent's parameters in one `Vec` of [`AgentParams`].
//!
//! Column position `i` of every vector belongs to the same agent. Positions are dense: a
//! removal moves the last agent into the hole (swap-remove), so iteration never skips. Only
//! the [`World`](crate::World) adds and removes agents, through its handles; everyone else
//! reads.
//!
//! Positions and velocities, which every stage streams over, are columns of their own. The
//! parameters are read together, once per agent and stage (radius, speed, horizons,
//! priority, layers), so they are kept side by side as one record per agent: a new
//! parameter is a field of [`AgentParams`] and nothing here. (Radii are also a column,
//! derived from the parameters, for the code that streams over them.) What the step needs of them
//! for all agents at once (the widest neighbour range, the largest radius, whether any
//! agent uses layers) is summarised when they change, not recomputed every step.

use crate::params::AgentParams;
use glam::Vec2;

/// Agents stored column by column. Read through its accessors; the world owns and changes
/// it.
#[derive(Clone, Debug, Default)]
pub struct AgentColumns {
    pub(crate) position: Vec<Vec2>,
    pub(crate) velocity: Vec<Vec2>,
    pub(crate) pref_velocity: Vec<Vec2>,
    pub(crate) params: Vec<AgentParams>,
    /// `params[i].radius`, as a column of its own for the code that streams over radii
    /// (the grid, the separation, range sensors, metrics); kept by the three methods that
    /// change `params`.
    pub(crate) radius: Vec<f32>,
    /// Insertion order, unique per world (renumbered densely, keeping the order, should it
    /// ever run out of `u32`): breaks exact distance ties between neighbours so results
    /// never depend on where an agent sits in the columns.
    pub(crate) seq: Vec<u32>,
    /// Handle slot of each agent.
    pub(crate) slot: Vec<u32>,
    /// Whether a removal has left the columns out of insertion order (`seq` no longer
    /// ascending), so that the grid must order each cell's agents itself.
    pub(crate) out_of_seq_order: bool,
    /// What the step needs of all parameters at once, or `None` after a change.
    summary: Option<ParamSummary>,
}

/// What the step needs of every agent's parameters at once.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct ParamSummary {
    /// The widest neighbour range, m.
    pub widest_range: f32,
    /// The most neighbours any agent avoids.
    pub most_neighbors: u32,
    /// The largest radius, m.
    pub widest_radius: f32,
    /// The largest `max_speed`, m/s.
    pub fastest: f32,
    /// Whether any agent uses layers other than the defaults.
    pub uses_layers: bool,
    /// Whether any agent is kinematic.
    pub any_kinematic: bool,
}

impl AgentColumns {
    /// Number of agents.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are no agents.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Positions, m.
    pub fn positions(&self) -> &[Vec2] {
        &self.position
    }

    /// Velocities after the last step, m/s.
    pub fn velocities(&self) -> &[Vec2] {
        &self.velocity
    }

    /// Preferred velocities, m/s.
    pub fn pref_velocities(&self) -> &[Vec2] {
        &self.pref_velocity
    }

    /// Every agent's parameters.
    pub fn params(&self) -> &[AgentParams] {
        &self.params
    }

    /// Radii, m.
    pub fn radii(&self) -> &[f32] {
        &self.radius
    }

    /// Insertion orders (unique; the tie-breaker of neighbour queries).
    pub fn insertion_orders(&self) -> &[u32] {
        &self.seq
    }

    /// Appends an agent; returns its column position.
    pub(crate) fn push(
        &mut self,
        position: Vec2,
        params: &AgentParams,
        seq: u32,
        slot: u32,
    ) -> usize {
        self.position.push(position);
        self.velocity.push(Vec2::ZERO);
        self.pref_velocity.push(Vec2::ZERO);
        self.params.push(*params);
        self.radius.push(params.radius);
        self.seq.push(seq);
        self.slot.push(slot);
        self.summary = None;
        self.len() - 1
    }

    /// Removes the agent at `i` by moving the last agent into its place. Returns the slot
    /// of the moved agent, if one moved.
    pub(crate) fn swap_remove(&mut self, i: usize) -> Option<u32> {
        self.position.swap_remove(i);
        self.velocity.swap_remove(i);
        self.pref_velocity.swap_remove(i);
        self.params.swap_remove(i);
        self.radius.swap_remove(i);
        self.seq.swap_remove(i);
        self.slot.swap_remove(i);
        self.summary = None;
        let moved = (i < self.len()).then(|| self.slot[i]);
        // The last agent, the newest, now sits before older ones.
        self.out_of_seq_order |= moved.is_some();
        moved
    }

    /// Overwrites the parameters of the agent at `i`.
    pub(crate) fn set_params(&mut self, i: usize, p: &AgentParams) {
        self.params[i] = *p;
        self.radius[i] = p.radius;
        self.summary = None;
    }

    /// What the step needs of all parameters at once: kept from the last
    /// [`AgentColumns::refresh_summary`], or computed now if they changed since.
    pub(crate) fn summary(&self) -> ParamSummary {
        self.summary.unwrap_or_else(|| self.summarise())
    }

    /// Computes and keeps the summary if the parameters changed (the step calls this
    /// first, so that its stages read it for free).
    pub(crate) fn refresh_summary(&mut self) {
        if self.summary.is_none() {
            self.summary = Some(self.summarise());
        }
    }

    fn summarise(&self) -> ParamSummary {
        self.params
            .iter()
            .fold(ParamSummary::default(), |s, p| ParamSummary {
                widest_range: s.widest_range.max(p.neighbor_dist),
                most_neighbors: s.most_neighbors.max(p.max_neighbors),
                widest_radius: s.widest_radius.max(p.radius),
                fastest: s.fastest.max(p.max_speed),
                uses_layers: s.uses_layers || !p.default_layers(),
                any_kinematic: s.any_kinematic || p.kinematic,
            })
    }
}
