//! HardFault handler: the default one in cortex-m-rt is `loop {}`, which makes
//! QEMU hang silently. This one prints the stacked registers and the fault
//! status registers over semihosting, then exits QEMU with the library's `status::HARD_FAULT`.
use armflow_firmware_sim::status::HARD_FAULT;
use core::fmt::Write;
#[cfg(not(armflow_m0))]
use cortex_m::peripheral::SCB;
use cortex_m_rt::{ExceptionFrame, exception};
use cortex_m_semihosting::hio;

#[exception]
unsafe fn HardFault(ef: &ExceptionFrame) -> ! {
    // A fresh handle instead of hprintln!: no shared state (the fault may have
    // hit in the middle of an hprintln!) and no panic path.
    #[cfg(armflow_m0)]
    if let Ok(mut out) = hio::hstdout() {
        // ARMv6-M has no fault status registers: the stacked registers are all there is.
        let _ = writeln!(
            out,
            "HARDFAULT pc={:#010x} lr={:#010x} xpsr={:#010x}",
            ef.pc(),
            ef.lr(),
            ef.xpsr(),
        );
    }
    #[cfg(not(armflow_m0))]
    if let Ok(mut out) = hio::hstdout() {
        // SAFETY: read-only access to the SCB fault status registers.
        let scb = unsafe { &*SCB::PTR };
        let _ = writeln!(
            out,
            "HARDFAULT pc={:#010x} lr={:#010x} xpsr={:#010x} HFSR={:#010x} CFSR={:#010x} MMFAR={:#010x} BFAR={:#010x}",
            ef.pc(),
            ef.lr(),
            ef.xpsr(),
            scb.hfsr.read(),
            scb.cfsr.read(),
            scb.mmfar.read(),
            scb.bfar.read()
        );
    }
    crate::exit::with_code(u32::from(HARD_FAULT))
}
