//! Optimal-transport pairing of noise and data, computed once before training: exact
//! assignments within chunks, on the torus (periodic joints) and the plane (limited joints'
//! latents), per mixture component.

use super::Mixture;
use armflow_core::angle;
use armflow_core::rng::Prng;
use pathfinding::kuhn_munkres::kuhn_munkres_min;
use pathfinding::matrix::Matrix;
use rand_core::Rng;

/// A uniform index below `n` from 32 random bits (multiply-shift).
pub(crate) fn index(rng: &mut Prng, n: usize) -> usize {
    ((rng.next_u32() as u64 * n as u64) >> 32) as usize
}

pub(crate) fn normals(rng: &mut Prng, out: &mut [f32]) {
    armflow_core::rng::fill_normal(rng, out);
}

/// The difference `b - a` of one coordinate: wrapped into [-pi, pi) on a periodic joint, plain
/// on a limited joint's latent (or everywhere without the torus path).
pub fn joint_diff(a: f32, b: f32, periodic: bool) -> f32 {
    if periodic { angle::diff(a, b) } else { b - a }
}

/// Squared distance between two configurations, wrapped on the joints `periodic` marks: the
/// cost the pairing minimises.
///
/// ```
/// use armflow_trainer::train::distance_sq;
/// assert_eq!(distance_sq(&[0.0, 1.0], &[3.0, 1.0], &[false, false]), 9.0);
/// // Wrapped on a periodic joint: 3.0 - (-3.0) is 6.0, or 6.0 - 2 pi the short way round.
/// let d = 6.0f32 - core::f32::consts::TAU;
/// assert!((distance_sq(&[-3.0], &[3.0], &[true]) - (d as f64).powi(2)).abs() < 1e-9);
/// ```
pub fn distance_sq(a: &[f32], b: &[f32], periodic: &[bool]) -> f64 {
    a.iter()
        .zip(b)
        .zip(periodic)
        .map(|((&x, &y), &p)| {
            let d = joint_diff(x, y, p);
            (d as f64) * (d as f64)
        })
        .sum()
}

/// Pairs every configuration of `data` with fresh noise: shuffled, then matched by an exact
/// minimum-cost assignment within chunks of `chunk`. Returns `(noise, data)` flat, pair by pair.
/// With `shift = Some((mu, sigma))` the noise is `mu + sigma z` (a component's), before matching.
pub fn ot_pairs(
    data: &[f32],
    d: usize,
    chunk: usize,
    periodic: &[bool],
    shift: Option<(&[f32], &[f32])>,
    rng: &mut Prng,
    mut progress: impl FnMut(usize),
) -> (Vec<f32>, Vec<f32>) {
    let n = data.len() / d;
    let mut order: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        order.swap(i, index(rng, i + 1));
    }
    let (mut x0, mut x1) = (vec![0.0f32; n * d], vec![0.0f32; n * d]);
    normals(rng, &mut x0);
    if let Some((mu, sigma)) = shift {
        for z in x0.chunks_exact_mut(d) {
            for ((v, &m), &s) in z.iter_mut().zip(mu).zip(sigma) {
                *v = m + s * *v;
            }
        }
    }
    let chunk = chunk.max(1);
    for (c, idx) in order.chunks(chunk).enumerate() {
        let start = c * chunk;
        let m = idx.len();
        let noise = &x0[start * d..(start + m) * d];
        // Integer costs (micro-units of squared radians) for the assignment solver.
        let costs: Vec<i64> = (0..m * m)
            .map(|k| {
                let (i, j) = (k / m, k % m);
                let q = &data[idx[j] * d..(idx[j] + 1) * d];
                (distance_sq(&noise[i * d..(i + 1) * d], q, periodic) * 1e6).round() as i64
            })
            .collect();
        let assignment = if m > 1 {
            match Matrix::from_vec(m, m, costs) {
                Ok(matrix) => kuhn_munkres_min(&matrix).1,
                Err(_) => (0..m).collect(),
            }
        } else {
            vec![0]
        };
        for (i, &j) in assignment.iter().enumerate() {
            let dst = &mut x1[(start + i) * d..(start + i + 1) * d];
            dst.copy_from_slice(&data[idx[j] * d..(idx[j] + 1) * d]);
        }
        progress(start + m);
    }
    (x0, x1)
}

/// Pairs every configuration with noise from its own component, `mu_k + sigma_k z`: within each
/// component (in order) the rows are shuffled, given fresh noise and matched by an exact
/// assignment within chunks of `chunk`. Returns `(noise, data, labels)`, pair by pair.
pub fn ot_pairs_by_component(
    data: &[f32],
    d: usize,
    mix: &Mixture,
    chunk: usize,
    periodic: &[bool],
    rng: &mut Prng,
    mut progress: impl FnMut(usize),
) -> (Vec<f32>, Vec<f32>, Vec<u32>) {
    let n = data.len() / d;
    let (mut x0, mut x1, mut labels) = (
        Vec::with_capacity(n * d),
        Vec::with_capacity(n * d),
        Vec::with_capacity(n),
    );
    for c in 0..mix.k {
        let rows: Vec<usize> = (0..n).filter(|&i| mix.labels[i] as usize == c).collect();
        if rows.is_empty() {
            continue;
        }
        let mut own = Vec::with_capacity(rows.len() * d);
        for &r in &rows {
            own.extend_from_slice(&data[r * d..(r + 1) * d]);
        }
        let done = labels.len();
        let shift = (
            &mix.means[c * d..(c + 1) * d],
            &mix.scales[c * d..(c + 1) * d],
        );
        let (noise, matched) = ot_pairs(&own, d, chunk, periodic, Some(shift), rng, |k| {
            progress(done + k)
        });
        x0.extend(noise);
        x1.extend(matched);
        labels.extend(std::iter::repeat_n(c as u32, rows.len()));
    }
    (x0, x1, labels)
}
