//! The navigator's shared guidance: the roadmap of each radius class and its per-goal
//! shortest paths, and the flow grid of each radius class and its per-goal fields.
//! Everything is built on first use from the world's obstacles and kept until the
//! obstacles change. Maps are ordered (`BTreeMap`), so nothing depends on hash order.

use crate::build::{Built, Pending, Work};
use crate::config::NavConfig;
use crate::flow_field::{FlowField, FlowGeometry, FlowGrid};
use crate::goal::Goal;
use crate::roadmap::{
    Followed, Roadmap, RoadmapField, Sight, WaypointQuery, WaypointScratch, TO_GOAL,
};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use throng_core::glam::Vec2;
use throng_core::ObstacleSet;
use throng_core::World;

/// A goal as an ordered key (its variant and the bits of its coordinates).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct GoalKey([u32; 5]);

impl GoalKey {
    /// The goal this is the key of; `None` for a key of no goal.
    #[cfg(feature = "serde")]
    fn goal(&self) -> Option<Goal> {
        let f = f32::from_bits;
        let [kind, a, b, c, d] = self.0;
        let goal = match kind {
            0 => Goal::Point(Vec2::new(f(a), f(b))),
            1 => Goal::Circle {
                center: Vec2::new(f(a), f(b)),
                radius: f(c),
            },
            2 => Goal::Rect {
                min: Vec2::new(f(a), f(b)),
                max: Vec2::new(f(c), f(d)),
            },
            _ => return None,
        };
        let (lo, hi) = goal.bounds();
        (lo.is_finite() && hi.is_finite() && GoalKey::of(&goal) == *self).then_some(goal)
    }

    fn of(goal: &Goal) -> Self {
        let b = f32::to_bits;
        GoalKey(match *goal {
            Goal::Point(p) => [0, b(p.x), b(p.y), 0, 0],
            Goal::Circle { center, radius } => [1, b(center.x), b(center.y), b(radius), 0],
            Goal::Rect { min, max } => [2, b(min.x), b(min.y), b(max.x), b(max.y)],
        })
    }
}

/// Which way an agent should go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Heading {
    /// Straight at a point goal (slowing down on it, as direct navigation).
    Goal(Vec2),
    /// At a waypoint, at full speed.
    Toward(Vec2),
    /// In a direction (unit), at full speed.
    Along(Vec2),
}

/// Who asks for guidance: an agent at `position` (m) of radius class `class`, whose
/// roadmaps and flow fields are inflated by `radius` (the class's rounded radius, m),
/// heading for `goal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AgentQuery {
    pub class: u32,
    pub radius: f32,
    pub goal: Goal,
    pub position: Vec2,
}

/// How an agent asks for roadmap guidance.
pub(crate) struct Route<'a> {
    /// A roadmap node it must not steer at (a stalled agent's re-plan).
    pub avoid: Option<u32>,
    /// Its sight of the node it steered at before, if any, updated as it follows its path.
    pub follow: Option<&'a mut Sight>,
    /// Whether it looks at every node now instead of following its path (see
    /// [`RoadmapConfig::replan_interval`](crate::RoadmapConfig::replan_interval)).
    pub look: bool,
}

/// A heading, the remaining path length (m), and the roadmap node steered at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Steer {
    pub heading: Heading,
    pub remaining: f32,
    pub node: Option<u32>,
    /// Whether the roadmap node was chosen by looking at every candidate (not by following
    /// the path from the last one).
    pub looked: bool,
    /// Whether the node is seen only in plain line of sight, not with the clearance.
    pub plain: bool,
    /// For roadmap guidance, what the agent now follows: the node steered at, or
    /// [`TO_GOAL`] when it walks at the goal, and whether in plain line of sight.
    pub sight: Option<(u32, bool)>,
}

/// A cached field and the navigator update that last used it. Agents read fields in
/// parallel, so the use is marked atomically; every agent of an update writes the same
/// value, so the mark does not depend on their order.
#[derive(Debug)]
struct Cached<T> {
    field: T,
    last_used: AtomicU64,
}

impl<T> Cached<T> {
    fn new(field: T, tick: u64) -> Self {
        Cached {
            field,
            last_used: AtomicU64::new(tick),
        }
    }

    /// The field, marked as used in update `tick`.
    fn used(&self, tick: u64) -> &T {
        self.last_used.store(tick, Ordering::Relaxed);
        &self.field
    }

