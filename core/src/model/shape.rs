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

/// The buffers one evaluation works in, lent by a [`Shape`] for the length of a call: `F`
/// inputs, three hidden layers of `C` (the current one, the next, the time term) and the `E`
/// values of the time embedding.
pub struct Scratch<'a> {
    /// `F` values: the input projection's input.
    pub input: &'a mut [f32],
    /// `C` values: the hidden layer.
    pub h: &'a mut [f32],
    /// `C` values: the next hidden layer.
    pub z: &'a mut [f32],
    /// `C` values: the time term.
    pub time: &'a mut [f32],
    /// `E` values: the time embedding.
    pub embedding: &'a mut [f32],
}

/// The buffers of one batched evaluation of `N` lanes: `F` input lanes, two hidden layers of
/// `C` lanes, and the time term (`C`) and embedding (`E`) the lanes share.
pub struct BlockScratch<'a, const N: usize> {
    /// `F` lanes: the input projection's input.
    pub input: &'a mut [[f32; N]],
    /// `C` lanes: the hidden layer.
    pub h: &'a mut [[f32; N]],
    /// `C` lanes: the next hidden layer.
    pub z: &'a mut [[f32; N]],
    /// `C` values: the time term.
    pub time: &'a mut [f32],
    /// `E` values: the time embedding.
    pub embedding: &'a mut [f32],
}

