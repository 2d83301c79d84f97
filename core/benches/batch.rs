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

use armflow_core::model::Lanes;
use armflow_core::rng::{Prng, SeedableRng, uniform};
use armflow_core::{Arch, Model, Sampler, Solver, TimeConditioning, format};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

static SHIPPED: &[u8] = include_bytes!("../../weights/two-link.postcard");
static EIGHT_LINK: &[u8] = include_bytes!("../../weights/eight-link.postcard");

const BATCHES: [usize; 5] = [1, 16, 64, 256, 1024];

type Shipped = Model<Vec<f32>, 2, 8, 40, 0, 3>;
/// 7 joints, 16 components: periodic features (14) and the code (16), 40 channels, 3 blocks,
/// a table baked for midpoint x 4.
type Seven = Model<Vec<f32>, 7, 30, 40, 0, 3>;

fn shipped() -> Shipped {
    let header = format::read_header(SHIPPED).expect("shipped header");
    format::decode(SHIPPED, vec![0.0f32; header.arch.param_count()]).expect("shipped weights")
}

/// The eight-link model's architecture on 7 joints, random weights (the speed does not depend
/// on them) with a valid 16-component table, embedded and then baked for midpoint x 4.
fn seven() -> Seven {
    let eight = format::read_header(EIGHT_LINK).expect("header").arch;
    let arch = Arch {
        joints: 7,
        time: TimeConditioning::Embedding {
            dim: 32,
            scale: 10_000.0,
        },
        ..eight
    };
    let mut rng = Prng::seed_from_u64(1);
    let scale = 1.0 / (arch.channels as f32).sqrt();
    let mut p: Vec<f32> = (0..arch.param_count())
        .map(|_| uniform(&mut rng, -scale, scale))
        .collect();
    let (k, d) = (arch.components as usize, 7);
    let table = p.len() - k * (1 + 2 * d);
    p[table..table + k].fill(1.0 / k as f32);
    for m in &mut p[table + k..table + k + k * d] {
        *m = uniform(&mut rng, -3.0, 3.0);
    }
    p[table + k + k * d..].fill(1.0);
    let embedded: Model<_, 7, 30, 40, 32, 3> = Model::new(arch, p).expect("synthetic model");
    let (baked_arch, baked) = embedded.bake_time_table(Solver::Midpoint, 4).expect("bake");
    Model::new(baked_arch, baked).expect("baked model")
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
    let mut g = c.benchmark_group(format!("batch {name}"));
    for n in BATCHES {
        g.throughput(Throughput::Elements(n as u64));
        let mut out = vec![[0.0f32; D]; n];
        g.bench_with_input(BenchmarkId::new("single", n), &n, |b, _| {
            let mut rng = Prng::seed_from_u64(2);
            b.iter(|| sampler.sample_into(model, &mut rng, &[], &mut out).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("core lanes 4", n), &n, |b, _| {
            let mut rng = Prng::seed_from_u64(2);
            b.iter(|| {
                sampler
                    .sample_batch(model, &mut rng, &[], &mut out, Lanes::<4>)
                    .unwrap()
            })
        });
        g.bench_with_input(BenchmarkId::new("core lanes 8", n), &n, |b, _| {
            let mut rng = Prng::seed_from_u64(2);
            b.iter(|| {
                sampler
                    .sample_batch(model, &mut rng, &[], &mut out, Lanes::<8>)
                    .unwrap()
            })
        });
        g.bench_with_input(BenchmarkId::new("core lanes 16", n), &n, |b, _| {
            let mut rng = Prng::seed_from_u64(2);
            b.iter(|| {
                sampler
                    .sample_batch(model, &mut rng, &[], &mut out, Lanes::<16>)
                    .unwrap()
            })
        });
    }
    g.finish();
}

fn bench_batch(c: &mut Criterion) {
    run(c, "shipped two-link", &shipped());
    run(c, "synthetic seven-joint", &seven());
}

criterion_group!(benches, bench_batch);
criterion_main!(benches);
