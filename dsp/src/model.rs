//! The two DSP instructions the assembly uses, as plain Rust: the portable kernel is built from
//! them, so it follows the assembly's data flow instruction by instruction.
//!
//! # Example
//! ```
//! use armflow_dsp::model::{smlad, sxtb16};
//! assert_eq!(sxtb16(0x80ff_7f01), 0xffff_0001);
//! assert_eq!(smlad(5, 0xffff_0002, 0x0003_0004), 5 + 8 - 3);
//! ```

/// `SXTB16`: bytes 0 and 2 of `v`, sign-extended to the two halfwords.
#[inline(always)]
pub const fn sxtb16(v: u32) -> u32 {
    let lo = v as u8 as i8 as i16 as u16 as u32;
    let hi = (v >> 16) as u8 as i8 as i16 as u16 as u32;
    lo | (hi << 16)
}

/// `SMLAD`: `acc` plus the products of the two signed halfwords of `a` and `b`, wrapping.
#[inline(always)]
pub const fn smlad(acc: i32, a: u32, b: u32) -> i32 {
    let p0 = (a as u16 as i16 as i32) * (b as u16 as i16 as i32);
    let p1 = ((a >> 16) as u16 as i16 as i32) * ((b >> 16) as u16 as i16 as i32);
    acc.wrapping_add(p0).wrapping_add(p1)
}

/// Two `i16` as the word a little-endian load reads.
#[inline(always)]
pub const fn pair(lo: i16, hi: i16) -> u32 {
    lo as u16 as u32 | ((hi as u16 as u32) << 16)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instruction_models() {
        assert_eq!(sxtb16(0x80ff_7f01), 0xffff_0001);
        assert_eq!(sxtb16(0x0000_ff00), 0);
        assert_eq!(sxtb16(0x00ff_0080), 0xffff_ff80);
        assert_eq!(smlad(5, 0xffff_0002, 0x0003_0004), 5 + 8 - 3);
        assert_eq!(smlad(i32::MAX, 0x0000_0001, 0x0000_0001), i32::MIN);
        assert_eq!(pair(-1, 2), 0x0002_ffff);
    }
}
