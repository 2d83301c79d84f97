//! The velocity field v(x, t): an MLP with fixed-size weights.

use crate::arch::{Activation, Arch, TENSOR_SLOTS, Tensor, TimeConditioning};
use crate::error::{DecodeError, InferenceError};
use crate::mixture::Components;
use crate::solver::Solver;
use nalgebra::{SMatrixView, SVector, SVectorView};

mod batch;
pub use batch::{Accumulate, Exact, LANES, Lanes};

/// Anything that gives a velocity for a configuration, conditioning inputs and a time: the
/// sampler's view of a model.
///
/// # Example
/// ```
/// use armflow_core::{InferenceError, VelocityField};
/// use nalgebra::SVector;
/// /// Moves every angle towards zero.
/// struct Shrink;
/// impl VelocityField<2> for Shrink {
///     fn velocity(&self, x: &SVector<f32, 2>, _c: &[f32], _t: f32)
///         -> Result<SVector<f32, 2>, InferenceError> { Ok(-x) }
/// }
/// let v = Shrink.velocity(&SVector::from([1.0, -2.0]), &[], 0.5)?;
/// assert_eq!(v, SVector::from([-1.0, 2.0]));
/// # Ok::<(), InferenceError>(())
/// ```
pub trait VelocityField<const D: usize> {
    /// The velocity at configuration `x`, conditioning `cond` and time `t`.
    fn velocity(
        &self,
        x: &SVector<f32, D>,
        cond: &[f32],
        t: f32,
    ) -> Result<SVector<f32, D>, InferenceError>;

    /// The mixture the sampler starts from, when the field has one: the sampler then draws a
    /// component, starts from its shifted noise and passes its one-hot code in front of the
    /// caller's conditioning inputs. `None` (the default) means one standard Gaussian.
    fn components(&self) -> Option<Components<'_>> {
        None
    }

    /// Which joints are limited: the sampler maps the end state through
    /// [`Limits::finish`](crate::limits::Limits::finish). [`Limits::NONE`](crate::limits::Limits::NONE)
    /// (the default) wraps every joint into [-pi, pi).
    fn limits(&self) -> crate::limits::Limits {
        crate::limits::Limits::NONE
    }
}

/// A flow-matching velocity field with shapes fixed at compile time and weights in `S`.
///
/// - `D`: joints (input angles and output velocity),
/// - `F`: input-projection width (`D` raw or `2D` periodic features, plus conditioning inputs),
/// - `C`: channels, `E`: time-embedding width (0 with a time table), `L`: hidden blocks.
///
/// `S` is any `f32` storage of exactly [`Arch::param_count`] values in the tensor order of
/// [`Arch::tensors`]: a `[f32; P]` array, a `&mut [f32]` or `&[f32]` into static memory, or a
/// `Vec<f32>` on a host. Each layer is read through a nalgebra fixed-size view of that storage,
/// so the network's shapes are checked by the type system and the storage can live anywhere.
/// Building one checks the shapes, the storage length and that every weight is finite.
///
/// # Example
/// ```
/// use armflow_core::{Activation, Arch, Features, Model, Solver, TimeConditioning, VelocityField};
/// let arch = Arch {
///     joints: 2, cond: 0, components: 0, features: Features::Periodic, channels: 8, blocks: 1,
///     activation: Activation::Relu, residual: false,
///     time: TimeConditioning::Embedding { dim: 4, scale: 10_000.0 },
///     solver: Solver::Euler, steps: 4, limits: armflow_core::Limits::NONE,
/// };
/// let params = [0.01f32; 170];
/// assert_eq!(arch.param_count(), params.len());
/// let model: Model<_, 2, 4, 8, 4, 1> = Model::new(arch, params)?;
/// let v = model.velocity(&[0.5, -0.5].into(), &[], 0.25).unwrap();
/// assert!(v.iter().all(|x| x.is_finite()));
/// # Ok::<(), armflow_core::DecodeError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Model<S, const D: usize, const F: usize, const C: usize, const E: usize, const L: usize>
{
    arch: Arch,
    params: S,
    offsets: [usize; TENSOR_SLOTS],
    freqs: [f32; E],
}

/// Checks that `arch` is well formed and fits the const-generic shape `D, F, C, E, L`.
pub(crate) fn check_shape<
    const D: usize,
    const F: usize,
    const C: usize,
    const E: usize,
    const L: usize,
