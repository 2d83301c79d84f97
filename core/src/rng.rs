//! Random numbers for the sampler: a small seedable generator and the draws built on it.
//!
//! Every draw here is computed with the same `f32` operations on every target (libm is plain
//! software), so a seed gives the same bits on a host and on a microcontroller.

use crate::angle::TAU;
use core::f32::consts::PI;
use rand_core::Rng;

/// The generator the project ships: xoshiro128++, 32-bit state words, fast on Cortex-M.
///
/// # Example
/// ```
/// use armflow_core::rng::{Prng, SeedableRng};
/// use rand_core::Rng;
/// let mut a = Prng::seed_from_u64(7);
/// let mut b = Prng::seed_from_u64(7);
/// assert_eq!(a.next_u32(), b.next_u32());
/// ```
pub type Prng = rand_xoshiro::Xoshiro128PlusPlus;

pub use rand_core::SeedableRng;

/// A uniform draw from [0, 1) with 24 random bits (every value is a multiple of 2^-24).
pub fn uniform01<R: Rng + ?Sized>(rng: &mut R) -> f32 {
    (rng.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// A uniform draw from [lo, hi) (the upper end can be reached by rounding only when `hi - lo`
/// is large compared to `lo`).
pub fn uniform<R: Rng + ?Sized>(rng: &mut R, lo: f32, hi: f32) -> f32 {
    lo + (hi - lo) * uniform01(rng)
}

/// Two independent standard normal draws (Box-Muller on two 24-bit uniforms).
///
/// # Example
/// ```
/// use armflow_core::rng::{normal_pair, Prng, SeedableRng};
/// let (a, b) = normal_pair(&mut Prng::seed_from_u64(1));
/// assert!(a.is_finite() && b.is_finite());
/// ```
pub fn normal_pair<R: Rng + ?Sized>(rng: &mut R) -> (f32, f32) {
    // u1 in (0, 1], so the logarithm is finite.
    let u1 = ((rng.next_u32() >> 8) + 1) as f32 * (1.0 / 16_777_216.0);
    let u2 = uniform01(rng);
    let r = libm::sqrtf(-2.0 * libm::logf(u1));
    // One range reduction for both: `sincosf` gives `cosf`'s and `sinf`'s bits for every angle
    // drawn here (the test below tries all 2^24 of them), at about two thirds of their cost on a
    // Cortex-M4F, where their `f64` kernels run in software.
    let (sin, cos) = libm::sincosf(TAU * u2);
    (r * cos, r * sin)
}

/// Fills `out` with independent standard normal draws, two per Box-Muller transform (an odd
/// length discards the last draw's partner).
pub fn fill_normal<R: Rng + ?Sized>(rng: &mut R, out: &mut [f32]) {
    let mut chunks = out.chunks_exact_mut(2);
    for pair in &mut chunks {
        let (a, b) = normal_pair(rng);
        pair[0] = a;
        pair[1] = b;
    }
    if let [last] = chunks.into_remainder() {
        *last = normal_pair(rng).0;
    }
}

/// A configuration drawn uniformly from [-pi, pi)^N.
///
/// # Example
/// ```
/// use armflow_core::rng::{uniform_config, Prng, SeedableRng};
/// let q: [f32; 3] = uniform_config(&mut Prng::seed_from_u64(3));
/// assert!(q.iter().all(|a| (-core::f32::consts::PI..core::f32::consts::PI).contains(a)));
/// ```
pub fn uniform_config<R: Rng + ?Sized, const N: usize>(rng: &mut R) -> [f32; N] {
    let mut q = [0.0; N];
    for a in &mut q {
        *a = crate::angle::wrap(uniform(rng, -PI, PI));
    }
    q
}

#[cfg(test)]
mod tests {

    #[test]
    fn sincos_gives_the_separate_functions_bits_on_every_drawn_angle() {
        for i in 0u32..1 << 24 {
            let a = TAU * (i as f32 * (1.0 / 16_777_216.0));
            let (sin, cos) = libm::sincosf(a);
            assert_eq!(sin.to_bits(), libm::sinf(a).to_bits(), "{a}");
            assert_eq!(cos.to_bits(), libm::cosf(a).to_bits(), "{a}");
        }
    }

    use super::*;

    #[test]
    fn normals_have_unit_moments() {
        let mut rng = Prng::seed_from_u64(11);
        let mut buf = [0.0f32; 2];
        let (mut s, mut s2, n) = (0.0f64, 0.0f64, 200_000);
        for _ in 0..n / 2 {
            fill_normal(&mut rng, &mut buf);
            for &z in &buf {
                s += z as f64;
                s2 += (z * z) as f64;
            }
        }
        let mean = s / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "var {var}");
    }

    #[test]
    fn uniform_stays_in_range() {
        let mut rng = Prng::seed_from_u64(5);
        for _ in 0..100_000 {
            let u = uniform01(&mut rng);
            assert!((0.0..1.0).contains(&u));
        }
    }
}
