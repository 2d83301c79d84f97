//! Cross-checks of the firmware loop: the Cortex-M4F image under QEMU against the host runner.
//!
//! Both are built by an inner cargo in `target/firmware` (so they never wait for the outer
//! cargo's lock), the image through `firmware-sim/qemu.sh --icount`. QEMU is required: when it
//! is missing these tests fail and say to run `.ci/test`, which installs it.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::{Mutex, MutexGuard};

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

/// The host runner, built in release.
fn host(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO"))
        .current_dir(root())
        .env("CARGO_TARGET_DIR", target_dir())
        .env_remove("ARMFLOW_WEIGHTS")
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

/// The image for seed 7 and 1,000 ticks under `-icount shift=0`, embedding `weights` (the
/// shipped blob when `None`).
fn image(weights: Option<&Path>) -> Output {
    image_variant(weights, false)
}

/// As [`image`]; `ram` builds the variant that copies the weights into RAM at boot (in a
/// target directory of its own, so switching variants rebuilds nothing).
fn image_variant(weights: Option<&Path>, ram: bool) -> Output {
    require_qemu();
    let mut cmd = Command::new(root().join("firmware-sim/qemu.sh"));
    cmd.arg("--icount");
    if ram {
        cmd.arg("--ram-weights");
    }
    let dir = if ram {
        root().join("target").join("firmware-ram")
    } else {
        target_dir()
    };
    cmd.env("CARGO_TARGET_DIR", dir)
        .env("ARMFLOW_IMAGE_SEED", "7")
        .env("ARMFLOW_IMAGE_TICKS", "1000")
        .env("ARMFLOW_IMAGE_SAMPLES", "100");
    match weights {
        Some(w) => cmd.env("ARMFLOW_WEIGHTS", w),
        None => cmd.env_remove("ARMFLOW_WEIGHTS"),
    };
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

#[test]
fn image_draws_the_host_bits_and_counts_the_same() {
    require_qemu();
    let _guard = lock();
    let img = image(None);
    assert!(img.status.success(), "image failed:\n{}", text(&img.stdout));
    let stdout = text(&img.stdout);
    let samples_line = stdout
        .lines()
        .find(|l| l.starts_with("{\"samples_hex\""))
        .expect("the image prints its first samples");
    let samples: Value = serde_json::from_str(samples_line).unwrap();
    let img_samples = hex_list(&samples["samples_hex"]);
    let img_report = last_json(&img);

    let h = host(&[
        "--seed",
        "7",
        "--ticks",
        "1000",
        "--samples",
        "100",
        "--json",
    ]);
    assert!(h.status.success(), "host runner failed");
    let host_report = last_json(&h);
    let host_samples = hex_list(&host_report["first_samples_hex"]);

    assert_eq!(img_samples.len(), 100);
    for (i, (a, b)) in img_samples.iter().zip(&host_samples).enumerate() {
        assert_eq!(a, b, "sample {i}: image {a}, host {b}");
    }
    assert_eq!(img_samples, host_samples);
    assert_eq!(
        hex_list(&img_report["first_samples_hex"]),
        host_samples[..8].to_vec()
    );
    for key in [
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
    ] {
        assert_eq!(img_report[key], host_report[key], "{key} differs");
    }
    assert_eq!(img_report["ticks"], 1000);
    assert_eq!(host_report["heap_allocations"], 0);
    // The seed scene read from its TOML by the trainer's parser is the one build.rs baked.
    let seed_scene = root().join("scenes/seed.toml");
    let h = host(&[
        "--seed",
        "7",
        "--ticks",
        "1000",
        "--json",
        "--scene",
        seed_scene.to_str().unwrap(),
    ]);
    assert_eq!(last_json(&h)["telemetry_fnv"], img_report["telemetry_fnv"]);

    let num = |k: &str| {
        img_report[k]
            .as_u64()
            .unwrap_or_else(|| panic!("{k} missing: {img_report}"))
    };
    let per_sample = num("instructions_per_sample");
    let per_tick_max = num("instructions_per_tick_max");
    let nfe = num("nfe_per_sample");
    // Budgets, with room, so a change in footprint or cost shows up here.
    assert!(per_sample > 0 && per_tick_max >= per_sample, "{img_report}");
    assert!(per_sample < 10 * nfe * num("params"), "{img_report}");
    assert!(num("flash_bytes") < 512 * 1024, "{img_report}");
    assert!(
        num("ram_bytes") < 4 * 1024,
        "flash variant is the default: {img_report}"
    );
    assert!(num("stack_peak_bytes") < 16 * 1024, "{img_report}");
    eprintln!("image: {img_report}\nhost: {host_report}");
}

#[test]
fn corrupt_blob_is_refused_by_host_and_image() {
    require_qemu();
    let _guard = lock();
    let mut blob = std::fs::read(root().join("weights/two-link.postcard")).unwrap();
    let mid = blob.len() / 2;
    blob[mid] ^= 0x40;
    std::fs::create_dir_all(target_dir()).unwrap();
    let path = target_dir().join("corrupt.postcard");
    std::fs::write(&path, &blob).unwrap();

    let h = host(&["--weights", path.to_str().unwrap(), "--json"]);
    assert_eq!(h.status.code(), Some(5), "host exit status");
    assert!(text(&h.stderr).contains("weight file is corrupt"));
    assert_eq!(last_json(&h)["error_code"], 5);

    let img = image(Some(&path));
    let stdout = text(&img.stdout);
    assert_eq!(img.status.code(), Some(5), "image exit status:\n{stdout}");
    assert!(
        stdout.contains("boot failed: error code 5: weights refused: weight file is corrupt"),
        "{stdout}"
    );
    let report = last_json(&img);
    assert_eq!(report["error_code"], 5);
    assert!(report.get("ticks").is_none(), "no tick ran: {report}");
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
    let params = r["params"].as_u64().unwrap();
    let n = |v: &Value, k: &str| v[k].as_u64().unwrap();
    // The RAM copy costs 4 bytes per parameter of RAM; the flash variant costs them in flash
    // (less the decoder's code, which only the RAM variant carries).
    assert!(n(&r, "ram_bytes") >= 4 * params, "{r}");
    assert!(
        n(&f, "flash_bytes") + 8 * 1024 >= n(&r, "flash_bytes") + 4 * params,
        "{f}\n{r}"
    );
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
