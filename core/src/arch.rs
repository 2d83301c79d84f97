//! The architecture a weight file declares: shapes, options and solver defaults.

use crate::error::ArchError;
use crate::limits::Limits;
use crate::solver::Solver;

/// How joint angles are presented to the network.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Features {
    /// The angles themselves (the write-up's choice): `D` inputs.
    Raw,
    /// `sin` of every angle, then `cos` of every angle: `2D` inputs, periodic on the torus.
    Periodic,
}

impl Features {
    /// The code stored in a weight file's header.
    pub const fn code(self) -> u8 {
        match self {
            Self::Raw => 0,
            Self::Periodic => 1,
        }
    }

    /// The feature kind for a header code.
    pub const fn from_code(code: u8) -> Option<Self> {
        match code {
            0 => Some(Self::Raw),
            1 => Some(Self::Periodic),
            _ => None,
        }
    }

    /// A lower-case name: `raw`, `periodic`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Raw => "raw",
            Self::Periodic => "periodic",
        }
    }

    /// Inputs the features of a `joints`-joint configuration take.
    pub const fn width(self, joints: u32) -> u32 {
        match self {
            Self::Raw => joints,
            Self::Periodic => 2 * joints,
        }
    }

    /// Writes the features of configuration `x` into the front of `out` and returns how many
    /// were written: [`width`](Self::width) of them, or none when `out` is shorter than that.
    /// The model and the trainer both call this, so they see the same bits.
    ///
    /// # Example
    /// ```
    /// use armflow_core::Features;
    /// let mut f = [9.0f32; 5];
    /// assert_eq!(Features::Periodic.write(&[0.0, core::f32::consts::FRAC_PI_2], &mut f), 4);
    /// assert_eq!(f, [0.0, 1.0, 1.0, libm::cosf(core::f32::consts::FRAC_PI_2), 9.0]);
    /// ```
    pub fn write(self, x: &[f32], out: &mut [f32]) -> usize {
        let d = x.len();
        let width = self.width(d as u32) as usize;
        let Some(out) = out.get_mut(..width) else {
            return 0;
        };
        match self {
            Self::Raw => out.copy_from_slice(x),
            Self::Periodic => {
                let (sines, cosines) = out.split_at_mut(d);
                for ((s, c), &a) in sines.iter_mut().zip(cosines).zip(x) {
                    *s = libm::sinf(a);
                    *c = libm::cosf(a);
                }
            }
        }
        width
    }
}

/// The nonlinearity after each hidden block's linear map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Activation {
    /// max(0, x), the write-up's choice; exact everywhere.
    Relu,
    /// x * sigmoid(x), with libm's `expf`.
    Silu,
    /// x * sigmoid(x) with micromath's approximate `exp` (about 1e-3 relative); needs the
    /// `fast-activations` feature to decode.
    SiluFast,
}

impl Activation {
    /// The code stored in a weight file's header.
    pub const fn code(self) -> u8 {
        match self {
            Self::Relu => 0,
            Self::Silu => 1,
            Self::SiluFast => 2,
        }
    }

    /// The activation for a header code.
    pub const fn from_code(code: u8) -> Option<Self> {
        match code {
            0 => Some(Self::Relu),
            1 => Some(Self::Silu),
            2 => Some(Self::SiluFast),
            _ => None,
        }
    }

    /// A lower-case name: `relu`, `silu`, `silu-fast`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Relu => "relu",
            Self::Silu => "silu",
            Self::SiluFast => "silu-fast",
        }
    }
}

