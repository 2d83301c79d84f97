//! Drawing configurations: noise, a fixed-step integration of the learned field, wrapping.

use crate::arch::{Arch, MAX_COND};
use crate::error::InferenceError;
use crate::model::{Accumulate, Exact, Lanes, ModelInner, Shape, Storage, VelocityField};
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

    /// Integrates from `x0` at t = 0 to t = 1 and maps the result to a configuration with the
    /// field's [`limits`](VelocityField::limits): periodic joints wrapped into [-pi, pi), limited
    /// ones through `tanh` into their interval. `cond` is the
    /// network's whole conditioning input, a component's code included (see
    /// [`integrate_start`](Self::integrate_start) for the sampler's own assembly of it).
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
                Solver::Euler | Solver::LinspaceEuler => x += k1 * dt,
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
        field.limits().finish(&mut q);
        Ok(q)
    }

    /// Draws where one sample starts: for a field with a component table, a component `k`
    /// (one uniform from `rng`) and then `mu_k + sigma_k z`; otherwise `D` standard normals
    /// `z`, exactly as [`noise`](Self::noise) draws them.
    pub fn start<V, R, const D: usize>(field: &V, rng: &mut R) -> Start<D>
    where
        V: VelocityField<D> + ?Sized,
        R: Rng + ?Sized,
    {
        match field.components() {
            Some(table) => {
                let k = table.draw(rng);
                Start {
                    x0: table.start(k, rng),
                    component: Some(k),
                }
            }
            None => Start {
                x0: Self::noise(rng),
                component: None,
            },
        }
    }

    /// Integrates from a [`Start`]: the component's one-hot code (if any) goes in front of the
    /// caller's conditioning inputs `cond`, built on the stack.
    pub fn integrate_start<V: VelocityField<D> + ?Sized, const D: usize>(
        &self,
        field: &V,
        start: &Start<D>,
        cond: &[f32],
        observe: impl FnMut(f32, &[f32; D]),
    ) -> Result<[f32; D], InferenceError> {
        let Some(k) = start.component else {
            return self.integrate_observed(field, start.x0, cond, observe);
        };
        let table_len = field.components().map_or(0, |t| t.len());
        let width = table_len + cond.len();
        let mut full = [0.0f32; MAX_COND as usize];
        let Some(slots) = full.get_mut(..width) else {
            return Err(InferenceError::CondLength {
                expected: MAX_COND as usize,
                found: width,
            });
        };
        let (code, rest) = slots.split_at_mut(table_len);
        if let Some(one) = code.get_mut(k) {
            *one = 1.0;
        }
        rest.copy_from_slice(cond);
        self.integrate_observed(field, start.x0, &full[..width], observe)
    }

    /// Draws one configuration: a [`start`](Self::start) from `rng`, then the integration.
    /// `cond` holds the caller's conditioning inputs only (none for the shipped models); a
    /// component's code is added by the sampler.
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
        let start = Self::start(field, rng);
        self.integrate_start(field, &start, cond, |_, _| {})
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

