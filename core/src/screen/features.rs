//! What a screen sees of a configuration: its input features.
//!
//! [`ScreenFeatures::Periodic`] is the sine and cosine of every angle. [`ScreenFeatures::Chain`]
//! adds the sine and cosine of every running sum of the angles, `q_1 + q_2`, `q_1 + q_2 + q_3`,
//! ... up to all `D`: on a planar chain these are the directions of links 2 to `D` in the world,
//! which a collision depends on directly and which a small `ReLU` network over the angles alone
//! has to build from products.
//!
//! Every sine and cosine is the quantised model's integer one ([`crate::quant::trig`], within
//! 4.6e-5 of the exact value), divided by 32,767: `libm`'s `sinf` works in `f64`, which a
//! Cortex-M4F emulates in software at about 1,300 instructions a call, so the fourteen features
//! of a 7-joint arm would cost more than the rest of a small screen's score. A classifier does
//! not need the last bits, and the integer sine gives the same bits on every target.
//!
//! # Example
//! ```
//! use armflow_core::screen::ScreenFeatures;
//! let mut f = [0.0f32; 6];
//! let q = [0.5f32, -0.25];
//! assert_eq!(ScreenFeatures::Chain.write(&q, &mut f), 6);
//! assert!((f[0] - libm::sinf(0.5)).abs() < 5e-5);
//! assert!((f[4] - libm::sinf(0.25)).abs() < 5e-5); // sin(q1 + q2)
//! assert!((f[5] - libm::cosf(0.25)).abs() < 5e-5);
//! assert_eq!(ScreenFeatures::Periodic.width(2), 4);
//! ```

use crate::quant::trig::sin_cos_q15;

/// `1 / 32767`: a value on the integer sine's grid as a number in `[-1, 1]`.
const Q15: f32 = 1.0 / 32767.0;

/// `(sin x, cos x)` from the integer sine.
#[inline(always)]
fn sin_cos(x: f32) -> (f32, f32) {
    let (s, c) = sin_cos_q15(x);
    (s as f32 * Q15, c as f32 * Q15)
}

/// A screen's input features (a screen file's header field 8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScreenFeatures {
    /// `sin q_1 .. sin q_D, cos q_1 .. cos q_D`: `2D` inputs.
    Periodic,
    /// The periodic features, then `sin` of the running sums `q_1 + q_2`, ..., `q_1 + .. + q_D`
    /// (summed in `f32`, left to right), then their `cos`: `4D - 2` inputs.
    Chain,
}

impl ScreenFeatures {
    /// The code stored in a screen file's header.
    pub const fn code(self) -> u8 {
        match self {
            Self::Periodic => 0,
            Self::Chain => 1,
        }
    }

    /// The feature kind for a header code.
    pub const fn from_code(code: u8) -> Option<Self> {
        match code {
            0 => Some(Self::Periodic),
            1 => Some(Self::Chain),
            _ => None,
        }
    }

    /// A lower-case name: `periodic`, `chain`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Periodic => "periodic",
            Self::Chain => "chain",
        }
    }

    /// Inputs for `joints` joints.
    pub const fn width(self, joints: u32) -> u32 {
        match self {
            Self::Periodic => 2 * joints,
            Self::Chain => (4 * joints).saturating_sub(2),
        }
    }

    /// Writes the features of configuration `q` into the front of `out` and returns how many
    /// were written: [`width`](Self::width) of them, or none when `out` is shorter than that.
    /// The core's screen and the trainer both call this, so they see the same bits.
    pub fn write(self, q: &[f32], out: &mut [f32]) -> usize {
        let d = q.len();
        let width = self.width(d as u32) as usize;
        let Some(out) = out.get_mut(..width) else {
            return 0;
        };
        let (periodic, sums) = out.split_at_mut(2 * d);
        let (sines, cosines) = periodic.split_at_mut(d);
        for ((s, c), &a) in sines.iter_mut().zip(cosines).zip(q) {
            (*s, *c) = sin_cos(a);
        }
        if self == Self::Chain {
            let (sum_sin, sum_cos) = sums.split_at_mut(d.saturating_sub(1));
            let mut sum = q.first().copied().unwrap_or(0.0);
            for ((&a, s), c) in q.iter().skip(1).zip(sum_sin).zip(sum_cos) {
                sum += a;
                (*s, *c) = sin_cos(sum);
            }
        }
        width
    }
}
