//! `armflow sample`: configurations from the core's sampler, as CSV.

use crate::cli::SampleArgs;
use crate::weights::LoadedWeights;
use anyhow::{Context, Result};
use armflow_core::Sampler;
use armflow_core::rng::{Prng, SeedableRng};
use std::io::Write;

/// `n` configurations, flat, drawn in order from one `Prng::seed_from_u64(seed)` stream, exactly
/// as repeated calls of the core's `Sampler::sample` give them.
pub fn draw(w: &LoadedWeights, sampler: &Sampler, n: usize, seed: u64) -> Result<Vec<f32>> {
    let d = w.joints();
    let mut out = vec![0.0f32; n * d];
    let mut rng = Prng::seed_from_u64(seed);
    let pb = crate::progress::bar(n as u64, "sampling");
    let every = crate::progress::tick_every(n);
    for (i, q) in out.chunks_exact_mut(d).enumerate() {
        w.field
            .sample(sampler, &mut rng, q)
            .with_context(|| format!("sample {i} failed"))?;
        if (i + 1) % every == 0 {
            pb.set_position(i as u64 + 1);
        }
    }
    pb.finish_and_clear();
    Ok(out)
}

/// Writes the samples the arguments ask for to `out` (CSV with a `theta1,...` header).
pub fn run_to(args: &SampleArgs, out: &mut dyn Write) -> Result<()> {
    let w = LoadedWeights::load(args.model.weights.as_deref())?;
    let sampler = w.sampler(args.model.solver, args.model.steps)?;
    let flat = draw(&w, &sampler, args.n, args.model.seed)?;
    let d = w.joints();
    crate::csv::write_rows(out, &crate::csv::header("theta", d), &flat, d)
}

/// Runs `armflow sample`: to `--out` atomically, or to stdout.
pub fn run(args: &SampleArgs) -> Result<()> {
    match &args.out {
        Some(path) => crate::io::write_atomic_with(path, |w| run_to(args, w)),
        None => {
            let stdout = std::io::stdout();
            let mut lock = std::io::BufWriter::new(stdout.lock());
            run_to(args, &mut lock)?;
            lock.flush()?;
            Ok(())
        }
    }
}
