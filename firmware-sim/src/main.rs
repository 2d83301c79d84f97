//! The host runner: the firmware loop on the host, with the weights and the scene the build
//! embeds (the shipped weights and the seed scene by default) unless told otherwise. It decodes
//! its own telemetry, re-checks every configuration it handed on (against the collision check
//! and the joint limits), counts heap allocations around the loop, and prints the statistics.
//!
//! ```text
//! cargo run --release -p armflow-firmware-sim -- [--weights W] [--scene SCENE.toml]
//!     [--ticks N] [--seed S] [--samples K] [--json]
//! ```
//!
//! A `--scene` file is read and checked by `armflow-scene-file`, so it is refused with the same
//! one-line message the trainer gives. It may be planar or spatial, whichever the build's
//! scene is, as long as its arm has the build's joint count; weights trained for other joint
//! limits than the scene's are refused at boot (code 35).
//!
//! Exit status (the library's `status` module): 0 after a run, the boot error's code (see
//! `BootError::code`) when the weights are refused, [`UNUSABLE_INPUT`] (64) for an unusable
//! scene or argument, [`TELEMETRY_MISMATCH`] (70) when the telemetry disagrees with the loop.
#![deny(unsafe_code)]

use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::screen::{Screen, format as screen_format};
use armflow_core::{ArmScene, CollisionCheck, InferenceError, Limits, Sampler};
use armflow_firmware_sim::boot::{self, read_any_header};
use armflow_firmware_sim::built::{self, FirmwareModel, JOINTS};
use armflow_firmware_sim::controller::{Budget, Controller, Handoff, Probe, Stats, TickError};
use armflow_firmware_sim::run::{self, write_common_fields, write_json_str};
use armflow_firmware_sim::status::{TELEMETRY_MISMATCH, UNUSABLE_INPUT};
use armflow_firmware_sim::telemetry::{DigestSink, Frame, FrameDecoder, emit};
use armflow_scene_file::{MAX_OBSTACLES, SceneSpec};
use clap::Parser;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Counts heap allocations, to show the loop makes none.
#[allow(unsafe_code)]
mod counting {
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::sync::atomic::{AtomicU64, Ordering};

    /// Allocations (including reallocations) made so far by any thread.
    pub static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

    /// The system allocator with a counter.
    pub struct Counting;

    // SAFETY: every call is forwarded unchanged to the system allocator.
    unsafe impl GlobalAlloc for Counting {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
            // SAFETY: the caller's contract is the system allocator's.
            unsafe { System.alloc(layout) }
        }
        unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
            // SAFETY: as above.
            unsafe { System.alloc_zeroed(layout) }
        }
        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
            // SAFETY: as above.
            unsafe { System.realloc(ptr, layout, new_size) }
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            // SAFETY: as above.
            unsafe { System.dealloc(ptr, layout) }
        }
    }

    #[global_allocator]
    static GLOBAL: Counting = Counting;

    /// Allocations so far.
    pub fn count() -> u64 {
        ALLOCATIONS.load(Ordering::Relaxed)
    }
}

/// Runs the firmware loop on the host and prints its statistics.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// Weight file (default: the blob the firmware embeds).
    #[arg(long)]
    weights: Option<PathBuf>,
    /// Scene TOML (default: the seed scene the firmware is built for).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// A collision screen (`armflow screen`) every model draw is put to before the exact check
    /// (the image's `ARMFLOW_SCREEN`).
    #[arg(long)]
    screen: Option<PathBuf>,
    /// Ticks to run.
    #[arg(long, default_value_t = built::TICKS)]
    ticks: u32,
    /// Generator seed.
    #[arg(long, default_value_t = built::SEED)]
    seed: u64,
    /// Model draws whose f32 bits are reported as `first_samples_hex`.
    #[arg(long, default_value_t = 8)]
    samples: usize,
    /// Free configurations the rejection baseline draws after the loop (as the image does).
    #[arg(long, default_value_t = built::BASELINE)]
    baseline: u32,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// Times the loop in nanoseconds and keeps the first draws, in storage reserved up front.
