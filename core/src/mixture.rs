//! The component table: a mixture of Gaussians the sampler starts from, one per piece of free
//! space, and the draw of a component and its shifted noise.
//!
//! A model with a table is trained so that noise from component `k`, `mu_k + sigma_k z` with
//! `z ~ N(0, I)`, flows into the `k`-th piece of the free space when the network is told `k`
//! through its conditioning input (a one-hot code in the first `K` inputs). The sampler draws `k`
//! with probability `w_k`, the piece's share of the free space, so the samples keep the right
//! proportions between pieces and no flow has to tear its mass apart across an obstacle.

use crate::error::ArchError;
use core::f32::consts::PI;
use core::ops::Not;
use rand_core::Rng;

/// Largest distance of the summed weights from 1 that a table may show.
pub const WEIGHT_SUM_TOLERANCE: f32 = 1e-5;

/// A checked view of a component table: `K` weights, `K x D` centres and `K x D` scales.
///
/// # Example
/// ```
/// use armflow_core::{mixture::Components, rng::{Prng, SeedableRng}};
/// let table = Components::new(2, &[0.25, 0.75], &[0.0, 0.0, 2.0, -1.0], &[1.0, 1.0, 0.1, 0.1])?;
/// let mut rng = Prng::seed_from_u64(3);
/// let k = table.draw(&mut rng);
/// let x0: [f32; 2] = table.start(k, &mut rng);
/// assert!(k < 2 && x0.iter().all(|v| v.is_finite()));
/// # Ok::<(), armflow_core::ArchError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Components<'a> {
    joints: usize,
    weights: &'a [f32],
    means: &'a [f32],
    scales: &'a [f32],
}

impl<'a> Components<'a> {
    /// A view of a table for `joints` joints, after checking it: at least one component, the
    /// lengths `K`, `K x D`, `K x D`, every number finite, weights non-negative and summing to 1
    /// within [`WEIGHT_SUM_TOLERANCE`] (in `f32`, first to last), scales positive, centres in
    /// `[-pi, pi]`.
    pub fn new(
        joints: usize,
        weights: &'a [f32],
        means: &'a [f32],
        scales: &'a [f32],
    ) -> Result<Self, ArchError> {
        let bad = |what, index| Err(ArchError::BadComponents { what, index });
        let k = weights.len();
        if k == 0 {
            return bad("the table has no components", 0);
        }
        if means.len() != k * joints || scales.len() != k * joints {
            return bad("centres and scales need K x D values", 0);
        }
        check_values(joints, k, |i| weights[i], |i| means[i], |i| scales[i])?;
        Ok(Self {
            joints,
            weights,
            means,
            scales,
        })
    }

    /// A view of a table that [`new`](Self::new) has already accepted (a model checks its
    /// table once, when it is built), without checking it again on every sample.
    pub(crate) const fn checked(
        joints: usize,
        weights: &'a [f32],
        means: &'a [f32],
        scales: &'a [f32],
    ) -> Self {
        Self {
            joints,
            weights,
            means,
            scales,
        }
    }

    /// Number of components `K`.
    pub const fn len(&self) -> usize {
        self.weights.len()
    }

