//! The core on the host, one thread: a sample at batch 1 and 1,000 and one network evaluation
//! (with its multiply-accumulate count as the throughput) for the shipped weights and for the
//! seed's shape with random weights; the classical alternative, uniform rejection sampling with
//! the same collision test, on the seed scene and on `scenes/cluttered.toml`; and the dense
//! kernel two ways (nalgebra's view product against a plain loop).
//!
//! Run with `cargo bench -p armflow-core`; `bench/run.sh` runs it with short measurement times
//! and turns the results into `BENCHMARKS.md`. Besides criterion's own output, the bench prints
//! one `armflow-bench {json}` line per sampler with counted figures (network evaluations and
//! collision checks per valid configuration), measured outside the timed loops.

use armflow_core::{
    Activation, Arch, Arm, Circle, Features, Model, Sampler, Scene, Solver, TimeConditioning,
    VelocityField, format,
    rng::{Prng, SeedableRng, uniform, uniform_config},
};
use criterion::measurement::WallTime;
use criterion::{
    BenchmarkGroup, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main,
};
use nalgebra::{SMatrixView, SVector};
use std::hint::black_box;

/// The shipped weights: a mixture of 4 components (3 drawn), C = 40, L = 3, periodic features,
/// a time table baked for midpoint x 4.
static SHIPPED: &[u8] = include_bytes!("../../weights/two-link.postcard");
/// The previous release's model: one Gaussian, C = 48, L = 3, the same table.
static ONE_GAUSSIAN: &[u8] = include_bytes!("../../weights/one-gaussian.postcard");
static SEED_SCENE: &str = include_str!("../../scenes/seed.toml");
static CLUTTERED_SCENE: &str = include_str!("../../scenes/cluttered.toml");

/// Obstacle capacity of the bench's scene type (the cluttered scene has 26).
const OBSTACLES: usize = 32;

/// Valid configurations drawn (outside the timed loops) to count collision checks.
const COUNT_VALID: usize = 20_000;

type Shipped = Model<Vec<f32>, 2, 8, 40, 0, 3>;
type OneGaussian = Model<Vec<f32>, 2, 4, 48, 0, 3>;

fn shipped() -> Shipped {
    let header = format::read_header(SHIPPED).expect("shipped header");
    let storage = vec![0.0f32; header.arch.param_count()];
    format::decode(SHIPPED, storage).expect("shipped weights decode")
}

fn one_gaussian() -> OneGaussian {
    let header = format::read_header(ONE_GAUSSIAN).expect("header");
    let storage = vec![0.0f32; header.arch.param_count()];
    format::decode(ONE_GAUSSIAN, storage).expect("one-Gaussian weights decode")
}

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
        components: 0,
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
        limits: armflow_core::Limits::NONE,
        goal: None,
    }
}

/// The numbers after the first `=` of a TOML line, e.g. `center = [1.0, -2.0]` or
/// `radius = 0.3` (the scene files hold nothing more elaborate).
fn numbers(line: &str) -> Vec<f32> {
    let rhs = line.split_once('=').map_or("", |(_, r)| r);
    rhs.split(|c: char| c == '[' || c == ']' || c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().expect("a number"))
        .collect()
}

/// A two-link scene from a scene file: `links`, then `center` and `radius` per obstacle.
fn scene(text: &str) -> Scene<2, OBSTACLES> {
    let (mut links, mut circles, mut center) = (None, Vec::new(), None);
    for line in text.lines().map(str::trim) {
        if line.starts_with("links") {
            let l = numbers(line);
            links = Some([l[0], l[1]]);
        } else if line.starts_with("center") {
            center = Some(numbers(line));
        } else if line.starts_with("radius") {
            let c = center.take().expect("center before radius");
            circles.push(Circle::new(c[0], c[1], numbers(line)[0]));
        }
    }
    Scene::new(Arm::new(links.expect("links")).unwrap(), &circles).unwrap()
}

/// Draws uniformly until a free configuration: the classical sampler. Adds its collision checks
/// to `checks`.
fn reject(scene: &Scene<2, OBSTACLES>, rng: &mut Prng, checks: &mut u64) -> [f32; 2] {
    loop {
        let q: [f32; 2] = uniform_config(rng);
        *checks += 1;
        if scene.is_free(&q) {
            return q;
        }
    }
}

