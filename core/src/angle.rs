//! Joint angles on the circle: wrapping into the half-open interval [-pi, pi).

use core::f32::consts::PI;

/// The full turn, 2 pi, as an `f32`.
pub const TAU: f32 = core::f32::consts::TAU;

/// Wraps an angle into [-pi, pi).
///
/// Exact for angles already inside the interval; NaN and infinities give NaN.
///
/// # Example
/// ```
/// use armflow_core::angle::wrap;
/// use core::f32::consts::PI;
/// assert_eq!(wrap(PI), -PI);
/// assert!((wrap(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-6);
/// assert_eq!(wrap(0.25), 0.25);
/// ```
pub fn wrap(a: f32) -> f32 {
    if (-PI..PI).contains(&a) {
        return a;
    }
    let mut r = a - TAU * libm::floorf((a + PI) / TAU);
    // Rounding can land exactly on either end; fold it back into the half-open interval.
    if r >= PI {
        r -= TAU;
    }
    if r < -PI {
        r += TAU;
    }
    // Far from the interval (|a| beyond about 2^22) the product above has lost the result;
    // `fmodf` is exact, so fold its remainder instead. Values the formula above handles keep
    // their bits.
    if !(-PI..PI).contains(&r) {
        r = libm::fmodf(a, TAU);
        if r >= PI {
            r -= TAU;
        }
        if r < -PI {
            r += TAU;
        }
    }
    r
}

/// The shortest signed difference `b - a` on the circle, in [-pi, pi).
///
/// # Example
/// ```
/// use armflow_core::angle::diff;
/// assert!((diff(3.0, -3.0) - (2.0 * core::f32::consts::PI - 6.0)).abs() < 1e-6);
/// ```
pub fn diff(a: f32, b: f32) -> f32 {
    wrap(b - a)
}

/// Wraps every angle of a configuration into [-pi, pi).
///
/// # Example
/// ```
/// let mut q = [4.0f32, -4.0];
/// armflow_core::angle::wrap_all(&mut q);
/// assert!(q.iter().all(|a| (-core::f32::consts::PI..core::f32::consts::PI).contains(a)));
/// ```
pub fn wrap_all(q: &mut [f32]) {
    for a in q {
        *a = wrap(*a);
    }
}

/// Angles up to this magnitude take [`sin_cos`]'s `f32` path; larger ones `libm`'s
/// `sincosf` (whose range reduction is exact at any size).
const SIN_COS_RANGE: f32 = 8192.0;

/// The sine and cosine of `x` in `f32` arithmetic alone, for the chain's joint angles.
///
/// `libm`'s `sincosf` evaluates its polynomials in `f64`, which a Cortex-M4F emulates in
/// software (about 1,300 instructions a call under QEMU, 45% of a Panda reach request's
/// instructions when the forward kinematics used it). Here `x` is reduced by a multiple `k` of
/// pi/2 in three parts (Cody and Waite: each product with `k` exact for `|k|` up to 2^13), and
/// the sine and cosine of the remainder in [-pi/4, pi/4] come from the minimax polynomials
/// of Cephes' `sinf` and `cosf` (degrees 7 and 8), then the quadrant of `k` picks and signs
/// them. Within 2.5e-7 of the exact values for `|x|` up to 8,192 (tested against `libm`'s
/// `f64` `sin` and `cos`); beyond that, and for non-finite `x`, `libm::sincosf`'s values. Plain
/// `f32` operations without fused multiply-adds, so every target gets the same bits.
///
/// # Example
/// ```
/// use armflow_core::angle::sin_cos;
/// let (s, c) = sin_cos(core::f32::consts::FRAC_PI_6);
/// assert!((s - 0.5).abs() < 2.5e-7 && (c - 0.866_025_4).abs() < 2.5e-7);
/// assert_eq!(sin_cos(0.0), (0.0, 1.0));
/// ```
pub fn sin_cos(x: f32) -> (f32, f32) {
    if x.is_nan() || libm::fabsf(x) > SIN_COS_RANGE {
        return libm::sincosf(x);
    }
    // pi/2 = P1 + P2 + P3, P1 and P2 with few enough bits that k P1 and k P2 are exact.
    const P1: f32 = 1.570_312_5;
    const P2: f32 = 4.837_513e-4;
    const P3: f32 = 7.549_79e-8;
    let t = x * core::f32::consts::FRAC_2_PI;
    // Round to nearest (`as` truncates towards zero).
    let k = if t >= 0.0 {
        (t + 0.5) as i32
    } else {
        (t - 0.5) as i32
    };
    let kf = k as f32;
    let r = ((x - kf * P1) - kf * P2) - kf * P3;
    let z = r * r;
    let sin = ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1) * z * r + r;
    let cos = ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2) * z * z - 0.5 * z + 1.0;
    match k & 3 {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_far_values_into_the_interval() {
        for a in [1e7f32, -3e8, 1.5e12, -7.7e20, f32::MAX, f32::MIN] {
            let w = wrap(a);
            assert!((-PI..PI).contains(&w), "{a} -> {w}");
        }
    }

    #[test]
    fn wraps_into_half_open_interval() {
        for i in -2000..2000 {
            let a = i as f32 * 0.01;
            let w = wrap(a);
            assert!((-PI..PI).contains(&w), "{a} -> {w}");
            let back = libm::sinf(a) - libm::sinf(w);
            assert!(back.abs() < 1e-4, "{a} -> {w}");
        }
        assert_eq!(wrap(-PI), -PI);
        assert_eq!(wrap(PI), -PI);
        assert!(wrap(f32::NAN).is_nan());
        assert!(wrap(f32::INFINITY).is_nan());
    }

    #[test]
    fn sin_cos_is_within_its_bound_of_the_exact_values() {
        let mut worst = 0.0f64;
        let mut check = |x: f32| {
            let (s, c) = sin_cos(x);
            let x64 = f64::from(x);
            let e = (f64::from(s) - libm::sin(x64))
                .abs()
                .max((f64::from(c) - libm::cos(x64)).abs());
            worst = worst.max(e);
        };
        // A fine grid over the joints' range, every multiple of pi/4 and its neighbours, and
        // a coarse one out to the edge of the f32 path.
        for i in -200_000..=200_000 {
            check(i as f32 * 1e-4);
        }
        for k in -10_000..=10_000 {
            let a = k as f32 * core::f32::consts::FRAC_PI_4;
            for b in [
                a,
                f32::from_bits(a.to_bits() + 1),
                f32::from_bits(a.to_bits().wrapping_sub(1)),
            ] {
                check(b);
            }
        }
        for i in -8192..=8192 {
            check(i as f32 + 0.123);
        }
        assert!(worst < 2.5e-7, "{worst}");
        // Beyond the range and for non-finite angles: libm's values.
        for x in [8192.5f32, -1e6, 3e9, f32::INFINITY, f32::NAN] {
            let (a, b) = (sin_cos(x), libm::sincosf(x));
            assert_eq!(
                (a.0.to_bits(), a.1.to_bits()),
                (b.0.to_bits(), b.1.to_bits()),
                "{x}"
            );
        }
    }
}
