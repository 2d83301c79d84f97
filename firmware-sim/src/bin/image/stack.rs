//! Peak stack measurement by painting.
//!
//! cortex-m-rt's `paint-stack` feature fills `[_stack_end, _stack_start)` with
//! [`PAINT`] in the Reset handler, in assembly, before `main` has a frame (the
//! only point where painting the *whole* stack is sound). `_stack_end` is the
//! end of .bss/.uninit (= `__sheap`), `_stack_start` the top of RAM.
//!
//! [`high_water_bytes`] scans upward from `_stack_end` for the first word that
//! is no longer paint: everything above it has been used at some point.
//! [`repaint_below_sp`] re-paints the unused part so a following workload can be
//! measured on its own (peak = high-water after − SP-relative baseline).
//!
//! Caveat: a frame that is reserved but never written (e.g. a `MaybeUninit`
//! buffer), or written with 0xCCCCCCCC, is invisible; results are a lower bound.

/// Value cortex-m-rt paints with (== `cortex_m_rt::STACK_PAINT_VALUE`).
pub const PAINT: u32 = 0xCCCC_CCCC;

/// Number of words at `base[0..words]` (low to high address) that still hold
/// [`PAINT`], counted from the bottom up to the first scrubbed word.
///
/// `inline(always)` and a plain loop so that, in optimised builds, the scan
/// itself pushes nothing below the caller's SP (a frame of its own would scrub
/// paint and set a floor on the measured peak). In unoptimised builds
/// `read_volatile` is a real call and adds a few dozen bytes: measure in release.
///
/// # Safety
/// `base` must be 4-aligned and `base..base+words` readable.
#[inline(always)]
pub unsafe fn untouched_words(base: *const u32, words: usize) -> usize {
    let mut i = 0;
    // SAFETY: i < words, guaranteed readable by the caller.
    while i < words && unsafe { core::ptr::read_volatile(base.add(i)) } == PAINT {
        i += 1;
    }
    i
}

#[cfg(target_os = "none")]
pub use hw::*;

#[cfg(target_os = "none")]
mod hw {
    use super::PAINT;
    use core::ptr;

    // Linker symbols from cortex-m-rt's link.x. Only their *addresses* are used.
    unsafe extern "C" {
        static _stack_start: u32;
        static _stack_end: u32;
    }

    const _: () = assert!(PAINT == cortex_m_rt::STACK_PAINT_VALUE);

    /// (lowest, highest) address of the stack region: `[_stack_end, _stack_start)`.
    #[inline]
    pub fn bounds() -> (usize, usize) {
        // `&raw const` of an extern static is safe (Rust >= 1.82); only reading
        // through it would need `unsafe` (and would be meaningless here).
        let lo = &raw const _stack_end as usize;
        let hi = &raw const _stack_start as usize;
        (lo, hi)
    }

    /// Deepest stack use since reset (or since the last [`repaint_below_sp`]),
    /// in bytes from the top of RAM.
    #[inline(always)]
    pub fn high_water_bytes() -> usize {
        let (lo, hi) = bounds();
        let words = (hi - lo) / 4;
        // SAFETY: [lo, hi) is the stack region defined by the linker script, word
        // aligned (asserted in link.x) and always mapped. Reading stack memory
        // that is not currently part of any frame is fine; volatile keeps the
        // compiler from assuming anything about its contents.
        let untouched = unsafe { super::untouched_words(lo as *const u32, words) };
        (words - untouched) * 4
    }

    /// Re-paint the unused stack below the current SP and return the current
    /// stack depth in bytes. After running a workload,
    /// `high_water_bytes() - baseline` is the extra stack it needed (including
    /// any exception frames pushed while it ran).
    ///
    /// `inline(always)` so SP (and so the baseline) is the *caller's* SP.
    #[inline(always)]
    pub fn repaint_below_sp() -> usize {
        let (lo, hi) = bounds();
        let sp = cortex_m::register::msp::read() as usize & !3;
        let mut p = lo;
        while p < sp {
            // SAFETY: [lo, sp) is below every live frame (AAPCS has no red
            // zone, the compiler never keeps data below SP), word aligned and
            // mapped. An interrupt taken meanwhile pushes its frame below SP;
            // it is dead again once the handler returns, so painting over it
            // (or it scrubbing fresh paint) is harmless.
            unsafe { ptr::write_volatile(p as *mut u32, PAINT) };
            p += 4;
        }
        hi - sp
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn scan() {
        let scan = |w: &[u32]| unsafe { untouched_words(w.as_ptr(), w.len()) };
        assert_eq!(scan(&[PAINT, PAINT, 0, PAINT]), 2);
        assert_eq!(scan(&[1, PAINT]), 0);
        assert_eq!(scan(&[PAINT; 3]), 3);
        assert_eq!(scan(&[]), 0);
    }
}
