//! A spatial arm among obstacles: capsule links, joint limits, self-collision pairs; the
//! scene's parts and how it is built. The test itself is in [`contact`](super::contact).

use super::capsule::{Capsule, MAX_CAPSULES};
use super::chain::{Chain, Convention, DhJoint, MAX_LINKS};
use super::obstacle::{Obstacle, Sphere};
use crate::error::SceneError;
use crate::limits::Limits;
use crate::scene::Scene;
use heapless::Vec;

/// The most link pairs a scene can check for self-collision.
const MAX_PAIRS: usize = MAX_LINKS * (MAX_LINKS - 1) / 2;

// The skip rows are `u16` bit sets and pair indices are stored as `u8`.
const _: () = assert!(MAX_LINKS <= 16);

/// A pair of links checked for self-collision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Pair {
    pub(crate) a: u8,
    pub(crate) b: u8,
}

/// A spatial arm of `N` revolute joints among at most `M` obstacles.
///
/// Its links are capsules. For a Denavit-Hartenberg chain, with frame origins `o_0` (the base)
/// to `o_N` (see [`Chain::points`]), link `i` (0-based) is the capsule of radius `r_i` around
/// the segment `o_i -> o_{i+1}`; with a tool there is one more, link `N`, from `o_N` to the
/// tool point. For a URDF chain link 0 is the base link and link `j + 1` the link joint `j`
/// turns, each with any number of [`Capsule`]s in its own frame (the tool point has none). A
/// configuration collides when
/// - a limited joint is outside `[lo, hi]` (at exactly `lo` or `hi` is free; the raw angle is
///   compared, no wrapping), or any joint angle is NaN or infinite ([`Limits::admits`]);
/// - a capsule comes closer than its radius to a box, or reaches it (see [`Aabb`](super::Aabb));
/// - a capsule comes closer than the two radii summed to a sphere;
/// - a capsule of link `i` and one of link `j >= i + 2`, a pair not skipped, come closer than
///   their radii summed.
///
/// Distance equal to the threshold is free; squared distances are compared with squared
/// thresholds, as in the planar [`Scene`]. Adjacent links share a joint and are never checked
/// against each other. Zero-radius links never collide with each other.
///
/// # Example
/// ```
/// use armflow_core::spatial::{Chain, Contact, Convention, DhJoint, Obstacle, SpatialScene, Sphere};
/// let link = DhJoint { a: 1.0, ..DhJoint::default() };
/// let chain = Chain::new(Convention::Dh, [link; 2], [0.0; 3], None)?;
/// let ball = Obstacle::Sphere(Sphere::new([2.0, 0.0, 0.0], 0.2));
/// let scene: SpatialScene<2, 4> =
///     SpatialScene::new(chain, [0.1, 0.1], None, [None, Some([-2.0, 2.0])], &[ball], &[])?;
/// assert_eq!(scene.first_contact(&[0.0, 0.0]), Some(Contact::Obstacle { link: 1, obstacle: 0 }));
/// assert!(scene.is_free(&[1.0, 0.0]));
/// assert!(!scene.is_free(&[1.0, 2.5])); // past joint 1's limit
/// // Link 1 passes sin(1) from the ball's centre; the radii sum to 0.3.
/// assert!((scene.clearance(&[0.0, 1.0]) - (1.0f32.sin() - 0.3)).abs() < 1e-6);
/// # Ok::<(), armflow_core::SceneError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialScene<const N: usize, const M: usize> {
    pub(crate) chain: Chain<N>,
    /// The capsules, link by link. A DH link's one capsule has only its radius and link: its
    /// ends are the link's frame origins.
    pub(crate) capsules: Vec<Capsule, MAX_CAPSULES>,
    /// Link `l`'s capsules are `capsules[spans[l][0]..spans[l][1]]`.
    pub(crate) spans: [[u8; 2]; MAX_LINKS],
    pub(crate) limits: Limits,
    pub(crate) obstacles: Vec<Obstacle, M>,
    /// Bit `b` of row `a` is set when the pair `(a, b)` is not checked (symmetric; adjacent
    /// pairs and the diagonal are always set).
    pub(crate) skip: [u16; MAX_LINKS],
    /// The pairs that are checked, `a < b`, in order.
    pub(crate) pairs: Vec<Pair, MAX_PAIRS>,
}

