//! Tests of `armflow_trainer::train::Field` and `train_field`: a trained network sampled on the
//! host as it is.

use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Sampler, Solver, format};
use armflow_trainer::data::{Rejection, rejection_sample};
use armflow_trainer::sampling::draw;
use armflow_trainer::scene::LoadedScene;
use armflow_trainer::train::net::Variant;
use armflow_trainer::train::{Given, Mixture, Recipe, train, train_field};
use armflow_trainer::weights::LoadedWeights;
use std::path::Path;

fn panda() -> LoadedScene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/panda-shelf.toml");
    LoadedScene::load(Some(&path)).unwrap()
}

/// A short run on the Panda (limited joints, so the latent's map takes part) with a
/// two-component table, and its training data in the latent.
fn short_run() -> (Recipe, Vec<f32>, Mixture) {
    let scene = panda();
    let d = scene.joints();
    let limits = scene.check.limits();
    let mut rng = Prng::seed_from_u64(4);
    let mut data =
        rejection_sample(&*scene.check, 400, &mut rng, Rejection::default(), |_| {}).unwrap();
    for q in data.chunks_exact_mut(d) {
        limits.to_latent(q);
    }
    let labels: Vec<u32> = (0..400).map(|i| (i % 2) as u32).collect();
    let mixture = Mixture {
        k: 2,
        labels,
        weights: vec![0.5, 0.5],
        means: [vec![0.3; d], vec![-0.3; d]].concat(),
        scales: vec![0.9; 2 * d],
    };
    let recipe = Recipe {
        channels: 16,
        mixture_channels: 16,
        steps: 200,
        batch: 64,
        ot_chunk: 1,
        limits,
        ..Recipe::default()
    };
    (recipe, data, mixture)
}

/// The host field of the core's own network draws what the exported weight file draws
/// through the core's sampler, from the same stream: the same starts and components, and ends
/// within rounding (the host's matrix products sum in another order than the core's kernels).
#[test]
fn a_plain_field_draws_what_its_weight_file_draws() {
    let (recipe, data, mixture) = short_run();
    let given = Given {
        mixture: Some(&mixture),
        ..Given::default()
    };
    let t = train(&data, 7, &recipe, given, |_| {}, |_, _| {}).unwrap();
    let field = train_field(&data, 7, &recipe, given, |_| {}, |_, _| {}).unwrap();
    let bytes = format::encode(&t.arch, &t.params).unwrap();
    let w = LoadedWeights::from_bytes(&bytes, "trained").unwrap();
    for k in [1, 4] {
        let sampler = Sampler::new(Solver::Euler, k).unwrap();
        let core = draw(&w, &sampler, &[], 300, 11).unwrap();
        let host = field.sample(&sampler, 300, 11).unwrap();
        let worst = core
            .iter()
            .zip(&host)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        assert!(worst < 1e-4, "Euler x {k}: largest difference {worst}");
        assert!(host.iter().any(|&x| x != 0.0));
    }
}

/// A variant trains, samples inside the limits, and cannot be exported: `train` refuses it in
/// one message naming it.
#[test]
fn a_variant_trains_and_samples_but_has_no_weight_file() {
    let (recipe, data, mixture) = short_run();
    let recipe = Recipe {
        residual: true,
        variant: Variant {
            film: true,
            norm: true,
        },
        ..recipe
    };
    let given = Given {
        mixture: Some(&mixture),
        ..Given::default()
    };
    let e = train(&data, 7, &recipe, given, |_| {}, |_, _| {}).unwrap_err();
    assert_eq!(
        e.to_string(),
        "a block variant (film+norm) has no weight format"
    );
    let field = train_field(&data, 7, &recipe, given, |_| {}, |_, _| {}).unwrap();
    let q = field
        .sample(&Sampler::new(Solver::Euler, 2).unwrap(), 200, 3)
        .unwrap();
    let limits = panda().check.limits();
    for row in q.chunks_exact(7) {
        assert!(limits.contains(row), "{row:?}");
    }
    assert_eq!(
        q,
        field
            .sample(&Sampler::new(Solver::Euler, 2).unwrap(), 200, 3)
            .unwrap()
    );
    let midpoint = Sampler::new(Solver::Midpoint, 2).unwrap();
    assert!(field.sample(&midpoint, 10, 0).is_err());
    let plain_blocks = Recipe {
        residual: false,
        ..recipe
    };
    let e = train_field(&data, 7, &plain_blocks, given, |_| {}, |_, _| {})
        .err()
        .unwrap();
    assert!(e.to_string().contains("needs residual blocks"), "{e}");
}
