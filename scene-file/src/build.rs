//! From a checked scene to the core's check: the one conversion of a spec into the core's plain
//! data ([`CoreParts`]), and the core's one builder from it
//! ([`SpatialScene::from_parts`](armflow_core::spatial::SpatialScene::from_parts),
//! [`Scene::from_links`](armflow_core::Scene::from_links)).
//!
//! ```
//! use armflow_scene_file::parse;
//! use armflow_core::CollisionCheck;
//! let text = "[arm]\nconvention = \"dh\"\n\
//!             [[arm.joints]]\na = 0.5\nalpha = 0.0\nd = 0.0\nradius = 0.05\n\
//!             [[arm.joints]]\na = 0.5\nalpha = 0.0\nd = 0.0\nradius = 0.05\n\
//!             [[obstacles]]\ntype = \"sphere\"\ncenter = [1.0, 0.0, 0.0]\nradius = 0.1\n";
//! let scene = parse(text, "two.toml")?.build::<2, 4>()?;
//! assert_eq!(scene.kind(), "spatial");
//! assert!(!scene.is_free(&[0.0, 0.0]) && scene.is_free(&[1.0, 0.0]));
//! # Ok::<(), armflow_scene_file::SceneFileError>(())
//! ```

use crate::error::SceneFileError;
use crate::spec::{Convention, Obstacle, PlanarSpec, SceneSpec, SpatialSpec};
use armflow_core::collision::ArmScene;
use armflow_core::spatial::{
    self, Aabb, Capsule, DhJoint, JointParts, Origin, SpatialParts, SpatialScene, Sphere, UrdfJoint,
};
use armflow_core::{Circle, Scene};

/// A spatial scene as the core's plain data, owned: what [`SpatialSpec::core_parts`] hands
/// over, borrowed as [`SpatialParts`] by [`as_parts`](Self::as_parts). A firmware build script
/// writes these values as constants; everything else builds from them at run time.
#[derive(Clone, Debug, PartialEq)]
pub struct CoreParts {
    /// The convention.
    pub convention: spatial::Convention,
    /// A DH scene's rows (empty for a URDF one).
    pub rows: Vec<DhJoint>,
    /// A DH scene's link radii (empty for a URDF one).
    pub radii: Vec<f32>,
    /// A DH scene's tool link radius.
    pub tool_radius: Option<f32>,
    /// A URDF scene's joints (empty for a DH one).
    pub urdf: Vec<UrdfJoint>,
    /// A URDF scene's tip.
    pub tip: Origin,
    /// A URDF scene's capsules, link by link.
    pub capsules: Vec<Capsule>,
    /// The base translation.
    pub base: [f32; 3],
    /// The tool point.
    pub tool: Option<[f32; 3]>,
    /// One entry per joint.
    pub limits: Vec<Option<[f32; 2]>>,
    /// The obstacles.
    pub obstacles: Vec<spatial::Obstacle>,
    /// Skipped link pairs.
    pub skip: Vec<[usize; 2]>,
}

impl CoreParts {
    /// The parts, borrowed as the core's builder takes them.
    pub fn as_parts(&self) -> SpatialParts<'_> {
        let joints = if self.convention == spatial::Convention::Urdf {
            JointParts::Urdf {
                joints: &self.urdf,
                tip: self.tip,
                capsules: &self.capsules,
            }
        } else {
            JointParts::Dh {
                convention: self.convention,
                rows: &self.rows,
                radii: &self.radii,
                tool_radius: self.tool_radius,
            }
        };
        SpatialParts {
            joints,
            base: self.base,
            tool: self.tool,
            limits: &self.limits,
            obstacles: &self.obstacles,
            skip: &self.skip,
        }
    }
}

impl SpatialSpec {
    /// The scene as the core's plain data: the one place a spec's numbers become core types.
    ///
    /// ```
    /// use armflow_scene_file::parse_spatial;
    /// let text = "[arm]\nconvention = \"mdh\"\n\
    ///             [[arm.joints]]\na = 0\nalpha = 0\nd = 0.3\nradius = 0.1\n\
    ///             [[arm.joints]]\na = 0.4\nalpha = 1.5707964\nd = 0\n";
    /// let parts = parse_spatial(text, "two.toml")?.core_parts();
    /// assert_eq!((parts.rows.len(), parts.radii[0]), (2, 0.1));
    /// # Ok::<(), armflow_scene_file::SceneFileError>(())
    /// ```
    pub fn core_parts(&self) -> CoreParts {
        let urdf = self.convention == Convention::Urdf;
        let capsules = self
            .links
            .iter()
            .enumerate()
            .flat_map(|(link, l)| {
                l.capsules.iter().map(move |c| Capsule {
                    link: link as u8,
                    a: c.a,
                    b: c.b,
                    radius: c.radius,
                })
            })
            .collect();
        CoreParts {
            convention: self.convention,
            rows: if urdf {
                Vec::new()
            } else {
                self.joints
                    .iter()
                    .map(|j| DhJoint {
                        a: j.a,
                        alpha: j.alpha,
                        d: j.d,
                        offset: j.offset,
                    })
                    .collect()
            },
            radii: if urdf {
                Vec::new()
            } else {
                self.joints.iter().map(|j| j.radius).collect()
            },
            tool_radius: self.tool.filter(|_| !urdf).map(|t| t.radius),
            urdf: self.joints.iter().filter_map(|j| j.urdf).collect(),
            tip: self.tip,
            capsules,
            base: self.base,
            tool: self.tool.map(|t| t.point),
            limits: self.joints.iter().map(|j| j.limits).collect(),
            obstacles: self.obstacles.iter().map(core_obstacle).collect(),
            skip: self.skip.clone(),
        }
    }