impl<const N: usize, const M: usize> SpatialScene<N, M> {
    /// A scene of a Denavit-Hartenberg chain from the link radii, the limits, the obstacles and
    /// the link pairs left out of the self-collision test.
    ///
    /// `radii[i]` is link `i`'s capsule radius; `tool_radius` is the tool link's, used only when
    /// the chain has a tool (`None`: the last joint link's radius). `limits[j]` is
    /// `Some([lo, hi])` for a limited joint and `None` for a periodic one. `skip` lists link
    /// pairs, in either order, not to check for self-collision.
    ///
    /// # Errors
    /// - [`SceneError::BadRadius`]: a radius negative or not finite (link `N` is the tool's);
    /// - [`SceneError::BadLimits`]: limits [`Limits::new`] refuses (not finite, not `lo < hi`,
    ///   or outside `[-4 pi, 4 pi]`);
    /// - [`SceneError::BadObstacle`] / [`SceneError::BadBox`]: see [`Obstacle::validate`];
    /// - [`SceneError::TooManyObstacles`]: more than `M` obstacles;
    /// - [`SceneError::BadSkip`]: a skip pair naming a link past [`links`](Self::links);
    /// - [`SceneError::WrongConvention`]: a URDF chain (it takes
    ///   [`with_capsules`](Self::with_capsules)).
    ///
    /// # Example
    /// ```
    /// use armflow_core::{spatial::{Chain, Convention, DhJoint, SpatialScene}, SceneError};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default(); 2], [0.0; 3], None)?;
    /// let bad = SpatialScene::<2, 0>::new(chain, [0.1, 0.1], None, [None, Some([1.0, -1.0])], &[], &[]);
    /// assert_eq!(bad, Err(SceneError::BadLimits { joint: 1 }));
    /// # Ok::<(), SceneError>(())
    /// ```
    pub fn new(
        chain: Chain<N>,
        radii: [f32; N],
        tool_radius: Option<f32>,
        limits: [Option<[f32; 2]>; N],
        obstacles: &[Obstacle],
        skip: &[[usize; 2]],
    ) -> Result<Self, SceneError> {
        if !chain.convention().is_dh() {
            return Err(SceneError::WrongConvention);
        }
        let good = |r: f32| r.is_finite() && r >= 0.0;
        if let Some(link) = radii.iter().position(|&r| !good(r)) {
            return Err(SceneError::BadRadius { link });
        }
        if tool_radius.is_some_and(|r| !good(r)) {
            return Err(SceneError::BadRadius { link: N });
        }
        let mut capsules = Vec::new();
        let tool = chain
            .tool()
            .map(|_| tool_radius.unwrap_or_else(|| radii.last().copied().unwrap_or(0.0)));
        for (link, &radius) in radii.iter().chain(&tool).enumerate() {
            // At most MAX_LINKS links, fewer than MAX_CAPSULES.
            let _ = capsules.push(Capsule {
                link: link as u8,
                radius,
                ..Capsule::default()
            });
        }
        Self::assemble(chain, capsules, &limits, obstacles, skip)
    }

