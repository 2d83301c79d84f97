//! Tests of `armflow_trainer::train` itself: the held-out measurement.

use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::components::{self, Method};
use armflow_trainer::data::{Rejection, rejection_sample};
use armflow_trainer::scene::LoadedScene;
use armflow_trainer::train::{Given, Mixture, Recipe, train};

/// Holding configurations out trains on the others alone, the same weights as a run given
/// only them, and measures both losses on as many configurations; holding out all is refused.
#[test]
fn held_out_configurations_are_never_trained_on_and_are_measured() {
    let scene = LoadedScene::load(None).unwrap();
    let d = scene.joints();
    let mut rng = Prng::seed_from_u64(3);
    let data =
        rejection_sample(&*scene.check, 400, &mut rng, Rejection::default(), |_| {}).unwrap();
    let mixture = Mixture::of(&components::find(&data, d, 3, Method::Pieces, &mut rng));
    let recipe = |held_out| Recipe {
        steps: 40,
        batch: 32,
        ot_chunk: 16,
        log_every: 10,
        held_out,
        ..Recipe::default()
    };
    let held = train(
        &data,
        d,
        &recipe(100),
        Given {
            mixture: Some(&mixture),
            ..Given::default()
        },
        |_| {},
        |_, _| {},
    )
    .unwrap();
    let first = Mixture {
        labels: mixture.labels[..300].to_vec(),
        ..mixture.clone()
    };
    let alone = train(
        &data[..300 * d],
        d,
        &recipe(0),
        Given {
            mixture: Some(&first),
            ..Given::default()
        },
        |_| {},
        |_, _| {},
    );
    let alone = alone.unwrap();
    assert_eq!(held.params, alone.params);
    assert!(alone.held_out.is_none());
    let h = held.held_out.unwrap();
    assert_eq!(h.configurations, 100);
    assert!(
        h.held_out_loss.is_finite() && h.held_out_loss > 0.0,
        "{h:?}"
    );
    assert!(
        h.training_loss.is_finite() && h.training_loss > 0.0,
        "{h:?}"
    );

    let all = train(
        &data,
        d,
        &recipe(400),
        Given {
            mixture: Some(&mixture),
            ..Given::default()
        },
        |_| {},
        |_, _| {},
    );
    assert!(all.is_err());
}
