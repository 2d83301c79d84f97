//! What decides a training run: the recipe with the shipped defaults, and the mixture table a
//! run trains with.

use armflow_core::{Activation, Arch, Features, Limits, Solver, TimeConditioning};

/// Hidden width of the one-Gaussian preset (a model without a component table).
pub const PRESET_CHANNELS: u32 = 48;
/// Hidden width of the mixture preset: narrower than [`PRESET_CHANNELS`] so that the
/// component inputs (`K x C` weights) still leave the file within 32 KiB up to 8 joints and 32
/// components (measured: quality at 40 channels matches 48 on the seed scene).
pub const MIXTURE_CHANNELS: u32 = 40;
/// Hidden width of arms of more than two joints, with or without a component table: the knee
/// of the capacity curve (`BENCHMARKS.md`, "Capacity": at 200,000 configurations, 96 x 3 with
/// 60,000 steps gave four-link 87.1% free at 8 evaluations, against 80.0% for the 40 x 3
/// shipped before and 87.2% for 192 x 3 with 20,000, the Panda 89.0% against 81.7% and 89.0%).
pub const WIDE_CHANNELS: u32 = 96;
/// Hidden blocks of the presets.
pub const PRESET_BLOCKS: u32 = 3;
/// Time-embedding width used in training (baked into a table at export).
pub const PRESET_EMBEDDING: u32 = 32;

/// The defaults of a training run that depend on the arm: its width, data and steps.
///
/// Two joints (the planar scenes, the seed's among them): the narrow presets, 60,000
/// configurations, 100,000 steps. More joints: [`WIDE_CHANNELS`] with or without a component
/// table, 200,000 configurations, 60,000 steps: their free rate rose with width and data up to
/// there and little beyond (eight-link's not at all), and the network stays within 64 KiB in
/// int8 up to 8 joints and 32 components.
///
/// # Example
/// ```
/// use armflow_trainer::train::Preset;
/// assert_eq!(Preset::for_joints(2).channels, 48);
/// assert_eq!(Preset::for_joints(7).data, 200_000);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Preset {
    /// Hidden width of a model without a component table.
    pub channels: u32,
    /// Hidden width of a mixture model.
    pub mixture_channels: u32,
    /// Collision-free configurations to train on.
    pub data: usize,
    /// Optimiser steps.
    pub steps: usize,
}

impl Preset {
    /// The preset of an arm of `joints` joints.
    pub const fn for_joints(joints: usize) -> Self {
        if joints <= 2 {
            Self {
                channels: PRESET_CHANNELS,
                mixture_channels: MIXTURE_CHANNELS,
                data: 60_000,
                steps: 100_000,
            }
        } else {
            Self {
                channels: WIDE_CHANNELS,
                mixture_channels: WIDE_CHANNELS,
                data: 200_000,
                steps: 60_000,
            }
        }
    }
}

/// Everything that decides a training run, with the shipped defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Recipe {
    /// Hidden width of a model without a component table.
    pub channels: u32,
    /// Hidden width of a mixture model (its `K x C` component inputs need a narrower network
    /// to stay within 32 KiB).
    pub mixture_channels: u32,
    /// Hidden blocks.
    pub blocks: u32,
    /// Time-embedding width used in training (baked into a table at export).
    pub embedding: u32,
    /// Hidden nonlinearity.
    pub activation: Activation,
    /// Residual blocks.
    pub residual: bool,
    /// A block variant the core's format does not hold (FiLM, normalisation), for the
    /// architecture measurement; a run with one cannot export weights
    /// ([`train_field`](super::train_field) trains it).
    pub variant: super::net::Variant,
    /// Optimiser steps.
    pub steps: usize,
    /// Pairs per step.
    pub batch: usize,
    /// Peak learning rate.
    pub lr: f64,
    /// Linear warm-up steps before the cosine decay.
    pub warmup: usize,
    /// The learning rate decays to `lr * min_lr_frac`.
    pub min_lr_frac: f64,
    /// `AdamW` weight decay.
    pub weight_decay: f64,
    /// EMA decay of the exported weights (0 disables the EMA).
    pub ema: f64,
    /// Exact OT assignment within chunks of this many pairs (0 or 1: independent pairing).
    pub ot_chunk: usize,
    /// Pair noise with the nearest periodic image of each configuration (on periodic joints).
    pub torus: bool,
    /// The arm's joint limits: limited joints train on their `tanh` latent, with a straight
    /// path, and the exported file declares them.
    pub limits: Limits,
    /// Solver the exported time table is baked for.
    pub solver: Solver,
    /// Steps the exported time table is baked for.
    pub solver_steps: u32,
    /// Seed of every random draw.
    pub seed: u64,
    /// Steps between two points of the loss curve.
    pub log_every: usize,
    /// Train the field at `t = 0` only: for a model sampled by one Euler step, `x0 + v(x0, 0)`,
    /// on a coupling made by a teacher ([`crate::reflow`]); fresh noise would regress every
    /// start onto the data's mean.
    pub one_step: bool,
    /// The weight of a pose loss beside the flow-matching loss (0: none): for a one-step goal
    /// model, the squared error of where each row's sample lands against its goal (the
    /// position in units of the arm's reach, the rotation in radians times
    /// [`pose_rotation`](Self::pose_rotation)), through the arm's Jacobian.
    pub pose_loss: f32,
    /// The rotation's weight within the pose loss.
    pub pose_rotation: f32,
    /// Configurations at the end of the data kept out of training: after it, the loss on them
    /// is measured beside the loss on as many training configurations ([`HeldOut`]).
    ///
    /// [`HeldOut`]: super::HeldOut
    pub held_out: usize,
}

