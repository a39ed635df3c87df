//! The linear programs that pick a velocity inside the ORCA half-planes.
//!
//! Given the half-planes (lines) of an agent, find the velocity within the `max_speed`
//! circle that satisfies all of them and is closest to the preferred velocity
//! ([`solve_velocity`]). When no velocity satisfies every line (a dense crowd), obstacle
//! lines stay hard and the largest violation of the agent lines is minimised instead, exactly
//! as RVO2's `linearProgram3` does. The three programs follow RVO2 step for step, including
//! its tolerances and tie rules.
//!
//! Two arithmetics ([`Arithmetic`]): RVO2's own order of operations, which reproduces RVO2
//! bit for bit, and a robust one for Throng mode. They differ only where RVO2's rounding
//! goes wrong: RVO2 finds where a line crosses the speed circle from the line's stored point,
//! which for the far-away crossings of nearly parallel lines (linear program 3 projects onto
//! them) cancels catastrophically and can return a velocity well outside the circle. The
//! robust form measures along the line from the point nearest the origin instead, and
//! clamps the result to the circle.

use crate::math::{det, dot, normalize, scale, Line, RVO_EPSILON};
use glam::Vec2;

/// Which floating-point formulation the programs use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arithmetic {
    /// RVO2's exact order of operations (RVO2-compatible mode).
    Rvo2,
    /// The same programs, measured from each line's point nearest the origin, and the
    /// result clamped to the speed circle (Throng mode).
    Robust,
}

/// How far a velocity may lie on the wrong side of a line and still count as on it, m/s:
/// none in RVO2's arithmetic; in the robust one, the rounding of a velocity of `radius`
/// (otherwise a point just computed on a line can fail that very line given twice).
#[inline(always)]
fn slack<const ROBUST: bool>(radius: f32) -> f32 {
    if ROBUST {
        1e-6 * radius.max(1.0)
    } else {
        0.0
    }
}

/// Solves the one-dimensional program on line `line_no`, constrained by lines `0..line_no`
/// and by the circle of radius `radius`.
///
/// With `direction_opt`, `opt` is a unit direction and the extreme point of the feasible
/// interval furthest along it is taken; otherwise the feasible point closest to `opt`.
/// Returns `None` when the interval is empty.
fn linear_program1<const ROBUST: bool>(
    lines: &[Line],
    line_no: usize,
    radius: f32,
    opt: Vec2,
    direction_opt: bool,
) -> Option<Vec2> {
    let line = lines[line_no];
    let dot_product = dot(line.point, line.direction);
    // The origin of the line's parameter t: RVO2 measures from the stored point; the robust
    // form from the foot of the perpendicular from the origin, where t = 0 is nearest.
    let (base, discriminant, centre) = if ROBUST {
        let foot = line.point - scale(dot_product, line.direction);
        (foot, radius * radius - dot(foot, foot), 0.0)
    } else {
        (
            line.point,
            dot_product * dot_product + radius * radius - dot(line.point, line.point),
            -dot_product,
        )
    };
    if discriminant < 0.0 {
        // The speed circle lies entirely on the forbidden side of this line.
        return None;
    }
    let sqrt_discriminant = discriminant.sqrt();
    let mut t_left = centre - sqrt_discriminant;
    let mut t_right = centre + sqrt_discriminant;

    for other in &lines[..line_no] {
        let denominator = det(line.direction, other.direction);
        let numerator = det(other.direction, base - other.point);
        if denominator.abs() <= RVO_EPSILON {
            // (Almost) parallel lines: either this line is wholly forbidden or unaffected.
            // The robust form forgives what "almost" and rounding allow: within the circle,
            // lines this close in direction part by at most 2 · radius · RVO_EPSILON, and the
            // same line given twice must count as unaffected.
            let forgiven = if ROBUST {
                slack::<true>(radius)
                    + 2.0 * RVO_EPSILON * radius
                    + 4.0 * f32::EPSILON * (other.point.x.abs() + other.point.y.abs())
            } else {
                0.0
            };
            if numerator < -forgiven {
                return None;
            }
            continue;
        }
        let t = numerator / denominator;
        if denominator >= 0.0 {
            t_right = t_right.min(t);
        } else {
            t_left = t_left.max(t);
        }
        if t_left > t_right {
            return None;
        }
    }

    let t = if direction_opt {
        if dot(opt, line.direction) > 0.0 {
            t_right
        } else {
            t_left
        }
    } else {
        let t = dot(line.direction, opt - base);
        if t < t_left {
            t_left
        } else if t > t_right {
            t_right
        } else {
            t
        }
    };
    Some(base + scale(t, line.direction))
}

