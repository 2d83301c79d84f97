//! The two models the batch benches time, shared by `core/benches/batch.rs` and
//! `host-trainer/benches/batch.rs` (each takes this file by its path): the shipped seed-scene
//! model and a synthetic 7-joint mixture model of the trainer's preset shape.

use armflow_core::rng::{Prng, SeedableRng, uniform};
use armflow_core::{Arch, Model, Sampler, Solver, TimeConditioning, format};
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, BenchmarkId, Criterion, Throughput};

/// The batch sizes the benches time.
pub const BATCHES: [usize; 5] = [1, 16, 64, 256, 1024];

static SHIPPED: &[u8] = include_bytes!("../../../weights/two-link.postcard");
static EIGHT_LINK: &[u8] = include_bytes!("../../../weights/eight-link.postcard");

/// The shipped seed-scene model's type.
pub type Shipped = Model<Vec<f32>, 2, 8, 40, 0, 3>;
/// 7 joints, 16 components: periodic features (14) and the code (16), 40 channels, 3 blocks,
/// a table baked for midpoint x 4 (the trainer's mixture preset for 7 joints).
pub type Seven = Model<Vec<f32>, 7, 30, 40, 0, 3>;

/// The shipped seed-scene model, `weights/two-link.postcard`.
pub fn shipped() -> Shipped {
    let header = format::read_header(SHIPPED).expect("shipped header");
    format::decode(SHIPPED, vec![0.0f32; header.arch.param_count()]).expect("shipped weights")
}

/// The eight-link model's architecture on 7 joints, random weights (the speed does not depend
/// on them) with a valid 16-component table, embedded and then baked for midpoint x 4.
pub fn seven() -> Seven {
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

/// The criterion group `group`, over each of [`BATCHES`]: its throughput, `single`
/// (`Sampler::sample_into`, one sample at a time, into an output of the batch's size, seed 2),
/// then `more(group, batch size, output)` for the bench's other paths.
pub fn time_batches<const D: usize, const F: usize, const C: usize, const L: usize>(
    c: &mut Criterion,
    group: String,
    sampler: &Sampler,
    model: &Model<Vec<f32>, D, F, C, 0, L>,
    mut more: impl FnMut(&mut BenchmarkGroup<'_, WallTime>, usize, &mut [[f32; D]]),
) {
    let mut g = c.benchmark_group(group);
    for n in BATCHES {
        g.throughput(Throughput::Elements(n as u64));
        let mut out = vec![[0.0f32; D]; n];
        g.bench_with_input(BenchmarkId::new("single", n), &n, |b, _| {
            let mut rng = Prng::seed_from_u64(2);
            b.iter(|| sampler.sample_into(model, &mut rng, &[], &mut out).unwrap())
        });
        more(&mut g, n, &mut out);
    }
    g.finish();
}

/// A batch bench's `main`: its `run` on each of the two models, under the names the report
/// reads ("batch shipped two-link", "batch synthetic seven-joint").
macro_rules! main_on_both_models {
    ($run:ident) => {
        fn bench_batch(c: &mut criterion::Criterion) {
            $run(c, "shipped two-link", &models::shipped());
            $run(c, "synthetic seven-joint", &models::seven());
        }

        criterion::criterion_group!(benches, bench_batch);
        criterion::criterion_main!(benches);
    };
}
pub(crate) use main_on_both_models;
