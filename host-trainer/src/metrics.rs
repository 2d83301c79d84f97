//! Figures of merit: the Wilson score interval, 2-D histograms over [-pi, pi)^2, the
//! total-variation distance between them and coverage.

use std::f32::consts::PI;

/// z for a two-sided 95% interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval for `k` successes in `n` trials at normal quantile `z`.
///
/// `(0, 1)` for `n = 0`.
pub fn wilson(k: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Bins per axis of the evaluation histograms.
pub const BINS: usize = 32;

/// Counts of configurations over a `BINS x BINS` grid of the first two joints on [-pi, pi)^2.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram2 {
    /// Counts, row-major: `counts[i * BINS + j]` for joint-1 bin `i` and joint-2 bin `j`.
    pub counts: Vec<u64>,
    /// Number of configurations counted.
    pub total: u64,
}

fn bin(a: f32) -> usize {
    let b = ((a + PI) / (2.0 * PI) * BINS as f32).floor();
    (b.max(0.0) as usize).min(BINS - 1)
}

impl Histogram2 {
    /// An empty histogram.
    pub fn new() -> Self {
        Self {
            counts: vec![0; BINS * BINS],
            total: 0,
        }
    }

    /// The histogram of flat configurations of `d` joints (`d >= 2`; angles in [-pi, pi)).
    pub fn of(flat: &[f32], d: usize) -> Self {
        let mut h = Self::new();
        for q in flat.chunks_exact(d) {
            h.add(q[0], q[1]);
        }
        h
    }

    /// Counts one point.
    pub fn add(&mut self, a: f32, b: f32) {
        self.counts[bin(a) * BINS + bin(b)] += 1;
        self.total += 1;
    }

    /// Total-variation distance `0.5 * sum |p - q|` between the two normalised histograms.
    pub fn tv(&self, other: &Self) -> f64 {
        tv(&self.counts, self.total, &other.counts, other.total)
    }

    /// Share of `reference`'s occupied cells that this histogram also occupies.
    pub fn coverage_of(&self, reference: &Self) -> f64 {
        let occupied = reference.counts.iter().filter(|&&c| c > 0).count();
        if occupied == 0 {
            return 1.0;
        }
        let reached = reference
            .counts
            .iter()
            .zip(&self.counts)
            .filter(|&(&r, &s)| r > 0 && s > 0)
            .count();
        reached as f64 / occupied as f64
    }
}

impl Default for Histogram2 {
    fn default() -> Self {
        Self::new()
    }
}

/// Total-variation distance `0.5 * sum |p - q|` between two histograms of the same cells, given
/// as counts and their totals (a total of 0 counts as 1): the one definition every figure uses.
///
/// # Example
/// ```
/// assert_eq!(armflow_trainer::metrics::tv(&[2, 0], 2, &[0, 4], 4), 1.0);
/// ```
pub fn tv(a: &[u64], a_total: u64, b: &[u64], b_total: u64) -> f64 {
    let (n, m) = (a_total.max(1) as f64, b_total.max(1) as f64);
    0.5 * a
        .iter()
        .zip(b)
        .map(|(&a, &b)| (a as f64 / n - b as f64 / m).abs())
        .sum::<f64>()
}
