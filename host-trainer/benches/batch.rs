//! Batched sampling on the host, one thread: samples per second for the shipped seed-scene
//! model and a synthetic 7-joint mixture model at batch sizes 1, 16, 64, 256 and 1,024, five
//! ways:
//!
//! - `single`: `Sampler::sample_into`, one sample at a time (matrix-vector products): today's
//!   path and the firmware's;
//! - `core baseline`: `Sampler::sample_batch` as the core builds it for baseline x86-64 (SSE2);
//! - `dispatch avx2`, `dispatch avx512`: the same code through `armflow_trainer::batch`'s
//!   run-time dispatch, on the fixed-size model type; all three give `single`'s bits;
//! - `run-time single`, `run-time dispatch ...`: the same two on the model with its shape read
//!   from the file (`DynModel`), which is what `armflow sample` and `eval` run (the best
//!   instruction set this CPU has); the same bits again;
//! - `matrixmultiply`: the same network and midpoint integration with every layer one `sgemm`
//!   call of that crate over the whole batch (row-major `[B][C]`; it fuses multiply-adds and
//!   sums in its own order, so its results differ from `single` by rounding; the bench prints
//!   the largest difference it saw).
//!
//! Every path draws its starts from the generator in sample order, as `sample` does.
//!
//! `cargo bench -p armflow-trainer --bench batch` (add `-- --warm-up-time 0.5
//! --measurement-time 1` for a short run). One `armflow-bench {json}` line per model gives its
//! multiply-accumulates per sample, the instruction set detected and the GEMM paths' deviation.

#[path = "../../core/benches/models/mod.rs"]
mod models;

use armflow_core::model::Lanes;
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{DynModel, Model, Sampler, Solver, Start, Tensor};
use armflow_trainer::batch::{Arithmetic, Batch, Isa};
use criterion::{BenchmarkId, Criterion};
use ndarray::linalg::general_mat_mul;
use ndarray::{ArrayView2, ArrayViewMut2};

/// `C = A W^T` for row-major `A` (`m x k`), a layer's weights `W` (row-major `n x k`) and `C`
/// (`m x n`), in one product of ndarray's over safe views (matrixmultiply's `sgemm` beneath).
fn sgemm(m: usize, k: usize, n: usize, a: &[f32], w: &[f32], c: &mut [f32]) {
    let a = ArrayView2::from_shape((m, k), &a[..m * k]).expect("A is m x k");
    let w = ArrayView2::from_shape((n, k), &w[..n * k]).expect("W is n x k");
    let mut c = ArrayViewMut2::from_shape((m, n), &mut c[..m * n]).expect("C is m x n");
    general_mat_mul(1.0, &a, &w.t(), 0.0, &mut c);
}

/// The network and the midpoint rule over a whole batch with one GEMM per layer: the same
/// operations as the core's, but every product summed by `matrixmultiply`.
struct GemmPath<'a, const D: usize, const F: usize, const C: usize, const L: usize> {
    model: &'a Model<Vec<f32>, D, F, C, 0, L>,
    feat: Vec<f32>,
    h: Vec<f32>,
    z: Vec<f32>,
    v: Vec<f32>,
}

impl<'a, const D: usize, const F: usize, const C: usize, const L: usize> GemmPath<'a, D, F, C, L> {
    fn new(model: &'a Model<Vec<f32>, D, F, C, 0, L>, n: usize) -> Self {
        Self {
            model,
            feat: vec![0.0; n * F],
            h: vec![0.0; n * C],
            z: vec![0.0; n * C],
            v: vec![0.0; n * D],
        }
    }

