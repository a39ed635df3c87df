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
use throng_core::{det, dot, normalize};

/// How a roadmap is built.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct RoadmapConfig {
    /// How much farther than the agent radius from the obstacle edges the nodes sit, m.
    /// Default 0.1.
    pub margin: f32,
}

impl Default for RoadmapConfig {
    fn default() -> Self {
        RoadmapConfig { margin: 0.1 }
    }
}

/// `next` value of a node whose next hop is the goal itself.
pub const TO_GOAL: u32 = u32::MAX;

/// A visibility graph for agents of one radius.
#[derive(Clone, Debug, Default)]
pub struct Roadmap {
    radius: f32,
    nodes: Vec<Vec2>,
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

/// Outward (walkable-side) normal of an edge with unit direction `u`: agents keep to the
/// right of every edge.
fn outward(u: Vec2) -> Vec2 {
    Vec2::new(u.y, -u.x)
}

impl Roadmap {
    /// Builds the graph for agents of `radius` (m) around `obstacles`, whose edges `edges`
    /// indexes; nodes sit `radius + margin` (m) off the corners.
    pub fn build(obstacles: &ObstacleSet, radius: f32, margin: f32) -> Self {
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
        for (point, anchor) in candidates {
            if obstacles.contains_point(point)
                || obstacles.distance_to_edges_near(point, radius) < radius
            {
                continue;
            }
            nodes.push(point);
            anchors.push(anchor);
        }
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
                if obstacles.segment_clear(nodes[i], nodes[j], radius) {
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
            nodes,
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
        scratch: &mut Vec<Reverse<u64>>,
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
            });
        }
        for c in [clearance, 0.0] {
            if c != clearance && obstacles.segment_clear(p, target, c) {
                return Some(Waypoint {
                    point: target,
                    node: None,
                    remaining: p.distance(target),
                });
            }
            // Candidates are tried cheapest first (ties by node index) and the first visible
            // one wins: a binary heap, built in linear time, yields them in that order
            // without sorting the ones never reached.
            let mut heap =
                BinaryHeap::from(self.candidates(field, p, avoid, std::mem::take(scratch)));
            let mut found = None;
            while let Some(Reverse(key)) = heap.pop() {
                // Costs are finite and not negative, so their bits order like the numbers.
                let (cost, i) = (f32::from_bits((key >> 32) as u32), key as u32);
                if obstacles.segment_clear(p, self.nodes[i as usize], c) {
                    found = Some(self.waypoint_at(field, p, i, cost));
                    break;
                }
            }
            *scratch = heap.into_vec();
            if found.is_some() {
                return found;
            }
        }
        None
    }
}