struct HostProbe {
    base: Instant,
    first: Vec<[f32; JOINTS]>,
    keep: usize,
    tick_ns: Vec<u64>,
    sample_ns: u64,
    check_ns: u64,
    checks: u64,
}

impl HostProbe {
    /// A probe keeping the first `keep` draws, with room for `ticks` tick timings.
    fn new(keep: usize, ticks: u32) -> Self {
        Self {
            base: Instant::now(),
            first: Vec::with_capacity(keep),
            keep,
            tick_ns: Vec::with_capacity(ticks as usize),
            sample_ns: 0,
            check_ns: 0,
            checks: 0,
        }
    }
}

impl Probe<JOINTS> for HostProbe {
    fn now(&mut self) -> u64 {
        self.base.elapsed().as_nanos() as u64
    }
    fn sampled(&mut self, q: &Result<[f32; JOINTS], InferenceError>, start: u64, end: u64) {
        self.sample_ns += end - start;
        if let Ok(q) = q
            && self.first.len() < self.keep
        {
            self.first.push(*q);
        }
    }
    fn checked(&mut self, _: &[f32; JOINTS], _: bool, start: u64, end: u64) {
        self.check_ns += end - start;
        self.checks += 1;
    }
    fn ticked(&mut self, _: u32, _: &Result<Handoff<JOINTS>, TickError>, start: u64, end: u64) {
        if self.tick_ns.len() < self.tick_ns.capacity() {
            self.tick_ns.push(end - start);
        }
    }
}

/// What the telemetry receiver saw.
#[derive(Default)]
struct Received {
    handoffs: u64,
    colliding: u64,
    outside_limits: u64,
    tick_failures: u64,
    bad_frames: u64,
    last_stats: Option<Stats>,
}

impl Received {
    /// Counts one decoded frame; a handed-on configuration is checked against `scene` and its
    /// joint limits again.
    fn take(&mut self, frame: Result<Frame, postcard::Error>, scene: &HostScene, limits: &Limits) {
        match frame {
            Ok(Frame::Handoff { q, .. }) => {
                self.handoffs += 1;
                let q: [f32; JOINTS] = core::array::from_fn(|i| q[i]);
                if !scene.is_free(&q) {
                    self.colliding += 1;
                }
                if !limits.contains(&q) {
                    self.outside_limits += 1;
                }
            }
            Ok(Frame::TickFailed { .. }) => self.tick_failures += 1,
            Ok(Frame::Stats(s)) => self.last_stats = Some(s),
            Ok(_) => {}
            Err(_) => self.bad_frames += 1,
        }
    }
}

/// An error that ends the run, with its exit status.
struct Fail(u8, String);

/// The screen file at `path`, decoded by the core for this build's joint count.
fn load_screen(path: &Path) -> Result<Screen<Vec<f32>, JOINTS>, Fail> {
    let name = path.display();
    let bytes = std::fs::read(path)
        .map_err(|e| Fail(UNUSABLE_INPUT, format!("{name}: cannot read: {e}")))?;
    let h = screen_format::read_header(&bytes)
        .map_err(|e| Fail(UNUSABLE_INPUT, format!("{name}: {e}")))?;
    screen_format::decode(&bytes, vec![0.0f32; h.arch.param_count()])
        .map_err(|e| Fail(UNUSABLE_INPUT, format!("{name}: {e}")))
}

/// The collision check of the host runner: an arm of the build's joint count, planar or
/// spatial, among up to as many obstacles as any scene file may hold.
type HostScene = ArmScene<JOINTS, MAX_OBSTACLES>;

/// What a run starts from.
struct Inputs {
    /// The weight file's bytes.
    bytes: Vec<u8>,
    /// The weight file's name, as the report gives it.
    name: String,
    /// The scene the loop validates against.
    scene: HostScene,
}

/// Reads the weights, then the scene (so a missing weight file is reported first).
fn load_inputs(args: &Args) -> Result<Inputs, Fail> {
    let (bytes, name) = load_weights(args.weights.as_deref())?;
    let scene = load_scene(args.scene.as_deref())?;
    Ok(Inputs { bytes, name, scene })
}

