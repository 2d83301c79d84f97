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
///
/// On 32-bit Arm (the Cortex-M cores, which have no vector unit) two rows at a time
/// ([`dot2`]) where the product is long, so each input is loaded once for both: the same sums
/// in the same order, so the same bits as a [`dot`] a row, which every other target runs
/// (on x86-64 `dot` vectorises and `dot2` does not: 0.89 against 1.37 us for 64 x 64 in one
/// run of `cargo bench -p armflow-core --bench sampler -- "dense 64x64"`; on the Cortex-M4F `dot2` saves
/// about a fifth of an `f32` screen's score). The firmware tests compare the image's samples
/// and screened configurations with the host's, so the two forms are checked against each
/// other on every run.
#[inline(always)]
pub fn dense(w: &[f32], b: &[f32], x: &[f32], out: &mut [f32]) {
    dense_into(w, b, x, out, |v| v);
}

/// [`dense`], then `act` of every output, applied before the output is stored: the same
/// bits as [`activate`] over `out` afterwards, but that in-place form compiles, on x86-64, to
/// a masked store of the zeros (`vmaskmovps`), slow on AMD cores.
///
/// ```
/// use armflow_core::Activation;
/// use armflow_core::model::dense;
/// let w = [1.0f32, 2.0, -3.0, -4.0]; // two rows of two
/// let mut out = [0.0f32; 2];
/// dense::dense_activated(&w, &[0.5, 0.5], &[1.0, 1.0], &mut out, Activation::Relu);
/// assert_eq!(out, [3.5, 0.0]);
/// ```
#[inline(always)]
pub fn dense_activated(w: &[f32], b: &[f32], x: &[f32], out: &mut [f32], act: Activation) {
    dense_into(w, b, x, out, |v| activate(act, v));
}

/// [`dense`] with each output `finish`ed before it is stored.
#[inline(always)]
fn dense_into(w: &[f32], b: &[f32], x: &[f32], out: &mut [f32], finish: impl Fn(f32) -> f32) {
    #[cfg(target_arch = "arm")]
    if !(2..=4).contains(&x.len()) {
        dense_pairs(w, b, x, out, finish);
        return;
    }
    let cols = x.len().max(1);
    for ((o, row), &bias) in out.iter_mut().zip(w.chunks_exact(cols)).zip(b) {
        *o = finish(dot(row, x) + bias);
    }
}

/// [`dense_into`] two rows a pass through [`dot2`] (the last row alone through [`dot`]).
#[cfg(target_arch = "arm")]
#[inline(always)]
fn dense_pairs(w: &[f32], b: &[f32], x: &[f32], out: &mut [f32], finish: impl Fn(f32) -> f32) {
    let cols = x.len().max(1);
    let mut rows = out.iter_mut().zip(w.chunks_exact(cols)).zip(b);
    while let Some(((o0, r0), &b0)) = rows.next() {
        match rows.next() {
            Some(((o1, r1), &b1)) => {
                let (d0, d1) = dot2(r0, r1, x);
                *o0 = finish(d0 + b0);
                *o1 = finish(d1 + b1);
            }
            None => *o0 = finish(dot(r0, x) + b0),
        }
    }
}

/// [`dot`]`(a, x)` and [`dot`]`(b, x)` at once, for the long products (any length but 2, 3
/// and 4, whose short forms `dot` keeps): each with its own eight partial sums, combined and
/// followed by the tail exactly as `dot` does, so the bits are `dot`'s.
///
/// ```
/// use armflow_core::model::dense::{dot, dot2};
/// let x: Vec<f32> = (0..19).map(|i| 0.1 * i as f32 - 0.7).collect();
/// let a: Vec<f32> = (0..19).map(|i| (i as f32 * 0.37).sin()).collect();
/// let b: Vec<f32> = (0..19).map(|i| (i as f32 * 0.91).cos()).collect();
/// let (da, db) = dot2(&a, &b, &x);
/// assert_eq!((da.to_bits(), db.to_bits()), (dot(&a, &x).to_bits(), dot(&b, &x).to_bits()));
/// ```
#[inline(always)]
pub fn dot2(a: &[f32], b: &[f32], x: &[f32]) -> (f32, f32) {
    let n = a.len().min(b.len()).min(x.len());
    if (2..=4).contains(&n) {
        return (dot(a, x), dot(b, x));
    }
    let (a, b, x) = (&a[..n], &b[..n], &x[..n]);
    let [mut a0, mut a1, mut a2, mut a3] = [0.0f32; 4];
    let [mut a4, mut a5, mut a6, mut a7] = [0.0f32; 4];
    let [mut b0, mut b1, mut b2, mut b3] = [0.0f32; 4];
    let [mut b4, mut b5, mut b6, mut b7] = [0.0f32; 4];
    let full = n - n % 8;
    for ((p, q), y) in a[..full]
        .chunks_exact(8)
        .zip(b[..full].chunks_exact(8))
        .zip(x[..full].chunks_exact(8))
    {
        a0 += p[0] * y[0];
        b0 += q[0] * y[0];
        a1 += p[1] * y[1];
        b1 += q[1] * y[1];
        a2 += p[2] * y[2];
        b2 += q[2] * y[2];
        a3 += p[3] * y[3];
        b3 += q[3] * y[3];
        a4 += p[4] * y[4];
        b4 += q[4] * y[4];
        a5 += p[5] * y[5];
        b5 += q[5] * y[5];
        a6 += p[6] * y[6];
        b6 += q[6] * y[6];
        a7 += p[7] * y[7];
        b7 += q[7] * y[7];
    }
    let (mut ra, mut rb) = (0.0f32, 0.0f32);
    ra += a0 + a4;
    rb += b0 + b4;
    ra += a1 + a5;
    rb += b1 + b5;
    ra += a2 + a6;
    rb += b2 + b6;
    ra += a3 + a7;
    rb += b3 + b7;
    for ((&p, &q), &y) in a[full..].iter().zip(&b[full..]).zip(&x[full..]) {
        ra += p * y;
        rb += q * y;
    }
    (ra, rb)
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
