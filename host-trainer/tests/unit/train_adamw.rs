//! Tests of `armflow_trainer::train::adamw`.

use armflow_trainer::train::adamw::AdamW;

#[test]
fn the_first_step_moves_every_parameter_by_the_learning_rate_against_its_gradient() {
    // At step 1 the bias-corrected moments are g and g^2, so the step is lr g / (|g| + eps).
    let mut opt = AdamW::new(vec![vec![0.0; 3]], 0.1, 0.0);
    let mut p = vec![vec![1.0f32, -2.0, 0.5]];
    opt.step(&mut p, &[vec![4.0, -0.5, 0.0]]);
    assert!((p[0][0] - 0.9).abs() < 1e-6, "{:?}", p);
    assert!((p[0][1] + 1.9).abs() < 1e-6, "{:?}", p);
    assert_eq!(p[0][2], 0.5, "a zero gradient leaves the parameter");
}

#[test]
fn weight_decay_shrinks_a_parameter_without_gradient() {
    let mut opt = AdamW::new(vec![vec![0.0]], 0.1, 0.5);
    let mut p = vec![vec![2.0f32]];
    opt.step(&mut p, &[vec![0.0]]);
    assert!((p[0][0] - 2.0 * (1.0 - 0.05)).abs() < 1e-6, "{:?}", p);
}

#[test]
fn minimises_a_quadratic() {
    let mut opt = AdamW::new(vec![vec![0.0; 2]], 0.05, 0.0);
    let mut p = vec![vec![3.0f32, -1.0]];
    for _ in 0..2_000 {
        let g = vec![
            p[0].iter()
                .zip([1.0f32, -2.0])
                .map(|(x, c)| 2.0 * (x - c))
                .collect(),
        ];
        opt.step(&mut p, &g);
    }
    assert!(
        (p[0][0] - 1.0).abs() < 1e-2 && (p[0][1] + 2.0).abs() < 1e-2,
        "{:?}",
        p
    );
}
