//! The collision screen: a small classifier of configurations that the sampler consults before
//! it hands a sample out, so that samples it predicts to collide are drawn again.
//!
//! A flow model's samples that collide sit in thin walls of the free space that the velocity
//! field smooths over; a classifier trained on labelled configurations of the same scene sees
//! those walls directly. [`Screen::sample`] draws a sample, asks the screen, and draws again
//! (up to the screen's candidate cap) while the screen's score is below its threshold. No
//! collision geometry is needed: the screen is a network of its own, carried in its own file
//! (format version 3, [`format`]), trained for a scene and usable with any model of that
//! scene's joint count (the `f32` one or its quantised file).
//!
//! The network: the configuration's features ([`ScreenFeatures`]: the periodic ones, `sin` of
//! every angle then `cos`, and on a chain those of the running sums of the angles too), a
//! linear map to `C` channels and the activation, `L` blocks of a `C x C` linear map and the
//! activation, and a linear map to one score, the logit of the probability that the
//! configuration is collision-free. Every product runs the model's kernels
//! ([`crate::model::dense`]), so the score has the same bits on every target.
//!
//! # Example
//! ```
//! use armflow_core::screen::{Screen, ScreenArch, ScreenFeatures};
//! use armflow_core::Activation;
//! let arch = ScreenArch { joints: 2, channels: 4, blocks: 1, features: ScreenFeatures::Periodic,
//!     activation: Activation::Relu,
//!     threshold: 0.0, candidates: 4 };
//! // Every weight zero, the output bias 1: the score is 1 everywhere, above the threshold 0.
//! let mut params = vec![0.0f32; arch.param_count()];
//! *params.last_mut().unwrap() = 1.0;
//! let screen: Screen<_, 2> = Screen::new(arch, params)?;
//! assert_eq!(screen.score(&[0.3, -1.0])?, 1.0);
//! assert!(screen.passes(&[0.3, -1.0])?);
//! # Ok::<(), Box<dyn core::error::Error>>(())
//! ```

mod features;
pub mod format;

pub use features::ScreenFeatures;

use crate::arch::{Activation, MAX_JOINTS};
use crate::error::{ArchError, DecodeError, InferenceError};
use crate::model::{VelocityField, dense};
use crate::sampler::Sampler;
use rand_core::Rng;

/// The widest screen the core evaluates: its two activation buffers live on the stack
/// (2 KB at this width).
pub const MAX_SCREEN_CHANNELS: u32 = 256;
/// The most hidden blocks a screen may have.
pub const MAX_SCREEN_BLOCKS: u32 = 16;
/// The most candidates a screened sample may draw.
pub const MAX_CANDIDATES: u32 = 256;

/// What a screen file declares: its sizes, its activation and how the sampler uses it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenArch {
    /// Joint count `D` of the configurations it scores (1 to [`MAX_JOINTS`]).
    pub joints: u32,
    /// Channels `C` of every hidden layer (1 to [`MAX_SCREEN_CHANNELS`]).
    pub channels: u32,
    /// Hidden `C x C` blocks `L` after the input layer (0 to [`MAX_SCREEN_BLOCKS`]).
    pub blocks: u32,
    /// What the input layer sees of a configuration.
    pub features: ScreenFeatures,
    /// The nonlinearity after the input layer and after each block.
    pub activation: Activation,
    /// The score at or above which a configuration passes (a logit: 0 is probability 1/2).
    pub threshold: f32,
    /// The most samples [`Screen::sample`] draws for one (1 to [`MAX_CANDIDATES`]); when none
    /// passes, the last is returned, marked as such.
    pub candidates: u32,
}

/// The role of each tensor a screen file holds, in file order (see [`ScreenArch::tensors`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ScreenTensor {
    /// `screen.in.weight`, `C x F` row-major: the input layer over the `F` features.
    InWeight,
    /// `screen.in.bias`, `C`.
    InBias,
    /// `screen.blocks.weight`, `L x C x C`, block 0 first.
    BlockWeights,
    /// `screen.blocks.bias`, `L x C`.
    BlockBiases,
    /// `screen.out.weight`, `C`: the score's row.
    OutWeight,
    /// `screen.out.bias`, `1`.
    OutBias,
}

impl ScreenTensor {
    /// The tensor's name, as decode errors and `armflow info` print it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::InWeight => "screen.in.weight",
            Self::InBias => "screen.in.bias",
            Self::BlockWeights => "screen.blocks.weight",
            Self::BlockBiases => "screen.blocks.bias",
            Self::OutWeight => "screen.out.weight",
            Self::OutBias => "screen.out.bias",
        }
    }
}

impl ScreenArch {
    /// Inputs of the input layer: [`ScreenFeatures::width`].
    pub const fn input_width(&self) -> usize {
        self.features.width(self.joints) as usize
    }

