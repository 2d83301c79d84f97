//! How many links, joints and obstacles a scene may have.
//!
//! The link range is the core's joint range, so any scene this crate accepts is one a weight
//! file can be trained for. A spatial arm's joints take the same range ([`MIN_LINKS`] to
//! [`MAX_LINKS`] joints; a tool adds one capsule, not a joint).

use armflow_core::arch::{MAX_JOINTS, MIN_JOINTS};

/// Fewest links a scene's arm may have (the core's [`MIN_JOINTS`]).
///
/// ```
/// assert_eq!(armflow_scene_file::MIN_LINKS, 2);
/// ```
pub const MIN_LINKS: usize = MIN_JOINTS as usize;

/// Most links a scene's arm may have (the core's [`MAX_JOINTS`]).
///
/// ```
/// assert_eq!(armflow_scene_file::MAX_LINKS, 8);
/// ```
pub const MAX_LINKS: usize = MAX_JOINTS as usize;

/// Most obstacles a scene may hold: the obstacle capacity `M` of the core's `Scene<N, M>` (and
/// of its `SpatialScene<N, M>`) in every tool that reads scene files.
///
/// ```
/// let scene: armflow_core::Scene<2, { armflow_scene_file::MAX_OBSTACLES }> =
///     armflow_core::Scene::new(armflow_core::Arm::new([1.0, 1.0])?, &[])?;
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
pub const MAX_OBSTACLES: usize = 32;
