//! Chooses the assembly kernel for targets with the Arm DSP extension. Stable Rust does not
//! expose Arm target features to `cfg`, so the target's name decides, as the `cortex-m` crate's
//! build script does: ARMv7E-M (Cortex-M4, M7), where the extension is always present. (On
//! ARMv8-M Mainline it is optional, so those targets run the plain-Rust model.)
fn main() {
    println!("cargo:rustc-check-cfg=cfg(armflow_dsp_asm)");
    println!("cargo:rerun-if-changed=build.rs");
    let target = std::env::var("TARGET").unwrap_or_default();
    if target.starts_with("thumbv7em") {
        println!("cargo:rustc-cfg=armflow_dsp_asm");
    }
}