    /// A scene of a URDF chain from its links' capsules (in any order; each names its link, 0
    /// to `N`), the limits, the obstacles and the link pairs left out of the self-collision
    /// test.
    ///
    /// # Errors
    /// As [`new`](Self::new); [`SceneError::BadCapsule`] for a capsule with a non-finite end, a
    /// negative or non-finite radius, a link past `N`, or one more than [`MAX_CAPSULES`];
    /// [`SceneError::WrongConvention`] for a DH chain.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Capsule, Chain, Contact, Obstacle, Origin, SpatialScene, Sphere, UrdfJoint};
    /// // Two joints about z, 0.5 apart along x; each moving link a capsule 0.5 along its x.
    /// let joints = [UrdfJoint::z(Origin::IDENTITY), UrdfJoint::z(Origin::translation([0.5, 0.0, 0.0]))];
    /// let chain = Chain::urdf(joints, Origin::IDENTITY, [0.0; 3], None)?;
    /// let capsules = [1, 2].map(|link| Capsule { link, a: [0.0; 3], b: [0.5, 0.0, 0.0], radius: 0.05 });
    /// let ball = Obstacle::Sphere(Sphere::new([1.0, 0.0, 0.0], 0.1));
    /// let scene = SpatialScene::<2, 1>::with_capsules(chain, &capsules, [None; 2], &[ball], &[])?;
    /// assert_eq!(scene.links(), 3); // the base link, then one per joint
    /// assert_eq!(scene.first_contact(&[0.0, 0.0]), Some(Contact::Obstacle { link: 2, obstacle: 0 }));
    /// assert!(scene.is_free(&[0.0, 1.0]));
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn with_capsules(
        chain: Chain<N>,
        capsules: &[Capsule],
        limits: [Option<[f32; 2]>; N],
        obstacles: &[Obstacle],
        skip: &[[usize; 2]],
    ) -> Result<Self, SceneError> {
        if chain.convention() != Convention::Urdf {
            return Err(SceneError::WrongConvention);
        }
        let mut sorted = Vec::new();
        for (index, c) in capsules.iter().enumerate() {
            if !c.is_valid() || usize::from(c.link) > N {
                return Err(SceneError::BadCapsule { index });
            }
            sorted
                .push(*c)
                .map_err(|_| SceneError::BadCapsule { index })?;
        }
        // A stable sort by link (insertion: at most MAX_CAPSULES items, no allocation).
        for i in 1..sorted.len() {
            let mut j = i;
            while j > 0 && sorted.get(j - 1).map(|c| c.link) > sorted.get(j).map(|c| c.link) {
                sorted.swap(j - 1, j);
                j -= 1;
            }
        }
        Self::assemble(chain, sorted, &limits, obstacles, skip)
    }

    /// The scene from checked capsules (sorted by link): limits, obstacles, skip rows, pairs.
    fn assemble(
        chain: Chain<N>,
        capsules: Vec<Capsule, MAX_CAPSULES>,
        limits: &[Option<[f32; 2]>; N],
        obstacles: &[Obstacle],
        skip: &[[usize; 2]],
    ) -> Result<Self, SceneError> {
        let limits = Limits::new(limits).map_err(|e| match e {
            crate::ArchError::BadLimits { joint, .. } => SceneError::BadLimits { joint },
            _ => SceneError::BadLimits { joint: 0 },
        })?;
        let mut list = Vec::new();
        for (index, o) in obstacles.iter().enumerate() {
            o.validate(index)?;
            list.push(*o)
                .map_err(|_| SceneError::TooManyObstacles { capacity: M })?;
        }
        let links = links_of(&chain);
        let mut skip_rows = adjacent_rows();
        for (index, &[a, b]) in skip.iter().enumerate() {
            if a >= links || b >= links {
                return Err(SceneError::BadSkip { index });
            }
            set_pair(&mut skip_rows, a, b);
        }
        let mut pairs = Vec::new();
        for a in 0..links {
            for b in a + 2..links {
                if skip_rows.get(a).is_some_and(|row| row & (1 << b) == 0) {
                    // At most MAX_PAIRS pairs exist, so the push cannot fail.
                    let _ = pairs.push(Pair {
                        a: a as u8,
                        b: b as u8,
                    });
                }
            }
        }
        let mut spans = [[0u8; 2]; MAX_LINKS];
        for (link, span) in spans.iter_mut().enumerate() {
            let first = capsules.iter().position(|c| usize::from(c.link) >= link);
            let start = first.unwrap_or(capsules.len());
            let count = capsules
                .iter()
                .skip(start)
                .take_while(|c| usize::from(c.link) == link)
                .count();
            *span = [start as u8, (start + count) as u8];
        }
        Ok(Self {
            chain,
            capsules,
            spans,
            limits,
            obstacles: list,
            skip: skip_rows,
            pairs,
        })
    }