    fn last_used(&self) -> u64 {
        self.last_used.load(Ordering::Relaxed)
    }
}

impl<T: Clone> Clone for Cached<T> {
    fn clone(&self) -> Self {
        Cached::new(self.field.clone(), self.last_used())
    }
}

/// Guidance an agent needs that is not built yet: the caller builds it
/// ([`Guidance::build`]) and asks again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Missing {
    /// The roadmap of a radius class (inflated by `radius`, m).
    Roadmap { class: u32, radius: f32 },
    /// The shortest paths to `target` (m) over the roadmap of `class`.
    RoadmapField { class: u32, target: Vec2 },
    /// The flow grid of a radius class (inflated by `radius`, m).
    FlowGrid { class: u32, radius: f32 },
    /// The flow field to `goal` over the grid of `class`.
    FlowField { class: u32, goal: Goal },
}

#[derive(Clone, Debug)]
struct RoadmapEntry {
    map: Arc<Roadmap>,
    fields: BTreeMap<GoalKey, Cached<RoadmapField>>,
}

#[derive(Clone, Debug)]
struct FlowEntry {
    grid: Arc<FlowGrid>,
    fields: BTreeMap<GoalKey, Cached<FlowField>>,
}

/// A flow field was needed that does not fit in [`NavConfig::memory_budget`], even after
/// dropping every field not used in this update.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OverBudget;

impl std::fmt::Display for OverBudget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a flow field does not fit in the navigation memory budget")
    }
}

impl std::error::Error for OverBudget {}

/// Caches built lazily from the world's obstacles, within a memory budget.
///
/// Fields (one per goal) are dropped least recently used first when a new one would not
/// fit; a field used in the current update is never dropped, so agents cannot make each
/// other rebuild theirs within one update. Roadmaps and flow grids (one per radius class)
/// are kept. Dropping a field never changes a result: a field rebuilt later is bit for bit
/// the one dropped.
#[derive(Clone, Debug, Default)]
pub(crate) struct Guidance {
    /// The obstacles' revision when the caches were built.
    seen: u64,
    /// How many times the caches were dropped: roadmap node numbers from an earlier epoch
    /// mean nothing.
    epoch: u64,
    roadmaps: BTreeMap<u32, RoadmapEntry>,
    flows: BTreeMap<u32, FlowEntry>,
    /// Bounding box of every goal ever planned, m.
    goal_bounds: Option<(Vec2, Vec2)>,
    /// Heap memory of every cached roadmap, grid and field, bytes.
    bytes: usize,
    /// The most `bytes` has been.
    peak_bytes: usize,
    /// Navigator updates begun so far.
    tick: u64,
    /// Builds on worker threads, in the order they were requested.
    pending: Vec<Pending>,
}

#[cfg(feature = "serde")]
mod saved;
#[cfg(feature = "serde")]
pub(crate) use saved::GuidanceData;

impl Guidance {
    /// Drops everything but the goal bounds and the figures.
    pub fn clear(&mut self) {
        self.epoch += 1;
        self.pending.clear();
        self.roadmaps.clear();
        self.flows.clear();
        self.bytes = 0;
    }

    /// How many times the caches were dropped: a roadmap node remembered in an earlier
    /// epoch must not be followed.
    pub fn epoch(&self) -> u64 {
        self.epoch
    }

    /// Navigator updates begun so far.
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// Starts a navigator update: fields used from now on are this update's.
    pub fn begin_update(&mut self) {
        self.tick += 1;
    }

    /// Heap memory of the caches now, bytes.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    /// The most heap memory the caches have held, bytes.
    pub fn peak_bytes(&self) -> usize {
        self.peak_bytes
    }

