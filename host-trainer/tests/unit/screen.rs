//! Tests of `armflow_trainer::train::screen` and `armflow_trainer::screen`.

use armflow_core::rng::{Prng, SeedableRng, uniform};
use armflow_core::screen::{Screen, ScreenFeatures, format};
use armflow_trainer::scene::LoadedScene;
use armflow_trainer::screen::{LoadedScreen, draw_screened};
use armflow_trainer::train::screen::{
    Labelled, ScreenNet, ScreenRecipe, features, logit, train_screen,
};
use armflow_trainer::weights::LoadedWeights;

#[test]
fn screen_gradient_matches_finite_differences() {
    let recipe = ScreenRecipe {
        channels: 7,
        blocks: 2,
        ..ScreenRecipe::default()
    };
    let arch = recipe.arch(3, 0.0, 1);
    let mut rng = Prng::seed_from_u64(11);
    let net = ScreenNet::new(arch, &mut rng);
    let rows = 13;
    let q: Vec<f32> = (0..rows * 3)
        .map(|_| uniform(&mut rng, -3.0, 3.0))
        .collect();
    let feat = features(arch.features, &q, 3);
    let labels: Vec<f32> = (0..rows).map(|i| (i % 3 == 0) as u8 as f32).collect();
    let (_, grads) = net.loss_and_grad(&feat, &labels, rows);
    let h = 1e-3f32;
    for (i, g) in grads.iter().enumerate() {
        let u: Vec<f32> = (0..g.len()).map(|_| uniform(&mut rng, -1.0, 1.0)).collect();
        let along: f64 = g
            .iter()
            .zip(&u)
            .map(|(&g, &u)| f64::from(g) * f64::from(u))
            .sum();
        let at = |sign: f32| {
            let mut moved = net.clone();
            for (x, &u) in moved.tensors[i].iter_mut().zip(&u) {
                *x += sign * h * u;
            }
            f64::from(moved.loss_and_grad(&feat, &labels, rows).0)
        };
        let numeric = (at(1.0) - at(-1.0)) / (2.0 * f64::from(h));
        assert!(
            (numeric - along).abs() < 2e-2 * along.abs() + 1e-4,
            "tensor {i}: numeric {numeric}, gradient {along}"
        );
        assert!(along.abs() > 1e-5, "tensor {i}: no gradient");
    }
}

#[test]
fn the_trained_network_scores_as_the_core_screen_does() {
    // The trainer's forward pass and the core's score agree to rounding (different summation
    // orders), so the screen the core runs is the one that was trained.
    let recipe = ScreenRecipe {
        channels: 16,
        blocks: 2,
        ..ScreenRecipe::default()
    };
    let arch = recipe.arch(2, 0.0, 4);
    let net = ScreenNet::new(arch, &mut Prng::seed_from_u64(3));
    let core: Screen<_, 2> = Screen::new(arch, net.params()).unwrap();
    let mut rng = Prng::seed_from_u64(4);
    let q: Vec<f32> = (0..200).map(|_| uniform(&mut rng, -3.0, 3.0)).collect();
    let host = net.scores(&features(ScreenFeatures::Periodic, &q, 2), 100);
    for (x, h) in q.chunks_exact(2).zip(host) {
        let c = core.score(&[x[0], x[1]]).unwrap();
        assert!(
            (c - h).abs() <= 1e-5 * (1.0 + h.abs()),
            "core {c}, trainer {h}"
        );
    }
}

#[test]
fn a_screen_learns_the_seed_scene() {
    let scene = LoadedScene::load(None).unwrap();
    let mut rng = Prng::seed_from_u64(1);
    let mut q = vec![0.0f32; 2 * 20_000];
    for x in q.chunks_exact_mut(2) {
        scene.check.uniform(&mut rng, x);
    }
    let free = q.chunks_exact(2).map(|x| scene.check.is_free(x)).collect();
    let data = Labelled { q, free, joints: 2 };
    let recipe = ScreenRecipe {
        channels: 32,
        blocks: 1,
        steps: 1_500,
        batch: 256,
        ..ScreenRecipe::default()
    };
    let trained = train_screen(&recipe, &data, |_| {}).unwrap();
    let fresh: Vec<f32> = (0..2 * 5_000)
        .map(|_| uniform(&mut rng, -3.0, 3.0))
        .collect();
    let scores = trained
        .net
        .scores(&features(ScreenFeatures::Periodic, &fresh, 2), 5_000);
    let right = fresh
        .chunks_exact(2)
        .zip(&scores)
        .filter(|&(x, &s)| (s >= 0.0) == scene.check.is_free(x))
        .count();
    assert!(
        right > 4_600,
        "{right} of 5000 fresh draws classified right"
    );
    let first = trained.loss.first().unwrap().1;
    let last = trained.loss.last().unwrap().1;
    assert!(last < 0.5 * first, "loss {first} -> {last}");
}