/// The role of each tensor a weight file holds, in file order (see [`Arch::tensors`]).
///
/// The two time tensors are the projection of the embedding or the baked table, whichever the
/// architecture uses; the three component tensors exist only in a file with a component table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Tensor {
    /// `in_proj.weight`, `C x F` row-major: the input projection of `[features(q), c]`.
    InWeight,
    /// `in_proj.bias`, `C`.
    InBias,
    /// `t_proj.weight`, `C x E`: the projection of the time embedding.
    TimeWeight,
    /// `t_proj.bias`, `C`.
    TimeBias,
    /// `time_table.t`, `P`: the time points of a baked table, exact `f32`.
    TableTimes,
    /// `time_table.h`, `P x C`: row `p` is the time term at point `p`.
    TableRows,
    /// `blocks.weight`, `L x C x C`, block 0 first.
    BlockWeights,
    /// `blocks.bias`, `L x C`.
    BlockBiases,
    /// `out_proj.weight`, `D x C`.
    OutWeight,
    /// `out_proj.bias`, `D`.
    OutBias,
    /// `components.weight`, `K`: the probability of drawing each component.
    ComponentWeights,
    /// `components.mean`, `K x D`: the centre of each component's starting noise.
    ComponentMeans,
    /// `components.scale`, `K x D`: the standard deviation of each component's starting noise.
    ComponentScales,
}

/// How many storage slots [`Tensor::slot`] numbers (the network's eight and the table's three).
pub const TENSOR_SLOTS: usize = 11;

impl Tensor {
    /// The tensor's name in a weight file, as `armflow info` and decode errors print it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::InWeight => "in_proj.weight",
            Self::InBias => "in_proj.bias",
            Self::TimeWeight => "t_proj.weight",
            Self::TimeBias => "t_proj.bias",
            Self::TableTimes => "time_table.t",
            Self::TableRows => "time_table.h",
            Self::BlockWeights => "blocks.weight",
            Self::BlockBiases => "blocks.bias",
            Self::OutWeight => "out_proj.weight",
            Self::OutBias => "out_proj.bias",
            Self::ComponentWeights => "components.weight",
            Self::ComponentMeans => "components.mean",
            Self::ComponentScales => "components.scale",
        }
    }

    /// Its position in file order, below [`TENSOR_SLOTS`]; the two forms of the time tensors
    /// share slots 2 and 3.
    pub const fn slot(self) -> usize {
        match self {
            Self::InWeight => 0,
            Self::InBias => 1,
            Self::TimeWeight | Self::TableTimes => 2,
            Self::TimeBias | Self::TableRows => 3,
            Self::BlockWeights => 4,
            Self::BlockBiases => 5,
            Self::OutWeight => 6,
            Self::OutBias => 7,
            Self::ComponentWeights => 8,
            Self::ComponentMeans => 9,
            Self::ComponentScales => 10,
        }
    }

    /// Whether it belongs to the component table.
    pub const fn is_component(self) -> bool {
        matches!(
            self,
            Self::ComponentWeights | Self::ComponentMeans | Self::ComponentScales
        )
    }
}

/// How the network is told the time `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeConditioning {
    /// The write-up's sinusoidal embedding of `dim` features of `t * scale` (frequencies
    /// `exp(-ln(scale) i / (dim/2 - 1))`), then a linear projection to the channels.
    Embedding {
        /// Embedding width, even and at least 4.
        dim: u32,
        /// `max_positions` in the write-up: the time scale and the frequency base (10,000).
        scale: f32,
    },
    /// A table of the projected embedding at a fixed set of time points, baked at export so the
    /// device computes no sines and no projection; `t` must be one of the points.
    Table {
        /// Number of time points.
        points: u32,
    },
}

