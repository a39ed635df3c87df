//! Geometry the planners share: obstacle points from a range scan, how far a disc robot
//! can drive along a circular arc before it touches a point, time to collision between
//! discs, sectors of a polar histogram, and the command that realises a desired velocity
//! on any kinematic model.
//!
//! Arcs are given in the robot frame (x forward, y left): the robot starts at the origin
//! facing +x and drives along the circle of signed curvature `κ` (1/m, positive to the
//! left) through the origin. With `ψ = κ·s` the turn after arc length `s`, its centre is at
//! `(sin ψ / κ, (1 − cos ψ) / κ)`; the centre of that circle is `C = (0, 1/κ)`. A point
//! `P` with `q = P − C`, `|q| = ρ`, is within `r` of the robot when
//!
//! ```text
//! cos(ψ − μ) ≥ c₀ = κ·(1/κ² + ρ² − r²) / (2ρ),   μ = atan2(q_x, −q_y)   (κ > 0)
//! ```
//!
//! so the first contact is at `ψ* = μ − acos(c₀)` (mod 2π), `s = ψ*/κ`; a right turn is
//! the mirror image of a left one. [`arc_free_length`] evaluates this in closed form, and
//! [`arc_free_length_sampled`] by marching along the arc: a test checks that they agree.

use crate::command::Command;
use crate::control::twist_command;
use crate::math::wrap_angle;
use crate::model::Model;
use crate::robot::Robot;
use crate::sensor::{ray_disc, Hit, Scan};
use glam::DVec2;
use std::f64::consts::TAU;

/// Curvatures below this (1/m) are straight lines.
pub const STRAIGHT_CURVATURE: f64 = 1e-9;

/// The world points of `scan`'s hits (obstacles and agents; lost beams and beams that hit
/// nothing are left out), into `out` (cleared first).
pub fn scan_points(scan: &Scan, out: &mut Vec<DVec2>) {
    out.clear();
    for (i, hit) in scan.hits.iter().enumerate() {
        if matches!(hit, Hit::Obstacle(_) | Hit::Agent(_)) {
            if let Some(p) = scan.point(i) {
                if p.is_finite() {
                    out.push(p);
                }
            }
        }
    }
}

/// Arc length (m) that a disc robot of radius `radius` (m) drives from the origin, facing
/// +x, along the arc of curvature `kappa` (1/m) before its disc touches `point` (robot
/// frame, m): 0 if it touches already, `f64::INFINITY` if it never does (a full circle
/// that stays clear). Closed form; see the module documentation.
pub fn arc_free_length(kappa: f64, point: DVec2, radius: f64) -> f64 {
    if !(kappa.is_finite() && point.is_finite() && radius.is_finite()) {
        return 0.0;
    }
    if point.length_squared() <= radius * radius {
        return 0.0;
    }
    if kappa.abs() < STRAIGHT_CURVATURE {
        return ray_disc(DVec2::ZERO, DVec2::X, point, radius, f64::INFINITY)
            .unwrap_or(f64::INFINITY);
    }
    // A right turn is the mirror image of a left turn.
    let (k, p) = if kappa > 0.0 {
        (kappa, point)
    } else {
        (-kappa, DVec2::new(point.x, -point.y))
    };
    let q = p - DVec2::new(0.0, 1.0 / k);
    let rho = q.length();
    if rho == 0.0 {
        // The point is the circle's centre: touched only if the radius reaches it.
        return if 1.0 / k <= radius {
            0.0
        } else {
            f64::INFINITY
        };
    }
    let c0 = k * (1.0 / (k * k) + rho * rho - radius * radius) / (2.0 * rho);
    if c0 > 1.0 {
        return f64::INFINITY;
    }
    if c0 <= -1.0 {
        return 0.0;
    }
    let mu = q.x.atan2(-q.y);
    let psi = (mu - c0.acos()).rem_euclid(TAU);
    psi / k
}

/// [`arc_free_length`] by marching along the arc in steps of `step` (m) up to `max` (m):
/// the plain reference of the closed form (the first sample within `radius`, so it is at
/// most one step late). `f64::INFINITY` if no sample touches.
pub fn arc_free_length_sampled(kappa: f64, point: DVec2, radius: f64, step: f64, max: f64) -> f64 {
    let n = (max / step).ceil() as usize;
    for i in 0..=n {
        let s = i as f64 * step;
        let (a, b) = crate::math::arc_factors(kappa * s);
        let at = DVec2::new(s * a, s * b);
        if at.distance_squared(point) <= radius * radius {
            return s;
        }
    }
    f64::INFINITY
}