/// The component table a mixture model is trained with: every configuration's component and
/// the table (`k` components, the conditioning width).
#[derive(Clone, Debug, PartialEq)]
pub struct Mixture {
    /// Components in the exported table (the one-hot width).
    pub k: usize,
    /// The component of each training configuration.
    pub labels: Vec<u32>,
    /// `k` weights, summing to 1.
    pub weights: Vec<f32>,
    /// `k x D` centres.
    pub means: Vec<f32>,
    /// `k x D` noise scales.
    pub scales: Vec<f32>,
}

impl Mixture {
    /// The table of `p`, one component per part.
    pub fn of(p: &crate::components::Partition) -> Self {
        Self {
            k: p.k,
            labels: p.labels.clone(),
            weights: p.weights.clone(),
            means: p.means.clone(),
            scales: p.scales.clone(),
        }
    }
}

impl Default for Recipe {
    /// The recipe `armflow train` runs by default on a two-joint arm ([`Preset::for_joints`]
    /// gives the sizes of longer arms; see the README for the commands that made the shipped
    /// weights).
    fn default() -> Self {
        let preset = Preset::for_joints(2);
        Self {
            channels: preset.channels,
            mixture_channels: preset.mixture_channels,
            blocks: PRESET_BLOCKS,
            embedding: PRESET_EMBEDDING,
            activation: Activation::Relu,
            residual: false,
            variant: super::net::Variant {
                film: false,
                norm: false,
            },
            steps: preset.steps,
            batch: 256,
            lr: 3e-3,
            warmup: 500,
            min_lr_frac: 0.01,
            weight_decay: 1e-4,
            ema: 0.0,
            ot_chunk: 512,
            torus: true,
            limits: Limits::NONE,
            solver: Solver::Midpoint,
            solver_steps: 4,
            seed: 0,
            log_every: 100,
            held_out: 0,
            one_step: false,
            pose_loss: 0.0,
            pose_rotation: 0.05,
        }
    }
}

impl Recipe {
    /// The architecture this recipe trains for `joints` joints and `components` mixture
    /// components (0: one Gaussian), time still embedded.
    pub fn arch(&self, joints: usize, components: usize) -> Arch {
        Arch {
            joints: joints as u32,
            cond: components as u32,
            components: components as u32,
            features: Features::Periodic,
            channels: if components > 0 {
                self.mixture_channels
            } else {
                self.channels
            },
            blocks: self.blocks,
            activation: self.activation,
            residual: self.residual,
            time: TimeConditioning::Embedding {
                dim: self.embedding,
                scale: 10_000.0,
            },
            solver: self.solver,
            steps: self.solver_steps,
            limits: self.limits,
            goal: None,
        }
    }

    /// Which of `joints` joints take the torus path: every joint without a limit, when
    /// [`torus`](Self::torus) is on.
    pub fn periodic(&self, joints: usize) -> Vec<bool> {
        (0..joints)
            .map(|j| self.torus && !self.limits.is_limited(j))
            .collect()
    }

    /// The learning rate at `step`: linear warm-up, then cosine decay.
    pub fn lr_at(&self, step: usize) -> f64 {
        if step < self.warmup {
            return self.lr * (step + 1) as f64 / self.warmup as f64;
        }
        let span = self.steps.saturating_sub(self.warmup).max(1) as f64;
        let p = (step - self.warmup) as f64 / span;
        let cos = 0.5 * (1.0 + (std::f64::consts::PI * p).cos());
        self.lr * (self.min_lr_frac + (1.0 - self.min_lr_frac) * cos)
    }
}