>(
    arch: &Arch,
) -> Result<(), DecodeError> {
    let fits = |field, expected: usize, found: u32| {
        if expected as u64 == found as u64 {
            Ok(())
        } else {
            Err(DecodeError::ShapeMismatch {
                field,
                expected: expected as u32,
                found,
            })
        }
    };
    fits("joints", D, arch.joints)?;
    fits("input width", F, arch.input_width())?;
    fits("channels", C, arch.channels)?;
    fits("time embedding width", E, arch.time_dim())?;
    fits("blocks", L, arch.blocks)
}

impl<S, const D: usize, const F: usize, const C: usize, const E: usize, const L: usize>
    Model<S, D, F, C, E, L>
where
    S: AsRef<[f32]>,
{
    /// A model from its architecture and parameters, after checking shapes and values.
    pub fn new(arch: Arch, params: S) -> Result<Self, DecodeError> {
        arch.validate()?;
        check_shape::<D, F, C, E, L>(&arch)?;
        arch.check_params(params.as_ref())?;
        let mut offsets = [0; TENSOR_SLOTS];
        let mut at = 0;
        for (role, len) in arch.tensors() {
            offsets[role.slot()] = at;
            at += len;
        }
        // Absent tensors (a file without a component table) start where the last one ended.
        for offset in &mut offsets[arch.tensors().count()..] {
            *offset = at;
        }
        let mut freqs = [0.0; E];
        if let TimeConditioning::Embedding { dim, scale } = arch.time {
            crate::time::frequencies(dim as usize, scale, &mut freqs);
        }
        Ok(Self {
            arch,
            params,
            offsets,
            freqs,
        })
    }

    /// The architecture the weights declare.
    pub const fn arch(&self) -> &Arch {
        &self.arch
    }

    /// The parameters, in [`Arch::tensors`] order.
    pub fn params(&self) -> &[f32] {
        self.params.as_ref()
    }

    /// The time points of a baked time table, or `None` for a model that embeds time itself.
    pub fn table_times(&self) -> Option<&[f32]> {
        match self.arch.time {
            TimeConditioning::Table { points } => {
                self.tensor(Tensor::TableTimes).get(..points as usize)
            }
            TimeConditioning::Embedding { .. } => None,
        }
    }

    /// The component table, when the file has one (checked once, by [`Model::new`]).
    pub fn component_table(&self) -> Option<Components<'_>> {
        let k = self.arch.components as usize;
        if k == 0 {
            return None;
        }
        let d = self.arch.joints as usize;
        let w = self.tensor(Tensor::ComponentWeights).get(..k)?;
        let m = self.tensor(Tensor::ComponentMeans).get(..k * d)?;
        let s = self.tensor(Tensor::ComponentScales).get(..k * d)?;
        Some(Components::checked(d, w, m, s))
    }

    /// Checks that every time `solver` evaluates at over `steps` steps is available, so a
    /// sampler that does not fit a baked table is refused before the first sample rather than
    /// during it. A model that embeds time accepts every grid.
    ///
    /// # Example
    /// ```
    /// # use armflow_core::{Activation, Arch, Features, Model, Solver, TimeConditioning};
    /// # let arch = Arch { joints: 2, cond: 0, components: 0, features: Features::Periodic,
    /// #     channels: 8, blocks: 1, activation: Activation::Relu, residual: false,
    /// #     time: TimeConditioning::Embedding { dim: 4, scale: 10_000.0 },
    /// #     solver: Solver::Euler, steps: 4, limits: armflow_core::Limits::NONE, };
    /// # #[cfg(feature = "alloc")] {
    /// let model: Model<_, 2, 4, 8, 4, 1> = Model::new(arch, vec![0.01f32; 170])?;
    /// let (baked_arch, baked) = model.bake_time_table(Solver::Euler, 4).unwrap();
    /// let baked: Model<_, 2, 4, 8, 0, 1> = Model::new(baked_arch, baked)?;
    /// assert!(baked.check_grid(Solver::Euler, 2).is_ok());
    /// assert!(baked.check_grid(Solver::Euler, 3).is_err());
    /// # }
    /// # Ok::<(), armflow_core::DecodeError>(())
    /// ```
    pub fn check_grid(&self, solver: Solver, steps: u32) -> Result<(), InferenceError> {
        if steps == 0 {
            return Err(InferenceError::ZeroSteps);
        }
        let Some(times) = self.table_times() else {
            return Ok(());
        };
        let mut missing = None;
        solver.for_each_time(steps, |t| {
            if missing.is_none() && !times.iter().any(|s| s.to_bits() == t.to_bits()) {
                missing = Some(t);
            }
        });
        match missing {
            Some(t) => Err(InferenceError::TimeNotInTable {
                t_bits: t.to_bits(),
            }),
            None => Ok(()),
        }
    }

    /// Gives the storage back.
    pub fn into_params(self) -> S {
        self.params
    }

    /// The storage from the start of tensor `role` to the end (a tensor the file lacks is an
    /// empty or foreign tail; callers take the length they need).
    fn tensor(&self, role: Tensor) -> &[f32] {
        self.params
            .as_ref()
            .get(self.offsets[role.slot()]..)
            .unwrap_or(&[])
    }

    /// The time term added to the input projection: `W_t emb(t) + b_t`, or the table's row.
    pub fn time_term(&self, t: f32) -> Result<SVector<f32, C>, InferenceError> {
        match self.arch.time {
            TimeConditioning::Embedding { scale, .. } => {
                let mut e = SVector::<f32, E>::zeros();
                crate::time::embed(t, scale, &self.freqs, e.as_mut_slice());
                Ok(dense::<E, C>(
                    self.tensor(Tensor::TimeWeight),
                    self.tensor(Tensor::TimeBias),
                    &e,
                ))
            }
            TimeConditioning::Table { points } => {
                let times = self
                    .tensor(Tensor::TableTimes)
                    .get(..points as usize)
                    .unwrap_or(&[]);
                let row = times
                    .iter()
                    .position(|s| s.to_bits() == t.to_bits())
                    .ok_or(InferenceError::TimeNotInTable {
                        t_bits: t.to_bits(),
                    })?;
                Ok(
                    SVectorView::<f32, C>::from_slice(&self.tensor(Tensor::TableRows)[row * C..])
                        .into_owned(),
                )
            }
        }
    }
}

