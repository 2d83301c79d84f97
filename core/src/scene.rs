//! Circular obstacles around an arm: the exact collision test and the signed clearance.

use crate::error::SceneError;
use crate::kinematics::{Arm, Point};
use heapless::Vec;

/// A circular obstacle in the workspace plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre of the circle.
    pub center: Point,
    /// Radius; positive.
    pub radius: f32,
}

impl Circle {
    /// A circle from its centre coordinates and radius.
    pub const fn new(x: f32, y: f32, radius: f32) -> Self {
        Self {
            center: Point::new(x, y),
            radius,
        }
    }
}

/// Squared distance from `c` to the segment from `a` to `b`.
///
/// # Example
/// ```
/// use armflow_core::{scene::segment_distance_sq, Point};
/// let d2 = segment_distance_sq(Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(1.0, 3.0));
/// assert_eq!(d2, 9.0);
/// ```
pub fn segment_distance_sq(a: Point, b: Point, c: Point) -> f32 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (ex, ey) = (c.x - a.x, c.y - a.y);
    let along = ex * dx + ey * dy;
    let len_sq = dx * dx + dy * dy;
    let (px, py) = if along <= 0.0 || len_sq <= 0.0 {
        (a.x, a.y)
    } else if along >= len_sq {
        (b.x, b.y)
    } else {
        let s = along / len_sq;
        (a.x + s * dx, a.y + s * dy)
    };
    let (fx, fy) = (c.x - px, c.y - py);
    fx * fx + fy * fy
}

/// An arm of `N` joints among at most `M` circular obstacles.
///
/// A configuration collides when any link, taken as a zero-width segment, passes strictly closer
/// to an obstacle's centre than its radius.
///
/// # Example
/// ```
/// use armflow_core::{Arm, Circle, Scene};
/// let scene: Scene<2, 4> = Scene::new(Arm::new([1.5, 1.0])?, &[Circle::new(2.0, 0.0, 0.3)])?;
/// assert!(!scene.is_free(&[0.0, 0.0])); // straight along +x, through the circle
/// assert!(scene.is_free(&[1.0, 0.0]));
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Scene<const N: usize, const M: usize> {
    arm: Arm<N>,
    obstacles: Vec<Circle, M>,
}

impl<const N: usize, const M: usize> Scene<N, M> {
    /// A scene from an arm and its obstacles; each obstacle needs a finite centre and a positive,
    /// finite radius, and there may be at most `M` of them.
    pub fn new(arm: Arm<N>, obstacles: &[Circle]) -> Result<Self, SceneError> {
        let mut list = Vec::new();
        for (index, o) in obstacles.iter().enumerate() {
            let ok = o.center.x.is_finite()
                && o.center.y.is_finite()
                && o.radius.is_finite()
                && o.radius > 0.0;
            if !ok {
                return Err(SceneError::BadObstacle { index });
            }
            list.push(*o)
                .map_err(|_| SceneError::TooManyObstacles { capacity: M })?;
        }
        Ok(Self {
            arm,
            obstacles: list,
        })
    }

    /// A scene from plain data: the link lengths (exactly `N`, base first) and the circles, as
    /// a scene file reader or a firmware image holds them.
    ///
    /// # Errors
    /// [`SceneError::JointCount`] for another number of links; otherwise those of
    /// [`Arm::new`] and [`Scene::new`].
    ///
    /// # Example
    /// ```
    /// use armflow_core::{Circle, Scene, SceneError};
    /// let scene: Scene<2, 4> = Scene::from_links(&[1.5, 1.0], &[Circle::new(2.0, 0.0, 0.3)])?;
    /// assert!(!scene.is_free(&[0.0, 0.0]));
    /// let err = Scene::<3, 4>::from_links(&[1.5, 1.0], &[]).unwrap_err();
    /// assert_eq!(err, SceneError::JointCount { found: 2, expected: 3 });
    /// # Ok::<(), SceneError>(())
    /// ```
    pub fn from_links(links: &[f32], obstacles: &[Circle]) -> Result<Self, SceneError> {
        let links: [f32; N] = links.try_into().map_err(|_| SceneError::JointCount {
            found: links.len(),
            expected: N,
        })?;
        Self::new(Arm::new(links)?, obstacles)
    }
}

