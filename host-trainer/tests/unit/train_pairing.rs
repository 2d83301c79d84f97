//! Tests of `armflow_trainer::train::pairing`.

use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::train::{distance_sq, ot_pairs};

#[test]
fn ot_pairing_is_a_permutation_that_shortens_paths() {
    let mut rng = Prng::seed_from_u64(1);
    let d = 2;
    let data: Vec<f32> = (0..200)
        .map(|i| ((i * 37) % 100) as f32 * 0.06 - 3.0)
        .collect();
    let (x0, x1) = ot_pairs(&data, d, 50, &[true; 2], None, &mut rng, |_| {});
    let mut a: Vec<u32> = data.iter().map(|v| v.to_bits()).collect();
    let mut b: Vec<u32> = x1.iter().map(|v| v.to_bits()).collect();
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(a, b, "every configuration is used once");
    let cost = |x: &[f32]| -> f64 {
        (0..100)
            .map(|i| distance_sq(&x0[i * d..(i + 1) * d], &x[i * d..(i + 1) * d], &[true; 2]))
            .sum()
    };
    assert!(cost(&x1) < cost(&data) * 0.8);
}