    /// Brings the caches up to date if the obstacles changed (added, removed or moved)
    /// since they were built, rebuilding only what the change touches: each roadmap is
    /// rebuilt testing again only the links near the change ([`Roadmap::rebuild`]), and its
    /// fields dropped; a flow grid out of the change's reach keeps its fields, and one in
    /// reach has its cells near the change marked again ([`FlowGrid::remark`]) and its
    /// fields dropped. Everything rebuilt is bit for bit a fresh build of the same
    /// geometry; fields are built
    /// again when needed. When the change is not known (a boundary changed, or too many
    /// changes ago), everything is dropped.
    pub fn sync(&mut self, obstacles: &ObstacleSet) {
        let now = obstacles.revision();
        if now == self.seen {
            return;
        }
        let changed = obstacles.changed_since(self.seen);
        let roadmaps = std::mem::take(&mut self.roadmaps);
        let flows = std::mem::take(&mut self.flows);
        self.clear();
        self.seen = now;
        let Some(changed) = changed else {
            return;
        };
        for (class, entry) in roadmaps {
            let map = entry.map.rebuild(obstacles, changed);
            self.grow(map.bytes());
            let fields = BTreeMap::new();
            let map = Arc::new(map);
            self.roadmaps.insert(class, RoadmapEntry { map, fields });
        }
        for (class, mut entry) in flows {
            if Arc::make_mut(&mut entry.grid).remark(obstacles, changed) {
                entry.fields.clear();
            }
            self.grow(flow_entry_bytes(&entry));
            self.flows.insert(class, entry);
        }
    }

    /// Widens the goal bounds to cover `goals`; a flow grid that no longer covers them is
    /// dropped (and rebuilt when next needed).
    pub fn note_goals(&mut self, goals: &[Goal]) {
        for goal in goals {
            let (lo, hi) = goal.bounds();
            if !(lo.is_finite() && hi.is_finite()) {
                continue;
            }
            let covered = self
                .flows
                .values()
                .all(|f| lo.cmpge(f.grid.origin()).all() && hi.cmplt(f.grid.max()).all());
            if !covered {
                for entry in std::mem::take(&mut self.flows).into_values() {
                    self.bytes -= flow_entry_bytes(&entry);
                }
            }
            self.goal_bounds = Some(match self.goal_bounds {
                None => (lo, hi),
                Some((a, b)) => (a.min(lo), b.max(hi)),
            });
        }
    }

    /// Counts `bytes` more as cached.
    fn grow(&mut self, bytes: usize) {
        self.bytes += bytes;
        self.peak_bytes = self.peak_bytes.max(self.bytes);
    }

    /// Drops least recently used fields not used in this update until `need` more bytes
    /// fit in `budget`. Returns whether they fit.
    fn make_room(&mut self, need: usize, budget: usize) -> bool {
        while self.bytes.saturating_add(need) > budget {
            // The oldest field of all, ties broken by kind, class and goal: deterministic.
            let roadmap = self
                .roadmaps
                .iter()
                .flat_map(|(&c, e)| e.fields.iter().map(move |(&k, f)| (f.last_used(), 0, c, k)));
            let flow = self
                .flows
                .iter()
                .flat_map(|(&c, e)| e.fields.iter().map(move |(&k, f)| (f.last_used(), 1, c, k)));
            let Some((used, kind, class, key)) = roadmap.chain(flow).min() else {
                return false;
            };
            if used >= self.tick {
                return false;
            }
            let freed = if kind == 0 {
                self.roadmaps
                    .get_mut(&class)
                    .and_then(|e| e.fields.remove(&key))
                    .map_or(0, |f| f.field.bytes())
            } else {
                self.flows
                    .get_mut(&class)
                    .and_then(|e| e.fields.remove(&key))
                    .map_or(0, |f| f.field.bytes())
            };
            self.bytes -= freed;
        }
        true
    }

    /// Builds what `missing` names, unless it is there already (or being built). A flow
    /// field that does not fit in the memory budget, even after dropping every field not
    /// used in this update, is not built: [`OverBudget`]. Roadmap fields are small (8 bytes
    /// a node) and the fallback of flow fields that do not fit: one needed now is built even
    /// if nothing can be dropped for it.
    pub fn build(
        &mut self,
        world: &World,
        config: &NavConfig,
        missing: Missing,
    ) -> Result<(), OverBudget> {
        if let Some((class, key, work)) = self.plan(world, config, missing)? {
            let built = work.run(world.obstacles());
            self.insert(class, key, built);
        }
        Ok(())
    }

    /// As [`Guidance::build`], but on a worker thread: the result is swapped in by the
    /// first [`Guidance::swap_in`] of update `due` or later. `shared` is the copy of the
    /// obstacles the workers of this update share (made on the first request).
    pub fn request(
        &mut self,
        world: &World,
        config: &NavConfig,
        missing: Missing,
        due: u64,
        shared: &mut Option<Arc<ObstacleSet>>,
    ) -> Result<(), OverBudget> {
        if let Some((class, key, work)) = self.plan(world, config, missing)? {
            let obstacles = shared.get_or_insert_with(|| Arc::new(world.obstacles().clone()));
            self.pending
                .push(Pending::start(class, key, work, due, obstacles));
        }
        Ok(())
    }

