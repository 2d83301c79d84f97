//! # armflow-dsp
//!
//! The one place armflow allows `unsafe`: the Cortex-M4 kernel of the quantised model's
//! matrix-vector product, `i8` weights times `i16` activations into `i32` accumulators, in
//! inline assembly with the Arm DSP extension's `SXTB16` and `SMLAD`. `armflow-core` (which
//! forbids `unsafe`) calls it with its feature `dsp`.
//!
//! Measured under QEMU (`mps2-an386`, Cortex-M4F, `-icount`), a 40 x 40 product: plain Rust
//! took 5,279 instructions (3.3 per multiply-accumulate: LLVM 22's ARM parallel-DSP pass made no
//! `SMLAD` of it, nor of an `i16 x i16` loop nor of a hand-written SWAR form, which took
//! 5,158 and 7,610); this kernel takes 2,088 (1.3 per multiply-accumulate): a word of four
//! weights is split by two `SXTB16` into `(w0, w2)` and `(w1, w3)`, the activations are stored
//! `x0 x2 x1 x3` (the core's kernel layout) so each pair meets its weights in one `SMLAD`, and
//! four rows share every load of activations.
//!
//! On any other target, or when the slices are not word-aligned, [`matvec`] runs [`model`]: the
//! same data flow, instruction by instruction, in plain Rust (the host tests check it against
//! the portable kernel; the firmware image checks the assembly against both on the target).
//!
//! # Example
//! ```
//! // Rows [1 2 3 4] and [-1 0 0 2]; x = [10 20 30 40] stored in the kernel layout.
//! let w: [u8; 8] = [1, 2, 3, 4, 0xff, 0, 0, 2];
//! let x = [10i16, 30, 20, 40];
//! let mut acc = [0i32; 2];
//! armflow_dsp::matvec::<4, 2>(&w, &x, &mut acc);
//! assert_eq!(acc, [300, 70]);
//! ```
#![cfg_attr(not(test), no_std)]
#![deny(missing_docs, unsafe_op_in_unsafe_fn)]

/// Whether [`matvec`] runs the assembly on this target (ARMv7E-M: `thumbv7em-*`; when its
/// slices are word-aligned).
pub const ASSEMBLY: bool = cfg!(armflow_dsp_asm);

/// `acc[r] += sum_j w[r * I + j] * x_j` with wrapping `i32` arithmetic, for `O x I` row-major
/// `i8` weights `w` (as bytes) and activations `x` in the kernel layout: complete groups of four
/// stored `x0 x2 x1 x3`, a last group of fewer than four as it is. Only rows that `w` holds in
/// full are computed.
#[inline]
pub fn matvec<const I: usize, const O: usize>(w: &[u8], x: &[i16; I], acc: &mut [i32; O]) {
    #[cfg(armflow_dsp_asm)]
    {
        let aligned = (w.as_ptr() as usize | x.as_ptr() as usize) & 3 == 0;
        if aligned && I.is_multiple_of(4) && w.len() >= I * O {
            arm::matvec(w, x, acc);
            return;
        }
    }
    model::matvec(w, x, acc);
}

/// Where a layer's accumulators start: the bias as the little-endian `i32` bytes of a weight
/// file, or values computed in memory.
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

/// The rounding and saturation of a requantised value: `((acc * m + 2^31) >> 32)` (`SMMULR`),
/// then clamped into `[LO, HI]`.
#[inline(always)]
pub const fn requantize<const LO: i32, const HI: i32>(acc: i32, m: i32) -> i32 {
    let v = ((acc as i64 * m as i64 + (1 << 31)) >> 32) as i32;
    if v < LO {
        LO
    } else if v > HI {
        HI
    } else {
        v
    }
}

