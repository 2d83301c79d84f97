//! The host runner: the firmware loop on the host, with the shipped weights and seed scene
//! unless told otherwise. It decodes its own telemetry, re-checks every configuration it
//! handed on, counts heap allocations around the loop, and prints the statistics.
//!
//! ```text
//! cargo run --release -p armflow-firmware-sim -- [--weights W] [--scene SCENE.toml]
//!     [--ticks N] [--seed S] [--samples K] [--json]
//! ```
//!
//! Exit status: 0 after a run, the boot error's code (see `BootError::code`) when the weights
//! are refused, 64 for an unusable scene or argument, 70 when the telemetry disagrees with
//! the loop.
#![deny(unsafe_code)]

use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Arm, Circle, InferenceError, Scene, format};
use armflow_firmware_sim::boot::boot;
use armflow_firmware_sim::built::{self, FirmwareModel, JOINTS};
use armflow_firmware_sim::controller::{Controller, Handoff, Limits, Probe, Stats, TickError};
use armflow_firmware_sim::run::{self, write_common_fields};
use armflow_firmware_sim::telemetry::{DigestSink, Frame, FrameDecoder, emit};
use clap::Parser;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[path = "scene_file.rs"]
mod scene_file;

/// Most obstacles a scene given with `--scene` may have.
const MAX_OBSTACLES: usize = 32;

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

/// An error that ends the run, with its exit status.
struct Fail(u8, String);

