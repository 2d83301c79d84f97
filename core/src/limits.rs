//! Joint limits: which joints are intervals rather than circles, and the bounded map that keeps
//! every sample inside its limits by construction.
//!
//! A periodic joint lives on the circle: the flow runs on the angle itself and the sampler wraps
//! the result into [-pi, pi). A limited joint `[lo, hi]` lives on an interval: the flow runs on an
//! unbounded latent `y` and the sampler returns `q = mid + half * tanh(y)` (`mid`, `half` the
//! interval's centre and half-width), so no sample can leave the interval and none is piled on
//! its edges, as clamping would. The trainer maps its data the other way with
//! [`Limits::to_latent`]; a configuration drawn uniformly over `[lo, hi]` has a logistic latent
//! (scale 1/2, standard deviation 0.91), close to the standard normal the flow starts from.
//!
//! A limited joint's two network features are `tanh(y)` (where the joint is, in [-1, 1]) and `y`
//! itself, in the slots a periodic joint's `sin` and `cos` take, so the input width stays `2D`.
//!
//! # Example
//! ```
//! use armflow_core::limits::Limits;
//! let limits = Limits::new(&[None, Some([-0.5, 2.0])])?;
//! let mut x = [4.0f32, 30.0];
//! limits.finish(&mut x);
//! assert!((x[0] - (4.0 - 2.0 * core::f32::consts::PI)).abs() < 1e-6); // wrapped
//! assert_eq!(x[1], 2.0); // tanh saturates: on the bound, never past it
//! # Ok::<(), armflow_core::ArchError>(())
//! ```

use crate::arch::MAX_JOINTS;
use crate::error::ArchError;
use core::f32::consts::{PI, TAU};
use rand_core::Rng;

/// The joints an architecture may hold limits for.
const CAP: usize = MAX_JOINTS as usize;

/// The largest magnitude a limit may have: two full turns.
pub const MAX_LIMIT: f32 = 2.0 * TAU;

/// The largest `|u| = |q - mid| / half` [`Limits::to_latent`] maps: `1 - 2^-12`, whose `atanh`
/// is 4.5, so a configuration on a bound has a finite latent (a uniform draw lands past it with
/// probability 1/4096).
pub const LATENT_EDGE: f32 = 1.0 - 1.0 / 4096.0;

/// Which joints of an arm are limited, and their intervals `[lo, hi]`.
///
/// At most [`MAX_JOINTS`] joints; [`Limits::NONE`] (every joint periodic) is what every planar
/// weight file means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Bit `j` set when joint `j` is limited.
    mask: u16,
    /// Lower bounds (0 for periodic joints).
    lo: [f32; CAP],
    /// Upper bounds (0 for periodic joints).
    hi: [f32; CAP],
}

impl Default for Limits {
    fn default() -> Self {
        Self::NONE
    }
}

impl Limits {
    /// Every joint periodic.
    pub const NONE: Self = Self {
        mask: 0,
        lo: [0.0; CAP],
        hi: [0.0; CAP],
    };

    /// Limits from one entry per joint, base first: `Some([lo, hi])` for a limited joint, `None`
    /// for a periodic one. Each interval needs finite bounds, `lo < hi`, both within
    /// [`MAX_LIMIT`] of zero; at most [`MAX_JOINTS`] entries.
    ///
    /// ```
    /// use armflow_core::{limits::Limits, ArchError};
    /// assert!(Limits::new(&[Some([1.0, 0.5])]).is_err());
    /// assert_eq!(Limits::new(&[None, Some([-1.0, 1.0])])?.get(1), Some([-1.0, 1.0]));
    /// # Ok::<(), ArchError>(())
    /// ```
    pub fn new(ranges: &[Option<[f32; 2]>]) -> Result<Self, ArchError> {
        if ranges.len() > CAP {
            return Err(ArchError::BadLimits {
                what: "more joints than the core holds",
                joint: ranges.len(),
            });
        }
        let mut out = Self::NONE;
        for (joint, r) in ranges.iter().enumerate() {
            if let Some([lo, hi]) = *r {
                interval(lo, hi, joint)?;
                out.mask |= 1 << joint;
                out.lo[joint] = lo;
                out.hi[joint] = hi;
            }
        }
        Ok(out)
    }

