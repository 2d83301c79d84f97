//! Tests of `armflow_trainer::train::pairing`.

use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::train::{joint_diff, ot_pairs};

/// Squared distance between two configurations, wrapped on the joints `periodic` marks: the
/// cost the pairing minimises.
fn distance_sq(a: &[f32], b: &[f32], periodic: &[bool]) -> f64 {
    a.iter()
        .zip(b)
        .zip(periodic)
        .map(|((&x, &y), &p)| {
            let d = joint_diff(x, y, p);
            (d as f64) * (d as f64)
        })
        .sum()
}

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
