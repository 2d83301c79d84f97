//! Cross-checks of the firmware loop: the Cortex-M4F image under QEMU against the host runner,
//! and the Cortex-M0 image (QEMU's `microbit`) against both.
//!
//! The seed-scene image runs the shipped quantised model (`weights/two-link.int8.postcard`,
//! the build's default), the Panda image an `f32` one, so both model kinds are checked bit for
//! bit on the target.
//!
//! Both are built by an inner cargo in `target/firmware` (so they never wait for the outer
//! cargo's lock), the image through `firmware-sim/qemu.sh --icount`, for the seed scene, for
//! the Panda among the shelf (`ARMFLOW_SCENE=scenes/panda-shelf.toml`), or for the same Panda
//! imported from its URDF (`scenes/panda-urdf.toml`: a URDF chain, capsules fitted to its
//! meshes). Switching between the
//! two rebuilds only the firmware crate (about 10 s), far less than a second target directory
//! would cost to build from nothing. Every image is built with the shipped profile, the
//! Cortex-M0's too (see `qemu`). QEMU is required: when it is missing these tests fail and
//! say to run `.ci/test`, which installs it.

use armflow_core::{Activation, Arch, Features, Limits, Solver, Tensor, TimeConditioning};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::{Mutex, MutexGuard};

mod common {
    pub mod reach;
}

/// Every inner build shares one target directory and one embedded-blob setting at a time.
static FIRMWARE: Mutex<()> = Mutex::new(());

fn lock() -> MutexGuard<'static, ()> {
    FIRMWARE.lock().unwrap_or_else(|e| e.into_inner())
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn target_dir() -> PathBuf {
    root().join("target").join("firmware")
}

fn require_qemu() {
    let found = Command::new("qemu-system-arm")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        found,
        "qemu-system-arm is not installed: run `.ci/test`, which installs it (with the \
         thumbv7em-none-eabihf target and llvm-tools) before running the tests"
    );
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The host runner, built in release for the shipped weights and the seed scene.
fn host(args: &[&str]) -> Output {
    host_built(None, args)
}

/// The host runner, built in release for `spatial` (the weights and the scene it embeds), or
/// for the shipped weights and the seed scene when `None`.
fn host_built(spatial: Option<&Spatial>, args: &[&str]) -> Output {
    let mut cmd = Command::new(env!("CARGO"));
    match spatial {
        Some(s) => {
            s.env(&mut cmd);
        }
        None => {
            cmd.env("CARGO_TARGET_DIR", target_dir())
                .env_remove("ARMFLOW_WEIGHTS")
                .env_remove("ARMFLOW_SCENE");
        }
    };
    let out = cmd
        .current_dir(root())
        .args([
            "run",
            "-q",
            "--release",
            "-j",
            "2",
            "-p",
            "armflow-firmware-sim",
        ])
        .args(["--bin", "armflow-firmware-sim", "--"])
        .args(args)
        .output()
        .expect("cargo runs");
    eprintln!("host {args:?}: {}\n{}", out.status, text(&out.stderr));
    out
}

/// The host runner on the images' run, seed 7 for `ticks` ticks, then `args`; built as
/// [`host_built`] builds it for `spatial`.
fn host_like_image(spatial: Option<&Spatial>, ticks: &str, args: &[&str]) -> Output {
    host_built(
        spatial,
        &[&["--seed", "7", "--ticks", ticks], args].concat(),
    )
}

/// The host runner's report on the images' run with their first 100 samples, as
/// [`host_like_image`]; the runner must succeed.
fn host_sampled_report(spatial: Option<&Spatial>, ticks: &str) -> Value {
    let h = host_like_image(spatial, ticks, &["--samples", "100", "--json"]);
    assert!(h.status.success(), "host runner failed");
    last_json(&h)
}

/// `firmware-sim/qemu.sh --icount` (QEMU required), building with the shipped, size-optimised `firmware`
/// profile for either core: the Cortex-M0's default (`firmware-speed`, opt-level 3) would
/// build the firmware crate's host side (its build script, the script's dependencies, the proc
/// macros) a second time in a profile of its own. The README's M0 figures come from
/// `qemu.sh --m0`; the bits do not depend on the profile (no fast-math anywhere), and the bits
/// are what these tests check.
fn qemu() -> Command {
    require_qemu();
    let mut cmd = Command::new(root().join("firmware-sim/qemu.sh"));
    cmd.args(["--icount", "--profile", "firmware"]);
    cmd
}