    /// The interval of joint `joint`, `None` for a periodic joint (or one past the capacity).
    pub fn get(&self, joint: usize) -> Option<[f32; 2]> {
        if joint < CAP && self.mask & (1 << joint) != 0 {
            Some([self.lo[joint], self.hi[joint]])
        } else {
            None
        }
    }

    /// Whether joint `joint` is limited.
    pub fn is_limited(&self, joint: usize) -> bool {
        self.get(joint).is_some()
    }

    /// Whether every joint is periodic.
    pub const fn is_none(&self) -> bool {
        self.mask == 0
    }

    /// The bit mask of limited joints (bit `j` for joint `j`).
    pub const fn mask(&self) -> u16 {
        self.mask
    }

    /// The index one past the last limited joint (0 when none is): an arch of `joints` joints
    /// can hold these limits when this is at most `joints`.
    pub const fn span(&self) -> u32 {
        16 - self.mask.leading_zeros()
    }

    /// Checks the intervals again (a [`Limits`] built by [`new`](Self::new) always passes; one
    /// assembled by a decoder is checked here) and that no limited joint is at or past `joints`.
    pub fn validate(&self, joints: u32) -> Result<(), ArchError> {
        if self.span() > joints {
            return Err(ArchError::BadLimits {
                what: "a limit for a joint the arch does not have",
                joint: self.span() as usize - 1,
            });
        }
        for joint in 0..CAP {
            if let Some([lo, hi]) = self.get(joint) {
                interval(lo, hi, joint)?;
            }
        }
        Ok(())
    }

    /// Maps the sampler's end state to a configuration, in place: periodic joints wrapped into
    /// [-pi, pi), limited ones through `mid + half * tanh(y)` and then onto `[lo, hi]` (only the
    /// last rounding can reach past a bound, and by one ulp at most).
    pub fn finish(&self, x: &mut [f32]) {
        for (joint, a) in x.iter_mut().enumerate() {
            *a = match self.get(joint) {
                None => crate::angle::wrap(*a),
                Some([lo, hi]) => {
                    let (mid, half) = mid_half(lo, hi);
                    // `f32::clamp`'s result, without its panic path for `lo > hi` (the
                    // limits were validated when they were built).
                    let q = mid + half * libm::tanhf(*a);
                    if q < lo {
                        lo
                    } else if q > hi {
                        hi
                    } else {
                        q
                    }
                }
            };
        }
    }

    /// The inverse of [`finish`](Self::finish) for training data, in place: limited joints go to
    /// `atanh((q - mid) / half)` with `|u|` held below [`LATENT_EDGE`]; periodic joints are left
    /// as they are.
    pub fn to_latent(&self, q: &mut [f32]) {
        for (joint, a) in q.iter_mut().enumerate() {
            if let Some([lo, hi]) = self.get(joint) {
                let (mid, half) = mid_half(lo, hi);
                let u = ((*a - mid) / half).clamp(-LATENT_EDGE, LATENT_EDGE);
                *a = libm::atanhf(u);
            }
        }
    }

    /// Overwrites the features of limited joints in a periodic feature vector `out` (`sin` of
    /// each joint in `out[..d]`, `cos` in `out[d..2d]`) with `tanh(y)` and `y`, `d = x.len()`.
    /// A vector shorter than `2d` is left alone.
    pub fn write_features(&self, x: &[f32], out: &mut [f32]) {
        let d = x.len();
        if self.mask == 0 || out.len() < 2 * d {
            return;
        }
        let (first, second) = out.split_at_mut(d);
        for (joint, ((s, c), &y)) in first.iter_mut().zip(second).zip(x).enumerate() {
            if self.is_limited(joint) {
                *s = libm::tanhf(y);
                *c = y;
            }
        }
    }

