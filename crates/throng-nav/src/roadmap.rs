//! Roadmap navigation: a visibility graph over the obstacles' corners, inflated by the agent
//! radius, with shortest paths to each goal.
//!
//! Nodes sit off every convex obstacle corner (non-convex ones never lie on a shortest
//! path), on the corner's bisector at the mitre distance that keeps them `radius + margin`
//! from both edges meeting there; a corner sharper than 60° gets two bevel nodes instead of
//! one far-away mitre point, and each end of a two-vertex wall gets two. Nodes inside an
//! obstacle or nearer than `radius` to an edge are dropped. Two nodes are linked when the
//! segment between them keeps `radius` from every edge ([`ObstacleSet::segment_clear`]) and is
//! tangent to the corners at both ends (a cheap test that discards, before any visibility
//! query, links no shortest path uses).
//!
//! For a goal, [`Roadmap::field`] runs Dijkstra from the goal over the graph once and keeps,
//! for every node, the path length to the goal and the next hop: a [`RoadmapField`], shared
//! by every agent with that goal. An agent then steers as in RVO2's Roadmap example,
//! generalised: straight at the goal when it sees the goal, otherwise at the visible node
//! minimising `|p − node| + dist(node, goal)` — the farthest node along its shortest path
//! that it can see ([`Roadmap::waypoint`]). Ties are broken by node index.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use throng_core::glam::Vec2;
use throng_core::ObstacleSet;
use throng_core::{det, dot, normalize, segment_meets_box};

/// How a roadmap is built.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct RoadmapConfig {
    /// How much farther than the agent radius from the obstacle edges the nodes sit, m.
    /// Default 0.1.
    pub margin: f32,
    /// How often an agent looks again for the best roadmap node it can see, s of simulated
    /// time. In between it follows its shortest path ([`Roadmap::follow`]): it keeps the
    /// node it steers at while it sees it, and moves on to the next hop as soon as it sees
    /// that; it looks again at once when it loses sight of its node, when its goal changes,
    /// when it stalls and when the obstacles change. 0 looks every update, as RVO2's
    /// Roadmap example does (one visibility test per candidate node cheaper than the
    /// answer, against two). Each agent's interval is stretched by a factor from 1 to 2
    /// drawn from its position, so that agents planned together do not all look again in
    /// the same update. Default 1.
    pub replan_interval: f32,
}

impl Default for RoadmapConfig {
    fn default() -> Self {
        RoadmapConfig {
            margin: 0.1,
            replan_interval: 1.0,
        }
    }
}

/// `next` value of a node whose next hop is the goal itself.
pub const TO_GOAL: u32 = u32::MAX;

/// A visibility graph for agents of one radius.
#[derive(Clone, Debug, Default)]
pub struct Roadmap {
    radius: f32,
    margin: f32,
    nodes: Vec<Vec2>,
    /// Per node, the corner it belongs to as the points before and after it, when the
    /// corner is used for the tangency test: with the position, what a node is, so that a
    /// rebuild knows it again.
    corners: Vec<Option<[Vec2; 2]>>,
    /// Links of node `i` are `links[offsets[i]..offsets[i + 1]]`: (node, length in m).
    offsets: Vec<u32>,
    links: Vec<(u32, f32)>,
}

/// Shortest paths from every node of a [`Roadmap`] to one goal point.
#[derive(Clone, Debug, PartialEq)]
pub struct RoadmapField {
    goal: Vec2,
    dist: Vec<f32>,
    next: Vec<u32>,
}

/// Where an agent should head next, from [`Roadmap::waypoint`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoint {
    /// The point to walk at, m.
    pub point: Vec2,
    /// The roadmap node steered at, or `None` when walking straight at the goal.
    pub node: Option<u32>,
    /// Length of the remaining path through `point` to the goal, m.
    pub remaining: f32,
    /// Whether `point` is seen only in plain line of sight, not with the query's
    /// clearance (the agent is pressed nearer an edge than the clearance).
    pub plain: bool,
}