    /// The planar scene in the plane z = 0: standard DH rows with `a` = the link length and
    /// `alpha = d = offset = 0`, zero radii, each circle a sphere centred at z = 0, no limits,
    /// no tool, and every link pair skipped (zero-width planar links never collide with each
    /// other in the planar model).
    ///
    /// Then `is_free` gives the planar [`Scene::is_free`]'s answer on every finite
    /// configuration except within rounding (about 1e-6) of an obstacle's radius, where the two
    /// kinematics may round differently. A configuration with a NaN or infinite angle is not
    /// free here (a [`Contact::Limit`](super::Contact::Limit)).
    ///
    /// # Example
    /// ```
    /// use armflow_core::{spatial::SpatialScene, Arm, Circle, Scene};
    /// let planar: Scene<2, 4> = Scene::new(Arm::new([1.5, 1.0])?, &[Circle::new(2.0, 0.0, 0.3)])?;
    /// let spatial = SpatialScene::from_planar(&planar);
    /// for q in [[0.0, 0.0], [1.0, 0.0], [0.1, -0.3]] {
    ///     assert_eq!(spatial.is_free(&q), planar.is_free(&q));
    /// }
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn from_planar(scene: &Scene<N, M>) -> Self {
        let mut joints = [DhJoint::default(); N];
        for (joint, &a) in joints.iter_mut().zip(scene.arm().links()) {
            joint.a = a;
        }
        let mut obstacles = Vec::new();
        for c in scene.obstacles() {
            let sphere = Sphere::new([c.center.x, c.center.y, 0.0], c.radius);
            // A planar scene holds at most M circles, so this never stops early.
            if obstacles.push(Obstacle::Sphere(sphere)).is_err() {
                break;
            }
        }
        let mut capsules = Vec::new();
        let mut spans = [[0u8; 2]; MAX_LINKS];
        for (link, span) in spans.iter_mut().enumerate().take(N) {
            let _ = capsules.push(Capsule {
                link: link as u8,
                ..Capsule::default()
            });
            *span = [link as u8, link as u8 + 1];
        }
        for span in spans.iter_mut().skip(N) {
            *span = [N as u8; 2];
        }
        Self {
            chain: Chain::build(Convention::Dh, joints, [0.0; 3], None),
            capsules,
            spans,
            limits: Limits::NONE,
            obstacles,
            skip: [u16::MAX; MAX_LINKS],
            pairs: Vec::new(),
        }
    }

    /// The chain.
    ///
    /// # Example
    /// ```
    /// # use armflow_core::{spatial::SpatialScene, Arm, Scene};
    /// let planar: Scene<2, 1> = Scene::new(Arm::new([1.5, 1.0])?, &[])?;
    /// let rows = SpatialScene::from_planar(&planar).chain().dh_joints().copied();
    /// assert_eq!(rows.map(|r| r[1].a), Some(1.0));
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn chain(&self) -> &Chain<N> {
        &self.chain
    }

