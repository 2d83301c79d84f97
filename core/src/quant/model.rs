//! The quantised velocity field: integer layers over a weight file's bytes, read in place.

use super::format::{Layout, QTensor, QuantArch, validate, word};
use super::kernel::{self, Activations, Init, MAX_TABLE, dense};
use super::trig;
use crate::arch::Arch;
use crate::error::{DecodeError, InferenceError};
use crate::mixture::Components;
use crate::model::VelocityField;
use crate::solver::Solver;
use nalgebra::SVector;

/// A callback shown each hidden layer's activations: the layer index and its `C` values.
type LayerObserver<'a, const C: usize> = &'a mut dyn FnMut(usize, &[i16; C]);

/// A quantised flow-matching velocity field with shapes fixed at compile time, running from the
/// bytes of its weight file `S` in place (a `&'static [u8]` in flash, a `Vec<u8>` on a host):
/// no copy of the weights is made.
///
/// - `D`: joints, `F`: quantised features (`2 D`), `C`: channels,
/// - `H`: hidden `C x C` layers ([`QuantArch::hidden`]: the `f32` model's blocks, less the one
///   folded into the input layer), `K`: mixture components (0 without a table).
///
/// The model keeps only what it derives at decode in its own memory: the requantisation
/// multiplier of every channel (`4 C (H + 1)` bytes), the output scales and a copy of the
/// component table (`4 K (2 D + 1)` bytes, the view the sampler draws from).
///
/// One evaluation: the features become `i16` (the integer sine, see [`trig`]); the input
/// layer's accumulators start from the time point's row and the drawn component's column and
/// add `W_in q`; requantised (through the `ReLU` when the first block is folded in) they feed
/// the hidden layers, each `relu(requantize(b + W a))`; the output layer's accumulators,
/// times the output scales plus the output bias, are the velocity in `f32`. Features of
/// limited joints go through `f32` (`tanh`) before rounding.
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
#[derive(Clone, Debug)]
pub struct QuantModel<
    S,
    const D: usize,
    const F: usize,
    const C: usize,
    const H: usize,
    const K: usize,
> {
    bytes: S,
    layout: Layout,
    input_mult: [i32; C],
    hidden_mult: [[i32; C]; H],
    output_scale: [f32; D],
    weights: [f32; K],
    means: [[f32; D]; K],
    scales: [[f32; D]; K],
}

/// Decodes a quantised weight file (format version 2) into the model over its own bytes: checks
/// everything [`validate`] checks, then that the file fits the type's shape, and derives the
/// requantisation multipliers. No heap; the stack frame does not depend on the model's size.
///
/// A version-1 (`f32`) file is refused as [`DecodeError::UnsupportedVersion`].
pub fn decode<S, const D: usize, const F: usize, const C: usize, const H: usize, const K: usize>(
    bytes: S,
) -> Result<QuantModel<S, D, F, C, H, K>, DecodeError>
where
    S: AsRef<[u8]>,
{
    let layout = validate(bytes.as_ref())?;
    let q = &layout.quant;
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
    fits("joints", D, q.arch.joints)?;
    fits("features", F, q.features())?;
    fits("channels", C, q.arch.channels)?;
    fits("hidden layers", H, q.hidden())?;
    fits("components", K, q.arch.components)?;
    let b = bytes.as_ref();
    let act = |i| layout.f32_at(b, QTensor::ActScale, i);
    // Every multiplier was checked by `validate`; `unwrap_or(0)` is never taken.
    let mut input_mult = [0; C];
    for (r, m) in input_mult.iter_mut().enumerate() {
        let s = layout.f32_at(b, QTensor::InputWeightScale, r);
        *m = super::format::multiplier(s, 1.0, act(0)).unwrap_or(0);
    }
    let mut hidden_mult = [[0; C]; H];
    for (l, row) in hidden_mult.iter_mut().enumerate() {
        for (r, m) in row.iter_mut().enumerate() {
            let s = layout.f32_at(b, QTensor::HiddenWeightScale, l * C + r);
            *m = super::format::multiplier(s, act(l), act(l + 1)).unwrap_or(0);
        }
    }
    let mut output_scale = [0.0; D];
    for (d, o) in output_scale.iter_mut().enumerate() {
        *o = layout.f32_at(b, QTensor::OutWeightScale, d) * act(H);
    }
    let mut weights = [0.0; K];
    let mut means = [[0.0; D]; K];
    let mut scales = [[0.0; D]; K];
    for k in 0..K {
        weights[k] = layout.f32_at(b, QTensor::ComponentWeights, k);
        for d in 0..D {
            means[k][d] = layout.f32_at(b, QTensor::ComponentMeans, k * D + d);
            scales[k][d] = layout.f32_at(b, QTensor::ComponentScales, k * D + d);
        }
    }
    Ok(QuantModel {
        bytes,
        layout,
        input_mult,
        hidden_mult,
        output_scale,
        weights,
        means,
        scales,
    })
}

