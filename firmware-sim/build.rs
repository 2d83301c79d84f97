//! Build-time settings of the firmware loop, generated into `OUT_DIR`:
//!
//! * `built.rs` (the library's `built` module): the model shape read from the weight blob's
//!   header with the core's own `read_header`, the blob itself (`include_bytes!`), the scene
//!   as the core's plain data with `Check`, the type of its collision check, and `check()`,
//!   which builds it at boot with the core's builder (`build/scene.rs`), and the image's seed
//!   and tick count. A blob that does not decode, or is for
//!   an arm of another joint count, fails the build with the decoder's message: no image is
//!   built around weights it would refuse.
//! * `weights.rs` (included by the flash variant of the image): the blob's parameters as one
//!   immutable `static [f32; P]`, which lands in `.rodata` (flash) with no RAM copy. They are
//!   read tensor by tensor and then checked by re-encoding them with the core's `encode`: only
//!   a byte-identical round trip is accepted.
//! * For thumb targets: `memory.x` on the linker path and `-Tlink.x` for the binaries.
//!
//! The scene is read, checked and converted by `armflow-scene-file`, as the host runner reads
//! `--scene` and the trainer reads every scene (see `build/scene.rs`).
//!
//! A quantised blob (format version 2, `armflow quantize`) makes the model type
//! `armflow_core::quant::QuantModel` and sets cfg `armflow_quantized`: that model runs from the
//! blob's bytes in place, so `weights.rs` is empty and the word-aligned `BLOB` is the one copy
//! of the weights in flash, checked against its own CRC at boot.
//!
//! Everything generated is data (sizes, the blob's CRC, the parameters as `f32` literals of
//! their exact bits): the conversion from the file is the core's decoder, run here.
//!
//! Environment: `ARMFLOW_WEIGHTS` (a weight file, absolute or relative to the workspace root;
//! default `weights/two-link.int8.postcard`, the quantised seed-scene model), `ARMFLOW_SCENE` (a scene file, the same way; default
//! `scenes/seed.toml`), `ARMFLOW_IMAGE_SEED` (default 7), `ARMFLOW_IMAGE_TICKS` (default
//! 1000), `ARMFLOW_IMAGE_SAMPLES` (samples whose bits the image prints, default 100),
//! `ARMFLOW_IMAGE_BASELINE` (free configurations of the rejection baseline, default 1000),
//! `ARMFLOW_IMAGE_GOALS` (a goal CSV, pose or position goals as `armflow goals` writes them, of
//! the weights' goal kind: the image serves reach requests for them instead of
//! ticks; needs goal-conditioned weights and a spatial scene), `ARMFLOW_SCREEN` (a screen file,
//! `armflow screen`: the image's loop puts every model draw to it before the exact check; sets
//! cfg `armflow_screen` and writes `screen.rs`, its architecture and parameters decoded by the
//! core's screen decoder into a `static` in flash; empty without it).
use armflow_core::format::{self, Header};
use armflow_core::quant::QuantArch;
use armflow_core::reach::GoalKind;
use armflow_core::{Arch, DecodeError};
use armflow_scene_file::SceneSpec;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::{env, fs};

/// The weight file the firmware embeds unless `ARMFLOW_WEIGHTS` names another: the shipped
/// seed-scene model, quantised (`armflow quantize`; the `f32` one is
/// `weights/two-link.postcard`).
const DEFAULT_WEIGHTS: &str = "weights/two-link.int8.postcard";

#[path = "build/scene.rs"]
mod scene;

