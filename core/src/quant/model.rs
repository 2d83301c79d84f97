//! The quantised velocity field: integer layers over a weight file's bytes, read in place.

use super::format::{Layout, QTensor, QuantArch, validate};
use super::kernel::{Init, MAX_TABLE, slot, word};
use super::shape::{Dyn, Fixed, QuantShape, Run};
use super::trig;
use crate::arch::Arch;
use crate::error::{DecodeError, InferenceError};
use crate::mixture::Components;
use crate::model::{Condition, Velocity, VelocityField};
use crate::solver::Solver;
use nalgebra::SVector;

/// A callback shown each hidden layer's activations: the layer index and its `C` values.
type LayerObserver<'a> = &'a mut dyn FnMut(usize, &[i16]);

/// A quantised flow-matching velocity field over `D` joints, running from the bytes of its
/// weight file `S` in place (a `&'static [u8]` in flash, a `Vec<u8>` on a host), its sizes held
/// by `Z`: the one implementation behind [`QuantModel`] (sizes fixed at compile time) and
/// [`DynQuantModel`] (read from the file). No copy of the weights is made.
///
/// The model keeps only what it derives at decode in its own memory: the requantisation
/// multiplier of every channel, the output scales and a copy of the component table (the view
/// the sampler draws from).
///
/// One evaluation: the features become `i16` (the integer sine, see [`trig`]); the input
/// layer's accumulators start from the time point's row and the drawn component's column (and,
/// for a goal-conditioned model, the goal encoding's columns times its values) and add
/// `W_in q`; requantised (through the `ReLU` when the first block is folded in) they feed the
/// hidden layers, each `relu(requantize(b + W a))`; the output layer's accumulators,
/// times the output scales plus the output bias, are the velocity in `f32`. Features of
/// limited joints go through `f32` (`tanh`) before rounding.
#[derive(Clone, Debug)]
pub struct QuantInner<S, const D: usize, Z: QuantShape> {
    bytes: S,
    layout: Layout,
    shape: Z,
    input_mult: Z::Channels,
    hidden_mult: Z::Hidden,
    output_scale: [f32; D],
    weights: Z::Weights,
    means: Z::Table<D>,
    scales: Z::Table<D>,
}

/// A quantised model with its sizes fixed at compile time: `D` joints, `F` quantised features
/// (`2 D`), `C` channels, `H` hidden `C x C` layers ([`QuantArch::hidden`]: the `f32` model's
/// blocks, less the one folded into the input layer) and `K` mixture components (0 without a
/// table). What a controller links: on a Cortex-M4 its layers run `armflow-dsp`'s assembly.
///
/// # Example
/// ```
/// use armflow_core::{quant, rng::{Prng, SeedableRng}, Sampler};
/// let bytes = include_bytes!("../../../weights/two-link.int8.postcard");
/// let model: quant::QuantModel<_, 2, 4, 40, 2, 4> = quant::decode(&bytes[..])?;
/// let sampler = Sampler::for_model(model.arch())?;
/// let q: [f32; 2] = sampler.sample(&model, &mut Prng::seed_from_u64(7), &[])?;
/// assert!(q.iter().all(|a| (-3.1416..3.1416).contains(a)));
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
pub type QuantModel<
    S,
    const D: usize,
    const F: usize,
    const C: usize,
    const H: usize,
    const K: usize,
> = QuantInner<S, D, Fixed<F, C, H, K>>;

/// A quantised model of `D` joints whose other sizes are read from its file: any width, depth
/// and component count the format admits.
///
/// # Example
/// ```
/// use armflow_core::{quant, rng::{Prng, SeedableRng}, Sampler};
/// let bytes = include_bytes!("../../../weights/two-link.int8.postcard");
/// let any: quant::DynQuantModel<_, 2> = quant::decode(&bytes[..])?;
/// let fixed: quant::QuantModel<_, 2, 4, 40, 2, 4> = quant::decode(&bytes[..])?;
/// let sampler = Sampler::for_model(any.arch())?;
/// let a: [f32; 2] = sampler.sample(&any, &mut Prng::seed_from_u64(7), &[])?;
/// let b: [f32; 2] = sampler.sample(&fixed, &mut Prng::seed_from_u64(7), &[])?;
/// assert_eq!(a, b);
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
pub type DynQuantModel<S, const D: usize> = QuantInner<S, D, Dyn>;

