//! The kernel layout of activations: `i16` values in a buffer aligned to 4 bytes, the middle
//! two of every complete group of four swapped.
//!
//! A Cortex-M4's `SXTB16` splits a word of four `i8` weights into the pairs `(w0, w2)` and
//! `(w1, w3)`; with inputs `x0 x1 x2 x3` stored `x0 x2 x1 x3` the activation words are exactly
//! `(x0, x2)` and `(x1, x3)`, so one `SMLAD` does two multiply-accumulates with no shuffling.
//! Weights stay in the file's plain row-major order. A last group of fewer than four is stored
//! as it is; the layout of `n` values depends on `n` only.
//!
//! # Example
//! ```
//! use armflow_dsp::layout::{Activations, slot};
//! let x = Activations::<6>::from_natural(&[0, 1, 2, 3, 4, 5]);
//! assert_eq!(x.0, [0, 2, 1, 3, 4, 5]);
//! assert_eq!(x.get(2), 2);
//! assert_eq!(slot(5, 6), 5);
//! ```

/// Where input `j` of `n` sits in the kernel layout: complete groups of four are stored
/// `x0 x2 x1 x3`; a last group of fewer than four is stored as it is.
///
/// ```
/// use armflow_dsp::slot;
/// assert_eq!((0..6).map(|j| slot(j, 6)).collect::<Vec<_>>(), [0, 2, 1, 3, 4, 5]);
/// ```
#[inline(always)]
pub const fn slot(j: usize, n: usize) -> usize {
    let group = j & !3;
    if group + 4 <= n {
        group + [0, 2, 1, 3][j & 3]
    } else {
        j
    }
}

/// `N` activations in the kernel layout, aligned to 4 bytes so that word loads of pairs are
/// aligned. A run-time-shaped model keeps `n <= N` of them at the front (their layout is that
/// of `n` values, [`slot`]`(j, n)`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(4))]
pub struct Activations<const N: usize>(pub [i16; N]);

impl<const N: usize> Activations<N> {
    /// All zero.
    pub const ZERO: Self = Self([0; N]);

    /// The activations `x`, given in natural order, in the kernel layout.
    pub fn from_natural(x: &[i16; N]) -> Self {
        let mut out = Self::ZERO;
        for (j, &v) in x.iter().enumerate() {
            out.set(j, v);
        }
        out
    }

    /// Sets input `j` (natural index) of all `N`.
    #[inline(always)]
    pub fn set(&mut self, j: usize, v: i16) {
        if let Some(x) = self.0.get_mut(slot(j, N)) {
            *x = v;
        }
    }

    /// Input `j` (natural index) of all `N` (0 past the end).
    #[inline(always)]
    pub fn get(&self, j: usize) -> i16 {
        self.0.get(slot(j, N)).copied().unwrap_or(0)
    }
}

impl<const N: usize> AsRef<[i16]> for Activations<N> {
    fn as_ref(&self) -> &[i16] {
        &self.0
    }
}

impl<const N: usize> AsMut<[i16]> for Activations<N> {
    fn as_mut(&mut self) -> &mut [i16] {
        &mut self.0
    }
}
