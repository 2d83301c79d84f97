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

#[cfg(test)]
mod tests {
    use super::*;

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
}
