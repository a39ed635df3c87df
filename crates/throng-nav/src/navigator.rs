//! [`Navigator`]: each agent's plan (a goal sequence and what to do on arrival), arrival
//! tracking, stall detection, and the preferred velocities that follow from them.
//!
//! One [`Navigator::update`] per step, before [`World::step`]:
//! 1. arrivals, in handle order: advance goal sequences, remove agents that leave;
//! 2. guidance, every agent in parallel: its heading from its [`Navigation`] (straight at
//!    the goal, the roadmap's best visible node — looked for every
//!    [`RoadmapConfig::replan_interval`](crate::RoadmapConfig::replan_interval), its
//!    shortest path followed in between — or the flow field's descent direction). Roadmaps
//!    and fields are built on first use from the world's obstacles, in handle order
//!    between parallel passes, and shared by every agent with the same goal and radius
//!    class;
//! 3. stalls: agents far from their goal that stopped getting closer are reported in
//!    [`NavEvents::stalled`] and re-planned (roadmap: the waypoint they were stuck on is
//!    avoided for a while; flow field: they follow the best nearby cell for a while;
//!    direct: only with [`NavConfig::help_stalled`], by following the roadmap until the
//!    goal is in sight);
//! 4. the preferred velocities are written to the world, in handle order.
//!
//! Every agent's result depends on its own state and the shared guidance alone, so results
//! are bitwise the same on any number of threads.

use crate::config::NavConfig;
use crate::goal::{direct_velocity, Goal, Navigation, OnArrival};
use crate::guidance::{AgentQuery, Guidance, Heading, Missing, OverBudget, Route, Steer};
use crate::roadmap::{Sight, WaypointScratch};
use crate::stall::StallTracker;
use rayon::prelude::*;
use throng_core::glam::Vec2;
use throng_core::normalize;
use throng_core::{AgentHandle, AgentMap, World};

/// Where one agent is going and how.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub(crate) struct PlanState {
    plan: AgentPlan,
    /// Index of the current goal in `plan.goals`.
    current: usize,
    /// Whether the agent has reached its last goal at least once.
    finished: bool,
    /// Progress towards the current goal.
    stall: StallTracker,
    /// Whether the agent has ever stalled.
    ever_stalled: bool,
    /// Whether it was stalled at the end of the last update.
    was_stalled: bool,
    /// Until when a stalled roadmap or flow-field agent's re-plan lasts, s of simulated time.
    #[cfg_attr(feature = "serde", serde(with = "crate::snapshot::never"))]
    detour_until: f64,
    /// The roadmap node a stalled roadmap agent avoids until `detour_until`.
    avoid: Option<u32>,
    /// A stalled direct agent follows the roadmap until it sees its goal (only with
    /// [`NavConfig::help_stalled`]).
    direct_detour: bool,
    /// The point the agent walked at in the last update, if it walked at a point.
    waypoint: Option<Vec2>,
    /// Its sight of the roadmap node it steers at (or of its goal), and the guidance epoch
    /// of that roadmap.
    follow: Option<(Sight, u64)>,
    /// When it next looks at every roadmap node instead of following its path, s.
    #[cfg_attr(feature = "serde", serde(with = "crate::snapshot::never"))]
    look_at: f64,
    /// Who the agent is in this update (none when it stands still or has left).
    #[cfg_attr(feature = "serde", serde(skip))]
    query: Option<AgentQuery>,
    /// Its radius in this update, m.
    #[cfg_attr(feature = "serde", serde(skip))]
    radius: f32,
    /// Whether, in this update, it walks straight at its goal while its guidance is built
    /// on a worker thread.
    #[cfg_attr(feature = "serde", serde(skip))]
    waiting: bool,
    /// Whether, in this update, the world holds it (paused or kinematic): it cannot make
    /// progress of its own, so it is not checked for stalls.
    #[cfg_attr(feature = "serde", serde(skip))]
    held: bool,
    /// What this update decided for it.
    #[cfg_attr(feature = "serde", serde(skip))]
    outcome: Outcome,
}

/// What an update decided for one agent.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
enum Outcome {
    /// Nothing yet: its steering is still to be found.
    #[default]
    Pending,
    /// It waits for guidance that is being built.
    Needs(Missing),
    /// It walks with this preferred velocity (m/s); `stalled` if it was found stalled now,
    /// `first` if for the first time ever, `recovered` if it was stalled at the end of the
    /// last update and no longer is.
    Walk {
        v: Vec2,
        stalled: bool,
        first: bool,
        recovered: bool,
    },
}