/// A whole requantising layer: `out_r = clamp(requantize(init_r + sum_j w[r][j] x_j, mult_r),
/// LO, HI)` for every row `r`, with `out` in the kernel layout like `x`.
///
/// On ARMv7E-M the assembly keeps each group of four rows' accumulators in registers from the
/// bias load to the store: `LDM` of four biases, the products, `LDM` of four multipliers, four
/// `SMMULR`, four `USAT` or `SSAT` (for `[0, 2^n - 1]` and `[-2^(n-1), 2^(n-1) - 1]`; any other
/// range runs [`model`]), two `PKHBT` and one `STRD`.
#[inline]
pub fn dense<const I: usize, const O: usize, const LO: i32, const HI: i32>(
    w: &[u8],
    init: Init<'_, O>,
    mult: &[i32; O],
    x: &[i16; I],
    out: &mut [i16; O],
) {
    #[cfg(armflow_dsp_asm)]
    {
        let fits = |b: &[u8]| b.len() >= 4 * O && (b.as_ptr() as usize) & 3 == 0;
        let (bias, extra, init_ok) = match init {
            Init::Bytes(b) => (b.as_ptr().cast::<i32>(), None, fits(b)),
            Init::Words(v) => (v.as_ptr(), None, true),
            Init::Sum(a, b) => (
                a.as_ptr().cast::<i32>(),
                Some(b.as_ptr().cast::<i32>()),
                fits(a) && fits(b),
            ),
        };
        let aligned = (w.as_ptr() as usize | x.as_ptr() as usize | out.as_ptr() as usize) & 3 == 0;
        if init_ok
            && aligned
            && I.is_multiple_of(4)
            && w.len() >= I * O
            && arm::saturation(LO, HI).is_some()
        {
            // SAFETY: checked just above: alignment, lengths, a saturating instruction exists.
            unsafe {
                match extra {
                    None => arm::dense::<I, O, LO, HI, false>(w, bias, bias, mult, x, out),
                    Some(e) => arm::dense::<I, O, LO, HI, true>(w, bias, e, mult, x, out),
                }
            }
            return;
        }
    }
    model::dense::<I, O, LO, HI>(w, init, mult, x, out);
}

/// The instructions the kernel uses, as plain Rust, and the kernel's data flow built from them.
pub mod model {
    /// `SXTB16`: bytes 0 and 2 of `v`, sign-extended to the two halfwords.
    pub const fn sxtb16(v: u32) -> u32 {
        let lo = v as u8 as i8 as i16 as u16 as u32;
        let hi = (v >> 16) as u8 as i8 as i16 as u16 as u32;
        lo | (hi << 16)
    }

    /// `SMLAD`: `acc` plus the products of the two signed halfwords of `a` and `b`, wrapping.
    pub const fn smlad(acc: i32, a: u32, b: u32) -> i32 {
        let p0 = (a as u16 as i16 as i32) * (b as u16 as i16 as i32);
        let p1 = ((a >> 16) as u16 as i16 as i32) * ((b >> 16) as u16 as i16 as i32);
        acc.wrapping_add(p0).wrapping_add(p1)
    }

    /// Two `i16` as the word a little-endian load reads.
    const fn pair(lo: i16, hi: i16) -> u32 {
        lo as u16 as u32 | ((hi as u16 as u32) << 16)
    }

    /// [`matvec`](super::matvec) as the assembly computes it: per word of four weights,
    /// `SMLAD(SXTB16(w), x0x2)` then `SMLAD(SXTB16(w ror 8), x1x3)`; a tail of fewer than four
    /// columns one multiply-accumulate at a time.
    pub fn matvec<const I: usize, const O: usize>(w: &[u8], x: &[i16; I], acc: &mut [i32; O]) {
        let full = I & !3;
        for (a, row) in acc.iter_mut().zip(w.chunks_exact(I)) {
            let mut s = *a;
            for (wq, xq) in row[..full].chunks_exact(4).zip(x[..full].chunks_exact(4)) {
                let word = u32::from_le_bytes([wq[0], wq[1], wq[2], wq[3]]);
                s = smlad(s, sxtb16(word), pair(xq[0], xq[1]));
                s = smlad(s, sxtb16(word.rotate_right(8)), pair(xq[2], xq[3]));
            }
            for (&wv, &xv) in row[full..].iter().zip(&x[full..]) {
                s = s.wrapping_add((wv as i8 as i32) * xv as i32);
            }
            *a = s;
        }
    }

    /// [`dense`](super::dense) as the assembly computes it: [`matvec`] from the bias, then
    /// [`requantize`](super::requantize) of every row into its slot of the kernel layout.
    #[inline]
    pub fn dense<const I: usize, const O: usize, const LO: i32, const HI: i32>(
        w: &[u8],
        init: super::Init<'_, O>,
        mult: &[i32; O],
        x: &[i16; I],
        out: &mut [i16; O],
    ) {
        dense_dyn(w, &|r| init.get(r), mult, x, out, LO, HI);
    }