    /// Whether a build of what `missing` names is under way.
    pub fn is_pending(&self, missing: &Missing) -> bool {
        let (class, kind, key) = missing_key(missing);
        self.pending
            .iter()
            .any(|p| p.class == class && work_kind(&p.work) == kind && p.key == key)
    }

    /// Swaps in, in the order they were requested, the worker builds due by this update,
    /// waiting for any not done yet.
    pub fn swap_in(&mut self) {
        let tick = self.tick;
        if self.pending.iter().all(|p| p.due > tick) {
            return;
        }
        let (due, later): (Vec<Pending>, Vec<Pending>) = std::mem::take(&mut self.pending)
            .into_iter()
            .partition(|p| p.due <= tick);
        self.pending = later;
        for p in due {
            let (class, key) = (p.class, p.key);
            self.insert(class, key, p.finish());
        }
    }

    /// What `missing` needs built, if it is neither built nor being built: its class, its
    /// goal key (for a field) and the work. A field's memory is reserved here.
    fn plan(
        &mut self,
        world: &World,
        config: &NavConfig,
        missing: Missing,
    ) -> Result<Option<Planned>, OverBudget> {
        if self.is_pending(&missing) {
            return Ok(None);
        }
        Ok(match missing {
            Missing::Roadmap { class, radius } => {
                (!self.roadmaps.contains_key(&class)).then(|| {
                    let margin = config.roadmap.margin;
                    (class, None, Work::Roadmap { radius, margin })
                })
            }
            Missing::RoadmapField { class, target } => {
                let key = GoalKey::of(&Goal::Point(target));
                let Some(entry) = self.roadmaps.get(&class) else {
                    return Ok(None);
                };
                if entry.fields.contains_key(&key) {
                    return Ok(None);
                }
                let map = entry.map.clone();
                let need = RoadmapField::bytes_for(map.nodes().len());
                self.make_room(need, config.memory_budget);
                self.grow(need);
                Some((class, Some(key.0), Work::RoadmapField { map, target }))
            }
            Missing::FlowGrid { class, radius } => (!self.flows.contains_key(&class)).then(|| {
                let (lo, hi) = world_extent(world, self.goal_bounds);
                let pad = Vec2::splat(config.flow_field.margin.max(0.0) + radius);
                let (lo, hi) = (lo - pad, hi + pad);
                let cell = config.flow_field.cell_for(radius, hi - lo);
                let geometry = FlowGeometry::covering(lo, hi, cell, radius);
                (class, None, Work::FlowGrid { geometry })
            }),
            Missing::FlowField { class, goal } => {
                let key = GoalKey::of(&goal);
                let Some(entry) = self.flows.get(&class) else {
                    return Ok(None);
                };
                if entry.fields.contains_key(&key) {
                    return Ok(None);
                }
                let grid = entry.grid.clone();
                let need = grid.field_bytes();
                if !self.make_room(need, config.memory_budget) {
                    return Err(OverBudget);
                }
                self.grow(need);
                Some((class, Some(key.0), Work::FlowField { grid, goal }))
            }
        })
    }

    /// Puts a finished build in the caches (a field's memory was reserved when planned).
    fn insert(&mut self, class: u32, key: Option<[u32; 5]>, built: Built) {
        let tick = self.tick;
        match (built, key) {
            (Built::Roadmap(map), _) => {
                self.grow(map.bytes());
                let fields = BTreeMap::new();
                let map = Arc::new(map);
                self.roadmaps.insert(class, RoadmapEntry { map, fields });
            }
            (Built::FlowGrid(grid), _) => {
                self.grow(grid.bytes());
                let fields = BTreeMap::new();
                let grid = Arc::new(grid);
                self.flows.insert(class, FlowEntry { grid, fields });
            }
            (Built::RoadmapField(field), Some(key)) => {
                if let Some(entry) = self.roadmaps.get_mut(&class) {
                    entry.fields.insert(GoalKey(key), Cached::new(field, tick));
                }
            }
            (Built::FlowField(field), Some(key)) => {
                if let Some(entry) = self.flows.get_mut(&class) {
                    entry.fields.insert(GoalKey(key), Cached::new(field, tick));
                }
            }
            _ => {}
        }
    }