/// Draws from the model until a free configuration (validation on): one check per draw.
fn model_validated<V: VelocityField<2>>(
    sampler: &Sampler,
    model: &V,
    scene: &Scene<2, OBSTACLES>,
    rng: &mut Prng,
    checks: &mut u64,
) -> [f32; 2] {
    loop {
        let q: [f32; 2] = sampler.sample(model, rng, &[]).unwrap();
        *checks += 1;
        if scene.is_free(&q) {
            return q;
        }
    }
}

/// Prints the counted figures of one sampler, for `bench/report.py`.
fn report(name: &str, nfe: u32, checks: u64, valid: usize, macs: usize) {
    println!(
        "armflow-bench {{\"sampler\":\"{name}\",\"nfe_per_draw\":{nfe},\"macs_per_eval\":{macs},\
         \"valid\":{valid},\"collision_checks\":{checks},\"checks_per_valid\":{:.4}}}",
        checks as f64 / valid as f64
    );
}

/// Times `batch` samples of `model` through `sampler` (seed 2) as `id`, `batch` elements a
/// run: one through `Sampler::sample`, more through `Sampler::sample_into`.
fn time_batch<V: VelocityField<2>>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    id: &str,
    sampler: &Sampler,
    model: &V,
    batch: usize,
) {
    g.throughput(Throughput::Elements(batch as u64));
    g.bench_function(id, |b| {
        let mut rng = Prng::seed_from_u64(2);
        if batch == 1 {
            b.iter(|| sampler.sample::<_, _, 2>(model, &mut rng, &[]).unwrap())
        } else {
            let mut out = vec![[0.0f32; 2]; batch];
            b.iter(|| sampler.sample_into(model, &mut rng, &[], &mut out).unwrap())
        }
    });
}

fn bench_sampling(c: &mut Criterion) {
    let ship = shipped();
    let ship_sampler = Sampler::for_model(ship.arch()).unwrap();
    ship.check_grid(ship_sampler.solver(), ship_sampler.steps())
        .unwrap();
    let single = one_gaussian();
    let seed_arch = Arch::published();
    let seed: Model<_, 2, 2, 512, 512, 5> = Model::new(seed_arch, params(&seed_arch)).unwrap();
    let seed_sampler = Sampler::new(Solver::LinspaceEuler, 100).unwrap();
    let arch = small_arch();
    let embedded: Model<_, 2, 4, 64, 32, 3> = Model::new(arch, params(&arch)).unwrap();
    let s8 = Sampler::new(Solver::Euler, 8).unwrap();

    let mut g = c.benchmark_group("sample");
    let id = "shipped mixture 40x3, midpoint 4, batch 1";
    time_batch(&mut g, id, &ship_sampler, &ship, 1);
    let id = "one Gaussian 48x3, midpoint 4, batch 1";
    time_batch(&mut g, id, &ship_sampler, &single, 1);
    let id = "64x3 embedding, euler 8, batch 1";
    time_batch(&mut g, id, &s8, &embedded, 1);
    let id = "shipped mixture 40x3, midpoint 4, batch 1000";
    time_batch(&mut g, id, &ship_sampler, &ship, 1000);
    g.finish();

    let mut g = c.benchmark_group("sample seed shape");
    g.sample_size(10);
    let id = "512x5, linspace-euler 100, batch 1";
    time_batch(&mut g, id, &seed_sampler, &seed, 1);
    // About 40 s an iteration and at least 11 of them: only when asked for
    // (`ARMFLOW_BENCH_FULL=1`). `sample_into` is a loop over `sample`, so batch 1 gives the same
    // cost per sample.
    if std::env::var_os("ARMFLOW_BENCH_FULL").is_some_and(|v| v == "1") {
        let id = "512x5, linspace-euler 100, batch 1000";
        time_batch(&mut g, id, &seed_sampler, &seed, 1000);
    }
    g.finish();

    let mut g = c.benchmark_group("one network evaluation");
    let x = SVector::from([0.3f32, -1.2]);
    g.throughput(Throughput::Elements(ship.arch().macs_per_eval() as u64));
    let code = [0.0, 1.0, 0.0, 0.0];
    g.bench_function(BenchmarkId::new("shipped mixture 40x3", "MACs"), |b| {
        b.iter(|| ship.velocity(black_box(&x), &code, 0.25).unwrap())
    });
    g.throughput(Throughput::Elements(single.arch().macs_per_eval() as u64));
    g.bench_function(BenchmarkId::new("one Gaussian 48x3", "MACs"), |b| {
        b.iter(|| single.velocity(black_box(&x), &[], 0.25).unwrap())
    });
    g.throughput(Throughput::Elements(seed.arch().macs_per_eval() as u64));
    g.bench_function(BenchmarkId::new("seed 512x5", "MACs"), |b| {
        b.iter(|| seed.velocity(black_box(&x), &[], 0.5).unwrap())
    });
    g.finish();

    for (name, nfe, macs) in [
        ("shipped", ship_sampler.nfe(), ship.arch().macs_per_eval()),
        (
            "one-gaussian",
            ship_sampler.nfe(),
            single.arch().macs_per_eval(),
        ),
        (
            "seed-shape",
            seed_sampler.nfe(),
            seed.arch().macs_per_eval(),
        ),
    ] {
        report(name, nfe, 0, 1, macs);
    }
}

