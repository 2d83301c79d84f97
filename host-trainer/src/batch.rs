//! Batched sampling on the host: the core's block integrator ([`Sampler::integrate_batch`]),
//! compiled for the widest vector instructions this CPU has and chosen at run time.
//!
//! The core's batch code is portable Rust whose inner loops run across a block's lanes; built
//! for baseline x86-64 it can only use SSE2. Here it is inlined into functions compiled for
//! AVX-512 (16 lanes a register) or AVX2 (8), through `pulp`'s safe run-time dispatch, and the
//! compiler vectorises it for those. The arithmetic is the same, separate multiplies and adds in
//! the single-sample path's order, so every path gives the core's `Sampler::sample` bits on
//! every CPU (the tests check it against the single-sample path for each one this CPU has).

use armflow_core::model::Lanes;
use armflow_core::{InferenceError, Model, Sampler, Start};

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

/// Integrates `starts` into `out` with the core's block integrator on the best instruction set
/// of this CPU: bit for bit what [`Sampler::integrate_start`] gives for each start.
pub fn integrate<const D: usize, const F: usize, const C: usize, const E: usize, const L: usize>(
    model: &Model<Vec<f32>, D, F, C, E, L>,
    sampler: &Sampler,
    starts: &[Start<D>],
    out: &mut [[f32; D]],
) -> Result<(), InferenceError> {
    integrate_with(Isa::detect(), model, sampler, starts, out)
}

/// As [`integrate`], on instruction set `isa`; one this CPU lacks falls back to the baseline.
pub fn integrate_with<
    const D: usize,
    const F: usize,
    const C: usize,
    const E: usize,
    const L: usize,
>(
    isa: Isa,
    model: &Model<Vec<f32>, D, F, C, E, L>,
    sampler: &Sampler,
    starts: &[Start<D>],
    out: &mut [[f32; D]],
) -> Result<(), InferenceError> {
    #[cfg(target_arch = "x86_64")]
    match isa {
        Isa::Avx512 => {
            if let Some(simd) = pulp::x86::V4::try_new() {
                return pulp::Simd::vectorize(
                    simd,
                    Job::<_, D, F, C, E, L, 16> {
                        model,
                        sampler,
                        starts,
                        out,
                    },
                );
            }
        }
        Isa::Avx2 => {
            if let Some(simd) = pulp::x86::V3::try_new() {
                return pulp::Simd::vectorize(
                    simd,
                    Job::<_, D, F, C, E, L, 8> {
                        model,
                        sampler,
                        starts,
                        out,
                    },
                );
            }
        }
        Isa::Baseline => {}
    }
    sampler.integrate_batch(model, starts, &[], out, Lanes::<8>)
}

/// One call of the block integrator, for `pulp` to run inside a function compiled for an
/// instruction set: everything it calls is `#[inline(always)]`, so all of it is compiled for
/// that set (a closure would be compiled once, for the baseline, and called from there).
struct Job<
    'a,
    S,
    const D: usize,
    const F: usize,
    const C: usize,
    const E: usize,
    const L: usize,
    const N: usize,
> {
    model: &'a Model<S, D, F, C, E, L>,
    sampler: &'a Sampler,
    starts: &'a [Start<D>],
    out: &'a mut [[f32; D]],
}

impl<
    S: AsRef<[f32]>,
    const D: usize,
    const F: usize,
    const C: usize,
    const E: usize,
    const L: usize,
    const N: usize,
> pulp::WithSimd for Job<'_, S, D, F, C, E, L, N>
{
    type Output = Result<(), InferenceError>;

    #[inline(always)]
    fn with_simd<Simd: pulp::Simd>(self, _simd: Simd) -> Self::Output {
        self.sampler
            .integrate_batch(self.model, self.starts, &[], self.out, Lanes::<N>)
    }
}