/// How far past its clearance [`Roadmap::follow`] measures a line of sight, m: an agent
/// can then move this far, at most, before the sight is tested again.
const SIGHT_LIMIT: f32 = 1.0;

/// Allowance for rounding when a remembered line of sight is trusted, m.
const SIGHT_ROUNDING: f32 = 1e-3;

/// Working memory of [`Roadmap::waypoint`], reused between calls so that a look at every
/// node allocates nothing once it has grown.
#[derive(Clone, Debug, Default)]
pub struct WaypointScratch(Vec<Reverse<u64>>);

/// What an agent following its path by [`Roadmap::follow`] remembers between calls.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sight {
    /// The node steered at.
    node: u32,
    /// Where the agent last saw it from, m.
    from: Vec2,
    /// How far the line of sight kept beyond its clearance then, m.
    margin: f32,
    /// The edge that last hid the next hop (`u32::MAX` if none).
    blocker: u32,
    /// Whether the node is followed in plain line of sight (clearance 0).
    plain: bool,
}

impl Sight {
    /// Sight of `node` (or of the goal, for [`TO_GOAL`]), not yet tested; `plain` follows it in plain line of sight
    /// (clearance 0), as an agent pressed nearer an edge than the clearance must, which
    /// [`Waypoint::plain`] says.
    pub fn new(node: u32, plain: bool) -> Self {
        Sight {
            node,
            from: Vec2::ZERO,
            margin: 0.0,
            blocker: u32::MAX,
            plain,
        }
    }

    /// The node steered at.
    pub fn node(&self) -> u32 {
        self.node
    }

    /// Whether the node is followed in plain line of sight (clearance 0).
    pub fn plain(&self) -> bool {
        self.plain
    }

    /// Whether an agent at `p` surely still sees the node: it moved less than the margin
    /// its line of sight had (less an allowance for rounding). Moving one end of a segment
    /// by `d` changes its distance to an edge by at most `d`.
    fn still_sees(&self, p: Vec2) -> bool {
        p.distance(self.from) < self.margin - SIGHT_ROUNDING
    }

    fn seen_from(&mut self, p: Vec2, margin: f32) {
        self.from = p;
        self.margin = margin;
    }
}

/// Where [`Roadmap::follow`] leads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Followed {
    /// Where to walk.
    pub waypoint: Waypoint,
    /// The farthest node along the path that the agent sees (the one steered at, unless it
    /// stands on it), or `None` when it sees the goal.
    pub seen: Option<u32>,
}

/// What [`Roadmap::waypoint`] is asked: where an agent is, where it is going, and how it
/// may get there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaypointQuery {
    /// The agent's position, m.
    pub from: Vec2,
    /// The goal point, or the nearest point of a goal region, m.
    pub target: Vec2,
    /// The distance a straight walk must keep from every edge, m.
    pub clearance: f32,
    /// A node not to steer at (the one just reached), if any.
    pub avoid: Option<u32>,
}

/// A candidate node as one ordered number: the bits of its path cost (finite and not
/// negative, so they order like the numbers) above its index, which breaks ties.
fn key(cost: f32, node: u32) -> u64 {
    (u64::from(cost.to_bits()) << 32) | u64::from(node)
}

/// Outward (walkable-side) normal of an edge with unit direction `u`: agents keep to the
/// right of every edge.
fn outward(u: Vec2) -> Vec2 {
    Vec2::new(u.y, -u.x)
}

impl Roadmap {
    /// Builds the graph for agents of `radius` (m) around `obstacles`, whose edges `edges`
    /// indexes; nodes sit `radius + margin` (m) off the corners.
    pub fn build(obstacles: &ObstacleSet, radius: f32, margin: f32) -> Self {
        Self::build_reusing(obstacles, radius, margin, None)
    }