/// Valid configurations: uniform rejection on the seed scene and the cluttered one, and the
/// shipped model with validation on the seed scene (the scene it was trained on).
fn bench_valid(c: &mut Criterion) {
    let seed_scene = scene(SEED_SCENE);
    let cluttered = scene(CLUTTERED_SCENE);
    assert_eq!(seed_scene.obstacles().len(), 3);
    assert_eq!(cluttered.obstacles().len(), 26);
    let ship = shipped();
    let ship_sampler = Sampler::for_model(ship.arch()).unwrap();
    let macs = ship.arch().macs_per_eval() as usize;

    for (name, sc) in [("seed", &seed_scene), ("cluttered", &cluttered)] {
        let mut rng = Prng::seed_from_u64(3);
        let mut checks = 0;
        for _ in 0..COUNT_VALID {
            black_box(reject(sc, &mut rng, &mut checks));
        }
        report(&format!("rejection {name}"), 0, checks, COUNT_VALID, 0);
    }
    let mut rng = Prng::seed_from_u64(3);
    let mut checks = 0;
    for _ in 0..COUNT_VALID {
        black_box(model_validated(
            &ship_sampler,
            &ship,
            &seed_scene,
            &mut rng,
            &mut checks,
        ));
    }
    report(
        "shipped validated seed",
        ship_sampler.nfe(),
        checks,
        COUNT_VALID,
        macs,
    );

    let mut g = c.benchmark_group("valid configuration");
    g.throughput(Throughput::Elements(1));
    for (name, sc) in [("seed", &seed_scene), ("cluttered", &cluttered)] {
        g.bench_function(format!("uniform rejection, {name} scene"), |b| {
            let mut rng = Prng::seed_from_u64(4);
            let mut checks = 0;
            b.iter(|| reject(sc, &mut rng, &mut checks))
        });
    }
    g.bench_function("shipped model + validation, seed scene", |b| {
        let mut rng = Prng::seed_from_u64(4);
        let mut checks = 0;
        b.iter(|| model_validated(&ship_sampler, &ship, &seed_scene, &mut rng, &mut checks))
    });
    g.bench_function("one collision check, cluttered scene", |b| {
        let q = [0.3f32, -1.2];
        b.iter(|| cluttered.is_free(black_box(&q)))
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
    let (xs, b0) = (x.as_slice().to_vec(), vec![0.0f32; N]);
    g.bench_function("armflow dense (a dot a row off 32-bit Arm)", |b| {
        b.iter(|| {
            let mut out = [0.0f32; N];
            armflow_core::model::dense::dense(black_box(&w), &b0, black_box(&xs), &mut out);
            out
        })
    });
    g.bench_function("armflow dot2, two rows a pass (32-bit Arm's form)", |b| {
        b.iter(|| {
            let (w, xs) = (black_box(&w[..]), black_box(&xs[..]));
            let mut out = [0.0f32; N];
            for (o, rows) in out.chunks_exact_mut(2).zip(w.chunks_exact(2 * N)) {
                let (r0, r1) = rows.split_at(N);
                let (d0, d1) = armflow_core::model::dense::dot2(r0, r1, xs);
                o[0] = d0 + b0[0];
                o[1] = d1 + b0[1];
            }
            out
        })
    });
    g.finish();
}

criterion_group!(benches, bench_sampling, bench_valid, bench_kernel);
criterion_main!(benches);