/// The first samples and the report of an image run (`what` names it) that must succeed.
fn image_ran(img: &Output, what: &str) -> (Vec<String>, Value) {
    assert!(
        img.status.success(),
        "{what} failed:\n{}",
        text(&img.stdout)
    );
    (image_samples(img), last_json(img))
}

/// The image for seed 7 and 1,000 ticks under `-icount shift=0`, embedding `weights` (the
/// shipped blob when `None`).
fn image(weights: Option<&Path>) -> Output {
    image_variant(weights, false)
}

/// As [`image`]; `ram` builds the variant that copies the weights into RAM at boot (in the
/// same target directory: switching variants rebuilds the firmware crate alone, about 5 s,
/// where a directory of its own cost a cold build of every dependency, about 55 s).
fn image_variant(weights: Option<&Path>, ram: bool) -> Output {
    image_on(weights, ram, false)
}

/// As [`image_variant`]; `m0` builds for ARMv6-M and runs on QEMU's `microbit` (Cortex-M0).
fn image_on(weights: Option<&Path>, ram: bool, m0: bool) -> Output {
    let mut cmd = qemu();
    if ram {
        cmd.arg("--ram-weights");
    }
    if m0 {
        cmd.arg("--m0");
    }
    cmd.env("CARGO_TARGET_DIR", target_dir())
        .env("ARMFLOW_IMAGE_SEED", "7")
        .env("ARMFLOW_IMAGE_TICKS", "1000")
        .env("ARMFLOW_IMAGE_SAMPLES", "100");
    match weights {
        Some(w) => cmd.env("ARMFLOW_WEIGHTS", w),
        None => cmd.env_remove("ARMFLOW_WEIGHTS"),
    };
    cmd.env_remove("ARMFLOW_SCENE").env_remove("ARMFLOW_SCREEN");
    let out = cmd.output().expect("qemu.sh runs");
    eprintln!("image: {}\n{}", out.status, text(&out.stderr));
    out
}

fn last_json(out: &Output) -> Value {
    let stdout = text(&out.stdout);
    let line = stdout.lines().last().unwrap_or_default();
    serde_json::from_str(line).unwrap_or_else(|e| panic!("last line is not JSON ({e}): {line}"))
}

