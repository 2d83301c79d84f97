//! The kernel in plain Rust on slices of any length: what every target without the assembly
//! runs, what run-time-shaped models run everywhere, and the reference the assembly is checked
//! against. Its data flow follows the assembly's, `SMLAD` by `SMLAD` ([`crate::model`]).
//!
//! # Example
//! ```
//! use armflow_dsp::{portable, Init};
//! let w: [u8; 3] = [1, 2, 0xfe]; // one row [1 2 -2], three columns (no full group of four)
//! let mut acc = [5i32];
//! portable::matvec(&w, &[10, 20, 30], &mut acc);
//! assert_eq!(acc, [5 + 10 + 40 - 60]);
//! let mut out = [0i16];
//! portable::dense(&w, Init::Words(&[5]), &[i32::MAX], &[10, 20, 30], &mut out, -100, 100);
//! assert_eq!(out, [-2]); // -5 / 2, rounded half up
//! ```

use crate::Init;
use crate::model::{pair, smlad, sxtb16};

/// `acc[r] += sum_j w[r][j] x_j` for `acc.len()` rows of `x.len()` columns (row-major `i8`
/// bytes; only rows `w` holds in full are computed), `x` in the kernel layout of its length:
/// per word of four weights `SMLAD(SXTB16(w), x0x2)` then `SMLAD(SXTB16(w ror 8), x1x3)`, a
/// tail of fewer than four columns one multiply-accumulate at a time; all wrapping.
#[inline]
pub fn matvec(w: &[u8], x: &[i16], acc: &mut [i32]) {
    let cols = x.len();
    let full = cols & !3;
    for (a, row) in acc.iter_mut().zip(w.chunks_exact(cols.max(1))) {
        *a = row_dot(*a, row, x, full);
    }
}

/// `s + row . x` as [`matvec`] sums one row, `full` the length of `x`'s complete groups.
#[inline(always)]
fn row_dot(mut s: i32, row: &[u8], x: &[i16], full: usize) -> i32 {
    let (wg, wt) = row.split_at(full.min(row.len()));
    let (xg, xt) = x.split_at(full.min(x.len()));
    for (wq, xq) in wg.chunks_exact(4).zip(xg.chunks_exact(4)) {
        let word = u32::from_le_bytes([wq[0], wq[1], wq[2], wq[3]]);
        s = smlad(s, sxtb16(word), pair(xq[0], xq[1]));
        s = smlad(s, sxtb16(word.rotate_right(8)), pair(xq[2], xq[3]));
    }
    for (&wv, &xv) in wt.iter().zip(xt) {
        s = s.wrapping_add((wv as i8 as i32) * xv as i32);
    }
    s
}

/// A requantising layer on slices: `out_r = clamp(requantize(init_r + row_r . x, mult_r), lo,
/// hi)` for `out.len()` rows of `x.len()` columns, `out` in the kernel layout of its length like
/// `x` (rows past `w`'s or `mult`'s end are left alone).
#[inline]
pub fn dense(w: &[u8], init: Init<'_>, mult: &[i32], x: &[i16], out: &mut [i16], lo: i32, hi: i32) {
    let (cols, rows) = (x.len(), out.len());
    let full = cols & !3;
    for (r, (row, &m)) in w.chunks_exact(cols.max(1)).zip(mult).enumerate().take(rows) {
        let s = row_dot(init.get(r), row, x, full);
        if let Some(o) = out.get_mut(crate::slot(r, rows)) {
            *o = requantize(s, m, lo, hi) as i16;
        }
    }
}

/// `a * m` exactly, from four 32-bit products of 16-bit halves: what a core without a 32 x 32
/// -> 64-bit multiply (a Cortex-M0) runs in [`requantize`] in place of the compiler's 64-bit
/// multiply routine; every term fits its type, so it equals `a as i64 * m as i64` for every
/// input (tested on every target against it).
///
/// ```
/// use armflow_dsp::portable::product_by_halves;
/// for (a, m) in [(i32::MIN, i32::MIN), (i32::MAX, i32::MIN), (-1, i32::MAX), (12345, -678)] {
///     assert_eq!(product_by_halves(a, m), a as i64 * m as i64);
/// }
/// ```
#[inline(always)]
pub const fn product_by_halves(a: i32, m: i32) -> i64 {
    let (ah, al) = (a >> 16, a & 0xffff);
    let (mh, ml) = (m >> 16, m & 0xffff);
    // |ah mh| <= 2^30; |ah ml| and |al mh| < 2^31; al ml < 2^32 (unsigned).
    let high = (ah * mh) as i64;
    let middle = (ah * ml) as i64 + (al * mh) as i64;
    let low = (al as u32 * ml as u32) as i64;
    (high << 32) + (middle << 16) + low
}

/// Requantises an accumulator: `round(acc * m / 2^32)` (half up: `(acc * m + 2^31) >> 32` in
/// `i64`, a Cortex-M4's `SMMULR`), clamped into `[lo, hi]` (plain comparisons: `Ord::clamp`
/// would link a panic for `lo > hi`).
///
/// `m` is the requantisation scale times `2^32`, in `[0, 2^31)`; the multiplier's own rounding
/// moves the result by less than a quarter of a step for any `|acc| < 2^31`.
///
/// ```
/// assert_eq!(armflow_dsp::requantize(1 << 20, 1 << 12, 0, 255), 1);
/// assert_eq!(armflow_dsp::requantize(3, i32::MAX, -10, 10), 1); // 1.4999...
/// assert_eq!(armflow_dsp::requantize(1 << 30, i32::MAX, -10, 10), 10);
/// ```
#[inline(always)]
pub const fn requantize(acc: i32, m: i32, lo: i32, hi: i32) -> i32 {
    #[cfg(not(armflow_dsp_halves))]
    let p = acc as i64 * m as i64;
    #[cfg(armflow_dsp_halves)]
    let p = product_by_halves(acc, m);
    let v = ((p + (1 << 31)) >> 32) as i32;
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
    use super::product_by_halves;

    /// The halves give the 64-bit product for the extremes and for a million pseudo-random
    /// pairs (`SplitMix64`).
    #[test]
    fn the_halves_give_the_64_bit_product() {
        let edges = [
            i32::MIN,
            i32::MIN + 1,
            -65537,
            -65536,
            -1,
            0,
            1,
            65535,
            65536,
            i32::MAX,
        ];
        for a in edges {
            for m in edges {
                assert_eq!(product_by_halves(a, m), a as i64 * m as i64, "{a} {m}");
            }
        }
        let mut z = 0x1234_5678_u64;
        for _ in 0..1_000_000 {
            z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut x = z;
            x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            x ^= x >> 31;
            let (a, m) = (x as i32, (x >> 32) as i32);
            assert_eq!(product_by_halves(a, m), a as i64 * m as i64, "{a} {m}");
        }
    }
}
