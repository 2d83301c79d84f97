//! What a reach request asks for: a tool pose or a tool position, the tolerance it must be met
//! to, and the error of a tool frame against it.

use crate::error::ReachError;
use nalgebra::{Isometry3, Quaternion, UnitQuaternion, Vector3};

/// A goal for the tool, in the scene's world frame.
///
/// # Example
/// ```
/// use armflow_core::reach::Goal;
/// let g = Goal::pose([0.4, 0.0, 0.5], [0.0, 0.0, 0.0, 1.0])?;
/// assert_eq!(g.kind(), armflow_core::reach::GoalKind::Pose);
/// assert!(Goal::pose([0.4, 0.0, 0.5], [0.0, 0.0, 0.0, 2.0]).is_err()); // not a unit quaternion
/// # Ok::<(), armflow_core::reach::ReachError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Goal {
    /// The tool point at `position` with the last frame's axes turned by `rotation`.
    Pose {
        /// The tool point, metres.
        position: [f32; 3],
        /// The orientation of the last frame.
        rotation: UnitQuaternion<f32>,
    },
    /// The tool point at a position, any orientation.
    Position([f32; 3]),
}

/// Which goals a model was trained for (and a request carries).
///
/// # Example
/// ```
/// use armflow_core::reach::GoalKind;
/// assert_eq!(GoalKind::Pose.encoded_width(), 9);
/// assert_eq!(GoalKind::Position.encoded_width(), 3);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GoalKind {
    /// Position and orientation.
    Pose,
    /// Position only.
    Position,
}

impl GoalKind {
    /// Conditioning inputs the goal takes: the position over the arm's reach (3), and for a
    /// pose the first two columns of the rotation matrix (6 more).
    pub const fn encoded_width(self) -> usize {
        match self {
            Self::Pose => 9,
            Self::Position => 3,
        }
    }

    /// The kind's name: `pose` or `position`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Pose => "pose",
            Self::Position => "position",
        }
    }
}

/// How a goal-conditioned model takes its goal: the kind, and the base point and reach length
/// its positions are measured from and scaled by. A weight file records it (FORMAT.md, the
/// goal extension); the caller's conditioning inputs are then exactly the goal's encoding.
///
/// # Example
/// ```
/// use armflow_core::reach::{Goal, GoalEncoding, GoalKind};
/// let enc = GoalEncoding { kind: GoalKind::Position, base: [0.0, 0.0, 0.3], reach: 2.0 };
/// let mut c = [0.0f32; 3];
/// enc.encode(&Goal::position([1.0, 0.0, 0.3])?, &mut c)?;
/// assert_eq!(c, [0.5, 0.0, 0.0]);
/// # Ok::<(), armflow_core::reach::ReachError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoalEncoding {
    /// Pose or position goals.
    pub kind: GoalKind,
    /// The point positions are measured from (the arm's base).
    pub base: [f32; 3],
    /// The length positions are divided by (the arm's reach), positive.
    pub reach: f32,
}

impl GoalEncoding {
    /// Whether the numbers are usable: a finite base and a finite, positive reach.
    pub fn is_valid(&self) -> bool {
        self.base.iter().all(|v| v.is_finite()) && self.reach.is_finite() && self.reach > 0.0
    }

    /// Writes `goal`'s conditioning inputs into `out` ([`GoalKind::encoded_width`] of them).
    ///
    /// # Errors
    /// [`ReachError::Kind`] for a goal of the other kind, [`ReachError::CondLength`] for an
    /// `out` of the wrong width.
    pub fn encode(&self, goal: &Goal, out: &mut [f32]) -> Result<(), ReachError> {
        if goal.kind() != self.kind {
            return Err(ReachError::Kind {
                model: self.kind,
                goal: goal.kind(),
            });
        }
        goal.encode(self.base, self.reach, out)
    }
}

/// How close a refined configuration must bring the tool: default 1 mm and 1 degree.
///
/// # Example
/// ```
/// use armflow_core::reach::Tolerance;
/// let t = Tolerance::default();
/// assert_eq!(t.position, 1e-3);
/// assert!((t.rotation.to_degrees() - 1.0).abs() < 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Largest distance of the tool point from the goal's, metres.
    pub position: f32,
    /// Largest rotation angle between the frame and the goal's orientation, radians (pose
    /// goals only).
    pub rotation: f32,
}

impl Default for Tolerance {
    fn default() -> Self {
        Self {
            position: 1e-3,
            rotation: core::f32::consts::PI / 180.0,
        }
    }
}

/// The error of a tool frame against a goal: the translation to the goal's point and the
/// rotation vector (axis times angle, world frame) that turns the frame onto the goal's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseError {
    /// Goal point minus tool point, metres.
    pub position: Vector3<f32>,
    /// Rotation vector from the frame's orientation to the goal's (zero for a position goal).
    pub rotation: Vector3<f32>,
}

impl PoseError {
    /// The distance of the tool point from the goal's.
    pub fn position_norm(&self) -> f32 {
        self.position.norm()
    }

    /// The rotation angle between the frame and the goal, radians.
    pub fn rotation_norm(&self) -> f32 {
        self.rotation.norm()
    }

    /// Whether both are within `tol`.
    pub fn within(&self, tol: &Tolerance) -> bool {
        self.position_norm() <= tol.position && self.rotation_norm() <= tol.rotation
    }
}

