//! The dynamic window approach (Fox, Burgard & Thrun, "The dynamic window approach to
//! collision avoidance", IEEE Robotics & Automation Magazine, 1997).
//!
//! The search is over circular arcs `(v, ω)` held for the next interval. The space searched
//! is `V_r = V_s ∩ V_a ∩ V_d`:
//! - `V_s`, the static limits of the robot (speed, turn rate, the car's curvature);
//! - `V_d`, the dynamic window: the velocities reachable within one interval `Δt` under
//!   the acceleration limits, `[v_c − v̇·Δt, v_c + v̇·Δt] × [ω_c − ω̇·Δt, ω_c + ω̇·Δt]`;
//! - `V_a`, the admissible velocities: those on which the robot can stop before the
//!   nearest obstacle on the arc, `v ≤ √(2·dist(v, ω)·v̇_b)` and `ω ≤ √(2·|κ|·dist·ω̇_b)`,
//!   with `dist` the free arc length ([`super::geometry::motion_free_length`], exact for a
//!   disc robot). The velocity is held for the interval before braking can start, so the
//!   test here is `v·Δt + v²/(2·v̇_b) ≤ dist` (the paper's form, which assumes braking at
//!   once, would let a robot with unlimited acceleration drive into an obstacle within
//!   one interval).
//!
//! `V_r` is sampled on a grid (at most [`MAX_SAMPLES_V`] × [`MAX_SAMPLES_W`] points;
//! coarser than the resolution asks when the window is wide), and the best point is chosen
//! by one of two objectives:
//! - [`DwaObjective::Paper`]: maximise `G = σ(α·heading + β·dist + γ·velocity)`, with
//!   `heading = 1 − |θ|/π` for the bearing `θ` of the target seen from the pose the robot
//!   reaches after the interval and a full stop along the same arc, `dist` the free arc
//!   length (capped, over the cap), `velocity = v / v_max`, all in `[0, 1]`, and `σ` the
//!   smoothing of the weighted sum over the velocity grid (a box average over
//!   `(2k + 1)²` cells, inadmissible cells counting 0), which the paper uses to keep side
//!   clearance;
//! - [`DwaObjective::PythonRobotics`]: PythonRobotics' `dynamic_window_approach.py`
//!   costs, minimised: `0.15·|bearing error at the end of a 3 s prediction| + 1·(v_max − v)
//!   + 1·(1 / min distance to an obstacle point)` (infinite when the prediction touches).
//!   [`DwaParams::python_robotics`] is that whole preset: 1 m/s, 40°/s, 0.2 m/s²,
//!   40°/s², resolutions 0.01 m/s and 0.1°/s, `dt` 0.1 s, 3 s prediction.
//!
//! **The stuck case.** Facing an obstacle with the target straight ahead (no heading error
//! to gain by turning), every forward arc is inadmissible or scores worse than standing
//! still, and turning on the spot gains no heading: the best velocity is `(0, 0)` and the
//! robot stays there forever. When the chosen speed and the current speed are both below
//! `stuck_speed`, the planner turns on the spot at the robot's top turn rate, towards the
//! side whose scan is more open (PythonRobotics' rule always turns right, at
//! `max_delta_yaw_rate`), and keeps turning until its heading has changed by
//! `escape_angle` or the way ahead is free for `escape_clearance`: without that
//! persistence the heading term turns it straight back.
//!
//! Obstacles are the points of the range scan; without a scan, the perceived neighbours'
//! discs. Both are static over the prediction, as in the paper.

use super::geometry::{arc_command, arc_min_distance, motion_free_length, scan_points, ArcLimits};
use super::{Observation, Planner};
use crate::command::Command;
use crate::error::ParamError;
use crate::math::{advance_arc, non_negative, positive, wrap_angle};
use crate::pose::Pose;
use glam::DVec2;
use std::f64::consts::PI;

/// The most speed samples across the window.
pub const MAX_SAMPLES_V: usize = 21;
/// The most turn-rate samples across the window.
pub const MAX_SAMPLES_W: usize = 41;

