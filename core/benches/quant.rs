//! The quantised model on the host, one thread, beside the `f32` model it came from: one network
//! evaluation and one sample of the shipped seed-scene model, and the integer kernel on a
//! 40 x 40 layer through its fixed-size entry and its run-time-sized one (on a host both run
//! the portable kernel; the Cortex-M4's assembly is measured on the target). The Cortex-M figures come from the QEMU image (`firmware-sim/qemu.sh`), not from here.
//!
//! Run with `cargo bench -p armflow-core --bench quant`.

use armflow_core::quant::kernel::{self, Activations, Init};
use armflow_core::quant::{self, QuantModel};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Model, Sampler, VelocityField, format};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::SVector;
use std::hint::black_box;

static INT8: &[u8] = include_bytes!("../../weights/two-link.int8.postcard");
static F32: &[u8] = include_bytes!("../../weights/two-link.postcard");

fn models() -> (
    QuantModel<&'static [u8], 2, 4, 40, 2, 4>,
    Model<Vec<f32>, 2, 8, 40, 0, 3>,
) {
    let q = quant::decode(INT8).expect("int8 weights decode");
    let storage = vec![0.0f32; format::read_header(F32).unwrap().arch.param_count()];
    let f = format::decode(F32, storage).expect("f32 weights decode");
    (q, f)
}

fn evaluation(c: &mut Criterion) {
    let (q, f) = models();
    let x = SVector::<f32, 2>::from([0.4, -1.9]);
    let code = [0.0f32, 1.0, 0.0, 0.0];
    let mut g = c.benchmark_group("evaluation");
    g.throughput(Throughput::Elements(q.quant_arch().macs_per_eval() as u64));
    g.bench_function("int8", |b| {
        b.iter(|| q.velocity(black_box(&x), &code, 0.375).unwrap())
    });
    g.throughput(Throughput::Elements(f.arch().macs_per_eval() as u64));
    g.bench_function("f32", |b| {
        b.iter(|| f.velocity(black_box(&x), &code, 0.375).unwrap())
    });
    g.finish();
}

fn sample(c: &mut Criterion) {
    let (q, f) = models();
    let sampler = Sampler::for_model(q.arch()).unwrap();
    let mut g = c.benchmark_group("sample");
    let mut rng = Prng::seed_from_u64(7);
    g.bench_function("int8", |b| {
        b.iter(|| -> [f32; 2] { sampler.sample(&q, &mut rng, &[]).unwrap() })
    });
    let mut rng = Prng::seed_from_u64(7);
    g.bench_function("f32", |b| {
        b.iter(|| -> [f32; 2] { sampler.sample(&f, &mut rng, &[]).unwrap() })
    });
    g.finish();
}

fn kernels(c: &mut Criterion) {
    let w: Vec<u8> = (0..1600u32)
        .map(|i| ((i * 37 + 11) % 255) as u8 ^ 0x7f)
        .collect();
    let w: Vec<u8> = w
        .into_iter()
        .map(|b| if b == 0x80 { 0x81 } else { b })
        .collect();
    let x = Activations::<40>::from_natural(&core::array::from_fn(|i| (i as i16) * 811 - 15000));
    let bias: Vec<u8> = (0..160u32).map(|i| (i * 7) as u8).collect();
    let mult = [1i32 << 20; 40];
    let mut g = c.benchmark_group("dense 40x40");
    g.throughput(Throughput::Elements(1600));
    g.bench_function("fixed size", |b| {
        b.iter(|| {
            let mut out = Activations::<40>::ZERO;
            kernel::dense_fixed::<40, 40, 0, 32767>(
                black_box(&w),
                Init::Bytes(&bias),
                &mult,
                &x.0,
                &mut out.0,
            );
            out
        })
    });
    g.bench_function("run-time size", |b| {
        b.iter(|| {
            let mut out = Activations::<40>::ZERO;
            kernel::dense(
                black_box(&w),
                Init::Bytes(&bias),
                &mult,
                &x.0,
                &mut out.0,
                0,
                32767,
            );
            out
        })
    });
    g.finish();
}

criterion_group!(benches, evaluation, sample, kernels);
criterion_main!(benches);
