//! `trajectories.svg`: a to-scale picture of a run. One SVG unit is one metre and y points
//! up; obstacles are filled grey (an enclosing boundary shades everything outside it), each
//! agent's path is a polyline in its own colour, its start a disc of its radius, its final
//! goal a cross (a point goal) or an outline (a region goal).
//!
//! Paths are simplified as they are recorded: a point is dropped when it lies within
//! 1/1000 of the scene's size of the straight line from the previous kept point to the next
//! position, so straight stretches cost two points and a long run stays a reasonable file.

use super::add_goal;
use super::geometry::Bounds;
use super::{FrameAgent, FrameSink};
use crate::agents::AgentRecord;
use crate::atomic::AtomicFile;
use glam::Vec2;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use throng_core::ObstacleKind;
use throng_nav::Goal;

#[derive(Clone, Debug, Default)]
struct Path2 {
    /// Kept points.
    points: Vec<Vec2>,
    /// The latest position, not yet decided on.
    last: Vec2,
}

impl Path2 {
    fn push(&mut self, p: Vec2, tolerance: f32) {
        match self.points.last() {
            None => self.points.push(p),
            Some(&kept) => {
                let pending = self.last;
                if pending != kept && distance_to_line(pending, kept, p) > tolerance {
                    self.points.push(pending);
                }
            }
        }
        self.last = p;
    }
}

/// Distance from `p` to the segment `a–b`.
fn distance_to_line(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let len_sq = ab.length_squared();
    if len_sq <= 0.0 {
        return p.distance(a);
    }
    let t = ((p - a).dot(ab) / len_sq).clamp(0.0, 1.0);
    p.distance(a + t * ab)
}

/// Collects paths while a run goes on and draws them at the end.
#[derive(Clone, Debug)]
pub struct SvgSink {
    paths: BTreeMap<u32, Path2>,
    tolerance: f32,
}

impl SvgSink {
    /// A sink for a scene whose content spans `extent`.
    pub fn new(extent: Bounds) -> Self {
        let size = extent.size();
        SvgSink {
            paths: BTreeMap::new(),
            tolerance: (size.x.max(size.y) / 1000.0).max(1e-3),
        }
    }

    /// Draws the picture and writes `dir/trajectories.svg` atomically.
    pub fn commit(
        self,
        dir: &Path,
        title: &str,
        agents: &[AgentRecord],
        obstacles: &[(ObstacleKind, Vec<Vec2>)],
    ) -> io::Result<PathBuf> {
        let text = self.render(title, agents, obstacles);
        let mut file = AtomicFile::create(&dir.join("trajectories.svg"))?;
        file.write_all(text.as_bytes())?;
        file.commit()
    }