/// The weight file at `path`, or the blob the firmware embeds, with its name.
fn load_weights(path: Option<&Path>) -> Result<(Vec<u8>, String), Fail> {
    match path {
        None => Ok((
            built::BLOB.to_vec(),
            "default weights (built in)".to_string(),
        )),
        Some(p) => {
            let name = p.display().to_string();
            let bytes = std::fs::read(p)
                .map_err(|e| Fail(UNUSABLE_INPUT, format!("{name}: cannot read: {e}")))?;
            Ok((bytes, name))
        }
    }
}

/// The scene at `path`, read, checked and built by the scene-file crate (as the trainer builds
/// its check), or the scene the build baked in; refused when its arm does not have the joint
/// count the firmware drives.
fn load_scene(path: Option<&Path>) -> Result<HostScene, Fail> {
    let Some(p) = path else {
        return built::check::<MAX_OBSTACLES>()
            .map(HostScene::from)
            .map_err(|e| Fail(UNUSABLE_INPUT, format!("{}: {e}", built::SCENE_PATH)));
    };
    let name = p.display().to_string();
    let spec = armflow_scene_file::read(p).map_err(|e| Fail(UNUSABLE_INPUT, e.to_string()))?;
    if spec.joints() != JOINTS {
        let what = if matches!(spec, SceneSpec::Planar(_)) {
            "links"
        } else {
            "joints"
        };
        return Err(joint_count(spec.joints(), what));
    }
    spec.build::<JOINTS, MAX_OBSTACLES>()
        .map_err(|e| Fail(UNUSABLE_INPUT, format!("{name}: {e}")))
}

/// The refusal of an arm with `found` links or joints.
fn joint_count(found: usize, what: &str) -> Fail {
    Fail(
        UNUSABLE_INPUT,
        format!("the scene's arm has {found} {what} but this firmware drives {JOINTS} joints"),
    )
}

/// What the loop did.
struct Outcome {
    /// Parameters of the weight file's architecture.
    params: usize,
    /// The sampler the weights name.
    sampler: Sampler,
    /// The loop's own statistics.
    stats: Stats,
    /// What the telemetry receiver decoded.
    received: Received,
    /// The telemetry stream's size and digest.
    digest: DigestSink,
    /// The timings and first draws.
    probe: HostProbe,
    /// Heap allocations made while the loop ran.
    heap_allocations: u64,
    /// The rejection baseline's draws and the digest of its free configurations.
    rejection: (u64, u64),
    /// Its wall time.
    rejection_ns: u64,
}

/// Boots from the weights and runs `args.ticks` ticks, decoding the telemetry as it goes.
fn run_loop(args: &Args, inputs: &Inputs) -> Result<Outcome, Fail> {
    let mut digest = DigestSink::default();
    let mut received = Received::default();
    let params = read_any_header(&inputs.bytes).map_or(0, |h| h.arch.param_count());
    let limits = inputs.scene.joint_limits();
    let (model, sampler) = boot_model(&inputs.bytes, &inputs.name, params, &limits, &mut digest)?;
    let crc = read_any_header(&inputs.bytes).map_or(0, |h| h.crc);
    let mut sink = (
        &mut digest,
        FrameDecoder::new(|f| received.take(f, &inputs.scene, &limits)),
    );
    emit(
        &mut sink,
        &run::booted(model.arch(), params, sampler.nfe(), crc),
    );
    let mut probe = HostProbe::new(args.samples, args.ticks);
    let screen = args.screen.as_deref().map(load_screen).transpose()?;
    let mut controller = Controller::new(
        &model,
        &inputs.scene,
        sampler,
        Prng::seed_from_u64(args.seed),
        Budget::default(),
    )
    .with_gate(screen);
    let before = counting::count();
    run::run(&mut controller, args.ticks, &mut sink, &mut probe);
    let heap_allocations = counting::count() - before;
    let stats = *controller.stats();
    // The classical baseline, as the image runs it after the loop.
    let mut rng = Prng::seed_from_u64(run::rejection_seed(args.seed));
    let start = Instant::now();
    let rejection = run::rejection::<_, _, JOINTS>(&inputs.scene, &mut rng, args.baseline);
    let rejection_ns = start.elapsed().as_nanos() as u64;

    Ok(Outcome {
        params,
        sampler,
        stats,
        received,
        digest,
        probe,
        heap_allocations,
        rejection,
        rejection_ns,
    })
}

