//! How a quantised model holds its sizes: fixed at compile time ([`Fixed`], what firmware
//! links) or read from the file at run time ([`Dyn`], what host tools use), with what the
//! decoder derives for each (requantisation multipliers, the component table) and the
//! activation buffers of one evaluation.
//!
//! Both run the same integer kernels on slices ([`armflow_dsp::portable`]; a [`Fixed`] shape
//! on a Cortex-M4 the assembly with the same bits), so a file gives the same samples
//! whichever way its model holds its sizes.
//!
//! # Example
//! ```
//! use armflow_core::quant::{self, Dyn, Fixed, QuantShape};
//! let bytes = include_bytes!("../../../weights/two-link.int8.postcard");
//! let q = quant::validate(bytes)?.quant;
//! assert_eq!(Dyn::of(&q)?.channels(), 40);
//! assert!(Fixed::<4, 40, 2, 4>::of(&q).is_ok());
//! assert!(Fixed::<4, 40, 3, 4>::of(&q).is_err());
//! # Ok::<(), armflow_core::DecodeError>(())
//! ```

use super::format::QuantArch;
use super::kernel::{Activations, Init, MAX_WIDTH, dense, dense_fixed, matvec, matvec_fixed};
use crate::arch::{MAX_BLOCKS, MAX_COMPONENTS};
use crate::error::DecodeError;
use crate::model::shape::{fits, within};
use core::fmt::Debug;

/// `i32`s or `f32`s in one contiguous run: what a quantised model keeps per channel.
pub trait Run<T>: Clone + Debug {
    /// The values.
    fn values(&self) -> &[T];
    /// The values, to fill in.
    fn values_mut(&mut self) -> &mut [T];
}

impl<T: Clone + Debug, const N: usize> Run<T> for [T; N] {
    fn values(&self) -> &[T] {
        self
    }
    fn values_mut(&mut self) -> &mut [T] {
        self
    }
}

impl<T: Clone + Debug, const C: usize, const H: usize> Run<T> for [[T; C]; H] {
    fn values(&self) -> &[T] {
        self.as_flattened()
    }
    fn values_mut(&mut self) -> &mut [T] {
        self.as_flattened_mut()
    }
}

impl<T: Clone + Debug, const N: usize> Run<T> for heapless::Vec<T, N> {
    fn values(&self) -> &[T] {
        self
    }
    fn values_mut(&mut self) -> &mut [T] {
        self
    }
}

/// The sizes of a quantised network, what the decoder derives per channel and component, and
/// the buffers one evaluation works in.
///
/// Implemented by [`Fixed`] and [`Dyn`] only.
pub trait QuantShape: Copy + Debug + sealed::Sealed {
    /// `C` multipliers: the input layer's.
    type Channels: Run<i32>;
    /// `C` wide sums: the input layer's conditioning terms, added exactly.
    type Wide: Run<i64>;
    /// `H x C` multipliers: the hidden layers', layer 0 first.
    type Hidden: Run<i32>;
    /// `K` component weights.
    type Weights: Run<f32>;
    /// `K` rows of `D`: the component centres or scales.
    type Table<const D: usize>: Run<[f32; D]>;
    /// Activations of the features (at least `F`, the first `F` used).
    type FeatureBuf: AsRef<[i16]> + AsMut<[i16]>;
    /// Activations of one hidden layer (at least `C`, the first `C` used).
    type HiddenBuf: AsRef<[i16]> + AsMut<[i16]>;

    /// The shape of `q`, or [`DecodeError::ShapeMismatch`] when it does not fit this type.
    fn of(q: &QuantArch) -> Result<Self, DecodeError>;
    /// Quantised features `F`.
    fn features(&self) -> usize;
    /// Channels `C`.
    fn channels(&self) -> usize;
    /// Hidden `C x C` layers `H`.
    fn hidden(&self) -> usize;
    /// Mixture components `K` (0 without a table).
    fn components(&self) -> usize;
    /// `C` zeros.
    fn channels_zero(&self) -> Self::Channels;
    /// `C` wide zeros.
    fn wide_zero(&self) -> Self::Wide;
    /// `H x C` zeros.
    fn hidden_zero(&self) -> Self::Hidden;
    /// `K` zeros.
    fn weights_zero(&self) -> Self::Weights;
    /// `K` rows of zeros.
    fn table_zero<const D: usize>(&self) -> Self::Table<D>;
    /// Zero feature activations.
    fn feature_buf(&self) -> Self::FeatureBuf;
    /// Zero hidden activations.
    fn hidden_buf(&self) -> Self::HiddenBuf;
    /// The input layer: [`dense`](super::kernel::dense) of the features into `out`, clamped
    /// into `[LO, HI]` (for a [`Fixed`] shape the fixed-size kernel, the assembly on a
    /// Cortex-M4).
    fn dense_input<const LO: i32, const HI: i32>(
        &self,
        w: &[u8],
        init: Init<'_>,
        mult: &[i32],
        x: &Self::FeatureBuf,
        out: &mut Self::HiddenBuf,
    );
    /// A hidden layer: as [`dense_input`](Self::dense_input), from the previous layer.
    fn dense_hidden<const LO: i32, const HI: i32>(
        &self,
        w: &[u8],
        init: Init<'_>,
        mult: &[i32],
        x: &Self::HiddenBuf,
        out: &mut Self::HiddenBuf,
    );
    /// The output layer's accumulators: [`matvec`](super::kernel::matvec) into `acc`.
    fn matvec_output<const D: usize>(&self, w: &[u8], x: &Self::HiddenBuf, acc: &mut [i32; D]);
}