    /// The rest of a roadmap path for drawing, m: from `node` of the roadmap of `class`
    /// (or straight to the goal, for [`TO_GOAL`]) along the shortest path to `goal`'s
    /// target; `None` when that roadmap or field is not built.
    pub fn roadmap_route(&self, class: u32, goal: &Goal, node: u32) -> Option<Vec<Vec2>> {
        let entry = self.roadmaps.get(&class)?;
        let target = goal.target();
        let field = &entry.fields.get(&GoalKey::of(&Goal::Point(target)))?.field;
        let mut points = Vec::new();
        let mut at = node;
        // A path visits each node once; the bound only guards against a corrupt field.
        for _ in 0..=entry.map.nodes().len() {
            if at == TO_GOAL {
                break;
            }
            points.push(*entry.map.nodes().get(at as usize)?);
            at = field.next(at as usize);
        }
        points.push(target);
        Some(points)
    }

    /// A flow-field path for drawing, m: from `from`, a cell at a time down the field of
    /// `goal` over the grid of `class`, until the goal is within a cell or after `limit`
    /// points; `None` when that grid or field is not built.
    pub fn flow_route(
        &self,
        class: u32,
        goal: &Goal,
        from: Vec2,
        limit: usize,
    ) -> Option<Vec<Vec2>> {
        let entry = self.flows.get(&class)?;
        let field = &entry.fields.get(&GoalKey::of(goal))?.field;
        let step = entry.grid.cell_size();
        let mut points = vec![from];
        let mut p = from;
        while points.len() < limit {
            if goal.nearest_point(p).distance(p) <= step {
                points.push(goal.nearest_point(p));
                break;
            }
            match field.sample(&entry.grid, p) {
                Some(s) if s.direction != Vec2::ZERO => {
                    p += s.direction * step;
                    points.push(p);
                }
                _ => break,
            }
        }
        Some(points)
    }

    /// Roadmap guidance for the agent of `query`, on its `route`. [`Missing`] when its
    /// roadmap or field is not built yet.
    pub fn roadmap(
        &self,
        obstacles: &ObstacleSet,
        config: &NavConfig,
        query: &AgentQuery,
        route: Route<'_>,
        scratch: &mut WaypointScratch,
    ) -> Result<Option<Steer>, Missing> {
        let Route {
            avoid,
            follow,
            look,
        } = route;
        let AgentQuery {
            class,
            radius,
            goal,
            position: p,
        } = *query;
        let goal = &goal;
        let Some(entry) = self.roadmaps.get(&class) else {
            return Err(Missing::Roadmap { class, radius });
        };
        let target = goal.target();
        let key = GoalKey::of(&Goal::Point(target));
        let Some(cached) = entry.fields.get(&key) else {
            return Err(Missing::RoadmapField { class, target });
        };
        let field = cached.used(self.tick);
        let map = &entry.map;
        let aim = steer_point(goal, p);
        let clearance = config.sight_clearance * radius;
        let query = WaypointQuery {
            from: p,
            target: aim,
            clearance,
            avoid,
        };
        // A look finds what looking at every node finds; the node followed in sight with
        // the clearance only bounds it.
        let plain = follow.as_ref().is_some_and(|s| s.plain());
        let followed = follow.and_then(|sight| map.follow(field, obstacles, query, sight));
        let (wp, looked) = match followed {
            Some(f) if !look => (Some(f.waypoint), false),
            Some(Followed {
                seen: Some(seen), ..
            }) if !plain => {
                let wp = map.waypoint_seeing(field, obstacles, query, seen, scratch);
                (wp, true)
            }
            _ => (map.waypoint(field, obstacles, query, scratch), true),
        };
        let Some(wp) = wp else {
            return Ok(None);
        };
        Ok(Some(Steer {
            heading: match wp.node {
                None if wp.point == aim => goal_heading(goal, aim),
                _ => Heading::Toward(wp.point),
            },
            remaining: wp.remaining,
            node: wp.node,
            looked,
            plain: wp.plain,
            sight: Some((wp.node.unwrap_or(TO_GOAL), wp.plain)),
        }))
    }