/// Distance (m) a disc robot of `radius` can travel at forward speed `v` (m/s) and turn
/// rate `omega` (rad/s) before touching `point` (robot frame): along the arc of curvature
/// `omega / v`. Reversing (`v < 0`) is the point reflection of driving forward, so it is
/// the forward length to `−point`. Turning on the spot (`v = 0`) never moves the disc:
/// infinite unless it touches already.
pub fn motion_free_length(v: f64, omega: f64, point: DVec2, radius: f64) -> f64 {
    if v == 0.0 {
        return if point.length_squared() <= radius * radius {
            0.0
        } else {
            f64::INFINITY
        };
    }
    let kappa = omega / v.abs();
    if v > 0.0 {
        arc_free_length(kappa, point, radius)
    } else {
        arc_free_length(kappa, -point, radius)
    }
}

/// The smallest distance (m) from `point` (robot frame) to the arc that starts at the
/// origin facing +x with curvature `kappa` (1/m) and has length `length` (m): the
/// trajectory a constant `(v, ω)` traces.
pub fn arc_min_distance(kappa: f64, length: f64, point: DVec2) -> f64 {
    let length = length.max(0.0);
    if kappa.abs() < STRAIGHT_CURVATURE {
        return segment_distance(point, DVec2::ZERO, DVec2::new(length, 0.0));
    }
    let (k, p) = if kappa > 0.0 {
        (kappa, point)
    } else {
        (-kappa, DVec2::new(point.x, -point.y))
    };
    let turn = k * length;
    let q = p - DVec2::new(0.0, 1.0 / k);
    let psi = q.x.atan2(-q.y).rem_euclid(TAU);
    if turn >= TAU || psi <= turn {
        return (q.length() - 1.0 / k).abs();
    }
    let (a, b) = crate::math::arc_factors(turn);
    let end = DVec2::new(length * a, length * b);
    p.length().min(p.distance(end))
}

/// The command that holds forward speed `v` (m/s) and turn rate `omega` (rad/s) for a step
/// of `dt` (s) on any model: [`twist_command`] for the wheeled models; for a holonomic
/// robot (whose heading follows its velocity) the velocity `v` along the heading turned by
/// `omega·dt`.
///
/// A holonomic robot's heading follows its velocity and stays put when it stands, so a turn
/// on the spot (`v = 0`) is a creep at [`TURN_CREEP`] in the new direction.
pub fn arc_command(robot: &Robot, v: f64, omega: f64, dt: f64) -> Command {
    let pose = robot.pose();
    match robot.model() {
        Model::Holonomic(_) => {
            let speed = if v == 0.0 && omega != 0.0 {
                TURN_CREEP
            } else {
                v
            };
            Command::Velocity(DVec2::from_angle(pose.theta + omega * dt) * speed)
        }
        model => twist_command(model, &pose, v, omega),
    }
}

/// The speed (m/s) at which a holonomic robot creeps to turn on the spot.
pub const TURN_CREEP: f64 = 1e-4;

/// Time (s) until two discs whose centres are `rel_pos` apart (m, other minus self) and
/// approach at `rel_vel` (m/s, self minus other) first touch, with `radius` the sum of
/// their radii (m): 0 if they overlap already, `f64::INFINITY` if they never touch.
pub fn time_to_collision(rel_pos: DVec2, rel_vel: DVec2, radius: f64) -> f64 {
    let c = rel_pos.length_squared() - radius * radius;
    if c <= 0.0 {
        return 0.0;
    }
    let a = rel_vel.length_squared();
    let b = rel_pos.dot(rel_vel);
    if a == 0.0 || b <= 0.0 {
        return f64::INFINITY;
    }
    let disc = b * b - a * c;
    if disc < 0.0 {
        return f64::INFINITY;
    }
    (b - disc.sqrt()) / a
}

/// Distance from `p` to the segment `a–b` (m): core's.
pub use throng_core::segment_distance_f64 as segment_distance;

/// The distance between sectors `a` and `b` of a circular histogram of `n` sectors,
/// counted the short way round.
pub fn sector_distance(a: usize, b: usize, n: usize) -> usize {
    if n == 0 {
        return 0;
    }
    let d = a.abs_diff(b) % n;
    d.min(n - d)
}

/// The sector (of `n`, sector `k` centred on `k·2π/n`) that holds `angle` (rad).
pub fn sector_of(angle: f64, n: usize) -> usize {
    if n == 0 || !angle.is_finite() {
        return 0;
    }
    let width = TAU / n as f64;
    ((angle.rem_euclid(TAU) / width).round() as usize) % n
}

