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
//! too large to raster finely enough is not judged at all. The arithmetic is in `f64`,
//! relative to the raster's corner, with a margin for the rounding of the scene's own
//! `f32` coordinates, so that a scene far from the origin is judged as one near it.
//!
//! Memory: at most [`MAX_CELLS`] cells of 4 bytes (16 MiB) and a fill list of as many again
//! (32 MiB in all);
//! time: one pass over the cells near each edge, one fill of the open cells, and one pass
//! over the cells of each distinct goal.

use std::collections::HashMap;
use throng_core::glam::{DVec2, Vec2};
use throng_core::{segment_distance_f64 as segment_distance, ObstacleSet};
use throng_nav::Goal;

/// Most cells of the raster (4 M). A scene larger than this many cells of half the smallest
/// agent radius is rastered more coarsely, and not judged at all once its cells grow so
/// wide that a wall might not close a row of them.
pub(crate) const MAX_CELLS: usize = 1 << 22;

/// A cell's state: closed, or open and not yet given a piece; pieces are numbered from 2.
const CLOSED: u32 = 0;
const OPEN: u32 = 1;

/// The free space of a scene for agents of one radius, in connected pieces.
pub(crate) struct Reach {
    /// Lower-left corner of cell (0, 0), m.
    origin: DVec2,
    /// Side of a cell, m.
    cell: f64,
    /// A margin for rounding, m: cells are taken to meet an area this much beyond it.
    slack: f64,
    columns: usize,
    rows: usize,
    /// Per cell, row by row: [`CLOSED`], [`OPEN`], or the piece it belongs to.
    labels: Vec<u32>,
    next_piece: u32,
    /// The fill's work list, kept between fills.
    queue: Vec<u32>,
    /// The pieces each goal area meets, by the goal's and radius's bits.
    goals: HashMap<[u32; 5], Vec<u32>>,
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
        let (min, max, radius) = (min.as_dvec2(), max.as_dvec2(), radius as f64);
        // The scene's coordinates, and the step's arithmetic on them, are f32: anything may
        // be off by two of their spacings where they are largest.
        let largest = (min.abs().max(max.abs()).max_element() as f32).max(1.0);
        let spacing = (f32::from_bits(largest.to_bits() + 1) - largest) as f64;
        let slack = 2.0 * spacing + 1e-6 * radius;
        // Half the radius across, or coarser if that would be too many cells.
        let mut cell = radius * 0.5;
        let (columns, rows, origin) = loop {
            let margin = DVec2::splat(radius + 2.0 * cell);
            let extent = max - min + 2.0 * margin;
            let (columns, rows) = (extent.x / cell, extent.y / cell);
            if !(columns.is_finite() && rows.is_finite()) {
                return None;
            }
            let (columns, rows) = (columns.ceil().max(1.0), rows.ceil().max(1.0));
            if columns * rows <= MAX_CELLS as f64 {
                break (columns as usize, rows as usize, min - margin);
            }
            cell *= 1.1 * (columns * rows / MAX_CELLS as f64).sqrt();
        };
        let half_diagonal = cell * std::f64::consts::FRAC_1_SQRT_2;
        // A cell is closed when its centre lies nearer an edge than this: then every point
        // of it lies within the radius. Crossing an edge's band takes a centre within
        // `half_diagonal` of the edge, so the band stops paths only if it is wider.
        let band = radius - half_diagonal - slack;
        if band <= half_diagonal {
            return None;
        }
        let mut reach = Reach {
            origin,
            cell,
            slack,
            columns,
            rows,
            labels: vec![OPEN; columns * rows],
            next_piece: OPEN + 1,
            queue: Vec::new(),
            goals: HashMap::new(),
        };
        let vertices = set.vertices();
        for v in vertices {
            let (a, b) = (
                v.point.as_dvec2(),
                vertices[v.next as usize].point.as_dvec2(),
            );
            reach.close_near(a - origin, b - origin, band);
        }
        Some(reach)
    }

    /// The centre of cell (`i`, `j`), relative to the raster's corner, m.
    fn centre(&self, i: usize, j: usize) -> DVec2 {
        DVec2::new(i as f64 + 0.5, j as f64 + 0.5) * self.cell
    }

    /// The indices (clamped to `0..n`) of the cells whose centres may lie in `lo..=hi`,
    /// coordinates relative to the raster's corner.
    fn cells_between(&self, lo: f64, hi: f64, n: usize) -> std::ops::Range<usize> {
        let at = |v: f64| (v.max(0.0) as usize).min(n);
        at((lo / self.cell - 0.5).floor())..at((hi / self.cell - 0.5).ceil() + 1.0)
    }

    /// Closes every cell whose centre lies within `band` of the segment `a`–`b` (relative
    /// to the raster's corner), row by row over the part of the row the band covers.
    fn close_near(&mut self, a: DVec2, b: DVec2, band: f64) {
        let rows = self.cells_between(a.y.min(b.y) - band, a.y.max(b.y) + band, self.rows);
        for j in rows {
            let y = (j as f64 + 0.5) * self.cell;
            let Some((x0, x1)) = capsule_row(a, b, band, y) else {
                continue;
            };
            for i in self.cells_between(x0, x1, self.columns) {
                if segment_distance(self.centre(i, j), a, b) < band {
                    self.labels[j * self.columns + i] = CLOSED;
                }
            }
        }
    }

    /// The cell that holds `p`, if the raster covers it.
    fn cell_of(&self, p: Vec2) -> Option<usize> {
        let q = (p.as_dvec2() - self.origin) / self.cell;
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
        self.goal_pieces(region, 0.0).to_vec()
    }

    /// Whether an agent moving in one of `pieces` could reach `goal`, taken as reached
    /// within `goal_radius` of a point goal, m.
    pub fn reaches(&mut self, pieces: &[u32], goal: &Goal, goal_radius: f32) -> bool {
        self.goal_pieces(goal, goal_radius)
            .iter()
            .any(|p| pieces.contains(p))
    }

    /// The pieces that the arrival area of `goal` (a point goal's disc of radius
    /// `goal_radius`) meets, worked out once per distinct goal.
    fn goal_pieces(&mut self, goal: &Goal, goal_radius: f32) -> &[u32] {
        let key = match *goal {
            Goal::Point(p) => [0, p.x.to_bits(), p.y.to_bits(), goal_radius.to_bits(), 0],
            Goal::Circle { center, radius } => [
                1,
                center.x.to_bits(),
                center.y.to_bits(),
                radius.to_bits(),
                0,
            ],
            Goal::Rect { min, max } => [
                2,
                min.x.to_bits(),
                min.y.to_bits(),
                max.x.to_bits(),
                max.y.to_bits(),
            ],
        };
        if !self.goals.contains_key(&key) {
            let pieces = self.find_goal_pieces(goal, goal_radius);
            self.goals.insert(key, pieces);
        }
        &self.goals[&key]
    }

    /// Every piece of a cell that may hold a point of `goal`'s arrival area.
    fn find_goal_pieces(&mut self, goal: &Goal, goal_radius: f32) -> Vec<u32> {
        let reach_beyond = self.cell * std::f64::consts::FRAC_1_SQRT_2 + self.slack;
        let half_cell = self.cell * 0.5 + self.slack;
        let o = self.origin;
        // The area relative to the raster's corner: a disc (centre, radius) or a box.
        let (lo, hi, disc) = match *goal {
            Goal::Point(p) => {
                let c = p.as_dvec2() - o;
                let r = goal_radius as f64 + reach_beyond;
                (c - r, c + r, Some((c, r)))
            }
            Goal::Circle { center, radius } => {
                let c = center.as_dvec2() - o;
                let r = radius as f64 + reach_beyond;
                (c - r, c + r, Some((c, r)))
            }
            Goal::Rect { min, max } => (
                min.as_dvec2() - o - half_cell,
                max.as_dvec2() - o + half_cell,
                None,
            ),
        };
        let mut pieces = Vec::new();
        let mut offer = |reach: &mut Reach, k: usize| {
            if let Some(p) = reach.piece(k) {
                if !pieces.contains(&p) {
                    pieces.push(p);
                }
            }
        };
        for j in self.cells_between(lo.y, hi.y, self.rows) {
            for i in self.cells_between(lo.x, hi.x, self.columns) {
                let c = self.centre(i, j);
                let inside = match disc {
                    Some((centre, r)) => c.distance(centre) <= r,
                    None => c.cmpge(lo).all() && c.cmple(hi).all(),
                };
                if inside {
                    offer(self, j * self.columns + i);
                }
            }
        }
        // The cell that holds the goal's centre meets it, whatever the rounding.
        let centre = match *goal {
            Goal::Point(p) => p,
            Goal::Circle { center, .. } => center,
            Goal::Rect { min, max } => (min + max) * 0.5,
        };
        if let Some(k) = self.cell_of(centre) {
            offer(self, k);
        }
        pieces
    }
}