    /// Flow-field guidance for the agent of `query`; `detour` follows the best nearby cell
    /// instead of the interpolated field (a stalled agent's re-plan). `None` off the grid or
    /// when the goal cannot be reached from the agent's position; [`Missing`] when its grid
    /// or field is not built yet.
    pub fn flow(
        &self,
        world: &World,
        config: &NavConfig,
        query: &AgentQuery,
        detour: bool,
    ) -> Result<Option<Steer>, Missing> {
        let AgentQuery {
            class,
            radius,
            goal,
            position: p,
        } = *query;
        let obstacles = world.obstacles();
        let aim = steer_point(&goal, p);
        let clearance = config.sight_clearance * radius;
        if obstacles.segment_clear(p, aim, clearance) {
            return Ok(Some(Steer {
                heading: goal_heading(&goal, aim),
                remaining: p.distance(aim),
                node: None,
                looked: false,
                plain: false,
                sight: None,
            }));
        }
        let Some(entry) = self.flows.get(&class) else {
            return Err(Missing::FlowGrid { class, radius });
        };
        if !entry.grid.contains(p) {
            return Ok(None);
        }
        let Some(cached) = entry.fields.get(&GoalKey::of(&goal)) else {
            return Err(Missing::FlowField { class, goal });
        };
        let field = cached.used(self.tick);
        let grid = &entry.grid;
        let sample = if detour { None } else { field.sample(grid, p) };
        Ok(match sample {
            Some(s) if s.direction != Vec2::ZERO => Some(Steer {
                heading: Heading::Along(s.direction),
                remaining: s.distance,
                node: None,
                looked: false,
                plain: false,
                sight: None,
            }),
            _ => {
                let rings = (2.0 * radius / grid.cell_size()).ceil() as usize + 1;
                field.best_nearby(grid, p, rings).map(|(c, cost)| Steer {
                    heading: Heading::Toward(c),
                    remaining: cost,
                    node: None,
                    looked: false,
                    plain: false,
                    sight: None,
                })
            }
        })
    }
}

/// Straight at `aim`, a point of `goal`: slowing down on a point goal as direct
/// navigation does, but at full speed into a region, which counts as reached on entry (so
/// the agent enters it instead of creeping ever closer to its edge).
fn goal_heading(goal: &Goal, aim: Vec2) -> Heading {
    match goal {
        Goal::Point(_) => Heading::Goal(aim),
        _ => Heading::Toward(aim),
    }
}

/// The point of `goal` an agent at `p` walks straight at once it sees it: the goal point,
/// or the nearest point of a region.
fn steer_point(goal: &Goal, p: Vec2) -> Vec2 {
    match goal {
        Goal::Point(q) => *q,
        _ => goal.nearest_point(p),
    }
}

/// Bounding box of the obstacles, the agents and the goals, m.
fn world_extent(world: &World, goals: Option<(Vec2, Vec2)>) -> (Vec2, Vec2) {
    let mut lo = Vec2::INFINITY;
    let mut hi = Vec2::NEG_INFINITY;
    let points = world
        .obstacles()
        .vertices()
        .iter()
        .map(|v| v.point)
        .chain(world.positions().iter().copied())
        .chain(goals.into_iter().flat_map(|(a, b)| [a, b]));
    for q in points {
        lo = lo.min(q);
        hi = hi.max(q);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (Vec2::ZERO, Vec2::ZERO);
    }
    (lo, hi)
}

/// A build to run: its radius class, its goal key (for a field) and the work.
type Planned = (u32, Option<[u32; 5]>, Work);

/// A missing build's class, kind (0 roadmap, 1 roadmap field, 2 flow grid, 3 flow field) and
/// goal key.
fn missing_key(missing: &Missing) -> (u32, u8, Option<[u32; 5]>) {
    match *missing {
        Missing::Roadmap { class, .. } => (class, 0, None),
        Missing::RoadmapField { class, target } => {
            (class, 1, Some(GoalKey::of(&Goal::Point(target)).0))
        }
        Missing::FlowGrid { class, .. } => (class, 2, None),
        Missing::FlowField { class, goal } => (class, 3, Some(GoalKey::of(&goal).0)),
    }
}

/// The kind of a build, numbered as [`missing_key`] does.
fn work_kind(work: &Work) -> u8 {
    match work {
        Work::Roadmap { .. } => 0,
        Work::RoadmapField { .. } => 1,
        Work::FlowGrid { .. } => 2,
        Work::FlowField { .. } => 3,
    }
}

/// Heap memory of a flow grid and its fields, bytes.
fn flow_entry_bytes(entry: &FlowEntry) -> usize {
    entry.grid.bytes()
        + entry
            .fields
            .values()
            .map(|f| f.field.bytes())
            .sum::<usize>()
}
