//! Batched sampling on the host ([`Batch`]): the core's block integrator ([`Sampler::integrate_batch`]),
//! compiled for the widest vector instructions this CPU has and chosen at run time.
//!
//! The core's batch code is portable Rust whose inner loops run across a block's lanes; built
//! for baseline x86-64 it can only use SSE2. Here it is inlined into functions compiled for
//! AVX-512 (16 lanes a register) or AVX2 (8), through `pulp`'s safe run-time dispatch, and the
//! compiler vectorises it for those. The arithmetic is the same, separate multiplies and adds in
//! the single-sample path's order, so every path gives the core's `Sampler::sample` bits on
//! every CPU (the tests check it against the single-sample path for each one this CPU has).

use armflow_core::model::Shape;
use armflow_core::model::{Accumulate, Exact, Lanes};
use armflow_core::{InferenceError, ModelInner, Sampler, Start};

/// The instruction set a batch runs with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// AVX-512F (and the rest of x86-64-v4): blocks of 16 samples.
    Avx512,
    /// AVX2 and FMA (x86-64-v3): blocks of 8 samples.
    Avx2,
    /// The build's baseline (SSE2 on x86-64): blocks of 8 samples.
    Baseline,
}

impl Isa {
    /// The best this CPU runs.
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if pulp::x86::V4::try_new().is_some() {
                return Self::Avx512;
            }
            if pulp::x86::V3::try_new().is_some() {
                return Self::Avx2;
            }
        }
        Self::Baseline
    }

    /// Every instruction set this CPU runs, best first (for tests and benchmarks).
    pub fn available() -> Vec<Self> {
        let mut v = Vec::new();
        let best = Self::detect();
        if best == Self::Avx512 {
            v.push(Self::Avx512);
        }
        if matches!(best, Self::Avx512 | Self::Avx2) {
            v.push(Self::Avx2);
        }
        v.push(Self::Baseline);
        v
    }

    /// A lower-case name: `avx512`, `avx2`, `baseline`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Avx512 => "avx512",
            Self::Avx2 => "avx2",
            Self::Baseline => "baseline",
        }
    }
}

/// How a batch multiplies and accumulates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arithmetic {
    /// A rounded product, then a rounded sum, in the single-sample path's order: its bits.
    Exact,
    /// One fused multiply-add per product (one rounding), in the same order: fewer operations;
    /// the results differ from the single-sample path by rounding (within
    /// [`FUSED_TOLERANCE`] on the shipped models). The same on every CPU (a fused multiply-add
    /// is correctly rounded everywhere), but slow without FMA hardware.
    Fused,
}

/// The largest difference between [`Arithmetic::Fused`] and the single-sample path the tests
/// accept, per joint: on the circle for a periodic joint (radians), relative to `max(1, |q|)`
/// for a limited one.
pub const FUSED_TOLERANCE: f32 = 1e-5;

/// A fused multiply-add, `w x + acc` with one rounding (`f32::mul_add`: one instruction where
/// the code is compiled for FMA).
#[derive(Clone, Copy, Debug, Default)]
pub struct Fused;

impl Accumulate for Fused {
    #[inline(always)]
    fn mul_add(self, acc: f32, w: f32, x: f32) -> f32 {
        w.mul_add(x, acc)
    }
}

/// What one call of the block integrator integrates: `starts` of `model` with `sampler` and
/// the caller's conditioning inputs `cond`.
///
/// ```
/// use armflow_core::rng::{Prng, SeedableRng};
/// use armflow_core::{DynModel, Sampler, Start, format};
/// use armflow_trainer::batch::Batch;
/// let bytes = include_bytes!("../../weights/two-link.postcard");
/// let arch = format::read_header(bytes)?.arch;
/// let model: DynModel<_, 2> = format::decode(bytes, vec![0.0; arch.param_count()])?;
/// let sampler = Sampler::for_model(model.arch())?;
/// let mut rng = Prng::seed_from_u64(1);
/// let starts: Vec<Start<2>> = (0..20).map(|_| Sampler::start(&model, &mut rng)).collect();
/// let mut out = vec![[0.0f32; 2]; 20];
/// Batch::new(&model, &sampler, &starts, &[]).integrate(&mut out)?;
/// let one = sampler.integrate_start(&model, &starts[7], &[], |_, _| {})?;
/// assert_eq!(out[7], one);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct Batch<'a, S, Z: Shape, const D: usize> {
    model: &'a ModelInner<S, D, Z>,
    sampler: &'a Sampler,
    starts: &'a [Start<D>],
    cond: &'a [f32],
}

impl<S, Z: Shape, const D: usize> Clone for Batch<'_, S, Z, D> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S, Z: Shape, const D: usize> Copy for Batch<'_, S, Z, D> {}

impl<'a, S: AsRef<[f32]>, Z: Shape, const D: usize> Batch<'a, S, Z, D> {
    /// The batch of `starts` of `model` with `sampler` and the conditioning inputs `cond`.
    pub fn new(
        model: &'a ModelInner<S, D, Z>,
        sampler: &'a Sampler,
        starts: &'a [Start<D>],
        cond: &'a [f32],
    ) -> Self {
        Self {
            model,
            sampler,
            starts,
            cond,
        }
    }