/// Solves the two-dimensional program over all `lines` in order, starting from the optimum
/// of the speed circle alone.
///
/// Returns `Ok(v)` when every line is satisfied, or `Err((failed_line, v))` with the line on
/// which it failed and the best velocity found before it.
pub fn linear_program2(
    lines: &[Line],
    radius: f32,
    opt: Vec2,
    direction_opt: bool,
    arithmetic: Arithmetic,
) -> Result<Vec2, (usize, Vec2)> {
    match arithmetic {
        Arithmetic::Rvo2 => program2::<false>(lines, radius, opt, direction_opt),
        Arithmetic::Robust => program2::<true>(lines, radius, opt, direction_opt),
    }
}

fn program2<const ROBUST: bool>(
    lines: &[Line],
    radius: f32,
    opt: Vec2,
    direction_opt: bool,
) -> Result<Vec2, (usize, Vec2)> {
    let mut result = if direction_opt {
        // `opt` is a unit vector in this case.
        opt * radius
    } else if dot(opt, opt) > radius * radius {
        normalize(opt) * radius
    } else {
        opt
    };
    let slack = slack::<ROBUST>(radius);
    for i in 0..lines.len() {
        if lines[i].violation(result) > slack {
            match linear_program1::<ROBUST>(lines, i, radius, opt, direction_opt) {
                Some(v) => result = v,
                None => return Err((i, result)),
            }
        }
    }
    Ok(result)
}

/// The fallback when the two-dimensional program is infeasible: keeps the first
/// `num_obst_lines` (obstacle) lines hard and minimises the largest violation of the agent
/// lines from `begin_line` on, starting from `result`.
///
/// `proj_lines` is scratch space; it is cleared and reused, never shrunk.
pub fn linear_program3(
    lines: &[Line],
    num_obst_lines: usize,
    begin_line: usize,
    radius: f32,
    result: Vec2,
    proj_lines: &mut Vec<Line>,
    arithmetic: Arithmetic,
) -> Vec2 {
    match arithmetic {
        Arithmetic::Rvo2 => program3::<false>(
            lines,
            num_obst_lines,
            begin_line,
            radius,
            result,
            proj_lines,
        ),
        Arithmetic::Robust => program3::<true>(
            lines,
            num_obst_lines,
            begin_line,
            radius,
            result,
            proj_lines,
        ),
    }
}

fn program3<const ROBUST: bool>(
    lines: &[Line],
    num_obst_lines: usize,
    begin_line: usize,
    radius: f32,
    mut result: Vec2,
    proj_lines: &mut Vec<Line>,
) -> Vec2 {
    let mut distance = 0.0f32;
    for i in begin_line..lines.len() {
        let li = lines[i];
        if li.violation(result) > distance {
            proj_lines.clear();
            proj_lines.extend_from_slice(&lines[..num_obst_lines]);
            // The agent lines before line i. When line i is itself an obstacle line (the
            // obstacle lines alone are infeasible) there are none: RVO2's loop
            // `for (j = numObstLines; j < i; ++j)` does not run.
            let agent_lines_before = lines.get(num_obst_lines..i).unwrap_or(&[]);
            for lj in agent_lines_before {
                let determinant = det(li.direction, lj.direction);
                let point = if determinant.abs() <= RVO_EPSILON {
                    if dot(li.direction, lj.direction) > 0.0 {
                        // Same direction: line j adds nothing beyond line i.
                        continue;
                    }
                    scale(0.5, li.point + lj.point)
                } else {
                    li.point
                        + scale(
                            det(lj.direction, li.point - lj.point) / determinant,
                            li.direction,
                        )
                };
                proj_lines.push(Line {
                    point,
                    direction: normalize(lj.direction - li.direction),
                });
            }
            let towards = Vec2::new(-li.direction.y, li.direction.x);
            // Failure here is floating-point noise: the current result is by construction
            // feasible for the projected program, so it is kept.
            if let Ok(v) = program2::<ROBUST>(proj_lines, radius, towards, true) {
                result = v;
            }
            distance = li.violation(result);
        }
    }
    result
}

