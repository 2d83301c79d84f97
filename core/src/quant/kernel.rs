//! The integer arithmetic of the quantised model: the matrix-vector product, requantisation and
//! the layout of activations that lets a Cortex-M4's DSP instructions read them.
//!
//! Every operation is exact integer arithmetic with `i32` accumulators, so the order of the
//! additions cannot change a result: the portable kernel here, the optional DSP kernel of the
//! `armflow-dsp` crate (feature `dsp`) and any other give the same bits on every target. The
//! decoder bounds weights, activations, biases and widths so that no sum leaves `i32` (see
//! [`MAX_WIDTH`] and [`MAX_TABLE`]); the kernels still wrap rather than panic.
//!
//! ## Activation layout
//!
//! Activations are `i16` in a buffer aligned to 4 bytes, and within each complete group of four
//! the middle two are swapped: inputs `x0 x1 x2 x3` are stored `x0 x2 x1 x3` (see [`slot`]). A
//! Cortex-M4's `SXTB16` splits a word of four `i8` weights into the pairs `(w0, w2)` and
//! `(w1, w3)`; with this layout the activation words are exactly `(x0, x2)` and `(x1, x3)`, so
//! one `SMLAD` does two multiply-accumulates with no shuffling. Weights stay in the file's
//! plain row-major order.
//!
//! # Example
//! ```
//! use armflow_core::quant::kernel::{self, Activations};
//! let w: [u8; 8] = [1, 2, 3, 4, 0xff, 0, 0, 2]; // rows [1 2 3 4] and [-1 0 0 2]
//! let x = Activations::<4>::from_natural(&[10, 20, 30, 40]);
//! let mut acc = [0i32; 2];
//! kernel::matvec(&w, &x, &mut acc);
//! assert_eq!(acc, [300, 70]);
//! assert_eq!(kernel::requantize(1 << 20, 1 << 12, 0, 255), 1);
//! ```

/// Widest layer input or output the quantised model accepts: with `i8` weights and `i16`
/// activations a dot product of this many terms stays below `2^30` in magnitude.
pub const MAX_WIDTH: usize = 256;

/// Largest magnitude of a bias or table entry (accumulator units): with a dot product below
/// `2^30`, a bias, a time row and a component column together stay inside `i32`.
pub const MAX_TABLE: i32 = 1 << 28;

/// Where input `j` of `n` sits in the kernel layout: complete groups of four are stored
/// `x0 x2 x1 x3`; a last group of fewer than four is stored as it is.
///
/// ```
/// use armflow_core::quant::kernel::slot;
/// assert_eq!((0..6).map(|j| slot(j, 6)).collect::<Vec<_>>(), [0, 2, 1, 3, 4, 5]);
/// ```
pub const fn slot(j: usize, n: usize) -> usize {
    let group = j & !3;
    if group + 4 <= n {
        group + [0, 2, 1, 3][j & 3]
    } else {
        j
    }
}

/// `N` activations in the kernel layout (see [`slot`]), aligned to 4 bytes so that word loads
/// of pairs are aligned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(4))]
pub struct Activations<const N: usize>(pub [i16; N]);

impl<const N: usize> Activations<N> {
    /// All zero.
    pub const ZERO: Self = Self([0; N]);

    /// The activations `x`, given in natural order, in the kernel layout.
    pub fn from_natural(x: &[i16; N]) -> Self {
        let mut out = Self::ZERO;
        for (j, &v) in x.iter().enumerate() {
            out.set(j, v);
        }
        out
    }

    /// Sets input `j` (natural index).
    #[inline(always)]
    pub fn set(&mut self, j: usize, v: i16) {
        self.0[slot(j, N)] = v;
    }

    /// Input `j` (natural index).
    #[inline(always)]
    pub fn get(&self, j: usize) -> i16 {
        self.0[slot(j, N)]
    }
}

/// `acc[r] += sum_j w[r][j] * x[j]` for the `O x I` row-major `i8` matrix `w` (as bytes; at
/// least `O * I` of them) and activations `x` in the kernel layout, with wrapping `i32`
/// arithmetic.
///
/// With the `dsp` feature on a target with the Arm DSP extension this runs `armflow-dsp`'s
/// `SXTB16`/`SMLAD` kernel, everywhere else [`matvec_portable`]; both give the same bits.
#[inline]
pub fn matvec<const I: usize, const O: usize>(w: &[u8], x: &Activations<I>, acc: &mut [i32; O]) {
    #[cfg(feature = "dsp")]
    armflow_dsp::matvec(w, &x.0, acc);
    #[cfg(not(feature = "dsp"))]
    matvec_portable(w, x, acc);
}

/// The portable kernel behind [`matvec`]: plain Rust, the reference every other kernel is
/// tested against.
pub fn matvec_portable<const I: usize, const O: usize>(
    w: &[u8],
    x: &Activations<I>,
    acc: &mut [i32; O],
) {
    let full = I & !3;
    let (xs, tail) = x.0.split_at(full);
    for (a, row) in acc.iter_mut().zip(w.chunks_exact(I)) {
        let (wg, wt) = row.split_at(full);
        let mut s = *a;
        // A group's weights w0 w1 w2 w3 meet the stored x0 x2 x1 x3.
        for (wq, xq) in wg.chunks_exact(4).zip(xs.chunks_exact(4)) {
            let p = (wq[0] as i8 as i32) * xq[0] as i32
                + (wq[1] as i8 as i32) * xq[2] as i32
                + (wq[2] as i8 as i32) * xq[1] as i32
                + (wq[3] as i8 as i32) * xq[3] as i32;
            s = s.wrapping_add(p);
        }
        for (&wv, &xv) in wt.iter().zip(tail) {
            s = s.wrapping_add((wv as i8 as i32) * xv as i32);
        }
        *a = s;
    }
}

