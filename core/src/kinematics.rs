//! Planar serial arms: link lengths and forward kinematics.

use crate::error::SceneError;

/// A point in the arm's workspace plane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Point {
    /// Horizontal coordinate.
    pub x: f32,
    /// Vertical coordinate.
    pub y: f32,
}

impl Point {
    /// The origin, where the arm's base sits.
    pub const ORIGIN: Self = Self { x: 0.0, y: 0.0 };

    /// A point from its coordinates.
    pub const fn new(x: f32, y: f32) -> Self {
        Self { x, y }
    }
}

/// A planar serial arm of `N` revolute joints with its base at the origin.
///
/// Joint `i` turns link `i` relative to link `i - 1` (joint 0 relative to the x axis), so link
/// `i` points along the sum of the first `i + 1` joint angles.
///
/// # Example
/// ```
/// use armflow_core::Arm;
/// let arm = Arm::new([1.5, 1.0])?;
/// let joints = arm.forward(&[0.0, core::f32::consts::FRAC_PI_2]);
/// assert!((joints[1].x - 1.5).abs() < 1e-6 && (joints[1].y - 1.0).abs() < 1e-6);
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arm<const N: usize> {
    links: [f32; N],
}

impl<const N: usize> Arm<N> {
    /// An arm from its link lengths, base first; each must be positive and finite.
    pub fn new(links: [f32; N]) -> Result<Self, SceneError> {
        for (index, &l) in links.iter().enumerate() {
            if !(l.is_finite() && l > 0.0) {
                return Err(SceneError::BadLink { index });
            }
        }
        Ok(Self { links })
    }

    /// The link lengths, base first.
    pub const fn links(&self) -> &[f32; N] {
        &self.links
    }

    /// Distance from the base to the farthest point the tip can reach.
    pub fn reach(&self) -> f32 {
        self.links.iter().sum()
    }

    /// Forward kinematics: the end point of every link (elbows, then the tip last).
    ///
    /// The base, at the origin, is not included.
    pub fn forward(&self, q: &[f32; N]) -> [Point; N] {
        let mut out = [Point::ORIGIN; N];
        let mut p = Point::ORIGIN;
        let mut phi = 0.0f32;
        for i in 0..N {
            phi += q[i];
            p = Point::new(
                p.x + self.links[i] * libm::cosf(phi),
                p.y + self.links[i] * libm::sinf(phi),
            );
            out[i] = p;
        }
        out
    }

    /// Where the tip is for configuration `q`.
    pub fn tip(&self, q: &[f32; N]) -> Point {
        self.forward(q)[N - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f32::consts::{FRAC_PI_2, PI};

    #[test]
    fn hand_worked_poses() {
        let arm = Arm::new([1.5, 1.0]).unwrap();
        let j = arm.forward(&[0.0, 0.0]);
        assert_eq!(j[0], Point::new(1.5, 0.0));
        assert_eq!(j[1], Point::new(2.5, 0.0));
        let j = arm.forward(&[FRAC_PI_2, -FRAC_PI_2]);
        assert!((j[0].x).abs() < 1e-6 && (j[0].y - 1.5).abs() < 1e-6);
        assert!((j[1].x - 1.0).abs() < 1e-6 && (j[1].y - 1.5).abs() < 1e-6);
        // Folded back on itself: the tip sits 0.5 from the base along +x.
        let j = arm.forward(&[0.0, PI]);
        assert!((j[1].x - 0.5).abs() < 1e-6 && j[1].y.abs() < 1e-6);
        let arm3 = Arm::new([1.0, 1.0, 1.0]).unwrap();
        let t = arm3.tip(&[FRAC_PI_2, FRAC_PI_2, FRAC_PI_2]);
        assert!((t.x + 1.0).abs() < 1e-6 && (t.y - 0.0).abs() < 1e-6);
        assert_eq!(arm3.reach(), 3.0);
    }

    #[test]
    fn rejects_bad_links() {
        assert_eq!(Arm::new([1.0, 0.0]), Err(SceneError::BadLink { index: 1 }));
        assert_eq!(
            Arm::new([f32::NAN, 1.0]),
            Err(SceneError::BadLink { index: 0 })
        );
        assert_eq!(
            Arm::new([1.0, f32::INFINITY, 1.0]),
            Err(SceneError::BadLink { index: 1 })
        );
    }
}