/// What a [`Dwa`] maximises (or minimises).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)
)]
pub enum DwaObjective {
    /// Fox et al.'s `G = σ(α·heading + β·dist + γ·velocity)`.
    Paper {
        /// `α`. Default 2.
        heading: f64,
        /// `β`. Default 0.2.
        clearance: f64,
        /// `γ`. Default 0.2.
        velocity: f64,
        /// The smoothing `σ`: a box of `(2k + 1)²` cells. Default 1.
        smoothing: u32,
        /// Free arc lengths beyond this count the same, m. Default 3.
        clearance_cap: f64,
    },
    /// PythonRobotics' costs (see the module documentation).
    PythonRobotics {
        /// Gain of the bearing error at the end of the prediction. Default 0.15.
        to_goal: f64,
        /// Gain of `v_max − v`. Default 1.
        speed: f64,
        /// Gain of `1 / min distance`. Default 1.
        obstacle: f64,
        /// How far ahead the arc is predicted, s. Default 3.
        predict_time: f64,
    },
}

impl Default for DwaObjective {
    fn default() -> Self {
        DwaObjective::Paper {
            heading: 2.0,
            clearance: 0.2,
            velocity: 0.2,
            smoothing: 1,
            clearance_cap: 3.0,
        }
    }
}

/// Parameters of [`Dwa`]. Limits left `None` are the robot model's.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct DwaParams {
    /// Fastest forward speed, m/s.
    pub max_speed: Option<f64>,
    /// Slowest forward speed (negative to reverse), m/s.
    pub min_speed: Option<f64>,
    /// Largest turn rate, rad/s.
    pub max_yaw_rate: Option<f64>,
    /// Largest acceleration (and braking), m/s².
    pub max_accel: Option<f64>,
    /// Largest turn acceleration, rad/s².
    pub max_yaw_accel: Option<f64>,
    /// Speed resolution of the grid, m/s. Default 0.02.
    pub v_resolution: f64,
    /// Turn-rate resolution of the grid, rad/s. Default 0.05.
    pub yaw_rate_resolution: f64,
    /// The interval of the dynamic window, s (`None`: the observation's step). Default
    /// `None`.
    pub interval: Option<f64>,
    /// Added to the robot's radius for every obstacle, m. Default 0.05.
    pub safety_margin: f64,
    /// The objective. Default: the paper's.
    pub objective: DwaObjective,
    /// Whether the stuck case turns the robot on the spot. Default true.
    pub stuck_escape: bool,
    /// Below this speed the robot counts as stopped, m/s. Default 0.001 (PythonRobotics'
    /// `robot_stuck_flag_cons`).
    pub stuck_speed: f64,
    /// An escape turn goes on until the heading has changed by this, rad. Default π/4.
    pub escape_angle: f64,
    /// … or until the straight way ahead is free for this, m. Default 1.
    pub escape_clearance: f64,
}

impl Default for DwaParams {
    fn default() -> Self {
        DwaParams {
            max_speed: None,
            min_speed: None,
            max_yaw_rate: None,
            max_accel: None,
            max_yaw_accel: None,
            v_resolution: 0.02,
            yaw_rate_resolution: 0.05,
            interval: None,
            safety_margin: 0.05,
            objective: DwaObjective::default(),
            stuck_escape: true,
            stuck_speed: 0.001,
            escape_angle: std::f64::consts::FRAC_PI_4,
            escape_clearance: 1.0,
        }
    }
}

