//! Tests of `armflow_trainer::pairs`.

use armflow_trainer::pairs::{
    PAIR_BINS, PairHistograms, Range, pair_index, pair_label, pair_list, summarize,
};
use std::f32::consts::PI;

const P: Range = Range::PERIODIC;

#[test]
fn pairs_are_listed_in_order() {
    assert_eq!(pair_list(2), vec![[0, 1]]);
    assert_eq!(
        pair_list(4),
        vec![[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]
    );
    assert_eq!(pair_list(7).len(), 21);
    assert_eq!(pair_label([0, 5]), "q1-q6");
    for d in 2..9 {
        for (p, [i, j]) in pair_list(d).into_iter().enumerate() {
            assert_eq!(pair_index(d, i, j), p);
        }
    }
    let h = PairHistograms::of(&[], 6, &[P; 6]);
    assert_eq!((h.pairs(), h.joints(), h.total()), (15, 6, 0));
}

#[test]
fn bin_edges_of_periodic_and_limited_ranges() {
    assert_eq!(P.bin(-PI), 0);
    assert_eq!(P.bin(0.0), PAIR_BINS / 2);
    assert_eq!(P.bin(PI - 1e-6), PAIR_BINS - 1);
    assert_eq!(P.bin(PI), PAIR_BINS - 1);
    assert_eq!(P.bin(-9.0), 0);
    assert_eq!(P.bin(9.0), PAIR_BINS - 1);
    assert_eq!(P.bin(f32::NAN), 0);
    // A limited joint (a typical elbow): width 3.8223, bins of 0.2389.
    let r = Range::new(-0.0698, 3.7525);
    let w = r.width() / PAIR_BINS as f32;
    assert_eq!(r.bin(-0.0698), 0);
    assert_eq!(r.bin(-0.0698 + 0.5 * w), 0);
    assert_eq!(r.bin(-0.0698 + 1.5 * w), 1);
    assert_eq!(r.bin(0.0), 0);
    assert_eq!(r.bin(1.8), 7); // (1.8 + 0.0698) / 0.2389 = 7.83
    assert_eq!(r.bin(3.7525), PAIR_BINS - 1);
    assert_eq!(r.bin(-1.0), 0);
    assert_eq!(r.bin(4.0), PAIR_BINS - 1);
    assert_eq!(r.bin_of(3.7525, 32), 31);
}

#[test]
fn counts_land_in_each_pairs_cells() {
    let ranges = [P, Range::new(0.0, 1.6), P];
    // One configuration: joint 0 in bin 0, joint 1 at 0.5 -> bin 5, joint 2 at 0 -> bin 8.
    let h = PairHistograms::of(&[-PI, 0.5, 0.0, 7.0], 3, &ranges);
    assert_eq!(h.total(), 1);
    assert_eq!(h.ranges(), &ranges);
    let cell = |p: usize| h.counts(p).iter().position(|&c| c == 1).unwrap();
    assert_eq!(cell(0), 5); // (0, 1): row 0, column 5
    assert_eq!(cell(1), 8); // (0, 2): row 0, column 8
    assert_eq!(cell(2), 5 * PAIR_BINS + 8); // (1, 2)
    assert!((0..3).all(|p| h.counts(p).iter().sum::<u64>() == 1));
}

#[test]
fn tv_of_identical_is_0_and_of_disjoint_is_1() {
    let r = [P; 3];
    let a = PairHistograms::of(&[0.0, 0.0, 0.0, 1.0, -1.0, 2.0], 3, &r);
    assert_eq!(a.tv_per_pair(&a), vec![0.0; 3]);
    // The same shares at a different sample size are still at distance 0.
    let a2 = PairHistograms::of(&[0.0, 0.0, 0.0, 1.0, -1.0, 2.0].repeat(5), 3, &r);
    assert!(a.tv_per_pair(&a2).iter().all(|&t| t.abs() < 1e-12));
    // Every joint in different bins: every pair disjoint.
    let b = PairHistograms::of(&[-3.0, -3.0, -3.0], 3, &r);
    assert!(a.tv_per_pair(&b).iter().all(|&t| (t - 1.0).abs() < 1e-12));
    // Only joint 2 differs: the pair (0, 1) agrees, (0, 2) and (1, 2) are disjoint.
    let c = PairHistograms::of(&[0.0, 0.0, 3.0], 3, &r);
    let d = PairHistograms::of(&[0.0, 0.0, -3.0], 3, &r);
    assert_eq!(c.tv_per_pair(&d), vec![0.0, 1.0, 1.0]);
    let s = summarize(&c, &d);
    assert_eq!(s.worst_pair, [0, 2]); // the first of the tied worst
    assert!((s.mean_tv - 2.0 / 3.0).abs() < 1e-12 && s.worst_tv == 1.0);
    assert_eq!(s.coverage, 1.0 / 3.0);
}

#[test]
fn tv_by_hand_on_two_joints() {
    let r = [P; 2];
    // a: half in cell (8, 8), half in (0, 0); b: all in (8, 8). TV = 0.5.
    let a = PairHistograms::of(&[0.0, 0.0, -PI, -PI], 2, &r);
    let b = PairHistograms::of(&[0.1, 0.1, 0.2, 0.2, 0.0, 0.3], 2, &r);
    assert!((a.tv_per_pair(&b)[0] - 0.5).abs() < 1e-12);
    let s = summarize(&a, &b);
    assert_eq!(s.worst_pair, [0, 1]);
    assert!((s.mean_tv - 0.5).abs() < 1e-12 && (s.worst_tv - 0.5).abs() < 1e-12);
    // a reaches b's one cell; b reaches half of a's.
    assert_eq!(a.coverage_of(&b), 1.0);
    assert_eq!(b.coverage_of(&a), 0.5);
}

#[test]
fn coverage_pools_cells_over_pairs() {
    let r = [P; 3];
    // The reference occupies 2 cells in each of the 3 pairs (6 in all).
    let reference = PairHistograms::of(&[0.0, 0.0, 0.0, 2.0, 2.0, 2.0], 3, &r);
    // Samples in (0, 0, 2): pair (0, 1) reaches 1 cell, (0, 2) and (1, 2) none. 1 of 6.
    let s = PairHistograms::of(&[0.0, 0.0, 2.0], 3, &r);
    assert!((s.coverage_of(&reference) - 1.0 / 6.0).abs() < 1e-12);
    assert_eq!(reference.coverage_of(&reference), 1.0);
    // Empty samples reach nothing; an empty reference is covered by anything.
    let empty = PairHistograms::of(&[], 3, &r);
    assert_eq!(empty.coverage_of(&reference), 0.0);
    assert_eq!(s.coverage_of(&empty), 1.0);
    // TV against an empty set treats its shares as 0.
    assert_eq!(s.tv_per_pair(&empty), vec![0.5; 3]);
}

#[test]
fn limited_ranges_change_the_cells() {
    // On [-pi, pi) bins are 0.393 wide; on [-0.0698, 3.7525] they are 0.239 wide.
    let lim = [P, Range::new(-0.0698, 3.7525)];
    let per = [P, P];
    let tv = |x: &[f32], y: &[f32], r: &[Range]| {
        PairHistograms::of(x, 2, r).tv_per_pair(&PairHistograms::of(y, 2, r))[0]
    };
    // 0 and 0.2: periodic bins 8.0 and 8.5 (one bin), limited 0.29 and 1.13 (two).
    // 1.0 and 1.1: periodic 10.55 and 10.80, limited 4.48 and 4.90 (one bin each).
    let (a, b) = ([0.0, 0.0, 0.0, 1.0], [0.0, 0.2, 0.0, 1.1]);
    assert!(tv(&a, &b, &per).abs() < 1e-12);
    assert!((tv(&a, &b, &lim) - 0.5).abs() < 1e-12);
    // 3.0 and 3.1: periodic 15.64 and 15.89, limited 12.85 and 13.27.
    let (c, e) = ([0.0, 3.0], [0.0, 3.1]);
    assert!(tv(&c, &e, &per).abs() < 1e-12);
    assert!((tv(&c, &e, &lim) - 1.0).abs() < 1e-12);
}

#[test]
fn the_floor_is_near_zero_for_two_samples_of_one_distribution() {
    use armflow_core::rng::{Prng, SeedableRng, uniform};
    let d = 6;
    let r = [P; 6];
    let mut rng = Prng::seed_from_u64(3);
    let mut draw =
        |n: usize| -> Vec<f32> { (0..n * d).map(|_| uniform(&mut rng, -PI, PI)).collect() };
    let reference = PairHistograms::of(&draw(100_000), d, &r);
    let s = summarize(&PairHistograms::of(&draw(10_000), d, &r), &reference);
    // 256 cells, 10,000 draws: TV about sqrt(256 / (2 pi 10,000)) = 0.064.
    assert!(s.mean_tv < 0.09 && s.worst_tv < 0.1, "{s:?}");
    assert_eq!(s.coverage, 1.0);
}
