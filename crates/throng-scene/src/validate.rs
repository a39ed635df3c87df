//! Checks shared by every scene format: obstacle polygons and start positions (inside
//! obstacles, overlapping each other). Numeric ranges are in [`crate::limits`].

use crate::scene::ObstacleSpec;
use throng_core::glam::Vec2;
use throng_core::{validate_polygon, DiscContact};
use throng_core::{DiscIndex, ObstacleError, ObstacleKind, ObstacleSet};

/// Discs closer than this fraction of their radii sum (or of the radius, for an edge) are
/// taken as merely touching, so that agents placed exactly side by side are accepted.
pub(crate) const TOUCH: f32 = 1e-5;

/// Most agents a scene may hold at the start (and most a spawner may add): beyond this a
/// typo such as `count = 4000000000` would exhaust memory instead of giving an error.
pub(crate) const MAX_AGENTS: u64 = 10_000_000;

/// A number for a message: at most three decimals, without trailing zeros.
pub(crate) fn num(v: f32) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// A point for a message: `(x, y)`.
pub(crate) fn point(p: Vec2) -> String {
    format!("({}, {})", num(p.x), num(p.y))
}

/// Checks a polygon for use as an obstacle of `kind`, in words a scene author can act on.
pub(crate) fn check_polygon(vertices: &[Vec2], kind: ObstacleKind) -> Result<(), String> {
    match (kind, vertices.len()) {
        (ObstacleKind::Boundary, n) if n < 3 => {
            return Err(format!(
                "an enclosing boundary needs at least 3 vertices, got {n}: it must enclose \
                 the agents (two vertices make a wall, which is a solid obstacle)"
            ))
        }
        (ObstacleKind::Solid, n) if n < 2 => {
            return Err(format!(
                "an obstacle needs at least 2 vertices (2 make a wall, 3 or more a \
                 polygon), got {n}"
            ))
        }
        _ => {}
    }
    validate_polygon(vertices, kind).map_err(|e| match e {
        ObstacleError::WrongWinding { expected, got } => {
            let fix = match kind {
                ObstacleKind::Solid => {
                    "list them the other way round, or set kind = \"boundary\" if agents \
                     belong inside"
                }
                ObstacleKind::Boundary => {
                    "list them the other way round, or set kind = \"solid\" if agents \
                     belong outside"
                }
            };
            let kind = match kind {
                ObstacleKind::Solid => "a solid obstacle",
                ObstacleKind::Boundary => "an enclosing boundary",
            };
            format!("the vertices run {got}, but {kind} must run {expected}: {fix}")
        }
        ObstacleError::SelfIntersecting { edge_a, edge_b } => format!(
            "the polygon crosses itself: edge {edge_a} (vertices {edge_a}–{}) meets edge \
             {edge_b} (vertices {edge_b}–{})",
            (edge_a + 1) % vertices.len(),
            (edge_b + 1) % vertices.len()
        ),
        ObstacleError::NonFiniteVertex { index } => {
            format!("vertex {index} is not a point of finite numbers")
        }
        other => other.to_string(),
    })
}

/// The obstacles of a scene (each already checked by [`check_polygon`]) in core's index;
/// on an error, the position of the polygon refused.
pub(crate) fn obstacle_set(specs: &[ObstacleSpec]) -> Result<ObstacleSet, (usize, ObstacleError)> {
    let mut set = ObstacleSet::new();
    set.add_all(specs.iter().map(|o| (o.vertices.as_slice(), o.kind)))?;
    Ok(set)
}

/// How a disc of radius `r` at `p` meets `obstacles`, an edge counting only when it is
/// nearer than `r` by more than the fraction [`TOUCH`] of `r`.
pub(crate) fn contact(obstacles: &ObstacleSet, p: Vec2, r: f32) -> Option<DiscContact> {
    obstacles.disc_contact(p, r * (1.0 - TOUCH))
}

