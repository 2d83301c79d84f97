//! Pair histograms: how well samples of an arm of more than two joints match the free space,
//! judged on every joint pair instead of joints 1-2 alone.
//!
//! Each of the `D (D - 1) / 2` pairs `(i, j)`, `i < j`, gets a [`PAIR_BINS`] x [`PAIR_BINS`]
//! histogram with each joint binned over its own [`Range`]. [`summarize`] reduces the pairs to the
//! mean and the worst total-variation distance against a reference (the large rejection sample)
//! and the coverage pooled over all pairs. The noise floor of each figure is the same
//! [`PairSummary`] for a fresh exact (rejection) sample of as many configurations as the model's:
//! the caller draws it and calls [`summarize`] on it against the same reference.
//!
//! ```
//! use armflow_trainer::pairs::{PairHistograms, Range, summarize};
//! let r = [Range::PERIODIC; 3];
//! let a = PairHistograms::of(&[0.0, 0.0, 0.0, 1.0, 1.0, 1.0], 3, &r);
//! let s = summarize(&a, &a);
//! assert_eq!((s.mean_tv, s.worst_tv, s.coverage), (0.0, 0.0, 1.0));
//! ```

use serde::Serialize;
use std::f32::consts::PI;

/// Bins per axis of each pair histogram.
pub const PAIR_BINS: usize = 16;

/// Per-joint range a histogram axis spans: [-pi, pi) for periodic joints, [lo, hi] for limited
/// ones.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Lower end (radians), the left edge of the first bin.
    pub lo: f32,
    /// Upper end (radians), the right edge of the last bin.
    pub hi: f32,
}

impl Range {
    /// The range of a periodic (unlimited) joint, [-pi, pi).
    pub const PERIODIC: Self = Self { lo: -PI, hi: PI };

    /// The range of a limited joint, from `lo` to `hi` (both reachable).
    pub const fn new(lo: f32, hi: f32) -> Self {
        Self { lo, hi }
    }

    /// The bin of `PAIR_BINS` that `a` falls in: `hi` goes to the last bin, values outside the
    /// range (and NaN) clamp into the edge bins.
    pub fn bin(&self, a: f32) -> usize {
        self.bin_of(a, PAIR_BINS)
    }

    /// The bin of `bins` equal bins over the range that `a` falls in, clamped like [`Self::bin`].
    pub fn bin_of(&self, a: f32, bins: usize) -> usize {
        let b = ((a - self.lo) / (self.hi - self.lo) * bins as f32).floor();
        // NaN.max(0.0) is 0.0: a NaN lands in the first bin rather than panicking.
        (b.max(0.0) as usize).min(bins - 1)
    }

    /// Width of the range.
    pub fn width(&self) -> f32 {
        self.hi - self.lo
    }
}

/// The joint pairs `(i, j)`, `i < j`, of `d` joints (0-based) in histogram order:
/// `(0, 1), (0, 2), ..., (0, d-1), (1, 2), ..., (d-2, d-1)`.
pub fn pair_list(d: usize) -> Vec<[usize; 2]> {
    (0..d)
        .flat_map(|i| (i + 1..d).map(move |j| [i, j]))
        .collect()
}

/// The position of pair `(i, j)` (0-based, `i < j < d`) in [`pair_list`] order.
pub fn pair_index(d: usize, i: usize, j: usize) -> usize {
    debug_assert!(i < j && j < d, "pair ({i}, {j}) of {d} joints");
    i * d - i * (i + 1) / 2 + (j - i - 1)
}

/// The label of a 0-based pair as people read it: `[0, 1]` is `"q1-q2"`.
pub fn pair_label(pair: [usize; 2]) -> String {
    format!("q{}-q{}", pair[0] + 1, pair[1] + 1)
}

/// All `D (D - 1) / 2` pair histograms of a flat sample set (`n * d` values).
#[derive(Clone, Debug, PartialEq)]
pub struct PairHistograms {
    /// `PAIR_BINS^2` counts per pair, pairs in [`pair_list`] order; within a pair row-major,
    /// `counts[p * PAIR_BINS^2 + a * PAIR_BINS + b]` for bin `a` of joint `i` and `b` of joint `j`.
    counts: Vec<u64>,
    /// Configurations counted.
    total: u64,
    /// Joints.
    d: usize,
    /// Each joint's range.
    ranges: Vec<Range>,
}

const CELLS: usize = PAIR_BINS * PAIR_BINS;

