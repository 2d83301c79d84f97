//! `armflow quantize` and the quantised model in every command that loads weights.

use armflow_core::format;
use armflow_core::quant::{self, QuantModel};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::cli::{EvalArgs, InfoArgs, ModelArgs, QuantizeArgs};
use armflow_trainer::commands;
use armflow_trainer::weights::LoadedWeights;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// An empty folder of its own for the test `name`, removed when dropped.
fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("armflow-quant-{name}-"))
        .tempdir()
        .unwrap()
}

fn args(weights: Option<&Path>, out: &Path) -> QuantizeArgs {
    QuantizeArgs {
        weights: weights.map(Path::to_path_buf),
        out: out.to_path_buf(),
        act_bits: 16,
        calibration: 2_000,
        seed: 1,
        headroom: 1.25,
        no_fold: false,
        json: false,
        scene: None,
    }
}

#[test]
fn the_shipped_int8_file_is_what_quantize_writes() {
    let d = scratch("shipped");
    let out = d.path().join("w8.postcard");
    let report = commands::quantize::run_quantize(&args(None, &out)).unwrap();
    let shipped = std::fs::read(root().join("weights/two-link.int8.postcard")).unwrap();
    assert_eq!(
        std::fs::read(&out).unwrap(),
        shipped,
        "quantize is reproducible"
    );
    assert_eq!(report.bytes, shipped.len());
    assert!(report.bytes <= 8 * 1024);
    assert!(report.folded && report.macs_per_eval == 3440);
    assert!(
        report.velocity_rms_error < 0.05 * report.velocity_rms,
        "{report:?}"
    );
    // 8-bit activations and an unfolded network are quantisable too.
    let mut eight = args(None, &d.path().join("w8-8.postcard"));
    eight.act_bits = 8;
    eight.no_fold = true;
    let r = commands::quantize::run_quantize(&eight).unwrap();
    assert!(!r.folded && r.act_bits == 8 && r.macs_per_eval == 40 * 4 + 3 * 1600 + 80);
}

#[test]
fn the_trainer_samples_the_quantised_model_with_the_cores_bits() {
    let path = root().join("weights/two-link.int8.postcard");
    let w = LoadedWeights::load(Some(&path)).unwrap();
    assert_eq!(w.header.version, format::QUANTIZED_VERSION);
    let sampler = w.sampler(None, None).unwrap();
    assert_eq!(sampler.nfe(), 8);
    let flat = armflow_trainer::sampling::draw(&w, &sampler, &[], 200, 5).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let m: QuantModel<_, 2, 4, 40, 2, 4> = quant::decode(&bytes[..]).unwrap();
    let mut rng = Prng::seed_from_u64(5);
    for q in flat.chunks_exact(2) {
        let c: [f32; 2] = sampler.sample(&m, &mut rng, &[]).unwrap();
        assert_eq!(
            [q[0].to_bits(), q[1].to_bits()],
            [c[0].to_bits(), c[1].to_bits()]
        );
    }
    // A baked table only knows its own grid, as for an f32 model.
    assert!(
        w.sampler(Some(armflow_core::Solver::Euler), Some(3))
            .is_err()
    );
}

#[test]
fn eval_and_info_take_a_quantised_file() {
    let path = root().join("weights/two-link.int8.postcard");
    let r = commands::eval::evaluate(&EvalArgs {
        scene: None,
        model: ModelArgs {
            weights: Some(path.clone()),
            seed: 0,
            steps: None,
            solver: None,
            cond: None,
        },
        n: 2_000,
        seeds: None,
        json: true,
        screen: None,
        threshold: None,
    })
    .unwrap();
    assert!(r.free_rate > 0.98, "{}", r.free_rate);
    let mut out = Vec::new();
    commands::info::run_to(
        &InfoArgs {
            weights: Some(path),
            file: None,
            json: false,
        },
        &mut out,
    )
    .unwrap();
    let text = String::from_utf8(out).unwrap();
    for needle in [
        "version 2 (quantised)",
        "int8 weights (3440 bytes), 16-bit activations",
        "activation scale",
        "weight scales   input",
        "shape           (D=2, F=4, C=40, H=2, K=4), supported",
    ] {
        assert!(text.contains(needle), "{needle}:\n{text}");
    }
}

