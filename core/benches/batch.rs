//! The batch path on the host, one thread: samples per second of `Sampler::sample_into` (one
//! sample at a time, matrix-vector products) against `Sampler::sample_batch` (blocks of `N`
//! samples, matrix-matrix products vectorised across the block's lanes) at batch sizes 1, 16,
//! 64, 256 and 1,024, for the shipped seed-scene model and a synthetic 7-joint mixture model
//! of the trainer's preset shape. Both give the same bits (`core/tests/batch.rs`).
//!
//! Run with `cargo bench -p armflow-core --bench batch`. This is the portable build (baseline
//! x86-64: SSE2, no FMA): what the core gives any caller. The trainer's runtime-dispatched
//! build of the same code (AVX-512 or AVX2 where the CPU has them) is measured by
//! `cargo bench -p armflow-trainer --bench batch`. Besides criterion's output the bench prints
//! one `armflow-bench {json}` line per model with its multiply-accumulates per sample.

mod models;

use armflow_core::model::Lanes;
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Model, Sampler};
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion};

/// Times `sample_batch` in blocks of `K` samples, as "core lanes K", on batches of `n`.
fn lanes<const K: usize, const D: usize, const F: usize, const C: usize, const L: usize>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    n: usize,
    sampler: &Sampler,
    model: &Model<Vec<f32>, D, F, C, 0, L>,
    out: &mut [[f32; D]],
) {
    g.bench_with_input(
        BenchmarkId::new(format!("core lanes {K}"), n),
        &n,
        |b, _| {
            let mut rng = Prng::seed_from_u64(2);
            b.iter(|| {
                sampler
                    .sample_batch(model, &mut rng, &[], out, Lanes::<K>)
                    .unwrap()
            })
        },
    );
}

fn run<const D: usize, const F: usize, const C: usize, const L: usize>(
    c: &mut Criterion,
    name: &str,
    model: &Model<Vec<f32>, D, F, C, 0, L>,
) {
    let sampler = Sampler::for_model(model.arch()).expect("sampler");
    let macs = model.arch().macs_per_eval() * sampler.nfe() as usize;
    println!(
        "armflow-bench {{\"model\":\"{name}\",\"macs_per_sample\":{macs},\"nfe\":{}}}",
        sampler.nfe()
    );
    let group = format!("batch {name}");
    models::time_batches(c, group, &sampler, model, |g, n, out| {
        lanes::<4, D, F, C, L>(g, n, &sampler, model, out);
        lanes::<8, D, F, C, L>(g, n, &sampler, model, out);
        lanes::<16, D, F, C, L>(g, n, &sampler, model, out);
    });
}

models::main_on_both_models!(run);
