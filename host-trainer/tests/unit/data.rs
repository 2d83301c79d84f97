//! Tests of `armflow_trainer::data`.

use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::data::{Rejection, rejection_sample, uniform_free_share};
use armflow_trainer::scene::{LoadedScene, SEED_SCENE};

#[test]
fn keeps_only_free_configurations_deterministically() {
    let s = LoadedScene::from_text(SEED_SCENE, "seed").unwrap().check;
    let draw = || {
        let mut rng = Prng::seed_from_u64(3);
        rejection_sample(&*s, 500, &mut rng, Rejection::default(), |_| {}).unwrap()
    };
    let a = draw();
    assert_eq!(a, draw());
    assert!(a.chunks(2).all(|q| s.is_free(q)));
    let m = Rejection { margin: Some(0.2) };
    let c = rejection_sample(&*s, 200, &mut Prng::seed_from_u64(3), m, |_| {}).unwrap();
    assert!(c.chunks(2).all(|q| s.clearance(q) > 0.2));
    let share = uniform_free_share(&*s, 50_000, &mut Prng::seed_from_u64(1), |_| {});
    assert!((share - 0.655).abs() < 0.01, "{share}");
}

#[test]
fn hopeless_requests_fail_with_the_share_seen() {
    let s = LoadedScene::from_text(SEED_SCENE, "seed").unwrap().check;
    let m = Rejection { margin: Some(10.0) };
    let e = rejection_sample(&*s, 10, &mut Prng::seed_from_u64(3), m, |_| {}).unwrap_err();
    assert!(
        e.to_string().contains("0 of 20000 uniform draws (0.0000%)"),
        "{e}"
    );
}