#[test]
fn what_cannot_be_quantised_is_an_input_error() {
    let d = scratch("refuse");
    let out = d.path().join("x.postcard");
    let int8 = root().join("weights/two-link.int8.postcard");
    let e = commands::quantize::run_quantize(&args(Some(&int8), &out)).unwrap_err();
    assert_eq!(armflow_trainer::error::exit_code(&e), 2);
    assert!(e.to_string().contains("already quantised"), "{e}");
    let embedding = root().join("weights/two-link-embedding.postcard");
    let e = commands::quantize::run_quantize(&args(Some(&embedding), &out)).unwrap_err();
    assert_eq!(armflow_trainer::error::exit_code(&e), 2);
    assert!(e.to_string().contains("time embedding"), "{e}");
    assert!(!out.exists(), "nothing written");
}

#[test]
fn a_goal_conditioned_model_is_calibrated_on_its_scenes_goals() {
    let d = scratch("goal");
    let out = d.path().join("pose8.postcard");
    let pose = root().join("weights/panda-shelf.pose.postcard");
    let mut a = args(Some(&pose), &out);
    // Without the scene the goals would come from, and with a scene for a goal-free model:
    // one-line input errors, nothing written.
    let e = commands::quantize::run_quantize(&a).unwrap_err();
    assert_eq!(armflow_trainer::error::exit_code(&e), 2);
    assert!(e.to_string().contains("give --scene"), "{e}");
    let mut plain = args(None, &out);
    plain.scene = Some(root().join("scenes/seed.toml"));
    let e = commands::quantize::run_quantize(&plain).unwrap_err();
    assert!(e.to_string().contains("takes no goal"), "{e}");
    assert!(!out.exists(), "nothing written");

    // The goals must come from the model's own arm.
    a.scene = Some(root().join("scenes/ur5-cell.toml"));
    let e = commands::quantize::run_quantize(&a).unwrap_err();
    assert!(
        e.to_string().contains("has 6 joints but the model 7"),
        "{e}"
    );
    assert!(!out.exists(), "nothing written");

    a.scene = Some(root().join("scenes/panda-shelf.toml"));
    let report = commands::quantize::run_quantize(&a).unwrap();
    // The shipped student, trained with a pose loss, quantises to 8.9% RMS velocity error
    // (3.3% for the student before the pose loss); its int8 draws still end valid 83.0% of
    // the time against the f32 file's 83.5% (BENCHMARKS.md, "Reach").
    assert!(
        report.velocity_rms_error < 0.10 * report.velocity_rms,
        "{report:?}"
    );
    let f32_arch = LoadedWeights::load(Some(&pose)).unwrap().header.arch;
    let w = LoadedWeights::load(Some(&out)).unwrap();
    assert_eq!(w.header.version, format::QUANTIZED_VERSION);
    assert_eq!(
        w.header.arch.goal, f32_arch.goal,
        "the goal encoding is kept"
    );
    assert_eq!(w.header.arch.cond, 9);
    // The run-time-shaped model and the fixed-size one give the same bits for a goal.
    let bytes = std::fs::read(&out).unwrap();
    let any: quant::DynQuantModel<_, 7> = quant::decode(&bytes[..]).unwrap();
    let fixed: QuantModel<_, 7, 14, 64, 2, 0> = quant::decode(&bytes[..]).unwrap();
    let sampler = armflow_core::Sampler::for_model(any.arch()).unwrap();
    let goal = [0.3f32, -0.2, 0.5, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let mut r1 = Prng::seed_from_u64(3);
    let mut r2 = Prng::seed_from_u64(3);
    for _ in 0..20 {
        let q1: [f32; 7] = sampler.sample(&any, &mut r1, &goal).unwrap();
        let q2: [f32; 7] = sampler.sample(&fixed, &mut r2, &goal).unwrap();
        assert_eq!(q1.map(f32::to_bits), q2.map(f32::to_bits));
    }
    // A goal of the wrong width is a typed error, not a panic.
    let short: Result<[f32; 7], _> = sampler.sample(&any, &mut r1, &goal[..3]);
    assert!(short.is_err());
}
