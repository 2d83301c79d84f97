//! Drawing configurations: noise, a fixed-step integration of the learned field, wrapping.

use crate::arch::Arch;
use crate::error::InferenceError;
use crate::model::VelocityField;
use crate::solver::{Solver, grid, half_grid};
use nalgebra::SVector;
use rand_core::Rng;

/// A solver and a step count: everything needed to turn noise into a configuration.
///
/// One sample costs [`Sampler::nfe`] network evaluations (`steps` for Euler, `2 * steps` for
/// midpoint and Heun) and no heap. The same field, noise generator state, solver and step count
/// give the same bits on every run and every target.
///
/// # Example
/// ```
/// use armflow_core::{rng::{Prng, SeedableRng}, InferenceError, Sampler, Solver, VelocityField};
/// use nalgebra::SVector;
/// struct Toward(SVector<f32, 2>);
/// impl VelocityField<2> for Toward {
///     fn velocity(&self, x: &SVector<f32, 2>, _: &[f32], t: f32)
///         -> Result<SVector<f32, 2>, InferenceError> { Ok((self.0 - x) / (1.0 - t).max(1e-3)) }
/// }
/// let s = Sampler::new(Solver::Euler, 8)?;
/// assert_eq!(s.nfe(), 8);
/// let q: [f32; 2] = s.sample(&Toward([0.5, -0.5].into()), &mut Prng::seed_from_u64(1), &[])?;
/// assert!((q[0] - 0.5).abs() < 1e-4 && (q[1] + 0.5).abs() < 1e-4);
/// # Ok::<(), InferenceError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sampler {
    solver: Solver,
    steps: u32,
}

impl Sampler {
    /// A sampler of `steps` steps (at least one) of `solver`.
    pub const fn new(solver: Solver, steps: u32) -> Result<Self, InferenceError> {
        if steps == 0 {
            return Err(InferenceError::ZeroSteps);
        }
        Ok(Self { solver, steps })
    }

    /// The solver and step count a model's header names as its defaults.
    pub const fn for_model(arch: &Arch) -> Result<Self, InferenceError> {
        Self::new(arch.solver, arch.steps)
    }

    /// The solver.
    pub const fn solver(&self) -> Solver {
        self.solver
    }

    /// The number of steps.
    pub const fn steps(&self) -> u32 {
        self.steps
    }

    /// Network evaluations per sample.
    pub const fn nfe(&self) -> u32 {
        self.solver.nfe(self.steps)
    }

    /// Draws the starting noise for one sample: `D` standard normals.
    pub fn noise<R: Rng + ?Sized, const D: usize>(rng: &mut R) -> [f32; D] {
        let mut x = [0.0; D];
        crate::rng::fill_normal(rng, &mut x);
        x
    }

    /// Integrates from `x0` at t = 0 to t = 1 and wraps the result into [-pi, pi).
    pub fn integrate<V: VelocityField<D> + ?Sized, const D: usize>(
        &self,
        field: &V,
        x0: [f32; D],
        cond: &[f32],
    ) -> Result<[f32; D], InferenceError> {
        self.integrate_observed(field, x0, cond, |_, _| {})
    }

    /// As [`integrate`](Self::integrate), calling `observe(t, x)` with the unwrapped state at the
    /// start of every step and once more at t = 1 (for drawing transport snapshots).
    pub fn integrate_observed<V: VelocityField<D> + ?Sized, const D: usize>(
        &self,
        field: &V,
        x0: [f32; D],
        cond: &[f32],
        mut observe: impl FnMut(f32, &[f32; D]),
    ) -> Result<[f32; D], InferenceError> {
        let k_max = self.steps;
        let dt = 1.0 / k_max as f32;
        let half = 0.5 * dt;
        let mut x = SVector::<f32, D>::from(x0);
        for k in 0..k_max {
            let t = self.solver.time(k, k_max);
            observe(t, &x.into());
            let k1 = field.velocity(&x, cond, t)?;
            match self.solver {
                Solver::Euler | Solver::SeedEuler => x += k1 * dt,
                Solver::Midpoint => {
                    let mid = x + k1 * half;
                    x += field.velocity(&mid, cond, half_grid(k, k_max))? * dt;
                }
                Solver::Heun => {
                    let end = x + k1 * dt;
                    let k2 = field.velocity(&end, cond, grid(k + 1, k_max))?;
                    x += (k1 + k2) * half;
                }
            }
        }
        observe(1.0, &x.into());
        if x.iter().any(|a| !a.is_finite()) {
            return Err(InferenceError::NonFinite);
        }
        let mut q: [f32; D] = x.into();
        crate::angle::wrap_all(&mut q);
        Ok(q)
    }

    /// Draws one configuration: noise from `rng`, then [`integrate`](Self::integrate).
    pub fn sample<V, R, const D: usize>(
        &self,
        field: &V,
        rng: &mut R,
        cond: &[f32],
    ) -> Result<[f32; D], InferenceError>
    where
        V: VelocityField<D> + ?Sized,
        R: Rng + ?Sized,
    {
        let x0 = Self::noise(rng);
        self.integrate(field, x0, cond)
    }

    /// Fills `out` with configurations, in the order repeated [`sample`](Self::sample) calls
    /// would give them; stops at the first error.
    pub fn sample_into<V, R, const D: usize>(
        &self,
        field: &V,
        rng: &mut R,
        cond: &[f32],
        out: &mut [[f32; D]],
    ) -> Result<(), InferenceError>
    where
        V: VelocityField<D> + ?Sized,
        R: Rng + ?Sized,
    {
        for q in out {
            *q = self.sample(field, rng, cond)?;
        }
        Ok(())
    }
}
