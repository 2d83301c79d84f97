//! The network's `f32` arithmetic on slices: dot products, dense layers, the conditioned input
//! projection and the activations, for one sample. Every model shape runs these, so a fixed-size
//! model and a run-time-shaped one give the same bits.
//!
//! The order of every sum is fixed here, not by the target or the shape type: a dot product of
//! length 2, 3 or 4 is summed as nalgebra sums a vector of that fixed length (`a + b`,
//! `(a + b) + c`, `(a + c) + (b + d)`), any other length with eight partial sums combined as
//! `(0 + (a0 + a4)) + (a1 + a5) ...` and then the tail one by one, nalgebra's order for longer
//! vectors. That is what the core computed through nalgebra's products before it held shapes at
//! run time, so no weight file's samples changed; eight partial sums also let the compiler
//! vectorise a long product (5.7x a one-accumulator loop on x86-64, `cargo bench -p
//! armflow-core`, group `dense 64x64`).
//!
//! # Example
//! ```
//! use armflow_core::model::dense;
//! let w = [1.0f32, 2.0, 3.0, 4.0, 5.0, 6.0]; // two rows of three
//! let mut out = [0.0f32; 2];
//! dense::dense(&w, &[0.5, -0.5], &[1.0, 1.0, 1.0], &mut out);
//! assert_eq!(out, [6.5, 14.5]);
//! ```

use crate::arch::Activation;

/// `sum_i a_i b_i` over the shorter of the two, in the order the module documents.
///
/// ```
/// use armflow_core::model::dense::dot;
/// assert_eq!(dot(&[1.0, 2.0, 3.0, 4.0], &[1.0, 1.0, 1.0, 1.0]), 10.0);
/// ```
#[inline(always)]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    match (a, b) {
        ([a0, a1], [b0, b1]) => a0 * b0 + a1 * b1,
        ([a0, a1, a2], [b0, b1, b2]) => a0 * b0 + a1 * b1 + a2 * b2,
        ([a0, a1, a2, a3], [b0, b1, b2, b3]) => (a0 * b0 + a2 * b2) + (a1 * b1 + a3 * b3),
        _ => {
            // Eight named partial sums (not an array): registers, however far the compiler
            // unrolls, on every target.
            let [mut a0, mut a1, mut a2, mut a3] = [0.0f32; 4];
            let [mut a4, mut a5, mut a6, mut a7] = [0.0f32; 4];
            let full = n - n % 8;
            for (x, y) in a[..full].chunks_exact(8).zip(b[..full].chunks_exact(8)) {
                a0 += x[0] * y[0];
                a1 += x[1] * y[1];
                a2 += x[2] * y[2];
                a3 += x[3] * y[3];
                a4 += x[4] * y[4];
                a5 += x[5] * y[5];
                a6 += x[6] * y[6];
                a7 += x[7] * y[7];
            }
            let mut res = 0.0f32;
            res += a0 + a4;
            res += a1 + a5;
            res += a2 + a6;
            res += a3 + a7;
            for (&x, &y) in a[full..].iter().zip(&b[full..]) {
                res += x * y;
            }
            res
        }
    }
}

/// `out = W x + b` for `W` row-major with `x.len()` columns and (at least) `out.len()` rows:
/// each output one [`dot`] of its row, then its bias.
#[inline(always)]
pub fn dense(w: &[f32], b: &[f32], x: &[f32], out: &mut [f32]) {
    let cols = x.len().max(1);
    for ((o, row), &bias) in out.iter_mut().zip(w.chunks_exact(cols)).zip(b) {
        *o = dot(row, x) + bias;
    }
}

/// The input projection of a model with conditioning inputs: `out = W [f, c] + b` for `W`
/// row-major with `f.len() + cond_width` columns, each output summed in one fixed order, the
/// features `f` first, then the conditioning inputs `cond` that are not exactly zero (so a
/// component's one-hot code costs one multiply-accumulate per channel, not `K`), then the bias.
#[inline(always)]
pub fn conditioned(
    w: &[f32],
    b: &[f32],
    f: &[f32],
    cond: &[f32],
    cond_width: usize,
    out: &mut [f32],
) {
    let cols = (f.len() + cond_width).max(1);
    for ((o, row), &bias) in out.iter_mut().zip(w.chunks_exact(cols)).zip(b) {
        let (wf, wc) = row.split_at(f.len().min(row.len()));
        let mut acc = 0.0f32;
        for (&w, &v) in wf.iter().zip(f) {
            acc += w * v;
        }
        for (&w, &c) in wc.iter().zip(cond) {
            if c != 0.0 {
                acc += w * c;
            }
        }
        *o = acc + bias;
    }
}

/// One value through the activation.
#[inline(always)]
pub fn activate(act: Activation, v: f32) -> f32 {
    match act {
        Activation::Relu => {
            if v < 0.0 {
                0.0
            } else {
                v
            }
        }
        Activation::Silu => v / (1.0 + libm::expf(-v)),
        Activation::SiluFast => v / (1.0 + fast_exp(-v)),
    }
}

#[cfg(feature = "fast-activations")]
#[inline(always)]
fn fast_exp(x: f32) -> f32 {
    micromath::F32Ext::exp(x)
}

// Without the feature a file naming `SiluFast` is refused at decode, so this is never reached
// with such a model; fall back to the exact function rather than panic.
#[cfg(not(feature = "fast-activations"))]
#[inline(always)]
fn fast_exp(x: f32) -> f32 {
    libm::expf(x)
}