/// The command that moves `robot` at the world-frame velocity `desired` (m/s) as well as
/// its model allows: the velocity itself for a holonomic robot; otherwise a turn rate
/// `heading_gain·α` (1/s times the bearing `α` of `desired`) and the forward speed
/// `|desired|·max(0, cos α)`, so that a robot facing away turns on the spot first. This is
/// how the velocity-space planners (VO, RVO, HRVO, ORCA, potential fields, Bug) drive a
/// non-holonomic robot; its limits then apply.
pub fn velocity_command(robot: &Robot, desired: DVec2, heading_gain: f64) -> Command {
    let model = robot.model();
    let pose = robot.pose();
    if !desired.is_finite() {
        return model.stop();
    }
    if let Model::Holonomic(_) = model {
        return Command::Velocity(desired);
    }
    let speed = desired.length();
    if speed < 1e-12 {
        return twist_command(model, &pose, 0.0, 0.0);
    }
    let bearing = wrap_angle(desired.y.atan2(desired.x) - pose.theta);
    let v = speed * bearing.cos().max(0.0);
    twist_command(model, &pose, v, heading_gain * bearing)
}

/// A robot's limits as the arc planners (DWA, VFH+, the ego-kinematic space) see them:
/// forward speed, turn rate, their accelerations and the largest curvature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArcLimits {
    /// Slowest forward speed (negative: it may reverse), m/s.
    pub min_speed: f64,
    /// Fastest forward speed, m/s.
    pub max_speed: f64,
    /// Largest turn rate, rad/s.
    pub max_turn_rate: f64,
    /// Largest change of forward speed, m/s² (`inf`: none).
    pub max_accel: f64,
    /// Largest change of turn rate, rad/s² (`inf`: none).
    pub max_turn_accel: f64,
    /// Largest curvature, 1/m (`inf`: the robot turns on the spot).
    pub max_curvature: f64,
}

/// The turn rate a holonomic robot is granted by the arc planners, rad/s: its heading
/// follows its velocity, so any turn is possible; this keeps their searches finite.
pub const HOLONOMIC_TURN_RATE: f64 = 4.0;

impl ArcLimits {
    /// The limits of `model`. A differential drive turns at most `2·v_w/D` on the spot
    /// (and accelerates its turn at `2·a_w/D`); a car's turn rate is bounded by its
    /// curvature `tan φ_max / L` times its speed.
    pub fn of(model: &Model) -> ArcLimits {
        match *model {
            Model::DiffDrive(m) => ArcLimits {
                min_speed: -m.max_wheel_speed,
                max_speed: m.max_wheel_speed,
                max_turn_rate: 2.0 * m.max_wheel_speed / m.wheel_separation,
                max_accel: m.max_wheel_accel,
                max_turn_accel: 2.0 * m.max_wheel_accel / m.wheel_separation,
                max_curvature: f64::INFINITY,
            },
            Model::Unicycle(m) => ArcLimits {
                min_speed: m.min_speed,
                max_speed: m.max_speed,
                max_turn_rate: m.max_angular_speed,
                max_accel: m.max_accel,
                max_turn_accel: m.max_angular_accel,
                max_curvature: f64::INFINITY,
            },
            Model::Bicycle(m) => {
                let kappa = m.max_steer.tan() / m.wheelbase;
                ArcLimits {
                    min_speed: m.min_speed,
                    max_speed: m.max_speed,
                    max_turn_rate: m.max_speed * kappa,
                    max_accel: m.max_accel,
                    max_turn_accel: f64::INFINITY,
                    max_curvature: kappa,
                }
            }
            Model::Holonomic(m) => ArcLimits {
                min_speed: 0.0,
                max_speed: m.max_speed,
                max_turn_rate: HOLONOMIC_TURN_RATE,
                max_accel: m.max_accel,
                max_turn_accel: f64::INFINITY,
                max_curvature: f64::INFINITY,
            },
        }
    }
}

/// The speed a planner aims at, m/s: the robot's preferred speed, or its model's top speed
/// when it has none.
pub fn cruise_speed(robot: &Robot) -> f64 {
    if robot.preferred_speed() > 0.0 {
        robot.preferred_speed()
    } else {
        robot.model().max_speed()
    }
}