/// The storage the host runner boots the model over: the decoded parameters of an `f32`
/// blob, or a quantised blob's own bytes.
#[cfg(not(armflow_quantized))]
type HostStorage = Vec<f32>;
#[cfg(armflow_quantized)]
type HostStorage = Vec<u8>;

/// The model and sampler of the weights, or the boot error with the code a telemetry receiver
/// decodes from the `BootFailed` frame the refusal sends.
fn boot_model(
    bytes: &[u8],
    name: &str,
    params: usize,
    limits: &Limits,
    digest: &mut DigestSink,
) -> Result<(FirmwareModel<HostStorage>, Sampler), Fail> {
    #[cfg(not(armflow_quantized))]
    let booted = boot::boot::<_, JOINTS, { built::F }, { built::C }, { built::E }, { built::L }>(
        bytes,
        vec![0.0f32; params],
        limits,
    );
    #[cfg(armflow_quantized)]
    let booted = {
        let _ = params;
        boot::boot_quantized::<_, JOINTS, { built::F }, { built::C }, { built::H }, { built::K }>(
            bytes.to_vec(),
            limits,
        )
    };
    booted.map_err(|e| {
        let mut code = None;
        let mut sink = (
            digest,
            FrameDecoder::new(|f| {
                if let Ok(Frame::BootFailed { code: c }) = f {
                    code = Some(c);
                }
            }),
        );
        emit(&mut sink, &Frame::BootFailed { code: e.code() });
        let code = code.unwrap_or(e.code());
        Fail(
            code,
            format!("{name}: boot failed with error code {code}: {e}"),
        )
    })
}

/// Fails unless the telemetry agrees with the loop: the last statistics frame decoded is the
/// loop's, and every tick sent exactly one decodable frame.
fn check_telemetry(o: &Outcome, ticks: u32) -> Result<(), Fail> {
    let rx = &o.received;
    if rx.last_stats != Some(o.stats) && ticks > 0 {
        return Err(Fail(
            TELEMETRY_MISMATCH,
            format!(
                "telemetry disagrees with the loop: decoded {:?}, loop {:?}",
                rx.last_stats, o.stats
            ),
        ));
    }
    if rx.bad_frames > 0 || rx.handoffs + rx.tick_failures != ticks as u64 {
        return Err(Fail(
            TELEMETRY_MISMATCH,
            format!(
                "telemetry lost frames: {} undecodable, {} handoffs + {} failures for {} ticks",
                rx.bad_frames, rx.handoffs, rx.tick_failures, ticks
            ),
        ));
    }
    Ok(())
}

/// The run's timings, in nanoseconds.
struct Timing {
    /// Median tick.
    p50: u64,
    /// 99th-percentile tick.
    p99: u64,
    /// Slowest tick.
    max: u64,
    /// Mean time of one model draw.
    per_sample: u64,
    /// Mean time of one collision check.
    per_check: u64,
}

impl Timing {
    /// The tick percentiles and the mean draw of a run.
    fn of(probe: &HostProbe, stats: &Stats) -> Self {
        let mut ns = probe.tick_ns.clone();
        ns.sort_unstable();
        Self {
            p50: percentile(&ns, 50),
            p99: percentile(&ns, 99),
            max: ns.last().copied().unwrap_or(0),
            per_sample: probe.sample_ns / u64::from(stats.samples_drawn.max(1)),
            per_check: probe.check_ns / probe.checks.max(1),
        }
    }
}