    /// [`dense`] with run-time shapes (`x.len()` columns, `out.len()` rows) and range: one copy
    /// in flash however many layer shapes use it.
    pub fn dense_dyn(
        w: &[u8],
        init: &dyn Fn(usize) -> i32,
        mult: &[i32],
        x: &[i16],
        out: &mut [i16],
        lo: i32,
        hi: i32,
    ) {
        let (cols, rows) = (x.len(), out.len());
        let full = cols & !3;
        for (r, (row, &m)) in w.chunks_exact(cols.max(1)).zip(mult).enumerate().take(rows) {
            let mut s = init(r);
            for (wq, xq) in row[..full].chunks_exact(4).zip(x[..full].chunks_exact(4)) {
                let word = u32::from_le_bytes([wq[0], wq[1], wq[2], wq[3]]);
                s = smlad(s, sxtb16(word), pair(xq[0], xq[1]));
                s = smlad(s, sxtb16(word.rotate_right(8)), pair(xq[2], xq[3]));
            }
            for (&wv, &xv) in row[full..].iter().zip(&x[full..]) {
                s = s.wrapping_add((wv as i8 as i32) * xv as i32);
            }
            let group = r & !3;
            let slot = if group + 4 <= rows {
                group + [0, 2, 1, 3][r & 3]
            } else {
                r
            };
            let v = ((s as i64 * m as i64 + (1 << 31)) >> 32) as i32;
            // `max(lo).min(hi)`: `Ord::clamp` would link a panic for `lo > hi`.
            out[slot] = v.max(lo).min(hi) as i16;
        }
    }
}

#[cfg(armflow_dsp_asm)]
mod arm {
    use core::arch::asm;

    /// The `USAT` (`true`) or `SSAT` (`false`) and its bit count that clamp into `[lo, hi]`.
    pub(super) const fn saturation(lo: i32, hi: i32) -> Option<(bool, u32)> {
        let mut n = 1;
        while n < 31 {
            if lo == 0 && hi == (1 << n) - 1 {
                return Some((true, n));
            }
            if lo == -(1 << (n - 1)) && hi == (1 << (n - 1)) - 1 {
                return Some((false, n));
            }
            n += 1;
        }
        None
    }

    const fn is_unsigned(lo: i32, hi: i32) -> bool {
        matches!(saturation(lo, hi), Some((true, _)))
    }

    const fn sat_bits(lo: i32, hi: i32) -> u32 {
        match saturation(lo, hi) {
            Some((_, n)) => n,
            None => 1,
        }
    }