impl Goal {
    /// A pose goal from a point and a quaternion in `x, y, z, w` order.
    ///
    /// # Errors
    /// [`ReachError::NonFinite`] for a non-finite number, [`ReachError::NotUnit`] for a
    /// quaternion whose norm is more than 1e-3 from 1 (it is normalised within that).
    pub fn pose(position: [f32; 3], xyzw: [f32; 4]) -> Result<Self, ReachError> {
        if position.iter().chain(&xyzw).any(|v| !v.is_finite()) {
            return Err(ReachError::NonFinite);
        }
        let [x, y, z, w] = xyzw;
        let q = Quaternion::new(w, x, y, z);
        if (q.norm() - 1.0).abs() > 1e-3 {
            return Err(ReachError::NotUnit);
        }
        Ok(Self::Pose {
            position,
            rotation: UnitQuaternion::from_quaternion(q),
        })
    }

    /// A position goal.
    ///
    /// # Errors
    /// [`ReachError::NonFinite`] for a non-finite coordinate.
    pub fn position(position: [f32; 3]) -> Result<Self, ReachError> {
        if position.iter().any(|v| !v.is_finite()) {
            return Err(ReachError::NonFinite);
        }
        Ok(Self::Position(position))
    }

    /// The goal a tool frame meets exactly, of `kind`.
    pub fn of_frame(frame: &Isometry3<f32>, kind: GoalKind) -> Self {
        let position = frame.translation.vector.into();
        match kind {
            GoalKind::Pose => Self::Pose {
                position,
                rotation: frame.rotation,
            },
            GoalKind::Position => Self::Position(position),
        }
    }

    /// Its kind.
    pub const fn kind(&self) -> GoalKind {
        match self {
            Self::Pose { .. } => GoalKind::Pose,
            Self::Position(_) => GoalKind::Position,
        }
    }

    /// The tool point it asks for.
    pub const fn point(&self) -> [f32; 3] {
        match self {
            Self::Pose { position, .. } | Self::Position(position) => *position,
        }
    }

    /// The error of `frame` (the chain's tool frame) against this goal.
    pub fn error(&self, frame: &Isometry3<f32>) -> PoseError {
        let p = Vector3::from(self.point()) - frame.translation.vector;
        let rotation = match self {
            Self::Pose { rotation, .. } => {
                let d = rotation * frame.rotation.inverse();
                // The shorter way round: w >= 0.
                let (w, v) = (d.w, d.imag());
                let (w, v) = if w < 0.0 { (-w, -v) } else { (w, v) };
                let s = v.norm();
                if s > 0.0 {
                    v * (2.0 * libm::atan2f(s, w) / s)
                } else {
                    Vector3::zeros()
                }
            }
            Self::Position(_) => Vector3::zeros(),
        };
        PoseError {
            position: p,
            rotation,
        }
    }

    /// Writes the conditioning inputs a goal-conditioned model takes into `out`
    /// ([`GoalKind::encoded_width`] values): the point relative to `base`, divided by `reach`,
    /// then for a pose the first two columns of its rotation matrix.
    ///
    /// # Errors
    /// [`ReachError::CondLength`] when `out` is not exactly that wide.
    pub fn encode(&self, base: [f32; 3], reach: f32, out: &mut [f32]) -> Result<(), ReachError> {
        let width = self.kind().encoded_width();
        if out.len() != width {
            return Err(ReachError::CondLength {
                expected: width,
                found: out.len(),
            });
        }
        let p = self.point();
        for ((o, v), b) in out.iter_mut().zip(p).zip(base) {
            *o = (v - b) / reach;
        }
        if let Self::Pose { rotation, .. } = self {
            let m = rotation.to_rotation_matrix();
            let m = m.matrix();
            for (i, o) in out[3..].iter_mut().enumerate() {
                *o = m[(i % 3, i / 3)];
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Translation3;

    #[test]
    fn the_error_of_a_turned_frame_is_its_rotation_vector() {
        let goal = Goal::pose([1.0, 2.0, 3.0], [0.0, 0.0, 0.0, 1.0]).unwrap();
        let turn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.3);
        let frame = Isometry3::from_parts(Translation3::new(1.0, 2.0, 2.5), turn);
        let e = goal.error(&frame);
        assert!((e.position - Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-6);
        // The goal is the identity: turning the frame back is -0.3 about x.
        assert!((e.rotation - Vector3::new(-0.3, 0.0, 0.0)).norm() < 1e-6);
        assert!(!e.within(&Tolerance::default()));
        assert!(
            goal.error(&Isometry3::translation(1.0, 2.0, 3.0))
                .within(&Tolerance::default())
        );
    }

    #[test]
    fn the_shorter_way_round() {
        let goal = Goal::Pose {
            position: [0.0; 3],
            rotation: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 3.0),
        };
        let frame = Isometry3::rotation(Vector3::new(0.0, 0.0, -3.0));
        // 6 rad one way is 2 pi - 6 = 0.283 the other.
        let e = goal.error(&frame).rotation_norm();
        assert!(
            (e - (2.0 * core::f32::consts::PI - 6.0)).abs() < 1e-5,
            "{e}"
        );
    }

    #[test]
    fn encoding() {
        let g = Goal::pose([1.0, 0.5, 0.0], [0.0, 0.0, 0.0, 1.0]).unwrap();
        let mut out = [0.0f32; 9];
        g.encode([0.0, 0.5, 0.0], 2.0, &mut out).unwrap();
        assert_eq!(out, [0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
        assert_eq!(
            g.encode([0.0; 3], 1.0, &mut [0.0; 3]),
            Err(ReachError::CondLength {
                expected: 9,
                found: 3
            })
        );
        let p = Goal::position([1.0, f32::NAN, 0.0]);
        assert_eq!(p, Err(ReachError::NonFinite));
    }
}
