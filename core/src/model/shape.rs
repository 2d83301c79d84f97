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

/// What one value of an evaluation's buffers holds: an `f32` for one evaluation, `[f32; N]` for
/// a batch of `N` lanes.
pub trait Lane: Copy + Debug + sealed::Lane {
    /// Zero in every lane.
    const ZERO: Self;
}

impl Lane for f32 {
    const ZERO: Self = 0.0;
}

impl<const N: usize> Lane for [f32; N] {
    const ZERO: Self = [0.0; N];
}

/// The buffers one evaluation works in, lent by a [`Shape`] for the length of a call: `F`
/// inputs, three hidden layers of `C` (the current one, the next, the time term) and the `E`
/// values of the time embedding. The inputs and the two hidden layers hold a [`Lane`] each (one
/// value, or one per lane of a batch); the time term and the embedding, which the lanes of a
/// batch share, one `f32`.
pub struct Scratch<'a, T: Lane = f32> {
    /// `F` values: the input projection's input.
    pub input: &'a mut [T],
    /// `C` values: the hidden layer.
    pub h: &'a mut [T],
    /// `C` values: the next hidden layer.
    pub z: &'a mut [T],
    /// `C` values: the time term.
    pub time: &'a mut [f32],
    /// `E` values: the time embedding.
    pub embedding: &'a mut [f32],
}

/// The buffers of one batched evaluation of `N` lanes.
pub type BlockScratch<'a, const N: usize> = Scratch<'a, [f32; N]>;

/// Storage for an evaluation's buffers that a caller holds on its stack: [`empty`](Self::empty)
/// costs nothing for a [`Dyn`] shape (its `heapless::Vec`s start empty), and [`Shape`] fills
/// it in place, so a large fixed-capacity buffer is never moved.
pub trait Storage {
    /// Storage with nothing in use.
    fn empty() -> Self;
}

/// The sizes of a model's network, and the buffers one evaluation works in.
///
/// Implemented by [`Fixed`] and [`Dyn`] only: a model is generic over it so that one
/// implementation of the arithmetic serves both. A caller holds the storage
/// (`Self::Scratch::empty()`) and the shape lends it as slices of the network's lengths
/// (`shape.scratch(&mut storage)`): everything inlines into the caller, so code compiled for
/// wider vectors (the host's batch path) stays compiled for them.
pub trait Shape: Copy + Debug + sealed::Sealed {
    /// `E` values: the time embedding's frequencies, which a model keeps.
    type Embedding: AsRef<[f32]> + AsMut<[f32]> + Clone + Debug;
    /// The storage of a [`Scratch`] of lane `T`.
    type Scratch<T: Lane>: Storage;
    /// The storage of `C` lanes of `N` (a block's gathered code columns).
    type Lanes<const N: usize>: Storage;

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
    /// One evaluation's buffers in `storage` (of one value, or of a batch's lanes), each zeroed
    /// and of its length.
    fn scratch<'a, T: Lane>(&self, storage: &'a mut Self::Scratch<T>) -> Scratch<'a, T>;
    /// `C` zeroed lanes in `storage`.
    fn hidden_lanes<'a, const N: usize>(
        &self,
        storage: &'a mut Self::Lanes<N>,
    ) -> &'a mut [[f32; N]];
}

