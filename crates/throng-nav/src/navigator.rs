//! [`Navigator`]: each agent's plan (a goal sequence and what to do on arrival), arrival
//! tracking, and the preferred velocities that follow from them.

use crate::goal::{direct_velocity, Goal, Navigation, OnArrival};
use throng_core::glam::Vec2;
use throng_core::{AgentHandle, World};

/// Where one agent is going and how.
#[derive(Clone, Debug, PartialEq)]
pub struct AgentPlan {
    /// Goals visited in order. Intermediate goals are passed through; `on_arrival` applies
    /// to the last one. An empty sequence means the agent stands still.
    pub goals: Vec<Goal>,
    /// What happens on reaching the last goal.
    pub on_arrival: OnArrival,
    /// How the preferred velocity is found.
    pub navigation: Navigation,
    /// Walking speed the agent prefers, m/s.
    pub pref_speed: f32,
    /// A point goal counts as reached within this distance, m.
    pub goal_radius: f32,
}

impl AgentPlan {
    /// A plan with one point goal, direct navigation, stopping there.
    pub fn to_point(goal: Vec2, pref_speed: f32, goal_radius: f32) -> Self {
        AgentPlan {
            goals: vec![Goal::Point(goal)],
            on_arrival: OnArrival::Stop,
            navigation: Navigation::Direct,
            pref_speed,
            goal_radius,
        }
    }
}

#[derive(Clone, Debug)]
struct PlanState {
    handle: AgentHandle,
    plan: AgentPlan,
    /// Index of the current goal in `plan.goals`.
    current: usize,
    /// Whether the agent has reached its last goal at least once.
    finished: bool,
}

/// What happened to agents during one [`Navigator::update`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NavEvents {
    /// Agents that reached their last goal for the first time.
    pub finished: Vec<AgentHandle>,
    /// Agents removed from the world because they arrived with [`OnArrival::Remove`].
    pub removed: Vec<AgentHandle>,
}

impl NavEvents {
    /// Empties both lists, keeping their memory.
    pub fn clear(&mut self) {
        self.finished.clear();
        self.removed.clear();
    }
}

/// The plans of a world's agents.
#[derive(Clone, Debug, Default)]
pub struct Navigator {
    /// Indexed by handle index; `None` for agents without a plan.
    states: Vec<Option<PlanState>>,
}

impl Navigator {
    /// A navigator with no plans.
    pub fn new() -> Self {
        Self::default()
    }

    /// Gives `agent` a plan (replacing any it had).
    pub fn set_plan(&mut self, agent: AgentHandle, plan: AgentPlan) {
        let index = agent.into_raw_parts().0 as usize;
        if self.states.len() <= index {
            self.states.resize(index + 1, None);
        }
        self.states[index] = Some(PlanState {
            handle: agent,
            plan,
            current: 0,
            finished: false,
        });
    }

    /// Forgets the plan of `agent`.
    pub fn remove(&mut self, agent: AgentHandle) {
        if let Some(slot) = self.state_slot(agent) {
            self.states[slot] = None;
        }
    }

    fn state_slot(&self, agent: AgentHandle) -> Option<usize> {
        let index = agent.into_raw_parts().0 as usize;
        match self.states.get(index) {
            Some(Some(s)) if s.handle == agent => Some(index),
            _ => None,
        }
    }

    fn state(&self, agent: AgentHandle) -> Option<&PlanState> {
        self.state_slot(agent).and_then(|i| self.states[i].as_ref())
    }

    /// The goal `agent` is heading for now.
    pub fn current_goal(&self, agent: AgentHandle) -> Option<Goal> {
        let s = self.state(agent)?;
        s.plan.goals.get(s.current).copied()
    }

    /// Whether `agent` has reached its last goal at least once.
    pub fn finished(&self, agent: AgentHandle) -> bool {
        self.state(agent).is_some_and(|s| s.finished)
    }

    /// Whether `agent` is at its final goal right now (RVO2's examples' arrival test).
    pub fn at_final_goal(&self, agent: AgentHandle, position: Vec2) -> bool {
        self.state(agent).is_some_and(|s| {
            s.finished
                && s.plan
                    .goals
                    .get(s.current)
                    .is_none_or(|g| g.reached(position, s.plan.goal_radius))
        })
    }

    /// Checks arrivals (advancing goal sequences and removing agents that leave), then sets
    /// every planned agent's preferred velocity. Events are appended to `events`.
    pub fn update(&mut self, world: &mut World, events: &mut NavEvents) {
        for slot in 0..self.states.len() {
            let Some(state) = self.states[slot].as_mut() else {
                continue;
            };
            let Ok(position) = world.position(state.handle) else {
                // Removed behind our back: forget the plan.
                self.states[slot] = None;
                continue;
            };
            let last = state.plan.goals.len().saturating_sub(1);
            let Some(goal) = state.plan.goals.get(state.current).copied() else {
                let _ = world.set_pref_velocity(state.handle, Vec2::ZERO);
                continue;
            };
            if goal.reached(position, state.plan.goal_radius) {
                if state.current < last {
                    state.current += 1;
                } else {
                    if !state.finished {
                        state.finished = true;
                        events.finished.push(state.handle);
                    }
                    match state.plan.on_arrival {
                        OnArrival::Stop => {}
                        OnArrival::Next => state.current = 0,
                        OnArrival::Remove => {
                            let handle = state.handle;
                            let _ = world.remove_agent(handle);
                            events.removed.push(handle);
                            self.states[slot] = None;
                            continue;
                        }
                    }
                }
            }
            let target = state.plan.goals[state.current].target();
            let v = match state.plan.navigation {
                // Roadmap and flow field guidance are added by their own modules; until a
                // plan has one, the agent walks straight.
                Navigation::Direct | Navigation::Roadmap | Navigation::FlowField => {
                    direct_velocity(position, target, state.plan.pref_speed)
                }
            };
            let _ = world.set_pref_velocity(state.handle, v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn goal_sequence_is_visited_in_order_and_remove_leaves_the_world() {
        let mut world = World::default();
        let a = world.add_agent(Vec2::ZERO).unwrap();
        let mut nav = Navigator::new();
        nav.set_plan(
            a,
            AgentPlan {
                goals: vec![
                    Goal::Point(Vec2::new(5.0, 0.0)),
                    Goal::Point(Vec2::new(5.0, 5.0)),
                ],
                on_arrival: OnArrival::Remove,
                navigation: Navigation::Direct,
                pref_speed: 1.0,
                goal_radius: 0.5,
            },
        );
        let mut events = NavEvents::default();
        let mut visited_first = false;
        for _ in 0..200 {
            nav.update(&mut world, &mut events);
            if nav.current_goal(a) == Some(Goal::Point(Vec2::new(5.0, 5.0))) {
                visited_first = true;
            }
            if !events.removed.is_empty() {
                break;
            }
            world.step();
        }
        assert!(visited_first);
        assert_eq!(events.finished, [a]);
        assert_eq!(events.removed, [a]);
        assert!(!world.contains(a));
    }
}