fn main() {
    let inputs = Inputs::read();
    let decoded = Decoded::of(&inputs).unwrap_or_else(|why| {
        // One line naming the file and the decoder's reason, and no image.
        eprintln!("error: weights {}: {why}", inputs.weights.display());
        std::process::exit(1)
    });
    println!("cargo:rustc-check-cfg=cfg(armflow_quantized)");
    println!("cargo:rustc-check-cfg=cfg(armflow_m0)");
    if decoded.quant.is_some() {
        println!("cargo:rustc-cfg=armflow_quantized");
    }
    println!("cargo:rustc-check-cfg=cfg(armflow_reach)");
    if !inputs.goals.is_empty() {
        let Some(enc) = decoded
            .arch
            .goal
            .filter(|_| matches!(inputs.scene, SceneSpec::Spatial(_)))
        else {
            eprintln!(
                "error: ARMFLOW_IMAGE_GOALS needs a spatial scene and goal-conditioned weights (armflow train --goal); {} is not",
                inputs.weights.display()
            );
            std::process::exit(1)
        };
        if enc.kind != inputs.goals.kind {
            eprintln!(
                "error: ARMFLOW_IMAGE_GOALS holds {} goals but {} is conditioned on {} goals",
                inputs.goals.kind.name(),
                inputs.weights.display(),
                enc.kind.name()
            );
            std::process::exit(1)
        }
        println!("cargo:rustc-cfg=armflow_reach");
    }
    fs::write(inputs.out.join("built.rs"), built_rs(&inputs, &decoded)).unwrap();
    fs::write(inputs.out.join("weights.rs"), weights_rs(&decoded.params)).unwrap();
    println!("cargo:rustc-check-cfg=cfg(armflow_screen)");
    let screen = screen_rs(&inputs, &decoded).unwrap_or_else(|why| {
        eprintln!("error: ARMFLOW_SCREEN: {why}");
        std::process::exit(1)
    });
    if !screen.is_empty() {
        println!("cargo:rustc-cfg=armflow_screen");
    }
    fs::write(inputs.out.join("screen.rs"), screen).unwrap();
    thumb_linker(&inputs.manifest, &inputs.out);
}