/// The x-interval in which the line at height `y` meets the points within `band` of the
/// segment `a`–`b` (a capsule, so one interval), or `None` if it misses it.
fn capsule_row(a: DVec2, b: DVec2, band: f64, y: f64) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    // The discs round the ends.
    for p in [a, b] {
        let dy = y - p.y;
        if dy.abs() < band {
            let w = (band * band - dy * dy).sqrt();
            lo = lo.min(p.x - w);
            hi = hi.max(p.x + w);
        }
    }
    // The band along the segment's length: where the line crosses its two long sides.
    let d = b - a;
    let len = d.length();
    if len > 0.0 && d.y != 0.0 {
        let n = DVec2::new(-d.y, d.x) / len * band;
        for side in [n, -n] {
            // x where the line meets the side a + side + t·d, t in [0, 1].
            let t = (y - a.y - side.y) / d.y;
            if (0.0..=1.0).contains(&t) {
                let x = a.x + side.x + t * d.x;
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    } else if len > 0.0 && (y - a.y).abs() < band {
        lo = lo.min(a.x.min(b.x));
        hi = hi.max(a.x.max(b.x));
    }
    (lo <= hi).then_some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use throng_core::ObstacleKind;

    /// A square room of side 10 m whose middle wall, 0.2 m thick, has a gap of `gap` m
    /// round y = 0; everything moved by `shift`.
    fn room(gap: f32, shift: Vec2) -> ObstacleSet {
        let mut set = ObstacleSet::new();
        let wall = |y0: f32, y1: f32| {
            [
                Vec2::new(-0.1, y0) + shift,
                Vec2::new(0.1, y0) + shift,
                Vec2::new(0.1, y1) + shift,
                Vec2::new(-0.1, y1) + shift,
            ]
        };
        set.add(&wall(-5.0, -gap / 2.0), ObstacleKind::Solid)
            .unwrap();
        set.add(&wall(gap / 2.0, 5.0), ObstacleKind::Solid).unwrap();
        let boundary = [
            Vec2::new(-5.0, -5.0) + shift,
            Vec2::new(-5.0, 5.0) + shift,
            Vec2::new(5.0, 5.0) + shift,
            Vec2::new(5.0, -5.0) + shift,
        ];
        set.add(&boundary, ObstacleKind::Boundary).unwrap();
        set
    }

    fn judge_at(gap: f32, radius: f32, shift: Vec2) -> bool {
        let set = room(gap, shift);
        let (lo, hi) = (Vec2::splat(-5.0) + shift, Vec2::splat(5.0) + shift);
        let mut reach = Reach::new(&set, lo, hi, radius).unwrap();
        let start = reach.start_piece(Vec2::new(-3.0, 0.0) + shift).unwrap();
        reach.reaches(&[start], &Goal::Point(Vec2::new(3.0, 0.0) + shift), 0.1)
    }

    fn judge(gap: f32, radius: f32) -> bool {
        judge_at(gap, radius, Vec2::ZERO)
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
    fn far_from_the_origin_the_same_room_is_judged_the_same_or_not_at_all() {
        let far = Vec2::new(100_000.5, -70_000.0);
        assert!(judge_at(1.2, 0.5, far));
        assert!(judge_at(1.01, 0.5, far));
        assert!(!judge_at(0.0, 0.5, far));
        // Where f32 spaces its values 0.25 m apart, half-metre agents cannot be judged.
        let farther = Vec2::new(3_000_000.5, -2_000_000.0);
        let (lo, hi) = (Vec2::splat(-5.0) + farther, Vec2::splat(5.0) + farther);
        let mut set = ObstacleSet::new();
        let square = [[-2.0, -2.0], [2.0, -2.0], [2.0, 2.0], [-2.0, 2.0]];
        let square = square.map(|[x, y]| Vec2::new(x, y) + farther);
        set.add(&square, ObstacleKind::Solid).unwrap();
        assert!(Reach::new(&set, lo, hi, 0.5).is_none());
        assert!(Reach::new(&set, lo, hi, 5.0).is_some());
    }

    #[test]
    fn a_goal_beside_the_start_is_reached() {
        let set = room(0.0, Vec2::ZERO);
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
    fn a_point_goal_on_a_cell_corner_meets_its_cells() {
        // Every corner of the cells round a goal of radius 0, in a room without walls near.
        let set = room(0.0, Vec2::ZERO);
        for k in 0..200 {
            let radius = 0.3 + k as f32 * 0.0037;
            let mut reach =
                Reach::new(&set, Vec2::new(-5.0, -5.0), Vec2::new(5.0, 5.0), radius).unwrap();
            let start = reach.start_piece(Vec2::new(-3.0, 0.0)).unwrap();
            let cell = reach.cell as f32;
            let corner = reach.origin.as_vec2() + Vec2::new(8.0, 12.0) * cell;
            assert!(corner.x < -1.0 && corner.y > -4.0, "{corner}");
            assert!(
                reach.reaches(&[start], &Goal::Point(corner), 0.0),
                "radius {radius}: {corner}"
            );
        }
    }

    #[test]
    fn a_goal_closer_to_a_wall_than_the_agent_can_come_is_not_reached() {
        let set = room(0.0, Vec2::ZERO);
        let mut reach = Reach::new(&set, Vec2::new(-5.0, -5.0), Vec2::new(5.0, 5.0), 0.5).unwrap();
        let start = reach.start_piece(Vec2::new(-3.0, 0.0)).unwrap();
        // 0.05 m from the wall's face, reached within 0.05 m: the centre stops 0.5 m away.
        let goal = Goal::Point(Vec2::new(-0.15, 2.0));
        assert!(!reach.reaches(&[start], &goal, 0.05));
        // Reached within 0.6 m, it is.
        assert!(reach.reaches(&[start], &goal, 0.6));
    }

    #[test]
    fn the_row_by_row_closing_matches_every_cell_tested() {
        // Diagonal, steep, flat and tiny segments: the capsule's rows hold every cell the
        // plain test over the bounding box closes.
        let segments = [
            (DVec2::new(1.0, 1.0), DVec2::new(9.0, 7.0)),
            (DVec2::new(5.0, 1.0), DVec2::new(5.2, 9.0)),
            (DVec2::new(1.0, 5.0), DVec2::new(9.0, 5.0)),
            (DVec2::new(4.0, 4.0), DVec2::new(4.0, 4.0)),
            (DVec2::new(8.0, 2.0), DVec2::new(2.0, 8.5)),
        ];
        let set = room(0.0, Vec2::ZERO);
        for (a, b) in segments {
            let band = 0.25;
            let mut fast = Reach::new(&set, Vec2::ZERO, Vec2::splat(10.0), 0.4).unwrap();
            fast.labels.fill(OPEN);
            fast.close_near(a, b, band);
            for j in 0..fast.rows {
                for i in 0..fast.columns {
                    let near = segment_distance(fast.centre(i, j), a, b) < band;
                    let closed = fast.labels[j * fast.columns + i] == CLOSED;
                    assert_eq!(near, closed, "{a} {b}: cell ({i}, {j})");
                }
            }
        }
    }

    #[test]
    fn a_scene_too_large_to_raster_is_not_judged() {
        let set = room(0.0, Vec2::ZERO);
        let far = Vec2::splat(1e6);
        assert!(Reach::new(&set, -far, far, 0.3).is_none());
        assert!(Reach::new(&ObstacleSet::new(), Vec2::ZERO, Vec2::ONE, 0.3).is_none());
    }
}
