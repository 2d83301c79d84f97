//! The architecture a weight file declares: shapes, options and solver defaults.

use crate::error::DecodeError;
use crate::solver::Solver;

/// How joint angles are presented to the network.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Features {
    /// The angles themselves (the seed's choice): `D` inputs.
    Raw,
    /// `sin` of every angle, then `cos` of every angle: `2D` inputs, periodic on the torus.
    Periodic,
}

impl Features {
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
    /// max(0, x), the seed's choice; exact everywhere.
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

/// How the network is told the time `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeConditioning {
    /// The seed's sinusoidal embedding of `dim` features of `t * scale` (frequencies
    /// `exp(-ln(scale) i / (dim/2 - 1))`), then a linear projection to the channels.
    Embedding {
        /// Embedding width, even and at least 4.
        dim: u32,
        /// `max_positions` in the seed: the time scale and the frequency base (10,000).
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
/// (`cond` of them; none yet) and time `t`:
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
/// let seed = Arch::seed();
/// assert_eq!(seed.param_count(), 1_578_498);
/// assert_eq!(seed.input_width(), 2);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arch {
    /// Number of joints `D`, 2 to 8: the width of a configuration and of the velocity.
    pub joints: u32,
    /// Number of extra conditioning inputs after the configuration's features (0 for now).
    pub cond: u32,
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
}

/// Fewest joints an arch may declare.
pub const MIN_JOINTS: u32 = 2;
/// Most joints an arch may declare.
pub const MAX_JOINTS: u32 = 8;

impl Arch {
    /// The seed's architecture: raw 2-D input, 512 channels, `dim_t` 512, 5 `ReLU` blocks, 100 steps
    /// on the seed's grid.
    pub const fn seed() -> Self {
        Self {
            joints: 2,
            cond: 0,
            features: Features::Raw,
            channels: 512,
            blocks: 5,
            activation: Activation::Relu,
            residual: false,
            time: TimeConditioning::Embedding {
                dim: 512,
                scale: 10_000.0,
            },
            solver: Solver::SeedEuler,
            steps: 100,
        }
    }

    /// Checks the ranges every architecture must respect, whatever type it is decoded into.
    ///
    /// Limits (they keep every size product inside 32 bits): joints 2 to 8, at most 64
    /// conditioning inputs, 1 to 4,096 channels, at most 64 blocks, an embedding width that is
    /// even and from 4 to 4,096 with a finite scale above 1, 1 to 4,096 table points, 1 to 100,000
    /// default steps.
    pub fn validate(&self) -> Result<(), DecodeError> {
        let check = |ok: bool, field, value| {
            if ok {
                Ok(())
            } else {
                Err(DecodeError::Unsupported { field, value })
            }
        };
        check(
            (MIN_JOINTS..=MAX_JOINTS).contains(&self.joints),
            "joint count",
            self.joints,
        )?;
        check(self.cond <= 64, "conditioning width", self.cond)?;
        check(
            (1..=4096).contains(&self.channels),
            "channel count",
            self.channels,
        )?;
        check(self.blocks <= 64, "block count", self.blocks)?;
        match self.time {
            TimeConditioning::Embedding { dim, scale } => {
                check(
                    dim % 2 == 0 && (4..=4096).contains(&dim),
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
                check((1..=4096).contains(&points), "time table size", points)?;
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

    /// The tensors of this architecture, in file and storage order, with their lengths.
    pub fn tensors(&self) -> [(&'static str, usize); 8] {
        let (d, f, c, l) = (
            self.joints as usize,
            self.input_width() as usize,
            self.channels as usize,
            self.blocks as usize,
        );
        let (t0, t1) = match self.time {
            TimeConditioning::Embedding { dim, .. } => {
                (("t_proj.weight", c * dim as usize), ("t_proj.bias", c))
            }
            TimeConditioning::Table { points } => (
                ("time_table.t", points as usize),
                ("time_table.h", points as usize * c),
            ),
        };
        [
            ("in_proj.weight", c * f),
            ("in_proj.bias", c),
            t0,
            t1,
            ("blocks.weight", l * c * c),
            ("blocks.bias", l * c),
            ("out_proj.weight", d * c),
            ("out_proj.bias", d),
        ]
    }

    /// Total number of `f32` parameters (the length of a model's storage).
    pub fn param_count(&self) -> usize {
        self.tensors().iter().map(|t| t.1).sum()
    }

    /// Checks that storage of `len` values fits this architecture exactly.
    pub fn check_storage(&self, len: usize) -> Result<(), DecodeError> {
        let expected = self.param_count();
        if len == expected {
            Ok(())
        } else {
            Err(DecodeError::StorageSize {
                expected,
                found: len,
            })
        }
    }

    /// Checks that `params` fit this architecture and are all finite.
    ///
    /// # Example
    /// ```
    /// use armflow_core::{Arch, DecodeError};
    /// let arch = Arch::seed();
    /// assert!(matches!(arch.check_params(&[0.0; 3]), Err(DecodeError::StorageSize { .. })));
    /// ```
    pub fn check_params(&self, params: &[f32]) -> Result<(), DecodeError> {
        self.check_storage(params.len())?;
        let mut at = 0;
        for (tensor, len) in self.tensors() {
            if let Some(index) = params[at..at + len].iter().position(|v| !v.is_finite()) {
                return Err(DecodeError::NonFinite { tensor, index });
            }
            at += len;
        }
        Ok(())
    }

    /// Multiply-accumulates in one network evaluation (linear maps only).
    pub fn macs_per_eval(&self) -> usize {
        let (d, f, c, l) = (
            self.joints as usize,
            self.input_width() as usize,
            self.channels as usize,
            self.blocks as usize,
        );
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
        assert_eq!(Arch::seed().param_count(), expected);
        for code in 0..3 {
            assert_eq!(
                Activation::from_code(code).map(Activation::code),
                Some(code)
            );
        }
    }
}
