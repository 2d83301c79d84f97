//! Decimal text for the few numbers the crate's messages print, without `core::fmt`'s float
//! formatting.
//!
//! `{}` of an `f32` links `core`'s shortest-round-trip float printer (Grisu with a Dragon4
//! fallback and their tables): about 19 KB of a Cortex-M4 image, for a handful of error
//! messages. [`Decimal`] prints an `f32` with at most six fraction digits and [`Ratio`] a
//! fraction of two counts the same way, both with integer arithmetic only.
//!
//! # Example
//! ```
//! use armflow_core::decimal::{Decimal, Ratio};
//! assert_eq!(format!("{}", Decimal(2.8973)), "2.8973");
//! assert_eq!(format!("{}", Decimal(-0.5)), "-0.5");
//! assert_eq!(format!("{}", Ratio(977, 1000)), "0.977");
//! assert_eq!(format!("{}", Ratio(1, 3)), "0.333333");
//! ```

use core::fmt;

/// Fraction digits written.
const DIGITS: u32 = 6;

/// `10^DIGITS`.
const SCALE: u64 = 10u64.pow(DIGITS);

/// An `f32` in decimal: the value rounded to six fraction digits, trailing zeros dropped
/// (`0.25`, `-2.8973`, `3`).
///
/// Exact for every value these digits can show; a value whose magnitude is at least `2^32`, or
/// below `5e-7` but not zero, is written as its bits instead (`f32 0x4f800000`), so that no
/// number is printed as a misleading `0`. `NaN`, `inf` and `-inf` are written as such.
///
/// ```
/// use armflow_core::decimal::Decimal;
/// assert_eq!(format!("{}", Decimal(0.1)), "0.1");
/// assert_eq!(format!("{}", Decimal(1e-9)), "f32 0x3089705f");
/// assert_eq!(format!("{}", Decimal(f32::NEG_INFINITY)), "-inf");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decimal(pub f32);

impl fmt::Display for Decimal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v.is_nan() {
            return f.write_str("NaN");
        }
        if v.is_sign_negative() && v != 0.0 {
            f.write_str("-")?;
        }
        let a = f64::from(v.abs());
        if a == f64::INFINITY {
            return f.write_str("inf");
        }
        if a >= 4_294_967_296.0 || (a > 0.0 && a < 5e-7) {
            return write!(f, "f32 {:#010x}", v.abs().to_bits());
        }
        // Exact in f64: below 2^32 times 10^6, the product of an f32 and 10^6 needs 53 bits.
        let scaled = a * SCALE as f64 + 0.5;
        write_fixed(f, scaled as u64)
    }
}

/// `num / den` in decimal, rounded half up to six fraction digits, trailing zeros dropped
/// (`0` when `den` is 0).
///
/// ```
/// use armflow_core::decimal::Ratio;
/// assert_eq!(format!("{}", Ratio(2, 3)), "0.666667");
/// assert_eq!(format!("{}", Ratio(5, 0)), "0");
/// assert_eq!(format!("{}", Ratio(1000, 1000)), "1");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ratio(pub u32, pub u32);

impl fmt::Display for Ratio {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (num, den) = (u64::from(self.0), u64::from(self.1));
        if den == 0 {
            return f.write_str("0");
        }
        // Below 2^32 x 2 x 10^6 + 2^32: no overflow.
        write_fixed(f, (2 * num * SCALE + den) / (2 * den))
    }
}

/// Writes `units / 10^DIGITS` with the fraction's trailing zeros (and a bare point) dropped.
fn write_fixed(f: &mut fmt::Formatter<'_>, units: u64) -> fmt::Result {
    let (whole, mut frac) = (units / SCALE, units % SCALE);
    write!(f, "{whole}")?;
    if frac == 0 {
        return Ok(());
    }
    let mut digits = DIGITS as usize;
    while frac % 10 == 0 {
        frac /= 10;
        digits -= 1;
    }
    write!(f, ".{frac:0digits$}")
}

#[cfg(test)]
mod tests {
    use super::*;
    extern crate std;
    use std::format;

    #[test]
    fn agrees_with_core_float_printing_to_six_digits() {
        for v in [
            0.0f32, 1.0, -1.0, 0.5, 2.8973, -2.8973, 0.001, 123.25, 1e8, 0.375,
        ] {
            let ours = format!("{}", Decimal(v));
            let core = format!("{v:.6}");
            let trimmed = core.trim_end_matches('0').trim_end_matches('.');
            let trimmed = if trimmed == "-0" { "0" } else { trimmed };
            assert_eq!(ours, trimmed, "{v}");
        }
        assert_eq!(format!("{}", Decimal(-0.0)), "0");
        assert_eq!(format!("{}", Decimal(0.9999999)), "1");
        assert_eq!(format!("{}", Decimal(f32::NAN)), "NaN");
        assert_eq!(format!("{}", Decimal(5e9)), "f32 0x4f9502f9");
    }

    #[test]
    fn ratios_round_half_up() {
        assert_eq!(format!("{}", Ratio(1, 2_000_000)), "0.000001");
        assert_eq!(format!("{}", Ratio(1, 2_000_001)), "0");
        assert_eq!(format!("{}", Ratio(u32::MAX, 1)), "4294967295");
        assert_eq!(format!("{}", Ratio(u32::MAX, u32::MAX)), "1");
        assert_eq!(format!("{}", Ratio(999, 1000)), "0.999");
    }
}