    /// Integrates the starts into `out` (one configuration per start, up to the shorter of the
    /// two) on the best instruction set of this CPU: bit for bit what
    /// [`Sampler::integrate_start`] gives for each start.
    pub fn integrate(&self, out: &mut [[f32; D]]) -> Result<(), InferenceError> {
        // Straight to the exact kernels: going through `integrate_with` would compile the
        // fused ones too, though only benchmarks and tests ask for them.
        self.dispatch(Isa::detect(), Exact, out)
    }

    /// As [`integrate`](Self::integrate), on instruction set `isa` (one this CPU lacks falls
    /// back to the baseline) with `arithmetic`.
    pub fn integrate_with(
        &self,
        isa: Isa,
        arithmetic: Arithmetic,
        out: &mut [[f32; D]],
    ) -> Result<(), InferenceError> {
        match arithmetic {
            Arithmetic::Exact => self.dispatch(isa, Exact, out),
            Arithmetic::Fused => self.dispatch(isa, Fused, out),
        }
    }

    fn dispatch<A: Baseline>(
        &self,
        isa: Isa,
        m: A,
        out: &mut [[f32; D]],
    ) -> Result<(), InferenceError> {
        let job = Job::<_, A, Z, D, 8> {
            m,
            batch: *self,
            out,
        };
        #[cfg(target_arch = "x86_64")]
        match isa {
            Isa::Avx512 => {
                if let Some(simd) = pulp::x86::V4::try_new() {
                    return pulp::Simd::vectorize(simd, job.lanes::<16>());
                }
            }
            Isa::Avx2 => {
                if let Some(simd) = pulp::x86::V3::try_new() {
                    return pulp::Simd::vectorize(simd, job);
                }
            }
            Isa::Baseline => {}
        }
        A::baseline(job)
    }
}

/// What a batch runs on the build's baseline instruction set, per arithmetic.
///
/// On x86-64 the exact arithmetic integrates one sample at a time there (the same bits): only a
/// CPU without AVX2 (from before 2013) takes that path, and a baseline copy of the block
/// integrator for every joint count cost this crate's release build about a tenth (41 and
/// 44 s against 37 and 41 s without it, alternated, `CARGO_INCREMENTAL=0`). Fused arithmetic,
/// which only tests and benchmarks ask for, keeps its block integrator, so its bits stay the
/// same on every instruction set. On other targets (an aarch64 host, whose baseline has NEON)
/// every arithmetic runs the block integrator.
trait Baseline: Accumulate {
    /// Runs `job` on the baseline instruction set.
    fn baseline<S: AsRef<[f32]>, Z: Shape, const D: usize>(
        job: Job<'_, S, Self, Z, D, 8>,
    ) -> Result<(), InferenceError>;
}

impl Baseline for Exact {
    #[cfg(target_arch = "x86_64")]
    fn baseline<S: AsRef<[f32]>, Z: Shape, const D: usize>(
        job: Job<'_, S, Self, Z, D, 8>,
    ) -> Result<(), InferenceError> {
        let Batch {
            model,
            sampler,
            starts,
            cond,
        } = job.batch;
        for (q, start) in job.out.iter_mut().zip(starts) {
            *q = sampler.integrate_start(model, start, cond, |_, _| {})?;
        }
        Ok(())
    }

    #[cfg(not(target_arch = "x86_64"))]
    fn baseline<S: AsRef<[f32]>, Z: Shape, const D: usize>(
        job: Job<'_, S, Self, Z, D, 8>,
    ) -> Result<(), InferenceError> {
        job.run()
    }
}

impl Baseline for Fused {
    fn baseline<S: AsRef<[f32]>, Z: Shape, const D: usize>(
        job: Job<'_, S, Self, Z, D, 8>,
    ) -> Result<(), InferenceError> {
        job.run()
    }
}

/// One call of the block integrator, for `pulp` to run inside a function compiled for an
/// instruction set: everything it calls is `#[inline(always)]`, so all of it is compiled for
/// that set (a closure would be compiled once, for the baseline, and called from there).
struct Job<'a, S, A, Z: Shape, const D: usize, const N: usize> {
    m: A,
    batch: Batch<'a, S, Z, D>,
    out: &'a mut [[f32; D]],
}

impl<'a, S: AsRef<[f32]>, A: Accumulate, Z: Shape, const D: usize, const N: usize>
    Job<'a, S, A, Z, D, N>
{
    /// The same job on `M` lanes.
    #[inline(always)]
    fn lanes<const M: usize>(self) -> Job<'a, S, A, Z, D, M> {
        Job {
            m: self.m,
            batch: self.batch,
            out: self.out,
        }
    }

    /// Runs the block integrator on `N` lanes, compiled for the instruction set of the caller.
    #[inline(always)]
    fn run(self) -> Result<(), InferenceError> {
        let Batch {
            model,
            sampler,
            starts,
            cond,
        } = self.batch;
        sampler.integrate_batch_with(model, starts, cond, self.out, Lanes::<N>, self.m)
    }
}

impl<S: AsRef<[f32]>, A: Accumulate, Z: Shape, const D: usize, const N: usize> pulp::WithSimd
    for Job<'_, S, A, Z, D, N>
{
    type Output = Result<(), InferenceError>;

    #[inline(always)]
    fn with_simd<Simd: pulp::Simd>(self, _simd: Simd) -> Self::Output {
        self.run()
    }
}