/// What stops an agent from starting where it was put.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Conflict {
    /// Its centre is inside a solid obstacle (or outside a boundary).
    InsideObstacle(usize),
    /// Its disc crosses an obstacle edge.
    ObstacleOverlap(usize, f32),
    /// Its disc overlaps an earlier agent (id, distance between centres in m).
    Agent(u32, f32),
}

/// Start positions accepted so far, and the obstacles they must keep clear of.
pub(crate) struct Placer {
    obstacles: ObstacleSet,
    obstacle_names: Vec<String>,
    discs: DiscIndex,
    positions: Vec<(Vec2, f32)>,
    origins: Vec<u32>,
    origin_names: Vec<String>,
    /// Whether discs may overlap each other and obstacle edges.
    pub allow_overlap: bool,
}

impl Placer {
    /// A placer for agents of radius at most `max_radius` (m) among `obstacles` (see
    /// [`obstacle_set`]), named in messages by `obstacle_names`.
    pub fn new(
        obstacles: ObstacleSet,
        obstacle_names: Vec<String>,
        max_radius: f32,
        allow_overlap: bool,
    ) -> Self {
        Placer {
            obstacles,
            obstacle_names,
            discs: DiscIndex::with_cell(2.0 * max_radius.max(1e-3)),
            positions: Vec::new(),
            origins: Vec::new(),
            origin_names: Vec::new(),
            allow_overlap,
        }
    }

    /// The obstacles agents are placed against.
    pub fn obstacles(&self) -> &ObstacleSet {
        &self.obstacles
    }

    /// Starts a new origin (an `[[agents]]` entry or a group), named in messages.
    pub fn begin(&mut self, name: String) {
        self.origin_names.push(name);
    }

    /// Why a disc at `p` of radius `r` cannot start there, if it cannot. Overlaps are
    /// ignored when `allow_overlap` is set; a centre inside an obstacle never is.
    pub fn conflict(&self, p: Vec2, r: f32) -> Option<Conflict> {
        self.conflict_with(p, r, self.allow_overlap)
    }

    /// As [`Placer::conflict`], with overlaps allowed or not as asked.
    pub fn conflict_with(&self, p: Vec2, r: f32, allow_overlap: bool) -> Option<Conflict> {
        match contact(&self.obstacles, p, r) {
            Some(DiscContact::Inside { obstacle }) => {
                return Some(Conflict::InsideObstacle(obstacle))
            }
            Some(DiscContact::Overlap { obstacle, distance }) if !allow_overlap => {
                return Some(Conflict::ObstacleOverlap(obstacle, distance))
            }
            _ => {}
        }
        if allow_overlap {
            return None;
        }
        self.discs
            .overlapping(p, r, TOUCH)
            .map(|(id, d)| Conflict::Agent(id, d))
    }

    /// Whether a disc at `p` of radius `r` is clear of every obstacle (agents aside).
    pub fn clear_of_obstacles(&self, p: Vec2, r: f32) -> bool {
        contact(&self.obstacles, p, r).is_none()
    }

    /// Accepts a disc; its id is the number accepted before it.
    pub fn add(&mut self, p: Vec2, r: f32) {
        self.discs.insert(p, r);
        self.positions.push((p, r));
        self.origins
            .push(self.origin_names.len().saturating_sub(1) as u32);
    }