/// The `p`-th percentile of `sorted` (nearest rank), 0 when it is empty.
fn percentile(sorted: &[u64], p: usize) -> u64 {
    if sorted.is_empty() {
        return 0;
    }
    let rank = (sorted.len() * p).div_ceil(100).max(1);
    sorted[rank - 1]
}

/// The report as one JSON object: the fields both runners share, then the host's own.
fn report_json(args: &Args, kind: &str, o: &Outcome, t: &Timing) -> String {
    let mut out = String::from("{");
    let _ = write_common_fields(&mut out, &o.stats, &o.probe.first, &o.digest);
    let _ = write!(
        out,
        ",\"ns_per_tick_p50\":{},\"ns_per_tick_p99\":{},\"ns_per_tick_max\":{},\
         \"ns_per_sample_mean\":{},\"ns_per_check_mean\":{},\"heap_allocations\":{},\
         \"handoffs\":{},\"colliding_handoffs\":{},\"handoffs_outside_limits\":{},\
         \"seed\":{},\"params\":{},\"nfe_per_sample\":{},\"scene_kind\":\"{kind}\",\
         \"joints\":{JOINTS},\"quantized\":{},\"rejection_valid\":{},\"rejection_draws\":{},\
         \"rejection_fnv\":\"{:016x}\",\"ns_per_rejection_valid\":{}}}",
        t.p50,
        t.p99,
        t.max,
        t.per_sample,
        t.per_check,
        o.heap_allocations,
        o.received.handoffs,
        o.received.colliding,
        o.received.outside_limits,
        args.seed,
        o.params,
        o.sampler.nfe(),
        built::QUANTIZED,
        args.baseline,
        o.rejection.0,
        o.rejection.1,
        o.rejection_ns / u64::from(args.baseline.max(1)),
    );
    out
}

/// The report as text, one figure a line.
fn report_text(args: &Args, name: &str, o: &Outcome, t: &Timing) -> String {
    let (stats, sampler) = (&o.stats, &o.sampler);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "weights: {name} ({} parameters, {} steps of {}, {} evaluations per draw)",
        o.params,
        sampler.steps(),
        sampler.solver().name(),
        sampler.nfe()
    );
    let _ = writeln!(
        out,
        "ticks: {}  seed: {}  draws: {}",
        stats.ticks, args.seed, stats.samples_drawn
    );
    let _ = writeln!(
        out,
        "first-try valid: {:.4}  valid: {:.4}  fallbacks: {}  exhausted: {}",
        stats.first_try_valid_rate(),
        stats.valid_rate(),
        stats.fallbacks,
        stats.exhausted
    );
    let _ = writeln!(out, "retries histogram: {:?}", stats.retries_histogram);
    let _ = writeln!(
        out,
        "worst tick: {} network evaluations, {} collision checks",
        stats.max_nfe_per_tick, stats.max_checks_per_tick
    );
    let _ = writeln!(
        out,
        "ns per tick: p50 {}  p99 {}  max {}  (mean per draw {}, per collision check {})",
        t.p50, t.p99, t.max, t.per_sample, t.per_check
    );
    let _ = writeln!(
        out,
        "telemetry: {} frames, {} bytes, fnv {:016x}; {} handoffs, {} colliding, {} outside \
         the joint limits",
        o.digest.count.frames,
        o.digest.count.bytes,
        o.digest.fnv,
        o.received.handoffs,
        o.received.colliding,
        o.received.outside_limits
    );
    let _ = write!(out, "heap allocations in the loop: {}", o.heap_allocations);
    out
}