/// Decodes a quantised weight file (format version 2) into the model over its own bytes: checks
/// everything [`validate`] checks, then that the file fits `D` and the shape type `Z`, and
/// derives the requantisation multipliers. No heap; the stack frame does not depend on the
/// model's size (beyond what `Z` keeps).
///
/// A version-1 (`f32`) file is refused as [`DecodeError::UnsupportedVersion`].
pub fn decode<S, const D: usize, Z: QuantShape>(
    bytes: S,
) -> Result<QuantInner<S, D, Z>, DecodeError>
where
    S: AsRef<[u8]>,
{
    let layout = validate(bytes.as_ref())?;
    let q = &layout.quant;
    if q.arch.joints as u64 != D as u64 {
        return Err(DecodeError::ShapeMismatch {
            field: "joints",
            expected: D as u32,
            found: q.arch.joints,
        });
    }
    let shape = Z::of(q)?;
    let b = bytes.as_ref();
    let act = |i| layout.f32_at(b, QTensor::ActScale, i);
    // Every multiplier was checked by `validate`; `unwrap_or(0)` is never taken.
    let mut input_mult = shape.channels_zero();
    for (r, m) in input_mult.values_mut().iter_mut().enumerate() {
        let s = layout.f32_at(b, QTensor::InputWeightScale, r);
        *m = super::format::multiplier(s, 1.0, act(0)).unwrap_or(0);
    }
    let c = shape.channels().max(1);
    let mut hidden_mult = shape.hidden_zero();
    for (i, m) in hidden_mult.values_mut().iter_mut().enumerate() {
        let l = i / c;
        let s = layout.f32_at(b, QTensor::HiddenWeightScale, i);
        *m = super::format::multiplier(s, act(l), act(l + 1)).unwrap_or(0);
    }
    let h = shape.hidden();
    let output_scale =
        core::array::from_fn(|d| layout.f32_at(b, QTensor::OutWeightScale, d) * act(h));
    let mut weights = shape.weights_zero();
    let mut means = shape.table_zero::<D>();
    let mut scales = shape.table_zero::<D>();
    for (k, w) in weights.values_mut().iter_mut().enumerate() {
        *w = layout.f32_at(b, QTensor::ComponentWeights, k);
    }
    for (t, dst) in [
        (QTensor::ComponentMeans, &mut means),
        (QTensor::ComponentScales, &mut scales),
    ] {
        for (k, row) in dst.values_mut().iter_mut().enumerate() {
            for (d, v) in row.iter_mut().enumerate() {
                *v = layout.f32_at(b, t, k * D + d);
            }
        }
    }
    Ok(QuantInner {
        bytes,
        layout,
        shape,
        input_mult,
        hidden_mult,
        output_scale,
        weights,
        means,
        scales,
    })
}