/// Where a layer's accumulators start: the bias as the little-endian `i32` bytes of a weight
/// file, or values computed in memory (the input layer's time row plus component column).
#[derive(Clone, Copy, Debug)]
pub enum Init<'a, const O: usize> {
    /// `4 O` bytes, little-endian `i32`s.
    Bytes(&'a [u8]),
    /// `O` values.
    Words(&'a [i32; O]),
    /// The wrapping sum of two byte sources like [`Bytes`](Self::Bytes): a time row and a
    /// component column.
    Sum(&'a [u8], &'a [u8]),
}

/// `i32` number `r` of little-endian bytes `b` (0 past the end).
#[inline(always)]
fn word(b: &[u8], r: usize) -> i32 {
    match b.get(4 * r..4 * r + 4) {
        Some(&[a, b, c, d]) => i32::from_le_bytes([a, b, c, d]),
        _ => 0,
    }
}

impl<const O: usize> Init<'_, O> {
    /// Accumulator `r`'s start (0 past the end of a short byte slice).
    #[inline(always)]
    pub fn get(&self, r: usize) -> i32 {
        match self {
            Self::Bytes(b) => word(b, r),
            Self::Words(w) => w[r],
            Self::Sum(a, b) => word(a, r).wrapping_add(word(b, r)),
        }
    }
}

/// A requantising layer: `out_r = clamp(requantize(init_r + sum_j w[r][j] x_j, mult_r), LO,
/// HI)` for every row, `out` in the kernel layout.
///
/// With the `dsp` feature on ARMv7E-M this is `armflow-dsp`'s fused assembly (the accumulators
/// never leave registers); everywhere else [`dense_portable`]. Both give the same bits.
#[inline]
pub fn dense<const I: usize, const O: usize, const LO: i32, const HI: i32>(
    w: &[u8],
    init: Init<'_, O>,
    mult: &[i32; O],
    x: &Activations<I>,
    out: &mut Activations<O>,
) {
    #[cfg(feature = "dsp")]
    {
        let init = match init {
            Init::Bytes(b) => armflow_dsp::Init::Bytes(b),
            Init::Words(v) => armflow_dsp::Init::Words(v),
            Init::Sum(a, b) => armflow_dsp::Init::Sum(a, b),
        };
        armflow_dsp::dense::<I, O, LO, HI>(w, init, mult, &x.0, &mut out.0);
    }
    #[cfg(not(feature = "dsp"))]
    dense_portable::<I, O, LO, HI>(w, init, mult, x, out);
}

/// The portable kernel behind [`dense`]: [`matvec_portable`] from `init`, then
/// [`requantize`] of every row into its slot.
pub fn dense_portable<const I: usize, const O: usize, const LO: i32, const HI: i32>(
    w: &[u8],
    init: Init<'_, O>,
    mult: &[i32; O],
    x: &Activations<I>,
    out: &mut Activations<O>,
) {
    let mut acc: [i32; O] = core::array::from_fn(|r| init.get(r));
    matvec_portable(w, x, &mut acc);
    let full = O & !3;
    for ((a, m), o) in acc[..full]
        .chunks_exact(4)
        .zip(mult[..full].chunks_exact(4))
        .zip(out.0[..full].chunks_exact_mut(4))
    {
        o[0] = requantize(a[0], m[0], LO, HI) as i16;
        o[2] = requantize(a[1], m[1], LO, HI) as i16;
        o[1] = requantize(a[2], m[2], LO, HI) as i16;
        o[3] = requantize(a[3], m[3], LO, HI) as i16;
    }
    for ((a, m), o) in acc[full..]
        .iter()
        .zip(&mult[full..])
        .zip(&mut out.0[full..])
    {
        *o = requantize(*a, *m, LO, HI) as i16;
    }
}

/// Requantises an accumulator: `round(acc * m / 2^32)` (half up: `(acc * m + 2^31) >> 32` in
/// `i64`, a Cortex-M4's `SMMULR`), clamped into `[lo, hi]`.
///
/// `m` is the requantisation scale times `2^32`, in `[0, 2^31)`; the multiplier's own rounding
/// moves the result by less than a quarter of a step for any `|acc| < 2^31`.
#[inline(always)]
pub const fn requantize(acc: i32, m: i32, lo: i32, hi: i32) -> i32 {
    let v = ((acc as i64 * m as i64 + (1 << 31)) >> 32) as i32;
    if v < lo {
        lo
    } else if v > hi {
        hi
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_is_an_involution_on_full_groups() {
        for n in 0..20 {
            for j in 0..n {
                assert_eq!(slot(slot(j, n), n), j);
                assert!(slot(j, n) < n);
            }
        }
    }

    #[test]
    fn requantize_rounds_half_up_and_clamps() {
        // m = 2^31 is a scale of 1/2.
        let half = i32::MAX;
        assert_eq!(requantize(3, half, -10, 10), 1); // 1.4999...
        assert_eq!(requantize(-3, half, -10, 10), -1);
        assert_eq!(requantize(1 << 30, half, -10, 10), 10);
        assert_eq!(requantize(-(1 << 30), half, 0, 10), 0);
        assert_eq!(
            requantize(i32::MIN, half, i32::MIN, i32::MAX),
            -(1 << 30) + 1
        );
    }
}