#[test]
fn screened_draws_are_the_core_loop_s_bit_for_bit() {
    let w = LoadedWeights::load(None).unwrap();
    let sampler = w.sampler(None, None).unwrap();
    let recipe = ScreenRecipe {
        channels: 8,
        blocks: 1,
        ..ScreenRecipe::default()
    };
    // A random screen that refuses about half of the samples, with a cap of 3, so that both
    // the pass and the cap paths are taken and candidates carry across chunks.
    let plain = recipe.arch(2, 0.0, 3);
    let net = ScreenNet::new(plain, &mut Prng::seed_from_u64(9));
    let some = armflow_trainer::sampling::draw(&w, &sampler, &[], 1_000, 5).unwrap();
    let mut scores = net.scores(&features(ScreenFeatures::Periodic, &some, 2), 1_000);
    scores.sort_by(f32::total_cmp);
    let arch = recipe.arch(2, scores[500], 3);
    let bytes = format::encode(&arch, &net.params()).unwrap();
    let loaded = LoadedScreen::from_bytes(&bytes, "test screen").unwrap();
    let drawn = draw_screened(&w, &sampler, &[], &loaded, 3_000, 17).unwrap();
    let mut storage = vec![0.0f32; arch.param_count()];
    let core: Screen<_, 2> = format::decode(&bytes, &mut storage[..]).unwrap();
    let model = armflow_core::format::decode::<_, 2, armflow_core::model::Dyn>(
        armflow_trainer::weights::DEFAULT_WEIGHTS,
        vec![0.0f32; w.arch().param_count()],
    )
    .unwrap();
    let mut rng = Prng::seed_from_u64(17);
    let (mut candidates, mut passed, mut capped) = (0, 0, 0);
    for q in drawn.q.chunks_exact(2) {
        let s = core.sample(&sampler, &model, &mut rng, &[]).unwrap();
        assert_eq!([q[0].to_bits(), q[1].to_bits()], s.q.map(f32::to_bits));
        candidates += s.candidates as usize;
        passed += usize::from(s.passed);
        capped += usize::from(!s.passed);
    }
    assert_eq!((drawn.candidates, drawn.passed), (candidates, passed));
    assert!(
        capped > 0 && passed > 0 && candidates > 3_000,
        "{capped} {passed} {candidates}"
    );
}

#[test]
fn a_probability_threshold_is_its_logit() {
    assert_eq!(logit(0.5), 0.0);
    assert!((logit(0.9) - 9.0f32.ln()).abs() < 1e-6);
    let w = LoadedWeights::load(None).unwrap();
    let arch = ScreenRecipe::default().arch(3, 0.0, 4);
    let net = ScreenNet::new(arch, &mut Prng::seed_from_u64(1));
    let s = LoadedScreen::from_params(arch, net.params(), "three joints").unwrap();
    let err = s.check_weights(&w).unwrap_err().to_string();
    assert!(err.contains("a screen for 3 joints cannot screen"), "{err}");
    let s = s.with_threshold(0.9).unwrap();
    assert!((s.arch().threshold - logit(0.9)).abs() < 1e-6);
}

/// The threshold rule: the highest threshold whose passed samples stay within 0.02 of the
/// floors, or within 0.005 of the checked samples' figures where those are further off.
#[test]
fn the_threshold_is_the_highest_within_the_bound_or_the_checked_samples() {
    use armflow_trainer::commands::screen::{FIDELITY_BOUND, ThresholdRow, choose, within};
    let row = |threshold, tv, cov| ThresholdRow {
        threshold,
        kept: 0.9,
        kept_free: 0.99,
        free_refused: 0.01,
        tv_above_floor: tv,
        coverage_below_floor: cov,
    };
    let rows = [
        row(0.1, 0.010, 0.012),
        row(0.5, 0.015, 0.019),
        row(0.7, 0.018, 0.024),
        row(0.9, 0.030, 0.031),
    ];
    // Checked samples at the floors: the bound alone decides.
    assert_eq!(choose(&rows, 0.0, 0.0), Some(0.5));
    assert!(within(&rows[1], 0.0, 0.0) && !within(&rows[2], 0.0, 0.0));
    // Checked samples 0.023 below the coverage floor already: up to 0.028 is allowed.
    assert_eq!(choose(&rows, 0.0, 0.023), Some(0.7));
    // Further off on both: the last row too.
    assert_eq!(choose(&rows, 0.026, 0.027), Some(0.9));
    // None within: no choice.
    assert_eq!(
        choose(&[row(0.1, FIDELITY_BOUND + 0.01, 0.0)], 0.0, 0.0),
        None
    );
}
