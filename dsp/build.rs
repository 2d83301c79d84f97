//! Chooses the assembly kernel for targets with the Arm DSP extension. Stable Rust does not
//! expose Arm target features to `cfg`, so the target's name decides, as the `cortex-m` crate's
//! build script does: ARMv7E-M (Cortex-M4, M7), where the extension is always present. (On
//! ARMv8-M Mainline it is optional, so those targets run the plain-Rust model.) On ARMv6-M
//! and ARMv8-M Baseline (Cortex-M0, M0+, M23), which have no 32 x 32 -> 64-bit multiply, the
//! requantisation forms its product from 16-bit halves instead of calling the compiler's
//! 64-bit multiply routine (`armflow_dsp_halves`; the same bits).
fn main() {
    println!("cargo:rustc-check-cfg=cfg(armflow_dsp_asm)");
    println!("cargo:rustc-check-cfg=cfg(armflow_dsp_halves)");
    println!("cargo:rerun-if-changed=build.rs");
    let target = std::env::var("TARGET").unwrap_or_default();
    if target.starts_with("thumbv7em") {
        println!("cargo:rustc-cfg=armflow_dsp_asm");
    }
    if target.starts_with("thumbv6m") || target.starts_with("thumbv8m.base") {
        println!("cargo:rustc-cfg=armflow_dsp_halves");
    }
}