    /// Always `false`: a checked table has at least one component.
    pub const fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// The weights `w_k`.
    pub const fn weights(&self) -> &'a [f32] {
        self.weights
    }

    /// The centre `mu_k` of component `k` (`D` angles), empty for `k >= K`.
    pub fn mean(&self, k: usize) -> &'a [f32] {
        self.means
            .get(k * self.joints..(k + 1) * self.joints)
            .unwrap_or(&[])
    }

    /// The scale `sigma_k` of component `k` (`D` values), empty for `k >= K`.
    pub fn scale(&self, k: usize) -> &'a [f32] {
        self.scales
            .get(k * self.joints..(k + 1) * self.joints)
            .unwrap_or(&[])
    }

    /// Draws a component index with probability `w_k`, from one 24-bit uniform of `rng`: the
    /// first `k` whose running sum of weights (in `f32`, first to last) exceeds the draw, or the
    /// last component of positive weight when rounding leaves the sum just under the draw.
    pub fn draw<R: Rng + ?Sized>(&self, rng: &mut R) -> usize {
        let u = crate::rng::uniform01(rng);
        let mut acc = 0.0f32;
        let mut last = 0;
        for (k, &w) in self.weights.iter().enumerate() {
            if w > 0.0 {
                last = k;
            }
            acc += w;
            if u < acc {
                return k;
            }
        }
        last
    }

    /// The starting point of a sample from component `k`: `mu_k + sigma_k z` with `D` standard
    /// normals `z` drawn from `rng` as [`crate::Sampler::noise`] draws them. A `k` out of range
    /// gives plain noise (it cannot come from [`draw`](Self::draw)).
    pub fn start<R: Rng + ?Sized, const D: usize>(&self, k: usize, rng: &mut R) -> [f32; D] {
        let mut x = [0.0; D];
        crate::rng::fill_normal(rng, &mut x);
        for ((v, &m), &s) in x.iter_mut().zip(self.mean(k)).zip(self.scale(k)) {
            *v = m + s * *v;
        }
        x
    }
}

/// The value checks of [`Components::new`], in its order and with its errors, over `k`
/// components of `joints` values each read through accessors: the quantised decoder runs them
/// on a file's bytes in place, with no copy of the table on the stack.
pub(crate) fn check_values(
    joints: usize,
    k: usize,
    weight: impl Fn(usize) -> f32,
    mean: impl Fn(usize) -> f32,
    scale: impl Fn(usize) -> f32,
) -> Result<(), ArchError> {
    let bad = |what, index| Err(ArchError::BadComponents { what, index });
    let mut sum = 0.0f32;
    for i in 0..k {
        let w = weight(i);
        if !(w.is_finite() && w >= 0.0) {
            return bad("a weight is negative or not finite", i);
        }
        sum += w;
    }
    // Written so that a NaN sum (impossible after the checks above) is refused too.
    if ((sum - 1.0).abs() <= WEIGHT_SUM_TOLERANCE).not() {
        return bad("the weights do not sum to 1 within 1e-5", 0);
    }
    for i in 0..k * joints {
        let m = mean(i);
        if !(m.is_finite() && (-PI..=PI).contains(&m)) {
            return bad("a centre is outside [-pi, pi]", i / joints.max(1));
        }
    }
    for i in 0..k * joints {
        let s = scale(i);
        if !(s.is_finite() && s > 0.0) {
            return bad("a scale is not positive and finite", i / joints.max(1));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::DecodeError;
    use crate::rng::{Prng, SeedableRng};

    #[test]
    fn draws_follow_the_weights() {
        let t = Components::new(1, &[0.2, 0.0, 0.8], &[0.0, 1.0, 2.0], &[1.0; 3]).unwrap();
        let mut rng = Prng::seed_from_u64(5);
        let mut counts = [0usize; 3];
        for _ in 0..100_000 {
            counts[t.draw(&mut rng)] += 1;
        }
        assert_eq!(counts[1], 0, "a zero-weight component is never drawn");
        assert!((counts[0] as f64 / 1e5 - 0.2).abs() < 0.01, "{counts:?}");
    }

    #[test]
    fn bad_tables_are_typed_errors() {
        let code = |r: Result<Components<'_>, ArchError>| DecodeError::from(r.unwrap_err()).code();
        assert_eq!(code(Components::new(1, &[], &[], &[])), 11);
        assert_eq!(
            code(Components::new(1, &[0.5, 0.49], &[0.0; 2], &[1.0; 2])),
            11
        );
        assert_eq!(
            code(Components::new(1, &[1.5, -0.5], &[0.0; 2], &[1.0; 2])),
            11
        );
        assert_eq!(code(Components::new(1, &[1.0], &[4.0], &[1.0])), 11);
        assert_eq!(code(Components::new(1, &[1.0], &[0.0], &[0.0])), 11);
        assert_eq!(code(Components::new(2, &[1.0], &[0.0], &[1.0])), 11);
        assert!(Components::new(1, &[0.5, 0.500_001], &[0.0; 2], &[1.0; 2]).is_ok());
    }
}
