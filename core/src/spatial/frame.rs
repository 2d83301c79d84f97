//! Rigid frames as plain `f32` arrays: a rotation (row-major 3x3) and an origin, the URDF
//! origin `xyz` + `rpy`, and the products the URDF kinematics needs, written out so every
//! target rounds them the same way.

use super::vec3::V3;
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};

/// A row-major 3x3 matrix: `m[r][c]`.
pub(crate) type M3 = [[f32; 3]; 3];

/// The identity rotation.
pub(crate) const IDENTITY: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// A fixed transform as URDF writes it: a translation `xyz`, then a rotation `rpy` (roll about
/// x, then pitch about y, then yaw about z, all about the fixed axes: `R = Rz(yaw) Ry(pitch)
/// Rx(roll)`).
///
/// # Example
/// ```
/// use armflow_core::spatial::Origin;
/// let o = Origin { xyz: [0.0, 0.0, 0.333], rpy: [0.0; 3] };
/// assert_eq!(o, Origin::translation([0.0, 0.0, 0.333]));
/// assert_eq!(Origin::IDENTITY.xyz, [0.0; 3]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Origin {
    /// The translation, in the parent frame.
    pub xyz: [f32; 3],
    /// Roll, pitch, yaw in radians.
    pub rpy: [f32; 3],
}

impl Origin {
    /// No translation, no rotation.
    pub const IDENTITY: Self = Self {
        xyz: [0.0; 3],
        rpy: [0.0; 3],
    };

    /// A translation alone.
    ///
    /// # Example
    /// ```
    /// let o = armflow_core::spatial::Origin::translation([1.0, 2.0, 3.0]);
    /// assert_eq!((o.xyz, o.rpy), ([1.0, 2.0, 3.0], [0.0; 3]));
    /// ```
    pub const fn translation(xyz: [f32; 3]) -> Self {
        Self { xyz, rpy: [0.0; 3] }
    }

    /// Whether every number is finite.
    pub(crate) fn is_finite(&self) -> bool {
        self.xyz.iter().chain(&self.rpy).all(|v| v.is_finite())
    }
}

/// `Rz(yaw) Ry(pitch) Rx(roll)`.
pub(crate) fn rpy_matrix([roll, pitch, yaw]: V3) -> M3 {
    let (sr, cr) = libm::sincosf(roll);
    let (sp, cp) = libm::sincosf(pitch);
    let (sy, cy) = libm::sincosf(yaw);
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// `a * b`.
#[inline]
pub(crate) fn mul(a: &M3, b: &M3) -> M3 {
    let mut out = [[0.0; 3]; 3];
    for (row, ar) in out.iter_mut().zip(a) {
        for (c, slot) in row.iter_mut().enumerate() {
            *slot = ar[0] * b[0][c] + ar[1] * b[1][c] + ar[2] * b[2][c];
        }
    }
    out
}

/// `m * v`.
#[inline]
pub(crate) fn apply(m: &M3, v: V3) -> V3 {
    let [x, y, z] = v;
    [
        m[0][0] * x + m[0][1] * y + m[0][2] * z,
        m[1][0] * x + m[1][1] * y + m[1][2] * z,
        m[2][0] * x + m[2][1] * y + m[2][2] * z,
    ]
}

/// `p + m * v`: a point `v` of a frame with rotation `m` and origin `p`, in the parent frame.
#[inline]
pub(crate) fn place(p: V3, m: &M3, v: V3) -> V3 {
    let r = apply(m, v);
    [p[0] + r[0], p[1] + r[1], p[2] + r[2]]
}

/// The skew matrix of `k`: `skew(k) v = k x v`.
pub(crate) fn skew([x, y, z]: V3) -> M3 {
    [[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]]
}

/// A frame (rotation and origin) as a nalgebra isometry.
pub(crate) fn isometry(m: &M3, p: V3) -> Isometry3<f32> {
    let matrix = Matrix3::new(
        m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
    );
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(matrix));
    Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), rotation)
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::FRAC_PI_2;

    fn close(a: &M3, b: &M3) -> bool {
        a.iter()
            .flatten()
            .zip(b.iter().flatten())
            .all(|(x, y)| (x - y).abs() < 1e-6)
    }

    #[test]
    fn rpy_is_yaw_pitch_roll_about_fixed_axes() {
        // Roll alone turns y onto z.
        let r = rpy_matrix([FRAC_PI_2, 0.0, 0.0]);
        let y = apply(&r, [0.0, 1.0, 0.0]);
        assert!((y[2] - 1.0).abs() < 1e-6 && y[1].abs() < 1e-6);
        // Roll then yaw (fixed axes) = Rz * Rx.
        let rx = rpy_matrix([0.3, 0.0, 0.0]);
        let rz = rpy_matrix([0.0, 0.0, -0.7]);
        let ry = rpy_matrix([0.0, 1.1, 0.0]);
        assert!(close(
            &rpy_matrix([0.3, 1.1, -0.7]),
            &mul(&mul(&rz, &ry), &rx)
        ));
        assert!(close(&mul(&IDENTITY, &rz), &rz));
    }

    #[test]
    fn skew_is_the_cross_product() {
        let k = [0.2, -0.5, 0.9];
        let v = [1.0, 2.0, -3.0];
        assert_eq!(apply(&skew(k), v), super::super::vec3::cross(k, v));
    }
}
