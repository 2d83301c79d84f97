//! Tests of `armflow_trainer::train::net`.

use armflow_core::Activation;
use armflow_core::rng::{Prng, SeedableRng, uniform};
use armflow_trainer::train::Recipe;
use armflow_trainer::train::net::{Net, Tape, Variant};

/// The loss of `net` on one batch.
fn loss(net: &Net, feat: &[f32], emb: &[f32], target: &[f32]) -> f64 {
    let mut tape = Tape::default();
    net.forward(feat, emb, &mut tape);
    let mut grads = net.zeros();
    f64::from(net.backward(feat, emb, target, &mut tape, &mut grads))
}

#[test]
fn gradient_matches_finite_differences() {
    for (activation, residual) in [
        (Activation::Relu, false),
        (Activation::Silu, true),
        (Activation::Silu, false),
    ] {
        let recipe = Recipe {
            channels: 7,
            blocks: 2,
            embedding: 4,
            activation,
            residual,
            ..Recipe::default()
        };
        let arch = recipe.arch(3, 0);
        let mut rng = Prng::seed_from_u64(5);
        let mut net = Net::new(&arch, &mut rng);
        let rows = 9;
        let mut draw =
            |n: usize| -> Vec<f32> { (0..n).map(|_| uniform(&mut rng, -1.0, 1.0)).collect() };
        let feat = draw(rows * arch.input_width() as usize);
        let emb = draw(rows * 4);
        let target = draw(rows * 3);
        let label = format!("{activation:?}, residual {residual}");
        check_gradients(&mut net, [&feat, &emb, &target], &mut rng, &label, |_| {
            false
        });
    }
}

/// Checks `net`'s gradient on one batch (`[features, embeddings, targets]`) against central
/// differences, tensor by tensor along a random direction `u` from `rng`: `(L(p + h u) - L(p -
/// h u)) / 2h` against `g . u`; every tensor has a gradient except those `unused` names, whose
/// gradient is zero.
fn check_gradients(
    net: &mut Net,
    [feat, emb, target]: [&[f32]; 3],
    rng: &mut Prng,
    label: &str,
    unused: impl Fn(usize) -> bool,
) {
    let mut tape = Tape::default();
    net.forward(feat, emb, &mut tape);
    let mut grads = net.zeros();
    net.backward(feat, emb, target, &mut tape, &mut grads);
    let h = 1e-3f32;
    for (i, g) in grads.iter().enumerate() {
        let u: Vec<f32> = (0..g.len()).map(|_| uniform(rng, -1.0, 1.0)).collect();
        let along: f64 = g
            .iter()
            .zip(&u)
            .map(|(&g, &u)| f64::from(g) * f64::from(u))
            .sum();
        let base = net.tensors[i].clone();
        let mut at = |sign: f32| {
            for ((x, &b), &u) in net.tensors[i].iter_mut().zip(&base).zip(&u) {
                *x = b + sign * h * u;
            }
            loss(net, feat, emb, target)
        };
        let numeric = (at(1.0) - at(-1.0)) / (2.0 * f64::from(h));
        net.tensors[i] = base;
        let err = (numeric - along).abs();
        assert!(
            err < 2e-2 * along.abs() + 1e-4,
            "{label}, tensor {i}: numeric {numeric}, gradient {along}"
        );
        if unused(i) {
            assert_eq!(along, 0.0, "{label}, tensor {i}: a gradient");
        } else {
            assert!(along.abs() > 1e-4, "{label}, tensor {i}: no gradient");
        }
    }
}

/// Every block variant's gradient against central differences, with its FiLM layers moved off
/// their zero start so that the scale and shift take part; the time projection, which a FiLM
/// network does not use, has a zero gradient.
#[test]
fn variant_gradients_match_finite_differences() {
    for variant in Variant::ALL {
        let recipe = Recipe {
            channels: 6,
            blocks: 2,
            embedding: 4,
            activation: Activation::Silu,
            residual: true,
            ..Recipe::default()
        };
        let arch = recipe.arch(3, 0);
        let mut rng = Prng::seed_from_u64(9);
        let mut net = Net::with_variant(&arch, variant, &mut rng);
        let core_tensors = 4 + 2 * 2 + 2;
        assert_eq!(
            net.tensors.len(),
            core_tensors + if variant.film { 4 } else { 0 },
            "{variant:?}"
        );
        let mut draw =
            |n: usize| -> Vec<f32> { (0..n).map(|_| uniform(&mut rng, -1.0, 1.0)).collect() };
        for t in &mut net.tensors[core_tensors..] {
            assert!(t.iter().all(|&x| x == 0.0), "FiLM starts at zero");
            *t = draw(t.len()).iter().map(|x| 0.5 * x).collect();
        }
        let rows = 5;
        let feat = draw(rows * arch.input_width() as usize);
        let emb = draw(rows * 4);
        let target = draw(rows * 3);
        let label = format!("{variant:?}");
        // A FiLM network does not use the time projection (tensors 2 and 3).
        let unused = |i| variant.film && (i == 2 || i == 3);
        check_gradients(&mut net, [&feat, &emb, &target], &mut rng, &label, unused);
    }
}

/// The plain variant is the core's network: the same draws, the same tensors.
#[test]
fn the_plain_variant_is_the_network() {
    let arch = Recipe::default().arch(2, 0);
    let a = Net::new(&arch, &mut Prng::seed_from_u64(3));
    let b = Net::with_variant(&arch, Variant::default(), &mut Prng::seed_from_u64(3));
    assert_eq!(a.tensors, b.tensors);
}
