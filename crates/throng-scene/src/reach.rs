//! Which parts of the free space an agent can reach from where it starts: a raster of the
//! scene at a fraction of the agents' radius, where a cell is closed only when every point
//! of it is certainly out of reach of an agent's centre (within the radius of an edge), and
//! the open cells are joined into connected pieces.
//!
//! The raster errs one way only. A point an agent's centre can occupy always lies in an open
//! cell, and a path of such points crosses a chain of open cells that touch (edge or
//! corner), so two points an agent can travel between always share a piece. When a goal
//! shares no piece with an agent's start, no path wide enough for the agent leads there:
//! the goal is walled off, or reached only through gaps narrower than the agent. The
//! converse does not hold; gaps a little narrower than the agent may look open, and a scene
//! too large to raster finely enough is not judged at all.
//!
//! Memory: about [`MAX_CELLS`] cells (never more than twice as many) of 4 bytes, and a fill
//! list of at most as many.

use throng_core::glam::Vec2;
use throng_core::ObstacleSet;
use throng_nav::Goal;

/// Most cells of the raster (4 M: 16 MiB of labels). A scene larger than this many cells of
/// half the smallest agent radius is rastered more coarsely, and not judged at all once its
/// cells grow wider than an agent could be sure to be stopped by.
pub(crate) const MAX_CELLS: usize = 1 << 22;

/// A cell's state: closed, or open and not yet given a piece; pieces are numbered from 2.
const CLOSED: u32 = 0;
const OPEN: u32 = 1;

/// The free space of a scene for agents of one radius, in connected pieces.
pub(crate) struct Reach {
    /// Lower-left corner of cell (0, 0), m.
    origin: Vec2,
    /// Side of a cell, m.
    cell: f32,
    columns: usize,
    rows: usize,
    /// Per cell, row by row: [`CLOSED`], [`OPEN`], or the piece it belongs to.
    labels: Vec<u32>,
    next_piece: u32,
    /// The fill's work list, kept between fills.
    queue: Vec<u32>,
}

impl Reach {
    /// The raster of `set` for agents of radius `radius`, m, over the obstacles and the box
    /// `min`..`max` (every start and goal of the scene), with a margin of open cells all
    /// round, so that a way round the outside is found too; `None` when the scene has no
    /// obstacles or is too large for a raster that could tell anything.
    pub fn new(set: &ObstacleSet, min: Vec2, max: Vec2, radius: f32) -> Option<Reach> {
        if set.is_empty() || radius.is_nan() || radius <= 0.0 {
            return None;
        }
        let (min, max) = set
            .vertices()
            .iter()
            .fold((min, max), |(lo, hi), v| (lo.min(v.point), hi.max(v.point)));
        let extent = max - min + Vec2::splat(2.0 * radius);
        // Half the radius across, or coarser if that would be too many cells.
        let area = extent.x as f64 * extent.y as f64;
        let coarsest = (area / MAX_CELLS as f64).sqrt() as f32 * 1.01;
        let cell = (radius * 0.5).max(coarsest);
        let half_diagonal = cell * std::f32::consts::FRAC_1_SQRT_2;
        // A cell is closed when its centre lies nearer an edge than this: then every point
        // of it lies within the radius. Crossing an edge's band takes a centre within
        // `half_diagonal` of the edge, so the band stops paths only if it is wider.
        let band = (radius - half_diagonal) * (1.0 - 1e-4);
        if !cell.is_finite() || band.is_nan() || band <= half_diagonal {
            return None;
        }
        let margin = Vec2::splat(radius + 2.0 * cell);
        let (min, extent) = (min - margin, max - min + 2.0 * margin);
        let columns = ((extent.x / cell).ceil() as usize).max(1);
        let rows = ((extent.y / cell).ceil() as usize).max(1);
        if columns.checked_mul(rows)? > 2 * MAX_CELLS {
            return None;
        }
        let mut reach = Reach {
            origin: min,
            cell,
            columns,
            rows,
            labels: vec![OPEN; columns * rows],
            next_piece: OPEN + 1,
            queue: Vec::new(),
        };
        let vertices = set.vertices();
        for v in vertices {
            reach.close_near(v.point, vertices[v.next as usize].point, band);
        }
        Some(reach)
    }

    /// The centre of cell (`i`, `j`), m.
    fn centre(&self, i: usize, j: usize) -> Vec2 {
        self.origin + Vec2::new(i as f32 + 0.5, j as f32 + 0.5) * self.cell
    }

