//! How a model holds its sizes: fixed at compile time ([`Fixed`], what firmware links) or read
//! from the weight file's header at run time ([`Dyn`], what host tools use), and the scratch
//! buffers an evaluation needs for each.
//!
//! Both give the network's arithmetic the same slices, so a model gives the same bits whichever
//! way it holds its sizes: the kernels in [`dense`](super::dense) see only slice lengths. A
//! [`Fixed`] shape keeps every buffer in an array of its own length; a [`Dyn`] one in a
//! `heapless::Vec` of the largest length the format admits ([`MAX_INPUT`], [`MAX_CHANNELS`],
//! [`MAX_EMBEDDING`]), filled only as far as the file's shape needs. Neither allocates.
//!
//! # Example
//! ```
//! use armflow_core::model::{Dyn, Fixed, Shape};
//! use armflow_core::Arch;
//! let arch = Arch { channels: 24, blocks: 2, ..Arch::published() };
//! assert_eq!(Dyn::of(&arch)?.channels(), 24);
//! assert!(Fixed::<2, 24, 512, 2>::of(&arch).is_ok());
//! assert!(Fixed::<2, 40, 512, 2>::of(&arch).is_err()); // the file does not fit the type
//! # Ok::<(), armflow_core::DecodeError>(())
//! ```

use crate::arch::{Arch, MAX_CHANNELS, MAX_COND, MAX_EMBEDDING, MAX_JOINTS};
use crate::error::DecodeError;
use core::fmt::Debug;

/// The widest input projection a [`Dyn`] shape holds: periodic features of [`MAX_JOINTS`]
/// joints and [`MAX_COND`] conditioning inputs (every architecture that validates fits).
pub const MAX_INPUT: usize = 2 * MAX_JOINTS as usize + MAX_COND as usize;

/// The sizes of a model's network and the buffers one evaluation works in.
///
/// Implemented by [`Fixed`] and [`Dyn`] only: a model is generic over it so that one
/// implementation of the arithmetic serves both.
pub trait Shape: Copy + Debug + sealed::Sealed {
    /// `F` values: the input projection's input (features, then conditioning inputs).
    type Input: AsRef<[f32]> + AsMut<[f32]> + Clone + Debug;
    /// `C` values: one hidden layer.
    type Hidden: AsRef<[f32]> + AsMut<[f32]> + Clone + Debug;
    /// `E` values: the time embedding (and its frequencies).
    type Embedding: AsRef<[f32]> + AsMut<[f32]> + Clone + Debug;
    /// `F` lanes of `N` samples (the batched path's input block).
    type InputBlock<const N: usize>: AsRef<[[f32; N]]> + AsMut<[[f32; N]]>;
    /// `C` lanes of `N` samples (the batched path's hidden block).
    type HiddenBlock<const N: usize>: AsRef<[[f32; N]]> + AsMut<[[f32; N]]>;

    /// The shape of `arch`, or [`DecodeError::ShapeMismatch`] when it does not fit this type.
    fn of(arch: &Arch) -> Result<Self, DecodeError>;
    /// Input-projection width `F`.
    fn input(&self) -> usize;
    /// Channels `C`.
    fn channels(&self) -> usize;
    /// Time-embedding width `E` (0 with a time table).
    fn embedding(&self) -> usize;
    /// Hidden blocks `L`.
    fn blocks(&self) -> usize;
    /// `F` zeros.
    fn input_buf(&self) -> Self::Input;
    /// `C` zeros.
    fn hidden_buf(&self) -> Self::Hidden;
    /// `E` zeros.
    fn embedding_buf(&self) -> Self::Embedding;
    /// `F` lanes of `N` zeros.
    fn input_block<const N: usize>(&self) -> Self::InputBlock<N>;
    /// `C` lanes of `N` zeros.
    fn hidden_block<const N: usize>(&self) -> Self::HiddenBlock<N>;
}

mod sealed {
    pub trait Sealed {}
    impl<const F: usize, const C: usize, const E: usize, const L: usize> Sealed
        for super::Fixed<F, C, E, L>
    {
    }
    impl Sealed for super::Dyn {}
}

/// A shape fixed at compile time: input width `F`, channels `C`, time-embedding width `E` (0
/// with a time table) and blocks `L`; every buffer is an array of its own length.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Fixed<const F: usize, const C: usize, const E: usize, const L: usize>;

/// `Ok` when a file's `found` equals the type's `expected`.
fn fits(field: &'static str, expected: usize, found: u32) -> Result<(), DecodeError> {
    if expected as u64 == found as u64 {
        Ok(())
    } else {
        Err(DecodeError::ShapeMismatch {
            field,
            expected: expected as u32,
            found,
        })
    }
}

impl<const F: usize, const C: usize, const E: usize, const L: usize> Shape for Fixed<F, C, E, L> {
    type Input = [f32; F];
    type Hidden = [f32; C];
    type Embedding = [f32; E];
    type InputBlock<const N: usize> = [[f32; N]; F];
    type HiddenBlock<const N: usize> = [[f32; N]; C];

