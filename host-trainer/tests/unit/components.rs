//! Tests of `armflow_trainer::components`.

use armflow_core::angle;
use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::components::{Method, apportion, connected_pieces, find};

#[test]
fn pieces_follow_gaps_and_wrap_around() {
    // Three arcs on the circle, one of them across +-pi: three pieces, not four.
    let mut rng = Prng::seed_from_u64(2);
    let arcs = [(-2.3f32, -1.5f32), (2.6, 3.6), (0.0, 1.0)];
    let data: Vec<f32> = (0..3000)
        .map(|i| {
            let (lo, hi) = arcs[i % 3];
            angle::wrap(lo + (hi - lo) * armflow_core::rng::uniform01(&mut rng))
        })
        .collect();
    let (labels, count) = connected_pieces(&data, 1);
    assert_eq!(count, 3);
    for (i, &l) in labels.iter().enumerate() {
        assert_eq!(l, labels[i % 3], "row {i} is in its arc's piece");
    }
    let p = find(&data, 1, 8, Method::PiecesKmeans, &mut rng);
    assert_eq!((p.k, p.pieces), (8, 3));
    assert!((p.weights.iter().sum::<f32>() - 1.0).abs() < 1e-6);
    // No component mixes two arcs.
    for c in 0..8u32 {
        let arcs_in: std::collections::BTreeSet<usize> = (0..3000)
            .filter(|&i| p.labels[i] == c)
            .map(|i| i % 3)
            .collect();
        assert_eq!(arcs_in.len(), 1, "component {c}");
    }
    // The arc across +-pi has its circular mean near pi, not near 0.
    let wrap_arc = p.labels[1] as usize;
    assert!(p.means[wrap_arc].abs() > 2.5, "{}", p.means[wrap_arc]);
}

#[test]
fn apportion_gives_every_piece_a_centre() {
    assert_eq!(apportion(&[600, 300, 100], 16), Some(vec![9, 5, 2]));
    assert_eq!(apportion(&[1, 1], 2), Some(vec![1, 1]));
    assert_eq!(apportion(&[5, 5, 5], 2), None);
    let s = apportion(&[7, 3], 5).unwrap();
    assert_eq!(s.iter().sum::<usize>(), 5);
}
