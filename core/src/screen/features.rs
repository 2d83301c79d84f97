//! What a screen sees of a configuration: its input features.
//!
//! [`ScreenFeatures::Periodic`] is the model's periodic features (`sin` of every angle, then
//! `cos`). [`ScreenFeatures::Chain`] adds the sine and cosine of every running sum of the
//! angles, `q_1 + q_2`, `q_1 + q_2 + q_3`, ... up to all `D`: on a planar chain these are the
//! directions of links 2 to `D` in the world, which a collision depends on directly and which a
//! small `ReLU` network over the angles alone has to build from products. The sums' sines and
//! cosines come from the angles' by the angle-addition formulas (four products and two sums a
//! joint, in a fixed order), not from `sinf` of the sum, so they cost no more calls of the sine.
//!
//! # Example
//! ```
//! use armflow_core::screen::ScreenFeatures;
//! let mut f = [0.0f32; 6];
//! let q = [0.5f32, -0.25];
//! assert_eq!(ScreenFeatures::Chain.write(&q, &mut f), 6);
//! assert!((f[4] - libm::sinf(0.25)).abs() < 1e-6); // sin(q1 + q2)
//! assert!((f[5] - libm::cosf(0.25)).abs() < 1e-6);
//! assert_eq!(ScreenFeatures::Periodic.width(2), 4);
//! ```

use crate::arch::Features;

/// A screen's input features (a screen file's header field 8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScreenFeatures {
    /// `sin q_1 .. sin q_D, cos q_1 .. cos q_D`: `2D` inputs.
    Periodic,
    /// The periodic features, then `sin` of the running sums `q_1 + q_2`, ..., `q_1 + .. + q_D`,
    /// then their `cos`: `4D - 2` inputs.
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
        Features::Periodic.write(q, periodic);
        if self == Self::Chain {
            let (sines, cosines) = periodic.split_at(d);
            let (sum_sin, sum_cos) = sums.split_at_mut(d.saturating_sub(1));
            let (mut s, mut c) = match (sines.first(), cosines.first()) {
                (Some(&s), Some(&c)) => (s, c),
                _ => return width,
            };
            for (((&sk, &ck), os), oc) in sines[1..]
                .iter()
                .zip(&cosines[1..])
                .zip(sum_sin)
                .zip(sum_cos)
            {
                (s, c) = (s * ck + c * sk, c * ck - s * sk);
                *os = s;
                *oc = c;
            }
        }
        width
    }
}