#[cfg(feature = "alloc")]
impl<S, const D: usize, const F: usize, const C: usize, const E: usize, const L: usize>
    Model<S, D, F, C, E, L>
where
    S: AsRef<[f32]>,
{
    /// Replaces the time embedding and its projection by a table of the time term at every time
    /// `solver` evaluates over `steps` steps, computed with this model's own arithmetic, so the
    /// baked model (time-embedding width 0) gives bit-identical velocities on that grid and costs
    /// no sines and no projection on a device. The architecture's default solver and steps
    /// become `solver` and `steps`.
    ///
    /// Returns the new architecture and its parameters, ready for [`crate::format::encode`].
    pub fn bake_time_table(
        &self,
        solver: crate::Solver,
        steps: u32,
    ) -> Result<(Arch, alloc::vec::Vec<f32>), InferenceError> {
        use alloc::vec::Vec;
        if steps == 0 {
            return Err(InferenceError::ZeroSteps);
        }
        let mut times: Vec<f32> = Vec::new();
        solver.for_each_time(steps, |t| {
            if !times.iter().any(|s| s.to_bits() == t.to_bits()) {
                times.push(t);
            }
        });
        let mut rows = Vec::with_capacity(times.len() * C);
        for &t in &times {
            rows.extend_from_slice(self.time_term(t)?.as_slice());
        }
        let arch = Arch {
            time: TimeConditioning::Table {
                points: times.len() as u32,
            },
            solver,
            steps,
            ..self.arch
        };
        let p = self.params.as_ref();
        let mut params = Vec::with_capacity(arch.param_count());
        params.extend_from_slice(&p[..self.offsets[Tensor::TimeWeight.slot()]]);
        params.extend_from_slice(&times);
        params.extend_from_slice(&rows);
        params.extend_from_slice(&p[self.offsets[Tensor::BlockWeights.slot()]..]);
        Ok((arch, params))
    }
}

impl<S, const D: usize, const F: usize, const C: usize, const E: usize, const L: usize>
    VelocityField<D> for Model<S, D, F, C, E, L>