impl PairHistograms {
    /// The pair histograms of flat configurations of `d` joints, joint `k` binned over
    /// `ranges[k]`. Values at `hi` go to the last bin, values out of range clamp into the edge
    /// bins; a trailing partial configuration is ignored.
    ///
    /// # Panics
    /// If `d < 2`, `ranges.len() != d` or a range is empty or not finite (caller bugs: the ranges
    /// come from a validated scene).
    pub fn of(flat: &[f32], d: usize, ranges: &[Range]) -> Self {
        assert!(d >= 2, "pair histograms need at least two joints, got {d}");
        assert_eq!(ranges.len(), d, "one range per joint");
        assert!(
            ranges
                .iter()
                .all(|r| r.lo.is_finite() && r.hi.is_finite() && r.hi > r.lo),
            "every range needs finite lo < hi: {ranges:?}"
        );
        let pairs = pair_list(d);
        let mut counts = vec![0u64; pairs.len() * CELLS];
        let mut bins = vec![0usize; d];
        let mut total = 0u64;
        for q in flat.chunks_exact(d) {
            for ((b, &a), r) in bins.iter_mut().zip(q).zip(ranges) {
                *b = r.bin(a);
            }
            for (p, &[i, j]) in pairs.iter().enumerate() {
                counts[p * CELLS + bins[i] * PAIR_BINS + bins[j]] += 1;
            }
            total += 1;
        }
        Self {
            counts,
            total,
            d,
            ranges: ranges.to_vec(),
        }
    }

    /// Number of joint pairs, `d (d - 1) / 2`.
    pub fn pairs(&self) -> usize {
        self.counts.len() / CELLS
    }

    /// Joints.
    pub fn joints(&self) -> usize {
        self.d
    }

    /// Configurations counted.
    pub fn total(&self) -> u64 {
        self.total
    }

    /// Each joint's range.
    pub fn ranges(&self) -> &[Range] {
        &self.ranges
    }

    /// The `PAIR_BINS^2` counts of pair number `p` (in [`pair_list`] order), row-major with the
    /// pair's first joint along rows.
    pub fn counts(&self, p: usize) -> &[u64] {
        &self.counts[p * CELLS..(p + 1) * CELLS]
    }

    /// Total-variation distance `0.5 * sum |p - q|` between the normalised histograms of each
    /// pair, in [`pair_list`] order.
    ///
    /// # Panics
    /// If `reference` has a different number of joints.
    pub fn tv_per_pair(&self, reference: &Self) -> Vec<f64> {
        assert_eq!(self.d, reference.d, "pair histograms of different arms");
        (0..self.pairs())
            .map(|p| {
                crate::metrics::tv(
                    self.counts(p),
                    self.total,
                    reference.counts(p),
                    reference.total,
                )
            })
            .collect()
    }

    /// Share of `reference`'s occupied cells, pooled over all pairs, that this one also occupies
    /// (1 when the reference occupies none).
    ///
    /// # Panics
    /// If `reference` has a different number of joints.
    pub fn coverage_of(&self, reference: &Self) -> f64 {
        assert_eq!(self.d, reference.d, "pair histograms of different arms");
        let (mut occupied, mut reached) = (0usize, 0usize);
        for (&r, &s) in reference.counts.iter().zip(&self.counts) {
            if r > 0 {
                occupied += 1;
                reached += usize::from(s > 0);
            }
        }
        if occupied == 0 {
            return 1.0;
        }
        reached as f64 / occupied as f64
    }
}

/// The pair-histogram figures of one sample set against a reference.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct PairSummary {
    /// Mean over all pairs of the TV distance.
    pub mean_tv: f64,
    /// The largest TV distance of any pair.
    pub worst_tv: f64,
    /// The pair with the largest TV distance, 0-based joint indices (the first on ties).
    pub worst_pair: [usize; 2],
    /// Share of the reference's occupied cells, pooled over all pairs, that the samples reach.
    pub coverage: f64,
}

/// Mean and worst pair TV distance and pooled coverage of `samples` against `reference`.
///
/// # Panics
/// If the two were counted for arms of different joint counts.
pub fn summarize(samples: &PairHistograms, reference: &PairHistograms) -> PairSummary {
    let tv = samples.tv_per_pair(reference);
    let pairs = pair_list(samples.d);
    let mut worst = 0;
    for (p, &t) in tv.iter().enumerate() {
        if t > tv[worst] {
            worst = p;
        }
    }
    PairSummary {
        mean_tv: tv.iter().sum::<f64>() / tv.len() as f64,
        worst_tv: tv[worst],
        worst_pair: pairs[worst],
        coverage: samples.coverage_of(reference),
    }
}
