//! The firmware loop as a Cortex-M4F image for QEMU `mps2-an386` (`thumbv7em-none-eabihf`).
//!
//! Builds the scene's collision check baked in at build time (`ARMFLOW_SCENE`: the planar seed
//! scene by default, or a spatial arm such as `scenes/panda-shelf.toml`), boots from the
//! weights embedded at build time (by default the parameters decoded by `build.rs` into a
//! `static` in flash; with feature `ram-weights`, decoded at boot into a RAM copy), checked
//! against the scene's joint count and joint limits, runs [`TICKS`] ticks of the same loop as
//! the host runner with seed [`SEED`], and reports over semihosting:
//!
//! * a line `{"samples_hex":[...]}` with the first [`SAMPLES`] model draws' bits,
//! * as its last line, one JSON object with the host runner's statistics plus the instruction
//!   counts (SysTick under `qemu-system-arm -icount shift=0`: one tick is 40 instructions) and
//!   the peak stack found by painting.
//!
//! Instructions are counted by the probe the controller reads around every model draw
//! (`instructions_per_sample`: the mean draw) and around every collision check of the run, the
//! model's draws' and the fallback's alike (`instructions_per_check`: their mean;
//! `instructions_per_free_check`: the mean of those that found the configuration free, which
//! run the whole test rather than stop at the first contact; `instructions_per_check_max`: the
//! slowest); each span has the cost of an empty pair of readings
//! (`measure_overhead_instructions`) taken off.
//!
//! Exit status (the library's `status` module): 0 after a run; the boot error's code
//! (`BootError::code`; 35 for weights trained for other joint limits than the scene's) when the
//! weights are refused, printed with its message first;
//! `UNUSABLE_INPUT` (64) when the baked scene is refused; `TELEMETRY_MISMATCH` (70) when the
//! last telemetry frame disagrees with the loop; 1 on a panic; `HARD_FAULT` (99) on a hard fault.
//!
//! On the host this file compiles to a stub, so `cargo test --workspace` builds it.
//!
//! [`TICKS`]: armflow_firmware_sim::built::TICKS
//! [`SEED`]: armflow_firmware_sim::built::SEED
//! [`SAMPLES`]: armflow_firmware_sim::built::SAMPLES
#![cfg_attr(target_os = "none", no_std, no_main)]
#![deny(unsafe_code)]

#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "the image is bare-metal: build it with --target thumbv7em-none-eabihf, or run \
         firmware-sim/qemu.sh"
    );
}

#[cfg(target_os = "none")]
#[allow(unsafe_code)]
mod exit;
#[cfg(target_os = "none")]
#[allow(unsafe_code)]
mod fault;
#[cfg(target_os = "none")]
mod icount;
#[cfg(target_os = "none")]
#[allow(unsafe_code)]
mod stack;

#[cfg(target_os = "none")]
mod firmware {
    use crate::{exit, icount, stack};
    use armflow_core::limits::Limits as JointLimits;
    use armflow_core::rng::{Prng, SeedableRng};
    use armflow_core::{CollisionCheck, InferenceError, Sampler};
    use armflow_firmware_sim::boot::BootError;
    use armflow_firmware_sim::built::{self, FirmwareModel, JOINTS, OBSTACLE_CAPACITY};
    use armflow_firmware_sim::controller::{Budget, Controller, Handoff, Probe, TickError};
    use armflow_firmware_sim::run::{self, write_common_fields, write_hex_list, write_json_str};
    use armflow_firmware_sim::status::{TELEMETRY_MISMATCH, UNUSABLE_INPUT};
    use armflow_firmware_sim::telemetry::{DigestSink, Frame, LastFrame, emit};
    use core::fmt::Write;
    use cortex_m::peripheral::Peripherals;
    use cortex_m_rt::entry;
    use cortex_m_semihosting::hio;
    use panic_semihosting as _;

