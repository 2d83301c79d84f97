//! The geometric Jacobian of a chain's tool point: how the tool point moves and the last frame
//! turns per radian of each joint.

use crate::spatial::{Chain, Convention};
use nalgebra::{Isometry3, Vector3};

/// The tool frame at a configuration and the Jacobian there.
///
/// Column `i` is `[a_i x (p - o_i), a_i]`: `a_i` the world axis of joint `i`, `o_i` a point on
/// it, `p` the tool point. The axis of a standard-DH joint is the z axis of the frame before it
/// (the base frame for the first), of a modified-DH joint the z axis of its own frame, of a URDF
/// joint its axis carried into world by its frame; each passes through that frame's origin.
///
/// # Example
/// ```
/// use armflow_core::{reach::Jacobian, spatial::{Chain, Convention, DhJoint}};
/// // One link of length 1 about the world z: at q = 0 the tip moves along +y.
/// let chain = Chain::new(Convention::Dh, [DhJoint { a: 1.0, ..DhJoint::default() }], [0.0; 3], None)?;
/// let j = Jacobian::at(&chain, &[0.0]);
/// let [c] = j.columns;
/// assert!((c[1] - 1.0).abs() < 1e-6 && c[0].abs() < 1e-6 && (c[5] - 1.0).abs() < 1e-6);
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jacobian<const N: usize> {
    /// The tool frame ([`Chain::tool_frame`]).
    pub frame: Isometry3<f32>,
    /// One column per joint: linear velocity of the tool point (3), then angular velocity of
    /// the last frame (3), per unit joint rate.
    pub columns: [[f32; 6]; N],
}

impl<const N: usize> Jacobian<N> {
    /// The tool frame and the Jacobian of `chain` at `q`.
    pub fn at(chain: &Chain<N>, q: &[f32; N]) -> Self {
        let frames = chain.frames(q);
        let frame = match (chain.convention(), frames.last()) {
            // A DH chain's tip is its last frame (`Chain::tip`): not computed a second time.
            (Convention::Dh | Convention::Mdh, Some(&tip)) => chain.at_tool(tip),
            _ => chain.tool_frame(q),
        };
        let p = frame.translation.vector;
        let base = Vector3::from(chain.base());
        let urdf = chain.urdf_joints().map(|(rows, _)| rows);
        let mut columns = [[0.0f32; 6]; N];
        for (i, col) in columns.iter_mut().enumerate() {
            let (axis, point) = match (chain.convention(), i.checked_sub(1)) {
                (Convention::Dh, None) => (Vector3::z(), base),
                (Convention::Dh, Some(before)) => {
                    let f = &frames[before];
                    (f.rotation * Vector3::z(), f.translation.vector)
                }
                (Convention::Mdh, _) => (
                    frames[i].rotation * Vector3::z(),
                    frames[i].translation.vector,
                ),
                (Convention::Urdf, _) => {
                    let [x, y, z] = urdf.map_or([0.0, 0.0, 1.0], |rows| rows[i].axis);
                    let a = Vector3::new(x, y, z);
                    let a = a / a.norm();
                    (frames[i].rotation * a, frames[i].translation.vector)
                }
            };
            let lin = axis.cross(&(p - point));
            *col = [lin.x, lin.y, lin.z, axis.x, axis.y, axis.z];
        }
        Self { frame, columns }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reach::{Goal, GoalKind};
    use crate::spatial::{DhJoint, Origin, UrdfJoint};

    /// Central differences of the tool point and of the frame's rotation vector.
    fn numeric<const N: usize>(chain: &Chain<N>, q: &[f32; N]) -> [[f32; 6]; N] {
        let h = 1e-3f32;
        let mut out = [[0.0f32; 6]; N];
        for (i, col) in out.iter_mut().enumerate() {
            let (mut a, mut b) = (*q, *q);
            a[i] += h;
            b[i] -= h;
            let (fa, fb) = (chain.tool_frame(&a), chain.tool_frame(&b));
            let lin = (fa.translation.vector - fb.translation.vector) / (2.0 * h);
            // The rotation from frame b to frame a, as the error of b against a's pose.
            let ang = Goal::of_frame(&fa, GoalKind::Pose).error(&fb).rotation / (2.0 * h);
            *col = [lin.x, lin.y, lin.z, ang.x, ang.y, ang.z];
        }
        out
    }

    fn agree<const N: usize>(chain: &Chain<N>, q: &[f32; N]) {
        let j = Jacobian::at(chain, q);
        let n = numeric(chain, q);
        for (i, (a, b)) in j.columns.iter().zip(&n).enumerate() {
            for (x, y) in a.iter().zip(b) {
                assert!((x - y).abs() < 2e-3, "joint {i}: {a:?} vs {b:?}");
            }
        }
    }

    fn rows() -> [DhJoint; 6] {
        let mut r = [DhJoint::default(); 6];
        for (i, row) in r.iter_mut().enumerate() {
            let f = i as f32;
            *row = DhJoint {
                a: 0.1 + 0.05 * f,
                alpha: 0.7 - 0.4 * f,
                d: 0.2 - 0.03 * f,
                offset: 0.1 * f,
            };
        }
        r
    }

    #[test]
    fn dh_and_mdh_match_finite_differences() {
        for conv in [Convention::Dh, Convention::Mdh] {
            let chain =
                Chain::new(conv, rows(), [0.3, -0.1, 0.2], Some([0.05, 0.02, 0.1])).unwrap();
            for q in [
                [0.0; 6],
                [0.4, -1.2, 2.0, -0.3, 0.9, 3.0],
                [-2.5, 0.7, -0.1, 1.9, -2.2, 0.5],
            ] {
                agree(&chain, &q);
            }
        }
    }

    #[test]
    fn urdf_matches_finite_differences() {
        let joint = |xyz: [f32; 3], rpy: [f32; 3], axis: [f32; 3]| UrdfJoint {
            origin: Origin { xyz, rpy },
            axis,
        };
        let joints = [
            joint([0.0, 0.0, 0.3], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
            joint([0.1, 0.0, 0.2], [0.3, -0.2, 0.5], [0.0, 1.0, 0.0]),
            joint([0.0, 0.4, 0.0], [-0.7, 0.1, 0.0], [0.6, 0.0, 0.8]),
            joint([0.2, 0.1, -0.1], [0.0, 1.2, -0.4], [1.0, 0.0, 0.0]),
        ];
        let tip = Origin {
            xyz: [0.0, 0.0, 0.1],
            rpy: [0.2, 0.0, 0.3],
        };
        let chain = Chain::urdf(joints, tip, [0.0, 0.1, 0.0], Some([0.03, 0.0, 0.05])).unwrap();
        for q in [[0.0; 4], [1.0, -0.5, 2.2, -1.7], [-2.9, 1.4, -0.6, 0.3]] {
            agree(&chain, &q);
        }
    }
}
