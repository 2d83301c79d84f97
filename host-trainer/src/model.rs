//! A loaded model of any shape behind one object-safe trait, [`HostModel`]: the core's
//! run-time-shaped models ([`DynModel`] for `f32` files, [`DynQuantModel`] for int8 ones),
//! chosen by the joint count alone ([`with_joints!`](crate::with_joints)), so every command
//! loads every file the format admits and one compiled copy of the network serves them all.

use anyhow::{Result, bail};
use armflow_core::format::Header;
use armflow_core::mixture::Components;
use armflow_core::quant::{self, DynQuantModel};
use armflow_core::rng::Prng;
use armflow_core::{Arch, DynModel, InferenceError, Sampler, Solver, Start, VelocityField, format};
use nalgebra::SVector;

/// Runs `$body` with the constant `$D` set to the joint count `$joints` (2 to 8): the one
/// place the host turns a run-time joint count into the core's compile-time one. Any other
/// count makes the enclosing function return an error.
///
/// ```
/// use armflow_trainer::with_joints;
/// fn width(joints: u32) -> anyhow::Result<usize> {
///     Ok(with_joints!(joints, D => [0.0f32; D].len()))
/// }
/// assert_eq!(width(7)?, 7);
/// assert!(width(9).is_err());
/// # Ok::<(), anyhow::Error>(())
/// ```
#[macro_export]
macro_rules! with_joints {
    ($joints:expr, $D:ident => $body:expr) => {
        $crate::with_joints!(@counts $joints, $D, $body, 2 3 4 5 6 7 8)
    };
    // One arm a joint count, each with its own `const`.
    (@counts $joints:expr, $D:ident, $body:expr, $($n:literal)*) => {
        match $joints {
            $($n => {
                const $D: usize = $n;
                $body
            })*
            d => ::anyhow::bail!("{d} joints: the core runs arms of 2 to 8"),
        }
    };
}

/// A loaded model of any shape, with slice-based entry points into the core's sampler: the
/// run-time face of the core's models (the core's `VelocityField` is the compile-time one).
///
/// `cond` is always the caller's conditioning input (empty for the shipped models; a goal for a
/// goal-conditioned one); a component's one-hot code is the sampler's to add, except in
/// [`velocity`](Self::velocity), which takes the network's whole input.
pub trait HostModel: Send + Sync {
    /// The architecture from the weight file.
    fn arch(&self) -> &Arch;
    /// The `f32` parameters in the core's tensor order (empty for a quantised model).
    fn params(&self) -> &[f32];
    /// The component table, for a mixture model.
    fn components(&self) -> Option<Components<'_>>;
    /// The time points of a baked table.
    fn table_times(&self) -> Option<&[f32]>;
    /// Whether the model can run `solver` over `steps`.
    fn check_grid(&self, solver: Solver, steps: u32) -> Result<(), InferenceError>;
    /// The core's `v(x, c, t)`; `x` has `D` values and `cond` the model's whole conditioning
    /// input (a component's one-hot code included).
    fn velocity(&self, x: &[f32], cond: &[f32], t: f32) -> Result<Vec<f32>, InferenceError>;
    /// Draws one configuration with the core's sampler into `out` (`D` values).
    fn sample(
        &self,
        sampler: &Sampler,
        rng: &mut Prng,
        cond: &[f32],
        out: &mut [f32],
    ) -> Result<(), InferenceError>;
    /// Draws where one sample starts, as `Sampler::start` does: the point (into `x0`, `D`
    /// values) and the component drawn, if the model has a table.
    fn start(&self, rng: &mut Prng, x0: &mut [f32]) -> Option<usize>;
    /// Integrates from a start with the core's sampler, calling `observe(t, x)` with the
    /// unwrapped state as `Sampler::integrate_start` does; writes the wrapped end point.
    fn integrate_start(
        &self,
        sampler: &Sampler,
        start: (&[f32], Option<usize>),
        cond: &[f32],
        observe: &mut dyn FnMut(f32, &[f32]),
        out: &mut [f32],
    ) -> Result<(), InferenceError>;
    /// Integrates many starts at once (`x0`: `D` values per entry of `components`; `out`: `D`
    /// values per start): bit for bit what [`integrate_start`](Self::integrate_start) gives
    /// for each. An `f32` model runs the core's block integrator on this CPU's widest vectors
    /// ([`crate::batch`]); a quantised one integrates its starts one by one.
    fn integrate_batch(
        &self,
        sampler: &Sampler,
        x0: &[f32],
        components: &[Option<usize>],
        cond: &[f32],
        out: &mut [f32],
    ) -> Result<(), InferenceError>;
    /// The architecture and parameters of this model with its time term baked into a table
    /// for `solver` and `steps` (an `f32` model only).
    fn bake(&self, solver: Solver, steps: u32) -> Result<(Arch, Vec<f32>)>;
}