/// Batches: the network evaluated on blocks of samples ([`Model::velocity_lanes`](crate::ModelInner::velocity_lanes)), giving the
/// single-sample path's configurations bit for bit.
impl Sampler {
    /// As [`sample_into`](Self::sample_into), with the same generator draws and the same
    /// configurations bit for bit, but each block of `N` samples integrated together: the starts
    /// of a block are drawn first, in sample order (integration draws nothing, so the generator
    /// sees exactly the draws of repeated [`sample`](Self::sample) calls), then the block is
    /// integrated with every weight row read once per step for all its lanes. No heap; the
    /// stack holds a few `[[f32; N]; C]` blocks.
    ///
    /// Stops at the first block with an error (the generator has then drawn that whole block's
    /// starts, and `out` from that block on is unspecified).
    ///
    /// # Example
    /// ```
    /// # use armflow_core::{Activation, Arch, Features, Model, Solver, TimeConditioning, Limits};
    /// use armflow_core::{model::Lanes, rng::{Prng, SeedableRng}, Sampler};
    /// # let arch = Arch { joints: 2, cond: 0, components: 0, features: Features::Periodic,
    /// #     channels: 8, blocks: 1, activation: Activation::Relu, residual: false,
    /// #     time: TimeConditioning::Embedding { dim: 4, scale: 10_000.0 },
    /// #     solver: Solver::Midpoint, steps: 4, limits: Limits::NONE, goal: None };
    /// # let params: Vec<f32> = (0..170).map(|i| (i as f32 * 0.37).sin() * 0.3).collect();
    /// let model: Model<_, 2, 4, 8, 4, 1> = Model::new(arch, params)?;
    /// let sampler = Sampler::for_model(model.arch())?;
    /// let (mut one, mut many) = ([[0.0f32; 2]; 20], [[0.0f32; 2]; 20]);
    /// sampler.sample_into(&model, &mut Prng::seed_from_u64(5), &[], &mut one)?;
    /// sampler.sample_batch(&model, &mut Prng::seed_from_u64(5), &[], &mut many, Lanes::DEFAULT)?;
    /// assert_eq!(one, many);
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    #[inline(always)]
    pub fn sample_batch<S, R, Z: Shape, const D: usize, const N: usize>(
        &self,
        model: &ModelInner<S, D, Z>,
        rng: &mut R,
        cond: &[f32],
        out: &mut [[f32; D]],
        lanes: Lanes<N>,
    ) -> Result<(), InferenceError>
    where
        S: AsRef<[f32]>,
        R: Rng + ?Sized,
    {
        for chunk in out.chunks_mut(N.max(1)) {
            let mut starts = [Start {
                x0: [0.0; D],
                component: None,
            }; N];
            for st in starts.iter_mut().take(chunk.len()) {
                *st = Self::start(model, rng);
            }
            self.integrate_batch(model, &starts[..chunk.len()], cond, chunk, lanes)?;
        }
        Ok(())
    }

    /// Integrates `starts` into `out` (one configuration per start, up to the shorter of the
    /// two), blocks of `N` at a time: bit for bit what
    /// [`integrate_start`](Self::integrate_start) gives for each start. For callers that draw the
    /// starts themselves, e.g. to integrate them on several threads.
    ///
    /// Stops at the first block with an error (`out` from that block on is unspecified).
    #[inline(always)]
    pub fn integrate_batch<S, Z: Shape, const D: usize, const N: usize>(
        &self,
        model: &ModelInner<S, D, Z>,
        starts: &[Start<D>],
        cond: &[f32],
        out: &mut [[f32; D]],
        lanes: Lanes<N>,
    ) -> Result<(), InferenceError>
    where
        S: AsRef<[f32]>,
    {
        self.integrate_batch_with(model, starts, cond, out, lanes, Exact)
    }

    /// As [`integrate_batch`](Self::integrate_batch), multiplying and accumulating with `m`:
    /// with [`Exact`] this is `integrate_batch`; with another [`Accumulate`] (a fused
    /// multiply-add on a host) the same operations in the same order, rounded its way. Blocks a
    /// quarter full or less, and blocks mixing starts with and without a component, are
    /// integrated one by one with the single-sample path whatever `m` is.
    #[inline(always)]
    pub fn integrate_batch_with<S, A: Accumulate, Z: Shape, const D: usize, const N: usize>(
        &self,
        model: &ModelInner<S, D, Z>,
        starts: &[Start<D>],
        cond: &[f32],
        out: &mut [[f32; D]],
        _lanes: Lanes<N>,
        m: A,
    ) -> Result<(), InferenceError>
    where
        S: AsRef<[f32]>,
    {
        // One storage for every block: a run-time shape's buffers are large, and building
        // them for each evaluation cost more than the arithmetic on a small model.
        let mut storage = (Z::Scratch::<[f32; N]>::empty(), Z::Lanes::<N>::empty());
        for (block, dst) in starts.chunks(N.max(1)).zip(out.chunks_mut(N.max(1))) {
            self.integrate_block::<S, A, Z, D, N>(m, model, block, cond, dst, &mut storage)?;
        }
        Ok(())
    }