impl<S, const D: usize, Z: QuantShape> QuantInner<S, D, Z>
where
    S: AsRef<[u8]>,
{
    /// The header's architecture: the `f32` model the file was quantised from (its solver and
    /// steps are the sampler's defaults).
    pub const fn arch(&self) -> &Arch {
        &self.layout.quant.arch
    }

    /// The quantised architecture.
    pub const fn quant_arch(&self) -> &QuantArch {
        &self.layout.quant
    }

    /// The network's sizes.
    pub const fn shape(&self) -> &Z {
        &self.shape
    }

    /// Where each tensor sits in the file.
    pub const fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The weight file's bytes.
    pub fn bytes(&self) -> &[u8] {
        self.bytes.as_ref()
    }

    /// Gives the bytes back.
    pub fn into_bytes(self) -> S {
        self.bytes
    }

    /// The requantisation multipliers the decoder derived (scale times `2^32`): the input
    /// layer's `C`, then each hidden layer's `C`, layer 0 first.
    pub fn multipliers(&self) -> (&[i32], &[i32]) {
        (self.input_mult.values(), self.hidden_mult.values())
    }

    /// The component table, when the file has one.
    pub fn component_table(&self) -> Option<Components<'_>> {
        if self.shape.components() == 0 {
            return None;
        }
        Some(Components::checked(
            D,
            self.weights.values(),
            self.means.values().as_flattened(),
            self.scales.values().as_flattened(),
        ))
    }

    /// Time point `i` of the table (0 past its end).
    pub fn table_time(&self, i: usize) -> f32 {
        self.layout.f32_at(self.bytes(), QTensor::TableTimes, i)
    }

    /// The table's row for time `t` (exact bits), as `Model::time_term` finds it.
    fn time_row(&self, t: f32) -> Result<usize, InferenceError> {
        let bits = t.to_bits().to_le_bytes();
        self.tensor(QTensor::TableTimes)
            .chunks_exact(4)
            .position(|w| w == bits)
            .ok_or(InferenceError::TimeNotInTable {
                t_bits: t.to_bits(),
            })
    }

    /// As `Model::check_grid`: whether every time `solver` evaluates over `steps` steps is in
    /// the table.
    pub fn check_grid(&self, solver: Solver, steps: u32) -> Result<(), InferenceError> {
        solver.check_times(steps, |t| self.time_row(t).is_ok())
    }

    fn tensor(&self, t: QTensor) -> &[u8] {
        self.layout.bytes(self.bytes.as_ref(), t)
    }

    /// Writes the quantised features of configuration (or latent) `x` into `out` (its first
    /// `F` values), in the kernel layout of `F` values: a periodic joint's `sin` and `cos`
    /// from [`trig::sin_cos_q15`] (moved to the 8-bit grid for 8-bit activations); a limited
    /// joint's `tanh(y)` on the same grid and `y` divided by its `input.scale`, both rounded
    /// (`libm::roundf`) and clamped.
    pub fn features(&self, x: &[f32; D], out: &mut [i16]) {
        let q = &self.layout.quant;
        let eight = q.act_bits == 8;
        let max = q.feature_max();
        let f = self.shape.features();
        // `max(-max).min(max)`: `Ord::clamp` would link a panic for `-max > max`.
        let round = |v: f32| (libm::roundf(v) as i32).max(-max).min(max) as i16;
        let mut set = |j: usize, v: i16| {
            if let Some(o) = out.get_mut(slot(j, f)) {
                *o = v;
            }
        };
        for (j, &a) in x.iter().enumerate() {
            let (s, c) = if q.arch.limits.is_limited(j) {
                let step = self.layout.f32_at(self.bytes(), QTensor::InputScale, D + j);
                (round(libm::tanhf(a) * max as f32), round(a / step))
            } else {
                let (s, c) = trig::sin_cos_q15(a);
                if eight {
                    (trig::q15_to_q7(s), trig::q15_to_q7(c))
                } else {
                    (s, c)
                }
            };
            set(j, s);
            set(D + j, c);
        }
    }

    /// The hidden activations after the input layer and every hidden layer, for tests and the
    /// trainer's calibration: layer 0 is the input layer's output, layer `l + 1` hidden layer
    /// `l`'s, each `C` values in natural order.
    pub fn activations(
        &self,
        x: &[f32; D],
        cond: &[f32],
        t: f32,
        mut layer: impl FnMut(usize, &[i16]),
    ) -> Result<SVector<f32, D>, InferenceError> {
        self.run(x, cond, None, t, Some(&mut layer))
    }

    /// The input layer from accumulators starting at `init`, into `h`.
    fn input_layer(&self, init: Init<'_>, feat: &Z::FeatureBuf, h: &mut Z::HiddenBuf) {
        let q = &self.layout.quant;
        let w = self.tensor(QTensor::InputWeight);
        let m = self.input_mult.values();
        let z = &self.shape;
        match (q.act_bits, q.folded) {
            #[cfg(feature = "act8")]
            (8, true) => z.dense_input::<0, 127>(w, init, m, feat, h),
            #[cfg(feature = "act8")]
            (8, false) => z.dense_input::<-128, 127>(w, init, m, feat, h),
            // 16-bit activations (without feature `act8` the only width that decodes).
            (_, true) => z.dense_input::<0, 32767>(w, init, m, feat, h),
            (_, false) => z.dense_input::<-32768, 32767>(w, init, m, feat, h),
        }
    }

    /// How the input layer's accumulators start for conditioning input `cond`: the time
    /// point's row, plus the component's column for a one-hot code (what the sampler passes),
    /// or `None` for any other code (see [`input_words`](Self::input_words)).
    fn input_init(&self, p: usize, cond: &[f32]) -> Option<Init<'_>> {
        let c = self.shape.channels();
        let row = self.tensor(QTensor::InputTable);
        let row = row.get(4 * p * c..4 * (p + 1) * c).unwrap_or(&[]);
        match cond.iter().position(|&v| v != 0.0) {
            None => Some(Init::Bytes(row)),
            Some(k) if cond[k] == 1.0 && cond[k + 1..].iter().all(|&v| v == 0.0) => {
                let columns = self.tensor(QTensor::InputComponents);
                Some(Init::Sum(
                    row,
                    columns.get(4 * k * c..4 * (k + 1) * c).unwrap_or(&[]),
                ))
            }
            Some(_) => None,
        }
    }

    /// Adds each nonzero entry of `cond` times its column of the input layer to `sums`, the
    /// columns counted from `first`: each product scaled in `f32`, truncated and clamped to
    /// [`MAX_TABLE`], the sum in `i64` (exact in any order, for any input).
    fn add_columns(&self, cond: &[f32], first: usize, sums: &mut Z::Wide) {
        let c = self.shape.channels();
        let columns = self.tensor(QTensor::InputComponents);
        for (k, &v) in cond.iter().enumerate() {
            if v == 0.0 {
                continue;
            }
            let at = first + k;
            let column = columns.get(4 * at * c..4 * (at + 1) * c).unwrap_or(&[]);
            for (r, a) in sums.values_mut().iter_mut().enumerate() {
                let add = ((word(column, r) as f32 * v) as i32).clamp(-MAX_TABLE, MAX_TABLE);
                *a += i64::from(add);
            }
        }
    }

    /// The input layer's starting accumulators for a conditioning input that is not a one-hot
    /// code (a goal's encoding after the code, say): time point `p`'s row plus `sums` (the
    /// conditioning terms of [`add_columns`](Self::add_columns)), clamped to twice
    /// [`MAX_TABLE`] in magnitude, so that the layer's dot product cannot take it out of `i32`
    /// however far out of its training range the input is.
    fn start_words(&self, p: usize, sums: &Z::Wide) -> Z::Channels {
        let c = self.shape.channels();
        let table = self.tensor(QTensor::InputTable);
        let row = table.get(4 * p * c..4 * (p + 1) * c).unwrap_or(&[]);
        let bound = 2 * i64::from(MAX_TABLE);
        let mut words = self.shape.channels_zero();
        for (r, (a, s)) in words.values_mut().iter_mut().zip(sums.values()).enumerate() {
            *a = (i64::from(word(row, r)) + s).clamp(-bound, bound) as i32;
        }
        words
    }

    /// The input layer's starting accumulators for `cond` when they are not a plain one-hot
    /// code's: `cond`'s terms, after `fixed`'s sums when the other inputs are fixed. Out of line,
    /// so that a model that never takes this path (a mixture's, with its code only) does not
    /// carry its buffers on its stack (448 bytes on the seed image).
    #[inline(never)]
    fn conditioned_words(&self, p: usize, cond: &[f32], fixed: Option<&Z::Wide>) -> Z::Channels {
        match fixed {
            None => {
                let mut sums = self.shape.wide_zero();
                self.add_columns(cond, 0, &mut sums);
                self.start_words(p, &sums)
            }
            // Without a code (or with a zero one) the fixed sums are used as they are.
            Some(sums) if cond.iter().all(|&v| v == 0.0) => self.start_words(p, sums),
            Some(sums) => {
                let mut all = sums.clone();
                self.add_columns(cond, 0, &mut all);
                self.start_words(p, &all)
            }
        }
    }

    /// The model with the caller's conditioning inputs (those after a component's code: a goal
    /// encoding, say) fixed to `cond`: their terms in the input layer are summed once, here,
    /// instead of at every evaluation. The [`Conditioned`] field takes only the component's
    /// code (none for a model without a table) and gives this model's bits for the same full
    /// input.
    ///
    /// # Errors
    /// [`InferenceError::CondLength`] when `cond` is not the file's conditioning width less its
    /// component count, [`InferenceError::NonFinite`] for a non-finite value.
    pub fn condition(&self, cond: &[f32]) -> Result<Conditioned<'_, S, D, Z>, InferenceError> {
        let k = self.shape.components();
        let want = (self.layout.quant.arch.cond as usize).saturating_sub(k);
        let kept = crate::model::condition::fixed_inputs(cond, want)?;
        // Inputs that are all zero, or one 1.0 among zeros, can make the whole input a one-hot
        // code, whose column the model adds exactly, not through `f32`: those are evaluated
        // with the whole input, so that the bits stay the model's.
        let mut nonzero = cond.iter().filter(|&&v| v != 0.0);
        let whole = match (nonzero.next(), nonzero.next()) {
            (None, _) => true,
            (Some(&v), None) => v == 1.0,
            _ => false,
        };
        let inputs = if whole {
            Kept::Whole(kept)
        } else {
            let mut sums = self.shape.wide_zero();
            self.add_columns(cond, k, &mut sums);
            Kept::Sums(sums)
        };
        Ok(Conditioned {
            model: self,
            inputs,
        })
    }

    /// One evaluation for the conditioning input `cond`: the whole input, or, with `fixed`
    /// (the sums [`condition`](Self::condition) made of the caller's inputs), the component's
    /// code alone.
    fn run(
        &self,
        x: &[f32; D],
        cond: &[f32],
        fixed: Option<&Z::Wide>,
        t: f32,
        mut layer: Option<LayerObserver<'_>>,
    ) -> Result<SVector<f32, D>, InferenceError> {
        let want = match fixed {
            None => self.layout.quant.arch.cond as usize,
            Some(_) => self.shape.components(),
        };
        crate::model::check_inputs(want, x, cond, t)?;
        let p = self.time_row(t)?;
        let mut feat = self.shape.feature_buf();
        self.features(x, feat.as_mut());

        let mut ping = self.shape.hidden_buf();
        let mut pong = self.shape.hidden_buf();
        let (mut h, mut next) = (&mut ping, &mut pong);
        let init = match fixed {
            None => self.input_init(p, cond),
            Some(_) => None,
        };
        match init {
            Some(init) => self.input_layer(init, &feat, h),
            None => {
                let words = self.conditioned_words(p, cond, fixed);
                self.input_layer(Init::Words(words.values()), &feat, h);
            }
        }
        let c = self.shape.channels();
        if let Some(f) = layer.as_mut() {
            self.report(*f, 0, h);
        }

        let q = &self.layout.quant;
        let weights = self.tensor(QTensor::HiddenWeight);
        let biases = self.tensor(QTensor::HiddenBias);
        let mults = self.hidden_mult.values().chunks_exact(c.max(1));
        for (l, mult) in mults.enumerate().take(self.shape.hidden()) {
            let bias = Init::Bytes(biases.get(4 * l * c..4 * (l + 1) * c).unwrap_or(&[]));
            let w = weights.get(l * c * c..(l + 1) * c * c).unwrap_or(&[]);
            if cfg!(feature = "act8") && q.act_bits == 8 {
                self.shape.dense_hidden::<0, 127>(w, bias, mult, h, next);
            } else {
                self.shape.dense_hidden::<0, 32767>(w, bias, mult, h, next);
            }
            core::mem::swap(&mut h, &mut next);
            if let Some(f) = layer.as_mut() {
                self.report(*f, l + 1, h);
            }
        }

        let mut out = [0i32; D];
        self.shape
            .matvec_output(self.tensor(QTensor::OutWeight), h, &mut out);
        let bias = self.tensor(QTensor::OutBias);
        let mut v = SVector::<f32, D>::zeros();
        for (d, (vd, &o)) in v.iter_mut().zip(&out).enumerate() {
            *vd = o as f32 * self.output_scale[d] + f32::from_bits(word(bias, d) as u32);
        }
        if v.iter().all(|a| a.is_finite()) {
            Ok(v)
        } else {
            Err(InferenceError::NonFinite)
        }
    }

    /// Hands a layer's output to `layer` in natural order (nothing to do for the sampler's calls).
    fn report(&self, layer: &mut dyn FnMut(usize, &[i16]), i: usize, h: &Z::HiddenBuf) {
        let c = self.shape.channels();
        let stored = h.as_ref();
        let mut natural = self.shape.hidden_buf();
        for (j, v) in natural.as_mut().iter_mut().take(c).enumerate() {
            *v = stored.get(slot(j, c)).copied().unwrap_or(0);
        }
        layer(i, natural.as_ref().get(..c).unwrap_or(&[]));
    }
}

