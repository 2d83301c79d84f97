//! How many joints and obstacles a scene may have.
//!
//! The joint range is the core's, so any scene this crate accepts is one a weight file can be
//! trained for. A planar arm has one link per joint; a spatial arm's links are counted by the
//! core ([`MAX_LINKS`](armflow_core::spatial::MAX_LINKS): one per joint, plus a DH chain's
//! tool link or a URDF chain's base link).

/// Fewest joints a scene's arm may have (the core's `arch::MIN_JOINTS`).
///
/// ```
/// assert_eq!(armflow_scene_file::MIN_JOINTS, 2);
/// ```
pub const MIN_JOINTS: usize = armflow_core::arch::MIN_JOINTS as usize;

/// Most joints a scene's arm may have (the core's `arch::MAX_JOINTS`).
///
/// ```
/// assert_eq!(armflow_scene_file::MAX_JOINTS, 8);
/// ```
pub const MAX_JOINTS: usize = armflow_core::arch::MAX_JOINTS as usize;

/// Most obstacles a scene may hold: the obstacle capacity `M` of the core's `Scene<N, M>` (and
/// of its `SpatialScene<N, M>`) in every tool that reads scene files.
///
/// ```
/// let scene: armflow_core::Scene<2, { armflow_scene_file::MAX_OBSTACLES }> =
///     armflow_core::Scene::new(armflow_core::Arm::new([1.0, 1.0])?, &[])?;
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
pub const MAX_OBSTACLES: usize = 32;