    /// Whether angle `a` of joint `joint` is admissible: finite, and inside `[lo, hi]` (bounds
    /// included, the raw angle compared, no wrapping) when the joint is limited. NaN and the
    /// infinities are never admissible, on a periodic joint either: the one rule the spatial
    /// check, the firmware and the trainer share.
    ///
    /// ```
    /// use armflow_core::limits::Limits;
    /// let l = Limits::new(&[None, Some([0.0, 1.0])])?;
    /// assert!(l.admits(0, 10.0) && l.admits(1, 1.0) && !l.admits(1, 1.01));
    /// assert!(!l.admits(0, f32::NAN) && !l.admits(1, f32::NAN) && !l.admits(0, f32::INFINITY));
    /// # Ok::<(), armflow_core::ArchError>(())
    /// ```
    #[inline]
    pub fn admits(&self, joint: usize, a: f32) -> bool {
        match self.get(joint) {
            Some([lo, hi]) => a >= lo && a <= hi,
            None => a.is_finite(),
        }
    }

    /// The first joint of `q` whose angle [`admits`](Self::admits) refuses, `None` when every
    /// one is admissible.
    ///
    /// ```
    /// use armflow_core::limits::Limits;
    /// let l = Limits::new(&[Some([-1.0, 1.0]), None])?;
    /// assert_eq!(l.first_outside(&[0.5, 9.0]), None);
    /// assert_eq!(l.first_outside(&[0.5, f32::NAN]), Some(1));
    /// # Ok::<(), armflow_core::ArchError>(())
    /// ```
    pub fn first_outside(&self, q: &[f32]) -> Option<usize> {
        q.iter()
            .enumerate()
            .position(|(joint, &a)| !self.admits(joint, a))
    }

    /// Whether configuration `q` is inside every limit (bounds included) with every angle
    /// finite: [`first_outside`](Self::first_outside) finds nothing.
    ///
    /// ```
    /// use armflow_core::limits::Limits;
    /// let l = Limits::new(&[None, Some([0.0, 1.0])])?;
    /// assert!(l.contains(&[3.0, 0.5]) && !l.contains(&[3.0, 1.5]) && !l.contains(&[f32::NAN, 0.5]));
    /// # Ok::<(), armflow_core::ArchError>(())
    /// ```
    pub fn contains(&self, q: &[f32]) -> bool {
        self.first_outside(q).is_none()
    }

    /// A configuration uniform over the joint ranges, into `q`: a limited joint uniform in
    /// `[lo, hi]` (never outside, whatever the rounding), a periodic one in `[-pi, pi)` exactly
    /// as [`uniform_config`](crate::rng::uniform_config) draws it. One 32-bit draw per joint,
    /// in order, so with no limits this is `uniform_config`'s configuration.
    ///
    /// ```
    /// use armflow_core::{limits::Limits, rng::{Prng, SeedableRng}};
    /// let l = Limits::new(&[Some([0.5, 0.6]), None])?;
    /// let mut q = [0.0; 2];
    /// l.uniform(&mut Prng::seed_from_u64(1), &mut q);
    /// assert!((0.5..=0.6).contains(&q[0]) && (-3.1416..3.1416).contains(&q[1]));
    /// # Ok::<(), armflow_core::ArchError>(())
    /// ```
    pub fn uniform<R: Rng + ?Sized>(&self, rng: &mut R, q: &mut [f32]) {
        for (joint, a) in q.iter_mut().enumerate() {
            *a = match self.get(joint) {
                Some([lo, hi]) => crate::rng::uniform(rng, lo, hi).max(lo).min(hi),
                None => crate::angle::wrap(crate::rng::uniform(rng, -PI, PI)),
            };
        }
    }
}

/// Why an interval `[lo, hi]` cannot be a joint's limits ([`check_interval`]).
///
/// ```
/// use armflow_core::limits::{check_interval, IntervalError};
/// assert_eq!(check_interval(1.0, 0.5), Err(IntervalError::Order));
/// assert_eq!(IntervalError::Order.what(), "the lower bound is not below the upper");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum IntervalError {
    /// A bound is NaN or infinite.
    NotFinite,
    /// `lo >= hi`.
    Order,
    /// A bound is outside `[-MAX_LIMIT, MAX_LIMIT]`.
    Range,
}

impl IntervalError {
    /// What is wrong, as the decoder's message says it.
    pub const fn what(self) -> &'static str {
        match self {
            Self::NotFinite => "a bound is not finite",
            Self::Order => "the lower bound is not below the upper",
            Self::Range => "a bound is outside [-2 tau, 2 tau]",
        }
    }
}