    /// The cells whose centres may lie within `pad` of the box `lo`..`hi`: column and row
    /// ranges, clamped to the raster.
    fn span(
        &self,
        lo: Vec2,
        hi: Vec2,
        pad: f32,
    ) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        let at = |v: f32, n: usize| -> usize { (v.max(0.0) as usize).min(n) };
        let a = (lo - Vec2::splat(pad) - self.origin) / self.cell - Vec2::splat(0.5);
        let b = (hi + Vec2::splat(pad) - self.origin) / self.cell + Vec2::splat(0.5);
        (
            at(a.x.floor(), self.columns)..at(b.x.ceil() + 1.0, self.columns),
            at(a.y.floor(), self.rows)..at(b.y.ceil() + 1.0, self.rows),
        )
    }

    /// Closes every cell whose centre lies within `band` of the segment `a`–`b`.
    fn close_near(&mut self, a: Vec2, b: Vec2, band: f32) {
        let (columns, rows) = self.span(a.min(b), a.max(b), band);
        for j in rows {
            for i in columns.clone() {
                if segment_distance(self.centre(i, j), a, b) < band {
                    self.labels[j * self.columns + i] = CLOSED;
                }
            }
        }
    }

    /// The cell that holds `p`, if the raster covers it.
    fn cell_of(&self, p: Vec2) -> Option<usize> {
        let q = (p - self.origin) / self.cell;
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return None;
        }
        let (i, j) = (q.x as usize, q.y as usize);
        (i < self.columns && j < self.rows).then_some(j * self.columns + i)
    }

    /// The piece of the open cell `k`, filling it first if it has none yet.
    fn piece(&mut self, k: usize) -> Option<u32> {
        match self.labels[k] {
            CLOSED => None,
            OPEN => {
                let piece = self.next_piece;
                self.next_piece += 1;
                self.fill(k, piece);
                Some(piece)
            }
            piece => Some(piece),
        }
    }

    /// Gives `piece` to every open cell joined to `start` through open cells that share an
    /// edge or a corner.
    fn fill(&mut self, start: usize, piece: u32) {
        let mut queue = std::mem::take(&mut self.queue);
        queue.clear();
        self.labels[start] = piece;
        queue.push(start as u32);
        while let Some(k) = queue.pop() {
            let (i, j) = (k as usize % self.columns, k as usize / self.columns);
            for nj in j.saturating_sub(1)..(j + 2).min(self.rows) {
                for ni in i.saturating_sub(1)..(i + 2).min(self.columns) {
                    let n = nj * self.columns + ni;
                    if self.labels[n] == OPEN {
                        self.labels[n] = piece;
                        queue.push(n as u32);
                    }
                }
            }
        }
        self.queue = queue;
    }

    /// The piece an agent starting at `p` moves in; `None` when its cell is closed (the
    /// agent starts against an edge, which only overlapping scenes allow) or outside.
    pub fn start_piece(&mut self, p: Vec2) -> Option<u32> {
        let k = self.cell_of(p)?;
        self.piece(k)
    }

    /// Every piece that holds part of `region`, where agents are released.
    pub fn pieces_in(&mut self, region: &Goal) -> Vec<u32> {
        let mut pieces = Vec::new();
        for k in self.cells_of(region, 0.0) {
            if let Some(p) = self.piece(k) {
                if !pieces.contains(&p) {
                    pieces.push(p);
                }
            }
        }
        pieces
    }

    /// Whether an agent moving in one of `pieces` could reach `goal`, taken as reached
    /// within `goal_radius` of a point goal, m.
    pub fn reaches(&mut self, pieces: &[u32], goal: &Goal, goal_radius: f32) -> bool {
        self.cells_of(goal, goal_radius)
            .into_iter()
            .any(|k| self.piece(k).is_some_and(|p| pieces.contains(&p)))
    }

    /// Every cell that may hold a point of `goal`'s arrival area (a point goal's disc of
    /// radius `goal_radius`).
    fn cells_of(&self, goal: &Goal, goal_radius: f32) -> Vec<usize> {
        let half_diagonal = self.cell * std::f32::consts::FRAC_1_SQRT_2;
        let half_cell = Vec2::splat(self.cell * 0.5);
        // A cell meets the area only if its centre lies this near it.
        let near = |c: Vec2| match *goal {
            Goal::Point(p) => c.distance(p) <= goal_radius + half_diagonal,
            Goal::Circle { center, radius } => c.distance(center) <= radius + half_diagonal,
            Goal::Rect { min, max } => {
                c.cmpge(min - half_cell).all() && c.cmple(max + half_cell).all()
            }
        };
        let (lo, hi, pad) = match *goal {
            Goal::Point(p) => (p, p, goal_radius + half_diagonal),
            Goal::Circle { center, radius } => (center, center, radius + half_diagonal),
            Goal::Rect { min, max } => (min, max, self.cell),
        };
        let (columns, rows) = self.span(lo, hi, pad);
        let mut cells = Vec::new();
        for j in rows {
            for i in columns.clone() {
                if near(self.centre(i, j)) {
                    cells.push(j * self.columns + i);
                }
            }
        }
        cells
    }
}