/// Loads, runs, checks the telemetry and reports.
fn run_host(args: &Args) -> Result<String, Fail> {
    let inputs = load_inputs(args)?;
    let outcome = run_loop(args, &inputs)?;
    check_telemetry(&outcome, args.ticks)?;
    let timing = Timing::of(&outcome.probe, &outcome.stats);
    Ok(if args.json {
        report_json(args, inputs.scene.kind(), &outcome, &timing)
    } else {
        report_text(args, &inputs.name, &outcome, &timing)
    })
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run_host(&args) {
        Ok(out) => {
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(Fail(code, msg)) => {
            eprintln!("armflow-firmware-sim: {msg}");
            if args.json {
                let mut line = String::from("{\"error\":");
                let _ = write_json_str(&mut line, &msg);
                println!("{line},\"error_code\":{code}}}");
            }
            ExitCode::from(code)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene_error(path: &Path) -> (u8, String) {
        match load_scene(Some(path)) {
            Ok(_) => panic!("{} was accepted", path.display()),
            Err(Fail(code, msg)) => (code, msg),
        }
    }

    #[test]
    fn scenes_are_refused_with_the_scene_file_message() {
        let dir = std::env::temp_dir().join(format!("armflow-host-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("bad.toml");
        let text = "[arm]\nlinks = [1.5, 1.0]\n[[obstacles]]\ncenter = [1.0, 1.0]\nradius = -1\n";
        std::fs::write(&bad, text).unwrap();
        let want = armflow_scene_file::parse_planar(text, &bad.display().to_string())
            .unwrap_err()
            .to_string();
        assert!(
            want.ends_with("obstacles[0].radius: must be positive, got -1"),
            "{want}"
        );
        assert_eq!(scene_error(&bad), (UNUSABLE_INPUT, want));
        let missing = dir.join("missing.toml");
        let (code, msg) = scene_error(&missing);
        assert_eq!(code, UNUSABLE_INPUT);
        assert!(msg.contains("missing.toml: cannot read: "), "{msg}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_seed_scene_file_is_the_baked_one_and_other_arms_are_refused() {
        let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
        let baked = load_scene(None).ok().unwrap();
        let read = load_scene(Some(&scenes.join("seed.toml"))).ok().unwrap();
        assert_eq!(baked, read);
        let (code, msg) = scene_error(&scenes.join("three-link.toml"));
        assert_eq!(code, UNUSABLE_INPUT);
        assert_eq!(
            msg,
            format!("the scene's arm has 3 links but this firmware drives {JOINTS} joints")
        );
    }

    #[test]
    fn spatial_scenes_of_the_firmware_arm_are_taken_others_refused() {
        let dir = std::env::temp_dir().join(format!("armflow-spatial-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("two.toml");
        let text = format!(
            "[arm]\nconvention = \"dh\"\n{joint}{joint}limits = [-1.0, 2.0]\n\
             [[obstacles]]\ntype = \"sphere\"\ncenter = [1.0, 0.0, 0.0]\nradius = 0.1\n",
            joint = "[[arm.joints]]\na = 0.5\nalpha = 0.0\nd = 0.0\nradius = 0.05\n"
        );
        std::fs::write(&path, text).unwrap();
        if JOINTS == 2 {
            let scene = load_scene(Some(&path)).ok().unwrap();
            assert_eq!(scene.kind(), "spatial");
            assert_eq!(
                scene.joint_limits(),
                Limits::new(&[None, Some([-1.0, 2.0])]).unwrap()
            );
            let mut q = [0.0; JOINTS];
            q[0] = 1.0;
            assert!(scene.is_free(&q));
            q[0] = 0.0;
            assert!(!scene.is_free(&q)); // straight along +x, through the sphere
            q[1] = 2.5;
            assert!(!scene.is_free(&q)); // past the elbow's limit
        }
        let ur5 = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/ur5-cell.toml");
        if ur5.is_file() && JOINTS != 6 {
            let (code, msg) = scene_error(&ur5);
            assert_eq!(code, UNUSABLE_INPUT);
            assert_eq!(
                msg,
                format!("the scene's arm has 6 joints but this firmware drives {JOINTS} joints")
            );
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn percentiles_take_the_rank_rounded_up() {
        let ns: Vec<u64> = (1..=200).collect();
        assert_eq!((percentile(&ns, 50), percentile(&ns, 99)), (100, 198));
        assert_eq!(percentile(&[7], 1), 7);
        assert_eq!(percentile(&[], 50), 0);
    }
}