impl PlanState {
    fn new(plan: AgentPlan) -> Self {
        PlanState {
            plan,
            current: 0,
            finished: false,
            stall: StallTracker::new(),
            ever_stalled: false,
            was_stalled: false,
            detour_until: f64::NEG_INFINITY,
            avoid: None,
            direct_detour: false,
            waypoint: None,
            follow: None,
            look_at: f64::NEG_INFINITY,
            query: None,
            radius: 0.0,
            waiting: false,
            held: false,
            outcome: Outcome::Pending,
        }
    }

    /// Forgets progress and detours (a new goal).
    fn new_goal(&mut self) {
        self.stall.reset();
        self.detour_until = f64::NEG_INFINITY;
        self.avoid = None;
        self.direct_detour = false;
        self.follow = None;
    }

    /// The agent's sight of the roadmap node it steered at in this roadmap epoch, if any,
    /// and whether it looks at every node now instead of following its path from there.
    fn following(&mut self, epoch: u64, now: f64) -> (Option<&mut Sight>, bool) {
        let look = now >= self.look_at;
        let sight = self
            .follow
            .as_mut()
            .filter(|(_, e)| *e == epoch)
            .map(|(s, _)| s);
        (sight, look)
    }

    /// Remembers the roadmap node the agent steers at (or that it walks at its goal), and
    /// when it looks at every node again if it just did.
    fn followed(
        &mut self,
        config: &NavConfig,
        epoch: u64,
        now: f64,
        steer: Option<Steer>,
        at: Vec2,
    ) {
        if let Some((n, plain)) = steer.and_then(|s| s.sight) {
            let known = self
                .follow
                .is_some_and(|(f, e)| e == epoch && f.node() == n && f.plain() == plain);
            if !known {
                self.follow = Some((Sight::new(n, plain), epoch));
            }
        }
        if steer.is_some_and(|s| s.looked) {
            let interval = f64::from(config.roadmap.replan_interval.max(0.0));
            self.look_at = now + interval * stretch(at);
        }
    }
}

/// What happened to agents during one [`Navigator::update`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NavEvents {
    /// The world's step count ([`World::steps`]) when the update ran: every event below
    /// happened at this step.
    pub step: u64,
    /// Goals reached: `(agent, k)` when the agent reached goal `k` of its sequence and moved
    /// on to the next, or finished its sequence.
    pub reached: Vec<(AgentHandle, usize)>,
    /// Agents that reached their last goal for the first time.
    pub finished: Vec<AgentHandle>,
    /// Agents removed from the world because they arrived with [`OnArrival::Remove`].
    pub removed: Vec<AgentHandle>,
    /// Agents found stalled: far from their goal, they made too little progress during the
    /// last [`StallConfig::window`](crate::StallConfig::window) seconds. An agent that stays
    /// stuck is listed again after every further window.
    pub stalled: Vec<AgentHandle>,
    /// Agents that were stalled at the end of the last update and are not now: they made
    /// progress again, or their goal changed or ran out.
    pub recovered: Vec<AgentHandle>,
    /// Agents given a plan ([`Navigator::set_plan`]) since the last update that are in the
    /// world, in handle order: spawned, or sent somewhere new.
    pub planned: Vec<AgentHandle>,
    /// Flow-field agents whose field did not fit in [`NavConfig::memory_budget`]: they
    /// follow the roadmap from now on (their plan's navigation becomes
    /// [`Navigation::Roadmap`]).
    pub over_budget: Vec<AgentHandle>,
}

impl NavEvents {
    /// Empties every list, keeping their memory.
    pub fn clear(&mut self) {
        self.reached.clear();
        self.finished.clear();
        self.removed.clear();
        self.stalled.clear();
        self.recovered.clear();
        self.planned.clear();
        self.over_budget.clear();
    }
}

/// The plans of a world's agents, and the roadmaps and flow fields they share.
#[derive(Clone, Debug, Default)]
pub struct Navigator {
    /// Each planned agent's state.
    states: AgentMap<PlanState>,
    /// Working list of the plans to forget after an update.
    gone: Vec<AgentHandle>,
    config: NavConfig,
    guidance: Guidance,
    /// Distinct agents that ever stalled.
    stalled_total: usize,
    /// Agents switched from flow fields to the roadmap by the memory budget.
    over_budget_total: usize,
    /// Agents given a plan since the last update.
    planned: Vec<AgentHandle>,
}

