//! The Cortex-M4 (ARMv7E-M) assembly: the `SXTB16`/`SMLAD` products of one row, written once
//! ([`row8`], [`row4`]) and put together into four-row groups, the single-row remainder and the
//! fused requantising layer.

use crate::Init;
use core::arch::asm;

/// The text of the products of four weights packed in `$w` with the four activations in
/// `$lo` and `$hi` (two 16-bit values each): two `SXTB16` (into `$t`: the even bytes, then the
/// odd ones) and two `SMLAD` into `$acc`. The one copy of the block; one instruction a line.
#[rustfmt::skip]
macro_rules! quad {
    ($acc:literal, $w:literal, $t:literal, $lo:literal, $hi:literal) => {
        concat!(
            "sxtb16 {", $t, "}, {", $w, "}\n",
            "smlad {", $acc, "}, {", $t, "}, ", $lo, ", {", $acc, "}\n",
            "sxtb16 {", $t, "}, {", $w, "}, ror #8\n",
            "smlad {", $acc, "}, {", $t, "}, ", $hi, ", {", $acc, "}\n",
        )
    };
}

/// The text of one row's products with eight activations, which the caller loaded into `r0`
/// to `r3`: one `LDRD` of the row's eight weights at `$addr` into `$wa`/`$wb`, then a [`quad`]
/// of each word.
#[rustfmt::skip]
macro_rules! row8 {
    ($acc:literal, $wa:literal, $wb:literal, $t:literal, $addr:literal) => {
        concat!(
            "ldrd {", $wa, "}, {", $wb, "}, ", $addr, "\n",
            quad!($acc, $wa, $t, "r0", "r1"),
            quad!($acc, $wb, $t, "r2", "r3"),
        )
    };
}

/// [`row8`] for the last four activations (in `r0`, `r1`): one `LDR`, one [`quad`].
#[rustfmt::skip]
macro_rules! row4 {
    ($acc:literal, $wa:literal, $t:literal, $addr:literal) => {
        concat!(
            "ldr {", $wa, "}, ", $addr, "\n",
            quad!($acc, $wa, $t, "r0", "r1"),
        )
    };
}