    /// Draws whose bits are kept.
    const KEEP: usize = built::SAMPLES as usize;

    /// The core the image is built for, as the report names it.
    #[cfg(not(armflow_m0))]
    const CPU: &str = "cortex-m4f";
    #[cfg(armflow_m0)]
    const CPU: &str = "cortex-m0";

    /// Where the model's parameters live, as the report names it.
    #[cfg(not(feature = "ram-weights"))]
    const WEIGHTS_IN: &str = "flash";
    #[cfg(feature = "ram-weights")]
    const WEIGHTS_IN: &str = "ram";

    #[cfg(all(not(feature = "ram-weights"), not(armflow_quantized)))]
    include!(concat!(env!("OUT_DIR"), "/weights.rs"));

    /// The quantised flash variant: the model runs from the embedded blob itself, the one copy
    /// of the weights in flash; boot checks the CRC over those bytes.
    #[cfg(all(not(feature = "ram-weights"), armflow_quantized))]
    fn boot_model(
        limits: &JointLimits,
    ) -> Result<(FirmwareModel<&'static [u8]>, Sampler), BootError> {
        armflow_firmware_sim::boot::boot_quantized(built::BLOB, limits)
    }

    /// The quantised RAM variant: the blob copied at boot into a word-aligned static (`.bss`).
    #[cfg(all(feature = "ram-weights", armflow_quantized))]
    fn boot_model(
        limits: &JointLimits,
    ) -> Result<(FirmwareModel<&'static [u8]>, Sampler), BootError> {
        let Some(copy) = cortex_m::singleton!(
            : built::Aligned<{ built::BLOB_LEN }> = built::Aligned([0; built::BLOB_LEN])
        ) else {
            exit::failure()
        };
        copy.0.copy_from_slice(built::BLOB);
        let bytes: &'static [u8] = &copy.0;
        armflow_firmware_sim::boot::boot_quantized(bytes, limits)
    }

    /// The flash variant: no copy; the build decoded the blob, boot checks it again.
    #[cfg(all(not(feature = "ram-weights"), not(armflow_quantized)))]
    fn boot_model(
        limits: &JointLimits,
    ) -> Result<(FirmwareModel<&'static [f32]>, Sampler), BootError> {
        armflow_firmware_sim::boot::boot_prebuilt(
            built::BLOB,
            &WEIGHTS[..],
            built::PREBUILT_CRC,
            limits,
        )
    }

    /// The RAM variant: decoded at boot into a zero-initialised static (`.bss`).
    #[cfg(all(feature = "ram-weights", not(armflow_quantized)))]
    fn boot_model(
        limits: &JointLimits,
    ) -> Result<(FirmwareModel<&'static mut [f32; built::PARAMS]>, Sampler), BootError> {
        let Some(storage) = cortex_m::singleton!(: [f32; built::PARAMS] = [0.0; built::PARAMS])
        else {
            exit::failure()
        };
        armflow_firmware_sim::boot::boot(built::BLOB, storage, limits)
    }

    /// `SysTick` timestamps; sums the draws' and the checks' spans, keeps the worst tick and
    /// check and the first draws.
    struct ImageProbe {
        sample_ticks: u64,
        draws: u64,
        check_ticks: u64,
        checks: u64,
        check_max: u64,
        free_ticks: u64,
        free_checks: u64,
        tick_max: u64,
        tick_total: u64,
        first: [[f32; JOINTS]; KEEP],
        kept: usize,
    }

