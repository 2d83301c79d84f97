//! Build-time settings of the firmware loop, generated into `OUT_DIR`:
//!
//! * `built.rs` (the library's `built` module): the model shape read from the weight blob's
//!   header with the core's own `read_header`, the blob itself (`include_bytes!`), the seed
//!   scene as constants, and the image's seed and tick count. When the blob is unreadable the
//!   provisional shape is used, so a corrupt blob still builds and is refused at boot.
//! * `weights.rs` (included by the flash variant of the image): the blob's parameters as one
//!   immutable `static [f32; P]`, which lands in `.rodata` (flash) with no RAM copy. They are
//!   read tensor by tensor and then checked by re-encoding them with the core's `encode`: only
//!   a byte-identical round trip is accepted.
//! * For thumb targets: `memory.x` on the linker path and `-Tlink.x` for the binaries.
//!
//! Environment: `ARMFLOW_WEIGHTS` (a weight file, absolute or relative to the workspace root;
//! default `weights/seed.postcard`), `ARMFLOW_IMAGE_SEED` (default 7), `ARMFLOW_IMAGE_TICKS`
//! (default 1000), `ARMFLOW_IMAGE_SAMPLES` (samples whose bits the image prints, default 100).
use armflow_core::format::{self, Header};
use armflow_core::{Activation, Arch, DecodeError, Features, Solver, TimeConditioning};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::{env, fs};

/// The shape used when the blob cannot be read: the trainer's preset as shipped (periodic
/// features, 48 channels, 3 ReLU blocks, a time table baked for midpoint with 4 steps, whose 8
/// time points are k/8).
fn provisional(joints: u32) -> Arch {
    Arch {
        joints,
        cond: 0,
        components: 0,
        features: Features::Periodic,
        channels: 48,
        blocks: 3,
        activation: Activation::Relu,
        residual: false,
        time: TimeConditioning::Table { points: 8 },
        solver: Solver::Midpoint,
        steps: 4,
    }
}

#[path = "src/scene_file.rs"]
mod scene_file;