impl<S, const D: usize, Z: QuantShape> VelocityField<D> for QuantInner<S, D, Z>
where
    S: AsRef<[u8]>,
{
    /// One network evaluation in integers (see [`QuantInner`]).
    fn velocity(&self, x: &SVector<f32, D>, cond: &[f32], t: f32) -> Velocity<D> {
        self.run(&(*x).into(), cond, None, t, None)
    }

    fn components(&self) -> Option<Components<'_>> {
        self.component_table()
    }

    fn limits(&self) -> crate::limits::Limits {
        self.layout.quant.arch.limits
    }
}

impl<S, const D: usize, Z: QuantShape> Condition<D> for QuantInner<S, D, Z>
where
    S: AsRef<[u8]>,
{
    type Fixed<'a>
        = Conditioned<'a, S, D, Z>
    where
        Self: 'a;

    /// [`QuantInner::condition`]: the fixed inputs' terms summed once.
    fn condition(&self, cond: &[f32]) -> Result<Conditioned<'_, S, D, Z>, InferenceError> {
        Self::condition(self, cond)
    }
}

/// What a [`Conditioned`] field keeps of its fixed inputs.
// One value a request, on the stack: the core has no heap to box the larger variant in.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
enum Kept<W> {
    /// Their terms of the input layer, per channel.
    Sums(W),
    /// The inputs themselves, when they could make the whole input a one-hot code (see
    /// [`QuantInner::condition`]).
    Whole(heapless::Vec<f32, { crate::arch::MAX_COND as usize }>),
}

