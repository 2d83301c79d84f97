//! The host runner: the firmware loop on the host, with the shipped weights and seed scene
//! unless told otherwise. It decodes its own telemetry, re-checks every configuration it
//! handed on, counts heap allocations around the loop, and prints the statistics.
//!
//! ```text
//! cargo run --release -p armflow-firmware-sim -- [--weights W] [--scene SCENE.toml]
//!     [--ticks N] [--seed S] [--samples K] [--json]
//! ```
//!
//! A `--scene` file is read and checked by `armflow-scene-file`, so it is refused with the same
//! one-line message the trainer gives.
//!
//! Exit status (the library's `status` module): 0 after a run, the boot error's code (see
//! `BootError::code`) when the weights are refused, [`UNUSABLE_INPUT`] (64) for an unusable
//! scene or argument, [`TELEMETRY_MISMATCH`] (70) when the telemetry disagrees with the loop.
#![deny(unsafe_code)]

use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Arm, Circle, InferenceError, Sampler, Scene, format};
use armflow_firmware_sim::boot::boot;
use armflow_firmware_sim::built::{self, FirmwareModel, JOINTS};
use armflow_firmware_sim::controller::{Controller, Handoff, Limits, Probe, Stats, TickError};
use armflow_firmware_sim::run::{self, write_common_fields, write_json_str};
use armflow_firmware_sim::status::{TELEMETRY_MISMATCH, UNUSABLE_INPUT};
use armflow_firmware_sim::telemetry::{DigestSink, Frame, FrameDecoder, emit};
use armflow_scene_file::MAX_OBSTACLES;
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
    /// Ticks to run.
    #[arg(long, default_value_t = built::TICKS)]
    ticks: u32,
    /// Generator seed.
    #[arg(long, default_value_t = built::SEED)]
    seed: u64,
    /// Model draws whose f32 bits are reported as `first_samples_hex`.
    #[arg(long, default_value_t = 8)]
    samples: usize,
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
    tick_failures: u64,
    bad_frames: u64,
    last_stats: Option<Stats>,
}

impl Received {
    /// Counts one decoded frame; a handed-on configuration is checked against `scene` again.
    fn take(&mut self, frame: Result<Frame, postcard::Error>, scene: &HostScene) {
        match frame {
            Ok(Frame::Handoff { q, .. }) => {
                self.handoffs += 1;
                let q: [f32; JOINTS] = core::array::from_fn(|i| q[i]);
                if !scene.is_free(&q) {
                    self.colliding += 1;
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

/// The scene type of the host runner: the build's arm, up to as many obstacles as any scene
/// file may hold.
type HostScene = Scene<JOINTS, MAX_OBSTACLES>;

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

/// The scene at `path`, read and checked by the scene-file crate, or the seed scene the build
/// baked in; refused when its arm is not the one the firmware drives.
fn load_scene(path: Option<&Path>) -> Result<HostScene, Fail> {
    let (links, obstacles): (Vec<f32>, Vec<Circle>) = match path {
        None => (built::LINKS.to_vec(), built::OBSTACLES.to_vec()),
        Some(p) => {
            let spec = armflow_scene_file::read_planar(p)
                .map_err(|e| Fail(UNUSABLE_INPUT, e.to_string()))?;
            let obstacles = spec
                .obstacles
                .iter()
                .map(|c| Circle::new(c.center[0], c.center[1], c.radius))
                .collect();
            (spec.links, obstacles)
        }
    };
    let links: [f32; JOINTS] = links.as_slice().try_into().map_err(|_| {
        Fail(
            UNUSABLE_INPUT,
            format!(
                "the scene's arm has {} links but this firmware drives {JOINTS} joints",
                links.len()
            ),
        )
    })?;
    let name = path.map_or("seed scene".to_string(), |p| p.display().to_string());
    let arm = Arm::new(links).map_err(|e| Fail(UNUSABLE_INPUT, format!("{name}: {e}")))?;
    Scene::new(arm, &obstacles).map_err(|e| Fail(UNUSABLE_INPUT, format!("{name}: {e}")))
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
}

/// Boots from the weights and runs `args.ticks` ticks, decoding the telemetry as it goes.
fn run_loop(args: &Args, inputs: &Inputs) -> Result<Outcome, Fail> {
    let mut digest = DigestSink::default();
    let mut received = Received::default();
    let params = format::read_header(&inputs.bytes).map_or(0, |h| h.arch.param_count());
    let (model, sampler) = boot_model(&inputs.bytes, &inputs.name, params, &mut digest)?;
    let crc = format::read_header(&inputs.bytes).map_or(0, |h| h.crc);
    let mut sink = (
        &mut digest,
        FrameDecoder::new(|f| received.take(f, &inputs.scene)),
    );
    emit(
        &mut sink,
        &run::booted(model.arch(), params, sampler.nfe(), crc),
    );
    let mut probe = HostProbe::new(args.samples, args.ticks);
    let mut controller = Controller::new(
        &model,
        &inputs.scene,
        sampler,
        Prng::seed_from_u64(args.seed),
        Limits::default(),
    );

    let before = counting::count();
    run::run(&mut controller, args.ticks, &mut sink, &mut probe);
    let heap_allocations = counting::count() - before;

    let stats = *controller.stats();
    Ok(Outcome {
        params,
        sampler,
        stats,
        received,
        digest,
        probe,
        heap_allocations,
    })
}

/// The model and sampler of the weights, or the boot error with the code a telemetry receiver
/// decodes from the `BootFailed` frame the refusal sends.
fn boot_model(
    bytes: &[u8],
    name: &str,
    params: usize,
    digest: &mut DigestSink,
) -> Result<(FirmwareModel<Vec<f32>>, Sampler), Fail> {
    let booted = boot::<_, JOINTS, { built::F }, { built::C }, { built::E }, { built::L }>(
        bytes,
        vec![0.0f32; params],
    );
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
fn report_json(args: &Args, o: &Outcome, t: &Timing) -> String {
    let mut out = String::from("{");
    let _ = write_common_fields(&mut out, &o.stats, &o.probe.first, &o.digest);
    let _ = write!(
        out,
        ",\"ns_per_tick_p50\":{},\"ns_per_tick_p99\":{},\"ns_per_tick_max\":{},\
         \"ns_per_sample_mean\":{},\"heap_allocations\":{},\
         \"handoffs\":{},\"colliding_handoffs\":{},\"seed\":{},\"params\":{},\
         \"nfe_per_sample\":{}}}",
        t.p50,
        t.p99,
        t.max,
        t.per_sample,
        o.heap_allocations,
        o.received.handoffs,
        o.received.colliding,
        args.seed,
        o.params,
        o.sampler.nfe()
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
        "ns per tick: p50 {}  p99 {}  max {}  (mean per draw {})",
        t.p50, t.p99, t.max, t.per_sample
    );
    let _ = writeln!(
        out,
        "telemetry: {} frames, {} bytes, fnv {:016x}; {} handoffs, {} colliding",
        o.digest.count.frames,
        o.digest.count.bytes,
        o.digest.fnv,
        o.received.handoffs,
        o.received.colliding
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
        report_json(args, &outcome, &timing)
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
    fn percentiles_take_the_rank_rounded_up() {
        let ns: Vec<u64> = (1..=200).collect();
        assert_eq!((percentile(&ns, 50), percentile(&ns, 99)), (100, 198));
        assert_eq!(percentile(&[7], 1), 7);
        assert_eq!(percentile(&[], 50), 0);
    }
}