/// The preferred velocity towards `target` (m) for a robot at `position`: the cruise
/// speed `speed` (m/s) along the straight line, shortened so as not to pass the target
/// within one step of `dt` (s) (RVO2's and HRVO's rule). Zero when there is no target.
pub fn preferred_velocity(position: DVec2, target: Option<DVec2>, speed: f64, dt: f64) -> DVec2 {
    let Some(target) = target else {
        return DVec2::ZERO;
    };
    let to = target - position;
    let dist = to.length();
    if dist.is_nan() || dist <= 1e-12 || !to.is_finite() {
        return DVec2::ZERO;
    }
    let reach = if dt > 0.0 { dist / dt } else { f64::INFINITY };
    to * (speed.min(reach).max(0.0) / dist)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
    fn closed_form_and_marching_agree_on_arcs() {
        let mut g = crate::rng::KeyedRng::new(5, 9, 0, 0);
        let step = 1e-4;
        for _ in 0..400 {
            let kappa = (g.uniform() - 0.5) * 4.0;
            let p = DVec2::new((g.uniform() - 0.3) * 6.0, (g.uniform() - 0.5) * 6.0);
            let r = 0.1 + g.uniform() * 0.5;
            let exact = arc_free_length(kappa, p, r);
            let max = if kappa.abs() > 1e-3 {
                TAU / kappa.abs() + 2.0 * step
            } else {
                30.0
            };
            let marched = arc_free_length_sampled(kappa, p, r, step, max);
            if exact.is_finite() && exact < max - 1e-3 {
                assert!(
                    marched >= exact - 1e-9 && marched <= exact + 2.0 * step,
                    "κ {kappa} p {p} r {r}: exact {exact} marched {marched}"
                );
            } else if exact.is_infinite() {
                assert!(marched.is_infinite() || marched > max - 1e-2, "{marched}");
            }
        }
    }

    #[test]
    fn straight_ahead_and_behind_and_on_the_spot() {
        let p = DVec2::new(3.0, 0.0);
        assert!((arc_free_length(0.0, p, 0.5) - 2.5).abs() < 1e-12);
        assert!(motion_free_length(1.0, 0.0, p, 0.5) == 2.5);
        // Reversing away from it never touches; reversing towards a point behind does.
        assert!(motion_free_length(-1.0, 0.0, p, 0.5).is_infinite());
        assert!((motion_free_length(-1.0, 0.0, -p, 0.5) - 2.5).abs() < 1e-12);
        assert!(motion_free_length(0.0, 1.0, p, 0.5).is_infinite());
        assert_eq!(motion_free_length(0.0, 1.0, DVec2::new(0.2, 0.0), 0.5), 0.0);
        // A quarter turn to the left of radius 2 meets a point on its circle at s = π.
        let on_circle = DVec2::new(2.0, 2.0);
        let s = arc_free_length(0.5, on_circle, 1e-9);
        assert!((s - std::f64::consts::PI).abs() < 1e-6, "{s}");
    }

    #[test]
    #[cfg_attr(debug_assertions, ignore = "long simulation: run with --release")]
    fn arc_distance_matches_sampling() {
        let mut g = crate::rng::KeyedRng::new(6, 9, 0, 0);
        for _ in 0..300 {
            let kappa = (g.uniform() - 0.5) * 3.0;
            let len = g.uniform() * 8.0;
            let p = DVec2::new((g.uniform() - 0.3) * 6.0, (g.uniform() - 0.5) * 6.0);
            let exact = arc_min_distance(kappa, len, p);
            let n = 20_000;
            let sampled = (0..=n)
                .map(|i| {
                    let s = len * i as f64 / n as f64;
                    let (a, b) = crate::math::arc_factors(kappa * s);
                    DVec2::new(s * a, s * b).distance(p)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                exact <= sampled + 1e-9 && sampled - exact < 1e-3,
                "κ {kappa} L {len} p {p}: {exact} vs {sampled}"
            );
        }
    }

    #[test]
    fn discs_collide_when_they_should() {
        let t = time_to_collision(DVec2::new(5.0, 0.0), DVec2::new(1.0, 0.0), 1.0);
        assert!((t - 4.0).abs() < 1e-12);
        assert!(time_to_collision(DVec2::new(5.0, 0.0), DVec2::new(-1.0, 0.0), 1.0).is_infinite());
        assert!(time_to_collision(DVec2::new(5.0, 3.0), DVec2::new(1.0, 0.0), 1.0).is_infinite());
        assert_eq!(
            time_to_collision(DVec2::new(0.5, 0.0), DVec2::ZERO, 1.0),
            0.0
        );
    }

    #[test]
    fn sectors_wrap() {
        assert_eq!(sector_distance(1, 71, 72), 2);
        assert_eq!(sector_distance(10, 20, 72), 10);
        assert_eq!(sector_of(0.0, 72), 0);
        assert_eq!(sector_of(-0.01, 72), 0);
        assert_eq!(sector_of(std::f64::consts::PI, 72), 36);
        assert_eq!(sector_of(f64::NAN, 72), 0);
    }
}