    /// The products of four rows from `wp` (row stride `I`) with the activations at `x` into
    /// the accumulators `a`.
    ///
    /// # Safety
    /// `I % 4 == 0`; four rows of `I` bytes start at `wp` and `I` activations at `x`, both
    /// word-aligned.
    #[inline(always)]
    unsafe fn four_rows<const I: usize>(wp: *const u8, x: *const i16, a: &mut [i32; 4]) {
        let [mut a0, mut a1, mut a2, mut a3] = *a;
        let mut wp = wp;
        let mut xp = x;
        for _ in 0..I / 8 {
            // SAFETY: eight weights of each of the four rows and eight activations remain
            // at wp and xp; both are word-aligned (the caller's alignment, steps of 8).
            unsafe {
                asm!(
                    "ldm {xp}!, {{r0, r1, r2, r3}}",
                    "ldrd {wa}, {wb}, [{wp}]",
                    "sxtb16 {t}, {wa}",
                    "smlad {a0}, {t}, r0, {a0}",
                    "sxtb16 {t}, {wa}, ror #8",
                    "smlad {a0}, {t}, r1, {a0}",
                    "sxtb16 {t}, {wb}",
                    "smlad {a0}, {t}, r2, {a0}",
                    "sxtb16 {t}, {wb}, ror #8",
                    "smlad {a0}, {t}, r3, {a0}",
                    "ldrd {wa}, {wb}, [{wp}, #{s1}]",
                    "sxtb16 {t}, {wa}",
                    "smlad {a1}, {t}, r0, {a1}",
                    "sxtb16 {t}, {wa}, ror #8",
                    "smlad {a1}, {t}, r1, {a1}",
                    "sxtb16 {t}, {wb}",
                    "smlad {a1}, {t}, r2, {a1}",
                    "sxtb16 {t}, {wb}, ror #8",
                    "smlad {a1}, {t}, r3, {a1}",
                    "ldrd {wa}, {wb}, [{wp}, #{s2}]",
                    "sxtb16 {t}, {wa}",
                    "smlad {a2}, {t}, r0, {a2}",
                    "sxtb16 {t}, {wa}, ror #8",
                    "smlad {a2}, {t}, r1, {a2}",
                    "sxtb16 {t}, {wb}",
                    "smlad {a2}, {t}, r2, {a2}",
                    "sxtb16 {t}, {wb}, ror #8",
                    "smlad {a2}, {t}, r3, {a2}",
                    "ldrd {wa}, {wb}, [{wp}, #{s3}]",
                    "sxtb16 {t}, {wa}",
                    "smlad {a3}, {t}, r0, {a3}",
                    "sxtb16 {t}, {wa}, ror #8",
                    "smlad {a3}, {t}, r1, {a3}",
                    "sxtb16 {t}, {wb}",
                    "smlad {a3}, {t}, r2, {a3}",
                    "sxtb16 {t}, {wb}, ror #8",
                    "smlad {a3}, {t}, r3, {a3}",
                    "adds {wp}, #8",
                    xp = inout(reg) xp,
                    wp = inout(reg) wp,
                    a0 = inout(reg) a0,
                    a1 = inout(reg) a1,
                    a2 = inout(reg) a2,
                    a3 = inout(reg) a3,
                    wa = out(reg) _,
                    wb = out(reg) _,
                    t = out(reg) _,
                    out("r0") _,
                    out("r1") _,
                    out("r2") _,
                    out("r3") _,
                    s1 = const I,
                    s2 = const 2 * I,
                    s3 = const 3 * I,
                    options(nostack, readonly),
                );
            }
        }
        if I % 8 == 4 {
            // SAFETY: four weights of each row and four activations remain, word-aligned.
            unsafe {
                asm!(
                    "ldrd r0, r1, [{xp}]",
                    "ldr {wa}, [{wp}]",
                    "sxtb16 {t}, {wa}",
                    "smlad {a0}, {t}, r0, {a0}",
                    "sxtb16 {t}, {wa}, ror #8",
                    "smlad {a0}, {t}, r1, {a0}",
                    "ldr {wa}, [{wp}, #{s1}]",
                    "sxtb16 {t}, {wa}",
                    "smlad {a1}, {t}, r0, {a1}",
                    "sxtb16 {t}, {wa}, ror #8",
                    "smlad {a1}, {t}, r1, {a1}",
                    "ldr {wa}, [{wp}, #{s2}]",
                    "sxtb16 {t}, {wa}",
                    "smlad {a2}, {t}, r0, {a2}",
                    "sxtb16 {t}, {wa}, ror #8",
                    "smlad {a2}, {t}, r1, {a2}",
                    "ldr {wa}, [{wp}, #{s3}]",
                    "sxtb16 {t}, {wa}",
                    "smlad {a3}, {t}, r0, {a3}",
                    "sxtb16 {t}, {wa}, ror #8",
                    "smlad {a3}, {t}, r1, {a3}",
                    xp = in(reg) xp,
                    wp = in(reg) wp,
                    a0 = inout(reg) a0,
                    a1 = inout(reg) a1,
                    a2 = inout(reg) a2,
                    a3 = inout(reg) a3,
                    wa = out(reg) _,
                    t = out(reg) _,
                    out("r0") _,
                    out("r1") _,
                    s1 = const I,
                    s2 = const 2 * I,
                    s3 = const 3 * I,
                    options(nostack, readonly),
                );
            }
        }
        *a = [a0, a1, a2, a3];
    }

