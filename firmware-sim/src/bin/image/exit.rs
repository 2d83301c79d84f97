//! Terminating QEMU with an exit status via Arm semihosting.
//!
//! * `SYS_EXIT` (0x18) on A32/T32 only carries a *reason*; QEMU maps
//!   `ADP_Stopped_ApplicationExit` to exit code 0 and anything else to 1.
//!   That is what `cortex_m_semihosting::debug::exit(EXIT_SUCCESS/EXIT_FAILURE)`
//!   and `panic-semihosting`'s `exit` feature use.
//! * `SYS_EXIT_EXTENDED` (0x20) takes a (reason, subcode) block and QEMU
//!   returns `subcode` as its process exit code, so arbitrary codes are possible.
//!
//! Without a debugger/QEMU attached, these BKPTs would HardFault/lock up a real
//! chip: this module is for the simulator image only.
use cortex_m_semihosting::debug::{self, EXIT_FAILURE, EXIT_SUCCESS};

const SYS_EXIT_EXTENDED: usize = 0x20;
const ADP_STOPPED_APPLICATION_EXIT: usize = 0x20026;

/// Exit QEMU with status 0.
pub fn success() -> ! {
    debug::exit(EXIT_SUCCESS);
    halt()
}

/// Exit QEMU with status 1.
pub fn failure() -> ! {
    debug::exit(EXIT_FAILURE);
    halt()
}

/// Exit QEMU with an arbitrary status (the host sees `code & 0xff`).
pub fn with_code(code: u32) -> ! {
    let block = [ADP_STOPPED_APPLICATION_EXIT, code as usize];
    // SAFETY: semihosting call with a valid parameter block that outlives it.
    unsafe { cortex_m_semihosting::syscall(SYS_EXIT_EXTENDED, &block) };
    halt()
}

/// Only reached if no semihosting host handled the exit.
fn halt() -> ! {
    loop {
        cortex_m::asm::wfi();
    }
}
