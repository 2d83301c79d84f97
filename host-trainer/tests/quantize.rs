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

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armflow-quant-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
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
    }
}

#[test]
fn the_shipped_int8_file_is_what_quantize_writes() {
    let d = scratch("shipped");
    let out = d.join("w8.postcard");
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
    let mut eight = args(None, &d.join("w8-8.postcard"));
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
    let out = d.join("x.postcard");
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