#[cfg(feature = "serde")]
mod parts;

impl Navigator {
    /// A navigator with no plans and the default [`NavConfig`].
    pub fn new() -> Self {
        Self::default()
    }

    /// A navigator with no plans and the given settings.
    pub fn with_config(config: NavConfig) -> Self {
        Navigator {
            config,
            ..Self::default()
        }
    }

    /// The settings.
    pub fn config(&self) -> &NavConfig {
        &self.config
    }

    /// Replaces the settings; roadmaps and flow fields are rebuilt when next needed.
    pub fn set_config(&mut self, config: NavConfig) {
        self.config = config;
        self.guidance.clear();
    }

    /// Number of distinct agents that have stalled at least once (including agents since
    /// removed).
    pub fn stalled_count(&self) -> usize {
        self.stalled_total
    }

    /// Number of flow-field agents switched to the roadmap because their field did not fit
    /// in [`NavConfig::memory_budget`] (including agents since removed).
    pub fn over_budget_count(&self) -> usize {
        self.over_budget_total
    }

    /// Heap memory the roadmaps, flow grids and fields hold now, bytes.
    pub fn cache_bytes(&self) -> usize {
        self.guidance.bytes()
    }

    /// The most heap memory the roadmaps, flow grids and fields have held, bytes.
    pub fn peak_cache_bytes(&self) -> usize {
        self.guidance.peak_bytes()
    }

    /// Whether `agent` is stalled now: its last progress window ended without progress and
    /// it has made none since.
    pub fn is_stalled(&self, agent: AgentHandle) -> bool {
        self.state(agent).is_some_and(|s| s.stall.is_stalled())
    }

    /// Whether `agent` has ever stalled.
    pub fn ever_stalled(&self, agent: AgentHandle) -> bool {
        self.state(agent).is_some_and(|s| s.ever_stalled)
    }

    /// Gives `agent` a plan (replacing any it had).
    pub fn set_plan(&mut self, agent: AgentHandle, plan: AgentPlan) {
        self.guidance.note_goals(&plan.goals);
        self.planned.push(agent);
        self.states.insert(agent, PlanState::new(plan));
    }

    /// Builds, now, the guidance agents of `radius` (m) navigating by `navigation` will
    /// need for `goals`: the radius class's roadmap and its shortest paths to each goal, or
    /// its flow grid and a field per goal (nothing for direct navigation). A level loads
    /// its guidance this way before play, so that the first update with those goals
    /// builds nothing; what is built is exactly what the update would have built then, as
    /// long as the obstacles, and for flow fields the extent of the agents, obstacles and
    /// goals the grid covers, do not change in between.
    ///
    /// [`OverBudget`] when a flow field does not fit in [`NavConfig::memory_budget`] (the
    /// fields before it are kept).
    pub fn prepare(
        &mut self,
        world: &World,
        radius: f32,
        navigation: Navigation,
        goals: &[Goal],
    ) -> Result<(), OverBudget> {
        self.guidance.sync(world.obstacles());
        self.guidance.note_goals(goals);
        let (class, class_radius) = self.config.radius_class(radius);
        for goal in goals {
            let needs = match navigation {
                Navigation::Direct => [None, None],
                Navigation::Roadmap => [
                    Some(Missing::Roadmap {
                        class,
                        radius: class_radius,
                    }),
                    Some(Missing::RoadmapField {
                        class,
                        target: goal.target(),
                    }),
                ],
                Navigation::FlowField => [
                    Some(Missing::FlowGrid {
                        class,
                        radius: class_radius,
                    }),
                    Some(Missing::FlowField { class, goal: *goal }),
                ],
            };
            for missing in needs.into_iter().flatten() {
                self.guidance.build(world, &self.config, missing)?;
            }
        }
        Ok(())
    }

    /// Forgets the plan of `agent`.
    pub fn remove(&mut self, agent: AgentHandle) {
        self.states.remove(agent);
    }

    fn state(&self, agent: AgentHandle) -> Option<&PlanState> {
        self.states.get(agent)
    }

