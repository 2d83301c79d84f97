//! The velocity field on a block of samples at once: every weight row is read once per block
//! and the innermost loops run across the block's lanes, so the compiler turns them into vector
//! instructions (SSE2 on a baseline x86-64 build, AVX-512 where a caller compiles them for it).
//!
//! Each lane computes exactly what [`VelocityField::velocity`](super::VelocityField::velocity)
//! computes for its sample, in the same order: nalgebra's dot product (eight partial sums,
//! combined as `(0 + (a0 + a4)) + (a1 + a5) ...`, then the tail; the special cases of length 2,
//! 3 and 4), the conditioned projection's fixed order, separate multiplies and adds (Rust never
//! fuses them). So a block gives the single-sample path's bits, lane for lane, whatever the
//! vector width it was compiled for.
//!
//! A block is stored channel-major, `[[f32; N]; K]`: `x[j][s]` is channel (or joint) `j` of
//! lane `s`. Stack use per evaluation is about `(F + 3C + 4D) x N x 4` bytes.

use super::{BlockScratch, ModelInner, Shape, Storage, dense::activate};
use crate::arch::{Activation, MAX_COND, Tensor};
use crate::error::InferenceError;

/// The block width the core's own batch entry points use: 8 lanes (two SSE registers per
/// channel on a baseline x86-64 build, one AVX register).
pub const LANES: usize = 8;

/// A block width `N`, passed by value to choose it: `Lanes::<16>` for AVX-512, [`Lanes::DEFAULT`]
/// otherwise. Results do not depend on it, only speed does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Lanes<const N: usize>;

impl Lanes<LANES> {
    /// The core's default block width, [`LANES`].
    pub const DEFAULT: Self = Self;
}

/// `(0..N).map(f)` as an array.
#[inline(always)]
fn lanes<const N: usize>(f: impl FnMut(usize) -> f32) -> [f32; N] {
    core::array::from_fn(f)
}

/// How a block multiplies and accumulates: `acc + w x`.
///
/// [`Exact`] (what every core entry point uses) rounds the product and then the sum, as the
/// single-sample path does, so a block gives its bits. A host may pass another, e.g. one fused
/// multiply-add (`w.mul_add(x, acc)`, one rounding) in code it compiles for FMA: the same sums in
/// the same order with fewer operations, and results that differ from the single-sample path
/// by rounding.
pub trait Accumulate: Copy {
    /// `acc + w x`.
    fn mul_add(self, acc: f32, w: f32, x: f32) -> f32;
}

/// The single-sample path's arithmetic: `acc + (w * x)`, two roundings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Exact;

impl Accumulate for Exact {
    #[inline(always)]
    fn mul_add(self, acc: f32, w: f32, x: f32) -> f32 {
        acc + w * x
    }
}

/// `y += a` on every lane.
#[inline(always)]
fn add_all<const N: usize>(y: &mut [f32; N], a: f32) {
    for v in y.iter_mut() {
        *v += a;
    }
}

/// `acc += w x` on every lane.
#[inline(always)]
fn mul_acc<const N: usize, A: Accumulate>(m: A, acc: &mut [f32; N], w: f32, x: &[f32; N]) {
    for (a, &v) in acc.iter_mut().zip(x) {
        *a = m.mul_add(*a, w, v);
    }
}