fn main() {
    let manifest = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").unwrap());
    let root = manifest.parent().unwrap().to_path_buf();
    let out = PathBuf::from(env::var_os("OUT_DIR").unwrap());
    for var in [
        "ARMFLOW_WEIGHTS",
        "ARMFLOW_IMAGE_SEED",
        "ARMFLOW_IMAGE_TICKS",
        "ARMFLOW_IMAGE_SAMPLES",
    ] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=memory.x");

    let weights = match env::var_os("ARMFLOW_WEIGHTS") {
        Some(p) => root.join(p),
        None => root.join("weights/seed.postcard"),
    };
    let scene_path = root.join("scenes/seed.toml");
    println!("cargo:rerun-if-changed={}", weights.display());
    println!("cargo:rerun-if-changed={}", scene_path.display());

    let blob = fs::read(&weights)
        .unwrap_or_else(|e| panic!("cannot read weights {}: {e}", weights.display()));
    let (links, obstacles) = seed_scene(&scene_path);
    let joints = links.len() as u32;

    let header = format::read_header(&blob);
    // Only a blob for the arm the firmware drives sets the shape; any other is refused at boot
    // (as a joint mismatch or a decode error) by a build of the provisional shape.
    let arch = match &header {
        Ok(h) if h.arch.joints == joints => h.arch,
        _ => provisional(joints),
    };
    let prebuilt = header.and_then(|h| params_of(&blob, &h));
    if let Err(e) = &prebuilt {
        println!(
            "cargo:warning=weights {} do not decode ({e}); the image will refuse them at boot",
            weights.display()
        );
    }

    let mut s = String::new();
    let w = &mut s;
    writeln!(
        w,
        "/// Joints of the arm the firmware drives (the seed scene's link count)."
    )
    .unwrap();
    writeln!(w, "pub const JOINTS: usize = {joints};").unwrap();
    writeln!(w, "/// Input-projection width `F` of the model type.").unwrap();
    writeln!(w, "pub const F: usize = {};", arch.input_width()).unwrap();
    writeln!(w, "/// Channels `C` of the model type.").unwrap();
    writeln!(w, "pub const C: usize = {};", arch.channels).unwrap();
    writeln!(
        w,
        "/// Time-embedding width `E` of the model type (0: baked time table)."
    )
    .unwrap();
    writeln!(w, "pub const E: usize = {};", arch.time_dim()).unwrap();
    writeln!(w, "/// Hidden blocks `L` of the model type.").unwrap();
    writeln!(w, "pub const L: usize = {};", arch.blocks).unwrap();
    writeln!(
        w,
        "/// Parameters of the embedded blob's architecture (the RAM copy's length)."
    )
    .unwrap();
    writeln!(w, "pub const PARAMS: usize = {};", arch.param_count()).unwrap();
    writeln!(
        w,
        "/// The model type the firmware is built for, over parameter storage `S`."
    )
    .unwrap();
    writeln!(
        w,
        "pub type FirmwareModel<S> = armflow_core::Model<S, JOINTS, F, C, E, L>;"
    )
    .unwrap();
    writeln!(
        w,
        "/// Where the embedded weight blob was read from at build time."
    )
    .unwrap();
    writeln!(
        w,
        "pub const BLOB_PATH: &str = {:?};",
        weights.display().to_string()
    )
    .unwrap();
    writeln!(w, "/// The embedded weight blob.").unwrap();
    writeln!(
        w,
        "pub static BLOB: &[u8] = include_bytes!({:?});",
        weights.display().to_string()
    )
    .unwrap();
    writeln!(
        w,
        "/// What the build found decoding the blob: its CRC-32, or the core's error (then the"
    )
    .unwrap();
    writeln!(
        w,
        "/// flash variant's parameters are empty and boot refuses the blob)."
    )
    .unwrap();
    let pre = match &prebuilt {
        Ok(_) => format!("Ok({:#010x})", header_crc(&blob)),
        Err(e) => format!("Err(armflow_core::DecodeError::{e:?})"),
    };
    writeln!(
        w,
        "pub const PREBUILT: Result<u32, armflow_core::DecodeError> = {pre};"
    )
    .unwrap();
    writeln!(w, "/// Link lengths of the seed scene's arm, base first.").unwrap();
    let links_src: Vec<String> = links.iter().map(|v| lit(*v)).collect();
    writeln!(
        w,
        "pub const LINKS: [f32; JOINTS] = [{}];",
        links_src.join(", ")
    )
    .unwrap();
    writeln!(w, "/// Obstacles of the seed scene.").unwrap();
    let obs: Vec<String> = obstacles
        .iter()
        .map(|[x, y, r]| {
            format!(
                "armflow_core::Circle::new({}, {}, {})",
                lit(*x),
                lit(*y),
                lit(*r)
            )
        })
        .collect();
    writeln!(
        w,
        "pub const OBSTACLES: [armflow_core::Circle; {}] = [{}];",
        obs.len(),
        obs.join(", ")
    )
    .unwrap();
    writeln!(
        w,
        "/// Obstacle capacity of the scene type (the seed scene's count, at least 1)."
    )
    .unwrap();
    writeln!(
        w,
        "pub const OBSTACLE_CAPACITY: usize = {};",
        obstacles.len().max(1)
    )
    .unwrap();
    for (name, var, default, doc) in [
        (
            "SEED",
            "ARMFLOW_IMAGE_SEED",
            7u64,
            "The image's generator seed",
        ),
        ("TICKS", "ARMFLOW_IMAGE_TICKS", 1000, "Ticks the image runs"),
        (
            "SAMPLES",
            "ARMFLOW_IMAGE_SAMPLES",
            100,
            "Model draws whose bits the image prints",
        ),
    ] {
        let v = env::var(var)
            .ok()
            .map(|s| {
                s.trim()
                    .parse::<u64>()
                    .unwrap_or_else(|e| panic!("{var}: {e}"))
            })
            .unwrap_or(default);
        let ty = if name == "SEED" { "u64" } else { "u32" };
        writeln!(w, "/// {doc} (`{var}` at build time, default {default}).").unwrap();
        writeln!(w, "pub const {name}: {ty} = {v};").unwrap();
    }
    fs::write(out.join("built.rs"), s).unwrap();

    let mut p = String::new();
    let params = prebuilt.unwrap_or_default();
    writeln!(
        p,
        "/// The blob's parameters, decoded at build time: `.rodata`, no RAM copy."
    )
    .unwrap();
    writeln!(p, "static WEIGHTS: [f32; {}] = [", params.len()).unwrap();
    for chunk in params.chunks(8) {
        let row: Vec<String> = chunk.iter().map(|v| format!("{v:?}")).collect();
        writeln!(p, "    {},", row.join(", ")).unwrap();
    }
    writeln!(p, "];").unwrap();
    fs::write(out.join("weights.rs"), p).unwrap();

    let target = env::var("TARGET").unwrap();
    if target.starts_with("thumb") {
        fs::copy(manifest.join("memory.x"), out.join("memory.x")).unwrap();
        println!("cargo:rustc-link-search={}", out.display());
        println!("cargo:rustc-link-arg-bins=-Tlink.x");
        println!("cargo:rustc-link-arg-bins=--nmagic");
    }
}

/// An `f32` as a literal that reproduces its exact bits.
fn lit(v: f32) -> String {
    format!("f32::from_bits({:#010x})", v.to_bits())
}

/// The CRC-32 in the blob's trailer.
fn header_crc(blob: &[u8]) -> u32 {
    let t = &blob[blob.len() - 4..];
    u32::from_le_bytes([t[0], t[1], t[2], t[3]])
}

/// The parameters of a blob whose header checked, read by the core's own reader and accepted
/// only if the core's encoder gives back the very same bytes.
fn params_of(blob: &[u8], h: &Header) -> Result<Vec<f32>, DecodeError> {
    let mut params = vec![0.0f32; h.arch.param_count()];
    format::read_params(blob, h, &mut params)?;
    match format::encode(&h.arch, &params) {
        Ok(again) if again == blob => Ok(params),
        Ok(_) => Err(DecodeError::Malformed {
            offset: 0,
            what: "build-time round trip",
        }),
        Err(e) => Err(e),
    }
}

/// The seed scene's link lengths and circles `[x, y, r]`, read by the same module as the host
/// runner reads `--scene`.
fn seed_scene(path: &Path) -> (Vec<f32>, Vec<[f32; 3]>) {
    let text = fs::read_to_string(path).unwrap();
    scene_file::parse(&text, &path.display().to_string()).unwrap()
}
