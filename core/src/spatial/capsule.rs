//! Capsules: a link's collision body as segments with radii, in the link's frame, and where
//! they are in the world at a configuration.

use super::vec3::V3;

/// The most capsules a spatial scene holds: two per link on average.
///
/// # Example
/// ```
/// use armflow_core::spatial::{MAX_CAPSULES, MAX_LINKS};
/// assert_eq!(MAX_CAPSULES, 2 * MAX_LINKS);
/// ```
pub const MAX_CAPSULES: usize = 2 * super::chain::MAX_LINKS;

/// One capsule of a URDF chain's link: the points within `radius` of the segment `a -> b`, both
/// given in the link's frame (body `link`: 0 is the base link, `j + 1` the link joint `j`
/// turns).
///
/// A sphere is a capsule with `a == b`. A Denavit-Hartenberg link has exactly one capsule, the
/// segment between its two frame origins, given by its radius alone.
///
/// # Example
/// ```
/// use armflow_core::spatial::Capsule;
/// let c = Capsule { link: 2, a: [0.0; 3], b: [0.0, 0.0, 0.3], radius: 0.06 };
/// assert!((c.volume() - (core::f32::consts::PI * 0.0036 * 0.3 + 4.0 / 3.0 * core::f32::consts::PI * 0.000216)).abs() < 1e-7);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Capsule {
    /// The link it belongs to.
    pub link: u8,
    /// One end of the segment, in the link's frame.
    pub a: [f32; 3],
    /// The other end.
    pub b: [f32; 3],
    /// The radius; finite and not negative.
    pub radius: f32,
}

impl Capsule {
    /// The capsule's volume: a cylinder and a ball.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::Capsule;
    /// let ball = Capsule { link: 0, a: [0.0; 3], b: [0.0; 3], radius: 1.0 };
    /// assert!((ball.volume() - 4.0 / 3.0 * core::f32::consts::PI).abs() < 1e-6);
    /// ```
    pub fn volume(&self) -> f32 {
        use core::f32::consts::PI;
        let length = libm::sqrtf(super::vec3::dist_sq(self.a, self.b));
        let r = self.radius;
        PI * r * r * length + 4.0 / 3.0 * PI * r * r * r
    }

    /// Whether the numbers are usable: finite ends, a finite radius of zero or more.
    pub(crate) fn is_valid(&self) -> bool {
        super::vec3::finite(self.a)
            && super::vec3::finite(self.b)
            && self.radius.is_finite()
            && self.radius >= 0.0
    }
}

/// A capsule at a configuration: its segment in the world frame.
///
/// # Example
/// ```
/// use armflow_core::spatial::{Chain, Convention, DhJoint, SpatialScene};
/// let chain = Chain::new(Convention::Dh, [DhJoint { a: 1.0, ..DhJoint::default() }; 2], [0.0; 3], None)?;
/// let scene = SpatialScene::<2, 0>::new(chain, [0.1, 0.05], None, [None; 2], &[], &[])?;
/// let world = scene.world_capsules(&[0.0, 0.0]);
/// let last = world.as_slice()[1];
/// assert_eq!((last.link, last.a, last.b, last.radius), (1, [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], 0.05));
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WorldCapsule {
    /// The link it belongs to.
    pub link: usize,
    /// One end, in the world.
    pub a: [f32; 3],
    /// The other end, in the world.
    pub b: [f32; 3],
    /// The radius.
    pub radius: f32,
}

/// Every capsule of a scene at one configuration, link by link, at most [`MAX_CAPSULES`].
///
/// # Example
/// ```
/// use armflow_core::spatial::{Chain, Convention, DhJoint, SpatialScene};
/// let chain = Chain::new(Convention::Dh, [DhJoint::default(); 3], [0.0; 3], Some([0.0; 3]))?;
/// let scene = SpatialScene::<3, 0>::new(chain, [0.1; 3], None, [None; 3], &[], &[])?;
/// let world = scene.world_capsules(&[0.0; 3]);
/// assert_eq!((world.len(), world.is_empty()), (4, false));
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldCapsules {
    items: [WorldCapsule; MAX_CAPSULES],
    len: usize,
}

impl WorldCapsules {
    pub(crate) const EMPTY: Self = Self {
        items: [WorldCapsule {
            link: 0,
            a: [0.0; 3],
            b: [0.0; 3],
            radius: 0.0,
        }; MAX_CAPSULES],
        len: 0,
    };

    /// The capsules, link by link.
    pub fn as_slice(&self) -> &[WorldCapsule] {
        self.items.get(..self.len).unwrap_or(&[])
    }

    /// How many capsules there are.
    pub const fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none.
    pub const fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Appends a capsule (ignored past [`MAX_CAPSULES`], which a scene never holds).
    #[inline]
    pub(crate) fn push(&mut self, link: usize, a: V3, b: V3, radius: f32) {
        if let Some(slot) = self.items.get_mut(self.len) {
            *slot = WorldCapsule { link, a, b, radius };
            self.len += 1;
        }
    }
}
