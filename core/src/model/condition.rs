//! Fixing a field's conditioning inputs for a run of evaluations: [`Condition`], and
//! [`Appended`], the plain way of doing it for a field with nothing to save.

use super::{Velocity, VelocityField};
use crate::arch::MAX_COND;
use crate::error::InferenceError;
use crate::mixture::Components;
use nalgebra::SVector;

/// A velocity field whose caller's conditioning inputs (those after a component's code: a
/// goal's encoding, say) can be fixed for many evaluations, as a reach request fixes its goal
/// for all its candidates.
///
/// [`condition`](Self::condition) gives a field that takes only the component's code (empty
/// for a model without a table) and gives this field's velocities, bit for bit, for the code
/// followed by the fixed inputs; it does once what it can: the quantised model sums the fixed
/// inputs' terms of its input layer there ([`Conditioned`](crate::quant::Conditioned)), an
/// `f32` model only keeps a copy ([`Appended`]: its sums run in the file's order, so that
/// its bits stay those of the single path).
///
/// # Example
/// ```
/// use armflow_core::{format, rng::{Prng, SeedableRng}, Condition, DynModel, Sampler};
/// let bytes = include_bytes!("../../../weights/panda-shelf.pose.postcard");
/// let arch = format::read_header(bytes)?.arch;
/// let model: DynModel<_, 7> = format::decode(bytes, vec![0.0; arch.param_count()])?;
/// let cond = [0.3f32, 0.1, 0.4, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
/// let sampler = Sampler::for_model(model.arch())?;
/// let fixed = model.condition(&cond)?;
/// let a: [f32; 7] = sampler.sample(&model, &mut Prng::seed_from_u64(5), &cond)?;
/// let b: [f32; 7] = sampler.sample(&fixed, &mut Prng::seed_from_u64(5), &[])?;
/// assert_eq!(a, b);
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
pub trait Condition<const D: usize>: VelocityField<D> {
    /// The field with its inputs fixed.
    type Fixed<'a>: VelocityField<D>
    where
        Self: 'a;

    /// This field with the caller's conditioning inputs fixed to `cond`.
    ///
    /// # Errors
    /// [`InferenceError::CondLength`] when `cond` is not the field's conditioning width less
    /// its component count, [`InferenceError::NonFinite`] for a non-finite value.
    fn condition(&self, cond: &[f32]) -> Result<Self::Fixed<'_>, InferenceError>;
}

/// A field with a copy of fixed conditioning inputs, appended after the code it is given at
/// each evaluation (built on the stack): the same inputs, so the same bits, as calling the
/// field with them.
#[derive(Clone, Debug)]
pub struct Appended<'a, V: ?Sized> {
    field: &'a V,
    cond: heapless::Vec<f32, { MAX_COND as usize }>,
}

/// Fixed conditioning inputs, checked: `width` values (at most [`MAX_COND`]), all finite.
///
/// # Errors
/// As [`Condition::condition`].
pub(crate) fn fixed_inputs(
    cond: &[f32],
    width: usize,
) -> Result<heapless::Vec<f32, { MAX_COND as usize }>, InferenceError> {
    let wrong = InferenceError::CondLength {
        expected: width,
        found: cond.len(),
    };
    if cond.len() != width {
        return Err(wrong);
    }
    if cond.iter().any(|v| !v.is_finite()) {
        return Err(InferenceError::NonFinite);
    }
    heapless::Vec::from_slice(cond).map_err(|_| wrong)
}

/// Calls `f` with `head` followed by `tail` (on the stack, at most [`MAX_COND`] values; `head`
/// itself when `tail` is empty).
///
/// # Errors
/// [`InferenceError::CondLength`] when the two are longer than [`MAX_COND`], else `f`'s.
pub(crate) fn with_joined<R>(
    head: &[f32],
    tail: &[f32],
    f: impl FnOnce(&[f32]) -> Result<R, InferenceError>,
) -> Result<R, InferenceError> {
    if tail.is_empty() {
        return f(head);
    }
    let width = head.len() + tail.len();
    let mut full = [0.0f32; MAX_COND as usize];
    let Some(slots) = full.get_mut(..width) else {
        return Err(InferenceError::CondLength {
            expected: MAX_COND as usize,
            found: width,
        });
    };
    let (h, t) = slots.split_at_mut(head.len());
    h.copy_from_slice(head);
    t.copy_from_slice(tail);
    f(slots)
}

impl<'a, V: ?Sized> Appended<'a, V> {
    /// `field` with `cond` appended to its conditioning inputs; checks that `cond` is finite
    /// and that it is `width` values (at most [`MAX_COND`]).
    ///
    /// # Errors
    /// As [`Condition::condition`].
    pub fn new(field: &'a V, cond: &[f32], width: usize) -> Result<Self, InferenceError> {
        Ok(Self {
            field,
            cond: fixed_inputs(cond, width)?,
        })
    }
}

impl<V: VelocityField<D> + ?Sized, const D: usize> VelocityField<D> for Appended<'_, V> {
    /// The field's velocity for `code` followed by the fixed inputs.
    fn velocity(&self, x: &SVector<f32, D>, code: &[f32], t: f32) -> Velocity<D> {
        with_joined(code, &self.cond, |full| self.field.velocity(x, full, t))
    }

    fn components(&self) -> Option<Components<'_>> {
        self.field.components()
    }

    fn limits(&self) -> crate::limits::Limits {
        self.field.limits()
    }
}
