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
}
