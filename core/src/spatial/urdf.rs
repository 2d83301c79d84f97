//! The URDF convention: each revolute joint a fixed origin and a unit axis, its child frame
//! `T_parent * T_origin * Rot(axis, q)`.

use super::frame::{self, IDENTITY, M3, Origin};
use super::vec3::{V3, dot, finite};

/// How far from 1 the length of a joint axis may be (after rounding to `f32`).
pub const AXIS_TOLERANCE: f32 = 1e-5;

/// One revolute joint of a URDF chain: its fixed origin in the parent link's frame, and the
/// unit axis it turns about, in the joint's own frame (the child link's frame at `q = 0`).
///
/// Fixed joints have no row: an importer folds each one into the next joint's origin (or, past
/// the last joint, into the chain's tip).
///
/// # Example
/// ```
/// use armflow_core::spatial::{Origin, UrdfJoint};
/// let shoulder = UrdfJoint { origin: Origin::translation([0.0, 0.0, 0.333]), axis: [0.0, 0.0, 1.0] };
/// assert_eq!(shoulder, UrdfJoint::z(Origin::translation([0.0, 0.0, 0.333])));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct UrdfJoint {
    /// Where the joint frame sits in the parent link's frame.
    pub origin: Origin,
    /// The unit axis, in the joint frame.
    pub axis: [f32; 3],
}

impl UrdfJoint {
    /// A joint about its frame's z axis.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Origin, UrdfJoint};
    /// assert_eq!(UrdfJoint::z(Origin::IDENTITY).axis, [0.0, 0.0, 1.0]);
    /// ```
    pub const fn z(origin: Origin) -> Self {
        Self {
            origin,
            axis: [0.0, 0.0, 1.0],
        }
    }

    /// Whether every number is finite and the axis has unit length (within
    /// [`AXIS_TOLERANCE`]).
    pub(crate) fn is_valid(&self) -> bool {
        self.origin.is_finite()
            && finite(self.axis)
            && (libm::sqrtf(dot(self.axis, self.axis)) - 1.0).abs() <= AXIS_TOLERANCE
    }
}

/// What a joint's frame needs at run time, precomputed from its row: with `R_o` the origin's
/// rotation and `k` the axis, `R_o Rot(k, q) = R_o cos q + (R_o skew(k)) sin q + (R_o k) k^T
/// (1 - cos q)` (Rodrigues).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Prepared {
    /// `R_o`.
    rotation: M3,
    /// `R_o skew(k)`.
    turn: M3,
    /// `R_o k`.
    axis_out: V3,
    /// `k`.
    axis: V3,
    /// The origin's translation.
    xyz: V3,
}

impl Prepared {
    /// The identity joint (never used for a row: fills arrays before they are written).
    pub(crate) const IDENTITY: Self = Self {
        rotation: IDENTITY,
        turn: [[0.0; 3]; 3],
        axis_out: [0.0; 3],
        axis: [0.0; 3],
        xyz: [0.0; 3],
    };

    /// The run-time form of `joint`.
    pub(crate) fn new(joint: &UrdfJoint) -> Self {
        let rotation = frame::rpy_matrix(joint.origin.rpy);
        Self {
            rotation,
            turn: frame::mul(&rotation, &frame::skew(joint.axis)),
            axis_out: frame::apply(&rotation, joint.axis),
            axis: joint.axis,
            xyz: joint.origin.xyz,
        }
    }

    /// `R_o Rot(k, q)`, the joint's rotation relative to its parent at angle `q`.
    #[inline]
    fn rotation_at(&self, q: f32) -> M3 {
        let (s, c) = crate::angle::sin_cos(q);
        let v = 1.0 - c;
        let mut m = [[0.0; 3]; 3];
        for (r, row) in m.iter_mut().enumerate() {
            for (col, slot) in row.iter_mut().enumerate() {
                *slot = c * self.rotation[r][col]
                    + s * self.turn[r][col]
                    + v * self.axis_out[r] * self.axis[col];
            }
        }
        m
    }

    /// The child frame of a parent frame `(m, p)` at angle `q`.
    #[inline]
    pub(crate) fn child(&self, m: &M3, p: V3, q: f32) -> (M3, V3) {
        let origin = frame::place(p, m, self.xyz);
        (frame::mul(m, &self.rotation_at(q)), origin)
    }
}

/// A fixed transform, precomputed: rotation and translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Fixed {
    /// The rotation.
    pub(crate) rotation: M3,
    /// The translation.
    pub(crate) xyz: V3,
}

impl Fixed {
    /// The run-time form of `origin`.
    pub(crate) fn new(origin: &Origin) -> Self {
        Self {
            rotation: frame::rpy_matrix(origin.rpy),
            xyz: origin.xyz,
        }
    }

    /// The frame `(m, p) * self`.
    #[inline]
    pub(crate) fn after(&self, m: &M3, p: V3) -> (M3, V3) {
        (frame::mul(m, &self.rotation), frame::place(p, m, self.xyz))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::FRAC_PI_2;

    #[test]
    fn a_joint_turns_about_its_axis() {
        // Origin 1 up and rolled by 90 deg (the joint's z is the parent's -y); axis z.
        let joint = UrdfJoint::z(Origin {
            xyz: [0.0, 0.0, 1.0],
            rpy: [FRAC_PI_2, 0.0, 0.0],
        });
        let j = Prepared::new(&joint);
        let (m, p) = j.child(&IDENTITY, [0.0; 3], FRAC_PI_2);
        assert_eq!(p, [0.0, 0.0, 1.0]);
        // The child's x: the joint's x (the parent's x) turned by 90 deg about the joint's z
        // (the parent's -y): the parent's z.
        let x = [m[0][0], m[1][0], m[2][0]];
        assert!(
            x[0].abs() < 1e-6 && x[1].abs() < 1e-6 && (x[2] - 1.0).abs() < 1e-6,
            "{x:?}"
        );
        assert!(joint.is_valid());
        assert!(
            !UrdfJoint {
                axis: [0.0, 0.0, 2.0],
                ..joint
            }
            .is_valid()
        );
    }
}
