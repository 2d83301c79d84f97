//! Tests of `armflow_trainer::plot::figures`.

use armflow_trainer::plot::nearest_snapshots;

#[test]
fn snapshots_pick_the_nearest_time_and_the_end() {
    let obs: Vec<(f32, Vec<f32>)> = [0.0, 0.25, 0.5, 0.75, 1.0, 1.0]
        .iter()
        .map(|&t| (t, vec![t]))
        .collect();
    assert_eq!(
        nearest_snapshots(&obs, &[0.0, 0.1, 0.6, 1.0]),
        vec![0, 0, 2, 5]
    );
}