    /// The SVG document.
    pub fn render(
        mut self,
        title: &str,
        agents: &[AgentRecord],
        obstacles: &[(ObstacleKind, Vec<Vec2>)],
    ) -> String {
        for path in self.paths.values_mut() {
            if path.points.last() != Some(&path.last) {
                path.points.push(path.last);
            }
        }
        let mut bounds = Bounds::EMPTY;
        for (_, vertices) in obstacles {
            vertices.iter().for_each(|&v| bounds.add(v));
        }
        for a in agents {
            bounds.add(a.start - Vec2::splat(a.radius));
            bounds.add(a.start + Vec2::splat(a.radius));
            if let Some(goal) = a.goals.last() {
                add_goal(&mut bounds, goal);
            }
        }
        for p in self.paths.values() {
            p.points.iter().for_each(|&q| bounds.add(q));
        }
        let size = bounds.size();
        let b = bounds.expanded((0.03 * size.x.max(size.y)).max(1.0));
        let (w, h) = (b.size().x, b.size().y);
        let line = (w.max(h) / 800.0).max(0.02);
        let px_w = 1000.0f32;
        let px_h = (px_w * h / w).clamp(100.0, 4000.0);

        let mut s = String::new();
        let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{px_w:.0}" height="{px_h:.0}" viewBox="{} {} {} {}">"#,
            f(b.min.x),
            f(-b.max.y),
            f(w),
            f(h)
        );
        let _ = writeln!(s, "<title>{}</title>", escape(title));
        let _ = writeln!(
            s,
            r##"<rect x="{}" y="{}" width="{}" height="{}" fill="#ffffff"/>"##,
            f(b.min.x),
            f(-b.max.y),
            f(w),
            f(h)
        );
        s.push_str("<g id=\"obstacles\" fill=\"#9a9a9a\" stroke=\"#555555\"");
        let _ = writeln!(s, r#" stroke-width="{}">"#, f(line));
        for (kind, vertices) in obstacles {
            match (kind, vertices.len()) {
                (_, 0 | 1) => {}
                (_, 2) => {
                    let _ = writeln!(
                        s,
                        r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke-width="{}"/>"#,
                        f(vertices[0].x),
                        f(-vertices[0].y),
                        f(vertices[1].x),
                        f(-vertices[1].y),
                        f(3.0 * line)
                    );
                }
                (ObstacleKind::Solid, _) => {
                    let _ = writeln!(s, r#"<polygon points="{}"/>"#, points(vertices));
                }
                (ObstacleKind::Boundary, _) => {
                    // Shade the view outside the boundary: the view's rectangle with the
                    // boundary as a hole.
                    let _ = write!(
                        s,
                        r#"<path fill-rule="evenodd" d="M{} {}H{}V{}H{}Z M"#,
                        f(b.min.x),
                        f(-b.min.y),
                        f(b.max.x),
                        f(-b.max.y),
                        f(b.min.x)
                    );
                    s.push_str(&points(vertices).replace(' ', " L"));
                    s.push_str("Z\"/>\n");
                }
            }
        }
        s.push_str("</g>\n");

        let colour = |id: u32| format!("hsl({},70%,42%)", (id as u64 * 137) % 360);
        let _ = writeln!(
            s,
            r#"<g id="paths" fill="none" stroke-width="{}" stroke-linejoin="round">"#,
            f(line)
        );
        for (&id, path) in &self.paths {
            if path.points.len() >= 2 {
                let _ = writeln!(
                    s,
                    r#"<polyline stroke="{}" points="{}"/>"#,
                    colour(id),
                    points(&path.points)
                );
            }
        }
        s.push_str("</g>\n<g id=\"starts\" fill-opacity=\"0.55\">\n");
        for a in agents {
            let _ = writeln!(
                s,
                r#"<circle cx="{}" cy="{}" r="{}" fill="{}"/>"#,
                f(a.start.x),
                f(-a.start.y),
                f(a.radius),
                colour(a.id)
            );
        }
        let _ = writeln!(
            s,
            r#"</g>{}<g id="goals" fill="none" stroke-width="{}">"#,
            "\n",
            f(1.5 * line)
        );
        for a in agents {
            let Some(goal) = a.goals.last() else { continue };
            let c = colour(a.id);
            match *goal {
                Goal::Point(p) => {
                    let r = (a.radius * 0.6).max(2.0 * line);
                    let _ = writeln!(
                        s,
                        r#"<path stroke="{c}" d="M{} {}L{} {}M{} {}L{} {}"/>"#,
                        f(p.x - r),
                        f(-p.y - r),
                        f(p.x + r),
                        f(-p.y + r),
                        f(p.x - r),
                        f(-p.y + r),
                        f(p.x + r),
                        f(-p.y - r)
                    );
                }
                Goal::Circle { center, radius } => {
                    let _ = writeln!(
                        s,
                        r#"<circle stroke="{c}" cx="{}" cy="{}" r="{}"/>"#,
                        f(center.x),
                        f(-center.y),
                        f(radius)
                    );
                }
                Goal::Rect { min, max } => {
                    let _ = writeln!(
                        s,
                        r#"<rect stroke="{c}" x="{}" y="{}" width="{}" height="{}"/>"#,
                        f(min.x),
                        f(-max.y),
                        f(max.x - min.x),
                        f(max.y - min.y)
                    );
                }
            }
        }
        s.push_str("</g>\n</svg>\n");
        s
    }
}

impl FrameSink for SvgSink {
    fn frame(&mut self, _step: u64, agents: &[FrameAgent]) -> io::Result<()> {
        for a in agents {
            self.paths
                .entry(a.id)
                .or_default()
                .push(a.position, self.tolerance);
        }
        Ok(())
    }
}

/// A coordinate with millimetre precision and no trailing zeros.
fn f(v: f32) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// `x1,-y1 x2,-y2 …` (y flipped: SVG's y points down).
fn points(vertices: &[Vec2]) -> String {
    let mut s = String::with_capacity(vertices.len() * 16);
    for (i, v) in vertices.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        s.push_str(&f(v.x));
        s.push(',');
        s.push_str(&f(-v.y));
    }
    s
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_y_points_up() {
        assert_eq!(f(1.5), "1.5");
        assert_eq!(f(-0.0001), "0");
        assert_eq!(f(2.0), "2");
        assert_eq!(
            points(&[Vec2::new(1.0, 2.0), Vec2::new(-3.25, -4.0)]),
            "1,-2 -3.25,4"
        );
    }

    #[test]
    fn straight_stretches_are_simplified_and_corners_kept() {
        let mut path = Path2::default();
        for i in 0..=10 {
            path.push(Vec2::new(i as f32, 0.0), 0.01);
        }
        for i in 1..=10 {
            path.push(Vec2::new(10.0, i as f32), 0.01);
        }
        path.points.push(path.last);
        assert_eq!(
            path.points,
            [Vec2::ZERO, Vec2::new(10.0, 0.0), Vec2::new(10.0, 10.0)]
        );
    }
}