    /// The assembly kernel. Callers guarantee: `I % 4 == 0`, `w.len() >= I * O`, and `w` and
    /// `x` start on word boundaries (so every row does, and `LDRD`/`LDM` are aligned).
    #[inline(always)]
    pub(super) fn matvec<const I: usize, const O: usize>(
        w: &[u8],
        x: &[i16; I],
        acc: &mut [i32; O],
    ) {
        let mut r = 0;
        while r + 4 <= O {
            let mut a = [acc[r], acc[r + 1], acc[r + 2], acc[r + 3]];
            // SAFETY: r + 3 < O, so rows r..r + 4 lie inside w (w.len() >= I * O); the caller
            // guarantees the alignment and I % 4 == 0.
            unsafe { four_rows::<I>(w.as_ptr().add(r * I), x.as_ptr(), &mut a) };
            acc[r..r + 4].copy_from_slice(&a);
            r += 4;
        }
        while r < O {
            let mut a = acc[r];
            // SAFETY: r < O, so row r lies inside w.
            let mut wp = unsafe { w.as_ptr().add(r * I) };
            let mut xp = x.as_ptr();
            for _ in 0..I / 8 {
                // SAFETY: eight weights of row r and eight activations remain, word-aligned.
                unsafe {
                    asm!(
                        "ldm {xp}!, {{r0, r1, r2, r3}}",
                        "ldrd {wa}, {wb}, [{wp}], #8",
                        "sxtb16 {t}, {wa}",
                        "smlad {a}, {t}, r0, {a}",
                        "sxtb16 {t}, {wa}, ror #8",
                        "smlad {a}, {t}, r1, {a}",
                        "sxtb16 {t}, {wb}",
                        "smlad {a}, {t}, r2, {a}",
                        "sxtb16 {t}, {wb}, ror #8",
                        "smlad {a}, {t}, r3, {a}",
                        xp = inout(reg) xp,
                        wp = inout(reg) wp,
                        a = inout(reg) a,
                        wa = out(reg) _,
                        wb = out(reg) _,
                        t = out(reg) _,
                        out("r0") _,
                        out("r1") _,
                        out("r2") _,
                        out("r3") _,
                        options(nostack, readonly),
                    );
                }
            }
            if I % 8 == 4 {
                // SAFETY: four weights of row r and four activations remain, word-aligned.
                unsafe {
                    asm!(
                        "ldrd r0, r1, [{xp}]",
                        "ldr {wa}, [{wp}]",
                        "sxtb16 {t}, {wa}",
                        "smlad {a}, {t}, r0, {a}",
                        "sxtb16 {t}, {wa}, ror #8",
                        "smlad {a}, {t}, r1, {a}",
                        xp = in(reg) xp,
                        wp = in(reg) wp,
                        a = inout(reg) a,
                        wa = out(reg) _,
                        t = out(reg) _,
                        out("r0") _,
                        out("r1") _,
                        options(nostack, readonly),
                    );
                }
            }
            acc[r] = a;
            r += 1;
        }
    }

    /// The products of one group of four rows with eight activations, as assembly text for
    /// `.rept`: `ldm` of four activation words, then per row one `ldrd` of eight weights, four
    /// `sxtb16` and four `smlad`.
    macro_rules! chunk8 {
        ($wa:literal, $wb:literal, $t:literal) => {
            concat!(
                "ldm {xp}!, {{r0, r1, r2, r3}}\n",
                "ldrd {",
                $wa,
                "}, {",
                $wb,
                "}, [{wp}, #(armflow_dsp_at)]\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wa,
                "}\n",
                "smlad {a0}, {",
                $t,
                "}, r0, {a0}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wa,
                "}, ror #8\n",
                "smlad {a0}, {",
                $t,
                "}, r1, {a0}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wb,
                "}\n",
                "smlad {a0}, {",
                $t,
                "}, r2, {a0}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wb,
                "}, ror #8\n",
                "smlad {a0}, {",
                $t,
                "}, r3, {a0}\n",
                "ldrd {",
                $wa,
                "}, {",
                $wb,
                "}, [{wp}, #(armflow_dsp_at + {s1})]\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wa,
                "}\n",
                "smlad {a1}, {",
                $t,
                "}, r0, {a1}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wa,
                "}, ror #8\n",
                "smlad {a1}, {",
                $t,
                "}, r1, {a1}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wb,
                "}\n",
                "smlad {a1}, {",
                $t,
                "}, r2, {a1}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wb,
                "}, ror #8\n",
                "smlad {a1}, {",
                $t,
                "}, r3, {a1}\n",
                "ldrd {",
                $wa,
                "}, {",
                $wb,
                "}, [{wp}, #(armflow_dsp_at + {s2})]\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wa,
                "}\n",
                "smlad {a2}, {",
                $t,
                "}, r0, {a2}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wa,
                "}, ror #8\n",
                "smlad {a2}, {",
                $t,
                "}, r1, {a2}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wb,
                "}\n",
                "smlad {a2}, {",
                $t,
                "}, r2, {a2}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wb,
                "}, ror #8\n",
                "smlad {a2}, {",
                $t,
                "}, r3, {a2}\n",
                "ldrd {",
                $wa,
                "}, {",
                $wb,
                "}, [{wp}, #(armflow_dsp_at + {s3})]\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wa,
                "}\n",
                "smlad {a3}, {",
                $t,
                "}, r0, {a3}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wa,
                "}, ror #8\n",
                "smlad {a3}, {",
                $t,
                "}, r1, {a3}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wb,
                "}\n",
                "smlad {a3}, {",
                $t,
                "}, r2, {a3}\n",
                "sxtb16 {",
                $t,
                "}, {",
                $wb,
                "}, ror #8\n",
                "smlad {a3}, {",
                $t,
                "}, r3, {a3}\n",
                ".set armflow_dsp_at, armflow_dsp_at + 8\n",
            )
        };
    }

