//! Obstacles in space, spheres and axis-aligned boxes, and how close a capsule link comes to
//! each.

use super::distance::{
    bounds, box_gap_sq, corners, segment_aabb_depth, segment_aabb_sq, segment_point_sq,
};
use super::vec3::finite;
use crate::error::SceneError;

/// A solid ball.
///
/// # Example
/// ```
/// use armflow_core::spatial::Sphere;
/// let ball = Sphere { center: [0.5, 0.0, 0.3], radius: 0.1 };
/// assert_eq!(ball, Sphere::new([0.5, 0.0, 0.3], 0.1));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub center: [f32; 3],
    /// Radius; positive.
    pub radius: f32,
}

impl Sphere {
    /// A sphere from its centre and radius.
    ///
    /// # Example
    /// ```
    /// assert_eq!(armflow_core::spatial::Sphere::new([0.0; 3], 1.0).radius, 1.0);
    /// ```
    pub const fn new(center: [f32; 3], radius: f32) -> Self {
        Self { center, radius }
    }
}

/// A solid box with its edges along the world axes.
///
/// A half extent may be 0 (a flat plate, a bar, or a point). The box is closed: a link whose
/// segment reaches it collides whatever its radius, so even a zero-thickness plate blocks a
/// zero-radius link that passes through it.
///
/// # Example
/// ```
/// use armflow_core::spatial::Aabb;
/// let table = Aabb::from_corners([-1.0, -1.0, -0.05], [1.0, 1.0, 0.0]);
/// assert_eq!(table.center, [0.0, 0.0, -0.025]);
/// assert_eq!(table.half_extents, [1.0, 1.0, 0.025]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Centre.
    pub center: [f32; 3],
    /// Half the box's size along x, y and z; non-negative.
    pub half_extents: [f32; 3],
}

impl Aabb {
    /// A box from its centre and half extents.
    ///
    /// # Example
    /// ```
    /// let b = armflow_core::spatial::Aabb::new([0.0; 3], [0.5, 0.5, 1.0]);
    /// assert_eq!(b.half_extents[2], 1.0);
    /// ```
    pub const fn new(center: [f32; 3], half_extents: [f32; 3]) -> Self {
        Self {
            center,
            half_extents,
        }
    }

    /// The box between two opposite corners, lowest first (a corner higher than the other
    /// along an axis gives a negative half extent, which a scene refuses).
    ///
    /// # Example
    /// ```
    /// let b = armflow_core::spatial::Aabb::from_corners([0.0; 3], [2.0, 4.0, 6.0]);
    /// assert_eq!((b.center, b.half_extents), ([1.0, 2.0, 3.0], [1.0, 2.0, 3.0]));
    /// ```
    pub fn from_corners(lo: [f32; 3], hi: [f32; 3]) -> Self {
        let mut center = [0.0; 3];
        let mut half_extents = [0.0; 3];
        for (((c, h), l), u) in center.iter_mut().zip(&mut half_extents).zip(lo).zip(hi) {
            *c = 0.5 * (l + u);
            *h = 0.5 * (u - l);
        }
        Self {
            center,
            half_extents,
        }
    }
}

/// An obstacle of a [`SpatialScene`](super::SpatialScene).
///
/// # Example
/// ```
/// use armflow_core::spatial::{Aabb, Obstacle, Sphere};
/// let scene = [
///     Obstacle::Sphere(Sphere::new([0.5, 0.0, 0.5], 0.1)),
///     Obstacle::Box(Aabb::from_corners([-1.0, -1.0, -0.1], [1.0, 1.0, 0.0])),
/// ];
/// // A capsule of radius 0.05 along the z axis, from 0.1 to 1.0 up: clear of both.
/// assert!(scene.iter().all(|o| !o.hits_capsule([0.0, 0.0, 0.1], [0.0, 0.0, 1.0], 0.05)));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Obstacle {
    /// A ball.
    Sphere(Sphere),
    /// An axis-aligned box.
    Box(Aabb),
}

impl Obstacle {
    /// Checks the numbers: a finite centre, and a positive finite radius or finite
    /// non-negative half extents; `index` names the obstacle in the error.
    ///
    /// # Errors
    /// [`SceneError::BadObstacle`] for a sphere, [`SceneError::BadBox`] for a box.
    ///
    /// # Example
    /// ```
    /// use armflow_core::{spatial::{Aabb, Obstacle}, SceneError};
    /// let bad = Obstacle::Box(Aabb::new([0.0; 3], [1.0, -1.0, 1.0]));
    /// assert_eq!(bad.validate(3), Err(SceneError::BadBox { index: 3 }));
    /// ```
    pub fn validate(&self, index: usize) -> Result<(), SceneError> {
        match self {
            Self::Sphere(s) => {
                if finite(s.center) && s.radius.is_finite() && s.radius > 0.0 {
                    return Ok(());
                }
                Err(SceneError::BadObstacle { index })
            }
            Self::Box(b) => {
                if finite(b.center) && b.half_extents.iter().all(|h| h.is_finite() && *h >= 0.0) {
                    return Ok(());
                }
                Err(SceneError::BadBox { index })
            }
        }
    }