mod sealed {
    pub trait Sealed {}
    impl<const F: usize, const C: usize, const H: usize, const K: usize> Sealed
        for super::Fixed<F, C, H, K>
    {
    }
    impl Sealed for super::Dyn {}
}

/// A quantised shape fixed at compile time: `F` features, `C` channels, `H` hidden layers, `K`
/// components (0 without a table); every buffer is an array of its own length.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Fixed<const F: usize, const C: usize, const H: usize, const K: usize>;

impl<const F: usize, const C: usize, const H: usize, const K: usize> QuantShape
    for Fixed<F, C, H, K>
{
    type Channels = [i32; C];
    type Wide = [i64; C];
    type Hidden = [[i32; C]; H];
    type Weights = [f32; K];
    type Table<const D: usize> = [[f32; D]; K];
    type FeatureBuf = Activations<F>;
    type HiddenBuf = Activations<C>;

    fn of(q: &QuantArch) -> Result<Self, DecodeError> {
        fits("features", F, q.features())?;
        fits("channels", C, q.arch.channels)?;
        fits("hidden layers", H, q.hidden())?;
        fits("components", K, q.arch.components)?;
        Ok(Self)
    }
    #[inline(always)]
    fn features(&self) -> usize {
        F
    }
    #[inline(always)]
    fn channels(&self) -> usize {
        C
    }
    #[inline(always)]
    fn hidden(&self) -> usize {
        H
    }
    #[inline(always)]
    fn components(&self) -> usize {
        K
    }
    fn channels_zero(&self) -> [i32; C] {
        [0; C]
    }
    fn wide_zero(&self) -> [i64; C] {
        [0; C]
    }
    fn hidden_zero(&self) -> [[i32; C]; H] {
        [[0; C]; H]
    }
    fn weights_zero(&self) -> [f32; K] {
        [0.0; K]
    }
    fn table_zero<const D: usize>(&self) -> [[f32; D]; K] {
        [[0.0; D]; K]
    }
    #[inline(always)]
    fn feature_buf(&self) -> Activations<F> {
        Activations::ZERO
    }
    #[inline(always)]
    fn hidden_buf(&self) -> Activations<C> {
        Activations::ZERO
    }
    #[inline(always)]
    fn dense_input<const LO: i32, const HI: i32>(
        &self,
        w: &[u8],
        init: Init<'_>,
        mult: &[i32],
        x: &Activations<F>,
        out: &mut Activations<C>,
    ) {
        match <&[i32; C]>::try_from(mult) {
            Ok(m) => dense_fixed::<F, C, LO, HI>(w, init, m, &x.0, &mut out.0),
            Err(_) => dense(w, init, mult, &x.0, &mut out.0, LO, HI),
        }
    }
    #[inline(always)]
    fn dense_hidden<const LO: i32, const HI: i32>(
        &self,
        w: &[u8],
        init: Init<'_>,
        mult: &[i32],
        x: &Activations<C>,
        out: &mut Activations<C>,
    ) {
        match <&[i32; C]>::try_from(mult) {
            Ok(m) => dense_fixed::<C, C, LO, HI>(w, init, m, &x.0, &mut out.0),
            Err(_) => dense(w, init, mult, &x.0, &mut out.0, LO, HI),
        }
    }
    #[inline(always)]
    fn matvec_output<const D: usize>(&self, w: &[u8], x: &Activations<C>, acc: &mut [i32; D]) {
        matvec_fixed::<C, D>(w, &x.0, acc);
    }
}

