//! Tests of `armflow_trainer::metrics`.

use armflow_trainer::metrics::{BINS, Histogram2, Z95, wilson};
use std::f32::consts::PI;

/// The bin of angle `a` along either axis of a [`Histogram2`]: the row a point at `(a, 0)`
/// is counted in.
fn bin(a: f32) -> usize {
    let mut h = Histogram2::new();
    h.add(a, 0.0);
    h.counts.iter().position(|&c| c == 1).unwrap() / BINS
}

#[test]
fn wilson_matches_known_values() {
    // 81 of 263, z = 1.96: (0.2553, 0.3662) (Wilson 1927 / standard references).
    let (lo, hi) = wilson(81, 263, 1.96);
    assert!(
        (lo - 0.2553).abs() < 1e-4 && (hi - 0.3662).abs() < 1e-4,
        "{lo} {hi}"
    );
    // 0 of 10: (0, 0.2775); 10 of 10: (0.7225, 1).
    let (lo, hi) = wilson(0, 10, Z95);
    assert!(lo == 0.0 && (hi - 0.2775).abs() < 1e-4, "{hi}");
    let (lo, hi) = wilson(10, 10, Z95);
    assert!(
        (lo - 0.7225).abs() < 1e-4 && (hi - 1.0).abs() < 1e-12,
        "{lo} {hi}"
    );
    // 50 of 100: 0.5 +- 0.0962 roughly: (0.4038, 0.5962).
    let (lo, hi) = wilson(50, 100, Z95);
    assert!(
        (lo - 0.4038).abs() < 1e-4 && (hi - 0.5962).abs() < 1e-4,
        "{lo} {hi}"
    );
    assert_eq!(wilson(0, 0, Z95), (0.0, 1.0));
}

#[test]
fn histograms_tv_and_coverage_by_hand() {
    let mut a = Histogram2::new();
    let mut b = Histogram2::new();
    // a: two points in cell (0, 0), two in the last cell; b: four in cell (0, 0).
    a.add(-PI, -PI);
    a.add(-3.1, -3.1);
    a.add(3.1, 3.1);
    a.add(3.1, 3.13);
    for _ in 0..4 {
        b.add(-3.0, -3.0);
    }
    assert_eq!(a.counts[0], 2);
    assert_eq!(a.counts[BINS * BINS - 1], 2);
    assert!((a.tv(&b) - 0.5).abs() < 1e-12);
    assert_eq!(a.tv(&a), 0.0);
    assert_eq!(b.coverage_of(&a), 0.5);
    assert_eq!(a.coverage_of(&b), 1.0);
    // Disjoint supports are at distance 1.
    let mut c = Histogram2::new();
    c.add(0.0, 0.0);
    assert!((c.tv(&b) - 1.0).abs() < 1e-12);
    // Bin edges: -pi is bin 0, 0 is bin 16, just below pi is the last bin.
    assert_eq!(bin(-PI), 0);
    assert_eq!(bin(0.0), 16);
    assert_eq!(bin(PI - 1e-6), BINS - 1);
    let h = Histogram2::of(&[0.0, 0.0, 9.9, 0.0, 0.0, -1.0, 0.0, 0.0, 5.0], 3);
    assert_eq!(h.total, 3);
}
