//! Instruction counting with SysTick.
//!
//! Under `qemu-system-arm -icount shift=0` QEMU's virtual clock advances exactly
//! 1 ns per executed guest instruction, independent of host speed. SysTick
//! with CLKSOURCE = processor clock is driven from that virtual clock at the
//! board's CPU clock, which QEMU fixes at 25 MHz on mps2-an386. So one SysTick
//! tick = 40 ns = 40 instructions: counts are deterministic, but quantised to
//! 40 instructions. (DWT CYCCNT is not implemented by QEMU 7.2: it reads 0.)
//!
//! SysTick is a 24-bit down-counter. We reload it with 0xFF_FFFF, let it wrap,
//! and count wraps in the SysTick exception, giving a 56-bit monotonic tick
//! count (~2.9e18 instructions before overflow).
//! Note: the wrap exception runs 9 instructions every 2^24 ticks (671M
//! instructions); they are included in measurements that span a wrap.
//! Without -icount the virtual clock follows host time: counts are meaningless.

/// QEMU mps2 boards clock the CPU (and so SysTick "core" clock) at 25 MHz.
#[cfg(not(armflow_m0))]
pub const CPU_HZ: u64 = 25_000_000;

/// QEMU's micro:bit (nRF51822) clocks its Cortex-M0 at 16 MHz: one SysTick tick is 62.5
/// instructions under `-icount shift=0`.
#[cfg(armflow_m0)]
pub const CPU_HZ: u64 = 16_000_000;

/// Instructions per SysTick tick: with `-icount shift=0` one instruction is 1 ns, so 1e9 /
/// 25e6 = 40 on mps2 and 62.5 on the micro:bit (which [`ticks_to_insns`] keeps exact to the
/// instruction). For shift=N, one instruction takes 2^N ns: divide by 2^N (prefer shift=0).
/// Convert SysTick ticks (measured at `-icount shift=0`) to instructions (rounded down).
pub const fn ticks_to_insns(ticks: u64) -> u64 {
    ticks * 1000 / (CPU_HZ / 1_000_000)
}

/// Combine a wrap count and a SysTick current-value reading into a monotonic tick
/// count. `cvr` counts *down* from `reload` to 0, then reloads.
pub const fn combine(wraps: u32, cvr: u32, reload: u32) -> u64 {
    wraps as u64 * (reload as u64 + 1) + (reload - cvr) as u64
}

#[cfg(target_os = "none")]
pub use hw::*;

#[cfg(target_os = "none")]
mod hw {
    use super::combine;
    use core::sync::atomic::{AtomicU32, Ordering};
    use cortex_m::peripheral::{SCB, SYST, syst::SystClkSource};
    use cortex_m_rt::exception;

    /// SysTick reload value: full 24-bit range.
    const RELOAD: u32 = 0x00FF_FFFF;

    /// Number of SysTick wraps since [`init`].
    static WRAPS: AtomicU32 = AtomicU32::new(0);

    #[exception]
    fn SysTick() {
        // ARMv6-M has no atomic read-modify-write; the handler is the only writer, so a load
        // and a store are enough on one core.
        WRAPS.store(
            WRAPS.load(Ordering::Relaxed).wrapping_add(1),
            Ordering::Relaxed,
        );
    }

    /// Start SysTick free-running from the core clock with the wrap interrupt on.
    /// Takes ownership of SYST so nothing else can reprogram it.
    pub fn init(mut syst: SYST) {
        syst.disable_counter();
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(RELOAD);
        syst.clear_current();
        syst.enable_interrupt();
        syst.enable_counter();
        // After clear_current() CVR reads 0 until the first tick reloads it; that
        // 0 -> RELOAD step is not a wrap (no exception), so don't hand out
        // timestamps before it or time would appear to run backwards.
        while SYST::get_current() == 0 {}
    }

    /// Current monotonic tick count. Each tick = 40 instructions at `-icount shift=0`.
    #[inline(always)]
    pub fn now() -> u64 {
        loop {
            let w1 = WRAPS.load(Ordering::Relaxed);
            let cvr = SYST::get_current();
            let w2 = WRAPS.load(Ordering::Relaxed);
            // If the counter wrapped but the exception has not run yet, CVR has
            // already reloaded while WRAPS is stale: retry until the handler ran.
            if w1 == w2 && !SCB::is_pendst_pending() {
                return combine(w1, cvr, RELOAD);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn combine_is_monotonic_across_wrap() {
        let r = 0x00FF_FFFF;
        assert_eq!(combine(0, r, r), 0);
        assert_eq!(combine(0, 0, r), r as u64);
        assert_eq!(combine(1, r, r), r as u64 + 1);
    }
    #[test]
    fn tick_conversion() {
        assert_eq!(ticks_to_insns(25), 1000);
    }
}