/// One output of `W x` for every lane: `row` against `x` (`x.len()` channels, `row` at least
/// as long), summed in the order of [`dense::dot`](super::dense::dot) for that length.
#[inline(always)]
fn dot_lanes<const N: usize, A: Accumulate>(m: A, row: &[f32], x: &[[f32; N]]) -> [f32; N] {
    let n = x.len().min(row.len());
    let (row, x) = (&row[..n], &x[..n]);
    match (row, x) {
        ([r0, r1], [x0, x1]) => lanes(|s| m.mul_add(r0 * x0[s], *r1, x1[s])),
        ([r0, r1, r2], [x0, x1, x2]) => lanes(|s| {
            let ab = m.mul_add(r0 * x0[s], *r1, x1[s]);
            m.mul_add(ab, *r2, x2[s])
        }),
        // (a + c) + (b + d), each product rounded (with `Exact`).
        ([r0, r1, r2, r3], [x0, x1, x2, x3]) => lanes(|s| {
            let ac = m.mul_add(r0 * x0[s], *r2, x2[s]);
            let bd = m.mul_add(r1 * x1[s], *r3, x3[s]);
            ac + bd
        }),
        _ => {
            // Eight named partial sums, each updated by a loop over the lanes only: the
            // compiler then vectorises across lanes (with a loop over the eight it may
            // vectorise across them instead, gathering every lane).
            let [mut a0, mut a1, mut a2, mut a3] = [[0.0f32; N]; 4];
            let [mut a4, mut a5, mut a6, mut a7] = [[0.0f32; N]; 4];
            let full = n - n % 8;
            for (w8, x8) in row[..full].chunks_exact(8).zip(x[..full].chunks_exact(8)) {
                mul_acc(m, &mut a0, w8[0], &x8[0]);
                mul_acc(m, &mut a1, w8[1], &x8[1]);
                mul_acc(m, &mut a2, w8[2], &x8[2]);
                mul_acc(m, &mut a3, w8[3], &x8[3]);
                mul_acc(m, &mut a4, w8[4], &x8[4]);
                mul_acc(m, &mut a5, w8[5], &x8[5]);
                mul_acc(m, &mut a6, w8[6], &x8[6]);
                mul_acc(m, &mut a7, w8[7], &x8[7]);
            }
            let acc = [a0, a1, a2, a3, a4, a5, a6, a7];
            let mut res = [0.0f32; N];
            for (s, r) in res.iter_mut().enumerate() {
                *r += acc[0][s] + acc[4][s];
                *r += acc[1][s] + acc[5][s];
                *r += acc[2][s] + acc[6][s];
                *r += acc[3][s] + acc[7][s];
            }
            // The last `n % 8` products, in order, in one of seven runs of fixed length. This
            // form is measured, not arbitrary (x86-64, `bench batch`): a loop with a run-time
            // count here made the compiler pack the main loop's first partial sum across lanes
            // with shuffles (a run-time shape's batches took 1.6x as long), and so did runs
            // with the sum passed by value, inlined or out of line, and an early return for
            // rows without a tail. Here the runs stay calls and `res` stays in memory, and the
            // main loop keeps one vector per partial sum. `core/tests/batch.rs` checks every
            // tail length's bits.
            let tail = |res: &mut [f32; N], k: usize| {
                if let (Some(&w), Some(xk)) = (row.get(full + k), x.get(full + k)) {
                    mul_acc(m, res, w, xk);
                }
            };
            match n % 8 {
                0 => {}
                1 => tail(&mut res, 0),
                2 => (0..2).for_each(|k| tail(&mut res, k)),
                3 => (0..3).for_each(|k| tail(&mut res, k)),
                4 => (0..4).for_each(|k| tail(&mut res, k)),
                5 => (0..5).for_each(|k| tail(&mut res, k)),
                6 => (0..6).for_each(|k| tail(&mut res, k)),
                _ => (0..7).for_each(|k| tail(&mut res, k)),
            }
            res
        }
    }
}

/// `W x + b` for every lane, `W` row-major (`out.len()` rows of `x.len()`), as
/// [`dense::dense`](super::dense::dense) does it, then `act` of every value where given.
///
/// The activation is applied before the row is stored: applied in place afterwards, a rectifier
/// became a masked store of the zeros (`vmaskmovps`), which took a sixth of a batch's time
/// on an AMD core.
#[inline(always)]
fn dense_lanes<const N: usize, A: Accumulate>(
    m: A,
    w: &[f32],
    b: &[f32],
    x: &[[f32; N]],
    out: &mut [[f32; N]],
    act: Option<Activation>,
) {
    let cols = x.len().max(1);
    for ((y, row), &bias) in out.iter_mut().zip(w.chunks_exact(cols)).zip(b) {
        let mut d = dot_lanes::<N, A>(m, row, x);
        add_all(&mut d, bias);
        if let Some(act) = act {
            d = lanes(|s| activate(act, d[s]));
        }
        *y = d;
    }
}