    /// How many links there are: `N`, or `N + 1` with a tool, for a DH chain; `N + 1` (the
    /// base link, then one per joint) for a URDF chain.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint, SpatialScene};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default(); 2], [0.0; 3], Some([0.1, 0.0, 0.0]))?;
    /// let scene = SpatialScene::<2, 0>::new(chain, [0.0; 2], None, [None; 2], &[], &[])?;
    /// assert_eq!(scene.links(), 3);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn links(&self) -> usize {
        links_of(&self.chain)
    }

    /// The capsule radius of `link` (link `N` of a DH chain is the tool link); the largest of
    /// its capsules' for a URDF link; 0 past the last link or for a link without capsules.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint, SpatialScene};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default(); 2], [0.0; 3], Some([0.1, 0.0, 0.0]))?;
    /// let scene = SpatialScene::<2, 0>::new(chain, [0.3, 0.2], None, [None; 2], &[], &[])?;
    /// assert_eq!((scene.radius(0), scene.radius(2), scene.radius(3)), (0.3, 0.2, 0.0));
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn radius(&self, link: usize) -> f32 {
        self.link_capsules(link)
            .iter()
            .fold(0.0, |r, c| r.max(c.radius))
    }

    /// The capsules of `link`, in its own frame (for a DH link: the radius alone, its ends
    /// zero, as the segment is the link's frame origins); empty past the last link.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint, SpatialScene};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default(); 2], [0.0; 3], None)?;
    /// let scene = SpatialScene::<2, 0>::new(chain, [0.3, 0.2], None, [None; 2], &[], &[])?;
    /// assert_eq!(scene.link_capsules(1)[0].radius, 0.2);
    /// assert!(scene.link_capsules(2).is_empty());
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn link_capsules(&self, link: usize) -> &[Capsule] {
        let [a, b] = self.spans.get(link).copied().unwrap_or([0, 0]);
        self.capsules
            .get(usize::from(a)..usize::from(b))
            .unwrap_or(&[])
    }

    /// Every capsule, link by link (see [`link_capsules`](Self::link_capsules)).
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint, SpatialScene};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default(); 2], [0.0; 3], None)?;
    /// let scene = SpatialScene::<2, 0>::new(chain, [0.3, 0.2], None, [None; 2], &[], &[])?;
    /// assert_eq!(scene.capsules().len(), 2);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn capsules(&self) -> &[Capsule] {
        &self.capsules
    }

    /// The joint limits, the one owner of the rule a configuration is checked against
    /// ([`Limits::admits`]) and drawn within ([`Limits::uniform`]).
    ///
    /// # Example
    /// ```
    /// # use armflow_core::{spatial::SpatialScene, Arm, Limits, Scene};
    /// let planar: Scene<2, 1> = Scene::new(Arm::new([1.5, 1.0])?, &[])?;
    /// assert_eq!(SpatialScene::from_planar(&planar).limits(), Limits::NONE);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn limits(&self) -> Limits {
        self.limits
    }

    /// The obstacles.
    ///
    /// # Example
    /// ```
    /// # use armflow_core::{spatial::SpatialScene, Arm, Circle, Scene};
    /// let planar: Scene<2, 1> = Scene::new(Arm::new([1.5, 1.0])?, &[Circle::new(1.0, 1.0, 0.5)])?;
    /// assert_eq!(SpatialScene::from_planar(&planar).obstacles().len(), 1);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Whether the link pair `(a, b)` is left out of the self-collision test: a skipped pair,
    /// an adjacent one (or `a == b`), or an index past the last link.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint, SpatialScene};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default(); 4], [0.0; 3], None)?;
    /// let scene = SpatialScene::<4, 0>::new(chain, [0.1; 4], None, [None; 4], &[], &[[3, 1]])?;
    /// assert!(scene.is_skipped(1, 3) && scene.is_skipped(2, 1) && scene.is_skipped(0, 9));
    /// assert!(!scene.is_skipped(0, 2) && !scene.is_skipped(3, 0));
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn is_skipped(&self, a: usize, b: usize) -> bool {
        if a >= self.links() || b >= self.links() {
            return true;
        }
        self.skip.get(a).is_none_or(|row| row & (1 << b) != 0)
    }
}

/// The links of a chain's scene: a DH chain's joints (and the tool link), a URDF chain's base
/// link and joints.
fn links_of<const N: usize>(chain: &Chain<N>) -> usize {
    if chain.convention().is_dh() {
        N + usize::from(chain.tool().is_some())
    } else {
        N + 1
    }
}

/// Skip rows with the diagonal and the adjacent pairs set.
fn adjacent_rows() -> [u16; MAX_LINKS] {
    let mut rows = [0u16; MAX_LINKS];
    for (a, row) in rows.iter_mut().enumerate() {
        *row = (0b111u16 << a) >> 1;
    }
    rows
}

/// Marks the pair `(a, b)` skipped, both ways.
fn set_pair(rows: &mut [u16; MAX_LINKS], a: usize, b: usize) {
    for (r, c) in [(a, b), (b, a)] {
        if let (Some(row), true) = (rows.get_mut(r), c < MAX_LINKS) {
            *row |= 1 << c;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adjacency_rows() {
        let rows = adjacent_rows();
        assert_eq!(rows[0], 0b11);
        assert_eq!(rows[1], 0b111);
        assert_eq!(rows[4], 0b111 << 3);
        let mut rows = rows;
        set_pair(&mut rows, 5, 1);
        assert!(rows[1] & (1 << 5) != 0 && rows[5] & (1 << 1) != 0);
    }

    #[test]
    fn pair_capacity_is_enough() {
        // Pairs (a, b) with b >= a + 2 among MAX_LINKS links.
        let n = MAX_LINKS;
        assert!((n - 1) * (n - 2) / 2 <= MAX_PAIRS);
    }
}