    /// Every tensor with its length, in file order.
    pub const fn tensors(&self) -> [(ScreenTensor, usize); 6] {
        let (c, l, f) = (
            self.channels as usize,
            self.blocks as usize,
            self.input_width(),
        );
        [
            (ScreenTensor::InWeight, c * f),
            (ScreenTensor::InBias, c),
            (ScreenTensor::BlockWeights, l * c * c),
            (ScreenTensor::BlockBiases, l * c),
            (ScreenTensor::OutWeight, c),
            (ScreenTensor::OutBias, 1),
        ]
    }

    /// Parameters in all, the length of a screen's storage.
    pub const fn param_count(&self) -> usize {
        let t = self.tensors();
        t[0].1 + t[1].1 + t[2].1 + t[3].1 + t[4].1 + t[5].1
    }

    /// Multiply-accumulates one score costs.
    pub const fn macs(&self) -> usize {
        let t = self.tensors();
        t[0].1 + t[2].1 + t[4].1
    }

    /// Where tensor `role` sits in the parameters.
    pub fn tensor_range(&self, role: ScreenTensor) -> core::ops::Range<usize> {
        let mut at = 0;
        for (r, len) in self.tensors() {
            if r == role {
                return at..at + len;
            }
            at += len;
        }
        at..at
    }

    /// Checks every field against the core's bounds.
    pub fn validate(&self) -> Result<(), ArchError> {
        let bad = |field, value| Err(ArchError::Unsupported { field, value });
        if !(1..=MAX_JOINTS).contains(&self.joints) {
            return bad("screen joint count", self.joints);
        }
        if !(1..=MAX_SCREEN_CHANNELS).contains(&self.channels) {
            return bad("screen channel count", self.channels);
        }
        if self.blocks > MAX_SCREEN_BLOCKS {
            return bad("screen block count", self.blocks);
        }
        if !(1..=MAX_CANDIDATES).contains(&self.candidates) {
            return bad("screen candidate count", self.candidates);
        }
        if !self.threshold.is_finite() {
            return Err(ArchError::NonFinite {
                tensor: "screen threshold",
                index: 0,
            });
        }
        Ok(())
    }

    /// Checks `params` against the architecture: the length, then every value finite.
    pub fn check_params(&self, params: &[f32]) -> Result<(), ArchError> {
        if params.len() != self.param_count() {
            return Err(ArchError::StorageSize {
                expected: self.param_count(),
                found: params.len(),
            });
        }
        let mut at = 0;
        for (role, len) in self.tensors() {
            if let Some(index) = params[at..at + len].iter().position(|v| !v.is_finite()) {
                return Err(ArchError::NonFinite {
                    tensor: role.name(),
                    index,
                });
            }
            at += len;
        }
        Ok(())
    }
}

/// A collision screen over parameter storage `S` (a `Vec<f32>` on a host, a borrowed or
/// `static` array on a device) for configurations of `D` joints.
#[derive(Clone, Debug)]
pub struct Screen<S, const D: usize> {
    arch: ScreenArch,
    params: S,
}

/// One screened sample: the configuration, how many candidates were drawn for it, and whether
/// the screen passed it (false only when all [`ScreenArch::candidates`] were refused; the last
/// is returned then).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Screened<const D: usize> {
    /// The configuration handed out.
    pub q: [f32; D],
    /// Candidates drawn for it, 1 to the screen's cap.
    pub candidates: u32,
    /// Whether its score reached the threshold.
    pub passed: bool,
}

impl<S: AsRef<[f32]>, const D: usize> Screen<S, D> {
    /// A screen over `params` (in [`ScreenArch::tensors`] order), after checking the
    /// architecture, `D` against its joint count, the length and every value.
    pub fn new(arch: ScreenArch, params: S) -> Result<Self, DecodeError> {
        arch.validate()?;
        if arch.joints as usize != D {
            return Err(DecodeError::ShapeMismatch {
                field: "screen joint count",
                expected: D as u32,
                found: arch.joints,
            });
        }
        arch.check_params(params.as_ref())?;
        Ok(Self { arch, params })
    }

    /// The architecture.
    pub const fn arch(&self) -> &ScreenArch {
        &self.arch
    }

    /// The parameters, in file order.
    pub fn params(&self) -> &[f32] {
        self.params.as_ref()
    }

    fn tensor(&self, role: ScreenTensor) -> &[f32] {
        self.params
            .as_ref()
            .get(self.arch.tensor_range(role))
            .unwrap_or(&[])
    }