impl DwaParams {
    /// PythonRobotics' preset: max speed 1 m/s, min speed −0.5 m/s, yaw rate 40°/s,
    /// accel 0.2 m/s², yaw accel 40°/s², resolutions 0.01 m/s and 0.1°/s, dt 0.1 s,
    /// prediction 3 s, gains 0.15 / 1 / 1, stuck threshold 0.001.
    pub fn python_robotics() -> DwaParams {
        let deg = PI / 180.0;
        DwaParams {
            max_speed: Some(1.0),
            min_speed: Some(-0.5),
            max_yaw_rate: Some(40.0 * deg),
            max_accel: Some(0.2),
            max_yaw_accel: Some(40.0 * deg),
            v_resolution: 0.01,
            yaw_rate_resolution: 0.1 * deg,
            interval: Some(0.1),
            safety_margin: 0.0,
            objective: DwaObjective::PythonRobotics {
                to_goal: 0.15,
                speed: 1.0,
                obstacle: 1.0,
                predict_time: 3.0,
            },
            ..DwaParams::default()
        }
    }

    /// Checks the parameters.
    ///
    /// # Errors
    /// The first parameter out of range.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (field, value) in [
            ("dwa.max_speed", self.max_speed),
            ("dwa.max_yaw_rate", self.max_yaw_rate),
            ("dwa.max_accel", self.max_accel),
            ("dwa.max_yaw_accel", self.max_yaw_accel),
            ("dwa.interval", self.interval),
        ] {
            if let Some(v) = value {
                positive(field, v)?;
            }
        }
        if let Some(v) = self.min_speed {
            if !(v.is_finite() && v <= 0.0) {
                return Err(ParamError::new("dwa.min_speed", v, "a finite number ≤ 0"));
            }
        }
        positive("dwa.v_resolution", self.v_resolution)?;
        positive("dwa.yaw_rate_resolution", self.yaw_rate_resolution)?;
        non_negative("dwa.safety_margin", self.safety_margin)?;
        non_negative("dwa.stuck_speed", self.stuck_speed)?;
        non_negative("dwa.escape_angle", self.escape_angle)?;
        non_negative("dwa.escape_clearance", self.escape_clearance)?;
        match self.objective {
            DwaObjective::Paper {
                heading,
                clearance,
                velocity,
                smoothing,
                clearance_cap,
            } => {
                non_negative("dwa.objective.heading", heading)?;
                non_negative("dwa.objective.clearance", clearance)?;
                non_negative("dwa.objective.velocity", velocity)?;
                if smoothing > 10 {
                    return Err(ParamError::new(
                        "dwa.objective.smoothing",
                        smoothing as f64,
                        "an integer from 0 to 10",
                    ));
                }
                positive("dwa.objective.clearance_cap", clearance_cap)
            }
            DwaObjective::PythonRobotics {
                to_goal,
                speed,
                obstacle,
                predict_time,
            } => {
                non_negative("dwa.objective.to_goal", to_goal)?;
                non_negative("dwa.objective.speed", speed)?;
                non_negative("dwa.objective.obstacle", obstacle)?;
                positive("dwa.objective.predict_time", predict_time)
            }
        }
    }
}

/// One sample of the window.
#[derive(Clone, Copy, Debug, Default)]
struct Sample {
    v: f64,
    w: f64,
    admissible: bool,
    score: f64,
}

/// The dynamic window planner.
#[derive(Clone, Debug)]
pub struct Dwa {
    params: DwaParams,
    obstacles: Vec<(DVec2, f64)>,
    points: Vec<DVec2>,
    samples: Vec<Sample>,
    smoothed: Vec<f64>,
    escape_side: f64,
    /// The heading at which the current escape turn began, rad.
    escape_from: Option<f64>,
    last_was_stuck: bool,
}

