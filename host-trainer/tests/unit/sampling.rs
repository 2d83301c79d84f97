//! Tests of `armflow_trainer::sampling`.

use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::sampling::{BATCH, draw_with_components};
use armflow_trainer::weights::LoadedWeights;

#[test]
fn draw_is_repeated_sample_bit_for_bit() {
    let w = LoadedWeights::load(None).unwrap();
    let s = w.sampler(None, None).unwrap();
    // Not a multiple of a batch, a block or the thread split.
    let n = BATCH + 37;
    let (flat, labels) = draw_with_components(&w, &s, &[], n, 5).unwrap();
    let mut rng = Prng::seed_from_u64(5);
    let mut q = vec![0.0f32; w.joints()];
    for got in flat.chunks_exact(w.joints()) {
        w.field.sample(&s, &mut rng, &[], &mut q).unwrap();
        let bits = |v: &[f32]| v.iter().map(|a| a.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(got), bits(&q));
    }
    assert_eq!(labels.map(|l| l.len()), Some(n));
}