/// Distance from `p` to the segment `a`–`b`, m.
fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let len_sq = ab.length_squared();
    let t = if len_sq > 0.0 {
        ((p - a).dot(ab) / len_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use throng_core::ObstacleKind;

    /// A square room of side 10 m with walls 0.2 m thick, and a solid box in the middle.
    fn room(gap: f32) -> ObstacleSet {
        let mut set = ObstacleSet::new();
        // A wall across x = 0 from y = -5 to 5, with a gap of `gap` round y = 0.
        let wall = |y0: f32, y1: f32| {
            [
                Vec2::new(-0.1, y0),
                Vec2::new(0.1, y0),
                Vec2::new(0.1, y1),
                Vec2::new(-0.1, y1),
            ]
        };
        set.add(&wall(-5.0, -gap / 2.0), ObstacleKind::Solid)
            .unwrap();
        set.add(&wall(gap / 2.0, 5.0), ObstacleKind::Solid).unwrap();
        let boundary = [
            Vec2::new(-5.0, -5.0),
            Vec2::new(-5.0, 5.0),
            Vec2::new(5.0, 5.0),
            Vec2::new(5.0, -5.0),
        ];
        set.add(&boundary, ObstacleKind::Boundary).unwrap();
        set
    }

    fn judge(gap: f32, radius: f32) -> bool {
        let set = room(gap);
        let mut reach =
            Reach::new(&set, Vec2::new(-5.0, -5.0), Vec2::new(5.0, 5.0), radius).unwrap();
        let start = reach.start_piece(Vec2::new(-3.0, 0.0)).unwrap();
        reach.reaches(&[start], &Goal::Point(Vec2::new(3.0, 0.0)), 0.1)
    }

    #[test]
    fn a_gap_wider_than_the_agent_joins_the_halves_and_a_narrow_one_does_not() {
        assert!(judge(1.2, 0.5));
        assert!(judge(1.01, 0.5));
        assert!(!judge(0.4, 0.5));
        assert!(!judge(0.0, 0.5));
        // The same gap of 0.4 m lets a 0.15 m agent through.
        assert!(judge(0.4, 0.15));
    }

    #[test]
    fn a_goal_beside_the_start_is_reached() {
        let set = room(0.0);
        let mut reach = Reach::new(&set, Vec2::new(-5.0, -5.0), Vec2::new(5.0, 5.0), 0.3).unwrap();
        let start = reach.start_piece(Vec2::new(-3.0, 0.0)).unwrap();
        assert!(reach.reaches(&[start], &Goal::Point(Vec2::new(-2.0, 2.0)), 0.3));
        let rect = Goal::Rect {
            min: Vec2::new(2.0, -1.0),
            max: Vec2::new(4.0, 1.0),
        };
        assert!(!reach.reaches(&[start], &rect, 0.0));
        let spawn = Goal::Circle {
            center: Vec2::new(3.0, 3.0),
            radius: 1.0,
        };
        let pieces = reach.pieces_in(&spawn);
        assert_eq!(pieces.len(), 1);
        assert!(reach.reaches(&pieces, &rect, 0.0));
        assert!(!reach.reaches(&pieces, &Goal::Point(Vec2::new(-3.0, 0.0)), 0.3));
    }

    #[test]
    fn a_goal_closer_to_a_wall_than_the_agent_can_come_is_not_reached() {
        let set = room(0.0);
        let mut reach = Reach::new(&set, Vec2::new(-5.0, -5.0), Vec2::new(5.0, 5.0), 0.5).unwrap();
        let start = reach.start_piece(Vec2::new(-3.0, 0.0)).unwrap();
        // 0.05 m from the wall's face, reached within 0.05 m: the centre stops 0.5 m away.
        let goal = Goal::Point(Vec2::new(-0.15, 2.0));
        assert!(!reach.reaches(&[start], &goal, 0.05));
        // Reached within 0.6 m, it is.
        assert!(reach.reaches(&[start], &goal, 0.6));
    }

    #[test]
    fn a_scene_too_large_to_raster_is_not_judged() {
        let set = room(0.0);
        let far = Vec2::splat(1e6);
        assert!(Reach::new(&set, -far, far, 0.3).is_none());
        assert!(Reach::new(&ObstacleSet::new(), Vec2::ZERO, Vec2::ONE, 0.3).is_none());
    }
}