fn hex_list(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap_or_else(|| panic!("not a list: {v}"))
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

/// The first samples an image prints, as hex strings.
fn image_samples(img: &Output) -> Vec<String> {
    let stdout = text(&img.stdout);
    let samples_line = stdout
        .lines()
        .find(|l| l.starts_with("{\"samples_hex\""))
        .expect("the image prints its first samples");
    let samples: Value = serde_json::from_str(samples_line).unwrap();
    hex_list(&samples["samples_hex"])
}

/// Asserts that an image drew the host's first 100 samples, bit for bit.
fn assert_same_samples(img_samples: &[String], host_samples: &[String]) {
    assert_eq!(img_samples.len(), 100);
    for (i, (a, b)) in img_samples.iter().zip(host_samples).enumerate() {
        assert_eq!(a, b, "sample {i}: image {a}, host {b}");
    }
    assert_eq!(img_samples, host_samples);
}

/// The controller's counts and telemetry, which an image and the host runner report alike.
const COUNTERS: [&str; 15] = [
    "ticks",
    "samples_drawn",
    "first_try_valid",
    "first_try_valid_rate",
    "valid_rate",
    "retries_histogram",
    "fallbacks",
    "exhausted",
    "collision_checks",
    "max_nfe_per_tick",
    "max_checks_per_tick",
    "telemetry_frames",
    "telemetry_bytes",
    "telemetry_fnv",
    "heap_allocations",
];

/// A report's figure `k`, a whole number.
fn count(report: &Value, k: &str) -> u64 {
    report[k]
        .as_u64()
        .unwrap_or_else(|| panic!("{k} missing: {report}"))
}

/// Asserts that an image's report and the host's agree on `keys`.
fn assert_same(img_report: &Value, host_report: &Value, keys: &[&str]) {
    for key in keys {
        assert_eq!(img_report[key], host_report[key], "{key} differs");
    }
}

#[test]
fn image_draws_the_host_bits_and_counts_the_same() {
    require_qemu();
    let _guard = lock();
    let (img_samples, img_report) = image_ran(&image(None), "image");

    let host_report = host_sampled_report(None, "1000");
    let host_samples = hex_list(&host_report["first_samples_hex"]);

    assert_same_samples(&img_samples, &host_samples);
    assert_eq!(
        hex_list(&img_report["first_samples_hex"]),
        host_samples[..8].to_vec()
    );
    assert_same(&img_report, &host_report, &COUNTERS);
    let rejection = [
        "quantized",
        "rejection_valid",
        "rejection_draws",
        "rejection_fnv",
    ];
    assert_same(&img_report, &host_report, &rejection);
    assert_eq!(img_report["ticks"], 1000);
    assert_eq!(host_report["heap_allocations"], 0);
    assert_eq!(
        img_report["quantized"], true,
        "the default blob is the int8 model"
    );
    assert_eq!(img_report["cpu"], "cortex-m4f");
    // The seed scene read from its TOML by the trainer's parser is the one build.rs baked.
    let seed_scene = root().join("scenes/seed.toml");
    let h = host_like_image(
        None,
        "1000",
        &["--json", "--scene", seed_scene.to_str().unwrap()],
    );
    assert_eq!(last_json(&h)["telemetry_fnv"], img_report["telemetry_fnv"]);

    let num = |k: &str| count(&img_report, k);
    let per_sample = num("instructions_per_sample");
    let per_tick_max = num("instructions_per_tick_max");
    // The quantised model's budgets on the Cortex-M4F (seed 7, 1,000 ticks), in the image
    // optimised for size (the `firmware` profile): flash within 64 KiB, static RAM and peak
    // stack within 8 KiB, and 51,500 instructions a sample at its 8 evaluations (measured:
    // 51,172 with the model's sizes held by `quant::Fixed`, 50,876 before they were; within
    // 2% of it is the promise).
    assert!(per_sample > 0 && per_tick_max >= per_sample, "{img_report}");
    assert_eq!(num("nfe_per_sample"), 8);
    assert!(per_sample <= 51_500, "{img_report}");
    assert!(
        num("ram_bytes") + num("stack_peak_bytes") <= 8 * 1024,
        "{img_report}"
    );
    assert!(num("flash_bytes") <= 64 * 1024, "{img_report}");
    // The classical baseline beside it, measured the same way.
    assert!(num("rejection_instructions_per_valid") > 0, "{img_report}");
    eprintln!("image: {img_report}\nhost: {host_report}");
}

#[test]
fn corrupt_blob_is_refused_by_the_host_and_builds_no_image() {
    require_qemu();
    let _guard = lock();
    let mut blob = std::fs::read(root().join("weights/two-link.int8.postcard")).unwrap();
    let mid = blob.len() / 2;
    blob[mid] ^= 0x40;
    std::fs::create_dir_all(target_dir()).unwrap();
    let path = target_dir().join("corrupt.postcard");
    std::fs::write(&path, &blob).unwrap();

    let h = host(&["--weights", path.to_str().unwrap(), "--json"]);
    assert_eq!(h.status.code(), Some(5), "host exit status");
    assert!(text(&h.stderr).contains("weight file is corrupt"));
    assert_eq!(last_json(&h)["error_code"], 5);

    // The build decodes the blob with the core's decoder and stops on its error: no image is
    // built around weights its boot would refuse.
    let img = image(Some(&path));
    assert_eq!(img.status.code(), Some(2), "the image must not build");
    let stderr = text(&img.stderr);
    assert!(
        stderr.contains("corrupt.postcard: weight file is corrupt"),
        "{stderr}"
    );
}

#[test]
fn host_loop_allocates_nothing_and_hands_on_only_free_configurations() {
    let _guard = lock();
    let h = host(&["--ticks", "100000", "--seed", "11", "--json"]);
    assert!(h.status.success(), "host runner failed");
    let r = last_json(&h);
    assert_eq!(r["ticks"], 100_000);
    assert_eq!(r["heap_allocations"], 0, "{r}");
    // Every handed-on configuration, decoded back from telemetry, passes the exact check.
    assert_eq!(r["colliding_handoffs"], 0, "{r}");
    let handoffs = r["handoffs"].as_u64().unwrap();
    let exhausted = r["exhausted"].as_u64().unwrap();
    assert_eq!(handoffs + exhausted, 100_000, "{r}");
}

#[test]
fn ram_copy_variant_computes_the_same_and_moves_the_weights_to_ram() {
    require_qemu();
    let _guard = lock();
    let flash = image(None);
    let ram = image_variant(None, true);
    assert!(flash.status.success() && ram.status.success());
    let (f, r) = (last_json(&flash), last_json(&ram));
    for key in [
        "first_samples_hex",
        "samples_drawn",
        "telemetry_fnv",
        "retries_histogram",
    ] {
        assert_eq!(f[key], r[key], "{key} differs between the variants");
    }
    assert_eq!(
        (f["weights_in"].as_str(), r["weights_in"].as_str()),
        (Some("flash"), Some("ram"))
    );
    let n = |v: &Value, k: &str| v[k].as_u64().unwrap();
    // The quantised model runs from its blob's bytes: the RAM variant copies the blob into
    // RAM at boot (the flash variant keeps it once, in flash, and nothing in RAM).
    let blob = std::fs::metadata(root().join("weights/two-link.int8.postcard"))
        .unwrap()
        .len();
    assert_eq!(r["quantized"], true, "{r}");
    assert!(n(&r, "ram_bytes") >= blob, "{r}");
    assert!(n(&f, "ram_bytes") < 1024, "{f}");
    eprintln!(
        "flash variant: flash {} B, RAM {} B, {} instructions per sample, boot {}\n\
         RAM variant:   flash {} B, RAM {} B, {} instructions per sample, boot {}",
        n(&f, "flash_bytes"),
        n(&f, "ram_bytes"),
        n(&f, "instructions_per_sample"),
        n(&f, "boot_instructions"),
        n(&r, "flash_bytes"),
        n(&r, "ram_bytes"),
        n(&r, "instructions_per_sample"),
        n(&r, "boot_instructions"),
    );
}

#[test]
fn m0_image_draws_the_host_bits() {
    require_qemu();
    let _guard = lock();
    let (img_samples, r) = image_ran(&image_on(None, false, true), "M0 image");
    assert_eq!(r["cpu"], "cortex-m0", "{r}");
    let host_report = host_sampled_report(None, "1000");
    assert_eq!(img_samples, hex_list(&host_report["first_samples_hex"]));
    let keys = [
        "samples_drawn",
        "retries_histogram",
        "telemetry_fnv",
        "rejection_draws",
        "rejection_fnv",
    ];
    assert_same(&r, &host_report, &keys);
    let n = |k: &str| count(&r, k);
    // A figure, not a target: the Cortex-M0 has no FPU (soft-float sampler and check) and
    // no DSP instructions (the portable kernel). The micro:bit has 256 KiB of flash and 16 KiB
    // of RAM.
    assert!(n("instructions_per_sample") > 0, "{r}");
    assert!(n("flash_bytes") < 256 * 1024, "{r}");
    assert!(n("ram_bytes") + n("stack_peak_bytes") < 16 * 1024, "{r}");
    eprintln!("M0 image: {r}");
}

/// The spatial scene the Panda tests build for.
const PANDA_SCENE: &str = "scenes/panda-shelf.toml";

/// The shipped Panda model, once it is trained.
const PANDA_WEIGHTS: &str = "weights/panda-shelf.postcard";

/// The imported Panda (`armflow import-urdf`, capsules fitted to its meshes) in the same cell.
const PANDA_URDF_SCENE: &str = "scenes/panda-urdf.toml";

/// Its shipped model, once it is trained.
const PANDA_URDF_WEIGHTS: &str = "weights/panda-urdf.postcard";

/// A spatial build: the scene and the weights it embeds.
struct Spatial {
    /// The scene file (relative to the workspace root).
    scene: &'static str,
    /// The weight file (absolute).
    weights: PathBuf,
    /// Whether `weights` is the shipped model (else the stand-in of [`stand_in_weights`]).
    shipped: bool,
}

impl Spatial {
    /// The Panda among the shelf with the shipped model, or, until that model exists, with
    /// deterministic stand-in weights of the shipped shape and the scene's joint limits.
    fn panda() -> Self {
        Self::of(PANDA_SCENE, PANDA_WEIGHTS, "panda-stand-in.postcard")
    }

    /// The imported Panda, the same way.
    fn panda_urdf() -> Self {
        Self::of(
            PANDA_URDF_SCENE,
            PANDA_URDF_WEIGHTS,
            "panda-urdf-stand-in.postcard",
        )
    }

    /// `scene` with `weights` when they are shipped, else with stand-in weights named `stand_in`.
    fn of(scene: &'static str, weights: &str, stand_in: &str) -> Self {
        let shipped = root().join(weights);
        if shipped.is_file() {
            return Self {
                scene,
                weights: shipped,
                shipped: true,
            };
        }
        let limits = scene_ranges(&root().join(scene));
        std::fs::create_dir_all(target_dir()).unwrap();
        let path = target_dir().join(stand_in);
        write_if_changed(&path, &stand_in_weights(&limits, 1));
        Self {
            scene,
            weights: path,
            shipped: false,
        }
    }

    /// Sets the build's environment on `cmd`.
    fn env(&self, cmd: &mut Command) {
        cmd.env("CARGO_TARGET_DIR", target_dir())
            .env("ARMFLOW_WEIGHTS", &self.weights)
            .env("ARMFLOW_SCENE", self.scene)
            .env_remove("ARMFLOW_SCREEN");
    }
}

/// The joint limits of the spatial scene at `path`, one entry per joint, as the scene-file
/// crate reads them.
fn scene_ranges(path: &Path) -> Vec<Option<[f32; 2]>> {
    let scene = armflow_trainer::scene::LoadedScene::load(Some(path))
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let spec = scene
        .spatial()
        .unwrap_or_else(|| panic!("{} is not a spatial scene", path.display()));
    spec.joints.iter().map(|j| j.limits).collect()
}

/// Stand-in weights for an arm with `limits` (one entry per joint): the shipped models' shape
/// (periodic features, 40 channels, 3 ReLU blocks, no component table, a time table baked for
/// midpoint x 4), weights drawn uniformly from [-0.25, 0.25] by a fixed generator (`seed`), so
/// the same file comes out on every run. They sample no better than chance, which the loop
/// needs no more than the bits: the draws that miss exercise the retries and the fallback.
fn stand_in_weights(limits: &[Option<[f32; 2]>], seed: u64) -> Vec<u8> {
    let arch = Arch {
        joints: limits.len() as u32,
        cond: 0,
        components: 0,
        features: Features::Periodic,
        channels: 40,
        blocks: 3,
        activation: Activation::Relu,
        residual: false,
        time: TimeConditioning::Table { points: 8 },
        solver: Solver::Midpoint,
        steps: 4,
        limits: Limits::new(limits).unwrap(),
        goal: None,
    };
    // splitmix64: a fixed sequence, no dependency.
    let mut state = seed;
    let mut next = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let mut params: Vec<f32> = (0..arch.param_count())
        .map(|_| ((next() >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 0.5)
        .collect();
    let mut times = Vec::new();
    Solver::Midpoint.for_each_time(4, |t| times.push(t));
    let range = arch.tensor_range(Tensor::TableTimes).unwrap();
    assert_eq!(range.len(), times.len());
    params[range].copy_from_slice(&times);
    armflow_core::format::encode(&arch, &params).unwrap()
}

/// Writes `bytes` to `path` unless it already holds them (so cargo sees no change to rebuild
/// for).
fn write_if_changed(path: &Path, bytes: &[u8]) {
    if std::fs::read(path).ok().as_deref() != Some(bytes) {
        std::fs::write(path, bytes).unwrap();
    }
}

/// A spatial image under `-icount shift=0`, seed 7, `ticks` ticks.
fn spatial_image(spatial: &Spatial, ticks: u32) -> Output {
    let mut cmd = qemu();
    cmd.env("ARMFLOW_IMAGE_SEED", "7")
        .env("ARMFLOW_IMAGE_TICKS", ticks.to_string())
        .env("ARMFLOW_IMAGE_SAMPLES", "100");
    spatial.env(&mut cmd);
    let out = cmd.output().expect("qemu.sh runs");
    eprintln!("spatial image: {}\n{}", out.status, text(&out.stderr));
    out
}

/// Ticks of the Panda comparison: enough for every path of the loop (first-try draws, retries,
/// with the stand-in weights the fallback), few enough to keep the test short.
const PANDA_TICKS: u32 = 300;

#[test]
fn panda_image_draws_the_host_bits_and_counts_the_same() {
    spatial_image_draws_the_host_bits(&Spatial::panda(), PANDA_TICKS);
}

/// The imported Panda: the scene `armflow import-urdf` wrote (a URDF chain, several capsules a
/// link) runs in the image as the DH one does, bit for bit with the host.
#[test]
fn imported_panda_image_draws_the_host_bits_and_counts_the_same() {
    spatial_image_draws_the_host_bits(&Spatial::panda_urdf(), IMPORTED_TICKS);
}

/// Ticks of the imported-scene comparison: fewer than the DH Panda's, to keep CI short.
const IMPORTED_TICKS: u32 = 200;

/// The image for `panda` (any 7-joint spatial build) against the host runner: the same first
/// 100 draws, the same counts and telemetry, the scene and weights read back from their files
/// giving the same stream; and its budgets.
fn spatial_image_draws_the_host_bits(panda: &Spatial, ticks_n: u32) {
    require_qemu();
    let _guard = lock();
    eprintln!(
        "weights: {} ({})",
        panda.weights.display(),
        if panda.shipped { "shipped" } else { "stand-in" }
    );
    let ticks = ticks_n.to_string();
    let (img_samples, img_report) = image_ran(&spatial_image(panda, ticks_n), "image");
    assert_eq!(img_report["scene_kind"], "spatial", "{img_report}");
    assert_eq!(img_report["joints"], 7, "{img_report}");

    let host_report = host_sampled_report(Some(panda), &ticks);
    assert_eq!(host_report["scene_kind"], "spatial", "{host_report}");
    let host_samples = hex_list(&host_report["first_samples_hex"]);

    assert_same_samples(&img_samples, &host_samples);
    assert_same(&img_report, &host_report, &COUNTERS);
    assert_eq!(img_report["ticks"], ticks_n);
    assert_eq!(host_report["colliding_handoffs"], 0, "{host_report}");
    assert_eq!(host_report["handoffs_outside_limits"], 0, "{host_report}");
    // The scene and weights read from their files at run time are the ones the build baked.
    let weights = panda.weights.to_str().unwrap();
    let scene = root().join(panda.scene);
    let h = host_like_image(
        Some(panda),
        &ticks,
        &[
            "--json",
            "--weights",
            weights,
            "--scene",
            scene.to_str().unwrap(),
        ],
    );
    assert_eq!(last_json(&h)["telemetry_fnv"], img_report["telemetry_fnv"]);

    let num = |k: &str| count(&img_report, k);
    let per_sample = num("instructions_per_sample");
    let per_check = num("instructions_per_check");
    let nfe = num("nfe_per_sample");
    // Budgets, with room, so a change in footprint or cost shows up here.
    assert!(per_sample > 0 && num("instructions_per_tick_max") >= per_sample);
    assert!(per_sample < 10 * nfe * num("params"), "{img_report}");
    let per_free_check = num("instructions_per_free_check");
    assert!(per_check > 0 && per_check < per_sample, "{img_report}");
    assert!(
        per_free_check >= per_check,
        "a free check runs the whole test, so on average it costs the most: {img_report}"
    );
    assert!(
        num("instructions_per_check_max") >= per_free_check,
        "{img_report}"
    );
    assert!(num("flash_bytes") < 512 * 1024, "{img_report}");
    assert!(num("ram_bytes") < 4 * 1024, "{img_report}");
    assert!(num("stack_peak_bytes") < 16 * 1024, "{img_report}");
    eprintln!("image: {img_report}\nhost: {host_report}");
}

#[test]
fn spatial_host_loop_hands_on_only_free_configurations_inside_the_limits() {
    let _guard = lock();
    let panda = Spatial::panda();
    let ranges = scene_ranges(&root().join(PANDA_SCENE));
    assert!(
        ranges.len() == 7 && ranges.iter().all(Option::is_some),
        "every Panda joint is limited: {ranges:?}"
    );
    let h = host_built(
        Some(&panda),
        &["--ticks", "50000", "--seed", "11", "--json"],
    );
    assert!(h.status.success(), "host runner failed");
    let r = last_json(&h);
    assert_eq!(r["ticks"], 50_000);
    assert_eq!(r["heap_allocations"], 0, "{r}");
    // Every handed-on configuration, decoded back from telemetry, passes the spatial check
    // and lies inside the model's (and the scene's) joint limits.
    assert_eq!(r["colliding_handoffs"], 0, "{r}");
    assert_eq!(r["handoffs_outside_limits"], 0, "{r}");
    let handoffs = r["handoffs"].as_u64().unwrap();
    let exhausted = r["exhausted"].as_u64().unwrap();
    assert_eq!(handoffs + exhausted, 50_000, "{r}");
    if !panda.shipped {
        // The stand-in misses often enough that the fallback's own draws are checked too.
        assert!(r["fallbacks"].as_u64().unwrap() > 0, "{r}");
    }

    // A model for other limits is refused at boot: periodic joints, and one joint narrowed.
    let dir = target_dir();
    let mut narrowed = ranges.clone();
    narrowed[3] = narrowed[3].map(|[lo, hi]| [lo, 0.5 * (lo + hi)]);
    for (name, ranges) in [("periodic", vec![None; 7]), ("narrowed", narrowed)] {
        let path = dir.join(format!("panda-{name}.postcard"));
        write_if_changed(&path, &stand_in_weights(&ranges, 2));
        let h = host_built(
            Some(&panda),
            &["--weights", path.to_str().unwrap(), "--json"],
        );
        assert_eq!(h.status.code(), Some(35), "{name}: host exit status");
        let stderr = text(&h.stderr);
        let joint = if name == "periodic" { 0 } else { 3 };
        assert!(
            stderr.contains(&format!(
                "boot failed with error code 35: joint {joint} limits differ"
            )),
            "{name}: {stderr}"
        );
        assert_eq!(last_json(&h)["error_code"], 35);
    }
    // And a scene of another arm is refused before anything runs.
    let seed = root().join("scenes/seed.toml");
    let h = host_built(Some(&panda), &["--scene", seed.to_str().unwrap()]);
    assert_eq!(h.status.code(), Some(64));
    assert!(
        text(&h.stderr).contains("the scene's arm has 2 links but this firmware drives 7 joints"),
        "{}",
        text(&h.stderr)
    );
}

/// The Panda's goal-conditioned models, quantised (the firmware's default), in the Cortex-M4F
/// image: reach requests for built-in goals (`ARMFLOW_IMAGE_GOALS`; pose goals with the pose
/// model, position goals with the position model), from the model and from uniform starts, keep
/// the solutions the host's `armflow reach` keeps with the same file, bit for bit, and report
/// instructions per valid solution. (`tests/reach.rs` checks the `f32` models through the
/// firmware loop on the host.)
#[test]
fn panda_reach_image_keeps_the_host_solutions() {
    use armflow_core::reach::GoalKind;
    use common::reach::{PANDA_POSE_INT8, PANDA_POSITION_INT8, host_solutions, panda_goals};
    let _guard = lock();
    std::fs::create_dir_all(target_dir()).unwrap();
    for (kind, file) in [
        (GoalKind::Pose, PANDA_POSE_INT8),
        (GoalKind::Position, PANDA_POSITION_INT8),
    ] {
        let goals = target_dir().join(format!("reach-goals-{kind:?}.csv"));
        panda_goals(&goals, 10, kind);
        let weights = root().join(file);
        let mut cmd = qemu();
        cmd.env("CARGO_TARGET_DIR", target_dir())
            .env("ARMFLOW_IMAGE_SEED", "7")
            .env("ARMFLOW_SCENE", PANDA_SCENE)
            .env("ARMFLOW_WEIGHTS", &weights)
            .env("ARMFLOW_IMAGE_GOALS", &goals)
            .env_remove("ARMFLOW_SCREEN");
        let img = cmd.output().expect("qemu.sh runs");
        eprintln!("reach image, {file}: {}\n{}", img.status, text(&img.stderr));
        assert!(img.status.success(), "{}", text(&img.stdout));
        let stdout = text(&img.stdout);
        let reports: Vec<Value> = stdout
            .lines()
            .filter(|l| l.starts_with("{\"reach\""))
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(reports.len(), 2, "{stdout}");
        for (report, baseline) in reports.iter().zip([false, true]) {
            let host: Vec<String> = host_solutions(&goals, file, baseline, 7)
                .iter()
                .map(|(row, q)| {
                    let hex: Vec<String> = q.iter().map(|b| format!("{b:08x}")).collect();
                    format!("{row}:{}", hex.join(":"))
                })
                .collect();
            assert!(!host.is_empty());
            assert_eq!(
                hex_list(&report["kept_hex"]),
                host,
                "{file}, baseline {baseline}"
            );
            let per_valid = report["instructions_per_valid_solution"].as_u64().unwrap();
            assert!(per_valid > 0, "{report}");
            eprintln!(
                "reach image, {file}, {}: {} of {} draws valid, {per_valid} instructions per valid solution, worst request {}",
                report["reach"],
                report["valid_draws"],
                report["draws"],
                report["worst_request_instructions"]
            );
        }
    }
}

/// An image built with goals of the other kind than its weights' is refused at build time,
/// with one line naming both, and no image.
#[test]
fn reach_image_refuses_goals_of_the_other_kind() {
    use armflow_core::reach::GoalKind;
    use common::reach::{PANDA_POSE_INT8, panda_goals};
    let _guard = lock();
    std::fs::create_dir_all(target_dir()).unwrap();
    let goals = target_dir().join("reach-goals-wrong-kind.csv");
    panda_goals(&goals, 2, GoalKind::Position);
    let mut cmd = qemu();
    cmd.env("CARGO_TARGET_DIR", target_dir())
        .env("ARMFLOW_SCENE", PANDA_SCENE)
        .env("ARMFLOW_WEIGHTS", root().join(PANDA_POSE_INT8))
        .env("ARMFLOW_IMAGE_GOALS", &goals)
        .env_remove("ARMFLOW_SCREEN");
    let img = cmd.output().expect("qemu.sh runs");
    assert!(!img.status.success());
    let err = text(&img.stderr);
    assert!(
        err.contains("ARMFLOW_IMAGE_GOALS holds position goals but")
            && err.contains("is conditioned on pose goals"),
        "{err}"
    );
}

/// The seed image built with the shipped screen (`ARMFLOW_SCREEN`): its loop puts every model
/// draw to the screen before the exact check, and hands on the host runner's configurations
/// with `--screen` (the same telemetry, bit for bit), drawing more candidates than it checks.
#[test]
fn screened_image_hands_on_the_host_configurations() {
    let _guard = lock();
    let screen = root().join("weights/two-link.screen");
    let mut cmd = qemu();
    cmd.env("CARGO_TARGET_DIR", target_dir())
        .env("ARMFLOW_IMAGE_SEED", "7")
        .env("ARMFLOW_IMAGE_TICKS", "1000")
        .env("ARMFLOW_IMAGE_SAMPLES", "100")
        .env("ARMFLOW_SCREEN", &screen)
        .env_remove("ARMFLOW_WEIGHTS")
        .env_remove("ARMFLOW_SCENE");
    let img = cmd.output().expect("qemu.sh runs");
    let (_, img_report) = image_ran(&img, "screened image");
    let h = host_like_image(
        None,
        "1000",
        &["--json", "--screen", screen.to_str().unwrap()],
    );
    assert!(h.status.success(), "host runner failed");
    let host_report = last_json(&h);
    assert_same(&img_report, &host_report, &COUNTERS);
    assert_eq!(img_report["telemetry_fnv"], host_report["telemetry_fnv"]);
    assert!(count(&img_report, "samples_drawn") > count(&img_report, "collision_checks"));
    assert_eq!(img_report["valid_rate"], 1.0);
    eprintln!("screened image: {img_report}");
}
