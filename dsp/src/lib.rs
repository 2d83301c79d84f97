//! # armflow-dsp
//!
//! The integer kernel of armflow's quantised model, and its one owner: the activation layout,
//! where accumulators start, requantisation, and the matrix-vector products, `i8` weights times
//! `i16` activations into `i32` accumulators. On a Cortex-M4 (ARMv7E-M) the fixed-size products
//! run in inline assembly with the Arm DSP extension's `SXTB16` and `SMLAD`: the one place
//! armflow allows `unsafe`. `armflow-core` (which forbids `unsafe`) calls this crate for every
//! quantised layer.
//!
//! | module | holds |
//! |---|---|
//! | [`layout`] | the kernel layout of activations (`x0 x2 x1 x3` per group of four), [`Activations`] |
//! | [`portable`] | the kernel in plain Rust, on slices of any length: every target's reference |
//! | [`model`] | the two DSP instructions as plain Rust, for tests of the data flow |
//!
//! Why the assembly: a 40 x 40 product in plain Rust made no `SMLAD` (LLVM's ARM parallel-DSP
//! pass did not fire on it, nor on an `i16 x i16` loop or a hand-written SWAR form); here a word
//! of four weights is split by two `SXTB16` into `(w0, w2)` and `(w1, w3)`, the activations are
//! stored `x0 x2 x1 x3` so each pair meets its weights in one `SMLAD`, and four rows share every
//! load of activations. Every result is exact wrapping `i32` arithmetic, so the assembly, the
//! portable kernel and any other order give the same bits: the firmware tests compare the
//! Cortex-M4F image's samples with the host's bit for bit.
//!
//! Which kernel runs is decided by the target alone (this crate's build script: ARMv7E-M runs
//! the assembly when the slices are word-aligned and the width a multiple of four); there is no
//! feature to set.
//!
//! # Example
//! ```
//! use armflow_dsp::{layout::Activations, Init};
//! // Rows [1 2 3 4] and [-1 0 0 2]; x = [10 20 30 40], stored in the kernel layout.
//! let w: [u8; 8] = [1, 2, 3, 4, 0xff, 0, 0, 2];
//! let x = Activations::<4>::from_natural(&[10, 20, 30, 40]);
//! let mut acc = [0i32; 2];
//! armflow_dsp::matvec_fixed::<4, 2>(&w, &x.0, &mut acc);
//! assert_eq!(acc, [300, 70]);
//! let mut out = Activations::<2>::ZERO;
//! armflow_dsp::dense_fixed::<4, 2, 0, 255>(&w, Init::Words(&[0, 0]), &[1 << 30; 2], &x.0, &mut out.0);
//! assert_eq!(out.0, [75, 18]); // round(300 / 4), round(70 / 4), half up
//! ```
#![cfg_attr(not(test), no_std)]
#![deny(missing_docs, unsafe_op_in_unsafe_fn)]

#[cfg(armflow_dsp_asm)]
mod arm;
pub mod layout;
pub mod model;
pub mod portable;

pub use layout::{Activations, slot};
pub use portable::{dense, matvec, requantize};

/// `i32` number `r` of little-endian bytes `b` (0 past the end): how every integer tensor of a
/// quantised file is read, in place.
///
/// ```
/// assert_eq!(armflow_dsp::word(&[1, 0, 0, 0, 0xff, 0xff, 0xff, 0xff], 1), -1);
/// assert_eq!(armflow_dsp::word(&[1, 0, 0, 0], 1), 0);
/// ```
#[inline(always)]
pub fn word(b: &[u8], r: usize) -> i32 {
    match b.get(4 * r..4 * r + 4) {
        Some(&[a, b, c, d]) => i32::from_le_bytes([a, b, c, d]),
        _ => 0,
    }
}

/// Where a layer's accumulators start: the bias as the little-endian `i32` bytes of a weight
/// file, or values computed in memory.
///
/// ```
/// use armflow_dsp::Init;
/// let (a, b) = ([1u8, 0, 0, 0], [2u8, 0, 0, 0]);
/// assert_eq!(Init::Sum(&a, &b).get(0), 3);
/// assert_eq!(Init::Words(&[7]).get(0), 7);
/// assert_eq!(Init::Bytes(&a).get(1), 0); // past the end
/// ```
#[derive(Clone, Copy, Debug)]
pub enum Init<'a> {
    /// Little-endian `i32`s.
    Bytes(&'a [u8]),
    /// Values.
    Words(&'a [i32]),
    /// The wrapping sum of two byte sources like [`Bytes`](Self::Bytes): a time row and a
    /// component column.
    Sum(&'a [u8], &'a [u8]),
}

impl Init<'_> {
    /// Accumulator `r`'s start (0 past the end of a short source).
    #[inline(always)]
    pub fn get(&self, r: usize) -> i32 {
        match self {
            Self::Bytes(b) => word(b, r),
            Self::Words(w) => w.get(r).copied().unwrap_or(0),
            Self::Sum(a, b) => word(a, r).wrapping_add(word(b, r)),
        }
    }
}

/// `acc[r] += sum_j w[r * I + j] * x_j` with wrapping `i32` arithmetic, for `O x I` row-major
/// `i8` weights `w` (as bytes) and activations `x` in the kernel layout ([`layout`]), sizes
/// fixed at compile time. Only rows that `w` holds in full are computed.
///
/// On ARMv7E-M with word-aligned slices and `I` a multiple of four this is the assembly; on
/// every other target, and otherwise, [`portable::matvec`]: the same bits.
#[inline]
pub fn matvec_fixed<const I: usize, const O: usize>(w: &[u8], x: &[i16; I], acc: &mut [i32; O]) {
    #[cfg(armflow_dsp_asm)]
    {
        let aligned = (w.as_ptr() as usize | x.as_ptr() as usize) & 3 == 0;
        if aligned && I.is_multiple_of(4) && w.len() >= I * O {
            // SAFETY: just checked: both slices word-aligned, I % 4 == 0, O rows of I in w.
            unsafe { arm::matvec::<I, O>(w, x, acc) };
            return;
        }
    }
    portable::matvec(w, x, acc);
}

/// A whole requantising layer with sizes fixed at compile time: `out_r = clamp(requantize(init_r
/// + sum_j w[r][j] x_j, mult_r), LO, HI)` for every row `r`, with `out` in the kernel layout like
/// `x`.
///
/// On ARMv7E-M the assembly keeps each group of four rows' accumulators in registers from the
/// bias load to the store (`LDM` of four biases, the products, `LDM` of four multipliers, four
/// `SMMULR`, four `USAT` or `SSAT`, two `PKHBT`, one `STRD`) when the slices are word-aligned,
/// `I` is a multiple of four and `[LO, HI]` is a saturating instruction's range; everywhere
/// else [`portable::dense`]: the same bits.
#[inline]
pub fn dense_fixed<const I: usize, const O: usize, const LO: i32, const HI: i32>(
    w: &[u8],
    init: Init<'_>,
    mult: &[i32; O],
    x: &[i16; I],
    out: &mut [i16; O],
) {
    #[cfg(armflow_dsp_asm)]
    {
        if arm::dense_fits::<I, O, LO, HI>(w, init, x, out) {
            // SAFETY: `dense_fits` checked every condition of `arm::dense`'s contract.
            unsafe { arm::dense::<I, O, LO, HI>(w, init, mult, x, out) };
            return;
        }
    }
    portable::dense(w, init, mult, x, out, LO, HI);
}
