//! The integer arithmetic of the quantised model, owned by `armflow-dsp` (the activation
//! layout, where accumulators start, requantisation, the portable kernels and the Cortex-M4
//! assembly) and re-exported here, with the bounds the decoder enforces so that no sum leaves
//! `i32`.
//!
//! Every operation is exact integer arithmetic with `i32` accumulators, so the order of the
//! additions cannot change a result: the assembly and the portable kernel give the same bits
//! on every target. The decoder bounds weights, activations, biases and widths ([`MAX_WIDTH`],
//! [`MAX_TABLE`]); the kernels still wrap rather than panic.
//!
//! # Example
//! ```
//! use armflow_core::quant::kernel::{self, Activations};
//! let w: [u8; 8] = [1, 2, 3, 4, 0xff, 0, 0, 2]; // rows [1 2 3 4] and [-1 0 0 2]
//! let x = Activations::<4>::from_natural(&[10, 20, 30, 40]);
//! let mut acc = [0i32; 2];
//! kernel::matvec(&w, &x.0, &mut acc);
//! assert_eq!(acc, [300, 70]);
//! assert_eq!(kernel::requantize(1 << 20, 1 << 12, 0, 255), 1);
//! ```

pub use armflow_dsp::{
    Activations, Init, dense, dense_fixed, matvec, matvec_fixed, requantize, slot, word,
};

/// Widest layer input or output the quantised model accepts: with `i8` weights and `i16`
/// activations a dot product of this many terms stays below `2^30` in magnitude.
pub const MAX_WIDTH: usize = 256;

/// Largest magnitude of a bias or table entry (accumulator units): with a dot product below
/// `2^30`, a bias, a time row and a component column together stay inside `i32`.
pub const MAX_TABLE: i32 = 1 << 28;