/// The velocity an agent takes: the solution of the ORCA program over `lines` (obstacle
/// lines first, `num_obst_lines` of them), within `max_speed`, closest to `pref_velocity`.
///
/// Falls back to [`linear_program3`] when the lines admit no common velocity. With
/// [`Arithmetic::Robust`] the result never lies outside the `max_speed` circle.
///
/// Always inlined: left to the compiler, whether it lands in the per-agent solve depends on
/// how the crate's modules fall into code-generation units, and out of line the step runs
/// 1 % more instructions (callgrind, `examples/callgrind_step.rs`).
#[inline(always)]
pub fn solve_velocity(
    lines: &[Line],
    num_obst_lines: usize,
    max_speed: f32,
    pref_velocity: Vec2,
    proj_lines: &mut Vec<Line>,
    arithmetic: Arithmetic,
) -> Vec2 {
    let v = match linear_program2(lines, max_speed, pref_velocity, false, arithmetic) {
        Ok(v) => v,
        Err((fail, v)) => linear_program3(
            lines,
            num_obst_lines,
            fail,
            max_speed,
            v,
            proj_lines,
            arithmetic,
        ),
    };
    if arithmetic == Arithmetic::Robust && dot(v, v) > max_speed * max_speed {
        normalize(v) * max_speed
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(px: f32, py: f32, dx: f32, dy: f32) -> Line {
        Line {
            point: Vec2::new(px, py),
            direction: normalize(Vec2::new(dx, dy)),
        }
    }

    fn satisfies(l: &Line, v: Vec2) -> bool {
        l.violation(v) <= 1e-5
    }

    #[test]
    fn no_lines_gives_preferred_velocity_clamped_to_max_speed() {
        let mut scratch = Vec::new();
        let v = solve_velocity(
            &[],
            0,
            2.0,
            Vec2::new(1.0, 0.5),
            &mut scratch,
            Arithmetic::Rvo2,
        );
        assert_eq!(v, Vec2::new(1.0, 0.5));
        let v = solve_velocity(
            &[],
            0,
            2.0,
            Vec2::new(3.0, 4.0),
            &mut scratch,
            Arithmetic::Rvo2,
        );
        assert!((v.length() - 2.0).abs() < 1e-6);
        assert!((v.x / v.y - 0.75).abs() < 1e-6);
    }

    #[test]
    fn feasible_program_projects_preferred_velocity_onto_violated_line() {
        // Permitted side is the left of direction +x through (0, 0.5): y >= 0.5.
        let lines = [line(0.0, 0.5, 1.0, 0.0)];
        let mut scratch = Vec::new();
        let v = solve_velocity(
            &lines,
            0,
            2.0,
            Vec2::new(1.0, 0.0),
            &mut scratch,
            Arithmetic::Rvo2,
        );
        assert!((v - Vec2::new(1.0, 0.5)).length() < 1e-6, "{v}");
        assert!(satisfies(&lines[0], v));
    }

    #[test]
    fn feasible_program_with_two_lines_reaches_their_corner() {
        // y >= 0.5 and x <= -0.25 (left of direction +y through x = -0.25).
        let lines = [line(0.0, 0.5, 1.0, 0.0), line(-0.25, 0.0, 0.0, 1.0)];
        let mut scratch = Vec::new();
        let v = solve_velocity(
            &lines,
            0,
            2.0,
            Vec2::new(1.0, 0.0),
            &mut scratch,
            Arithmetic::Rvo2,
        );
        assert!((v - Vec2::new(-0.25, 0.5)).length() < 1e-5, "{v}");
        assert!(lines.iter().all(|l| satisfies(l, v)));
    }

    #[test]
    fn infeasible_program_minimises_largest_violation() {
        // y >= 1 and y <= -1 cannot both hold: the fallback takes y = 0, violating each by 1.
        let lines = [line(0.0, 1.0, 1.0, 0.0), line(0.0, -1.0, -1.0, 0.0)];
        assert!(
            linear_program2(&lines, 2.0, Vec2::new(0.3, 0.0), false, Arithmetic::Rvo2).is_err()
        );
        let mut scratch = Vec::new();
        let v = solve_velocity(
            &lines,
            0,
            2.0,
            Vec2::new(0.3, 0.0),
            &mut scratch,
            Arithmetic::Rvo2,
        );
        let worst = lines
            .iter()
            .map(|l| l.violation(v))
            .fold(f32::MIN, f32::max);
        assert!(
            (worst - 1.0).abs() < 1e-5,
            "v = {v}, worst violation {worst}"
        );
        assert!(v.y.abs() < 1e-5);
    }

    #[test]
    fn obstacle_lines_stay_hard_in_the_fallback() {
        // Obstacle line: y >= 1 (hard). Agent line: y <= -1. The fallback must keep y >= 1
        // and give up on the agent line entirely.
        let lines = [line(0.0, 1.0, 1.0, 0.0), line(0.0, -1.0, -1.0, 0.0)];
        let mut scratch = Vec::new();
        let v = solve_velocity(
            &lines,
            1,
            2.0,
            Vec2::new(0.0, -2.0),
            &mut scratch,
            Arithmetic::Rvo2,
        );
        assert!(satisfies(&lines[0], v), "obstacle line violated by {v}");
        assert!(v.length() <= 2.0 + 1e-5);
    }

    #[test]
    fn line_outside_speed_circle_is_infeasible() {
        // y >= 3 with max speed 2: nothing inside the circle is permitted.
        let lines = [line(0.0, 3.0, 1.0, 0.0)];
        assert_eq!(
            linear_program2(&lines, 2.0, Vec2::ZERO, false, Arithmetic::Rvo2)
                .unwrap_err()
                .0,
            0
        );
    }
}

/// Property tests: random programs, with the parallel, coincident, nearly parallel and
/// contradictory lines that crowds produce, against a brute-force feasibility check.
#[cfg(test)]
mod properties {
    use super::*;
    use proptest::prelude::*;

    /// How a generated line relates to an earlier one (or not).
    #[derive(Clone, Copy, Debug)]
    enum Kind {
        Fresh,
        /// Same direction, shifted.
        Parallel(f32),
        /// The very same line.
        Coincident,
        /// Turned by a tiny angle about its point.
        NearlyParallel(f32),
        /// Facing the other way, shifted: often contradictory.
        Opposite(f32),
    }

    fn kind() -> impl Strategy<Value = Kind> {
        prop_oneof![
            4 => Just(Kind::Fresh),
            1 => (-3.0f32..3.0).prop_map(Kind::Parallel),
            1 => Just(Kind::Coincident),
            1 => (-1e-4f32..1e-4).prop_map(Kind::NearlyParallel),
            1 => (-3.0f32..3.0).prop_map(Kind::Opposite),
        ]
    }

    fn raw_line() -> impl Strategy<Value = (f32, f32, f32, Kind, usize)> {
        (
            -10.0f32..10.0,
            -10.0f32..10.0,
            0.0f32..std::f32::consts::TAU,
            kind(),
            0usize..64,
        )
    }

    /// Builds the lines, each derived kind from an earlier line (any earlier one).
    fn build(raw: &[(f32, f32, f32, Kind, usize)]) -> Vec<Line> {
        let mut lines: Vec<Line> = Vec::with_capacity(raw.len());
        for &(x, y, angle, kind, of) in raw {
            let fresh = Line {
                point: Vec2::new(x, y),
                direction: Vec2::new(angle.cos(), angle.sin()),
            };
            let line = match (kind, lines.is_empty()) {
                (_, true) | (Kind::Fresh, _) => fresh,
                (k, false) => {
                    let base = lines[of % lines.len()];
                    let left = Vec2::new(-base.direction.y, base.direction.x);
                    match k {
                        Kind::Parallel(d) => Line {
                            point: base.point + left * d,
                            ..base
                        },
                        Kind::Coincident => base,
                        Kind::NearlyParallel(a) => Line {
                            point: base.point,
                            direction: Vec2::from_angle(a).rotate(base.direction),
                        },
                        Kind::Opposite(d) => Line {
                            point: base.point + left * d,
                            direction: -base.direction,
                        },
                        Kind::Fresh => fresh,
                    }
                }
            };
            lines.push(line);
        }
        lines
    }

    /// Whether some velocity within `radius - margin` lies at least `margin` inside every
    /// line, by brute force: if the shrunk region is not empty, one of its corners is a
    /// crossing of two lines, a crossing of a line with the circle, or (no line binding)
    /// the origin.
    fn feasible_with_margin(lines: &[Line], radius: f32, margin: f64) -> bool {
        let r = radius as f64 - margin;
        if r < 0.0 {
            return false;
        }
        // In f64, each line moved `margin` towards its permitted (left) side.
        let shrunk: Vec<(glam::DVec2, glam::DVec2)> = lines
            .iter()
            .map(|l| {
                let d = l.direction.as_dvec2();
                (l.point.as_dvec2() + glam::DVec2::new(-d.y, d.x) * margin, d)
            })
            .collect();
        let ok = |v: glam::DVec2| {
            v.length() <= r + 1e-9 && shrunk.iter().all(|(p, d)| d.perp_dot(*p - v) <= 1e-9)
        };
        let mut candidates = vec![glam::DVec2::ZERO];
        for (i, (p, d)) in shrunk.iter().enumerate() {
            // Line ∩ circle: p + t d with |p + t d| = r.
            let b = p.dot(*d);
            let disc = b * b - (p.length_squared() - r * r);
            if disc >= 0.0 {
                candidates.push(*p + *d * (-b - disc.sqrt()));
                candidates.push(*p + *d * (-b + disc.sqrt()));
            }
            for (q, e) in &shrunk[..i] {
                let den = d.perp_dot(*e);
                if den.abs() > 1e-12 {
                    let t = e.perp_dot(*p - *q) / den;
                    candidates.push(*p + *d * t);
                }
            }
        }
        candidates.into_iter().any(ok)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20000))]

        #[test]
        #[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
        fn the_solver_never_fails_and_keeps_feasible_obstacle_lines(
            obstacle in prop::collection::vec(raw_line(), 0..8),
            agent in prop::collection::vec(raw_line(), 0..16),
            max_speed in prop_oneof![Just(0.0f32), 0.0f32..10.0],
            pref in (-20.0f32..20.0, -20.0f32..20.0),
        ) {
            let mut all = obstacle.clone();
            all.extend(agent.iter().copied());
            let lines = build(&all);
            let num_obst = obstacle.len();
            let pref = Vec2::new(pref.0, pref.1);
            let mut scratch = Vec::new();
            // RVO2's arithmetic: never a panic, never a NaN.
            let v = solve_velocity(&lines, num_obst, max_speed, pref, &mut scratch, Arithmetic::Rvo2);
            prop_assert!(v.is_finite(), "{v}");
            // Throng's: within the circle, and every line that can be met is met.
            let v = solve_velocity(&lines, num_obst, max_speed, pref, &mut scratch, Arithmetic::Robust);
            prop_assert!(v.is_finite(), "{v}");
            prop_assert!(v.length() <= max_speed * (1.0 + 1e-5) + 1e-6, "|{v}| > {max_speed}");
            if feasible_with_margin(&lines[..num_obst], max_speed, 1e-3) {
                for (k, l) in lines[..num_obst].iter().enumerate() {
                    prop_assert!(
                        l.violation(v) <= 1e-3,
                        "obstacle line {k} violated by {} at {v}", l.violation(v)
                    );
                }
            }
            // When every line can be met with room to spare, the program meets them all.
            if feasible_with_margin(&lines, max_speed, 1e-3) {
                for (k, l) in lines.iter().enumerate() {
                    prop_assert!(l.violation(v) <= 1e-3, "line {k} violated by {}", l.violation(v));
                }
            }
        }
    }
}