impl Roadmap {
    /// Every node with a path to `field`'s goal but `avoid`, as keys ordered by the cost of
    /// the path from `p` through it (m) and then by node index, in `keys` (emptied first).
    fn candidates(
        &self,
        field: &RoadmapField,
        p: Vec2,
        avoid: Option<u32>,
        mut keys: Vec<Reverse<u64>>,
    ) -> Vec<Reverse<u64>> {
        keys.clear();
        for (i, (&node, &d)) in self.nodes.iter().zip(&field.dist).enumerate() {
            if d.is_finite() && avoid != Some(i as u32) {
                let cost = p.distance(node) + d;
                keys.push(Reverse((u64::from(cost.to_bits()) << 32) | i as u64));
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
        let mut scratch = Vec::new();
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
mod tests {
    use super::*;
    use throng_core::ObstacleKind;

    fn square(set: &mut ObstacleSet, min: Vec2, max: Vec2) {
        set.add(
            &[min, Vec2::new(max.x, min.y), max, Vec2::new(min.x, max.y)],
            ObstacleKind::Solid,
        )
        .unwrap();
    }

    fn length(path: &[Vec2]) -> f32 {
        path.windows(2).map(|w| w[0].distance(w[1])).sum()
    }

    #[test]
    fn square_gets_four_mitre_nodes_linked_round_its_sides() {
        let mut set = ObstacleSet::new();
        square(&mut set, Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0));
        let map = Roadmap::build(&set, 0.5, 0.1);
        assert_eq!(map.nodes().len(), 4);
        for n in map.nodes() {
            assert!((n.abs() - Vec2::splat(1.6)).length() < 1e-5, "{n}");
        }
        // Each corner sees its two neighbours; the diagonals cross the square.
        assert_eq!(map.link_count(), 4);
    }

    #[test]
    fn path_goes_round_a_square_not_through_it() {
        let mut set = ObstacleSet::new();
        square(&mut set, Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0));
        let map = Roadmap::build(&set, 0.5, 0.1);
        let goal = Vec2::new(5.0, 0.0);
        let field = map.field(&set, goal);
        let from = Vec2::new(-5.0, 0.0);
        let path = field.path(&map, &set, from).unwrap();
        // Round one side: from, two corners, goal.
        assert_eq!(path.len(), 4, "{path:?}");
        assert_eq!(path[0], from);
        assert_eq!(*path.last().unwrap(), goal);
        for w in path.windows(2) {
            assert!(set.segment_clear(w[0], w[1], 0.5), "{} → {}", w[0], w[1]);
        }
        let shortest = 2.0 * Vec2::new(-5.0, 0.0).distance(Vec2::new(-1.6, 1.6)) + 3.2;
        assert!((length(&path) - shortest).abs() < 1e-4, "{}", length(&path));
        // Symmetric choice resolved by node index, the same every time.
        assert_eq!(field.path(&map, &set, from).unwrap(), path);
    }

    #[test]
    fn no_path_through_walls() {
        // A closed room (boundary) with a solid pillar inside; a goal outside the room is
        // unreachable, a goal behind the pillar is reached round it.
        let mut set = ObstacleSet::new();
        set.add(
            &[
                Vec2::new(-10.0, -10.0),
                Vec2::new(-10.0, 10.0),
                Vec2::new(10.0, 10.0),
                Vec2::new(10.0, -10.0),
            ],
            ObstacleKind::Boundary,
        )
        .unwrap();
        square(&mut set, Vec2::new(-2.0, -2.0), Vec2::new(2.0, 2.0));
        let map = Roadmap::build(&set, 0.5, 0.1);
        // The room's corners are not convex from inside: only the pillar's four nodes.
        assert_eq!(map.nodes().len(), 4);
        let outside = map.field(&set, Vec2::new(20.0, 0.0));
        assert!((0..4).all(|i| outside.distance(i).is_infinite()));
        assert!(outside.path(&map, &set, Vec2::new(-5.0, 0.0)).is_none());
        let behind = map.field(&set, Vec2::new(5.0, 0.0));
        let path = behind.path(&map, &set, Vec2::new(-5.0, 0.0)).unwrap();
        assert_eq!(path.len(), 4);
        assert!(path.iter().all(|p| p.x.abs() < 10.0 && p.y.abs() < 10.0));
    }

    #[test]
    fn thin_wall_is_walked_round_its_ends() {
        let mut set = ObstacleSet::new();
        set.add(
            &[Vec2::new(0.0, -3.0), Vec2::new(0.0, 3.0)],
            ObstacleKind::Solid,
        )
        .unwrap();
        let map = Roadmap::build(&set, 0.5, 0.1);
        assert_eq!(map.nodes().len(), 4);
        let field = map.field(&set, Vec2::new(4.0, 0.0));
        let path = field.path(&map, &set, Vec2::new(-4.0, 0.0)).unwrap();
        assert_eq!(path.len(), 4, "{path:?}");
        assert!(path[1].y.abs() > 3.0 && path[2].y.abs() > 3.0);
        assert!(path[1].x < 0.0 && path[2].x > 0.0);
    }
}