impl Dwa {
    /// A planner with `params`.
    ///
    /// # Errors
    /// A parameter out of range.
    pub fn new(params: DwaParams) -> Result<Dwa, ParamError> {
        params.validate()?;
        Ok(Dwa {
            params,
            obstacles: Vec::new(),
            points: Vec::new(),
            samples: Vec::new(),
            smoothed: Vec::new(),
            escape_side: 0.0,
            escape_from: None,
            last_was_stuck: false,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &DwaParams {
        &self.params
    }

    /// Whether the last plan was the stuck case's turn on the spot.
    pub fn was_stuck(&self) -> bool {
        self.last_was_stuck
    }

    fn limits(&self, model: &crate::model::Model) -> ArcLimits {
        let m = ArcLimits::of(model);
        let p = &self.params;
        ArcLimits {
            min_speed: p.min_speed.unwrap_or(m.min_speed).max(m.min_speed),
            max_speed: p.max_speed.unwrap_or(m.max_speed).min(m.max_speed),
            max_turn_rate: p
                .max_yaw_rate
                .unwrap_or(m.max_turn_rate)
                .min(m.max_turn_rate),
            max_accel: p.max_accel.unwrap_or(m.max_accel).min(m.max_accel),
            max_turn_accel: p
                .max_yaw_accel
                .unwrap_or(m.max_turn_accel)
                .min(m.max_turn_accel),
            max_curvature: m.max_curvature,
        }
    }

    /// The free arc length (m) of `(v, ω)` among the gathered obstacles.
    fn free_length(&self, v: f64, w: f64, radius: f64) -> f64 {
        self.obstacles
            .iter()
            .map(|&(p, r)| motion_free_length(v, w, p, radius + r))
            .fold(f64::INFINITY, f64::min)
    }

    /// The best `(v, ω)` for this observation, and whether it is the stuck case's turn.
    pub fn choose(&mut self, observation: &Observation<'_>) -> (f64, f64, bool) {
        let robot = observation.robot;
        let pose = robot.pose();
        let lim = self.limits(robot.model());
        let dt = self.params.interval.unwrap_or(observation.dt).max(1e-6);
        let radius = robot.radius() + self.params.safety_margin;
        // Obstacles in the robot frame.
        self.obstacles.clear();
        if let Some(scan) = observation.scan {
            scan_points(scan, &mut self.points);
            self.obstacles
                .extend(self.points.iter().map(|p| (pose.to_local(*p), 0.0)));
        } else {
            self.obstacles.extend(
                observation
                    .neighbors
                    .iter()
                    .map(|n| (pose.to_local(n.position), n.radius)),
            );
        }
        if let DwaObjective::Paper { clearance_cap, .. } = self.params.objective {
            // A point farther than the cap (plus the radii) cannot shorten a capped free
            // length: an arc is never shorter than its chord.
            let reach = clearance_cap + radius;
            self.obstacles.retain(|(p, r)| p.length() - r <= reach);
        }
        let Some(target) = observation.target() else {
            return (0.0, 0.0, false);
        };
        let (vc, wc) = robot.twist();
        // V_s ∩ V_d.
        let reach_v = lim.max_accel * dt;
        let reach_w = lim.max_turn_accel * dt;
        let v_lo = (vc - reach_v).max(lim.min_speed);
        let v_hi = (vc + reach_v).min(lim.max_speed).max(v_lo);
        let w_lo = (wc - reach_w).max(-lim.max_turn_rate);
        let w_hi = (wc + reach_w).min(lim.max_turn_rate).max(w_lo);
        let nv = (((v_hi - v_lo) / self.params.v_resolution).floor() as usize + 1)
            .clamp(1, MAX_SAMPLES_V);
        let nw = (((w_hi - w_lo) / self.params.yaw_rate_resolution).floor() as usize + 1)
            .clamp(1, MAX_SAMPLES_W);
        let brake = if lim.max_accel.is_finite() {
            lim.max_accel
        } else {
            1e9
        };
        let brake_w = if lim.max_turn_accel.is_finite() {
            lim.max_turn_accel
        } else {
            1e9
        };
        let decision = Decision {
            pose,
            target,
            dt,
            brake,
            lim: &lim,
            radius,
        };
        self.samples.clear();
        let at = |i: usize, n: usize, lo: f64, hi: f64| {
            if n == 1 {
                lo
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            }
        };
        for i in 0..nv {
            let v = at(i, nv, v_lo, v_hi);
            for j in 0..nw {
                let w = at(j, nw, w_lo, w_hi);
                let kappa_ok = v == 0.0 || (w / v).abs() <= lim.max_curvature;
                let free = self.free_length(v, w, radius);
                // V_a: the robot can stop on the arc before the obstacle.
                let stop = v.abs() * dt + v * v / (2.0 * brake);
                let kappa = if v != 0.0 { (w / v).abs() } else { 0.0 };
                let turn_stop = w * w / (2.0 * brake_w);
                let admissible = kappa_ok
                    && free > 0.0
                    && stop <= free
                    && (v == 0.0 || kappa == 0.0 || turn_stop <= kappa * free);
                let score = if admissible {
                    self.score(&decision, v, w, free)
                } else {
                    f64::NEG_INFINITY
                };
                self.samples.push(Sample {
                    v,
                    w,
                    admissible,
                    score,
                });
            }
        }
        let best = self.best(nv, nw);
        let (v, w) = match best {
            Some(k) => (self.samples[k].v, self.samples[k].w),
            // Nothing admissible: brake as hard as the window allows, straight.
            None => (v_lo.max(0.0).min(v_hi), 0.0),
        };
        if !self.params.stuck_escape {
            return (v, w, false);
        }
        let ahead = self.free_length(lim.max_speed.max(1e-3), 0.0, radius);
        let stuck = v.abs() < self.params.stuck_speed
            && vc.abs() < self.params.stuck_speed
            && ahead < self.params.escape_clearance;
        if let Some(from) = self.escape_from {
            let turned = wrap_angle(pose.theta - from).abs();
            if turned >= self.params.escape_angle || ahead >= self.params.escape_clearance {
                self.escape_from = None;
                self.escape_side = 0.0;
            }
        } else if stuck {
            self.escape_from = Some(pose.theta);
            self.escape_side = self.open_side();
        }
        if self.escape_from.is_some() {
            return (0.0, lim.max_turn_rate * self.escape_side, true);
        }
        (v, w, false)
    }

    /// +1 when the obstacles to the left are farther (on average, within 3 m) than those
    /// to the right, −1 otherwise.
    fn open_side(&self) -> f64 {
        let (mut left, mut right) = (0.0, 0.0);
        for &(p, _) in &self.obstacles {
            let d = p.length();
            if d < 3.0 {
                let weight = 3.0 - d;
                if p.y > 0.0 {
                    left += weight;
                } else {
                    right += weight;
                }
            }
        }
        if left < right {
            1.0
        } else {
            -1.0
        }
    }

    /// The objective of the arc `(v, w)` (m/s, rad/s), whose free length is `free` (m),
    /// in the decision `d`.
    fn score(&self, d: &Decision<'_>, v: f64, w: f64, free: f64) -> f64 {
        let Decision {
            pose,
            target,
            dt,
            brake,
            lim,
            radius,
        } = *d;
        match self.params.objective {
            DwaObjective::Paper {
                heading,
                clearance,
                velocity,
                clearance_cap,
                ..
            } => {
                // The pose after the interval and a full stop along the same arc.
                let (end, _) = arc_end(pose, v, w, dt, brake);
                let to = target - end.position();
                let bearing = wrap_angle(to.y.atan2(to.x) - end.theta).abs();
                let h = 1.0 - bearing / PI;
                let d = free.min(clearance_cap) / clearance_cap;
                let vel = if lim.max_speed > 0.0 {
                    v.max(0.0) / lim.max_speed
                } else {
                    0.0
                };
                heading * h + clearance * d + velocity * vel
            }
            DwaObjective::PythonRobotics {
                to_goal,
                speed,
                obstacle,
                predict_time,
            } => {
                let end = advance_arc(pose, v, w, predict_time);
                let to = target - end.position();
                let bearing = wrap_angle(to.y.atan2(to.x) - end.theta).abs();
                let length = v.abs() * predict_time;
                let kappa = if v != 0.0 { w / v } else { 0.0 };
                let mut min_r = f64::INFINITY;
                for &(p, r) in &self.obstacles {
                    let q = if v < 0.0 { -p } else { p };
                    let d = if v == 0.0 {
                        p.length()
                    } else {
                        arc_min_distance(kappa, length, q)
                    } - r;
                    min_r = min_r.min(d);
                }
                let ob = if min_r <= radius {
                    f64::INFINITY
                } else {
                    1.0 / min_r
                };
                // Costs are minimised: the score is their negative.
                -(to_goal * bearing + speed * (lim.max_speed - v) + obstacle * ob)
            }
        }
    }

    /// The index of the best sample after smoothing (the paper's objective) or directly.
    fn best(&mut self, nv: usize, nw: usize) -> Option<usize> {
        let k = match self.params.objective {
            DwaObjective::Paper { smoothing, .. } => smoothing as isize,
            DwaObjective::PythonRobotics { .. } => 0,
        };
        self.smoothed.clear();
        for i in 0..nv {
            for j in 0..nw {
                let s = &self.samples[i * nw + j];
                if !s.admissible {
                    self.smoothed.push(f64::NEG_INFINITY);
                    continue;
                }
                if k == 0 {
                    self.smoothed.push(s.score);
                    continue;
                }
                let (mut sum, mut count) = (0.0, 0.0);
                for di in -k..=k {
                    for dj in -k..=k {
                        let (a, b) = (i as isize + di, j as isize + dj);
                        if a < 0 || b < 0 || a >= nv as isize || b >= nw as isize {
                            continue;
                        }
                        let t = &self.samples[a as usize * nw + b as usize];
                        count += 1.0;
                        if t.admissible {
                            sum += t.score;
                        }
                    }
                }
                self.smoothed.push(sum / count);
            }
        }
        let mut best: Option<(f64, usize)> = None;
        for (idx, &g) in self.smoothed.iter().enumerate() {
            if g.is_finite() && best.is_none_or(|(b, _)| g > b) {
                best = Some((g, idx));
            }
        }
        best.map(|(_, i)| i)
    }
}

/// The pose after holding `(v, w)` for `dt` and then braking at `brake` (m/s²) to a stop
/// along the same arc, and the arc length driven.
fn arc_end(pose: Pose, v: f64, w: f64, dt: f64, brake: f64) -> (Pose, f64) {
    if v == 0.0 {
        return (advance_arc(pose, 0.0, w, dt), 0.0);
    }
    let length = v.abs() * dt + v * v / (2.0 * brake);
    let kappa = w / v;
    // Holding the curvature, the turn is κ·s whatever the speed profile.
    let p = advance_arc(pose, v.signum() * length, kappa * v.signum() * length, 1.0);
    (p, length)
}

impl Planner for Dwa {
    fn name(&self) -> &str {
        match self.params.objective {
            DwaObjective::Paper { .. } => "dwa",
            DwaObjective::PythonRobotics { .. } => "dwa_python_robotics",
        }
    }

    fn plan(&mut self, observation: &Observation<'_>) -> Command {
        let (v, w, stuck) = self.choose(observation);
        self.last_was_stuck = stuck;
        let robot = observation.robot;
        if observation
            .target()
            .is_none_or(|t| robot.position().distance(t) < 0.05)
        {
            return robot.model().stop();
        }
        arc_command(robot, v, w, observation.dt)
    }

    fn reset(&mut self) {
        self.escape_side = 0.0;
        self.escape_from = None;
        self.last_was_stuck = false;
    }
}

/// What every arc of one decision is scored against.
#[derive(Clone, Copy)]
struct Decision<'a> {
    /// The robot's pose now.
    pose: Pose,
    /// Where it is heading, m.
    target: DVec2,
    /// The interval an arc is held for, s.
    dt: f64,
    /// The deceleration a stop takes, m/s².
    brake: f64,
    /// The robot's speed, turn and curvature limits.
    lim: &'a ArcLimits,
    /// The robot's radius with the safety margin, m.
    radius: f64,
}