    /// One block of at most `N` starts; lanes past the end repeat the first start (their results
    /// are dropped, and they fail only when it does).
    #[inline(always)]
    fn integrate_block<S, A: Accumulate, Z: Shape, const D: usize, const N: usize>(
        &self,
        m: A,
        model: &ModelInner<S, D, Z>,
        block: &[Start<D>],
        cond: &[f32],
        dst: &mut [[f32; D]],
        (storage, lanes): &mut (Z::Scratch<[f32; N]>, Z::Lanes<N>),
    ) -> Result<(), InferenceError>
    where
        S: AsRef<[f32]>,
    {
        let Some(first) = block.first() else {
            return Ok(());
        };
        let mixed = block
            .iter()
            .any(|s| s.component.is_some() != first.component.is_some());
        // A block a quarter full or less costs more than its samples one by one (the same bits);
        // lanes with and without a component see inputs of different widths.
        if mixed || block.len() * 4 <= N {
            for (q, start) in dst.iter_mut().zip(block) {
                *q = self.integrate_start(model, start, cond, |_, _| {})?;
            }
            return Ok(());
        }
        let lane = |s: usize| block.get(s).unwrap_or(first);
        let mut x: [[f32; N]; D] =
            core::array::from_fn(|j| core::array::from_fn(|s| lane(s).x0[j]));
        let ks: [usize; N] = core::array::from_fn(|s| lane(s).component.unwrap_or(0));
        let code = first.component.map(|_| &ks);
        let columns = model.code_columns(code, lanes);
        let k_max = self.steps;
        let dt = 1.0 / k_max as f32;
        let half = 0.5 * dt;
        // One call site of the (inlined) velocity for every stage of every solver: each site is
        // a whole copy of the network across the lanes, so a site per solver arm tripled the
        // code to compile for no difference in what runs.
        let stages = match self.solver {
            Solver::Euler | Solver::LinspaceEuler => 1,
            Solver::Midpoint | Solver::Heun => 2,
        };
        // A two-stage solver's second point and first slope, written at its first stage: one
        // pair of blocks for the whole integration, and none copied for Euler.
        let mut point = [[0.0f32; N]; D];
        let mut k1 = [[0.0f32; N]; D];
        for k in 0..k_max {
            let mut t = self.solver.time(k, k_max);
            for stage in 0..stages {
                let at = if stage == 0 { &x } else { &point };
                let v = model.velocity_coded(m, at, (code, columns), cond, t, storage)?;
                match (self.solver, stage) {
                    (Solver::Euler | Solver::LinspaceEuler, _) => axpy(&mut x, &v, dt),
                    (Solver::Midpoint, 0) => {
                        point = x;
                        axpy(&mut point, &v, half);
                        t = half_grid(k, k_max);
                    }
                    (Solver::Heun, 0) => {
                        point = x;
                        axpy(&mut point, &v, dt);
                        t = grid(k + 1, k_max);
                        k1 = v;
                    }
                    (Solver::Midpoint, _) => axpy(&mut x, &v, dt),
                    (Solver::Heun, _) => {
                        let mut k2 = v;
                        for (b, a) in k2.iter_mut().zip(&k1) {
                            for (v, &u) in b.iter_mut().zip(a) {
                                *v += u; // k1 + k2: addition commutes exactly
                            }
                        }
                        axpy(&mut x, &k2, half);
                    }
                }
            }
        }
        if x.iter().flatten().any(|a| !a.is_finite()) {
            return Err(InferenceError::NonFinite);
        }
        let limits = model.limits();
        for (s, q) in dst.iter_mut().enumerate().take(N) {
            *q = core::array::from_fn(|j| x[j][s]);
            limits.finish(q);
        }
        Ok(())
    }
}

/// `x += v * a` on every lane (the single-sample path's `x += v * a`).
#[inline(always)]
fn axpy<const D: usize, const N: usize>(x: &mut [[f32; N]; D], v: &[[f32; N]; D], a: f32) {
    for (xj, vj) in x.iter_mut().zip(v) {
        for (p, &q) in xj.iter_mut().zip(vj) {
            *p += q * a;
        }
    }
}

/// Where one sample starts: the point at t = 0 and the mixture component it was drawn from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Start<const D: usize> {
    /// The starting point.
    pub x0: [f32; D],
    /// The component drawn, `None` for a field without a component table.
    pub component: Option<usize>,
}