    /// The roadmap [`Roadmap::build`] would build now, for this one's radius and margin,
    /// from this one (built before `obstacles` changed within the box `changed`, from
    /// [`ObstacleSet::changed_since`]): every link whose segment keeps clear of the box
    /// is taken as it was, and only the others are tested. The result is bit for bit a
    /// fresh build's.
    pub fn rebuild(&self, obstacles: &ObstacleSet, changed: (Vec2, Vec2)) -> Self {
        Self::build_reusing(obstacles, self.radius, self.margin, Some((self, changed)))
    }

    /// Whether nodes `a` and `b` are linked.
    fn linked(&self, a: usize, b: u32) -> bool {
        self.links(a).binary_search_by_key(&b, |&(j, _)| j).is_ok()
    }

    fn build_reusing(
        obstacles: &ObstacleSet,
        radius: f32,
        margin: f32,
        old: Option<(&Roadmap, (Vec2, Vec2))>,
    ) -> Self {
        let d = radius + margin.max(0.0);
        let vertices = obstacles.vertices();
        // Candidate nodes, each with the corner it belongs to when that corner can be used
        // for the tangency test (single mitre nodes only).
        let mut candidates: Vec<(Vec2, Option<usize>)> = Vec::new();
        for (i, v) in vertices.iter().enumerate() {
            let p = v.point;
            if v.next == v.prev {
                // One end of a two-vertex wall: two nodes beyond it, one on each side.
                let u = normalize(p - vertices[v.next as usize].point);
                let n = outward(u);
                candidates.push((p + d * (u + n), None));
                candidates.push((p + d * (u - n), None));
                continue;
            }
            if !v.is_convex {
                continue;
            }
            let u_in = normalize(p - vertices[v.prev as usize].point);
            let u_out = v.unit_dir;
            if det(u_in, u_out) <= 1e-4 {
                // Straight through (or reflex): no node needed.
                continue;
            }
            let (n1, n2) = (outward(u_in), outward(u_out));
            let cos = dot(n1, n2);
            if 1.0 + cos >= 0.5 {
                candidates.push((p + (n1 + n2) * (d / (1.0 + cos)), Some(i)));
            } else {
                candidates.push((p + d * (n1 + u_in), None));
                candidates.push((p + d * (n2 - u_out), None));
            }
        }
        let mut nodes = Vec::new();
        let mut anchors = Vec::new();
        let mut corners = Vec::new();
        for (point, anchor) in candidates {
            if obstacles.contains_point(point)
                || obstacles.distance_to_edges_near(point, radius) < radius
            {
                continue;
            }
            nodes.push(point);
            anchors.push(anchor);
            corners.push(anchor.map(|c| {
                let v = &vertices[c];
                [
                    vertices[v.prev as usize].point,
                    vertices[v.next as usize].point,
                ]
            }));
        }
        // The old node each node is, if it is one (same place, same corner), and the
        // box, widened by the radius, outside which old links still hold.
        let was: Vec<Option<u32>> = match old {
            Some((map, _)) => {
                let bits = |p: Vec2, c: &Option<[Vec2; 2]>| {
                    let b = |q: Vec2| [q.x.to_bits(), q.y.to_bits()];
                    (b(p), c.map(|[u, w]| (b(u), b(w))))
                };
                let index: std::collections::HashMap<_, u32> = map
                    .nodes
                    .iter()
                    .zip(&map.corners)
                    .enumerate()
                    .map(|(k, (&p, c))| (bits(p, c), k as u32))
                    .collect();
                nodes
                    .iter()
                    .zip(&corners)
                    .map(|(&p, c)| index.get(&bits(p, c)).copied())
                    .collect()
            }
            None => vec![None; nodes.len()],
        };
        let pad = Vec2::splat(radius * (1.0 + 1e-4) + 1e-4);
        let reused = |i: usize, j: usize| -> Option<bool> {
            let (map, (lo, hi)) = old?;
            let (a, b) = (was[i]?, was[j]?);
            // An empty box (nothing changed) meets nothing.
            if lo.cmple(hi).all() && segment_meets_box(nodes[i], nodes[j], lo - pad, hi + pad) {
                return None;
            }
            Some(map.linked(a as usize, b))
        };
        // Tangency: a shortest path bends round a corner, so both neighbours of the corner
        // lie on one side of the link.
        let tangent = |from: usize, to: Vec2| -> bool {
            let Some(c) = anchors[from] else { return true };
            let v = &vertices[c];
            let a = nodes[from];
            let dir = to - a;
            let s1 = det(dir, vertices[v.prev as usize].point - a);
            let s2 = det(dir, vertices[v.next as usize].point - a);
            s1 * s2 >= 0.0
        };
        let mut adjacency: Vec<Vec<(u32, f32)>> = vec![Vec::new(); nodes.len()];
        for i in 0..nodes.len() {
            for j in i + 1..nodes.len() {
                if !tangent(i, nodes[j]) || !tangent(j, nodes[i]) {
                    continue;
                }
                let clear = match reused(i, j) {
                    Some(linked) => linked,
                    None => obstacles.segment_clear(nodes[i], nodes[j], radius),
                };
                if clear {
                    let w = nodes[i].distance(nodes[j]);
                    adjacency[i].push((j as u32, w));
                    adjacency[j].push((i as u32, w));
                }
            }
        }
        let mut offsets = Vec::with_capacity(nodes.len() + 1);
        let mut links = Vec::new();
        offsets.push(0);
        for list in adjacency {
            links.extend(list);
            offsets.push(links.len() as u32);
        }
        Roadmap {
            radius,
            margin: margin.max(0.0),
            nodes,
            corners,
            offsets,
            links,
        }
    }