    /// Whether the capsule of `radius` around the segment `a -> b` collides with the obstacle.
    ///
    /// A sphere is hit when the segment passes closer to its centre than the two radii summed;
    /// a box when the segment passes closer to it than `radius`, or reaches it. Distance equal
    /// to the threshold is free, except that a radius-0 link touching a box collides (the box
    /// is closed, see [`Aabb`]). Comparisons are on squares; a NaN distance counts as a hit.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Aabb, Obstacle, Sphere};
    /// let ball = Obstacle::Sphere(Sphere::new([0.0, 1.0, 0.0], 0.5));
    /// assert!(!ball.hits_capsule([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.5)); // touching
    /// assert!(ball.hits_capsule([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.51));
    /// let plate = Obstacle::Box(Aabb::new([0.0; 3], [1.0, 1.0, 0.0]));
    /// assert!(plate.hits_capsule([0.0, 0.0, 1.0], [0.0, 0.0, -1.0], 0.0)); // through it
    /// assert!(!plate.hits_capsule([0.0, 0.0, 1.0], [0.0, 0.0, 0.01], 0.0)); // above it
    /// ```
    #[inline]
    pub fn hits_capsule(&self, a: [f32; 3], b: [f32; 3], radius: f32) -> bool {
        match self {
            Self::Sphere(s) => {
                let reach = radius + s.radius;
                closer(segment_point_sq(a, b, s.center), reach * reach)
            }
            Self::Box(aabb) => box_hit(a, b, radius, aabb),
        }
    }

    /// The gap between the capsule of `radius` around `a -> b` and the obstacle's surface:
    /// negative when they overlap.
    ///
    /// For a sphere, the segment's distance to the centre minus both radii. For a box, the
    /// segment's distance to the box minus `radius`; once the segment reaches the box, minus
    /// how deep it goes in ([`segment_aabb_depth`]) and minus `radius`, so the figure keeps
    /// falling as the link goes deeper. It is negative exactly when
    /// [`hits_capsule`](Self::hits_capsule) reports a hit (up to rounding at the threshold),
    /// save for a radius-0 link that reaches a box without entering it: 0, and a hit.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Aabb, Obstacle};
    /// let unit = Obstacle::Box(Aabb::new([0.0; 3], [1.0; 3]));
    /// assert_eq!(unit.capsule_clearance([-3.0, 0.0, 2.0], [3.0, 0.0, 2.0], 0.25), 0.75);
    /// assert_eq!(unit.capsule_clearance([-3.0, 0.0, 0.5], [3.0, 0.0, 0.5], 0.25), -0.75);
    /// ```
    pub fn capsule_clearance(&self, a: [f32; 3], b: [f32; 3], radius: f32) -> f32 {
        match self {
            Self::Sphere(s) => libm::sqrtf(segment_point_sq(a, b, s.center)) - radius - s.radius,
            Self::Box(aabb) => {
                let d2 = segment_aabb_sq(a, b, aabb);
                if d2 > 0.0 {
                    libm::sqrtf(d2) - radius
                } else {
                    -segment_aabb_depth(a, b, aabb) - radius
                }
            }
        }
    }
}

/// [`Obstacle::hits_capsule`] for a box: first the gap between the box and the segment's
/// bounding box, a lower bound on their distance that settles most far-apart pairs without the
/// exact distance.
#[inline]
fn box_hit(a: [f32; 3], b: [f32; 3], radius: f32, aabb: &Aabb) -> bool {
    let (lo, hi) = bounds(a, b);
    let (box_lo, box_hi) = corners(aabb);
    let limit_sq = radius * radius;
    // Apart, and at least the radius apart (a zero-radius link only needs the first).
    let gap_sq = box_gap_sq(lo, hi, box_lo, box_hi);
    if gap_sq > 0.0 && gap_sq >= limit_sq {
        return false;
    }
    let d2 = segment_aabb_sq(a, b, aabb);
    d2 <= 0.0 || closer(d2, limit_sq)
}

/// Whether squared distance `d2` is under the squared threshold `limit_sq`; NaN is.
#[inline]
#[allow(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "a NaN distance must count as a contact, never as free"
)]
pub(crate) fn closer(d2: f32, limit_sq: f32) -> bool {
    !(d2 >= limit_sq)
}