impl<const M: usize> Scene<2, M> {
    /// The two-link scene of `scenes/seed.toml`, the one `weights/two-link.postcard` is trained
    /// on: links 1.5 and 1.0 among three circles, about two thirds of the joint angles free.
    ///
    /// # Errors
    /// [`SceneError::TooManyObstacles`] when `M` is less than 3.
    ///
    /// # Example
    /// ```
    /// use armflow_core::{Circle, Scene};
    /// let scene: Scene<2, 4> = Scene::two_link()?;
    /// assert_eq!(scene.arm().links(), &[1.5, 1.0]);
    /// let circles = [
    ///     Circle::new(-0.8, 1.6, 0.45),
    ///     Circle::new(1.5, 1.0, 0.5),
    ///     Circle::new(0.6, -1.4, 0.4),
    /// ];
    /// assert_eq!(scene.obstacles(), circles);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn two_link() -> Result<Self, SceneError> {
        Self::new(
            Arm::new([1.5, 1.0])?,
            &[
                Circle::new(-0.8, 1.6, 0.45),
                Circle::new(1.5, 1.0, 0.5),
                Circle::new(0.6, -1.4, 0.4),
            ],
        )
    }
}

impl<const N: usize, const M: usize> Scene<N, M> {
    /// The arm.
    pub const fn arm(&self) -> &Arm<N> {
        &self.arm
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Circle] {
        &self.obstacles
    }

    /// Whether configuration `q` is collision-free: the exact test, on squared distances.
    pub fn is_free(&self, q: &[f32; N]) -> bool {
        let joints = self.arm.forward(q);
        let mut a = Point::ORIGIN;
        for b in joints {
            for o in &self.obstacles {
                if segment_distance_sq(a, b, o.center) < o.radius * o.radius {
                    return false;
                }
            }
            a = b;
        }
        true
    }

    /// Signed clearance of `q`: the smallest link-to-centre distance minus that obstacle's radius
    /// (negative inside an obstacle); `f32::INFINITY` when there are no obstacles.
    pub fn clearance(&self, q: &[f32; N]) -> f32 {
        let joints = self.arm.forward(q);
        let mut a = Point::ORIGIN;
        let mut best = f32::INFINITY;
        for b in joints {
            for o in &self.obstacles {
                let d = libm::sqrtf(segment_distance_sq(a, b, o.center)) - o.radius;
                if d < best {
                    best = d;
                }
            }
            a = b;
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::FRAC_PI_2;

    #[test]
    fn segment_distance_cases() {
        let o = Point::ORIGIN;
        let b = Point::new(2.0, 0.0);
        assert_eq!(segment_distance_sq(o, b, Point::new(-1.0, 0.0)), 1.0);
        assert_eq!(segment_distance_sq(o, b, Point::new(3.0, 1.0)), 2.0);
        assert_eq!(segment_distance_sq(o, b, Point::new(1.0, -0.5)), 0.25);
        assert_eq!(segment_distance_sq(o, o, Point::new(3.0, 4.0)), 25.0);
    }

    #[test]
    fn hand_worked_collisions() {
        let s: Scene<2, 8> = Scene::two_link().unwrap();
        // Straight up: link 1 ends at (0, 1.5), link 2 at (0, 2.5). Obstacle 0 at (-0.8, 1.6),
        // r 0.45: distance 0.8 from the vertical line, free. Obstacle 1 at (1.5, 1.0): 1.5 away.
        assert!(s.is_free(&[FRAC_PI_2, 0.0]));
        assert!((s.clearance(&[FRAC_PI_2, 0.0]) - 0.35).abs() < 1e-6);
        // Along +x then up: the elbow at (1.5, 0), tip at (1.5, 1.0) = obstacle 1's centre.
        assert!(!s.is_free(&[0.0, FRAC_PI_2]));
        assert!((s.clearance(&[0.0, FRAC_PI_2]) + 0.5).abs() < 1e-6);
        // Touching exactly is free: a circle of radius 1 tangent to the first link.
        let t: Scene<2, 1> =
            Scene::new(Arm::new([2.0, 1.0]).unwrap(), &[Circle::new(1.0, 1.0, 1.0)]).unwrap();
        assert!(t.is_free(&[0.0, -FRAC_PI_2]));
        assert_eq!(t.clearance(&[0.0, -FRAC_PI_2]), 0.0);
    }

    #[test]
    fn validates_obstacles() {
        let arm = Arm::new([1.0, 1.0]).unwrap();
        assert_eq!(
            Scene::<2, 1>::new(
                arm,
                &[Circle::new(0.0, 0.0, 1.0), Circle::new(1.0, 1.0, 1.0)]
            ),
            Err(SceneError::TooManyObstacles { capacity: 1 })
        );
        assert_eq!(
            Scene::<2, 4>::new(arm, &[Circle::new(0.0, f32::NAN, 1.0)]),
            Err(SceneError::BadObstacle { index: 0 })
        );
        assert_eq!(
            Scene::<2, 4>::new(
                arm,
                &[Circle::new(0.0, 0.0, 1.0), Circle::new(0.0, 0.0, -1.0)]
            ),
            Err(SceneError::BadObstacle { index: 1 })
        );
        let empty = Scene::<2, 4>::new(arm, &[]).unwrap();
        assert!(empty.is_free(&[0.3, 0.3]));
        assert_eq!(empty.clearance(&[0.3, 0.3]), f32::INFINITY);
    }
}
