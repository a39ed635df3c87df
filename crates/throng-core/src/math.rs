//! Single-precision vector arithmetic in the exact order of operations of RVO2.
//!
//! ORCA trajectories are chaotic: a difference in the last bit of one velocity grows until
//! two simulations part. These helpers fix the order of every floating-point operation so
//! that Throng in RVO2-compatible mode reproduces RVO2 bit for bit. In particular a vector is
//! divided by a scalar as `v * (1 / s)` and normalised as `v * (1 / sqrt(v·v))`, never with a
//! true division, and nothing is ever fused into a multiply-add.

use glam::Vec2;

/// Tolerance of RVO2's geometric tests (parallel lines, already-covered obstacles).
pub const RVO_EPSILON: f32 = 0.000_01;

/// Dot product `a.x * b.x + a.y * b.y`.
#[inline(always)]
pub fn dot(a: Vec2, b: Vec2) -> f32 {
    a.x * b.x + a.y * b.y
}

/// Squared length `v.x * v.x + v.y * v.y`.
#[inline(always)]
pub fn abs_sq(v: Vec2) -> f32 {
    dot(v, v)
}

/// Length `sqrt(v·v)`.
#[inline(always)]
pub fn abs(v: Vec2) -> f32 {
    abs_sq(v).sqrt()
}

/// Determinant (2-D cross product) `a.x * b.y - a.y * b.x`.
#[inline(always)]
pub fn det(a: Vec2, b: Vec2) -> f32 {
    a.x * b.y - a.y * b.x
}

/// Scalar times vector, component by component.
#[inline(always)]
pub fn scale(s: f32, v: Vec2) -> Vec2 {
    Vec2::new(s * v.x, s * v.y)
}

/// Vector divided by a scalar the way RVO2 does it: `v * (1 / s)`.
#[inline(always)]
pub fn div(v: Vec2, s: f32) -> Vec2 {
    let inv = 1.0 / s;
    Vec2::new(v.x * inv, v.y * inv)
}

/// Unit vector in the direction of `v`, as `v * (1 / |v|)`; the zero vector for a zero `v`.
///
/// For every `v` whose squared length is a normal, finite `f32` this is RVO2's arithmetic to
/// the bit. Outside that range RVO2 would give infinities or NaN; here a vector too short
/// for its squared length to be represented (below about 1e-19) or too long (above about
/// 1e19) is first scaled by an exact power of two, so the direction is still right, and the
/// zero vector (which has none) stays zero: a line or push along it then does nothing.
#[inline(always)]
pub fn normalize(v: Vec2) -> Vec2 {
    let sq = abs_sq(v);
    if (f32::MIN_POSITIVE..f32::INFINITY).contains(&sq) {
        return div(v, sq.sqrt());
    }
    normalize_extreme(v)
}

#[cold]
#[inline(never)]
fn normalize_extreme(v: Vec2) -> Vec2 {
    if !v.is_finite() || v == Vec2::ZERO {
        return Vec2::ZERO;
    }
    // Bring the larger component to about 1 (an exact scaling), then normalise.
    let big = v.x.abs().max(v.y.abs());
    let exp = big.log2().floor() as i32;
    let s = f32::from_bits(((127 - exp.clamp(-126, 126)) as u32) << 23);
    let w = Vec2::new(v.x * s, v.y * s);
    let w = if w.is_finite() { w } else { v / big };
    div(w, abs(w))
}

/// Signed area test: positive when `c` lies to the left of the directed line `a → b`.
///
/// Computed as `det(a - c, b - a)`, RVO2's `leftOf`.
#[inline(always)]
pub fn left_of(a: Vec2, b: Vec2, c: Vec2) -> f32 {
    det(a - c, b - a)
}

/// A directed line: the half-plane of permitted velocities lies to its left.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Line {
    /// A point on the line (a velocity, m/s).
    pub point: Vec2,
    /// The unit direction of the line.
    pub direction: Vec2,
}

impl Line {
    /// How far `v` lies on the forbidden (right) side of the line; negative when permitted.
    #[inline(always)]
    pub fn violation(&self, v: Vec2) -> f32 {
        det(self.direction, self.point - v)
    }
}

/// Distance from `p` to the segment `a`–`b`, in double precision (m): for work outside
/// the step (scene checks, robot planners) that wants more than `f32` gives.
pub fn segment_distance_f64(p: glam::DVec2, a: glam::DVec2, b: glam::DVec2) -> f64 {
    let ab = b - a;
    let len_sq = ab.length_squared();
    let t = if len_sq > 0.0 {
        ((p - a).dot(ab) / len_sq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// Whether the segment `a–b` (m) meets the box `[lo, hi]` (m): a slab test, for boxes
/// with `lo ≤ hi`.
pub fn segment_meets_box(a: Vec2, b: Vec2, lo: Vec2, hi: Vec2) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for (o, dd, l, h) in [(a.x, d.x, lo.x, hi.x), (a.y, d.y, lo.y, hi.y)] {
        if dd == 0.0 {
            if o < l || o > h {
                return false;
            }
        } else {
            let inv = 1.0 / dd;
            let (mut ta, mut tb) = ((l - o) * inv, (h - o) * inv);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn division_is_multiplication_by_reciprocal() {
        // 1/3 rounded, then multiplied, differs from a true division for some inputs; the
        // helper must match the reciprocal form exactly.
        let v = Vec2::new(7.0, 11.0);
        let s = 3.0f32;
        let inv = 1.0 / s;
        assert_eq!(div(v, s), Vec2::new(7.0 * inv, 11.0 * inv));
    }

    #[test]
    fn left_of_sign() {
        let a = Vec2::ZERO;
        let b = Vec2::X;
        assert!(left_of(a, b, Vec2::Y) > 0.0);
        assert!(left_of(a, b, -Vec2::Y) < 0.0);
        assert_eq!(left_of(a, b, Vec2::new(3.0, 0.0)), 0.0);
    }

    #[test]
    fn normalize_gives_unit_length() {
        let n = normalize(Vec2::new(3.0, 4.0));
        assert!((abs(n) - 1.0).abs() < 1e-6);
        assert!((n.x - 0.6).abs() < 1e-6 && (n.y - 0.8).abs() < 1e-6);
    }

    #[test]
    fn normalize_survives_the_ends_of_the_f32_range() {
        for v in [
            Vec2::new(1e-30, 0.0),
            Vec2::new(3e-39, -4e-39),
            Vec2::new(1e-45, 1e-45),
            Vec2::new(3e38, 2e38),
            Vec2::new(-1e20, 1e-20),
        ] {
            let n = normalize(v);
            assert!((abs(n) - 1.0).abs() < 1e-6, "{v} gives {n}");
            assert!(n.x * v.x >= 0.0 && n.y * v.y >= 0.0, "{v} gives {n}");
        }
        assert_eq!(normalize(Vec2::ZERO), Vec2::ZERO);
        assert_eq!(normalize(Vec2::new(f32::NAN, 1.0)), Vec2::ZERO);
        // In the normal range it is RVO2's arithmetic exactly.
        let v = Vec2::new(0.3, -0.7);
        assert_eq!(normalize(v), div(v, abs(v)));
    }
}
