//! The velocity field v(x, c, t): an MLP over weights in any `f32` storage, its sizes held at
//! compile time or read from the weight file at run time.

use crate::arch::{Arch, TENSOR_SLOTS, Tensor, TimeConditioning};
use crate::error::{DecodeError, InferenceError};
use crate::mixture::Components;
use crate::solver::Solver;
use nalgebra::SVector;

mod batch;
pub(crate) mod condition;
pub mod dense;
pub(crate) mod shape;
pub use batch::{Accumulate, Exact, LANES, Lanes};
pub use condition::{Appended, Condition};
pub use shape::{
    BlockScratch, Dyn, DynLanes, DynScratch, Fixed, FixedLanes, FixedScratch, Lane, MAX_INPUT,
    Scratch, Shape, Storage,
};

/// What [`VelocityField::velocity`] returns: the velocity of each of `D` joints, or why the
/// field has none for its inputs.
///
/// # Example
/// ```
/// use armflow_core::{InferenceError, Velocity};
/// use nalgebra::SVector;
/// let v: Velocity<2> = Err(InferenceError::NonFinite);
/// assert!(v.is_err());
/// let _: Velocity<2> = Ok(SVector::zeros());
/// ```
pub type Velocity<const D: usize> = Result<SVector<f32, D>, InferenceError>;

