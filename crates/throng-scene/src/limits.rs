//! The physical range of every number a scene may hold, and the checks that refuse the
//! rest with the value as the file writes it.
//!
//! The agent and step parameters take the ranges the world itself enforces
//! ([`throng_core::limits`]): radius 1 mm to 1 km, speeds up to 1 km/s, horizons
//! 1 ms to 10 000 s, the time step 0.1 ms to 10 s, and every coordinate within
//! ±[`WORLD_EXTENT`] m, where an `f32` still resolves a metre (its spacing between 2²³ and
//! 2²⁴ is exactly 1). Within them ORCA's products, squares and reciprocals stay finite. The
//! scene's own numbers (goal radii, group spacings, spawner rates, start times, step
//! limits) get ranges of the same spirit below. Each bound is far beyond what a crowd, a
//! robot or a game level needs, so a value outside one is a typo, not a scene.

use std::ops::RangeInclusive;
use throng_core::glam::Vec2;
use throng_core::limits as core;

/// Every coordinate (positions, goals, obstacle vertices, region corners, circle centres,
/// grid origins, goal offsets) lies within ±`WORLD_EXTENT` m.
pub const WORLD_EXTENT: f32 = core::COORDINATE;
/// The largest agent radius, m (the smallest is 1 mm).
pub const MAX_RADIUS: f32 = *core::RADIUS.end();
/// The largest speed (`max_speed`, `pref_speed`), m/s.
pub const MAX_SPEED: f32 = *core::SPEED.end();
/// Most steps a run may be given (`max_steps`).
pub const MAX_STEPS: u64 = 1_000_000_000;

/// Most memory navigation may be given for its roadmaps and flow fields, MiB (1 TiB).
pub const MAX_NAV_MEMORY_MIB: u64 = 1 << 20;
/// Most neighbours an agent may avoid (`max_neighbors`).
pub const MAX_NEIGHBORS: u32 = *core::MAX_NEIGHBORS.end();
/// Largest spawner rate, agents/s (greater than 0).
pub const MAX_RATE: f32 = 1e6;
/// Latest spawner `start_time`, s (from 0).
pub const MAX_START_TIME: f32 = 1e7;

/// The range of one kind of number: `min` (excluded when `min_open`) to `max`, in `unit`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Limit {
    pub min: f32,
    pub min_open: bool,
    pub max: f32,
    pub unit: &'static str,
}

impl Limit {
    /// One of the world's inclusive ranges.
    pub(crate) const fn of(range: RangeInclusive<f32>, unit: &'static str) -> Limit {
        Limit {
            min: *range.start(),
            min_open: false,
            max: *range.end(),
            unit,
        }
    }
}

/// An agent's radius, m.
pub(crate) const RADIUS: Limit = Limit::of(core::RADIUS, "m");
/// A speed, m/s.
pub(crate) const SPEED: Limit = Limit::of(core::SPEED, "m/s");
/// The neighbour distance, m.
pub(crate) const NEIGHBOR_DIST: Limit = Limit::of(core::NEIGHBOR_DIST, "m");
/// A time horizon, s.
pub(crate) const TIME_HORIZON: Limit = Limit::of(core::TIME_HORIZON, "s");
/// The time step, s.
pub(crate) const TIME_STEP: Limit = Limit::of(core::TIME_STEP, "s");
/// How often roadmap agents look again for their best node, s (0: every step).
pub(crate) const ROADMAP_REPLAN: Limit = Limit {
    min: 0.0,
    min_open: false,
    max: 1e4,
    unit: "s",
};
/// A length that may be 0 (goal radius, jitter), m.
pub(crate) const LENGTH: Limit = Limit {
    min: 0.0,
    min_open: false,
    max: WORLD_EXTENT,
    unit: "m",
};
/// A length that must be positive (a region's radius, a grid spacing, a box side), m.
pub(crate) const POSITIVE_LENGTH: Limit = Limit {
    min: 0.0,
    min_open: true,
    max: WORLD_EXTENT,
    unit: "m",
};
/// A spawner's rate, agents/s.
pub(crate) const RATE: Limit = Limit {
    min: 0.0,
    min_open: true,
    max: MAX_RATE,
    unit: "agents/s",
};
/// A spawner's start time, s.
pub(crate) const START_TIME: Limit = Limit {
    min: 0.0,
    min_open: false,
    max: MAX_START_TIME,
    unit: "s",
};
/// One coordinate, m.
pub(crate) const COORDINATE: Limit = Limit {
    min: -WORLD_EXTENT,
    min_open: false,
    max: WORLD_EXTENT,
    unit: "m",
};