/// A quantised model with the caller's conditioning inputs fixed ([`QuantInner::condition`]):
/// what a reach request samples its candidates from, the goal's terms in the input layer summed
/// once for all its evaluations (at 64 channels and a pose goal's 9 inputs, 576 scaled products
/// an evaluation fewer). Its conditioning slice is the component's code only (the sampler's;
/// empty for a model without a table); its velocities are the model's, bit for bit, for the
/// code followed by the fixed inputs.
///
/// # Example
/// ```
/// use armflow_core::{quant, reach::{Goal, GoalEncoding}, rng::{Prng, SeedableRng}, Sampler};
/// let bytes = include_bytes!("../../../weights/panda-shelf.pose.int8.postcard");
/// let model: quant::DynQuantModel<_, 7> = quant::decode(&bytes[..])?;
/// let encoding: GoalEncoding = model.arch().goal.unwrap();
/// let goal = Goal::pose([0.4, 0.1, 0.5], [0.0, 1.0, 0.0, 0.0])?;
/// let mut cond = [0.0f32; 9];
/// encoding.encode(&goal, &mut cond)?;
/// let sampler = Sampler::for_model(model.arch())?;
/// let fixed = model.condition(&cond)?;
/// let a: [f32; 7] = sampler.sample(&model, &mut Prng::seed_from_u64(3), &cond)?;
/// let b: [f32; 7] = sampler.sample(&fixed, &mut Prng::seed_from_u64(3), &[])?;
/// assert_eq!(a, b);
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct Conditioned<'m, S, const D: usize, Z: QuantShape> {
    model: &'m QuantInner<S, D, Z>,
    inputs: Kept<Z::Wide>,
}

impl<S, const D: usize, Z: QuantShape> VelocityField<D> for Conditioned<'_, S, D, Z>
where
    S: AsRef<[u8]>,
{
    /// One network evaluation of the model for `code` (a component's one-hot code, or empty)
    /// followed by the fixed inputs.
    fn velocity(&self, x: &SVector<f32, D>, code: &[f32], t: f32) -> Velocity<D> {
        let x = (*x).into();
        match &self.inputs {
            Kept::Sums(sums) => self.model.run(&x, code, Some(sums), t, None),
            Kept::Whole(cond) => crate::model::condition::with_joined(code, cond, |full| {
                self.model.run(&x, full, None, t, None)
            }),
        }
    }

    fn components(&self) -> Option<Components<'_>> {
        self.model.component_table()
    }

    fn limits(&self) -> crate::limits::Limits {
        self.model.layout.quant.arch.limits
    }
}