/// Times the loop in nanoseconds and keeps the first draws, in storage reserved up front.
struct HostProbe {
    base: Instant,
    first: Vec<[f32; JOINTS]>,
    keep: usize,
    tick_ns: Vec<u64>,
    sample_ns: u64,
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

fn load_scene(path: Option<&PathBuf>) -> Result<Scene<JOINTS, MAX_OBSTACLES>, Fail> {
    let (links, obstacles): (Vec<f32>, Vec<Circle>) = match path {
        None => (built::LINKS.to_vec(), built::OBSTACLES.to_vec()),
        Some(p) => {
            let name = p.display().to_string();
            let text = std::fs::read_to_string(p)
                .map_err(|e| Fail(64, format!("{name}: cannot read: {e}")))?;
            let (links, circles) = scene_file::parse(&text, &name).map_err(|e| Fail(64, e))?;
            let obstacles = circles
                .iter()
                .map(|&[x, y, r]| Circle::new(x, y, r))
                .collect();
            (links, obstacles)
        }
    };
    let links: [f32; JOINTS] = links.as_slice().try_into().map_err(|_| {
        Fail(
            64,
            format!(
                "the scene's arm has {} links but this firmware drives {JOINTS} joints",
                links.len()
            ),
        )
    })?;
    let name = path.map_or("seed scene".to_string(), |p| p.display().to_string());
    let arm = Arm::new(links).map_err(|e| Fail(64, format!("{name}: {e}")))?;
    Scene::new(arm, &obstacles).map_err(|e| Fail(64, format!("{name}: {e}")))
}

fn percentile(sorted: &[u64], p: usize) -> u64 {
    if sorted.is_empty() {
        return 0;
    }
    let rank = (sorted.len() * p).div_ceil(100).max(1);
    sorted[rank - 1]
}

fn run_host(args: &Args) -> Result<String, Fail> {
    let (bytes, name) = match &args.weights {
        None => (
            built::BLOB.to_vec(),
            "default weights (built in)".to_string(),
        ),
        Some(p) => (
            std::fs::read(p).map_err(|e| Fail(64, format!("{}: cannot read: {e}", p.display())))?,
            p.display().to_string(),
        ),
    };
    let scene = load_scene(args.scene.as_ref())?;
    let mut digest = DigestSink::default();
    let mut rx = Received::default();

    let params = format::read_header(&bytes).map_or(0, |h| h.arch.param_count());
    let booted = boot::<_, JOINTS, { built::F }, { built::C }, { built::E }, { built::L }>(
        &bytes,
        vec![0.0f32; params],
    );
    let (model, sampler): (FirmwareModel<Vec<f32>>, _) = match booted {
        Ok(m) => m,
        Err(e) => {
            let mut code = None;
            let mut sink = (
                &mut digest,
                FrameDecoder::new(|f| {
                    if let Ok(Frame::BootFailed { code: c }) = f {
                        code = Some(c);
                    }
                }),
            );
            emit(&mut sink, &Frame::BootFailed { code: e.code() });
            let code = code.unwrap_or(e.code());
            let msg = format!("{name}: boot failed with error code {code}: {e}");
            return Err(Fail(code, msg));
        }
    };
    let crc = format::read_header(&bytes).map_or(0, |h| h.crc);
    let mut sink = (
        &mut digest,
        FrameDecoder::new(|f| match f {
            Ok(Frame::Handoff { q, .. }) => {
                rx.handoffs += 1;
                let q: [f32; JOINTS] = core::array::from_fn(|i| q[i]);
                if !scene.is_free(&q) {
                    rx.colliding += 1;
                }
            }
            Ok(Frame::TickFailed { .. }) => rx.tick_failures += 1,
            Ok(Frame::Stats(s)) => rx.last_stats = Some(s),
            Ok(_) => {}
            Err(_) => rx.bad_frames += 1,
        }),
    );
    emit(
        &mut sink,
        &run::booted(model.arch(), params, sampler.nfe(), crc),
    );
    let mut probe = HostProbe {
        base: Instant::now(),
        first: Vec::with_capacity(args.samples),
        keep: args.samples,
        tick_ns: Vec::with_capacity(args.ticks as usize),
        sample_ns: 0,
    };
    let mut controller = Controller::new(
        &model,
        &scene,
        sampler,
        Prng::seed_from_u64(args.seed),
        Limits::default(),
    );

    let before = counting::count();
    run::run(&mut controller, args.ticks, &mut sink, &mut probe);
    let heap_allocations = counting::count() - before;

    let stats = *controller.stats();
    if rx.last_stats != Some(stats) && args.ticks > 0 {
        return Err(Fail(
            70,
            format!(
                "telemetry disagrees with the loop: decoded {:?}, loop {stats:?}",
                rx.last_stats
            ),
        ));
    }
    if rx.bad_frames > 0 || rx.handoffs + rx.tick_failures != args.ticks as u64 {
        return Err(Fail(
            70,
            format!(
                "telemetry lost frames: {} undecodable, {} handoffs + {} failures for {} ticks",
                rx.bad_frames, rx.handoffs, rx.tick_failures, args.ticks
            ),
        ));
    }
    let mut ns = probe.tick_ns.clone();
    ns.sort_unstable();
    let (p50, p99, max) = (
        percentile(&ns, 50),
        percentile(&ns, 99),
        ns.last().copied().unwrap_or(0),
    );
    let ns_per_sample = probe.sample_ns / u64::from(stats.samples_drawn.max(1));

    let mut out = String::new();
    if args.json {
        out.push('{');
        let _ = write_common_fields(&mut out, &stats, &probe.first, &digest);
        let _ = write!(
            out,
            ",\"ns_per_tick_p50\":{p50},\"ns_per_tick_p99\":{p99},\"ns_per_tick_max\":{max},\
             \"ns_per_sample_mean\":{ns_per_sample},\"heap_allocations\":{heap_allocations},\
             \"handoffs\":{},\"colliding_handoffs\":{},\"seed\":{},\"params\":{params},\
             \"nfe_per_sample\":{}}}",
            rx.handoffs,
            rx.colliding,
            args.seed,
            sampler.nfe()
        );
    } else {
        let _ = writeln!(
            out,
            "weights: {name} ({params} parameters, {} steps of {}, {} evaluations per draw)",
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
            "ns per tick: p50 {p50}  p99 {p99}  max {max}  (mean per draw {ns_per_sample})"
        );
        let _ = writeln!(
            out,
            "telemetry: {} frames, {} bytes, fnv {:016x}; {} handoffs, {} colliding",
            digest.count.frames, digest.count.bytes, digest.fnv, rx.handoffs, rx.colliding
        );
        let _ = write!(out, "heap allocations in the loop: {heap_allocations}");
    }
    Ok(out)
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
                println!("{{\"error\":{},\"error_code\":{code}}}", json_string(&msg));
            }
            ExitCode::from(code)
        }
    }
}

/// `s` as a JSON string literal.
fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