/// The architecture and defaults a weight file declares.
///
/// The network computes, for a configuration `x` of `joints` angles, conditioning inputs `c`
/// (`cond` of them: the drawn component's one-hot code when the file has a component table)
/// and time `t`:
///
/// ```text
/// h = W_in [features(x), c] + b_in + time(t)       (channels wide)
/// h = act(W_l h + b_l)          for each block l   (or h + act(...) when residual)
/// v = W_out h + b_out                              (joints wide)
/// ```
///
/// # Example
/// ```
/// use armflow_core::{Arch, Activation, Features, Solver, TimeConditioning};
/// let published = Arch::published();
/// assert_eq!(published.param_count(), 1_578_498);
/// assert_eq!(published.input_width(), 2);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arch {
    /// Number of joints `D`, 2 to 8: the width of a configuration and of the velocity.
    pub joints: u32,
    /// Number of conditioning inputs `K_c` after the configuration's features. The first
    /// [`components`](Self::components) of them are the one-hot code of the mixture component
    /// the sampler drew; any after those are the caller's (none in the shipped models).
    pub cond: u32,
    /// Number of mixture components `K` in the file's component table, 0 for a file without one
    /// (one Gaussian, no component input). At most [`MAX_COMPONENTS`] and at most `cond`.
    pub components: u32,
    /// How angles are presented to the network.
    pub features: Features,
    /// Hidden width `C`.
    pub channels: u32,
    /// Number of hidden blocks `L`.
    pub blocks: u32,
    /// The hidden nonlinearity.
    pub activation: Activation,
    /// Whether each block adds its output to its input.
    pub residual: bool,
    /// How time is presented.
    pub time: TimeConditioning,
    /// The solver the model was tuned for.
    pub solver: Solver,
    /// The step count the model was tuned for.
    pub steps: u32,
    /// Which joints are limited and their intervals ([`Limits::NONE`] for an arm of periodic
    /// joints, every planar file): the sampler maps limited joints through `tanh` into their
    /// limits, and their features are `tanh(y)` and `y` (see [`crate::limits`]).
    pub limits: Limits,
    /// For a goal-conditioned model, how it takes its goal: the caller's conditioning inputs
    /// (those after the component code) are then the goal's encoding
    /// ([`GoalEncoding::encode`](crate::reach::GoalEncoding::encode)). `None` for every other
    /// model.
    pub goal: Option<crate::reach::GoalEncoding>,
}

/// Fewest joints an arch may declare.
pub const MIN_JOINTS: u32 = 2;
/// Most joints an arch may declare.
pub const MAX_JOINTS: u32 = 8;
/// Most conditioning inputs an arch may declare (component codes and the caller's together).
pub const MAX_COND: u32 = 64;
/// Most mixture components a component table may hold.
pub const MAX_COMPONENTS: u32 = 64;
/// Most channels an arch may declare (the seed's published network has 512).
pub const MAX_CHANNELS: u32 = 1024;
/// Widest time embedding an arch may declare (the seed's published network has 512).
pub const MAX_EMBEDDING: u32 = 1024;
/// Most hidden blocks an arch may declare.
pub const MAX_BLOCKS: u32 = 64;
/// Most time points a baked time table may hold.
pub const MAX_TABLE_POINTS: u32 = 4096;

impl Arch {
    /// The architecture the seed write-up publishes (the blog post the method comes from): raw
    /// 2-D input, 512 channels, `dim_t` 512, 5 `ReLU` blocks, 100 Euler steps on its linspace grid.
    pub const fn published() -> Self {
        Self {
            joints: 2,
            cond: 0,
            components: 0,
            features: Features::Raw,
            channels: 512,
            blocks: 5,
            activation: Activation::Relu,
            residual: false,
            time: TimeConditioning::Embedding {
                dim: 512,
                scale: 10_000.0,
            },
            solver: Solver::LinspaceEuler,
            steps: 100,
            limits: Limits::NONE,
            goal: None,
        }
    }

    /// Writes the network's features of configuration (or latent) `x` into the front of `out`
    /// and returns how many were written: [`Features::write`], then, for periodic features, the
    /// limited joints' `tanh(y)` and `y` over their `sin` and `cos` slots
    /// ([`Limits::write_features`]). The model and the trainer both call this.
    ///
    /// ```
    /// use armflow_core::{Arch, Features, Limits};
    /// let arch = Arch { joints: 2, features: Features::Periodic,
    ///     limits: Limits::new(&[None, Some([0.0, 1.0])])?, ..Arch::published() };
    /// let mut f = [0.0f32; 4];
    /// assert_eq!(arch.write_features(&[0.0, 2.0], &mut f), 4);
    /// assert_eq!(f, [0.0, libm::tanhf(2.0), 1.0, 2.0]);
    /// # Ok::<(), armflow_core::ArchError>(())
    /// ```
    pub fn write_features(&self, x: &[f32], out: &mut [f32]) -> usize {
        let width = self.features.write(x, out);
        if width > 0 && self.features == Features::Periodic {
            self.limits.write_features(x, out);
        }
        width
    }