/// What [`Loaded`] needs of a core model: the sampler's `VelocityField` and the few places
/// where an `f32` model and a quantised one differ.
trait CoreModel<const D: usize>: Send + Sync {
    /// The core model the sampler runs.
    type Field: VelocityField<D>;
    fn field(&self) -> &Self::Field;
    fn arch(&self) -> &Arch;
    fn params(&self) -> &[f32];
    fn table_times(&self) -> Option<&[f32]>;
    fn check_grid(&self, solver: Solver, steps: u32) -> Result<(), InferenceError>;
    fn bake(&self, solver: Solver, steps: u32) -> Result<(Arch, Vec<f32>)>;
    fn integrate_many(
        &self,
        sampler: &Sampler,
        starts: &[Start<D>],
        cond: &[f32],
        out: &mut [[f32; D]],
    ) -> Result<(), InferenceError>;
}

impl<const D: usize> CoreModel<D> for DynModel<Vec<f32>, D> {
    type Field = Self;
    fn field(&self) -> &Self {
        self
    }
    fn arch(&self) -> &Arch {
        Self::arch(self)
    }
    fn params(&self) -> &[f32] {
        Self::params(self)
    }
    fn table_times(&self) -> Option<&[f32]> {
        Self::table_times(self)
    }
    fn check_grid(&self, solver: Solver, steps: u32) -> Result<(), InferenceError> {
        Self::check_grid(self, solver, steps)
    }
    fn bake(&self, solver: Solver, steps: u32) -> Result<(Arch, Vec<f32>)> {
        Ok(self.bake_time_table(solver, steps)?)
    }
    fn integrate_many(
        &self,
        sampler: &Sampler,
        starts: &[Start<D>],
        cond: &[f32],
        out: &mut [[f32; D]],
    ) -> Result<(), InferenceError> {
        crate::batch::Batch::new(self, sampler, starts, cond).integrate(out)
    }
}

/// A quantised model and its time points as `f32` (for `table_times`).
struct Quantized<const D: usize> {
    model: DynQuantModel<Vec<u8>, D>,
    times: Vec<f32>,
}

impl<const D: usize> CoreModel<D> for Quantized<D> {
    type Field = DynQuantModel<Vec<u8>, D>;
    fn field(&self) -> &Self::Field {
        &self.model
    }
    fn arch(&self) -> &Arch {
        self.model.arch()
    }
    /// A quantised model has no `f32` parameters.
    fn params(&self) -> &[f32] {
        &[]
    }
    fn table_times(&self) -> Option<&[f32]> {
        Some(&self.times)
    }
    fn check_grid(&self, solver: Solver, steps: u32) -> Result<(), InferenceError> {
        self.model.check_grid(solver, steps)
    }
    fn bake(&self, _: Solver, _: u32) -> Result<(Arch, Vec<f32>)> {
        bail!("a quantised model's time is a table already: bake the f32 model it came from")
    }
    fn integrate_many(
        &self,
        sampler: &Sampler,
        starts: &[Start<D>],
        cond: &[f32],
        out: &mut [[f32; D]],
    ) -> Result<(), InferenceError> {
        // Inputs shared by the whole batch (a goal) have their terms summed once: same bits.
        let fixed = self.model.condition(cond)?;
        for (q, s) in out.iter_mut().zip(starts) {
            *q = sampler.integrate_start(&fixed, s, &[], |_, _| {})?;
        }
        Ok(())
    }
}

/// A core model behind [`HostModel`].
struct Loaded<M, const D: usize>(M);