impl<S, const D: usize, Z: Shape> ModelInner<S, D, Z>
where
    S: AsRef<[f32]>,
{
    /// The velocity of `N` samples at time `t`: lane `s` of the result is, bit for bit, what
    /// [`velocity`](super::VelocityField::velocity) gives for lane `s` of `x` (`x[j][s]` is joint
    /// `j` of sample `s`).
    ///
    /// `code` carries each lane's mixture component, as [`Sampler`](crate::Sampler) passes it:
    /// with `Some(ks)` lane `s` is conditioned on `[one-hot(ks[s]), cond]` (the code is `K` wide,
    /// `K` the table's size; an index past it sets no bit), with `None` on `cond` alone. Errors
    /// are the single-sample path's, for the first lane that has one (they do not say which).
    ///
    /// Each call builds its own buffers; on a [`Dyn`](super::Dyn) shape those are large, so a
    /// loop over many evaluations is better served by
    /// [`Sampler::integrate_batch`](crate::Sampler::integrate_batch), which keeps one set.
    ///
    /// # Example
    /// ```
    /// # use armflow_core::{Activation, Arch, Features, Model, Solver, TimeConditioning,
    /// #     VelocityField, Limits};
    /// let arch = Arch { joints: 2, cond: 0, components: 0, features: Features::Periodic,
    ///     channels: 8, blocks: 1, activation: Activation::Relu, residual: false,
    ///     time: TimeConditioning::Embedding { dim: 4, scale: 10_000.0 },
    ///     solver: Solver::Euler, steps: 4, limits: Limits::NONE, goal: None };
    /// let params: Vec<f32> = (0..170).map(|i| (i as f32 * 0.37).sin() * 0.3).collect();
    /// let model: Model<_, 2, 4, 8, 4, 1> = Model::new(arch, params)?;
    /// let x = [[0.5, -1.0, 2.0, 0.0], [-0.5, 0.25, 1.0, 3.0]];
    /// let v = model.velocity_lanes(&x, None, &[], 0.25)?;
    /// for s in 0..4 {
    ///     let one = model.velocity(&[x[0][s], x[1][s]].into(), &[], 0.25)?;
    ///     assert_eq!([v[0][s], v[1][s]], [one[0], one[1]]);
    /// }
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    #[inline(always)]
    pub fn velocity_lanes<const N: usize>(
        &self,
        x: &[[f32; N]; D],
        code: Option<&[usize; N]>,
        cond: &[f32],
        t: f32,
    ) -> Result<[[f32; N]; D], InferenceError> {
        let mut lanes = Z::Lanes::<N>::empty();
        let columns = self.code_columns(code, &mut lanes);
        let mut storage = Z::Scratch::<[f32; N]>::empty();
        self.velocity_coded(Exact, x, (code, columns), cond, t, &mut storage)
    }

    /// The input weight of each lane's own code bit, `columns[o][s] = W_in[o][w + ks[s]]` (`w`
    /// the feature width), gathered into `storage` when there is a code and every lane's index
    /// is inside the table: what the one-hot code adds to each output, gathered once per block
    /// rather than once per evaluation. `None` without a table or with an index past it (those
    /// lanes take the general path).
    #[inline(always)]
    pub(crate) fn code_columns<'a, const N: usize>(
        &self,
        code: Option<&[usize; N]>,
        storage: &'a mut Z::Lanes<N>,
    ) -> Option<&'a [[f32; N]]> {
        let table = self.arch.components as usize;
        let ks = code.filter(|ks| table > 0 && ks.iter().all(|&k| k < table))?;
        let width = self.arch.features.width(self.arch.joints) as usize;
        let weights = self.tensor(Tensor::InWeight);
        let f = self.shape.input().max(1);
        let columns = self.shape.hidden_lanes(storage);
        for (col, row) in columns.iter_mut().zip(weights.chunks_exact(f)) {
            for (c, &k) in col.iter_mut().zip(ks) {
                *c = row.get(width + k).copied().unwrap_or(0.0);
            }
        }
        Some(columns)
    }

    /// [`velocity_lanes`](Self::velocity_lanes) with the code's columns gathered already
    /// (`columns` from [`code_columns`](Self::code_columns) of `code`, or `None`), in the
    /// caller's `storage` (one for a whole batch: a [`Dyn`](super::Dyn) shape's buffers have
    /// the format's largest capacities, and only their lengths are zeroed for each call).
    #[inline(always)]
    pub(crate) fn velocity_coded<const N: usize, A: Accumulate>(
        &self,
        m: A,
        x: &[[f32; N]; D],
        (code, columns): (Option<&[usize; N]>, Option<&[[f32; N]]>),
        cond: &[f32],
        t: f32,
        storage: &mut Z::Scratch<[f32; N]>,
    ) -> Result<[[f32; N]; D], InferenceError> {
        let table = match code {
            Some(_) => self.arch.components as usize,
            None => 0,
        };
        let width = table + cond.len();
        // `Sampler::integrate_start` builds the code on the stack, refusing what does not fit.
        if code.is_some() && width > MAX_COND as usize {
            return Err(InferenceError::CondLength {
                expected: MAX_COND as usize,
                found: width,
            });
        }
        let want = self.arch.cond as usize;
        if width != want {
            return Err(InferenceError::CondLength {
                expected: want,
                found: width,
            });
        }
        if !t.is_finite() || x.iter().flatten().chain(cond).any(|v| !v.is_finite()) {
            return Err(InferenceError::NonFinite);
        }
        let BlockScratch {
            input,
            h,
            z,
            time,
            embedding,
        } = self.shape.scratch(storage);
        self.time_term_into(t, time, embedding)?;
        // Two blocks used in turn, swapped by reference: a layer without a residual writes the
        // other one and no block is copied.
        let (mut h, mut z) = (h, z);
        let code = code.filter(|_| table > 0);
        let columns = columns.filter(|_| code.is_some());
        self.input_lanes(m, x, (code, columns), cond, width, input, h);
        for (hc, &a) in h.iter_mut().zip(time.iter()) {
            add_all(hc, a);
        }
        let (weights, biases) = (
            self.tensor(Tensor::BlockWeights),
            self.tensor(Tensor::BlockBiases),
        );
        let act = self.arch.activation;
        let c = self.shape.channels();
        for l in 0..self.shape.blocks() {
            let w = weights.get(l * c * c..).unwrap_or(&[]);
            let b = biases.get(l * c..).unwrap_or(&[]);
            dense_lanes::<N, A>(m, w, b, h, z, Some(act));
            if self.arch.residual {
                for (a, &b) in h.as_flattened_mut().iter_mut().zip(z.as_flattened()) {
                    *a += b;
                }
            } else {
                core::mem::swap(&mut h, &mut z);
            }
        }
        let mut v = [[0.0f32; N]; D];
        dense_lanes::<N, A>(
            m,
            self.tensor(Tensor::OutWeight),
            self.tensor(Tensor::OutBias),
            h,
            &mut v,
            None,
        );
        if v.iter().flatten().all(|a| a.is_finite()) {
            Ok(v)
        } else {
            Err(InferenceError::NonFinite)
        }
    }

    /// The input projection of every lane into `h`: `dense` of the features (written into
    /// `feat`) without a conditioning input, the conditioned projection's order (features,
    /// non-zero inputs, bias) with one. `code` is each lane's component and the gathered
    /// columns of its bit; `width` is the whole conditioning width (code and `cond`).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)] // one per input of the fused projection; a struct would only rename them
    fn input_lanes<const N: usize, A: Accumulate>(
        &self,
        m: A,
        x: &[[f32; N]; D],
        (code, columns): (Option<&[usize; N]>, Option<&[[f32; N]]>),
        cond: &[f32],
        width: usize,
        feat: &mut [[f32; N]],
        h: &mut [[f32; N]],
    ) {
        let mut used = 0;
        // One lane's features, then spread across the lanes: at most `MAX_INPUT` of them.
        let mut fs = [0.0f32; super::MAX_INPUT];
        for s in 0..N {
            let xs: [f32; D] = core::array::from_fn(|j| x[j][s]);
            used = self.arch.write_features(&xs, &mut fs);
            for (fc, &v) in feat.iter_mut().zip(&fs[..used]) {
                fc[s] = v;
            }
        }
        let weights = self.tensor(Tensor::InWeight);
        let biases = self.tensor(Tensor::InBias);
        if width == 0 {
            dense_lanes::<N, A>(m, weights, biases, feat, h, None);
            return;
        }
        let table = code.map_or(0, |_| self.arch.components as usize);
        let f = self.shape.input().max(1);
        let feat = feat.get(..used).unwrap_or(&[]);
        for (o, ((out, row), &b)) in h
            .iter_mut()
            .zip(weights.chunks_exact(f))
            .zip(biases)
            .enumerate()
        {
            let (wf, wc) = row.split_at_checked(used).unwrap_or((row, &[]));
            let mut acc = [0.0f32; N];
            for (&w, fc) in wf.iter().zip(feat) {
                mul_acc(m, &mut acc, w, fc);
            }
            if let Some(col) = columns.and_then(|c| c.get(o)) {
                // Every lane's bit is inside the table: its weight times 1, gathered already.
                for (a, &w) in acc.iter_mut().zip(col) {
                    *a += w * 1.0;
                }
            } else if let Some(ks) = code {
                // The one-hot code: only lane s's own bit is non-zero (an index past the table sets
                // none).
                for (a, &k) in acc.iter_mut().zip(ks) {
                    if k < table
                        && let Some(&w) = wc.get(k)
                    {
                        *a += w * 1.0;
                    }
                }
            }
            for (&w, &c) in wc.iter().skip(table).zip(cond) {
                if c != 0.0 {
                    for a in acc.iter_mut() {
                        *a = m.mul_add(*a, w, c);
                    }
                }
            }
            for (o, &a) in out.iter_mut().zip(&acc) {
                *o = a + b;
            }
        }
    }
}