    /// The goal `agent` is heading for now.
    pub fn current_goal(&self, agent: AgentHandle) -> Option<Goal> {
        let s = self.state(agent)?;
        s.plan.goals.get(s.current).copied()
    }

    /// The point `agent` walked at in the last [`Navigator::update`], m, for drawing: its
    /// goal's target when it walks straight at it (also once there, holding its place),
    /// the next roadmap node (or the goal, once in sight) otherwise; `None` while it
    /// follows a flow field's directions, has no goal left or has no plan.
    pub fn waypoint(&self, agent: AgentHandle) -> Option<Vec2> {
        self.state(agent)?.waypoint
    }

    /// The path `agent` is on, for debug drawing, m: its position in `world`, then the
    /// roadmap nodes it will pass (from the one it steers at) and its goal's target; for a
    /// flow-field agent, a point a cell down the field at a time (at most 10 000); for a
    /// direct agent, or one whose guidance is not built yet, its position and goal's
    /// target. `None` for an agent with no plan, no goal left, or not in `world`.
    pub fn path(&self, agent: AgentHandle, world: &World) -> Option<Vec<Vec2>> {
        let s = self.state(agent)?;
        let goal = *s.plan.goals.get(s.current)?;
        let p = world.position(agent).ok()?;
        let radius = world.agent_params(agent).ok()?.radius;
        let (class, _) = self.config.radius_class(radius);
        let epoch = self.guidance.epoch();
        let route = match s.plan.navigation {
            Navigation::FlowField => self.guidance.flow_route(class, &goal, p, 10_000),
            _ => s
                .follow
                .filter(|&(_, e)| e == epoch)
                .and_then(|(sight, _)| self.guidance.roadmap_route(class, &goal, sight.node()))
                .map(|rest| std::iter::once(p).chain(rest).collect()),
        };
        Some(route.unwrap_or_else(|| vec![p, goal.target()]))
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
    /// every planned agent's preferred velocity and checks it for stalls. Events are
    /// appended to `events`.
    ///
    /// Roadmaps and flow fields are built from `world.obstacles()` the first time an agent
    /// needs them, and rebuilt if the obstacles have changed since (added, removed or
    /// moved: see [`ObstacleSet::revision`](throng_core::ObstacleSet::revision)).
    ///
    /// Agents are steered in parallel (rayon), each from its own state and the shared
    /// guidance alone; arrivals, builds and events go in handle order. Results do not
    /// depend on the number of threads.
    pub fn update(&mut self, world: &mut World, events: &mut NavEvents) {
        events.step = world.steps();
        self.guidance.sync(world.obstacles());
        self.guidance.begin_update();
        self.guidance.swap_in();
        let now = world.time();
        let config = self.config;
        let Navigator {
            states,
            guidance,
            stalled_total,
            over_budget_total,
            gone,
            planned,
            ..
        } = self;
        planned.sort_unstable();
        planned.dedup();
        let known = |h: &AgentHandle| states.contains(*h) && world.contains(*h);
        events.planned.extend(planned.drain(..).filter(known));
        // 1. Arrivals, in handle order.
        gone.clear();
        for (handle, state) in states.iter_mut() {
            state.query = None;
            state.waiting = false;
            state.outcome = Outcome::Pending;
            state.waypoint = None;
            let Ok(position) = world.position(handle) else {
                // Removed behind our back: forget the plan.
                gone.push(handle);
                continue;
            };
            match state.arrive(handle, position, events) {
                Arrival::Nowhere => {}
                Arrival::Left => {
                    let _ = world.remove_agent(handle);
                    events.removed.push(handle);
                    gone.push(handle);
                }
                Arrival::Going => {
                    let params = world.agent_params(handle).unwrap_or_default();
                    let radius = params.radius;
                    state.held = params.paused || params.kinematic;
                    let (class, class_radius) = config.radius_class(radius);
                    state.radius = radius;
                    state.query = Some(AgentQuery {
                        class,
                        radius: class_radius,
                        goal: state.plan.goals[state.current],
                        position,
                    });
                }
            }
        }
        for &handle in gone.iter() {
            states.remove(handle);
        }
        // 2. Steering, in parallel; guidance that is missing is built in handle order, and
        // the agents that waited for it steer again, until none waits.
        loop {
            let shared = &*guidance;
            let frozen = &*world;
            states
                .par_iter_mut()
                .for_each_init(WaypointScratch::default, |scratch, (_, state)| {
                    if state.query.is_some() && !matches!(state.outcome, Outcome::Walk { .. }) {
                        state.outcome = state.walk(shared, frozen, &config, now, scratch);
                    }
                });
            let mut waiting = false;
            let mut shared = None;
            let due = guidance.tick() + u64::from(config.build_delay);
            for (handle, state) in states.iter_mut() {
                let Outcome::Needs(missing) = state.outcome else {
                    continue;
                };
                waiting = true;
                state.outcome = Outcome::Pending;
                let built = if config.build_delay == 0 {
                    guidance.build(world, &config, missing)
                } else {
                    state.waiting = true;
                    guidance.request(world, &config, missing, due, &mut shared)
                };
                if built == Err(OverBudget) {
                    state.waiting = false;
                    events.over_budget.push(handle);
                    *over_budget_total += 1;
                    state.plan.navigation = Navigation::Roadmap;
                    state.new_goal();
                }
            }
            if !waiting {
                break;
            }
        }
        // 3. Preferred velocities and stalls, in handle order.
        for (handle, state) in states.iter_mut() {
            let v = match state.outcome {
                Outcome::Walk {
                    v,
                    stalled,
                    first,
                    recovered,
                } => {
                    if stalled {
                        events.stalled.push(handle);
                    }
                    if recovered {
                        events.recovered.push(handle);
                    }
                    if first {
                        *stalled_total += 1;
                    }
                    v
                }
                Outcome::Pending | Outcome::Needs(_) => {
                    // No goal left (or none yet): not stalled any more.
                    if std::mem::take(&mut state.was_stalled) {
                        events.recovered.push(handle);
                    }
                    Vec2::ZERO
                }
            };
            let _ = world.set_pref_velocity(handle, v);
        }
    }
}

/// What became of an agent's plan at its current position.
enum Arrival {
    /// It has no goal: it stands still.
    Nowhere,
    /// It reached its last goal with [`OnArrival::Remove`]: it leaves the world.
    Left,
    /// It heads for `plan.goals[current]`.
    Going,
}

impl PlanState {
    /// Advances the goal sequence if the agent at `position` reached its current goal,
    /// recording its first arrival at the last goal in `events`.
    fn arrive(&mut self, handle: AgentHandle, position: Vec2, events: &mut NavEvents) -> Arrival {
        let last = self.plan.goals.len().saturating_sub(1);
        let Some(goal) = self.plan.goals.get(self.current).copied() else {
            return Arrival::Nowhere;
        };
        if goal.reached(position, self.plan.goal_radius) {
            let before = self.current;
            if self.current < last {
                self.current += 1;
                events.reached.push((handle, before));
            } else {
                let first = !self.finished;
                if first {
                    self.finished = true;
                    events.finished.push(handle);
                }
                match self.plan.on_arrival {
                    OnArrival::Stop => {}
                    OnArrival::Next => self.current = 0,
                    OnArrival::Remove => {
                        events.reached.push((handle, before));
                        return Arrival::Left;
                    }
                }
                // Once on stopping there; on every lap of a patrol.
                if first || self.current != before {
                    events.reached.push((handle, before));
                }
            }
            if self.current != before {
                self.new_goal();
            }
        }
        Arrival::Going
    }