/// A quantised shape read from the file at run time: any file [`validate`](super::validate)
/// accepts. What the decoder derives lives in `heapless::Vec`s of the format's largest sizes
/// (66 KB of multipliers for [`MAX_WIDTH`] channels and [`MAX_BLOCKS`] layers, filled to the
/// file's), the activations in [`MAX_WIDTH`]-wide buffers: sizes for a host, not a
/// microcontroller, which links a [`Fixed`] shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dyn {
    features: u32,
    channels: u32,
    hidden: u32,
    components: u32,
}

/// Multipliers a [`Dyn`] shape can hold: every hidden layer of the widest file.
const MAX_HIDDEN_MULT: usize = MAX_WIDTH * MAX_BLOCKS as usize;

fn zeros<T: Clone, const N: usize>(n: usize, v: T) -> heapless::Vec<T, N> {
    let mut out = heapless::Vec::new();
    // `n <= N` for every validated file ([`Dyn::of`] checks it).
    let _ = out.resize(n.min(N), v);
    out
}

impl QuantShape for Dyn {
    type Channels = heapless::Vec<i32, MAX_WIDTH>;
    type Wide = heapless::Vec<i64, MAX_WIDTH>;
    type Hidden = heapless::Vec<i32, MAX_HIDDEN_MULT>;
    type Weights = heapless::Vec<f32, { MAX_COMPONENTS as usize }>;
    type Table<const D: usize> = heapless::Vec<[f32; D], { MAX_COMPONENTS as usize }>;
    type FeatureBuf = Activations<MAX_WIDTH>;
    type HiddenBuf = Activations<MAX_WIDTH>;

    fn of(q: &QuantArch) -> Result<Self, DecodeError> {
        // `QuantArch::validate` bounds features and channels by MAX_WIDTH, layers by
        // MAX_BLOCKS and components by MAX_COMPONENTS: every file that checks fits.
        Ok(Self {
            features: within("feature count (quantised)", q.features(), MAX_WIDTH)?,
            channels: within("channel count (quantised)", q.arch.channels, MAX_WIDTH)?,
            hidden: within("hidden layers (quantised)", q.hidden(), MAX_BLOCKS as usize)?,
            components: q.arch.components,
        })
    }
    #[inline(always)]
    fn features(&self) -> usize {
        self.features as usize
    }
    #[inline(always)]
    fn channels(&self) -> usize {
        self.channels as usize
    }
    #[inline(always)]
    fn hidden(&self) -> usize {
        self.hidden as usize
    }
    #[inline(always)]
    fn components(&self) -> usize {
        self.components as usize
    }
    fn channels_zero(&self) -> Self::Channels {
        zeros(self.channels(), 0)
    }
    fn wide_zero(&self) -> Self::Wide {
        zeros(self.channels(), 0)
    }
    fn hidden_zero(&self) -> Self::Hidden {
        zeros(self.hidden() * self.channels(), 0)
    }
    fn weights_zero(&self) -> Self::Weights {
        zeros(self.components(), 0.0)
    }
    fn table_zero<const D: usize>(&self) -> Self::Table<D> {
        zeros(self.components(), [0.0; D])
    }
    #[inline(always)]
    fn feature_buf(&self) -> Activations<MAX_WIDTH> {
        Activations::ZERO
    }
    #[inline(always)]
    fn hidden_buf(&self) -> Activations<MAX_WIDTH> {
        Activations::ZERO
    }
    #[inline(always)]
    fn dense_input<const LO: i32, const HI: i32>(
        &self,
        w: &[u8],
        init: Init<'_>,
        mult: &[i32],
        x: &Activations<MAX_WIDTH>,
        out: &mut Activations<MAX_WIDTH>,
    ) {
        let (f, c) = (self.features(), self.channels());
        let x = x.0.get(..f).unwrap_or(&[]);
        let out = out.0.get_mut(..c).unwrap_or(&mut []);
        dense(w, init, mult, x, out, LO, HI);
    }
    #[inline(always)]
    fn dense_hidden<const LO: i32, const HI: i32>(
        &self,
        w: &[u8],
        init: Init<'_>,
        mult: &[i32],
        x: &Activations<MAX_WIDTH>,
        out: &mut Activations<MAX_WIDTH>,
    ) {
        let c = self.channels();
        let x = x.0.get(..c).unwrap_or(&[]);
        let out = out.0.get_mut(..c).unwrap_or(&mut []);
        dense(w, init, mult, x, out, LO, HI);
    }
    #[inline(always)]
    fn matvec_output<const D: usize>(
        &self,
        w: &[u8],
        x: &Activations<MAX_WIDTH>,
        acc: &mut [i32; D],
    ) {
        matvec(w, x.0.get(..self.channels()).unwrap_or(&[]), acc);
    }
}