/// Anything that gives a velocity for a configuration, conditioning inputs and a time: the
/// sampler's view of a model.
///
/// # Example
/// ```
/// use armflow_core::{InferenceError, Velocity, VelocityField};
/// use nalgebra::SVector;
/// /// Moves every angle towards zero.
/// struct Shrink;
/// impl VelocityField<2> for Shrink {
///     fn velocity(&self, x: &SVector<f32, 2>, _c: &[f32], _t: f32) -> Velocity<2> {
///         Ok(-x)
///     }
/// }
/// let v = Shrink.velocity(&SVector::from([1.0, -2.0]), &[], 0.5)?;
/// assert_eq!(v, SVector::from([-1.0, 2.0]));
/// # Ok::<(), InferenceError>(())
/// ```
pub trait VelocityField<const D: usize> {
    /// The velocity at configuration `x`, conditioning `cond` and time `t`.
    fn velocity(&self, x: &SVector<f32, D>, cond: &[f32], t: f32) -> Velocity<D>;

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

/// A flow-matching velocity field over `D` joints, weights in `S` and sizes held by `Z`: the one
/// implementation behind [`Model`] (sizes fixed at compile time, for firmware) and [`DynModel`]
/// (sizes read from the weight file, for host tools), as `heapless` has one `VecInner` behind
/// its `Vec` and `VecView`.
///
/// `S` is any `f32` storage of exactly [`Arch::param_count`] values in the tensor order of
/// [`Arch::tensors`]: a `[f32; P]` array, a `&mut [f32]` or `&[f32]` into static memory, or a
/// `Vec<f32>` on a host. Building one checks the architecture, that it fits `D` and `Z`, the
/// storage length and that every weight is finite; evaluating one allocates nothing (the
/// buffers are `Z`'s, see [`Shape`]). Both shape types run the same arithmetic
/// ([`dense`]), so they give the same bits for the same file.
#[derive(Clone, Debug)]
pub struct ModelInner<S, const D: usize, Z: Shape> {
    arch: Arch,
    params: S,
    offsets: [usize; TENSOR_SLOTS],
    freqs: Z::Embedding,
    shape: Z,
}

/// A model with every size fixed at compile time: `D` joints (input angles and output
/// velocity), `F` input-projection width (`D` raw or `2D` periodic features, plus conditioning
/// inputs), `C` channels, `E` time-embedding width (0 with a time table), `L` hidden blocks.
///
/// Its buffers are arrays of exactly those lengths, so its stack use is what the model needs
/// and no more: what a controller links.
///
/// # Example
/// ```
/// use armflow_core::{Activation, Arch, Features, Model, Solver, TimeConditioning, VelocityField};
/// let arch = Arch {
///     joints: 2, cond: 0, components: 0, features: Features::Periodic, channels: 8, blocks: 1,
///     activation: Activation::Relu, residual: false,
///     time: TimeConditioning::Embedding { dim: 4, scale: 10_000.0 },
///     solver: Solver::Euler, steps: 4, limits: armflow_core::Limits::NONE, goal: None,
/// };
/// let params = [0.01f32; 170];
/// assert_eq!(arch.param_count(), params.len());
/// let model: Model<_, 2, 4, 8, 4, 1> = Model::new(arch, params)?;
/// let v = model.velocity(&[0.5, -0.5].into(), &[], 0.25).unwrap();
/// assert!(v.iter().all(|x| x.is_finite()));
/// # Ok::<(), armflow_core::DecodeError>(())
/// ```
pub type Model<S, const D: usize, const F: usize, const C: usize, const E: usize, const L: usize> =
    ModelInner<S, D, Fixed<F, C, E, L>>;

/// A model of `D` joints whose other sizes are read from its weight file's header at run time:
/// any width, depth, conditioning width and component count the format admits, one compiled
/// copy of the network for all of them.
///
/// # Example
/// ```
/// use armflow_core::{format, DynModel, Model, VelocityField};
/// let bytes = include_bytes!("../../../weights/two-link.postcard");
/// let header = format::read_header(bytes)?;
/// # #[cfg(feature = "alloc")] {
/// let model: DynModel<_, 2> = format::decode(bytes, vec![0.0; header.arch.param_count()])?;
/// let fixed: Model<_, 2, 8, 40, 0, 3> = format::decode(bytes, vec![0.0; 5710])?;
/// let (x, code) = ([0.5f32, -1.0].into(), [1.0, 0.0, 0.0, 0.0]);
/// assert_eq!(model.velocity(&x, &code, 0.25)?, fixed.velocity(&x, &code, 0.25)?);
/// # }
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
pub type DynModel<S, const D: usize> = ModelInner<S, D, Dyn>;

impl<S, const D: usize, Z: Shape> ModelInner<S, D, Z>
where
    S: AsRef<[f32]>,
{
    /// A model from its architecture and parameters, after checking shapes and values:
    /// [`DecodeError::ShapeMismatch`] when the architecture does not fit `D` or `Z`.
    pub fn new(arch: Arch, params: S) -> Result<Self, DecodeError> {
        let shape = Self::check_arch(&arch)?;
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
        let mut freqs = shape.embedding_buf();
        if let TimeConditioning::Embedding { dim, scale } = arch.time {
            crate::time::frequencies(dim as usize, scale, freqs.as_mut());
        }
        Ok(Self {
            arch,
            params,
            offsets,
            freqs,
            shape,
        })
    }

    /// Checks that `arch` is well formed and fits `D` joints and the shape type `Z`, and gives
    /// its shape: what [`new`](Self::new) and [`crate::format::decode`] check before reading a
    /// single weight.
    pub fn check_arch(arch: &Arch) -> Result<Z, DecodeError> {
        arch.validate()?;
        if arch.joints as u64 != D as u64 {
            return Err(DecodeError::ShapeMismatch {
                field: "joints",
                expected: D as u32,
                found: arch.joints,
            });
        }
        Z::of(arch)
    }

    /// The architecture the weights declare.
    pub const fn arch(&self) -> &Arch {
        &self.arch
    }

    /// The network's sizes.
    pub const fn shape(&self) -> &Z {
        &self.shape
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

    /// The component table, when the file has one (checked once, by [`ModelInner::new`]).
    pub fn component_table(&self) -> Option<Components<'_>> {
        let k = self.arch.components as usize;
        if k == 0 {
            return None;
        }
        let w = self.tensor(Tensor::ComponentWeights).get(..k)?;
        let m = self.tensor(Tensor::ComponentMeans).get(..k * D)?;
        let s = self.tensor(Tensor::ComponentScales).get(..k * D)?;
        Some(Components::checked(D, w, m, s))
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
    /// #     solver: Solver::Euler, steps: 4, limits: armflow_core::Limits::NONE, goal: None };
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
        match self.table_times() {
            None => solver.check_times(steps, |_| true),
            Some(times) => {
                solver.check_times(steps, |t| times.iter().any(|s| s.to_bits() == t.to_bits()))
            }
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

    /// The time term added to the input projection, `W_t emb(t) + b_t` or the table's row,
    /// into `out` (`C` values), with `embedding` (`E` values) as scratch.
    pub fn time_term_into(
        &self,
        t: f32,
        out: &mut [f32],
        embedding: &mut [f32],
    ) -> Result<(), InferenceError> {
        match self.arch.time {
            TimeConditioning::Embedding { scale, .. } => {
                crate::time::embed(t, scale, self.freqs.as_ref(), embedding);
                dense::dense(
                    self.tensor(Tensor::TimeWeight),
                    self.tensor(Tensor::TimeBias),
                    embedding,
                    out,
                );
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
                let c = self.shape.channels();
                let rows = self.tensor(Tensor::TableRows);
                let values = rows.get(row * c..(row + 1) * c).unwrap_or(&[]);
                for (o, &v) in out.iter_mut().zip(values) {
                    *o = v;
                }
            }
        }
        Ok(())
    }
}

#[cfg(feature = "alloc")]
impl<S, const D: usize, Z: Shape> ModelInner<S, D, Z>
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
        let c = self.shape.channels();
        let mut rows = alloc::vec![0.0f32; times.len() * c];
        let mut embedding = alloc::vec![0.0f32; self.shape.embedding()];
        for (&t, row) in times.iter().zip(rows.chunks_exact_mut(c.max(1))) {
            self.time_term_into(t, row, &mut embedding)?;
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

/// Refuses a conditioning input that is not `want` long and non-finite inputs, as every
/// evaluation does first (the `f32` model's and the quantised model's).
pub(crate) fn check_inputs(
    want: usize,
    x: &[f32],
    cond: &[f32],
    t: f32,
) -> Result<(), InferenceError> {
    if cond.len() != want {
        return Err(InferenceError::CondLength {
            expected: want,
            found: cond.len(),
        });
    }
    if !t.is_finite() || x.iter().chain(cond).any(|v| !v.is_finite()) {
        return Err(InferenceError::NonFinite);
    }
    Ok(())
}

impl<S, const D: usize, Z: Shape> Condition<D> for ModelInner<S, D, Z>
where
    S: AsRef<[f32]>,
{
    type Fixed<'a>
        = Appended<'a, Self>
    where
        Self: 'a;

    /// A copy of `cond` appended at each evaluation (an `f32` model sums its inputs in the
    /// file's order, so nothing is summed ahead).
    fn condition(&self, cond: &[f32]) -> Result<Appended<'_, Self>, InferenceError> {
        let width = (self.arch.cond as usize).saturating_sub(self.arch.components as usize);
        Appended::new(self, cond, width)
    }
}

impl<S, const D: usize, Z: Shape> VelocityField<D> for ModelInner<S, D, Z>
where
    S: AsRef<[f32]>,
{
    /// Evaluates the network once: one network evaluation.
    fn velocity(&self, x: &SVector<f32, D>, cond: &[f32], t: f32) -> Velocity<D> {
        check_inputs(self.arch.cond as usize, x.as_slice(), cond, t)?;
        let mut storage = Z::Scratch::<f32>::empty();
        let Scratch {
            input,
            h,
            z,
            time,
            embedding,
        } = self.shape.scratch(&mut storage);
        let width = self.arch.write_features(x.as_slice(), input);
        let (w, b) = (self.tensor(Tensor::InWeight), self.tensor(Tensor::InBias));
        if cond.is_empty() {
            dense::dense(w, b, input, h);
        } else {
            let f = input.get(..width).unwrap_or(&[]);
            dense::conditioned(w, b, f, cond, cond.len(), h);
        }
        self.time_term_into(t, time, embedding)?;
        for (a, &b) in h.iter_mut().zip(time.iter()) {
            *a += b;
        }
        let (mut h, mut z) = (h, z);
        let c = self.shape.channels();
        let (weights, biases) = (
            self.tensor(Tensor::BlockWeights),
            self.tensor(Tensor::BlockBiases),
        );
        let act = self.arch.activation;
        for l in 0..self.shape.blocks() {
            let w = weights.get(l * c * c..).unwrap_or(&[]);
            let b = biases.get(l * c..).unwrap_or(&[]);
            dense::dense_activated(w, b, h, z, act);
            if self.arch.residual {
                for (a, &b) in h.iter_mut().zip(z.iter()) {
                    *a += b;
                }
            } else {
                core::mem::swap(&mut h, &mut z);
            }
        }
        let mut v = SVector::<f32, D>::zeros();
        dense::dense(
            self.tensor(Tensor::OutWeight),
            self.tensor(Tensor::OutBias),
            h,
            v.as_mut_slice(),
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