    /// The agent's preferred velocity in this update, its waypoint and its stall check;
    /// [`Outcome::Needs`] (with nothing changed) when its guidance is not built yet.
    fn walk(
        &mut self,
        guidance: &Guidance,
        world: &World,
        config: &NavConfig,
        now: f64,
        scratch: &mut WaypointScratch,
    ) -> Outcome {
        let Some(query) = self.query else {
            return Outcome::Pending;
        };
        let steer = match self.steer(guidance, world, config, &query, now, scratch) {
            Ok(steer) => steer,
            Err(missing) => return Outcome::Needs(missing),
        };
        let AgentQuery { goal, position, .. } = query;
        let speed = self.plan.pref_speed;
        let straight = position.distance(goal.nearest_point(position));
        // Direct navigation (and any guidance that finds nothing) is RVO2's examples',
        // bit for bit.
        let (v, remaining) = match steer {
            None => (direct_velocity(position, goal.target(), speed), straight),
            Some(Steer {
                heading, remaining, ..
            }) => (heading_velocity(heading, position, speed), remaining),
        };
        self.waypoint = match steer.map(|s| s.heading) {
            None => Some(goal.target()),
            Some(Heading::Goal(q) | Heading::Toward(q)) => Some(q),
            Some(Heading::Along(_)) => None,
        };
        let radius = self.radius;
        let far = straight > config.stall.far_factor * self.plan.goal_radius.max(radius);
        self.followed(config, guidance.epoch(), now, steer, position);
        if self.held {
            // Paused or driven by the game: its window starts afresh when it is let go.
            self.stall.restart();
        }
        let stalled = !self.held
            && self
                .stall
                .observe(&config.stall, now, remaining, far, speed);
        let first = stalled && !self.ever_stalled;
        if stalled {
            self.ever_stalled = true;
            self.replan(config, now, steer);
        }
        let recovered = self.was_stalled && !self.stall.is_stalled();
        self.was_stalled = self.stall.is_stalled();
        Outcome::Walk {
            v,
            stalled,
            first,
            recovered,
        }
    }