/// The one rule every joint's limits follow, in a weight file, a scene and a scene file:
/// finite bounds, `lo < hi`, both within [`MAX_LIMIT`] of zero.
///
/// ```
/// use armflow_core::limits::{check_interval, IntervalError, MAX_LIMIT};
/// assert_eq!(check_interval(-MAX_LIMIT, MAX_LIMIT), Ok(()));
/// assert_eq!(check_interval(0.0, 13.0), Err(IntervalError::Range));
/// assert_eq!(check_interval(f32::NAN, 1.0), Err(IntervalError::NotFinite));
/// ```
pub fn check_interval(lo: f32, hi: f32) -> Result<(), IntervalError> {
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(IntervalError::NotFinite);
    }
    if lo >= hi {
        return Err(IntervalError::Order);
    }
    if lo < -MAX_LIMIT || hi > MAX_LIMIT {
        return Err(IntervalError::Range);
    }
    Ok(())
}

/// The centre and half-width of `[lo, hi]`.
fn mid_half(lo: f32, hi: f32) -> (f32, f32) {
    (0.5 * (lo + hi), 0.5 * (hi - lo))
}

/// [`check_interval`] for joint `joint`, as the weight format reports it.
fn interval(lo: f32, hi: f32, joint: usize) -> Result<(), ArchError> {
    check_interval(lo, hi).map_err(|e| ArchError::BadLimits {
        what: e.what(),
        joint,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finish_inverts_to_latent_and_never_leaves_the_interval() {
        let limits =
            Limits::new(&[Some([-3.0718, -0.0698]), None, Some([-0.0175, 3.7525])]).unwrap();
        for i in 0..=1000 {
            let u = -1.0 + 2.0 * i as f32 / 1000.0;
            // The interval's centre and half-width: -1.5708 and 1.501.
            let (mid, half) = mid_half(-3.0718, -0.0698);
            let q0 = mid + half * u;
            let q2 = 1.8675 + 1.885 * u;
            let mut q = [q0.clamp(-3.0718, -0.0698), 0.3, q2.clamp(-0.0175, 3.7525)];
            let orig = q;
            limits.to_latent(&mut q);
            assert!(q.iter().all(|v| v.is_finite()));
            limits.finish(&mut q);
            assert!(limits.contains(&q), "{q:?}");
            if u.abs() < 0.999 {
                assert!((q[0] - orig[0]).abs() < 1e-4, "{q:?} {orig:?}");
                assert!((q[2] - orig[2]).abs() < 1e-4, "{q:?} {orig:?}");
            }
            assert_eq!(q[1], 0.3);
        }
        for y in [-1e30f32, -50.0, -9.0, 9.0, 50.0, 1e30] {
            let mut x = [y, y, y];
            limits.finish(&mut x);
            assert!(limits.contains(&x), "{x:?}");
        }
    }

    #[test]
    fn refuses_bad_intervals() {
        let err = |r: [f32; 2]| Limits::new(&[None, Some(r)]).unwrap_err();
        for r in [
            [1.0, 1.0],
            [2.0, 1.0],
            [f32::NAN, 1.0],
            [0.0, 13.0],
            [-13.0, 0.0],
        ] {
            assert!(
                matches!(err(r), ArchError::BadLimits { joint: 1, .. }),
                "{r:?}"
            );
        }
        assert!(Limits::new(&[None; 9]).is_err());
        let l = Limits::new(&[None, None, Some([0.0, 1.0])]).unwrap();
        assert_eq!(l.span(), 3);
        assert!(l.validate(3).is_ok());
        assert!(l.validate(2).is_err());
        assert_eq!(Limits::NONE.span(), 0);
    }

    #[test]
    fn features_of_limited_joints_only() {
        let l = Limits::new(&[None, Some([0.0, 1.0])]).unwrap();
        let mut f = [1.0f32, 2.0, 3.0, 4.0];
        l.write_features(&[0.5, 0.25], &mut f);
        assert_eq!(f, [1.0, libm::tanhf(0.25), 3.0, 0.25]);
        let mut g = [1.0f32, 2.0, 3.0, 4.0];
        Limits::NONE.write_features(&[0.5, 0.25], &mut g);
        assert_eq!(g, [1.0, 2.0, 3.0, 4.0]);
    }
}
