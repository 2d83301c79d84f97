//! Tests of `armflow_trainer::margin_choice`.

use armflow_trainer::margin_choice::{DATA_SLACK, MarginMeasured, PLANAR_LADDER, choose, pick};
use armflow_trainer::scene::LoadedScene;

fn m(margin: f32, tv_excess: f64, coverage_deficit: f64) -> MarginMeasured {
    MarginMeasured {
        margin,
        kept_share: 1.0,
        tv_excess,
        coverage_deficit,
    }
}

#[test]
fn the_largest_faithful_margin_is_chosen() {
    let all = [
        m(0.02, 0.03, 0.0),
        m(0.01, 0.005, 0.02),
        m(0.005, 0.004, 0.001),
        m(0.0, 0.0, 0.0),
    ];
    assert_eq!(pick(&all), 2);
    assert_eq!(pick(&[m(0.02, 0.03, 0.0), m(0.0, 0.02, 0.0)]), 1);
    assert_eq!(pick(&[]), 0);
}

#[test]
fn a_wide_margin_on_the_seed_scene_is_measured_as_unfaithful() {
    let scene = LoadedScene::load(None).expect("the seed scene");
    let c = choose(&scene, 3).expect("a choice");
    assert_eq!(c.candidates.len(), PLANAR_LADDER.len());
    // Margin zero keeps every free configuration: its data are the floor's up to noise.
    let zero = c.candidates.last().expect("margin 0");
    assert_eq!(zero.margin, 0.0);
    assert!(zero.tv_excess.abs() < 0.01, "{zero:?}");
    // The widest margin keeps less and loses the cells along the walls (measured: 97.8%
    // of the free draws kept, 1.4% of the reference's cells lost, the TV within noise),
    // more than the choice allows.
    let wide = &c.candidates[0];
    assert!(wide.kept_share < zero.kept_share, "{c:?}");
    assert!(wide.coverage_deficit > DATA_SLACK, "{c:?}");
    assert!(c.margin() < PLANAR_LADDER[0], "{c:?}");
}