    /// Where the agent's guidance steers it, if anywhere but straight at the goal;
    /// [`Missing`] (with nothing changed) when that guidance is not built yet.
    fn steer(
        &mut self,
        guidance: &Guidance,
        world: &World,
        config: &NavConfig,
        query: &AgentQuery,
        now: f64,
        scratch: &mut WaypointScratch,
    ) -> Result<Option<Steer>, Missing> {
        if self.waiting {
            return Ok(None);
        }
        let detouring = now < self.detour_until;
        Ok(match self.plan.navigation {
            Navigation::Direct if self.direct_detour => {
                let (follow, look) = self.following(guidance.epoch(), now);
                let obstacles = world.obstacles();
                let route = Route {
                    avoid: None,
                    follow,
                    look,
                };
                let s = guidance.roadmap(obstacles, config, query, route, scratch)?;
                // The detour ends when the goal is in sight (or no roadmap helps).
                if s.is_none_or(|s| s.node.is_none()) {
                    self.direct_detour = false;
                    self.stall.restart();
                }
                s.filter(|s| s.node.is_some())
            }
            Navigation::Direct => None,
            Navigation::Roadmap => {
                let avoid = if detouring { self.avoid } else { None };
                let (follow, look) = self.following(guidance.epoch(), now);
                let obstacles = world.obstacles();
                let route = Route {
                    avoid,
                    follow,
                    look,
                };
                guidance.roadmap(obstacles, config, query, route, scratch)?
            }
            Navigation::FlowField => guidance.flow(world, config, query, detouring)?,
        })
    }

    /// A stalled agent's re-plan: a roadmap agent avoids the waypoint it was stuck on for a
    /// while, a flow-field agent follows the best nearby cell for a while, and a direct
    /// agent follows the roadmap until it sees its goal, if the navigator helps it.
    fn replan(&mut self, config: &NavConfig, now: f64, steer: Option<Steer>) {
        match self.plan.navigation {
            Navigation::Roadmap => {
                self.avoid = steer.and_then(|s| s.node);
                self.detour_until = now + f64::from(config.stall.detour_time);
                self.stall.restart();
            }
            Navigation::FlowField => {
                self.detour_until = now + f64::from(config.stall.detour_time);
                self.stall.restart();
            }
            Navigation::Direct => {
                if config.help_stalled && !self.direct_detour {
                    self.direct_detour = true;
                    self.stall.restart();
                }
            }
        }
    }
}

/// A factor from 1 to 2 drawn from the bits of `p`, which stretches an agent's replan
/// interval so that agents planned in the same update look again in different ones.
fn stretch(p: Vec2) -> f64 {
    let bits = p.x.to_bits() ^ p.y.to_bits().rotate_left(16);
    let mixed = bits.wrapping_mul(0x9E37_79B1) >> 8;
    1.0 + f64::from(mixed) / f64::from(1u32 << 24)
}

/// The preferred velocity for `heading` from `p` at `speed` (m/s).
fn heading_velocity(heading: Heading, p: Vec2, speed: f32) -> Vec2 {
    match heading {
        Heading::Goal(q) => direct_velocity(p, q, speed),
        Heading::Toward(q) if q != p => normalize(q - p) * speed,
        Heading::Toward(_) => Vec2::ZERO,
        Heading::Along(d) => d * speed,
    }
}

#[cfg(test)]
mod tests;