    /// The core's check for this scene, with `N` joints and room for `M` obstacles.
    ///
    /// # Errors
    /// [`SceneFileError::JointMismatch`] when the scene does not have `N` joints;
    /// [`SceneFileError::Core`] when the core refuses it (more than `M` obstacles).
    ///
    /// ```
    /// use armflow_scene_file::{parse_spatial, SceneFileError};
    /// let text = "[arm]\nconvention = \"mdh\"\n\
    ///             [[arm.joints]]\na = 0\nalpha = 0\nd = 0.3\n\
    ///             [[arm.joints]]\na = 0.4\nalpha = 1.5707964\nd = 0\n";
    /// let spec = parse_spatial(text, "two.toml")?;
    /// assert_eq!(spec.build::<2, 0>()?.links(), 2);
    /// let err = spec.build::<3, 0>().unwrap_err();
    /// assert_eq!(err.to_string(), "the scene has 2 joints but the check is built for 3");
    /// # Ok::<(), SceneFileError>(())
    /// ```
    pub fn build<const N: usize, const M: usize>(
        &self,
    ) -> Result<SpatialScene<N, M>, SceneFileError> {
        mismatch(self.joints(), N)?;
        SpatialScene::from_parts(&self.core_parts().as_parts()).map_err(SceneFileError::Core)
    }
}

impl PlanarSpec {
    /// The core's planar check for this scene, with `N` joints and room for `M` obstacles.
    ///
    /// # Errors
    /// As [`SpatialSpec::build`].
    ///
    /// ```
    /// let spec = armflow_scene_file::parse_planar("[arm]\nlinks = [1.5, 1.0]\n", "seed.toml")?;
    /// assert!(spec.build::<2, 4>()?.is_free(&[0.0, 0.0]));
    /// assert!(spec.build::<3, 4>().is_err());
    /// # Ok::<(), armflow_scene_file::SceneFileError>(())
    /// ```
    pub fn build<const N: usize, const M: usize>(&self) -> Result<Scene<N, M>, SceneFileError> {
        mismatch(self.joints(), N)?;
        Scene::from_links(&self.links, &self.core_circles()).map_err(SceneFileError::Core)
    }

    /// The circles as the core's.
    ///
    /// ```
    /// let text = "[arm]\nlinks = [1, 1]\n[[obstacles]]\ncenter = [0.6, -1.4]\nradius = 0.4\n";
    /// let spec = armflow_scene_file::parse_planar(text, "one.toml")?;
    /// assert_eq!(spec.core_circles(), [armflow_core::Circle::new(0.6, -1.4, 0.4)]);
    /// # Ok::<(), armflow_scene_file::SceneFileError>(())
    /// ```
    pub fn core_circles(&self) -> Vec<Circle> {
        self.obstacles
            .iter()
            .map(|c| Circle::new(c.center[0], c.center[1], c.radius))
            .collect()
    }
}

impl SceneSpec {
    /// The core's check for this scene, planar or spatial, with `N` joints and room for `M`
    /// obstacles: the one builder every tool calls.
    ///
    /// # Errors
    /// As [`SpatialSpec::build`].
    pub fn build<const N: usize, const M: usize>(&self) -> Result<ArmScene<N, M>, SceneFileError> {
        match self {
            Self::Planar(p) => p.build().map(ArmScene::Planar),
            Self::Spatial(s) => s.build().map(ArmScene::Spatial),
        }
    }

    /// Number of joints.
    ///
    /// ```
    /// let spec = armflow_scene_file::parse("[arm]\nlinks = [1.5, 1.0]\n", "seed.toml")?;
    /// assert_eq!(spec.joints(), 2);
    /// # Ok::<(), armflow_scene_file::SceneFileError>(())
    /// ```
    pub fn joints(&self) -> usize {
        match self {
            Self::Planar(p) => p.joints(),
            Self::Spatial(s) => s.joints(),
        }
    }
}

/// Refuses a check of `expected` joints for a scene of `found`.
fn mismatch(found: usize, expected: usize) -> Result<(), SceneFileError> {
    if found == expected {
        Ok(())
    } else {
        Err(SceneFileError::JointMismatch { found, expected })
    }
}

/// A scene file's obstacle as the core's.
fn core_obstacle(o: &Obstacle) -> spatial::Obstacle {
    match *o {
        Obstacle::Sphere { center, radius } => {
            spatial::Obstacle::Sphere(Sphere::new(center, radius))
        }
        Obstacle::Box {
            center,
            half_extents,
        } => spatial::Obstacle::Box(Aabb::new(center, half_extents)),
    }
}
