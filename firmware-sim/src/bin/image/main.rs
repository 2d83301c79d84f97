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
//! Built with `ARMFLOW_IMAGE_GOALS` (a CSV of pose or position goals) and goal-conditioned
//! weights of that goal kind, the image serves reach requests for those goals instead of
//! running ticks (`reach_run.rs`).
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
#[cfg(all(target_os = "none", armflow_reach))]
mod reach_run;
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
    use armflow_firmware_sim::controller::{Budget, Controller, Handoff, Probe, Stats, TickError};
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

    // Built with `ARMFLOW_SCREEN`: the screen's architecture and parameters, in flash.
    #[cfg(armflow_screen)]
    include!(concat!(env!("OUT_DIR"), "/screen.rs"));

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

    impl ImageProbe {
        /// Nothing measured, nothing kept.
        const fn new() -> Self {
            Self {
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
            }
        }
    }

    /// The telemetry sinks: the digest of every frame, and the last frame (read back).
    type Sink = (DigestSink, LastFrame);

    /// Writes to the semihosting output; its errors leave nothing sensible to do, so they are
    /// ignored.
    macro_rules! say { ($out:expr, $($t:tt)*) => { let _ = write!($out, $($t)*); } }

    // Built with goals, the reach run ends the image before the ticks, which are then
    // unreachable (and left out of the flash by the optimiser).
    #[entry]
    #[cfg_attr(armflow_reach, allow(unreachable_code))]
    fn main() -> ! {
        let Ok(mut out) = hio::hstdout() else {
            exit::failure()
        };
        let Some(p) = Peripherals::take() else {
            exit::failure()
        };
        icount::init(p.SYST);
        let mut sink: Sink = (DigestSink::default(), LastFrame::default());

        let scene = scene_or_exit(&mut out);
        // The weights must be for this arm's joint limits; the planar arm has none.
        let limits = scene.joint_limits();

        let boot_start = icount::now();
        let booted = boot_model(&limits);
        let boot_insns = icount::ticks_to_insns(icount::now() - boot_start);
        let (model, sampler) = booted_or_exit(booted, &mut sink, &mut out);
        let header = armflow_firmware_sim::boot::read_any_header(built::BLOB);
        let crc = header.map_or(0, |h| h.crc);
        let params = header.map_or(0, |h| h.arch.param_count());
        emit(
            &mut sink,
            &run::booted(model.arch(), params, sampler.nfe(), crc),
        );
        let mut probe = ImageProbe::new();
        let overhead_milli = measure_overhead(&mut probe);
        // Built with goals: the reach run replaces the ticks (a goal model needs its goal).
        #[cfg(armflow_reach)]
        crate::reach_run::run_and_exit(
            &model,
            &scene,
            (sampler, model.arch().goal),
            (overhead_milli, boot_insns),
            &mut out,
        );

        #[cfg(not(armflow_screen))]
        let mut controller = Controller::new(
            &model,
            &scene,
            sampler,
            Prng::seed_from_u64(built::SEED),
            Budget::default(),
        );
        // Built with a screen: every draw is put to it before the exact check.
        #[cfg(armflow_screen)]
        let mut controller = {
            let Ok(screen) =
                armflow_core::screen::Screen::<_, JOINTS>::new(SCREEN_ARCH, &SCREEN_WEIGHTS[..])
            else {
                say!(out, "screen refused\n");
                exit::with_code(u32::from(UNUSABLE_INPUT))
            };
            Controller::new(
                &model,
                &scene,
                sampler,
                Prng::seed_from_u64(built::SEED),
                Budget::default(),
            )
            .with_gate(screen)
        };
        let base = stack::repaint_below_sp();
        run::run(&mut controller, built::TICKS, &mut sink, &mut probe);
        let loop_stack = stack::high_water_bytes().saturating_sub(base);
        let stack_peak = stack::high_water_bytes();

        let baseline = Baseline::measure(&scene);
        let stats = *controller.stats();
        let decoded = telemetry_stats_or_exit(&sink, &stats, &mut out);
        let report = Report {
            costs: Costs::of(&probe, overhead_milli, &stats),
            baseline,
            overhead_milli,
            boot_insns,
            stack_peak,
            loop_stack,
            params,
            nfe: sampler.nfe(),
        };
        write_report(&mut out, &probe, &decoded, &sink.0, &report);
        exit::success()
    }

    /// The baked scene's collision check; a refused scene is reported and ends the run with
    /// `UNUSABLE_INPUT`.
    fn scene_or_exit(out: &mut hio::HostStream) -> built::Check {
        match built::check::<OBSTACLE_CAPACITY>() {
            Ok(s) => s,
            Err(e) => {
                say!(out, "scene refused: {e}\n{{\"error\":");
                let _ = write_json_str(out, &e);
                // Spelled out rather than formatted, so the image's code and flash size stay as
                // they were; the assertion ties the text to the constant.
                const _: () = assert!(UNUSABLE_INPUT == 64);
                say!(out, ",\"error_code\":64}}\n");
                exit::with_code(u32::from(UNUSABLE_INPUT))
            }
        }
    }

    /// The booted model and sampler; refused weights are reported (through a telemetry frame,
    /// whose code is the one printed) and end the run with the boot error's code.
    fn booted_or_exit<M>(
        booted: Result<(M, Sampler), BootError>,
        sink: &mut Sink,
        out: &mut hio::HostStream,
    ) -> (M, Sampler) {
        match booted {
            Ok(m) => m,
            Err(e) => {
                emit(sink, &Frame::BootFailed { code: e.code() });
                let code = match sink.1.decode() {
                    Some(Ok(Frame::BootFailed { code })) => code,
                    _ => e.code(),
                };
                say!(out, "boot failed: error code {code}: {e}\n{{\"error\":");
                let _ = write_json_str(out, &e);
                say!(out, ",\"error_code\":{code}}}\n");
                exit::with_code(u32::from(code))
            }
        }
    }

    /// The cost of a pair of readings with nothing between them, as the controller takes them
    /// around a draw: subtracted from every span (mean of many, in 1/1000 instruction).
    fn measure_overhead(probe: &mut ImageProbe) -> u64 {
        const CALIBRATION: u64 = 1000;
        let mut empty = 0;
        for _ in 0..CALIBRATION {
            let a = probe.now();
            let b = probe.now();
            empty += b - a;
        }
        icount::ticks_to_insns(empty) * 1000 / CALIBRATION
    }

    /// The classical baseline, measured the same way: uniform rejection sampling with the same
    /// exact check until `BASELINE` draws are free.
    struct Baseline {
        draws: u64,
        fnv: u64,
        per_valid: u64,
    }

    impl Baseline {
        fn measure(scene: &built::Check) -> Self {
            let mut rng = Prng::seed_from_u64(run::rejection_seed(built::SEED));
            let base_start = icount::now();
            let (draws, fnv) = run::rejection::<_, _, JOINTS>(scene, &mut rng, built::BASELINE);
            let ticks = icount::now() - base_start;
            let milli = icount::ticks_to_insns(ticks) * 1000;
            let per_valid = milli / u64::from(built::BASELINE.max(1)) / 1000;
            Self {
                draws,
                fnv,
                per_valid,
            }
        }
    }

    /// The statistics decoded from the last telemetry frame, which must be the loop's; else the
    /// run ends with `TELEMETRY_MISMATCH`.
    fn telemetry_stats_or_exit(sink: &Sink, stats: &Stats, out: &mut hio::HostStream) -> Stats {
        let decoded = match sink.1.decode() {
            Some(Ok(Frame::Stats(s))) => s,
            _ => {
                say!(
                    out,
                    "telemetry: the last frame is not a statistics report\n"
                );
                exit::with_code(u32::from(TELEMETRY_MISMATCH))
            }
        };
        if decoded != *stats {
            say!(out, "telemetry disagrees with the loop\n");
            exit::with_code(u32::from(TELEMETRY_MISMATCH))
        }
        decoded
    }

    /// The probe's spans in instructions, with the readings' overhead taken off: means in
    /// 1/1000 instruction (`_milli`), maxima and the tick mean in whole instructions.
    struct Costs {
        per_sample_milli: u64,
        tick_max: u64,
        tick_mean: u64,
        per_check_milli: u64,
        per_free_milli: u64,
        check_max: u64,
    }

    impl Costs {
        fn of(probe: &ImageProbe, overhead_milli: u64, stats: &Stats) -> Self {
            // A span's mean over its `n` readings in 1/1000 instruction, and its largest
            // reading in instructions, each less the readings' overhead.
            let mean_milli = |ticks: u64, n: u64| {
                (icount::ticks_to_insns(ticks) * 1000).saturating_sub(n * overhead_milli) / n.max(1)
            };
            let max =
                |ticks: u64| icount::ticks_to_insns(ticks).saturating_sub(overhead_milli / 1000);
            Self {
                per_sample_milli: mean_milli(probe.sample_ticks, probe.draws),
                tick_max: max(probe.tick_max),
                tick_mean: icount::ticks_to_insns(probe.tick_total) / u64::from(stats.ticks.max(1)),
                per_check_milli: mean_milli(probe.check_ticks, probe.checks),
                per_free_milli: mean_milli(probe.free_ticks, probe.free_checks),
                check_max: max(probe.check_max),
            }
        }
    }

    /// What the report adds to the loop's statistics.
    struct Report {
        costs: Costs,
        baseline: Baseline,
        /// The cost of an empty pair of readings, in 1/1000 instruction.
        overhead_milli: u64,
        boot_insns: u64,
        stack_peak: usize,
        loop_stack: usize,
        params: usize,
        nfe: u32,
    }

    /// The two report lines: the kept draws' bits, then the statistics and measurements.
    fn write_report(
        out: &mut hio::HostStream,
        probe: &ImageProbe,
        decoded: &Stats,
        digest: &DigestSink,
        report: &Report,
    ) {
        let Report {
            costs:
                Costs {
                    per_sample_milli,
                    tick_max,
                    tick_mean,
                    per_check_milli,
                    per_free_milli,
                    check_max,
                },
            baseline:
                Baseline {
                    draws: rejection_draws,
                    fnv: rejection_fnv,
                    per_valid: rejection_per_valid,
                },
            overhead_milli,
            boot_insns,
            stack_peak,
            loop_stack,
            params,
            nfe,
        } = *report;
        say!(out, "{{");
        let _ = write_hex_list(out, "samples_hex", &probe.first[..probe.kept]);
        say!(out, "}}\n{{");
        let first = &probe.first[..probe.kept.min(8)];
        let _ = write_common_fields(out, decoded, first, digest);
        say!(
            out,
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
            nfe,
            built::SEED,
            built::SCENE_KIND,
            built::QUANTIZED,
            CPU,
            built::BASELINE,
        );
    }
}