impl<S, const D: usize, const F: usize, const C: usize, const H: usize, const K: usize>
    QuantModel<S, D, F, C, H, K>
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
    /// layer's, then each hidden layer's.
    pub fn multipliers(&self) -> (&[i32; C], &[[i32; C]; H]) {
        (&self.input_mult, &self.hidden_mult)
    }

    /// The component table, when the file has one.
    pub fn component_table(&self) -> Option<Components<'_>> {
        if K == 0 {
            return None;
        }
        Some(Components::checked(
            D,
            &self.weights,
            self.means.as_flattened(),
            self.scales.as_flattened(),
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
        if steps == 0 {
            return Err(InferenceError::ZeroSteps);
        }
        let mut missing = None;
        solver.for_each_time(steps, |t| {
            if missing.is_none() && self.time_row(t).is_err() {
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

    fn tensor(&self, t: QTensor) -> &[u8] {
        self.layout.bytes(self.bytes.as_ref(), t)
    }

    /// The quantised features of configuration (or latent) `x`, in the kernel layout: a
    /// periodic joint's `sin` and `cos` from [`trig::sin_cos_q15`] (moved to the 8-bit grid for
    /// 8-bit activations); a limited joint's `tanh(y)` on the same grid and `y` divided by its
    /// `input.scale`, both rounded (`libm::roundf`) and clamped.
    pub fn features(&self, x: &[f32; D]) -> Activations<F> {
        let q = &self.layout.quant;
        let eight = q.act_bits == 8;
        let max = q.feature_max();
        // `max(-max).min(max)`: `Ord::clamp` would link a panic for `-max > max`.
        let round = |v: f32| (libm::roundf(v) as i32).max(-max).min(max) as i16;
        let mut out = Activations::ZERO;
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
            out.set(j, s);
            out.set(D + j, c);
        }
        out
    }

    /// The hidden activations after the input layer and every hidden layer, for tests and the
    /// trainer's calibration: `layers[0]` is the input layer's output, `layers[l + 1]` hidden
    /// layer `l`'s, each in natural order.
    pub fn activations(
        &self,
        x: &[f32; D],
        cond: &[f32],
        t: f32,
        mut layer: impl FnMut(usize, &[i16; C]),
    ) -> Result<SVector<f32, D>, InferenceError> {
        self.run(x, cond, t, Some(&mut layer))
    }

    /// The input layer from accumulators starting at `init`, into `h`.
    fn input_layer(&self, init: Init<'_, C>, feat: &Activations<F>, h: &mut Activations<C>) {
        let q = &self.layout.quant;
        let w = self.tensor(QTensor::InputWeight);
        let m = &self.input_mult;
        match (q.act_bits, q.folded) {
            #[cfg(feature = "act8")]
            (8, true) => dense::<F, C, 0, 127>(w, init, m, feat, h),
            #[cfg(feature = "act8")]
            (8, false) => dense::<F, C, -128, 127>(w, init, m, feat, h),
            // 16-bit activations (without feature `act8` the only width that decodes).
            (_, true) => dense::<F, C, 0, 32767>(w, init, m, feat, h),
            (_, false) => dense::<F, C, -32768, 32767>(w, init, m, feat, h),
        }
    }

    fn run(
        &self,
        x: &[f32; D],
        cond: &[f32],
        t: f32,
        mut layer: Option<LayerObserver<'_, C>>,
    ) -> Result<SVector<f32, D>, InferenceError> {
        if cond.len() != K {
            return Err(InferenceError::CondLength {
                expected: K,
                found: cond.len(),
            });
        }
        if !t.is_finite() || x.iter().chain(cond).any(|v| !v.is_finite()) {
            return Err(InferenceError::NonFinite);
        }
        let q = &self.layout.quant;
        let p = self.time_row(t)?;
        let feat = self.features(x);

        let table = self.tensor(QTensor::InputTable);
        let row = table.get(4 * p * C..4 * (p + 1) * C).unwrap_or(&[]);
        let columns = self.tensor(QTensor::InputComponents);
        let column = |k: usize| columns.get(4 * k * C..4 * (k + 1) * C).unwrap_or(&[]);
        // A one-hot code (what the sampler passes) adds its component's column exactly, in the
        // kernel; any other code is summed here, each nonzero entry scaling its column in f32.
        let one_hot = match cond.iter().position(|&c| c != 0.0) {
            None => Some(None),
            Some(k) if cond[k] == 1.0 && cond[k + 1..].iter().all(|&c| c == 0.0) => Some(Some(k)),
            Some(_) => None,
        };
        let mut ping = Activations::<C>::ZERO;
        let mut pong = Activations::<C>::ZERO;
        let (mut h, mut next) = (&mut ping, &mut pong);
        match one_hot {
            Some(None) => self.input_layer(Init::Bytes(row), &feat, h),
            Some(Some(k)) => self.input_layer(Init::Sum(row, column(k)), &feat, h),
            None => {
                let mut words = [0i32; C];
                for (r, a) in words.iter_mut().enumerate() {
                    *a = Init::<C>::Bytes(row).get(r);
                }
                for (k, &c) in cond.iter().enumerate() {
                    if c == 0.0 {
                        continue;
                    }
                    for (r, a) in words.iter_mut().enumerate() {
                        let v = Init::<C>::Bytes(column(k)).get(r);
                        let add = ((v as f32 * c) as i32).clamp(-MAX_TABLE, MAX_TABLE);
                        *a = a.wrapping_add(add);
                    }
                }
                self.input_layer(Init::Words(&words), &feat, h);
            }
        }
        if let Some(f) = layer.as_mut() {
            report(*f, 0, h);
        }

        let weights = self.tensor(QTensor::HiddenWeight);
        let biases = self.tensor(QTensor::HiddenBias);
        for (l, mult) in self.hidden_mult.iter().enumerate() {
            let bias = Init::Bytes(biases.get(4 * l * C..4 * (l + 1) * C).unwrap_or(&[]));
            let w = weights.get(l * C * C..(l + 1) * C * C).unwrap_or(&[]);
            if cfg!(feature = "act8") && q.act_bits == 8 {
                dense::<C, C, 0, 127>(w, bias, mult, h, next);
            } else {
                dense::<C, C, 0, 32767>(w, bias, mult, h, next);
            }
            core::mem::swap(&mut h, &mut next);
            if let Some(f) = layer.as_mut() {
                report(*f, l + 1, h);
            }
        }

        let mut out = [0i32; D];
        kernel::matvec::<C, D>(self.tensor(QTensor::OutWeight), h, &mut out);
        let bias = self.tensor(QTensor::OutBias);
        let mut v = SVector::<f32, D>::zeros();
        for (d, (vd, &o)) in v.iter_mut().zip(&out).enumerate() {
            *vd = o as f32 * self.output_scale[d] + f32::from_bits(word(bias, d));
        }
        if v.iter().all(|a| a.is_finite()) {
            Ok(v)
        } else {
            Err(InferenceError::NonFinite)
        }
    }
}

/// Hands a layer's output to `layer` in natural order (nothing to do for the sampler's calls).
fn report<const C: usize>(layer: &mut dyn FnMut(usize, &[i16; C]), i: usize, h: &Activations<C>) {
    let mut natural = [0i16; C];
    for (j, v) in natural.iter_mut().enumerate() {
        *v = h.get(j);
    }
    layer(i, &natural);
}

impl<S, const D: usize, const F: usize, const C: usize, const H: usize, const K: usize>
    VelocityField<D> for QuantModel<S, D, F, C, H, K>
where
    S: AsRef<[u8]>,
{
    /// One network evaluation in integers (see [`QuantModel`]).
    fn velocity(
        &self,
        x: &SVector<f32, D>,
        cond: &[f32],
        t: f32,
    ) -> Result<SVector<f32, D>, InferenceError> {
        self.run(&(*x).into(), cond, t, None)
    }

    fn components(&self) -> Option<Components<'_>> {
        self.component_table()
    }

    fn limits(&self) -> crate::limits::Limits {
        self.layout.quant.arch.limits
    }
}
