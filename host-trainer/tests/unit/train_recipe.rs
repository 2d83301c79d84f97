//! Tests of `armflow_trainer::train::recipe`.

use armflow_trainer::train::Recipe;

#[test]
fn schedule_warms_up_then_decays() {
    let r = Recipe {
        steps: 1000,
        warmup: 100,
        ..Recipe::default()
    };
    assert!(r.lr_at(0) < r.lr_at(99));
    assert!((r.lr_at(100) - r.lr).abs() < 1e-12);
    assert!(r.lr_at(999) < r.lr * 0.02);
}
