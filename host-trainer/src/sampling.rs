//! Drawing many configurations through the core's sampler: the starts sequentially from one
//! generator stream, the integrations on every core.

use crate::weights::LoadedWeights;
use anyhow::{Context, Result};
use armflow_core::Sampler;
use armflow_core::rng::{Prng, SeedableRng};
use std::sync::atomic::{AtomicU64, Ordering};

/// `n` configurations, flat, bit-identical to `n` calls of the core's `Sampler::sample` on one
/// `Prng::seed_from_u64(seed)` stream.
pub fn draw(w: &LoadedWeights, sampler: &Sampler, n: usize, seed: u64) -> Result<Vec<f32>> {
    Ok(draw_with_components(w, sampler, n, seed)?.0)
}

/// As [`draw`], with the mixture component each sample came from (`None` for a model without
/// a component table).
///
/// The starts (component and shifted noise) are drawn sequentially from that stream first (they
/// are all `sample` takes from the generator), then the integrations, which need no randomness,
/// run on every available core.
pub fn draw_with_components(
    w: &LoadedWeights,
    sampler: &Sampler,
    n: usize,
    seed: u64,
) -> Result<(Vec<f32>, Option<Vec<usize>>)> {
    let d = w.joints();
    let mut rng = Prng::seed_from_u64(seed);
    let mut noise = vec![0.0f32; n * d];
    let mut labels = Vec::with_capacity(n);
    for x0 in noise.chunks_exact_mut(d) {
        labels.push(w.field.start(&mut rng, x0));
    }
    let mut out = vec![0.0f32; n * d];
    let threads = std::thread::available_parallelism()
        .map_or(1, |t| t.get())
        .clamp(1, 16);
    let per = n.div_ceil(threads).max(1);
    let pb = crate::progress::bar(n as u64, "sampling");
    let every = crate::progress::tick_every(n) as u64;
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
                    let rows = dst.chunks_exact_mut(d).zip(src.chunks_exact(d)).zip(ks);
                    for (i, ((q, x0), &k)) in rows.enumerate() {
                        field
                            .integrate_start(sampler, x0, k, &mut |_, _| {}, q)
                            .with_context(|| format!("sample {} failed", c * per + i))?;
                        let k = done.fetch_add(1, Ordering::Relaxed) + 1;
                        if k % every == 0 {
                            pb.set_position(k);
                        }
                    }
                    Ok(())
                })
            })
            .collect();
        for h in handles {
            h.join()
                .map_err(|_| anyhow::anyhow!("a sampling thread panicked"))??;
        }
        Ok(())
    })?;
    pb.finish_and_clear();
    let labels = labels.into_iter().collect::<Option<Vec<usize>>>();
    Ok((out, labels))
}
