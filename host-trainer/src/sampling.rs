//! Drawing many configurations through the core's sampler: the starts sequentially from one
//! generator stream, the integrations in batches ([`crate::batch`]: blocks of samples through
//! matrix-matrix products on the CPU's widest vectors, the single-sample path's bits) on every
//! core.

use crate::weights::LoadedWeights;
use anyhow::{Context, Result};
use armflow_core::Sampler;
use armflow_core::rng::{Prng, SeedableRng};
use std::sync::atomic::{AtomicU64, Ordering};

/// `n` configurations, flat, bit-identical to `n` calls of the core's `Sampler::sample` on one
/// `Prng::seed_from_u64(seed)` stream, with the caller's conditioning inputs `cond`.
pub fn draw(
    w: &LoadedWeights,
    sampler: &Sampler,
    cond: &[f32],
    n: usize,
    seed: u64,
) -> Result<Vec<f32>> {
    Ok(draw_with_components(w, sampler, cond, n, seed)?.0)
}

/// As [`draw`], with the mixture component each sample came from (`None` for a model without
/// a component table).
///
/// The starts (component and shifted noise) are drawn sequentially from that stream first (they
/// are all `sample` takes from the generator), then the integrations, which need no randomness,
/// run in batches of [`BATCH`] on every available core, with a progress bar from
/// [`PROGRESS_FROM`] samples on.
pub fn draw_with_components(
    w: &LoadedWeights,
    sampler: &Sampler,
    cond: &[f32],
    n: usize,
    seed: u64,
) -> Result<(Vec<f32>, Option<Vec<usize>>)> {
    draw_from(w, sampler, cond, n, &mut Prng::seed_from_u64(seed))
}

/// As [`draw_with_components`], continuing the stream `rng` (which it leaves after the `n`
/// starts, where the next `sample` call would begin).
pub fn draw_from(
    w: &LoadedWeights,
    sampler: &Sampler,
    cond: &[f32],
    n: usize,
    rng: &mut Prng,
) -> Result<(Vec<f32>, Option<Vec<usize>>)> {
    let d = w.joints();
    let mut noise = vec![0.0f32; n * d];
    let mut labels = Vec::with_capacity(n);
    for x0 in noise.chunks_exact_mut(d) {
        labels.push(w.field.start(rng, x0));
    }
    let mut out = vec![0.0f32; n * d];
    let threads = std::thread::available_parallelism()
        .map_or(1, |t| t.get())
        .clamp(1, 16);
    let per = n.div_ceil(threads).max(1);
    let pb = if n >= PROGRESS_FROM {
        crate::progress::bar(n as u64, "sampling")
    } else {
        indicatif::ProgressBar::hidden()
    };
    let done = AtomicU64::new(0);
    let field = &*w.field;
    std::thread::scope(|scope| -> Result<()> {
        let handles: Vec<_> = out
            .chunks_mut(per * d)
            .zip(noise.chunks(per * d))
            .zip(labels.chunks(per))
            .enumerate()
            .map(|(c, ((dst, src), ks))| {
                let (pb, done) = (&pb, &done);
                scope.spawn(move || -> Result<()> {
                    let batches = dst
                        .chunks_mut(BATCH * d)
                        .zip(src.chunks(BATCH * d))
                        .zip(ks.chunks(BATCH));
                    for (i, ((q, x0), ks)) in batches.enumerate() {
                        field
                            .integrate_batch(sampler, x0, ks, cond, q)
                            .with_context(|| {
                                let first = c * per + i * BATCH;
                                format!("a sample among {first}..{} failed", first + ks.len())
                            })?;
                        let k = done.fetch_add(ks.len() as u64, Ordering::Relaxed);
                        pb.set_position(k + ks.len() as u64);
                    }
                    Ok(())
                })
            })
            .collect();
        join_all(handles, "sampling").map(drop)
    })?;
    pb.finish_and_clear();
    let labels = labels.into_iter().collect::<Option<Vec<usize>>>();
    Ok((out, labels))
}

/// Waits for every scoped thread of `handles` in order and returns their results, or the
/// first error (a thread's panic as "a `what` thread panicked").
///
/// # Example
/// ```
/// use armflow_trainer::sampling::join_all;
/// let sums = std::thread::scope(|s| {
///     let handles: Vec<_> = [1, 2].into_iter().map(|x| s.spawn(move || Ok(x * 10))).collect();
///     join_all(handles, "adding")
/// })?;
/// assert_eq!(sums, [10, 20]);
/// # Ok::<(), anyhow::Error>(())
/// ```
pub fn join_all<T>(
    handles: Vec<std::thread::ScopedJoinHandle<'_, Result<T>>>,
    what: &str,
) -> Result<Vec<T>> {
    handles
        .into_iter()
        .map(|h| {
            h.join()
                .map_err(|_| anyhow::anyhow!("a {what} thread panicked"))?
        })
        .collect()
}

/// Samples integrated in one call of the batch integrator (a multiple of every block width).
pub const BATCH: usize = 1024;

/// The smallest sample count that shows a progress bar (about a tenth of a second of work on
/// one core; below it a bar would only flicker).
pub const PROGRESS_FROM: usize = 50_000;
