//! The quantised model: `i8` weights with per-output-channel scales, `i32` accumulation and
//! `i16` activations on an 8- or 16-bit grid, run in place from the bytes of a weight file of
//! format version 2, as TensorFlow Lite Micro and CMSIS-NN run theirs.
//!
//! The trainer's `armflow quantize` turns an `f32` model into one: it folds the first hidden
//! block into the input layer (no nonlinearity lies between them, so `W_0 (W_in f + b_in +
//! time(t)) + b_0` is one linear map of the features plus a per-time row and a per-component
//! column, which saves a `C x C` product per evaluation), calibrates the activations' ranges on
//! the model's own trajectories and rounds everything onto the integer grids. The sampler drives
//! a [`QuantModel`] exactly as it drives an `f32` [`Model`](crate::Model): the noise, the
//! component draw and the ODE state stay `f32`, only the network is integer.
//!
//! | module | holds |
//! |---|---|
//! | [`kernel`] | the integer kernel (`armflow-dsp`'s: the portable one, or its Cortex-M4 assembly), requantisation, the activation layout |
//! | `shape` | how a model holds its sizes: [`Fixed`] at compile time, [`Dyn`] from the file |
//! | [`trig`] | the integer sine the periodic features are computed with |
//! | [`format`] | the version-2 file: checking it in place (no heap) |
//! | `params` | the parameters in memory and the encoder (feature `alloc`) |
//!
//! Every result is exact integer arithmetic from the features to the output layer's
//! accumulators, so a file, a seed and a step count give the same bits on every target, with
//! either kernel.
//!
//! # Example
//! ```
//! use armflow_core::{quant, rng::{Prng, SeedableRng}, Sampler};
//! let bytes = include_bytes!("../../../weights/two-link.int8.postcard");
//! // 2 joints, 4 features, 40 channels, 2 hidden layers (3 blocks, one folded), 4 components.
//! let model: quant::QuantModel<_, 2, 4, 40, 2, 4> = quant::decode(&bytes[..])?;
//! assert!(bytes.len() <= 8 * 1024);
//! let sampler = Sampler::for_model(model.arch())?;
//! let q: [f32; 2] = sampler.sample(&model, &mut Prng::seed_from_u64(7), &[])?;
//! assert!(q.iter().all(|a| a.is_finite()));
//! # Ok::<(), Box<dyn core::error::Error>>(())
//! ```

pub mod format;
pub mod kernel;
mod model;
#[cfg(feature = "alloc")]
mod params;
mod shape;
pub mod trig;

pub use format::{Layout, QTensor, QuantArch, multiplier, validate};
pub use model::{Conditioned, DynQuantModel, QuantInner, QuantModel, decode};
#[cfg(feature = "alloc")]
pub use params::{QuantParams, encode};
pub use shape::{Dyn, Fixed, QuantShape, Run};