    /// Checks the ranges every architecture must respect, whatever type it is decoded into.
    ///
    /// Limits (they keep every size product inside 32 bits, and bound the buffers a
    /// run-time-shaped model keeps on the stack, see [`crate::model::Dyn`]): joints
    /// [`MIN_JOINTS`] to [`MAX_JOINTS`], at most [`MAX_COND`] conditioning inputs of which at
    /// most [`MAX_COMPONENTS`] are a component code, 1 to [`MAX_CHANNELS`] channels, at most
    /// [`MAX_BLOCKS`] blocks, an embedding width that is even and from 4 to [`MAX_EMBEDDING`]
    /// with a finite scale above 1, 1 to [`MAX_TABLE_POINTS`] table points, 1 to 100,000
    /// default steps.
    pub fn validate(&self) -> Result<(), ArchError> {
        let check = |ok: bool, field, value| {
            if ok {
                Ok(())
            } else {
                Err(ArchError::Unsupported { field, value })
            }
        };
        check(
            (MIN_JOINTS..=MAX_JOINTS).contains(&self.joints),
            "joint count",
            self.joints,
        )?;
        check(self.cond <= MAX_COND, "conditioning width", self.cond)?;
        check(
            self.components <= MAX_COMPONENTS,
            "component count",
            self.components,
        )?;
        check(
            self.components <= self.cond,
            "component count (above the conditioning width)",
            self.components,
        )?;
        check(
            (1..=MAX_CHANNELS).contains(&self.channels),
            "channel count",
            self.channels,
        )?;
        check(self.blocks <= MAX_BLOCKS, "block count", self.blocks)?;
        self.limits.validate(self.joints)?;
        if let Some(g) = &self.goal {
            check(g.is_valid(), "goal reach (bits)", g.reach.to_bits())?;
            check(
                self.cond - self.components == g.kind.encoded_width() as u32,
                "conditioning width (not the goal's encoding)",
                self.cond,
            )?;
        }
        match self.time {
            TimeConditioning::Embedding { dim, scale } => {
                check(
                    dim % 2 == 0 && (4..=MAX_EMBEDDING).contains(&dim),
                    "time embedding width",
                    dim,
                )?;
                check(
                    scale.is_finite() && scale > 1.0,
                    "time scale (bits)",
                    scale.to_bits(),
                )?;
            }
            TimeConditioning::Table { points } => {
                check(
                    (1..=MAX_TABLE_POINTS).contains(&points),
                    "time table size",
                    points,
                )?;
            }
        }
        check(
            (1..=100_000).contains(&self.steps),
            "default step count",
            self.steps,
        )?;
        check(
            cfg!(feature = "fast-activations") || self.activation != Activation::SiluFast,
            "activation (silu-fast needs the fast-activations feature)",
            self.activation.code() as u32,
        )
    }

    /// Width of the input projection's input: features plus conditioning.
    pub const fn input_width(&self) -> u32 {
        self.features.width(self.joints) + self.cond
    }

    /// Width of the time embedding, 0 for a table.
    pub const fn time_dim(&self) -> u32 {
        match self.time {
            TimeConditioning::Embedding { dim, .. } => dim,
            TimeConditioning::Table { .. } => 0,
        }
    }