    impl Probe<JOINTS> for ImageProbe {
        #[inline(always)]
        fn now(&mut self) -> u64 {
            icount::now()
        }
        fn sampled(&mut self, q: &Result<[f32; JOINTS], InferenceError>, start: u64, end: u64) {
            self.sample_ticks += end - start;
            self.draws += 1;
            if let (Ok(q), Some(slot)) = (q, self.first.get_mut(self.kept)) {
                *slot = *q;
                self.kept += 1;
            }
        }
        fn checked(&mut self, _: &[f32; JOINTS], free: bool, start: u64, end: u64) {
            self.check_ticks += end - start;
            self.checks += 1;
            self.check_max = self.check_max.max(end - start);
            if free {
                self.free_ticks += end - start;
                self.free_checks += 1;
            }
        }
        fn ticked(&mut self, _: u32, _: &Result<Handoff<JOINTS>, TickError>, start: u64, end: u64) {
            self.tick_max = self.tick_max.max(end - start);
            self.tick_total += end - start;
        }
    }

    #[entry]
    fn main() -> ! {
        let Ok(mut out) = hio::hstdout() else {
            exit::failure()
        };
        let Some(p) = Peripherals::take() else {
            exit::failure()
        };
        // Semihosting output errors leave nothing sensible to do: ignore them.
        macro_rules! say { ($($t:tt)*) => { let _ = write!(out, $($t)*); } }
        icount::init(p.SYST);
        let mut sink = (DigestSink::default(), LastFrame::default());

        let scene = match built::check::<OBSTACLE_CAPACITY>() {
            Ok(s) => s,
            Err(e) => {
                say!("scene refused: {e}\n{{\"error\":");
                let _ = write_json_str(&mut out, &e);
                // Spelled out rather than formatted, so the image's code and flash size stay as
                // they were; the assertion ties the text to the constant.
                const _: () = assert!(UNUSABLE_INPUT == 64);
                say!(",\"error_code\":64}}\n");
                exit::with_code(u32::from(UNUSABLE_INPUT))
            }
        };
        // The weights must be for this arm's joint limits; the planar arm has none.
        let limits = scene.joint_limits();

        let boot_start = icount::now();
        let booted = boot_model(&limits);
        let boot_insns = icount::ticks_to_insns(icount::now() - boot_start);
        let (model, sampler) = match booted {
            Ok(m) => m,
            Err(e) => {
                emit(&mut sink, &Frame::BootFailed { code: e.code() });
                let code = match sink.1.decode() {
                    Some(Ok(Frame::BootFailed { code })) => code,
                    _ => e.code(),
                };
                say!("boot failed: error code {code}: {e}\n{{\"error\":");
                let _ = write_json_str(&mut out, &e);
                say!(",\"error_code\":{code}}}\n");
                exit::with_code(u32::from(code))
            }
        };
        let header = armflow_firmware_sim::boot::read_any_header(built::BLOB);
        let crc = header.map_or(0, |h| h.crc);
        let params = header.map_or(0, |h| h.arch.param_count());
        emit(
            &mut sink,
            &run::booted(model.arch(), params, sampler.nfe(), crc),
        );
        let mut probe = ImageProbe {
            sample_ticks: 0,
            draws: 0,
            check_ticks: 0,
            checks: 0,
            check_max: 0,
            free_ticks: 0,
            free_checks: 0,
            tick_max: 0,
            tick_total: 0,
            first: [[0.0; JOINTS]; KEEP],
            kept: 0,
        };
        // The cost of a pair of readings with nothing between them, as the controller takes
        // them around a draw: subtracted from every span (mean of many, in 1/1000 instruction).
        const CALIBRATION: u64 = 1000;
        let mut empty = 0;
        for _ in 0..CALIBRATION {
            let a = probe.now();
            let b = probe.now();
            empty += b - a;
        }
        let overhead_milli = icount::ticks_to_insns(empty) * 1000 / CALIBRATION;

        let mut controller = Controller::new(
            &model,
            &scene,
            sampler,
            Prng::seed_from_u64(built::SEED),
            Budget::default(),
        );
        let base = stack::repaint_below_sp();
        run::run(&mut controller, built::TICKS, &mut sink, &mut probe);
        let loop_stack = stack::high_water_bytes().saturating_sub(base);
        let stack_peak = stack::high_water_bytes();

        // The classical baseline, measured the same way: uniform rejection sampling with the
        // same exact check until BASELINE draws are free.
        let mut rng = Prng::seed_from_u64(run::rejection_seed(built::SEED));
        let base_start = icount::now();
        let (rejection_draws, rejection_fnv) =
            run::rejection::<_, _, JOINTS>(&scene, &mut rng, built::BASELINE);
        let rejection_ticks = icount::now() - base_start;
        let rejection_milli = icount::ticks_to_insns(rejection_ticks) * 1000;
        let rejection_per_valid = rejection_milli / u64::from(built::BASELINE.max(1)) / 1000;

        let stats = *controller.stats();
        // The report's statistics are the ones decoded from the last telemetry frame.
        let decoded = match sink.1.decode() {
            Some(Ok(Frame::Stats(s))) => s,
            _ => {
                say!("telemetry: the last frame is not a statistics report\n");
                exit::with_code(u32::from(TELEMETRY_MISMATCH))
            }
        };
        if decoded != stats {
            say!("telemetry disagrees with the loop\n");
            exit::with_code(u32::from(TELEMETRY_MISMATCH))
        }
        let draws = probe.draws.max(1);
        let sample_milli = icount::ticks_to_insns(probe.sample_ticks) * 1000;
        let per_sample_milli = sample_milli.saturating_sub(probe.draws * overhead_milli) / draws;
        let tick_max = icount::ticks_to_insns(probe.tick_max).saturating_sub(overhead_milli / 1000);
        let tick_mean = icount::ticks_to_insns(probe.tick_total) / u64::from(stats.ticks.max(1));
        let check_milli = icount::ticks_to_insns(probe.check_ticks) * 1000;
        let per_check_milli =
            check_milli.saturating_sub(probe.checks * overhead_milli) / probe.checks.max(1);
        let free_milli = icount::ticks_to_insns(probe.free_ticks) * 1000;
        let per_free_milli = free_milli.saturating_sub(probe.free_checks * overhead_milli)
            / probe.free_checks.max(1);
        let check_max =
            icount::ticks_to_insns(probe.check_max).saturating_sub(overhead_milli / 1000);

        say!("{{");
        let _ = write_hex_list(&mut out, "samples_hex", &probe.first[..probe.kept]);
        say!("}}\n{{");
        let first = &probe.first[..probe.kept.min(8)];
        let _ = write_common_fields(&mut out, &decoded, first, &sink.0);
        say!(
            ",\"instructions_per_sample\":{},\"instructions_per_check\":{},\
             \"instructions_per_free_check\":{},\"instructions_per_check_max\":{check_max},\"instructions_per_tick_max\":{tick_max},\
             \"instructions_per_tick_mean\":{tick_mean},\"measure_overhead_instructions\":{}.{:03},\
             \"boot_instructions\":{boot_insns},\"stack_peak_bytes\":{stack_peak},\"loop_stack_bytes\":{loop_stack},\
             \"heap_allocations\":0,\"weights_in\":\"{WEIGHTS_IN}\",\"params\":{params},\
             \"nfe_per_sample\":{},\"seed\":{},\"scene_kind\":\"{}\",\"joints\":{JOINTS},\
             \"quantized\":{},\"cpu\":\"{}\",\"rejection_valid\":{},\"rejection_draws\":{rejection_draws},\
             \"rejection_fnv\":\"{rejection_fnv:016x}\",\
             \"rejection_instructions_per_valid\":{rejection_per_valid}}}\n",
            per_sample_milli / 1000,
            per_check_milli / 1000,
            per_free_milli / 1000,
            overhead_milli / 1000,
            overhead_milli % 1000,
            sampler.nfe(),
            built::SEED,
            built::SCENE_KIND,
            built::QUANTIZED,
            CPU,
            built::BASELINE,
        );
        exit::success()
    }
}