    /// The fused layer: per group of four rows one block of assembly from the bias load to the
    /// store, its accumulators in registers throughout.
    ///
    /// # Safety
    /// `I % 4 == 0`, `w.len() >= I * O`; `w`, `x` and `out` are word-aligned; `bias` (and
    /// `extra`, when given) points to `O` aligned `i32`s; [`saturation`]`(LO, HI)` is `Some`.
    #[inline(always)]
    pub(super) unsafe fn dense<
        const I: usize,
        const O: usize,
        const LO: i32,
        const HI: i32,
        const TWO: bool,
    >(
        w: &[u8],
        bias: *const i32,
        extra: *const i32,
        mult: &[i32; O],
        x: &[i16; I],
        out: &mut [i16; O],
    ) {
        // One copy of the block in a loop: unrolled for 40 rows it took 8 KiB of flash per
        // layer type. Every pointer is carried from one group to the next in registers (the
        // block advances them itself), and the group count is hidden from the optimiser so it
        // does not unroll the loop again.
        let groups = core::hint::black_box(O / 4);
        let (mut mp, mut op) = (mult.as_ptr(), out.as_mut_ptr());
        let (mut bp, mut ep) = (bias, extra);
        let (mut wp, mut xp) = (w.as_ptr(), x.as_ptr());
        for _ in 0..groups {
            // SAFETY: the group's four rows are inside w, bias, extra and mult (groups * 4 <= O
            // and w.len() >= I * O); op is 8-byte aligned (out word-aligned, 4 rows of i16 per
            // group), so STRD, LDRD and LDM are aligned. The block keeps four words below sp
            // and frees them before it ends.
            unsafe {
                asm!(
                    // Accumulators from the bias (plus the extra source); park the four
                    // pointers the products need the registers of.
                    "ldrd {a0}, {a1}, [{bp}], #8",
                    "ldrd {a2}, {a3}, [{bp}], #8",
                    ".if {two}",
                    "ldrd r2, r3, [{ep}], #8",
                    "add {a0}, r2",
                    "add {a1}, r3",
                    "ldrd r2, r3, [{ep}], #8",
                    "add {a2}, r2",
                    "add {a3}, r3",
                    ".endif",
                    "strd {bp}, {ep}, [sp, #-8]!",
                    "strd r0, r1, [sp, #-8]!",
                    // Weights at immediate offsets from the group's first row: chunk c of row
                    // i at 8 c + i I (I <= 256, so at most 1,020: LDRD's reach).
                    ".set armflow_dsp_at, 0",
                    ".rept {chunks}",
                    chunk8!("ep", "wb", "bp"),
                    ".endr",
                    ".if {tail}",
                    "ldrd r0, r1, [{xp}]",
                    "ldr {ep}, [{wp}, #(armflow_dsp_at)]",
                    "sxtb16 {bp}, {ep}",
                    "smlad {a0}, {bp}, r0, {a0}",
                    "sxtb16 {bp}, {ep}, ror #8",
                    "smlad {a0}, {bp}, r1, {a0}",
                    "ldr {ep}, [{wp}, #(armflow_dsp_at + {s1})]",
                    "sxtb16 {bp}, {ep}",
                    "smlad {a1}, {bp}, r0, {a1}",
                    "sxtb16 {bp}, {ep}, ror #8",
                    "smlad {a1}, {bp}, r1, {a1}",
                    "ldr {ep}, [{wp}, #(armflow_dsp_at + {s2})]",
                    "sxtb16 {bp}, {ep}",
                    "smlad {a2}, {bp}, r0, {a2}",
                    "sxtb16 {bp}, {ep}, ror #8",
                    "smlad {a2}, {bp}, r1, {a2}",
                    "ldr {ep}, [{wp}, #(armflow_dsp_at + {s3})]",
                    "sxtb16 {bp}, {ep}",
                    "smlad {a3}, {bp}, r0, {a3}",
                    "sxtb16 {bp}, {ep}, ror #8",
                    "smlad {a3}, {bp}, r1, {a3}",
                    ".endif",
                    // Requantise and saturate, pack the kernel layout's two words, store; then
                    // every pointer moves on to the next group.
                    "ldrd {wb}, {bp}, [sp], #8",
                    "ldm {wb}!, {{r0, r1, r2, r3}}",
                    "smmulr {a0}, {a0}, r0",
                    "smmulr {a1}, {a1}, r1",
                    "smmulr {a2}, {a2}, r2",
                    "smmulr {a3}, {a3}, r3",
                    ".if {unsigned}",
                    "usat {a0}, #{n}, {a0}",
                    "usat {a1}, #{n}, {a1}",
                    "usat {a2}, #{n}, {a2}",
                    "usat {a3}, #{n}, {a3}",
                    ".else",
                    "ssat {a0}, #{n}, {a0}",
                    "ssat {a1}, #{n}, {a1}",
                    "ssat {a2}, #{n}, {a2}",
                    "ssat {a3}, #{n}, {a3}",
                    ".endif",
                    "pkhbt {a0}, {a0}, {a2}, lsl #16",
                    "pkhbt {a1}, {a1}, {a3}, lsl #16",
                    "strd {a0}, {a1}, [{bp}], #8",
                    "mov r1, {bp}",
                    "mov r0, {wb}",
                    "ldrd {bp}, {ep}, [sp], #8",
                    "add {wp}, {wp}, #{s4}",
                    ".if {xstep}",
                    "sub {xp}, {xp}, #{xstep}",
                    ".endif",
                    inout("r0") mp,
                    inout("r1") op,
                    out("r2") _,
                    out("r3") _,
                    bp = inout(reg) bp,
                    ep = inout(reg) ep,
                    wb = out(reg) _,
                    wp = inout(reg) wp,
                    xp = inout(reg) xp,
                    a0 = out(reg) _,
                    a1 = out(reg) _,
                    a2 = out(reg) _,
                    a3 = out(reg) _,
                    two = const TWO as u32,
                    chunks = const I / 8,
                    tail = const (I % 8 == 4) as u32,
                    unsigned = const is_unsigned(LO, HI) as u32,
                    n = const sat_bits(LO, HI),
                    s1 = const I,
                    s2 = const 2 * I,
                    s3 = const 3 * I,
                    s4 = const 4 * I,
                    xstep = const 2 * (I - I % 8),
                );
            }
        }
        let mut r = 4 * groups;
        while r < O {
            // A last row outside a group of four: its slot is its index.
            let mut acc = [0i32; 1];
            // SAFETY: row r is inside bias and extra.
            acc[0] = unsafe { (*bias.add(r)).wrapping_add(if TWO { *extra.add(r) } else { 0 }) };
            let row = &w[r * I..(r + 1) * I];
            super::model::matvec::<I, 1>(row, x, &mut acc);
            out[r] = super::requantize::<LO, HI>(acc[0], mult[r]) as i16;
            r += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::model::{smlad, sxtb16};

    #[test]
    fn instruction_models() {
        assert_eq!(sxtb16(0x80ff_7f01), 0xffff_0001);
        assert_eq!(sxtb16(0x0000_ff00), 0);
        assert_eq!(sxtb16(0x00ff_0080), 0xffff_ff80);
        assert_eq!(smlad(5, 0xffff_0002, 0x0003_0004), 5 + 8 - 3);
        assert_eq!(smlad(i32::MAX, 0x0000_0001, 0x0000_0001), i32::MIN);
    }
}
