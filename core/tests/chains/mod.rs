//! The Franka Panda chain and its Panda-like scene, shared by `tests/spatial.rs` and
//! `benches/spatial.rs` (which takes this file by its path).

use armflow_core::spatial::{Aabb, Chain, Convention, DhJoint, Obstacle, SpatialScene, Sphere};
use core::f32::consts::{FRAC_PI_2, FRAC_PI_4};

/// A DH row with no joint offset.
pub fn row(a: f32, alpha: f32, d: f32) -> DhJoint {
    DhJoint {
        a,
        alpha,
        d,
        offset: 0.0,
    }
}

/// Franka Panda, modified DH, with the flange as the tool point.
pub fn panda() -> Chain<7> {
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    let alpha = [
        0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2,
    ];
    Chain::new(
        Convention::Mdh,
        core::array::from_fn(|i| row(a[i], alpha[i], d[i])),
        [0.0; 3],
        Some([0.0, 0.0, 0.107]),
    )
    .unwrap()
}

/// Franka's joint limits (rad).
pub const PANDA_LIMITS: [[f32; 2]; 7] = [
    [-2.8973, 2.8973],
    [-1.7628, 1.7628],
    [-2.8973, 2.8973],
    [-3.0718, -0.0698],
    [-2.8973, 2.8973],
    [-0.0175, 3.7525],
    [-2.8973, 2.8973],
];

/// Franka's "ready" pose.
pub const PANDA_READY: [f32; 7] = [
    0.0,
    -FRAC_PI_4,
    0.0,
    -3.0 * FRAC_PI_4,
    0.0,
    FRAC_PI_2,
    FRAC_PI_4,
];

/// The Panda-like scene: capsules, Franka's limits, a table, a wall, a shelf and three
/// spheres; 17 self pairs checked (of the 21 non-adjacent ones, the 4 that touch in every pose
/// are skipped).
pub fn panda_scene() -> SpatialScene<7, 8> {
    let obstacles = [
        Obstacle::Box(Aabb::from_corners([-1.0, -1.0, -0.17], [1.0, 1.0, -0.07])),
        Obstacle::Box(Aabb::from_corners([-0.8, -1.0, -0.07], [-0.7, 1.0, 1.2])),
        Obstacle::Box(Aabb::from_corners([0.45, -0.3, 0.35], [0.75, 0.3, 0.38])),
        Obstacle::Sphere(Sphere::new([0.5, 0.4, 0.3], 0.1)),
        Obstacle::Sphere(Sphere::new([0.3, -0.45, 0.6], 0.12)),
        Obstacle::Sphere(Sphere::new([0.0, 0.55, 0.9], 0.08)),
    ];
    SpatialScene::new(
        panda(),
        [0.06, 0.06, 0.06, 0.05, 0.05, 0.05, 0.04],
        Some(0.03),
        PANDA_LIMITS.map(Some),
        &obstacles,
        &[[0, 2], [2, 4], [4, 6], [5, 7]],
    )
    .unwrap()
}
