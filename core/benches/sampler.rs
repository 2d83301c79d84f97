//! The core on the host, one thread: a sample at batch 1 and 1,000, one network evaluation, and
//! the dense kernel (nalgebra's view product against a plain loop), for a small shape and the
//! seed's shape. Run with `cargo bench -p armflow-core`.

use armflow_core::{
    Activation, Arch, Features, Model, Sampler, Solver, TimeConditioning, VelocityField,
    rng::{Prng, SeedableRng, uniform},
};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{SMatrixView, SVector};
use std::hint::black_box;

fn params(arch: &Arch) -> Vec<f32> {
    let mut rng = Prng::seed_from_u64(1);
    let scale = 1.0 / (arch.channels as f32).sqrt();
    (0..arch.param_count())
        .map(|_| uniform(&mut rng, -scale, scale))
        .collect()
}

fn small_arch() -> Arch {
    Arch {
        joints: 2,
        cond: 0,
        features: Features::Periodic,
        channels: 64,
        blocks: 3,
        activation: Activation::Relu,
        residual: false,
        time: TimeConditioning::Embedding {
            dim: 32,
            scale: 10_000.0,
        },
        solver: Solver::Euler,
        steps: 8,
    }
}

fn bench_sampling(c: &mut Criterion) {
    let arch = small_arch();
    let embedded: Model<_, 2, 4, 64, 32, 3> = Model::new(arch, params(&arch)).unwrap();
    let (table_arch, table_params) = embedded.bake_time_table(Solver::Euler, 8).unwrap();
    let table: Model<_, 2, 4, 64, 0, 3> = Model::new(table_arch, table_params).unwrap();
    let seed_arch = Arch::seed();
    let seed: Model<_, 2, 2, 512, 512, 5> = Model::new(seed_arch, params(&seed_arch)).unwrap();

    let mut g = c.benchmark_group("sample");
    let s8 = Sampler::new(Solver::Euler, 8).unwrap();
    g.bench_function("64x3 table, euler 8, batch 1", |b| {
        let mut rng = Prng::seed_from_u64(2);
        b.iter(|| s8.sample::<_, _, 2>(&table, &mut rng, &[]).unwrap())
    });
    g.bench_function("64x3 embedding, euler 8, batch 1", |b| {
        let mut rng = Prng::seed_from_u64(2);
        b.iter(|| s8.sample::<_, _, 2>(&embedded, &mut rng, &[]).unwrap())
    });
    g.throughput(Throughput::Elements(1000));
    g.bench_function("64x3 table, euler 8, batch 1000", |b| {
        let mut rng = Prng::seed_from_u64(2);
        let mut out = vec![[0.0f32; 2]; 1000];
        b.iter(|| s8.sample_into(&table, &mut rng, &[], &mut out).unwrap())
    });
    g.finish();

    let mut g = c.benchmark_group("sample seed shape");
    g.sample_size(10);
    let s100 = Sampler::new(Solver::SeedEuler, 100).unwrap();
    g.bench_function("512x5, seed-euler 100, batch 1", |b| {
        let mut rng = Prng::seed_from_u64(2);
        b.iter(|| s100.sample::<_, _, 2>(&seed, &mut rng, &[]).unwrap())
    });
    g.finish();

    let mut g = c.benchmark_group("one network evaluation");
    let x = SVector::from([0.3f32, -1.2]);
    g.throughput(Throughput::Elements(table.arch().macs_per_eval() as u64));
    g.bench_function(BenchmarkId::new("64x3 table", "MACs"), |b| {
        b.iter(|| table.velocity(black_box(&x), &[], 0.5).unwrap())
    });
    g.throughput(Throughput::Elements(seed.arch().macs_per_eval() as u64));
    g.bench_function(BenchmarkId::new("seed 512x5", "MACs"), |b| {
        b.iter(|| seed.velocity(black_box(&x), &[], 0.5).unwrap())
    });
    g.finish();
}

/// The dense kernel two ways, to decide whether nalgebra's product stays on the hot path.
fn bench_kernel(c: &mut Criterion) {
    const N: usize = 64;
    let w: Vec<f32> = (0..N * N).map(|i| (i as f32 * 0.37).sin()).collect();
    let x = SVector::<f32, N>::from_fn(|i, _| (i as f32 * 0.11).cos());
    let mut g = c.benchmark_group("dense 64x64");
    g.throughput(Throughput::Elements((N * N) as u64));
    g.bench_function("nalgebra view tr_mul", |b| {
        b.iter(|| {
            let wt = SMatrixView::<f32, N, N>::from_slice(black_box(&w[..]));
            wt.tr_mul(black_box(&x))
        })
    });
    g.bench_function("plain loop, one accumulator per row", |b| {
        b.iter(|| {
            let w = black_box(&w[..]);
            let x = black_box(&x);
            let mut out = SVector::<f32, N>::zeros();
            for (o, row) in out.iter_mut().zip(w.chunks_exact(N)) {
                *o = row.iter().zip(x.iter()).map(|(a, b)| a * b).sum();
            }
            out
        })
    });
    g.finish();
}

criterion_group!(benches, bench_sampling, bench_kernel);
criterion_main!(benches);
