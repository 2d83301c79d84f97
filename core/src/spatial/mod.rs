//! Spatial serial arms: Denavit-Hartenberg or URDF chains, capsule links, sphere and box
//! obstacles, self-collision and joint limits.
//!
//! | module | holds |
//! |---|---|
//! | [`chain`] | DH, modified-DH and URDF chains, forward kinematics (hand-written and nalgebra) |
//! | [`urdf`] | URDF joints: a fixed origin and a unit axis |
//! | [`frame`] | URDF origins (`xyz`, `rpy`) and the rotation products |
//! | [`capsule`] | a link's capsules in its frame, and in the world at a configuration |
//! | [`distance`] | exact squared distances: segment-point, segment-segment, segment-box |
//! | [`obstacle`] | spheres, axis-aligned boxes, and how close a capsule comes to each |
//! | [`check`] | the scene: capsules, limits, skipped pairs |
//! | [`contact`] | the collision test, its contacts, the clearance |
//! | [`parts`] | the scene as plain data and the one builder from it |
//!
//! Everything is `f32`, fixed-size and heap-free, like the planar [`Scene`](crate::Scene), which
//! [`SpatialScene::from_planar`] maps into the plane z = 0 with the same answers.
//!
//! ## Example
//! ```
//! use armflow_core::spatial::{Aabb, Chain, Contact, Convention, DhJoint, Obstacle, SpatialScene, Sphere};
//! use core::f32::consts::FRAC_PI_2;
//! // A vertical shoulder, then two links of 0.4 in the plane the shoulder turns.
//! let joints = [
//!     DhJoint { d: 0.3, alpha: FRAC_PI_2, ..DhJoint::default() },
//!     DhJoint { a: 0.4, ..DhJoint::default() },
//!     DhJoint { a: 0.4, ..DhJoint::default() },
//! ];
//! let chain = Chain::new(Convention::Dh, joints, [0.0; 3], Some([0.1, 0.0, 0.0]))?;
//! let obstacles = [
//!     Obstacle::Box(Aabb::from_corners([-1.0, -1.0, -0.1], [1.0, 1.0, -0.06])), // the table
//!     Obstacle::Sphere(Sphere::new([0.6, 0.0, 0.35], 0.05)),
//! ];
//! let limits = [None, Some([-0.5, 2.5]), Some([-2.5, 2.5])];
//! let scene: SpatialScene<3, 4> =
//!     SpatialScene::new(chain, [0.05, 0.04, 0.03], Some(0.02), limits, &obstacles, &[])?;
//! assert_eq!(scene.links(), 4);
//! assert!(scene.is_free(&[0.0, FRAC_PI_2, 0.0])); // straight up
//! // Stretched out level at the shoulder's height, 0.3: link 2 passes 0.05 under the sphere.
//! let level = [0.0, 0.0, 0.0];
//! assert_eq!(scene.first_contact(&level), Some(Contact::Obstacle { link: 2, obstacle: 1 }));
//! assert!((scene.clearance(&level) - (0.05 - 0.05 - 0.03)).abs() < 1e-6);
//! // Turned aside it clears the sphere; folded down (joint 1 at its limit) it hits the table.
//! assert!(scene.is_free(&[1.0, 0.0, 0.0]));
//! assert_eq!(scene.first_contact(&[0.0, -0.5, -1.5]), Some(Contact::Obstacle { link: 2, obstacle: 0 }));
//! # Ok::<(), armflow_core::SceneError>(())
//! ```

pub mod capsule;
pub mod chain;
pub mod check;
pub mod contact;
pub mod distance;
pub mod frame;
pub mod obstacle;
pub mod parts;
pub mod urdf;
mod vec3;

pub use capsule::{Capsule, MAX_CAPSULES, WorldCapsule, WorldCapsules};
pub use chain::{Chain, Convention, DhJoint, MAX_LINKS, MAX_POINTS, Points};
pub use check::SpatialScene;
pub use contact::Contact;
pub use distance::{
    point_aabb_sq, segment_aabb_depth, segment_aabb_sq, segment_point_sq, segment_segment_sq,
};
pub use frame::Origin;
pub use obstacle::{Aabb, Obstacle, Sphere};
pub use parts::{JointParts, SpatialParts};
pub use urdf::{AXIS_TOLERANCE, UrdfJoint};
