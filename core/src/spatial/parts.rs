//! A spatial scene as plain data, and the one builder that turns it into a [`SpatialScene`]:
//! what a scene file reader hands over at run time and a firmware image holds as constants.

use super::capsule::Capsule;
use super::chain::{Chain, Convention, DhJoint};
use super::check::SpatialScene;
use super::frame::Origin;
use super::obstacle::Obstacle;
use super::urdf::UrdfJoint;
use crate::error::SceneError;

/// The joints of a [`SpatialParts`], in their convention, with the capsules that go with them.
///
/// # Example
/// ```
/// use armflow_core::spatial::{Convention, DhJoint, JointParts};
/// const ROWS: [DhJoint; 2] = [DhJoint { a: 0.5, alpha: 0.0, d: 0.0, offset: 0.0 }; 2];
/// let j = JointParts::Dh { convention: Convention::Dh, rows: &ROWS, radii: &[0.05, 0.05], tool_radius: None };
/// assert_eq!(j.joints(), 2);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointParts<'a> {
    /// A Denavit-Hartenberg table and one capsule radius per link.
    Dh {
        /// [`Convention::Dh`] or [`Convention::Mdh`].
        convention: Convention,
        /// The rows, base joint first.
        rows: &'a [DhJoint],
        /// One radius per joint's link.
        radii: &'a [f32],
        /// The tool link's radius (with a tool; `None`: the last link's).
        tool_radius: Option<f32>,
    },
    /// URDF joints, the tip, and the links' capsules.
    Urdf {
        /// The revolute joints, base joint first.
        joints: &'a [UrdfJoint],
        /// The fixed transform from the last joint's frame to the tip frame.
        tip: Origin,
        /// The capsules, each naming its link.
        capsules: &'a [Capsule],
    },
}

impl JointParts<'_> {
    /// How many joints there are.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{JointParts, Origin};
    /// let j = JointParts::Urdf { joints: &[], tip: Origin::IDENTITY, capsules: &[] };
    /// assert_eq!(j.joints(), 0);
    /// ```
    pub const fn joints(&self) -> usize {
        match self {
            Self::Dh { rows, .. } => rows.len(),
            Self::Urdf { joints, .. } => joints.len(),
        }
    }
}

/// Everything a [`SpatialScene`] is made of, as borrowed plain data: the one input of
/// [`SpatialScene::from_parts`].
///
/// # Example
/// ```
/// use armflow_core::spatial::{Convention, DhJoint, JointParts, Obstacle, SpatialParts, SpatialScene, Sphere};
/// const ROWS: [DhJoint; 2] = [DhJoint { a: 1.0, alpha: 0.0, d: 0.0, offset: 0.0 }; 2];
/// const PARTS: SpatialParts<'static> = SpatialParts {
///     joints: JointParts::Dh { convention: Convention::Dh, rows: &ROWS, radii: &[0.1, 0.1], tool_radius: None },
///     base: [0.0; 3],
///     tool: None,
///     limits: &[None, Some([-2.0, 2.0])],
///     obstacles: &[Obstacle::Sphere(Sphere::new([2.0, 0.0, 0.0], 0.2))],
///     skip: &[],
/// };
/// let scene: SpatialScene<2, 4> = SpatialScene::from_parts(&PARTS)?;
/// assert!(!scene.is_free(&[0.0, 0.0]) && scene.is_free(&[1.0, 0.0]));
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialParts<'a> {
    /// The joints and the links' capsules.
    pub joints: JointParts<'a>,
    /// Translation of the base frame.
    pub base: [f32; 3],
    /// The tool point in the tip frame.
    pub tool: Option<[f32; 3]>,
    /// One entry per joint: `Some([lo, hi])` for a limited one, `None` for a periodic one.
    pub limits: &'a [Option<[f32; 2]>],
    /// The obstacles.
    pub obstacles: &'a [Obstacle],
    /// Link pairs not checked for self-collision.
    pub skip: &'a [[usize; 2]],
}

impl<const N: usize, const M: usize> SpatialScene<N, M> {
    /// The scene `parts` describe, checked as [`Chain::new`] or [`Chain::urdf`] and
    /// [`SpatialScene::new`] or [`SpatialScene::with_capsules`] check it.
    ///
    /// # Errors
    /// [`SceneError::JointCount`] when the joints, radii or limits are not `N`; otherwise the
    /// errors of the constructors named above.
    ///
    /// # Example
    /// ```
    /// use armflow_core::{spatial::{JointParts, Origin, SpatialParts, SpatialScene}, SceneError};
    /// let parts = SpatialParts {
    ///     joints: JointParts::Urdf { joints: &[], tip: Origin::IDENTITY, capsules: &[] },
    ///     base: [0.0; 3], tool: None, limits: &[], obstacles: &[], skip: &[],
    /// };
    /// let err = SpatialScene::<2, 0>::from_parts(&parts).unwrap_err();
    /// assert_eq!(err, SceneError::JointCount { found: 0, expected: 2 });
    /// ```
    pub fn from_parts(parts: &SpatialParts<'_>) -> Result<Self, SceneError> {
        let count = |found: usize| {
            if found == N {
                Ok(())
            } else {
                Err(SceneError::JointCount { found, expected: N })
            }
        };
        count(parts.joints.joints())?;
        count(parts.limits.len())?;
        let limits: [Option<[f32; 2]>; N] =
            core::array::from_fn(|i| parts.limits.get(i).copied().flatten());
        match parts.joints {
            JointParts::Dh {
                convention,
                rows,
                radii,
                tool_radius,
            } => {
                count(radii.len())?;
                let rows: [DhJoint; N] =
                    core::array::from_fn(|i| rows.get(i).copied().unwrap_or_default());
                let radii: [f32; N] =
                    core::array::from_fn(|i| radii.get(i).copied().unwrap_or(0.0));
                let chain = Chain::new(convention, rows, parts.base, parts.tool)?;
                Self::new(
                    chain,
                    radii,
                    tool_radius,
                    limits,
                    parts.obstacles,
                    parts.skip,
                )
            }
            JointParts::Urdf {
                joints,
                tip,
                capsules,
            } => {
                let joints: [UrdfJoint; N] =
                    core::array::from_fn(|i| joints.get(i).copied().unwrap_or_default());
                let chain = Chain::urdf(joints, tip, parts.base, parts.tool)?;
                Self::with_capsules(chain, capsules, limits, parts.obstacles, parts.skip)
            }
        }
    }
}