impl<M: CoreModel<D>, const D: usize> HostModel for Loaded<M, D> {
    fn arch(&self) -> &Arch {
        self.0.arch()
    }
    fn params(&self) -> &[f32] {
        self.0.params()
    }
    fn components(&self) -> Option<Components<'_>> {
        self.0.field().components()
    }
    fn table_times(&self) -> Option<&[f32]> {
        self.0.table_times()
    }
    fn check_grid(&self, solver: Solver, steps: u32) -> Result<(), InferenceError> {
        self.0.check_grid(solver, steps)
    }
    fn velocity(&self, x: &[f32], cond: &[f32], t: f32) -> Result<Vec<f32>, InferenceError> {
        let x = SVector::<f32, D>::from_fn(|i, _| x.get(i).copied().unwrap_or(f32::NAN));
        Ok(self.0.field().velocity(&x, cond, t)?.as_slice().to_vec())
    }
    fn sample(
        &self,
        sampler: &Sampler,
        rng: &mut Prng,
        cond: &[f32],
        out: &mut [f32],
    ) -> Result<(), InferenceError> {
        let q: [f32; D] = sampler.sample(self.0.field(), rng, cond)?;
        out[..D].copy_from_slice(&q);
        Ok(())
    }
    fn start(&self, rng: &mut Prng, x0: &mut [f32]) -> Option<usize> {
        let s: Start<D> = Sampler::start(self.0.field(), rng);
        x0[..D].copy_from_slice(&s.x0);
        s.component
    }
    fn integrate_start(
        &self,
        sampler: &Sampler,
        (x0, component): (&[f32], Option<usize>),
        cond: &[f32],
        observe: &mut dyn FnMut(f32, &[f32]),
        out: &mut [f32],
    ) -> Result<(), InferenceError> {
        let start = Start {
            x0: core::array::from_fn(|i| x0[i]),
            component,
        };
        let q = sampler.integrate_start(self.0.field(), &start, cond, |t, x| observe(t, x))?;
        out[..D].copy_from_slice(&q);
        Ok(())
    }
    fn integrate_batch(
        &self,
        sampler: &Sampler,
        x0: &[f32],
        components: &[Option<usize>],
        cond: &[f32],
        out: &mut [f32],
    ) -> Result<(), InferenceError> {
        let starts: Vec<Start<D>> = x0
            .chunks_exact(D)
            .zip(components)
            .map(|(x, &component)| Start {
                x0: core::array::from_fn(|i| x[i]),
                component,
            })
            .collect();
        let mut q = vec![[0.0f32; D]; starts.len()];
        self.0.integrate_many(sampler, &starts, cond, &mut q)?;
        for (dst, src) in out.chunks_exact_mut(D).zip(&q) {
            dst.copy_from_slice(src);
        }
        Ok(())
    }
    fn bake(&self, solver: Solver, steps: u32) -> Result<(Arch, Vec<f32>)> {
        self.0.bake(solver, steps)
    }
}

/// The `f32` model of `arch` over `params` (checked as the core's `ModelInner::new` checks
/// them), behind [`HostModel`]: for a model the trainer holds in memory, with no file between.
///
/// ```
/// use armflow_trainer::model;
/// let w = armflow_trainer::weights::DEFAULT_WEIGHTS;
/// let (header, _) = model::decode(w)?;
/// let mut params = vec![0.0; header.arch.param_count()];
/// armflow_core::format::read_params(w, &header, &mut params)?;
/// let m = model::from_params(header.arch, params)?;
/// assert_eq!(m.arch().channels, 40);
/// # Ok::<(), anyhow::Error>(())
/// ```
pub fn from_params(arch: Arch, params: Vec<f32>) -> Result<Box<dyn HostModel>> {
    Ok(with_joints!(arch.joints, D => {
        let m = DynModel::<Vec<f32>, D>::new(arch, params)?;
        Box::new(Loaded::<_, D>(m)) as Box<dyn HostModel>
    }))
}

/// Decodes a weight file of either version (`f32` or quantised) into its model, reading the
/// header (and checking the CRC) once: the header and the model. Errors are the core's decode
/// errors.
///
/// ```
/// let (header, model) = armflow_trainer::model::decode(armflow_trainer::weights::DEFAULT_WEIGHTS)?;
/// assert_eq!(header.arch, *model.arch());
/// assert!(armflow_trainer::model::decode(b"ARMF").is_err());
/// # Ok::<(), anyhow::Error>(())
/// ```
pub fn decode(bytes: &[u8]) -> Result<(Header, Box<dyn HostModel>)> {
    if is_quantized(bytes) {
        let header = format::read_quantized_header(bytes)?;
        let model = with_joints!(header.arch.joints, D => {
            let model = quant::decode::<_, D, quant::Dyn>(bytes.to_vec())?;
            let points = model.quant_arch().points() as usize;
            let times = (0..points).map(|i| model.table_time(i)).collect();
            Box::new(Loaded::<_, D>(Quantized { model, times })) as Box<dyn HostModel>
        });
        return Ok((header, model));
    }
    let header = format::read_header(bytes)?;
    let mut params = vec![0.0; header.arch.param_count()];
    format::read_params(bytes, &header, &mut params)?;
    Ok((header, from_params(header.arch, params)?))
}

/// Whether `bytes` claim to be a quantised weight file (magic and format version 2; the rest
/// is checked when it is decoded).
pub fn is_quantized(bytes: &[u8]) -> bool {
    bytes.len() > 4 && bytes[..4] == format::MAGIC && bytes[4] as u16 == format::QUANTIZED_VERSION
}