/// The sizes of a model's network, and the buffers one evaluation works in.
///
/// Implemented by [`Fixed`] and [`Dyn`] only: a model is generic over it so that one
/// implementation of the arithmetic serves both. Buffers are lent to a closure rather than
/// returned, so that a [`Dyn`] shape's large fixed-capacity buffers are never moved (a move
/// copies the whole capacity, filled or not).
pub trait Shape: Copy + Debug + sealed::Sealed {
    /// `E` values: the time embedding's frequencies, which a model keeps.
    type Embedding: AsRef<[f32]> + AsMut<[f32]> + Clone + Debug;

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
    /// `E` zeros (built once, when a model is).
    fn embedding_buf(&self) -> Self::Embedding;
    /// Runs `f` with one evaluation's buffers, each zeroed and of its length.
    fn scratch<R>(&self, f: impl FnOnce(Scratch<'_>) -> R) -> R;
    /// Runs `f` with one batched evaluation's buffers, zeroed and of their lengths.
    fn block_scratch<const N: usize, R>(&self, f: impl FnOnce(BlockScratch<'_, N>) -> R) -> R;
    /// Runs `f` with `C` zeroed lanes (a block's gathered code columns).
    fn hidden_lanes<const N: usize, R>(&self, f: impl FnOnce(&mut [[f32; N]]) -> R) -> R;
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
    type Embedding = [f32; E];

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
    fn embedding_buf(&self) -> [f32; E] {
        [0.0; E]
    }
    #[inline(always)]
    fn scratch<R>(&self, f: impl FnOnce(Scratch<'_>) -> R) -> R {
        let (mut input, mut h, mut z, mut time, mut embedding) =
            ([0.0; F], [0.0; C], [0.0; C], [0.0; C], [0.0; E]);
        f(Scratch {
            input: &mut input,
            h: &mut h,
            z: &mut z,
            time: &mut time,
            embedding: &mut embedding,
        })
    }
    #[inline(always)]
    fn block_scratch<const N: usize, R>(&self, f: impl FnOnce(BlockScratch<'_, N>) -> R) -> R {
        let (mut input, mut h, mut z) = ([[0.0; N]; F], [[0.0; N]; C], [[0.0; N]; C]);
        let (mut time, mut embedding) = ([0.0; C], [0.0; E]);
        f(BlockScratch {
            input: &mut input,
            h: &mut h,
            z: &mut z,
            time: &mut time,
            embedding: &mut embedding,
        })
    }
    #[inline(always)]
    fn hidden_lanes<const N: usize, R>(&self, f: impl FnOnce(&mut [[f32; N]]) -> R) -> R {
        f(&mut [[0.0; N]; C])
    }
}

/// A shape read from the header at run time: any architecture that validates (up to
/// [`MAX_INPUT`] inputs, [`MAX_CHANNELS`] channels and a [`MAX_EMBEDDING`]-wide embedding).
///
/// Its buffers are `heapless::Vec`s of those capacities on the stack, filled to the file's
/// sizes only, and never moved: one evaluation reserves about `4 (MAX_INPUT + 3 MAX_CHANNELS +
/// MAX_EMBEDDING)` bytes of stack (17 KB), a batch of `N` lanes about `4 N (MAX_INPUT + 3
/// MAX_CHANNELS)` (200 KB at 16 lanes): sizes for a host thread, not for a microcontroller, which links a
/// [`Fixed`] shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dyn {
    input: u32,
    channels: u32,
    embedding: u32,
    blocks: u32,
}

/// `v` repeated `n` times into `out` (in place: a `Dyn` shape's buffers are never moved), within
/// its capacity (callers keep `n <= N`: [`Dyn::of`] checked every size against its buffer's).
#[inline(always)]
fn fill<T: Clone, const N: usize>(out: &mut heapless::Vec<T, N>, n: usize, v: T) {
    // `n <= N` always holds for a checked shape; a longer `n` would leave the buffer short,
    // and the kernels stop at the shortest slice rather than panic.
    let _ = out.resize(n.min(N), v);
}

impl Shape for Dyn {
    type Embedding = heapless::Vec<f32, { MAX_EMBEDDING as usize }>;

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
    fn embedding_buf(&self) -> Self::Embedding {
        let mut e = heapless::Vec::new();
        fill(&mut e, self.embedding(), 0.0);
        e
    }
    #[inline(always)]
    fn scratch<R>(&self, f: impl FnOnce(Scratch<'_>) -> R) -> R {
        let mut input = heapless::Vec::<f32, MAX_INPUT>::new();
        let mut h = heapless::Vec::<f32, { MAX_CHANNELS as usize }>::new();
        let mut z = heapless::Vec::<f32, { MAX_CHANNELS as usize }>::new();
        let mut time = heapless::Vec::<f32, { MAX_CHANNELS as usize }>::new();
        let mut embedding = heapless::Vec::<f32, { MAX_EMBEDDING as usize }>::new();
        fill(&mut input, self.input(), 0.0);
        fill(&mut h, self.channels(), 0.0);
        fill(&mut z, self.channels(), 0.0);
        fill(&mut time, self.channels(), 0.0);
        fill(&mut embedding, self.embedding(), 0.0);
        f(Scratch {
            input: &mut input,
            h: &mut h,
            z: &mut z,
            time: &mut time,
            embedding: &mut embedding,
        })
    }
    #[inline(always)]
    fn block_scratch<const N: usize, R>(&self, f: impl FnOnce(BlockScratch<'_, N>) -> R) -> R {
        let mut input = heapless::Vec::<[f32; N], MAX_INPUT>::new();
        let mut h = heapless::Vec::<[f32; N], { MAX_CHANNELS as usize }>::new();
        let mut z = heapless::Vec::<[f32; N], { MAX_CHANNELS as usize }>::new();
        let mut time = heapless::Vec::<f32, { MAX_CHANNELS as usize }>::new();
        let mut embedding = heapless::Vec::<f32, { MAX_EMBEDDING as usize }>::new();
        fill(&mut input, self.input(), [0.0; N]);
        fill(&mut h, self.channels(), [0.0; N]);
        fill(&mut z, self.channels(), [0.0; N]);
        fill(&mut time, self.channels(), 0.0);
        fill(&mut embedding, self.embedding(), 0.0);
        f(BlockScratch {
            input: &mut input,
            h: &mut h,
            z: &mut z,
            time: &mut time,
            embedding: &mut embedding,
        })
    }
    #[inline(always)]
    fn hidden_lanes<const N: usize, R>(&self, f: impl FnOnce(&mut [[f32; N]]) -> R) -> R {
        let mut lanes = heapless::Vec::<[f32; N], { MAX_CHANNELS as usize }>::new();
        fill(&mut lanes, self.channels(), [0.0; N]);
        f(&mut lanes)
    }
}