    /// The tensors of this architecture, in file and storage order, with their lengths: the
    /// eight network tensors, then the three of the component table when there is one.
    ///
    /// # Example
    /// ```
    /// use armflow_core::{Arch, Tensor};
    /// let roles: Vec<Tensor> = Arch::published().tensors().map(|(role, _)| role).collect();
    /// assert_eq!(roles.first(), Some(&Tensor::InWeight));
    /// assert_eq!(roles.len(), 8);
    /// ```
    pub fn tensors(&self) -> impl Iterator<Item = (Tensor, usize)> + Clone {
        let (d, f, c, l, k) = (
            self.joints as usize,
            self.input_width() as usize,
            self.channels as usize,
            self.blocks as usize,
            self.components as usize,
        );
        let (t0, t1) = match self.time {
            TimeConditioning::Embedding { dim, .. } => (
                (Tensor::TimeWeight, c * dim as usize),
                (Tensor::TimeBias, c),
            ),
            TimeConditioning::Table { points } => (
                (Tensor::TableTimes, points as usize),
                (Tensor::TableRows, points as usize * c),
            ),
        };
        let all = [
            (Tensor::InWeight, c * f),
            (Tensor::InBias, c),
            t0,
            t1,
            (Tensor::BlockWeights, l * c * c),
            (Tensor::BlockBiases, l * c),
            (Tensor::OutWeight, d * c),
            (Tensor::OutBias, d),
            (Tensor::ComponentWeights, k),
            (Tensor::ComponentMeans, k * d),
            (Tensor::ComponentScales, k * d),
        ];
        let with_table = k > 0;
        all.into_iter()
            .filter(move |(role, _)| with_table || !role.is_component())
    }

    /// Where tensor `role` sits in a model's storage, or `None` when this architecture has no
    /// such tensor (a table for a model that embeds time, components for a file without them).
    pub fn tensor_range(&self, role: Tensor) -> Option<core::ops::Range<usize>> {
        let mut at = 0;
        for (r, len) in self.tensors() {
            if r == role {
                return Some(at..at + len);
            }
            at += len;
        }
        None
    }

    /// Total number of `f32` parameters (the length of a model's storage).
    pub fn param_count(&self) -> usize {
        self.tensors().map(|t| t.1).sum()
    }

    /// Checks that storage of `len` values fits this architecture exactly.
    pub fn check_storage(&self, len: usize) -> Result<(), ArchError> {
        let expected = self.param_count();
        if len == expected {
            Ok(())
        } else {
            Err(ArchError::StorageSize {
                expected,
                found: len,
            })
        }
    }

    /// Checks that `params` fit this architecture and are all finite.
    ///
    /// # Example
    /// ```
    /// use armflow_core::{Arch, ArchError};
    /// let arch = Arch::published();
    /// assert!(matches!(arch.check_params(&[0.0; 3]), Err(ArchError::StorageSize { .. })));
    /// ```
    pub fn check_params(&self, params: &[f32]) -> Result<(), ArchError> {
        self.check_storage(params.len())?;
        let mut at = 0;
        let mut table = [&[][..]; 3];
        for (role, len) in self.tensors() {
            let values = &params[at..at + len];
            if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                return Err(ArchError::NonFinite {
                    tensor: role.name(),
                    index,
                });
            }
            if role.is_component() {
                table[role.slot() - Tensor::ComponentWeights.slot()] = values;
            }
            at += len;
        }
        if self.components > 0 {
            crate::mixture::Components::new(self.joints as usize, table[0], table[1], table[2])?;
        }
        Ok(())
    }

    /// Multiply-accumulates in one network evaluation (linear maps only).
    ///
    /// A component's one-hot code costs one multiply-accumulate per channel (the model skips the
    /// zeros), the caller's conditioning inputs one each.
    pub fn macs_per_eval(&self) -> usize {
        let (d, c, l) = (
            self.joints as usize,
            self.channels as usize,
            self.blocks as usize,
        );
        let f = self.features.width(self.joints) as usize
            + (self.cond - self.components) as usize
            + usize::from(self.components > 0);
        c * f + c * self.time_dim() as usize + l * c * c + d * c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_shape_matches_the_seed() {
        // in 2*512+512, t 512*512+512, 5 blocks of 512*512+512, out 512*2+2.
        let expected = 1024 + 512 + 262_144 + 512 + 5 * (262_144 + 512) + 1024 + 2;
        assert_eq!(Arch::published().param_count(), expected);
        for code in 0..3 {
            assert_eq!(
                Activation::from_code(code).map(Activation::code),
                Some(code)
            );
        }
    }
}