/// A bound for a message: `1e7` rather than `10000000`, `0.001` as it is.
fn bound(v: f32) -> String {
    if v.abs() >= 1e5 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// `v` with its unit, for a message.
fn with_unit(v: f32, unit: &str) -> String {
    if unit.is_empty() {
        bound(v)
    } else {
        format!("{} {unit}", bound(v))
    }
}

/// The value the file wrote, read in double precision (TOML's `_` digit separators
/// dropped), when it is a number.
fn exact(written: &str) -> Option<f64> {
    written.replace('_', "").parse::<f64>().ok()
}

/// How `v` (the value used) relates to `limit`, judged on the written value where the
/// single-precision one lost it (`1e39` overflows to infinity).
enum Verdict {
    Fine,
    NotFinite,
    Low,
    High,
}

fn verdict(v: f32, written: Option<&str>, limit: &Limit) -> Verdict {
    if v.is_nan() {
        return Verdict::NotFinite;
    }
    let value = if v.is_finite() {
        v as f64
    } else {
        match written.and_then(exact) {
            Some(x) if x.is_finite() => x,
            _ => return Verdict::NotFinite,
        }
    };
    let (min, max) = (limit.min as f64, limit.max as f64);
    if value < min || (limit.min_open && value <= min) {
        Verdict::Low
    } else if value > max {
        Verdict::High
    } else {
        Verdict::Fine
    }
}

/// `Err(message)` unless `v` lies in `limit`. The message shows `written`, the value as the
/// file writes it, when known (else `v`), and says when single precision rounded a tiny
/// written value to 0.
pub(crate) fn check(v: f32, written: Option<&str>, limit: &Limit) -> Result<(), String> {
    let shown = written.map_or_else(|| format!("{v}"), str::to_owned);
    let rule = match verdict(v, written, limit) {
        Verdict::Fine => return Ok(()),
        Verdict::NotFinite => "must be a finite number".to_string(),
        Verdict::Low if limit.min == 0.0 && limit.min_open => "must be > 0".to_string(),
        // A positive lower bound: a value at or below 0 is told the plainer rule.
        Verdict::Low if limit.min > 0.0 && v <= 0.0 => "must be > 0".to_string(),
        Verdict::Low if limit.min == 0.0 => "must be >= 0".to_string(),
        Verdict::Low => format!("must be at least {}", with_unit(limit.min, limit.unit)),
        Verdict::High => format!("must be at most {}", with_unit(limit.max, limit.unit)),
    };
    let rounded = match written.and_then(exact) {
        Some(x) if x != 0.0 && v == 0.0 => ", which is 0 in single precision",
        _ => "",
    };
    Err(format!("{rule}, got {shown}{rounded}"))
}

/// `Err(message)` unless both coordinates of `p` lie within the world. `written` is the
/// point's text in the file and `coordinates` that of each coordinate, where known.
pub(crate) fn check_point(
    p: Vec2,
    written: Option<&str>,
    coordinates: [Option<&str>; 2],
) -> Result<(), String> {
    let shown = written.map_or_else(|| format!("[{}, {}]", p.x, p.y), str::to_owned);
    let verdicts = [
        verdict(p.x, coordinates[0], &COORDINATE),
        verdict(p.y, coordinates[1], &COORDINATE),
    ];
    if verdicts.iter().any(|v| matches!(v, Verdict::NotFinite)) {
        Err(format!("must be a point of finite numbers, got {shown}"))
    } else if verdicts.iter().any(|v| !matches!(v, Verdict::Fine)) {
        Err(format!(
            "must lie within the world, each coordinate within ±{} m, got {shown}",
            bound(WORLD_EXTENT)
        ))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_shown_as_written() {
        assert_eq!(
            check(f32::INFINITY, Some("1e39"), &RADIUS).unwrap_err(),
            "must be at most 1000 m, got 1e39"
        );
        assert_eq!(
            check(0.0, Some("1e-46"), &RATE).unwrap_err(),
            "must be > 0, got 1e-46, which is 0 in single precision"
        );
        assert_eq!(
            check(1e-5, Some("1e-5"), &RADIUS).unwrap_err(),
            "must be at least 0.001 m, got 1e-5"
        );
        assert_eq!(
            check(f32::NEG_INFINITY, Some("-1e39"), &SPEED).unwrap_err(),
            "must be >= 0, got -1e39"
        );
        assert_eq!(
            check(f32::NAN, Some("nan"), &SPEED).unwrap_err(),
            "must be a finite number, got nan"
        );
        assert_eq!(
            check(f32::INFINITY, Some("+inf"), &SPEED).unwrap_err(),
            "must be a finite number, got +inf"
        );
        assert_eq!(
            check(1e-5, Some("0.00001"), &TIME_STEP).unwrap_err(),
            "must be at least 0.0001 s, got 0.00001"
        );
        assert_eq!(
            check(0.0, None, &TIME_STEP).unwrap_err(),
            "must be > 0, got 0"
        );
        assert_eq!(
            check(2e7, None, &LENGTH).unwrap_err(),
            "must be at most 1e7 m, got 20000000"
        );
        assert_eq!(
            check(-1.0, Some("-1"), &RADIUS).unwrap_err(),
            "must be > 0, got -1"
        );
        assert!(check(1000.0, Some("1_000"), &RADIUS).is_ok());
        assert!(check(0.0, Some("0"), &SPEED).is_ok());
        assert!(check(1e-4, None, &TIME_STEP).is_ok());
    }

    #[test]
    fn points_lie_within_the_world() {
        assert!(check_point(Vec2::new(1e7, -1e7), None, [None, None]).is_ok());
        assert_eq!(
            check_point(
                Vec2::new(f32::INFINITY, 0.0),
                Some("[1e39, 0.0]"),
                [Some("1e39"), Some("0.0")]
            )
            .unwrap_err(),
            "must lie within the world, each coordinate within ±1e7 m, got [1e39, 0.0]"
        );
        assert_eq!(
            check_point(
                Vec2::new(f32::INFINITY, 0.0),
                Some("[inf, 0.0]"),
                [Some("inf"), Some("0.0")]
            )
            .unwrap_err(),
            "must be a point of finite numbers, got [inf, 0.0]"
        );
        assert_eq!(
            check_point(Vec2::new(0.0, 2e7), None, [None, None]).unwrap_err(),
            "must lie within the world, each coordinate within ±1e7 m, got [0, 20000000]"
        );
    }
}
