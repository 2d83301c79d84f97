//! The write-up's sinusoidal time embedding.
//!
//! For an embedding of `dim` features and time scale `s` (the write-up's `max_positions`, 10,000):
//! `half = dim / 2`, `freq_i = exp(-ln(s) * i / (half - 1))`, `a_i = (t * s) * freq_i`, and the
//! embedding is `[sin a_0 .. sin a_{half-1}, cos a_0 .. cos a_{half-1}]`. The operations and their
//! order follow the `PyTorch` reference in `f32`, so the two agree to rounding.

/// The frequencies of a `dim`-wide embedding with time scale `scale`, in the first `dim / 2`
/// entries of `out` (the rest are left alone).
///
/// `dim` must be even and at least 4 (the weight decoder checks this).
///
/// # Example
/// ```
/// let mut f = [0.0f32; 8];
/// armflow_core::time::frequencies(8, 10_000.0, &mut f);
/// assert_eq!(f[0], 1.0);
/// assert!((f[3] - 1e-4).abs() < 1e-9);
/// ```
pub fn frequencies(dim: usize, scale: f32, out: &mut [f32]) {
    let half = dim / 2;
    // PyTorch forms this factor in double precision and rounds it once to f32.
    let factor = (-libm::log(scale as f64) / (half as f64 - 1.0)) as f32;
    for (i, f) in out.iter_mut().take(half).enumerate() {
        *f = libm::expf(i as f32 * factor);
    }
}

/// Writes the embedding of `t` into `out` (length `dim`), given the frequencies from
/// [`frequencies`].
///
/// # Example
/// ```
/// let mut f = [0.0f32; 4];
/// armflow_core::time::frequencies(4, 10_000.0, &mut f);
/// let mut e = [0.0f32; 4];
/// armflow_core::time::embed(0.0, 10_000.0, &f, &mut e);
/// assert_eq!(e, [0.0, 0.0, 1.0, 1.0]);
/// ```
pub fn embed(t: f32, scale: f32, freqs: &[f32], out: &mut [f32]) {
    let half = out.len() / 2;
    let ts = t * scale;
    let (sines, cosines) = out.split_at_mut(half);
    for ((s, c), &f) in sines.iter_mut().zip(cosines.iter_mut()).zip(freqs) {
        let a = ts * f;
        *s = libm::sinf(a);
        *c = libm::cosf(a);
    }
}