    /// Number of discs accepted.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// A sentence saying why agent `id`, at `p` with radius `r`, cannot start there.
    pub fn describe(&self, id: u32, p: Vec2, r: f32, conflict: &Conflict) -> String {
        const ALLOW: &str = "move it, or set allow_overlap = true in [simulation]";
        match conflict {
            Conflict::InsideObstacle(o) => format!(
                "agent {id} at {} starts inside {}",
                point(p),
                self.obstacle_names[*o]
            ),
            Conflict::ObstacleOverlap(o, d) => format!(
                "agent {id} at {} overlaps {}: its centre is {} m from an edge, less than \
                 its radius {} m; {ALLOW}",
                point(p),
                self.obstacle_names[*o],
                num(*d),
                num(r)
            ),
            Conflict::Agent(other, d) => {
                let (q, rq) = self.positions[*other as usize];
                let origin = &self.origin_names[self.origins[*other as usize] as usize];
                format!(
                    "agent {id} at {} overlaps agent {other} at {} (from {origin}): their \
                     centres are {} m apart, less than the sum of their radii {} m; {ALLOW}",
                    point(p),
                    point(q),
                    num(*d),
                    num(r + rq)
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_plainly() {
        assert_eq!(num(0.19999981), "0.2");
        assert_eq!(num(-0.0001), "0");
        assert_eq!(num(12.0), "12");
    }

    #[test]
    fn polygons_are_explained() {
        let cw = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
        ];
        let m = check_polygon(&cw, ObstacleKind::Solid).unwrap_err();
        assert!(
            m.starts_with(
                "the vertices run clockwise, but a solid obstacle must run counter-clockwise"
            ),
            "{m}"
        );
        assert!(check_polygon(&cw, ObstacleKind::Boundary).is_ok());
        assert!(
            check_polygon(&cw[..2], ObstacleKind::Solid).is_ok(),
            "a wall"
        );
        let m = check_polygon(&cw[..1], ObstacleKind::Solid).unwrap_err();
        assert!(
            m.starts_with("an obstacle needs at least 2 vertices"),
            "{m}"
        );
        let m = check_polygon(&cw[..2], ObstacleKind::Boundary).unwrap_err();
        assert!(
            m.starts_with("an enclosing boundary needs at least 3 vertices, got 2"),
            "{m}"
        );
        let m = check_polygon(&[cw[0], cw[0]], ObstacleKind::Solid).unwrap_err();
        assert!(m.contains("repeat"), "a wall of zero length: {m}");
        let bowtie = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(0.0, 2.0),
            Vec2::new(-1.0, 1.0),
        ];
        let m = check_polygon(&bowtie, ObstacleKind::Solid).unwrap_err();
        assert!(m.contains("crosses itself"), "{m}");
    }

    #[test]
    fn placer_refuses_overlaps_unless_allowed_but_never_insides() {
        let block = ObstacleSpec {
            vertices: vec![
                Vec2::new(0.0, 0.0),
                Vec2::new(2.0, 0.0),
                Vec2::new(2.0, 2.0),
                Vec2::new(0.0, 2.0),
            ],
            kind: ObstacleKind::Solid,
        };
        let set = obstacle_set(std::slice::from_ref(&block)).unwrap();
        let mut p = Placer::new(set.clone(), vec!["obstacles[0]".into()], 0.5, false);
        p.begin("agents[0]".into());
        assert_eq!(p.conflict(Vec2::new(-2.0, 0.0), 0.5), None);
        p.add(Vec2::new(-2.0, 0.0), 0.5);
        let c = p.conflict(Vec2::new(-2.5, 0.0), 0.5).unwrap();
        assert!(matches!(c, Conflict::Agent(0, _)));
        let m = p.describe(1, Vec2::new(-2.5, 0.0), 0.5, &c);
        assert!(
            m.contains("overlaps agent 0 at (-2, 0) (from agents[0])"),
            "{m}"
        );
        assert_eq!(
            p.conflict(Vec2::new(1.0, 1.0), 0.5),
            Some(Conflict::InsideObstacle(0))
        );
        let mut lax = Placer::new(set, vec!["obstacles[0]".into()], 0.5, true);
        lax.add(Vec2::new(-2.0, 0.0), 0.5);
        assert_eq!(lax.conflict(Vec2::new(-2.5, 0.0), 0.5), None);
        assert_eq!(lax.conflict(Vec2::new(2.2, 1.0), 0.5), None);
        assert_eq!(
            lax.conflict(Vec2::new(1.0, 1.0), 0.5),
            Some(Conflict::InsideObstacle(0))
        );
    }
}