    /// The agent radius the graph was built for, m.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// Node positions, m.
    pub fn nodes(&self) -> &[Vec2] {
        &self.nodes
    }

    /// Heap memory this roadmap holds, bytes.
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Vec2>()
            + self.corners.len() * std::mem::size_of::<Option<[Vec2; 2]>>()
            + self.offsets.len() * std::mem::size_of::<u32>()
            + self.links.len() * std::mem::size_of::<(u32, f32)>()
    }

    /// Number of links (each counted once).
    pub fn link_count(&self) -> usize {
        self.links.len() / 2
    }

    /// The links of node `i`: (other node, length in m), in increasing node order.
    pub fn links(&self, i: usize) -> &[(u32, f32)] {
        &self.links[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// Shortest paths from every node to `goal` (m): Dijkstra from the goal, which links to
    /// every node that sees it with clearance `radius` (or, if none does, with plain line of
    /// sight).
    pub fn field(&self, obstacles: &ObstacleSet, goal: Vec2) -> RoadmapField {
        let n = self.nodes.len();
        let mut dist = vec![f32::INFINITY; n];
        let mut next = vec![TO_GOAL; n];
        let mut heap = BinaryHeap::new();
        for clearance in [self.radius, 0.0] {
            for (i, &node) in self.nodes.iter().enumerate() {
                if obstacles.segment_clear(node, goal, clearance) {
                    dist[i] = node.distance(goal);
                    heap.push(Reverse((dist[i].to_bits(), i as u32)));
                }
            }
            if !heap.is_empty() {
                break;
            }
        }
        while let Some(Reverse((bits, i))) = heap.pop() {
            let d = f32::from_bits(bits);
            if d > dist[i as usize] {
                continue;
            }
            for &(j, w) in self.links(i as usize) {
                let nd = d + w;
                if nd < dist[j as usize] {
                    dist[j as usize] = nd;
                    next[j as usize] = i;
                    heap.push(Reverse((nd.to_bits(), j)));
                }
            }
        }
        RoadmapField { goal, dist, next }
    }

    /// Where an agent at `query.from` heading for `field`'s goal should walk: straight at
    /// `query.target` when the segment to it keeps `query.clearance` from the edges,
    /// otherwise at the visible node minimising `|from − node| + dist(node, goal)`, skipping
    /// `query.avoid`. When nothing is visible with the clearance, plain line of sight is
    /// tried; `None` when even that finds nothing.
    ///
    /// `scratch` is working memory, reused between calls.
    pub fn waypoint(
        &self,
        field: &RoadmapField,
        obstacles: &ObstacleSet,
        query: WaypointQuery,
        scratch: &mut WaypointScratch,
    ) -> Option<Waypoint> {
        self.search(field, obstacles, query, None, scratch)
    }

    /// [`Roadmap::waypoint`] for an agent known to see node `seen` with
    /// `query.clearance` (from [`Roadmap::follow`]): the same answer, found by testing only
    /// the nodes cheaper than `seen` (a `seen` that is `query.avoid` bounds nothing). The
    /// answer differs from [`Roadmap::waypoint`]'s if the agent does not in fact see `seen`.
    pub fn waypoint_seeing(
        &self,
        field: &RoadmapField,
        obstacles: &ObstacleSet,
        query: WaypointQuery,
        seen: u32,
        scratch: &mut WaypointScratch,
    ) -> Option<Waypoint> {
        self.search(field, obstacles, query, Some(seen), scratch)
    }

    /// The waypoint search; with `seen`, only nodes cheaper than that visible one are
    /// candidates, and it is the answer if none of them is visible.
    fn search(
        &self,
        field: &RoadmapField,
        obstacles: &ObstacleSet,
        query: WaypointQuery,
        seen: Option<u32>,
        scratch: &mut WaypointScratch,
    ) -> Option<Waypoint> {
        let WaypointQuery {
            from: p,
            target,
            clearance,
            avoid,
        } = query;
        if obstacles.segment_clear(p, target, clearance) {
            return Some(Waypoint {
                point: target,
                node: None,
                remaining: p.distance(target),
                plain: false,
            });
        }
        // The visible node known, as a key, and its waypoint.
        let known = seen
            .filter(|&w| avoid != Some(w))
            .filter(|&w| field.dist.get(w as usize).is_some_and(|d| d.is_finite()))
            .map(|w| {
                let cost = p.distance(self.nodes[w as usize]) + field.dist[w as usize];
                (key(cost, w), self.waypoint_at(field, p, w, cost))
            });
        let bound = known.map(|(k, _)| k);
        // An agent nearer an edge than the clearance sees nothing with it: every segment
        // from it passes that near the edge. (The small allowance keeps the shortcut on
        // the safe side of rounding.)
        let pressed = known.is_none()
            && obstacles.distance_to_edges_near(p, clearance) < clearance * (1.0 - 1e-5);
        let passes: &[f32] = if pressed { &[0.0] } else { &[clearance, 0.0] };
        for &c in passes {
            if c != clearance && obstacles.segment_clear(p, target, c) {
                return Some(Waypoint {
                    point: target,
                    node: None,
                    remaining: p.distance(target),
                    plain: true,
                });
            }
            // Candidates are tried cheapest first (ties by node index) and the first visible
            // one wins: a binary heap, built in linear time, yields them in that order
            // without sorting the ones never reached.
            let keys = std::mem::take(&mut scratch.0);
            let mut heap = BinaryHeap::from(self.candidates(field, p, avoid, bound, keys));
            let mut found = None;
            // The edges that hid the last candidates: most candidates hide behind the same
            // few buildings, and testing an edge costs far less than a search.
            let mut blockers = [u32::MAX; 4];
            let mut hits = 0;
            while let Some(Reverse(key)) = heap.pop() {
                // Costs are finite and not negative, so their bits order like the numbers.
                let (cost, i) = (f32::from_bits((key >> 32) as u32), key as u32);
                let node = self.nodes[i as usize];
                if blockers
                    .iter()
                    .any(|&e| obstacles.edge_blocks(e, p, node, c))
                {
                    continue;
                }
                match obstacles.segment_blocker(p, node, c) {
                    Some(edge) => {
                        blockers[hits % blockers.len()] = edge;
                        hits += 1;
                    }
                    None => {
                        let wp = self.waypoint_at(field, p, i, cost);
                        found = Some(Waypoint {
                            plain: c != clearance,
                            ..wp
                        });
                        break;
                    }
                }
            }
            scratch.0 = heap.into_vec();
            if found.is_some() {
                return found;
            }
            if let Some((_, wp)) = known {
                return Some(wp);
            }
        }
        None
    }
}

impl Roadmap {
    /// Where an agent at `query.from` that steered at node `sight.node` should walk now, by
    /// its shortest path: on along the path while it sees the next hop (or the goal, at
    /// `query.target`), else still at its node; `None` when it no longer sees its node, so
    /// that the caller looks for the best visible node ([`Roadmap::waypoint`]). An agent
    /// whose sight is of the goal ([`TO_GOAL`]) walks at it while it sees it. Visibility
    /// is tested with `query.clearance` (or plain, if the sight is [`Sight::new`]'s
    /// `plain`), as [`ObstacleSet::segment_clear`] judges it. The path is not followed onto
    /// `query.avoid`, and a sight of that node is `None`.
    ///
    /// `sight` is updated (the node moves on along the path), and remembers what spares
    /// most calls any search of the obstacles: how far the agent may move before its node
    /// could be hidden, and the edge that last hid the next hop.
    pub fn follow(
        &self,
        field: &RoadmapField,
        obstacles: &ObstacleSet,
        query: WaypointQuery,
        sight: &mut Sight,
    ) -> Option<Followed> {
        let WaypointQuery {
            from: p,
            target,
            clearance,
            avoid,
        } = query;
        if avoid == Some(sight.node) {
            return None;
        }
        let clearance = if sight.plain { 0.0 } else { clearance };
        if sight.node == TO_GOAL {
            // Walking at the goal. A goal region's nearest point moves no more than the
            // agent, so the remembered margin holds for it too.
            if !sight.still_sees(p) {
                let margin = obstacles
                    .segment_sight(p, target, clearance, SIGHT_LIMIT)
                    .ok()?;
                sight.seen_from(p, margin);
            }
            let waypoint = Waypoint {
                point: target,
                node: None,
                remaining: p.distance(target),
                plain: sight.plain,
            };
            return Some(Followed {
                waypoint,
                seen: None,
            });
        }
        let i = sight.node as usize;
        if !field.dist.get(i)?.is_finite() {
            return None;
        }
        if !sight.still_sees(p) {
            let margin = obstacles
                .segment_sight(p, self.nodes[i], clearance, SIGHT_LIMIT)
                .ok()?;
            sight.seen_from(p, margin);
        }
        loop {
            let hop = field.next[sight.node as usize];
            if avoid == Some(hop) {
                break;
            }
            let q = if hop == TO_GOAL {
                target
            } else {
                self.nodes[hop as usize]
            };
            if obstacles.edge_blocks(sight.blocker, p, q, clearance) {
                break;
            }
            match obstacles.segment_sight(p, q, clearance, SIGHT_LIMIT) {
                Err(edge) => {
                    sight.blocker = edge;
                    break;
                }
                Ok(_) if hop == TO_GOAL => {
                    let waypoint = Waypoint {
                        point: target,
                        node: None,
                        remaining: p.distance(target),
                        plain: sight.plain,
                    };
                    return Some(Followed {
                        waypoint,
                        seen: None,
                    });
                }
                Ok(margin) => {
                    *sight = Sight::new(hop, sight.plain);
                    sight.seen_from(p, margin);
                }
            }
        }
        let at = sight.node;
        let cost = p.distance(self.nodes[at as usize]) + field.dist[at as usize];
        Some(Followed {
            waypoint: self.waypoint_at(field, p, at, cost),
            seen: Some(at),
        })
    }

    /// Every node with a path to `field`'s goal but `avoid`, as keys ordered by the cost of
    /// the path from `p` through it (m) and then by node index ([`key`]), in `keys`
    /// (emptied first); with a `bound`, only the keys below it.
    fn candidates(
        &self,
        field: &RoadmapField,
        p: Vec2,
        avoid: Option<u32>,
        bound: Option<u64>,
        mut keys: Vec<Reverse<u64>>,
    ) -> Vec<Reverse<u64>> {
        keys.clear();
        // A node's cost is at least its distance to the goal, so nodes farther from the
        // goal than the bound's cost are skipped before their distance from `p` is taken.
        let reach = bound.map_or(f32::INFINITY, |b| f32::from_bits((b >> 32) as u32));
        let bound = bound.unwrap_or(u64::MAX);
        for (i, (&node, &d)) in self.nodes.iter().zip(&field.dist).enumerate() {
            if d.is_finite() && d <= reach && avoid != Some(i as u32) {
                let k = key(p.distance(node) + d, i as u32);
                if k < bound {
                    keys.push(Reverse(k));
                }
            }
        }
        keys
    }

    /// The waypoint of an agent at `p` that sees node `i`, whose path through it costs
    /// `cost` (m): the node, or its next hop when the agent stands on it.
    fn waypoint_at(&self, field: &RoadmapField, p: Vec2, i: u32, cost: f32) -> Waypoint {
        let node = self.nodes[i as usize];
        if p.distance_squared(node) > 1e-6 {
            return Waypoint {
                point: node,
                node: Some(i),
                remaining: cost,
                plain: false,
            };
        }
        let hop = field.next[i as usize];
        let point = if hop == TO_GOAL {
            field.goal
        } else {
            self.nodes[hop as usize]
        };
        Waypoint {
            point,
            node: (hop != TO_GOAL).then_some(hop),
            remaining: cost,
            plain: false,
        }
    }
}

impl RoadmapField {
    /// Heap memory a field over a roadmap of `nodes` nodes holds, bytes: a distance and a
    /// next node per node.
    pub fn bytes_for(nodes: usize) -> usize {
        nodes.saturating_mul(std::mem::size_of::<f32>() + std::mem::size_of::<u32>())
    }

    /// Heap memory this field holds, bytes.
    pub fn bytes(&self) -> usize {
        Self::bytes_for(self.dist.len())
    }

    /// The goal point, m.
    pub fn goal(&self) -> Vec2 {
        self.goal
    }

    /// Path length from node `i` to the goal, m (infinite when unreachable).
    pub fn distance(&self, i: usize) -> f32 {
        self.dist[i]
    }

    /// The next hop from node `i`: another node, or [`TO_GOAL`].
    pub fn next(&self, i: usize) -> u32 {
        self.next[i]
    }

    /// The shortest path from `from` to the goal as a list of points (m), starting at
    /// `from` and ending at the goal, for agents of the roadmap's radius; `None` when the
    /// goal cannot be reached.
    pub fn path(
        &self,
        roadmap: &Roadmap,
        obstacles: &ObstacleSet,
        from: Vec2,
    ) -> Option<Vec<Vec2>> {
        let mut scratch = WaypointScratch::default();
        let query = WaypointQuery {
            from,
            target: self.goal,
            clearance: roadmap.radius,
            avoid: None,
        };
        let first = roadmap.waypoint(self, obstacles, query, &mut scratch)?;
        let mut path = vec![from, first.point];
        let mut at = first.node;
        while let Some(i) = at {
            let hop = self.next[i as usize];
            if hop == TO_GOAL {
                path.push(self.goal);
                break;
            }
            path.push(roadmap.nodes[hop as usize]);
            at = Some(hop);
        }
        Some(path)
    }
}

#[cfg(test)]
mod tests;