/// The `USAT` (`true`) or `SSAT` (`false`) and its bit count that clamp into `[lo, hi]`.
pub(crate) const fn saturation(lo: i32, hi: i32) -> Option<(bool, u32)> {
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
                row8!("a0", "wa", "wb", "t", "[{wp}]"),
                row8!("a1", "wa", "wb", "t", "[{wp}, #{s1}]"),
                row8!("a2", "wa", "wb", "t", "[{wp}, #{s2}]"),
                row8!("a3", "wa", "wb", "t", "[{wp}, #{s3}]"),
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
                row4!("a0", "wa", "t", "[{wp}]"),
                row4!("a1", "wa", "t", "[{wp}, #{s1}]"),
                row4!("a2", "wa", "t", "[{wp}, #{s2}]"),
                row4!("a3", "wa", "t", "[{wp}, #{s3}]"),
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

/// The products of one row at `wp` with the activations at `x`, added to `a`.
///
/// # Safety
/// `I % 4 == 0`; `I` bytes start at `wp` and `I` activations at `x`, both word-aligned.
#[inline(always)]
unsafe fn one_row<const I: usize>(wp: *const u8, x: *const i16, a: i32) -> i32 {
    let mut a = a;
    let mut wp = wp;
    let mut xp = x;
    for _ in 0..I / 8 {
        // SAFETY: eight weights of the row and eight activations remain, word-aligned.
        unsafe {
            asm!(
                "ldm {xp}!, {{r0, r1, r2, r3}}",
                row8!("a", "wa", "wb", "t", "[{wp}], #8"),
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
        // SAFETY: four weights of the row and four activations remain, word-aligned.
        unsafe {
            asm!(
                "ldrd r0, r1, [{xp}]",
                row4!("a", "wa", "t", "[{wp}]"),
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
    a
}

/// The assembly matrix-vector product: four rows at a time, then the rows left one by one.
///
/// # Safety
/// `I % 4 == 0`, `w.len() >= I * O`, and `w` and `x` start on word boundaries (so every row
/// does, and `LDRD`/`LDM` are aligned).
#[inline(always)]
pub(crate) unsafe fn matvec<const I: usize, const O: usize>(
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
        // SAFETY: r < O, so row r lies inside w; alignment and I % 4 == 0 as above.
        acc[r] = unsafe { one_row::<I>(w.as_ptr().add(r * I), x.as_ptr(), acc[r]) };
        r += 1;
    }
}

/// Whether [`dense`] may run on these arguments: every condition of its contract.
#[inline(always)]
pub(crate) fn dense_fits<const I: usize, const O: usize, const LO: i32, const HI: i32>(
    w: &[u8],
    init: Init<'_>,
    x: &[i16; I],
    out: &[i16; O],
) -> bool {
    let fits = |b: &[u8]| b.len() >= 4 * O && (b.as_ptr() as usize) & 3 == 0;
    let init_ok = match init {
        Init::Bytes(b) => fits(b),
        Init::Words(v) => v.len() >= O,
        Init::Sum(a, b) => fits(a) && fits(b),
    };
    let aligned = (w.as_ptr() as usize | x.as_ptr() as usize | out.as_ptr() as usize) & 3 == 0;
    init_ok && aligned && I.is_multiple_of(4) && w.len() >= I * O && saturation(LO, HI).is_some()
}

/// The fused requantising layer (see [`crate::dense_fixed`]).
///
/// # Safety
/// [`dense_fits`] holds for the same arguments.
#[inline(always)]
pub(crate) unsafe fn dense<const I: usize, const O: usize, const LO: i32, const HI: i32>(
    w: &[u8],
    init: Init<'_>,
    mult: &[i32; O],
    x: &[i16; I],
    out: &mut [i16; O],
) {
    let (bias, extra) = match init {
        Init::Bytes(b) => (b.as_ptr().cast::<i32>(), None),
        Init::Words(v) => (v.as_ptr(), None),
        Init::Sum(a, b) => (a.as_ptr().cast::<i32>(), Some(b.as_ptr().cast::<i32>())),
    };
    // SAFETY: the caller checked `dense_fits`: bias (and extra) point to O aligned i32s.
    unsafe {
        match extra {
            None => fused::<I, O, LO, HI, false>(w, bias, bias, mult, x, out),
            Some(e) => fused::<I, O, LO, HI, true>(w, bias, e, mult, x, out),
        }
    }
}

/// The fused layer: per group of four rows one block of assembly from the bias load to the
/// store, its accumulators in registers throughout.
///
/// # Safety
/// `I % 4 == 0`, `w.len() >= I * O`; `w`, `x` and `out` are word-aligned; `bias` (and
/// `extra`, when `TWO`) points to `O` aligned `i32`s; [`saturation`]`(LO, HI)` is `Some`.
#[inline(always)]
unsafe fn fused<const I: usize, const O: usize, const LO: i32, const HI: i32, const TWO: bool>(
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
                "ldm {xp}!, {{r0, r1, r2, r3}}",
                row8!("a0", "ep", "wb", "bp", "[{wp}, #(armflow_dsp_at)]"),
                row8!("a1", "ep", "wb", "bp", "[{wp}, #(armflow_dsp_at + {s1})]"),
                row8!("a2", "ep", "wb", "bp", "[{wp}, #(armflow_dsp_at + {s2})]"),
                row8!("a3", "ep", "wb", "bp", "[{wp}, #(armflow_dsp_at + {s3})]"),
                ".set armflow_dsp_at, armflow_dsp_at + 8",
                ".endr",
                ".if {tail}",
                "ldrd r0, r1, [{xp}]",
                row4!("a0", "ep", "bp", "[{wp}, #(armflow_dsp_at)]"),
                row4!("a1", "ep", "bp", "[{wp}, #(armflow_dsp_at + {s1})]"),
                row4!("a2", "ep", "bp", "[{wp}, #(armflow_dsp_at + {s2})]"),
                row4!("a3", "ep", "bp", "[{wp}, #(armflow_dsp_at + {s3})]"),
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
    // SAFETY: the caller's contract, passed on: bias and extra hold O rows.
    unsafe { last_rows::<I, O, LO, HI, TWO>(4 * groups, w, bias, extra, mult, x, out) };
}

/// The rows from `first` on that [`fused`] leaves outside its groups of four (at most three):
/// each on the portable kernel, its slot its index.
///
/// # Safety
/// As [`fused`]: `bias` (and `extra` when `TWO`) hold `O` values.
#[inline(always)]
unsafe fn last_rows<
    const I: usize,
    const O: usize,
    const LO: i32,
    const HI: i32,
    const TWO: bool,
>(
    first: usize,
    w: &[u8],
    bias: *const i32,
    extra: *const i32,
    mult: &[i32; O],
    x: &[i16; I],
    out: &mut [i16; O],
) {
    for r in first..O {
        // SAFETY: row r is inside bias and extra.
        let start = unsafe { (*bias.add(r)).wrapping_add(if TWO { *extra.add(r) } else { 0 }) };
        let mut acc = [start];
        crate::portable::matvec(&w[r * I..(r + 1) * I], x, &mut acc);
        out[r] = crate::requantize(acc[0], mult[r], LO, HI) as i16;
    }
}