mod sealed {
    pub trait Lane {}
    impl Lane for f32 {}
    impl<const N: usize> Lane for [f32; N] {}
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

/// `Ok` when a file's `found` equals the type's `expected`: whether a file fits a fixed shape
/// (the `f32` model's and the quantised model's).
pub(crate) fn fits(field: &'static str, expected: usize, found: u32) -> Result<(), DecodeError> {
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

/// `found` when it is at most `max` (a run-time shape's buffer holds it), else
/// [`DecodeError::Unsupported`]: whether a file fits a [`Dyn`] shape (the `f32` model's and the
/// quantised model's).
pub(crate) fn within(field: &'static str, found: u32, max: usize) -> Result<u32, DecodeError> {
    if found as usize <= max {
        Ok(found)
    } else {
        Err(DecodeError::Unsupported {
            field,
            value: found,
        })
    }
}

/// A [`Fixed`] shape's buffers of lane `T`: arrays of exactly their lengths.
#[derive(Debug)]
pub struct FixedScratch<T, const F: usize, const C: usize, const E: usize> {
    input: [T; F],
    h: [T; C],
    z: [T; C],
    time: [f32; C],
    embedding: [f32; E],
}

impl<T: Lane, const F: usize, const C: usize, const E: usize> Storage for FixedScratch<T, F, C, E> {
    #[inline(always)]
    fn empty() -> Self {
        Self {
            input: [T::ZERO; F],
            h: [T::ZERO; C],
            z: [T::ZERO; C],
            time: [0.0; C],
            embedding: [0.0; E],
        }
    }
}

/// `C` lanes of `N`, for a [`Fixed`] shape.
#[derive(Debug)]
pub struct FixedLanes<const C: usize, const N: usize>([[f32; N]; C]);

impl<const C: usize, const N: usize> Storage for FixedLanes<C, N> {
    #[inline(always)]
    fn empty() -> Self {
        Self([[0.0; N]; C])
    }
}

impl<const F: usize, const C: usize, const E: usize, const L: usize> Shape for Fixed<F, C, E, L> {
    type Embedding = [f32; E];
    type Scratch<T: Lane> = FixedScratch<T, F, C, E>;
    type Lanes<const N: usize> = FixedLanes<C, N>;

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
    fn scratch<'a, T: Lane>(&self, s: &'a mut FixedScratch<T, F, C, E>) -> Scratch<'a, T> {
        *s = FixedScratch::empty();
        Scratch {
            input: &mut s.input,
            h: &mut s.h,
            z: &mut s.z,
            time: &mut s.time,
            embedding: &mut s.embedding,
        }
    }
    #[inline(always)]
    fn hidden_lanes<'a, const N: usize>(&self, s: &'a mut FixedLanes<C, N>) -> &'a mut [[f32; N]] {
        s.0 = [[0.0; N]; C];
        &mut s.0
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
    // and the kernels stop at the shortest slice rather than panic. Cleared first, so storage
    // lent again (the batch path keeps one for every block) is zeroed again, to its length only.
    out.clear();
    let _ = out.resize(n.min(N), v);
}

/// `MAX` values of `T`, the first ones in use.
type Buf<T, const MAX: usize> = heapless::Vec<T, MAX>;

/// A [`Dyn`] shape's buffers of lane `T`: `heapless::Vec`s of the format's largest lengths.
#[derive(Debug)]
pub struct DynScratch<T> {
    input: Buf<T, MAX_INPUT>,
    h: Buf<T, { MAX_CHANNELS as usize }>,
    z: Buf<T, { MAX_CHANNELS as usize }>,
    time: Buf<f32, { MAX_CHANNELS as usize }>,
    embedding: Buf<f32, { MAX_EMBEDDING as usize }>,
}

impl<T: Lane> Storage for DynScratch<T> {
    #[inline(always)]
    fn empty() -> Self {
        Self {
            input: Buf::new(),
            h: Buf::new(),
            z: Buf::new(),
            time: Buf::new(),
            embedding: Buf::new(),
        }
    }
}

/// `C` lanes of `N`, for a [`Dyn`] shape.
#[derive(Debug)]
pub struct DynLanes<const N: usize>(Buf<[f32; N], { MAX_CHANNELS as usize }>);

impl<const N: usize> Storage for DynLanes<N> {
    #[inline(always)]
    fn empty() -> Self {
        Self(Buf::new())
    }
}

impl Shape for Dyn {
    type Embedding = Buf<f32, { MAX_EMBEDDING as usize }>;
    type Scratch<T: Lane> = DynScratch<T>;
    type Lanes<const N: usize> = DynLanes<N>;

    fn of(arch: &Arch) -> Result<Self, DecodeError> {
        Ok(Self {
            input: within("input width", arch.input_width(), MAX_INPUT)?,
            channels: within("channel count", arch.channels, MAX_CHANNELS as usize)?,
            embedding: within(
                "time embedding width",
                arch.time_dim(),
                MAX_EMBEDDING as usize,
            )?,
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
        let mut e = Buf::new();
        fill(&mut e, self.embedding(), 0.0);
        e
    }
    #[inline(always)]
    fn scratch<'a, T: Lane>(&self, s: &'a mut DynScratch<T>) -> Scratch<'a, T> {
        let c = self.channels();
        fill(&mut s.input, self.input(), T::ZERO);
        fill(&mut s.h, c, T::ZERO);
        fill(&mut s.z, c, T::ZERO);
        fill(&mut s.time, c, 0.0);
        fill(&mut s.embedding, self.embedding(), 0.0);
        Scratch {
            input: &mut s.input,
            h: &mut s.h,
            z: &mut s.z,
            time: &mut s.time,
            embedding: &mut s.embedding,
        }
    }
    #[inline(always)]
    fn hidden_lanes<'a, const N: usize>(&self, s: &'a mut DynLanes<N>) -> &'a mut [[f32; N]] {
        fill(&mut s.0, self.channels(), [0.0; N]);
        &mut s.0
    }
}