    fn tensor(&self, role: Tensor) -> &'a [f32] {
        let r = self.model.arch().tensor_range(role).expect("tensor");
        &self.model.params()[r]
    }

    /// `v = velocity(x)` for the `n` rows of `x` (`[n][D]`), components `ks`.
    fn velocity(&mut self, x: &[[f32; D]], ks: &[usize], t: f32) {
        let n = x.len();
        let arch = *self.model.arch();
        let width = arch.features.width(arch.joints) as usize;
        for ((f, xs), &k) in self.feat.chunks_exact_mut(F).zip(x).zip(ks) {
            f.fill(0.0);
            arch.write_features(xs, f);
            if arch.components > 0 {
                f[width + k] = 1.0;
            }
        }
        let mut tt = [0.0f32; C];
        self.model
            .time_term_into(t, &mut tt, &mut [])
            .expect("time on the grid");
        let (w_in, b_in) = (self.tensor(Tensor::InWeight), self.tensor(Tensor::InBias));
        sgemm(n, F, C, &self.feat, w_in, &mut self.h);
        for row in self.h[..n * C].chunks_exact_mut(C) {
            for ((a, &b), &t) in row.iter_mut().zip(b_in).zip(tt.iter()) {
                *a = *a + b + t;
            }
        }
        let (w, b) = (
            self.tensor(Tensor::BlockWeights),
            self.tensor(Tensor::BlockBiases),
        );
        for l in 0..L {
            sgemm(n, C, C, &self.h, &w[l * C * C..], &mut self.z);
            for (zr, hr) in self.z[..n * C]
                .chunks_exact(C)
                .zip(self.h.chunks_exact_mut(C))
            {
                for ((hv, &zv), &bv) in hr.iter_mut().zip(zr).zip(&b[l * C..]) {
                    let a = (zv + bv).max(0.0);
                    *hv = if arch.residual { *hv + a } else { a };
                }
            }
        }
        let (w_out, b_out) = (self.tensor(Tensor::OutWeight), self.tensor(Tensor::OutBias));
        sgemm(n, C, D, &self.h, w_out, &mut self.v);
        for row in self.v[..n * D].chunks_exact_mut(D) {
            for (a, &b) in row.iter_mut().zip(b_out) {
                *a += b;
            }
        }
    }

    /// Midpoint integration of `starts` into `out`.
    fn integrate(&mut self, sampler: &Sampler, starts: &[Start<D>], out: &mut [[f32; D]]) {
        assert_eq!(sampler.solver(), Solver::Midpoint);
        let n = starts.len();
        let ks: Vec<usize> = starts.iter().map(|s| s.component.unwrap_or(0)).collect();
        let mut x: Vec<[f32; D]> = starts.iter().map(|s| s.x0).collect();
        let mut mid = x.clone();
        let steps = sampler.steps();
        let dt = 1.0 / steps as f32;
        let half = 0.5 * dt;
        for k in 0..steps {
            self.velocity(&x, &ks, k as f32 / steps as f32);
            for ((m, xs), v) in mid.iter_mut().zip(&x).zip(self.v.chunks_exact(D)) {
                for j in 0..D {
                    m[j] = xs[j] + v[j] * half;
                }
            }
            self.velocity(&mid, &ks, (2 * k + 1) as f32 / (2 * steps) as f32);
            for (xs, v) in x.iter_mut().zip(self.v.chunks_exact(D)) {
                for j in 0..D {
                    xs[j] += v[j] * dt;
                }
            }
        }
        let limits = self.model.arch().limits;
        for (q, xs) in out.iter_mut().zip(&x).take(n) {
            *q = *xs;
            limits.finish(q);
        }
    }
}

fn starts<V: armflow_core::VelocityField<D>, const D: usize>(
    model: &V,
    rng: &mut Prng,
    buf: &mut Vec<Start<D>>,
    n: usize,
) {
    buf.clear();
    buf.extend((0..n).map(|_| Sampler::start(model, rng)));
}

/// Largest difference on the circle between two sets of samples.
fn max_deviation<const D: usize>(a: &[[f32; D]], b: &[[f32; D]]) -> f32 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(&p, &q)| armflow_core::angle::wrap(p - q).abs())
        .fold(0.0, f32::max)
}

