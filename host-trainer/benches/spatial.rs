//! The shipped spatial scenes on the host, one thread: one exact collision check, a valid
//! configuration by uniform rejection with that check, and a valid configuration from the
//! shipped model with the same validation (draw, check, draw again until free), each on
//! `scenes/ur5-cell.toml` and `scenes/panda-shelf.toml`.
//!
//! Run with `cargo bench -p armflow-trainer --bench spatial`; `bench/run.sh` runs it with short
//! measurement times and turns the results into `BENCHMARKS.md`. Besides criterion's output the
//! bench prints one `armflow-bench {json}` line per sampler and scene with the counted figures
//! (collision checks and network evaluations per valid configuration), measured outside the
//! timed loops.

use armflow_core::Sampler;
use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::model::{self, HostModel};
use armflow_trainer::scene::{DynCheck, LoadedScene};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;

/// Valid configurations drawn (outside the timed loops) to count checks.
const COUNT_VALID: usize = 5_000;
/// Configurations the one-check bench cycles through.
const DRAWS: usize = 1024;

/// A shipped scene and its model, loaded as the CLI loads them.
struct Case {
    name: &'static str,
    scene: LoadedScene,
    model: Box<dyn HostModel>,
    sampler: Sampler,
}

fn case(name: &'static str) -> Case {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let scene =
        LoadedScene::load(Some(&root.join(format!("scenes/{name}.toml")))).expect("shipped scene");
    let bytes = std::fs::read(root.join(format!("weights/{name}.postcard"))).expect("weights");
    let (_, model) = model::decode(&bytes).expect("shipped weights decode");
    let sampler = Sampler::for_model(model.arch()).expect("sampler");
    Case {
        name,
        scene,
        model,
        sampler,
    }
}

/// One valid configuration by uniform rejection; counts the checks.
fn reject(check: &dyn DynCheck, rng: &mut Prng, q: &mut [f32], checks: &mut u64) {
    loop {
        check.uniform(rng, q);
        *checks += 1;
        if check.is_free(q) {
            return;
        }
    }
}

/// One valid configuration from the model, validated and redrawn until free; counts the checks
/// and the draws.
fn model_validated(c: &Case, rng: &mut Prng, q: &mut [f32], checks: &mut u64, draws: &mut u64) {
    loop {
        c.model.sample(&c.sampler, rng, &[], q).expect("sample");
        *draws += 1;
        *checks += 1;
        if c.scene.check.is_free(q) {
            return;
        }
    }
}

fn report(sampler: &str, scene: &str, nfe: u64, checks: u64, valid: usize) {
    println!(
        "armflow-bench {{\"sampler\":\"{sampler}\",\"scene\":\"{scene}\",\"nfe_per_valid\":{:.4},\
         \"valid\":{valid},\"collision_checks\":{checks},\"checks_per_valid\":{:.4}}}",
        nfe as f64 / valid as f64,
        checks as f64 / valid as f64
    );
}

fn bench_spatial(c: &mut Criterion) {
    let cases = [case("ur5-cell"), case("panda-shelf")];
    for k in &cases {
        let d = k.scene.joints();
        let mut q = vec![0.0f32; d];
        let mut rng = Prng::seed_from_u64(3);
        let mut checks = 0;
        for _ in 0..COUNT_VALID {
            reject(&*k.scene.check, &mut rng, &mut q, &mut checks);
        }
        report("uniform rejection", k.name, 0, checks, COUNT_VALID);
        let (mut checks, mut draws) = (0, 0);
        for _ in 0..COUNT_VALID {
            model_validated(k, &mut rng, &mut q, &mut checks, &mut draws);
        }
        let nfe = draws * u64::from(k.sampler.nfe());
        report("model + validation", k.name, nfe, checks, COUNT_VALID);
    }

    let mut g = c.benchmark_group("spatial");
    g.throughput(Throughput::Elements(1));
    for k in &cases {
        let d = k.scene.joints();
        let mut rng = Prng::seed_from_u64(5);
        let draws: Vec<f32> = (0..DRAWS)
            .flat_map(|_| {
                let mut q = vec![0.0f32; d];
                k.scene.check.uniform(&mut rng, &mut q);
                q
            })
            .collect();
        g.bench_function(format!("one collision check, {}", k.name), |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % DRAWS;
                k.scene.check.is_free(black_box(&draws[i * d..(i + 1) * d]))
            })
        });
        g.bench_function(format!("uniform rejection per valid, {}", k.name), |b| {
            let mut rng = Prng::seed_from_u64(4);
            let (mut q, mut checks) = (vec![0.0f32; d], 0);
            b.iter(|| reject(&*k.scene.check, &mut rng, &mut q, &mut checks))
        });
        g.bench_function(format!("one model sample, {}", k.name), |b| {
            let mut rng = Prng::seed_from_u64(4);
            let mut q = vec![0.0f32; d];
            b.iter(|| k.model.sample(&k.sampler, &mut rng, &[], &mut q))
        });
        g.bench_function(format!("model + validation per valid, {}", k.name), |b| {
            let mut rng = Prng::seed_from_u64(4);
            let (mut q, mut checks, mut n) = (vec![0.0f32; d], 0, 0);
            b.iter(|| model_validated(k, &mut rng, &mut q, &mut checks, &mut n))
        });
    }
    g.finish();
}

criterion_group!(benches, bench_spatial);
criterion_main!(benches);