    /// The score of configuration `q`: the logit of the probability that it is free. A
    /// non-finite angle or score is [`InferenceError::NonFinite`].
    pub fn score(&self, q: &[f32; D]) -> Result<f32, InferenceError> {
        if q.iter().any(|a| !a.is_finite()) {
            return Err(InferenceError::NonFinite);
        }
        const C: usize = MAX_SCREEN_CHANNELS as usize;
        let c = self.arch.channels as usize;
        let mut features = [0.0f32; 4 * MAX_JOINTS as usize];
        let width = self.arch.features.write(q, &mut features);
        let (mut h, mut z) = ([0.0f32; C], [0.0f32; C]);
        let (mut h, mut z) = (&mut h[..c], &mut z[..c]);
        let act = self.arch.activation;
        dense::dense_activated(
            self.tensor(ScreenTensor::InWeight),
            self.tensor(ScreenTensor::InBias),
            &features[..width],
            h,
            act,
        );
        let (weights, biases) = (
            self.tensor(ScreenTensor::BlockWeights),
            self.tensor(ScreenTensor::BlockBiases),
        );
        for l in 0..self.arch.blocks as usize {
            let w = weights.get(l * c * c..).unwrap_or(&[]);
            let b = biases.get(l * c..).unwrap_or(&[]);
            dense::dense_activated(w, b, h, z, act);
            core::mem::swap(&mut h, &mut z);
        }
        let mut score = [0.0f32];
        dense::dense(
            self.tensor(ScreenTensor::OutWeight),
            self.tensor(ScreenTensor::OutBias),
            h,
            &mut score,
        );
        if score[0].is_finite() {
            Ok(score[0])
        } else {
            Err(InferenceError::NonFinite)
        }
    }

    /// Whether `q`'s [`score`](Self::score) reaches the threshold.
    pub fn passes(&self, q: &[f32; D]) -> Result<bool, InferenceError> {
        Ok(self.score(q)? >= self.arch.threshold)
    }

    /// Draws screened samples: [`Sampler::sample`] from `rng` until the screen passes one, at
    /// most [`ScreenArch::candidates`] times. The generator sees exactly the draws of that many
    /// `sample` calls, so the host can draw the candidates in batches and pick the same ones.
    ///
    /// # Example
    /// ```
    /// # use armflow_core::{Activation, Arch, Features, Model, Solver, TimeConditioning, Limits};
    /// use armflow_core::rng::{Prng, SeedableRng};
    /// use armflow_core::screen::{Screen, ScreenArch, ScreenFeatures};
    /// use armflow_core::Sampler;
    /// # let arch = Arch { joints: 2, cond: 0, components: 0, features: Features::Periodic,
    /// #     channels: 8, blocks: 1, activation: Activation::Relu, residual: false,
    /// #     time: TimeConditioning::Embedding { dim: 4, scale: 10_000.0 },
    /// #     solver: Solver::Euler, steps: 4, limits: Limits::NONE, goal: None };
    /// # let model: Model<_, 2, 4, 8, 4, 1> = Model::new(arch, vec![0.01f32; 170])?;
    /// let sampler = Sampler::for_model(model.arch())?;
    /// // A screen that passes only configurations whose first angle is positive (its score is
    /// // 4 sin q1 when every other weight is zero).
    /// let sa = ScreenArch { joints: 2, channels: 1, blocks: 0,
    ///     features: ScreenFeatures::Periodic, activation: Activation::Relu,
    ///     threshold: 0.0, candidates: 32 };
    /// let mut p = vec![0.0f32; sa.param_count()];
    /// p[0] = 1.0; // channel 0 = relu(sin q1)
    /// p[5] = 4.0; // score = 4 channel 0
    /// let screen: Screen<_, 2> = Screen::new(sa, p)?;
    /// let s = screen.sample(&sampler, &model, &mut Prng::seed_from_u64(3), &[])?;
    /// assert!(s.passed && s.q[0] > 0.0 && s.candidates >= 1);
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    pub fn sample<V, R>(
        &self,
        sampler: &Sampler,
        field: &V,
        rng: &mut R,
        cond: &[f32],
    ) -> Result<Screened<D>, InferenceError>
    where
        V: VelocityField<D> + ?Sized,
        R: Rng + ?Sized,
    {
        let mut candidates = 0;
        loop {
            let q = sampler.sample(field, rng, cond)?;
            candidates += 1;
            let passed = self.passes(&q)?;
            if passed || candidates >= self.arch.candidates {
                return Ok(Screened {
                    q,
                    candidates,
                    passed,
                });
            }
        }
    }

    /// Picks screened samples out of candidates already drawn in [`Sampler::sample`] order
    /// (`candidates`, `D` values each): the same choice [`sample`](Self::sample) makes, one
    /// sample at a time. Returns the index of the candidate handed out for each sample and
    /// whether it passed, through `pick`, until `pick` returns `false` or the candidates run
    /// out; returns how many candidates were used by the samples it completed.
    ///
    /// A host draws and integrates the candidates in batches and calls this; a sample whose
    /// candidates run past the end is not completed (draw more and call again from the
    /// returned position).
    pub fn pick(
        &self,
        candidates: &[f32],
        mut pick: impl FnMut(usize, bool) -> bool,
    ) -> Result<usize, InferenceError> {
        let (mut used, mut tried) = (0, 0u32);
        for (i, q) in candidates.chunks_exact(D).enumerate() {
            let mut x = [0.0f32; D];
            x.copy_from_slice(q);
            tried += 1;
            let passed = self.passes(&x)?;
            if passed || tried >= self.arch.candidates {
                used = i + 1;
                tried = 0;
                if !pick(i, passed) {
                    break;
                }
            }
        }
        Ok(used)
    }
}