fn run<const D: usize, const F: usize, const C: usize, const L: usize>(
    c: &mut Criterion,
    name: &str,
    model: &Model<Vec<f32>, D, F, C, 0, L>,
) {
    let dynamic: DynModel<Vec<f32>, D> =
        DynModel::new(*model.arch(), model.params().to_vec()).expect("the same model");
    let sampler = Sampler::for_model(model.arch()).expect("sampler");
    let macs = model.arch().macs_per_eval() * sampler.nfe() as usize;
    // The GEMM paths' largest deviation from the single-sample path, on 4,096 samples.
    let check = 4096;
    let mut single = vec![[0.0f32; D]; check];
    sampler
        .sample_into(model, &mut Prng::seed_from_u64(3), &[], &mut single)
        .unwrap();
    let mut buf = Vec::new();
    starts(model, &mut Prng::seed_from_u64(3), &mut buf, check);
    let mut fused = vec![[0.0f32; D]; check];
    Batch::new(model, &sampler, &buf, &[])
        .integrate_with(Isa::detect(), Arithmetic::Fused, &mut fused)
        .unwrap();
    let dev_fused = max_deviation(&fused, &single);
    let mut out = vec![[0.0f32; D]; check];
    GemmPath::new(model, check).integrate(&sampler, &buf, &mut out);
    let dev_gemm = max_deviation(&out, &single);
    println!(
        "armflow-bench {{\"model\":\"{name}\",\"macs_per_sample\":{macs},\"nfe\":{},\"isa\":\"{}\",\
         \"max_dev_fused\":{:e},\"max_dev_matrixmultiply\":{:e}}}",
        sampler.nfe(),
        Isa::detect().name(),
        dev_fused,
        dev_gemm
    );

    let group = format!("host batch {name}");
    models::time_batches(c, group, &sampler, model, |g, n, out| {
        g.bench_with_input(BenchmarkId::new("core baseline", n), &n, |b, _| {
            let mut rng = Prng::seed_from_u64(2);
            b.iter(|| {
                sampler
                    .sample_batch(model, &mut rng, &[], out, Lanes::<8>)
                    .unwrap()
            })
        });
        for isa in Isa::available().into_iter().filter(|&i| i != Isa::Baseline) {
            for (aname, arith) in [("exact", Arithmetic::Exact), ("fused", Arithmetic::Fused)] {
                let id = BenchmarkId::new(format!("dispatch {} {aname}", isa.name()), n);
                g.bench_with_input(id, &n, |b, _| {
                    let mut rng = Prng::seed_from_u64(2);
                    let mut buf = Vec::with_capacity(n);
                    b.iter(|| {
                        starts(model, &mut rng, &mut buf, n);
                        let batch = Batch::new(model, &sampler, &buf, &[]);
                        batch.integrate_with(isa, arith, out).unwrap()
                    })
                });
            }
        }
        g.bench_with_input(BenchmarkId::new("run-time single", n), &n, |b, _| {
            let mut rng = Prng::seed_from_u64(2);
            b.iter(|| sampler.sample_into(&dynamic, &mut rng, &[], out).unwrap())
        });
        for isa in Isa::available().into_iter().filter(|&i| i != Isa::Baseline) {
            let id = BenchmarkId::new(format!("run-time dispatch {} exact", isa.name()), n);
            g.bench_with_input(id, &n, |b, _| {
                let mut rng = Prng::seed_from_u64(2);
                let mut buf = Vec::with_capacity(n);
                b.iter(|| {
                    starts(&dynamic, &mut rng, &mut buf, n);
                    let batch = Batch::new(&dynamic, &sampler, &buf, &[]);
                    batch.integrate_with(isa, Arithmetic::Exact, out).unwrap()
                })
            });
        }
        g.bench_with_input(BenchmarkId::new("matrixmultiply", n), &n, |b, _| {
            let mut rng = Prng::seed_from_u64(2);
            let mut buf = Vec::with_capacity(n);
            let mut path = GemmPath::new(model, n);
            b.iter(|| {
                starts(model, &mut rng, &mut buf, n);
                path.integrate(&sampler, &buf, out)
            })
        });
    });
}

models::main_on_both_models!(run);