/// `screen.rs`: the screen of `ARMFLOW_SCREEN` (none: empty), decoded by the core's screen
/// decoder, as its architecture and one `static` of its parameters.
fn screen_rs(inputs: &Inputs, decoded: &Decoded) -> Result<String, String> {
    use armflow_core::screen::format as screen_format;
    let root = inputs.manifest.parent().unwrap();
    println!("cargo:rerun-if-env-changed=ARMFLOW_SCREEN");
    let Some(path) = env::var_os("ARMFLOW_SCREEN").map(|p| root.join(p)) else {
        return Ok(String::new());
    };
    println!("cargo:rerun-if-changed={}", path.display());
    let bytes = fs::read(&path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let h = screen_format::read_header(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    let a = h.arch;
    if a.joints != decoded.arch.joints {
        return Err(format!(
            "{}: a screen for {} joints, the weights have {}",
            path.display(),
            a.joints,
            decoded.arch.joints
        ));
    }
    if decoded.arch.goal.is_some() {
        return Err("a goal-conditioned model's draws are refined, not screened".into());
    }
    let mut params = vec![0.0f32; a.param_count()];
    screen_format::read_params(&bytes, &h, &mut params)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    a.check_params(&params)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let features = match a.features {
        armflow_core::screen::ScreenFeatures::Periodic => "Periodic",
        armflow_core::screen::ScreenFeatures::Chain => "Chain",
    };
    let activation = match a.activation {
        armflow_core::Activation::Relu => "Relu",
        armflow_core::Activation::Silu => "Silu",
        armflow_core::Activation::SiluFast => "SiluFast",
    };
    let mut p = String::new();
    writeln!(
        p,
        "/// The screen of `ARMFLOW_SCREEN` ({}).",
        path.display()
    )
    .unwrap();
    writeln!(
        p,
        "const SCREEN_ARCH: armflow_core::screen::ScreenArch = armflow_core::screen::ScreenArch {{ joints: {}, channels: {}, blocks: {}, features: armflow_core::screen::ScreenFeatures::{features}, activation: armflow_core::Activation::{activation}, threshold: f32::from_bits({:#010x}), candidates: {} }};",
        a.joints,
        a.channels,
        a.blocks,
        a.threshold.to_bits(),
        a.candidates
    )
    .unwrap();
    p.push_str(&static_f32s(
        "SCREEN_WEIGHTS",
        "Its parameters, decoded at build time: `.rodata`, no RAM copy.",
        &params,
    ));
    Ok(p)
}

/// A build-time setting of the image: a `u64` or `u32` constant of `built.rs` read from the
/// environment.
struct Setting {
    /// The constant.
    name: &'static str,
    /// Its type.
    ty: &'static str,
    /// The environment variable that sets it.
    var: &'static str,
    /// Its value when the variable is unset.
    default: u64,
    /// What it is, for its doc comment.
    doc: &'static str,
}

/// The image's settings, in the order `built.rs` declares them.
const SETTINGS: [Setting; 4] = [
    Setting {
        name: "SEED",
        ty: "u64",
        var: "ARMFLOW_IMAGE_SEED",
        default: 7,
        doc: "The image's generator seed",
    },
    Setting {
        name: "TICKS",
        ty: "u32",
        var: "ARMFLOW_IMAGE_TICKS",
        default: 1000,
        doc: "Ticks the image runs",
    },
    Setting {
        name: "BASELINE",
        ty: "u32",
        var: "ARMFLOW_IMAGE_BASELINE",
        default: 1000,
        doc: "Free configurations the image's rejection baseline draws after the loop (0: none)",
    },
    Setting {
        name: "SAMPLES",
        ty: "u32",
        var: "ARMFLOW_IMAGE_SAMPLES",
        default: 100,
        doc: "Model draws whose bits the image prints",
    },
];

/// Everything the build reads, with cargo told to rerun when any of it changes.
struct Inputs {
    /// The crate's directory.
    manifest: PathBuf,
    /// Where the generated files go.
    out: PathBuf,
    /// The weight file embedded.
    weights: PathBuf,
    /// Its bytes.
    blob: Vec<u8>,
    /// The scene file.
    scene_path: PathBuf,
    /// The scene.
    scene: SceneSpec,
    /// The value of each of [`SETTINGS`].
    settings: [u64; SETTINGS.len()],
    /// The goals of `ARMFLOW_IMAGE_GOALS` (none when unset).
    goals: Goals,
}

/// The goals of a goal CSV: pose goals `x, y, z, qx, qy, qz, qw`, or position goals, whose
/// rows hold `x, y, z` alone.
struct Goals {
    /// Which the CSV's header named.
    kind: GoalKind,
    /// One row a goal, as many numbers as its kind has.
    rows: Vec<Vec<f32>>,
}

impl Goals {
    fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
}

impl Inputs {
    fn read() -> Self {
        let manifest = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").unwrap());
        let root = manifest.parent().unwrap().to_path_buf();
        let out = PathBuf::from(env::var_os("OUT_DIR").unwrap());
        println!("cargo:rerun-if-env-changed=ARMFLOW_WEIGHTS");
        println!("cargo:rerun-if-env-changed=ARMFLOW_SCENE");
        for s in &SETTINGS {
            println!("cargo:rerun-if-env-changed={}", s.var);
        }
        println!("cargo:rerun-if-changed=build.rs");
        println!("cargo:rerun-if-changed=build/scene.rs");
        println!("cargo:rerun-if-changed=memory.x");

        let weights = match env::var_os("ARMFLOW_WEIGHTS") {
            Some(p) => root.join(p),
            None => root.join(DEFAULT_WEIGHTS),
        };
        let scene_path = match env::var_os("ARMFLOW_SCENE") {
            Some(p) => root.join(p),
            None => root.join("scenes/seed.toml"),
        };
        println!("cargo:rerun-if-changed={}", weights.display());
        println!("cargo:rerun-if-changed={}", scene_path.display());

        let blob = fs::read(&weights)
            .unwrap_or_else(|e| panic!("cannot read weights {}: {e}", weights.display()));
        let scene = armflow_scene_file::read(&scene_path).unwrap_or_else(|e| panic!("{e}"));
        let settings = SETTINGS.map(|s| setting(s.var, s.default));
        println!("cargo:rerun-if-env-changed=ARMFLOW_IMAGE_GOALS");
        let goals = match env::var_os("ARMFLOW_IMAGE_GOALS") {
            Some(p) => {
                let path = root.join(p);
                println!("cargo:rerun-if-changed={}", path.display());
                read_goals(&path).unwrap_or_else(|why| {
                    eprintln!("error: goals {}: {why}", path.display());
                    std::process::exit(1)
                })
            }
            None => Goals {
                kind: GoalKind::Pose,
                rows: Vec::new(),
            },
        };
        Self {
            manifest,
            out,
            weights,
            blob,
            scene_path,
            scene,
            settings,
            goals,
        }
    }
}

/// The goals of a goal CSV (header `x,y,z,qx,qy,qz,qw` for pose goals or `x,y,z` for position
/// goals, as `armflow goals` writes them); why not, as one line naming the row. The image checks
/// each again when it builds its `Goal`.
fn read_goals(path: &Path) -> Result<Goals, String> {
    let text = fs::read_to_string(path).map_err(|e| format!("cannot read: {e}"))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let (kind, width) = match lines.next().map(|l| l.replace(' ', "")).as_deref() {
        Some("x,y,z,qx,qy,qz,qw") => (GoalKind::Pose, 7),
        Some("x,y,z") => (GoalKind::Position, 3),
        _ => return Err("the header must be `x,y,z,qx,qy,qz,qw` or `x,y,z`".into()),
    };
    let rows = lines
        .enumerate()
        .map(|(row, l)| {
            let v: Vec<f32> = l
                .split(',')
                .map(|f| f.trim().parse::<f32>())
                .collect::<Result<_, _>>()
                .map_err(|_| format!("row {row}: not a list of numbers"))?;
            if v.len() == width {
                Ok(v)
            } else {
                Err(format!("row {row}: {} numbers, not {width}", v.len()))
            }
        })
        .collect::<Result<_, _>>()?;
    Ok(Goals { kind, rows })
}

/// The value of environment variable `var`, or `default` when it is unset.
fn setting(var: &str, default: u64) -> u64 {
    env::var(var)
        .ok()
        .map(|s| {
            s.trim()
                .parse::<u64>()
                .unwrap_or_else(|e| panic!("{var}: {e}"))
        })
        .unwrap_or(default)
}

/// What the build found in the blob.
struct Decoded {
    /// The shape the firmware is built for.
    arch: Arch,
    /// The blob's parameters (none for a quantised blob: its model runs from the blob's bytes
    /// in place).
    params: Vec<f32>,
    /// For a quantised blob (format version 2), its architecture: the firmware is built for
    /// `armflow_core::quant::QuantModel` (cfg `armflow_quantized`).
    quant: Option<QuantArch>,
}

/// Whether `blob` claims to be a quantised weight file: the magic, then format version 2.
fn claims_quantized(blob: &[u8]) -> bool {
    blob.len() > 4 && blob[..4] == format::MAGIC && blob[4] as u16 == format::QUANTIZED_VERSION
}

impl Decoded {
    /// The blob decoded by the core, checked for the scene's arm; why not, as one line.
    fn of(inputs: &Inputs) -> Result<Self, String> {
        let joints = scene::joints(&inputs.scene) as u32;
        let arm = |arch: &Arch| {
            if arch.joints == joints {
                Ok(())
            } else {
                Err(format!(
                    "the model has {} joints but the scene {} has {joints}",
                    arch.joints,
                    inputs.scene_path.display()
                ))
            }
        };
        if claims_quantized(&inputs.blob) {
            let layout = armflow_core::quant::validate(&inputs.blob).map_err(|e| e.to_string())?;
            arm(&layout.quant.arch)?;
            return Ok(Self {
                arch: layout.quant.arch,
                params: Vec::new(),
                quant: Some(layout.quant),
            });
        }
        let header = format::read_header(&inputs.blob).map_err(|e| e.to_string())?;
        arm(&header.arch)?;
        let params = params_of(&inputs.blob, &header).map_err(|e| e.to_string())?;
        Ok(Self {
            arch: header.arch,
            params,
            quant: None,
        })
    }
}

/// `built.rs`: a table of items, each with its doc comment (one `///` line per line).
fn built_rs(inputs: &Inputs, decoded: &Decoded) -> String {
    let mut s = String::new();
    for (doc, item) in built_items(inputs, decoded) {
        for line in doc.lines() {
            writeln!(s, "/// {line}").unwrap();
        }
        writeln!(s, "{item}").unwrap();
    }
    s
}

/// The items of `built.rs` and their docs.
fn built_items(inputs: &Inputs, decoded: &Decoded) -> Vec<(String, String)> {
    let arch = &decoded.arch;
    let joints = scene::joints(&inputs.scene);
    let blob = inputs.weights.display().to_string();
    let mut items = vec![
        (
            "Joints of the arm the firmware drives (the scene's joint count).".into(),
            format!("pub const JOINTS: usize = {joints};"),
        ),
        (
            "Input-projection width `F` of the model type (a quantised model's: its features).".into(),
            format!(
                "pub const F: usize = {};",
                decoded
                    .quant
                    .map_or(arch.input_width(), |q| q.features())
            ),
        ),
        (
            "Channels `C` of the model type.".into(),
            format!("pub const C: usize = {};", arch.channels),
        ),
        (
            "Time-embedding width `E` of the model type (0: baked time table).".into(),
            format!("pub const E: usize = {};", arch.time_dim()),
        ),
        (
            "Hidden blocks `L` of the model type.".into(),
            format!("pub const L: usize = {};", arch.blocks),
        ),
        (
            "Parameters of the embedded blob's architecture (the RAM copy's length).".into(),
            format!("pub const PARAMS: usize = {};", arch.param_count()),
        ),
        (
            "Whether the blob is a quantised model (format version 2; cfg `armflow_quantized`).".into(),
            format!("pub const QUANTIZED: bool = {};", decoded.quant.is_some()),
        ),
        (
            "Hidden `C x C` layers of a quantised model type (0 for an `f32` one).".into(),
            format!("pub const H: usize = {};", decoded.quant.map_or(0, |q| q.hidden())),
        ),
        (
            "Mixture components of a quantised model type (0 for an `f32` one).".into(),
            format!("pub const K: usize = {};", decoded.quant.map_or(0, |q| q.arch.components)),
        ),
        match decoded.quant {
            None => (
                "The model type the firmware is built for, over parameter storage `S`.".into(),
                "pub type FirmwareModel<S> = armflow_core::Model<S, JOINTS, F, C, E, L>;".into(),
            ),
            Some(_) => (
                "The model type the firmware is built for, over the blob's bytes `S` (the\n\
                 quantised model runs from them in place)."
                    .into(),
                "pub type FirmwareModel<S> = armflow_core::quant::QuantModel<S, JOINTS, F, C, H, K>;"
                    .into(),
            ),
        },
        (
            "Where the embedded weight blob was read from at build time.".into(),
            format!("pub const BLOB_PATH: &str = {blob:?};"),
        ),
        (
            "Bytes of the embedded weight blob.".into(),
            format!("pub const BLOB_LEN: usize = {};", inputs.blob.len()),
        ),
        (
            "Word-aligned bytes, so a quantised model's kernels can load its tensors by words.".into(),
            "#[repr(C, align(4))]\npub struct Aligned<const N: usize>(pub [u8; N]);".into(),
        ),
        (
            "The embedded weight blob, word-aligned: the one copy of the weights in flash for a\n\
             quantised model, and the bytes its CRC is checked over at boot."
                .into(),
            format!(
                "pub static BLOB_WORDS: Aligned<BLOB_LEN> = Aligned(*include_bytes!({blob:?}));"
            ),
        ),
        (
            "The embedded weight blob.".into(),
            "pub static BLOB: &[u8] = &BLOB_WORDS.0;".into(),
        ),
        (
            "CRC-32 of the blob the build decoded (the flash variant's parameters are that\n\
             blob's; boot checks the embedded blob against it)."
                .into(),
            format!("pub const PREBUILT_CRC: u32 = {:#010x};", header_crc(&inputs.blob)),
        ),
    ];
    items.extend(scene::items(&inputs.scene, &inputs.scene_path));
    items.extend(goals_items(&inputs.goals));
    for (s, v) in SETTINGS.iter().zip(inputs.settings) {
        items.push((
            format!(
                "{} (`{}` at build time, default {}).",
                s.doc, s.var, s.default
            ),
            format!("pub const {}: {} = {v};", s.name, s.ty),
        ));
    }
    items
}

/// The items of the goals the image serves reach requests for, each number by its bits: the
/// pose goals and the position goals, one of them empty.
fn goals_items(goals: &Goals) -> [(String, String); 2] {
    let of = |kind: GoalKind| -> String {
        if goals.kind != kind {
            return String::new();
        }
        let rows: Vec<String> = goals
            .rows
            .iter()
            .map(|g| {
                let v: Vec<String> = g
                    .iter()
                    .map(|x| format!("f32::from_bits({:#010x})", x.to_bits()))
                    .collect();
                format!("[{}]", v.join(", "))
            })
            .collect();
        rows.join(",\n    ")
    };
    [
        (
            "Pose goals `x, y, z, qx, qy, qz, qw` the image serves reach requests for
             (`ARMFLOW_IMAGE_GOALS` at build time with a pose header, cfg `armflow_reach`; none
             by default)."
                .into(),
            format!(
                "pub const POSE_GOALS: &[[f32; 7]] = &[{}];",
                of(GoalKind::Pose)
            ),
        ),
        (
            "Position goals `x, y, z` the image serves reach requests for (`ARMFLOW_IMAGE_GOALS`
             at build time with a position header, cfg `armflow_reach`; none by default)."
                .into(),
            format!(
                "pub const POSITION_GOALS: &[[f32; 3]] = &[{}];",
                of(GoalKind::Position)
            ),
        ),
    ]
}

/// `weights.rs`: the blob's parameters as one `static`.
fn weights_rs(params: &[f32]) -> String {
    static_f32s(
        "WEIGHTS",
        "The blob's parameters, decoded at build time: `.rodata`, no RAM copy.",
        params,
    )
}

/// `static NAME: [f32; N] = [...];` with its doc line, eight values (their exact bits) a line.
fn static_f32s(name: &str, doc: &str, params: &[f32]) -> String {
    let mut p = String::new();
    writeln!(p, "/// {doc}").unwrap();
    writeln!(p, "static {name}: [f32; {}] = [", params.len()).unwrap();
    for chunk in params.chunks(8) {
        let row: Vec<String> = chunk.iter().map(|v| format!("{v:?}")).collect();
        writeln!(p, "    {},", row.join(", ")).unwrap();
    }
    writeln!(p, "];").unwrap();
    p
}

/// For a thumb target: `memory.x` where the linker finds it, and cortex-m-rt's `link.x`.
fn thumb_linker(manifest: &Path, out: &Path) {
    let target = env::var("TARGET").unwrap();
    if !target.starts_with("thumb") {
        return;
    }
    // ARMv6-M runs on QEMU's micro:bit (nRF51822: 256 KiB flash, 16 KiB RAM, a 16 MHz core
    // clock): cfg `armflow_m0` tells the image.
    println!("cargo:rustc-check-cfg=cfg(armflow_m0)");
    if target.starts_with("thumbv6m") {
        println!("cargo:rustc-cfg=armflow_m0");
    }
    let memory = if target.starts_with("thumbv6m") {
        "memory-microbit.x"
    } else {
        "memory.x"
    };
    println!("cargo:rerun-if-changed=memory-microbit.x");
    fs::copy(manifest.join(memory), out.join("memory.x")).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-link-arg-bins=-Tlink.x");
    println!("cargo:rustc-link-arg-bins=--nmagic");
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
        Err(e) => Err(e.into()),
    }
}