where
    S: AsRef<[f32]>,
{
    /// Evaluates the network once: one network evaluation.
    fn velocity(
        &self,
        x: &SVector<f32, D>,
        cond: &[f32],
        t: f32,
    ) -> Result<SVector<f32, D>, InferenceError> {
        let want = self.arch.cond as usize;
        if cond.len() != want {
            return Err(InferenceError::CondLength {
                expected: want,
                found: cond.len(),
            });
        }
        if !t.is_finite() || x.iter().chain(cond).any(|v| !v.is_finite()) {
            return Err(InferenceError::NonFinite);
        }
        let mut h = if cond.is_empty() {
            let mut f = SVector::<f32, F>::zeros();
            self.arch.write_features(x.as_slice(), f.as_mut_slice());
            dense::<F, C>(
                self.tensor(Tensor::InWeight),
                self.tensor(Tensor::InBias),
                &f,
            )
        } else {
            self.conditioned_input(x, cond)
        };
        h += self.time_term(t)?;
        let (weights, biases) = (
            self.tensor(Tensor::BlockWeights),
            self.tensor(Tensor::BlockBiases),
        );
        for l in 0..L {
            let mut z = dense::<C, C>(&weights[l * C * C..], &biases[l * C..], &h);
            activate(self.arch.activation, &mut z);
            if self.arch.residual {
                h += z;
            } else {
                h = z;
            }
        }
        let v = dense::<C, D>(
            self.tensor(Tensor::OutWeight),
            self.tensor(Tensor::OutBias),
            &h,
        );
        if v.iter().all(|a| a.is_finite()) {
            Ok(v)
        } else {
            Err(InferenceError::NonFinite)
        }
    }

    fn components(&self) -> Option<Components<'_>> {
        self.component_table()
    }

    fn limits(&self) -> crate::limits::Limits {
        self.arch.limits
    }
}

impl<S, const D: usize, const F: usize, const C: usize, const E: usize, const L: usize>
    Model<S, D, F, C, E, L>
where
    S: AsRef<[f32]>,
{
    /// The input projection `W_in [features(x), c] + b_in` of a model with conditioning inputs.
    ///
    /// Each output is summed in one fixed order, features first, then the conditioning inputs
    /// that are not exactly zero (so a component's one-hot code costs one multiply-accumulate
    /// per channel, not `K`), then the bias: the same bits on every target.
    fn conditioned_input(&self, x: &SVector<f32, D>, cond: &[f32]) -> SVector<f32, C> {
        let mut feat = [0.0f32; F];
        let width = self.arch.write_features(x.as_slice(), &mut feat);
        let weights = self.tensor(Tensor::InWeight);
        let biases = self.tensor(Tensor::InBias);
        let mut h = SVector::<f32, C>::zeros();
        for ((out, row), &b) in h.iter_mut().zip(weights.chunks_exact(F)).zip(biases) {
            let (wf, wc) = row.split_at_checked(width).unwrap_or((row, &[]));
            let mut acc = 0.0f32;
            for (&w, &v) in wf.iter().zip(&feat[..width]) {
                acc += w * v;
            }
            for (&w, &c) in wc.iter().zip(cond) {
                if c != 0.0 {
                    acc += w * c;
                }
            }
            *out = acc + b;
        }
        h
    }
}

/// `W x + b` for `W` stored row-major (`O` rows of `I`), read as the column-major `I x O`
/// matrix `W^T`, so that each output is one contiguous dot product.
///
/// nalgebra's product stays on this hot path because it measured faster: its dot product keeps
/// eight partial sums, which the compiler vectorises, and took 3.0 us for a 64x64 product against
/// 17.2 us for a plain one-accumulator loop on x86-64 (`cargo bench -p armflow-core`, group
/// `dense 64x64`, one run). The order of its additions is fixed by its code, not by the target,
/// so host and Cortex-M4F results stay bit-identical (the firmware cross-check tests it).
#[inline]
fn dense<const I: usize, const O: usize>(
    w: &[f32],
    b: &[f32],
    x: &SVector<f32, I>,
) -> SVector<f32, O> {
    let wt = SMatrixView::<f32, I, O>::from_slice(&w[..I * O]);
    wt.tr_mul(x) + SVectorView::<f32, O>::from_slice(&b[..O])
}

fn activate<const C: usize>(act: Activation, z: &mut SVector<f32, C>) {
    match act {
        Activation::Relu => {
            for v in z.iter_mut() {
                if *v < 0.0 {
                    *v = 0.0;
                }
            }
        }
        Activation::Silu => {
            for v in z.iter_mut() {
                *v /= 1.0 + libm::expf(-*v);
            }
        }
        Activation::SiluFast => {
            for v in z.iter_mut() {
                *v /= 1.0 + fast_exp(-*v);
            }
        }
    }
}

#[cfg(feature = "fast-activations")]
fn fast_exp(x: f32) -> f32 {
    micromath::F32Ext::exp(x)
}

// Without the feature a file naming `SiluFast` is refused at decode, so this is never reached
// with such a model; fall back to the exact function rather than panic.
#[cfg(not(feature = "fast-activations"))]
fn fast_exp(x: f32) -> f32 {
    libm::expf(x)
}