    fn of(arch: &Arch) -> Result<Self, DecodeError> {
        fits("input width", F, arch.input_width())?;
        fits("channels", C, arch.channels)?;
        fits("time embedding width", E, arch.time_dim())?;
        fits("blocks", L, arch.blocks)?;
        Ok(Self)
    }
    #[inline(always)]
    fn input(&self) -> usize {
        F
    }
    #[inline(always)]
    fn channels(&self) -> usize {
        C
    }
    #[inline(always)]
    fn embedding(&self) -> usize {
        E
    }
    #[inline(always)]
    fn blocks(&self) -> usize {
        L
    }
    #[inline(always)]
    fn input_buf(&self) -> [f32; F] {
        [0.0; F]
    }
    #[inline(always)]
    fn hidden_buf(&self) -> [f32; C] {
        [0.0; C]
    }
    #[inline(always)]
    fn embedding_buf(&self) -> [f32; E] {
        [0.0; E]
    }
    #[inline(always)]
    fn input_block<const N: usize>(&self) -> [[f32; N]; F] {
        [[0.0; N]; F]
    }
    #[inline(always)]
    fn hidden_block<const N: usize>(&self) -> [[f32; N]; C] {
        [[0.0; N]; C]
    }
}

/// A shape read from the header at run time: any architecture that validates (up to
/// [`MAX_INPUT`] inputs, [`MAX_CHANNELS`] channels and a [`MAX_EMBEDDING`]-wide embedding).
///
/// Its buffers are `heapless::Vec`s of those capacities on the stack, filled to the file's
/// sizes only: one evaluation reserves about `4 (MAX_INPUT + 2 MAX_CHANNELS + MAX_EMBEDDING)`
/// bytes of stack (13 KB), a batch of `N` lanes about `4 N (MAX_INPUT + 3 MAX_CHANNELS)`
/// (200 KB at 16 lanes): sizes for a host thread, not for a microcontroller, which links a
/// [`Fixed`] shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dyn {
    input: u32,
    channels: u32,
    embedding: u32,
    blocks: u32,
}

/// A vector of `v` repeated `n` times, within capacity `N` (callers keep `n <= N`: [`Dyn::of`]
/// checked every size against its buffer's capacity).
#[inline(always)]
fn filled<T: Clone, const N: usize>(n: usize, v: T) -> heapless::Vec<T, N> {
    let mut out = heapless::Vec::new();
    // `n <= N` always holds for a checked shape; a longer `n` would leave the buffer short,
    // and the kernels stop at the shortest slice rather than panic.
    let _ = out.resize(n.min(N), v);
    out
}

impl Shape for Dyn {
    type Input = heapless::Vec<f32, MAX_INPUT>;
    type Hidden = heapless::Vec<f32, { MAX_CHANNELS as usize }>;
    type Embedding = heapless::Vec<f32, { MAX_EMBEDDING as usize }>;
    type InputBlock<const N: usize> = heapless::Vec<[f32; N], MAX_INPUT>;
    type HiddenBlock<const N: usize> = heapless::Vec<[f32; N], { MAX_CHANNELS as usize }>;

    fn of(arch: &Arch) -> Result<Self, DecodeError> {
        let within = |field, found: u32, max: u32| {
            if found <= max {
                Ok(found)
            } else {
                Err(DecodeError::Unsupported {
                    field,
                    value: found,
                })
            }
        };
        Ok(Self {
            input: within("input width", arch.input_width(), MAX_INPUT as u32)?,
            channels: within("channel count", arch.channels, MAX_CHANNELS)?,
            embedding: within("time embedding width", arch.time_dim(), MAX_EMBEDDING)?,
            blocks: arch.blocks,
        })
    }
    #[inline(always)]
    fn input(&self) -> usize {
        self.input as usize
    }
    #[inline(always)]
    fn channels(&self) -> usize {
        self.channels as usize
    }
    #[inline(always)]
    fn embedding(&self) -> usize {
        self.embedding as usize
    }
    #[inline(always)]
    fn blocks(&self) -> usize {
        self.blocks as usize
    }
    #[inline(always)]
    fn input_buf(&self) -> Self::Input {
        filled(self.input(), 0.0)
    }
    #[inline(always)]
    fn hidden_buf(&self) -> Self::Hidden {
        filled(self.channels(), 0.0)
    }
    #[inline(always)]
    fn embedding_buf(&self) -> Self::Embedding {
        filled(self.embedding(), 0.0)
    }
    #[inline(always)]
    fn input_block<const N: usize>(&self) -> Self::InputBlock<N> {
        filled(self.input(), [0.0; N])
    }
    #[inline(always)]
    fn hidden_block<const N: usize>(&self) -> Self::HiddenBlock<N> {
        filled(self.channels(), [0.0; N])
    }
}
