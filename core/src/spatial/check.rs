//! A spatial arm among obstacles: capsule links, joint limits, self-collision, the exact
//! collision test and the signed clearance.

use super::chain::{Chain, Convention, DhJoint, MAX_LINKS, Points};
use super::distance::{bounds, box_gap_sq, segment_segment_sq};
use super::obstacle::{Obstacle, Sphere, closer};
use crate::angle::TAU;
use crate::error::SceneError;
use crate::scene::Scene;
use core::f32::consts::PI;
use core::ops::ControlFlow;
use heapless::Vec;
use rand_core::Rng;

/// The most link pairs a scene can check for self-collision.
const MAX_PAIRS: usize = MAX_LINKS * (MAX_LINKS - 1) / 2;

// The skip rows are `u16` bit sets and pair indices are stored as `u8`.
const _: () = assert!(MAX_LINKS <= 16);

/// One reason a configuration is not free, as [`SpatialScene::first_contact`] and
/// [`SpatialScene::for_each_contact`] report it.
///
/// # Example
/// ```
/// use armflow_core::spatial::Contact;
/// let c = Contact::Obstacle { link: 2, obstacle: 0 };
/// assert!(matches!(c, Contact::Obstacle { link: 2, .. }));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contact {
    /// A limited joint is outside its limits, or a joint angle is not finite.
    Limit {
        /// The joint (0 is the one at the base).
        joint: usize,
    },
    /// A link collides with an obstacle.
    Obstacle {
        /// The link (0-based; link `N` is the tool link).
        link: usize,
        /// The obstacle's index in [`SpatialScene::obstacles`].
        obstacle: usize,
    },
    /// Two links collide with each other.
    SelfPair {
        /// The lower link index.
        a: usize,
        /// The higher link index, at least `a + 2`.
        b: usize,
    },
}

/// A pair of links checked for self-collision, with the square of their summed radii.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Pair {
    a: u8,
    b: u8,
    reach_sq: f32,
}

/// A spatial arm of `N` revolute joints among at most `M` obstacles.
///
/// With frame origins `o_0` (the base) to `o_N` (see [`Chain::points`]), link `i` (0-based) is
/// the capsule of radius `r_i` around the segment `o_i -> o_{i+1}`; with a tool there is one
/// more, link `N`, from `o_N` to the tool point. A configuration collides when
/// - a limited joint is outside `[lo, hi]` (at exactly `lo` or `hi` is free; the raw angle is
///   compared, no wrapping), or any joint angle is NaN or infinite;
/// - a capsule comes closer than its radius to a box, or reaches it (see [`Aabb`](super::Aabb));
/// - a capsule comes closer than the two radii summed to a sphere;
/// - two capsules `i` and `j >= i + 2` that are not skipped come closer than their radii summed.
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
    chain: Chain<N>,
    /// Link radii, then zeros past the last link.
    radii: [f32; MAX_LINKS],
    limits: [Option<[f32; 2]>; N],
    obstacles: Vec<Obstacle, M>,
    /// Bit `b` of row `a` is set when the pair `(a, b)` is not checked (symmetric; adjacent
    /// pairs and the diagonal are always set).
    skip: [u16; MAX_LINKS],
    /// The pairs that are checked, `a < b`, in order.
    pairs: Vec<Pair, MAX_PAIRS>,
}

impl<const N: usize, const M: usize> SpatialScene<N, M> {
    /// A scene from a chain, the link radii, the limits, the obstacles and the link pairs left
    /// out of the self-collision test.
    ///
    /// `radii[i]` is link `i`'s capsule radius; `tool_radius` is the tool link's, used only when
    /// the chain has a tool (`None`: the last joint link's radius). `limits[j]` is
    /// `Some([lo, hi])` for a limited joint and `None` for a periodic one. `skip` lists link
    /// pairs, in either order, not to check for self-collision.
    ///
    /// # Errors
    /// - [`SceneError::BadRadius`]: a radius negative or not finite (link `N` is the tool's);
    /// - [`SceneError::BadLimits`]: limits not finite, not `lo < hi`, or outside `[-2 pi, 2 pi]`;
    /// - [`SceneError::BadObstacle`] / [`SceneError::BadBox`]: see [`Obstacle::validate`];
    /// - [`SceneError::TooManyObstacles`]: more than `M` obstacles;
    /// - [`SceneError::BadSkip`]: a skip pair naming a link past [`links`](Self::links).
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
        let good = |r: f32| r.is_finite() && r >= 0.0;
        let mut all = [0.0; MAX_LINKS];
        for (link, (slot, &r)) in all.iter_mut().zip(&radii).enumerate() {
            if !good(r) {
                return Err(SceneError::BadRadius { link });
            }
            *slot = r;
        }
        if tool_radius.is_some_and(|r| !good(r)) {
            return Err(SceneError::BadRadius { link: N });
        }
        if chain.tool().is_some() {
            let r = tool_radius.unwrap_or_else(|| radii.last().copied().unwrap_or(0.0));
            if let Some(slot) = all.get_mut(N) {
                *slot = r;
            }
        }
        for (joint, lim) in limits.iter().enumerate() {
            if let Some([lo, hi]) = *lim {
                let ok = lo.is_finite() && hi.is_finite() && lo < hi && lo >= -TAU && hi <= TAU;
                if !ok {
                    return Err(SceneError::BadLimits { joint });
                }
            }
        }
        let mut list = Vec::new();
        for (index, o) in obstacles.iter().enumerate() {
            o.validate(index)?;
            list.push(*o)
                .map_err(|_| SceneError::TooManyObstacles { capacity: M })?;
        }
        let links = N + usize::from(chain.tool().is_some());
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
                    let reach =
                        all.get(a).copied().unwrap_or(0.0) + all.get(b).copied().unwrap_or(0.0);
                    // At most MAX_PAIRS pairs exist, so the push cannot fail.
                    let _ = pairs.push(Pair {
                        a: a as u8,
                        b: b as u8,
                        reach_sq: reach * reach,
                    });
                }
            }
        }
        Ok(Self {
            chain,
            radii: all,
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
    /// free here (a [`Contact::Limit`]).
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
        Self {
            chain: Chain::build(Convention::Dh, joints, [0.0; 3], None),
            radii: [0.0; MAX_LINKS],
            limits: [None; N],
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
    /// assert_eq!(SpatialScene::from_planar(&planar).chain().joints()[1].a, 1.0);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn chain(&self) -> &Chain<N> {
        &self.chain
    }

    /// How many links there are: `N`, or `N + 1` with a tool.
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
        N + usize::from(self.chain.tool().is_some())
    }

    /// The capsule radius of `link` (link `N` is the tool link); 0 past the last link.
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
        self.radii.get(link).copied().unwrap_or(0.0)
    }

    /// The joint limits: `Some([lo, hi])` for a limited joint, `None` for a periodic one.
    ///
    /// # Example
    /// ```
    /// # use armflow_core::{spatial::SpatialScene, Arm, Scene};
    /// let planar: Scene<2, 1> = Scene::new(Arm::new([1.5, 1.0])?, &[])?;
    /// assert_eq!(SpatialScene::from_planar(&planar).limits(), &[None, None]);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub const fn limits(&self) -> &[Option<[f32; 2]>; N] {
        &self.limits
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

    /// Whether configuration `q` is collision-free: the exact test (see [`SpatialScene`]).
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Convention, DhJoint, SpatialScene};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default()], [0.0; 3], None)?;
    /// let scene = SpatialScene::<1, 0>::new(chain, [0.1], None, [Some([-1.0, 1.0])], &[], &[])?;
    /// assert!(scene.is_free(&[1.0]) && !scene.is_free(&[1.01]) && !scene.is_free(&[f32::NAN]));
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn is_free(&self, q: &[f32; N]) -> bool {
        self.visit(q, |_| ControlFlow::Break(())).is_continue()
    }

    /// The first contact of `q` in the test's fixed order: limits (by joint), then link against
    /// obstacle (all obstacles of link 0 first), then self pairs (by `a`, then `b`); `None` when
    /// `q` is free.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Contact, Convention, DhJoint, SpatialScene};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default(); 2], [0.0; 3], None)?;
    /// let scene = SpatialScene::<2, 0>::new(chain, [0.1; 2], None, [None, Some([0.0, 1.0])], &[], &[])?;
    /// assert_eq!(scene.first_contact(&[0.0, -0.5]), Some(Contact::Limit { joint: 1 }));
    /// assert_eq!(scene.first_contact(&[0.0, 0.5]), None);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn first_contact(&self, q: &[f32; N]) -> Option<Contact> {
        let mut found = None;
        let _ = self.visit(q, |c| {
            found = Some(c);
            ControlFlow::Break(())
        });
        found
    }

    /// Calls `f` with every contact of `q`, in the order of
    /// [`first_contact`](Self::first_contact): for reports of which collisions remain.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Chain, Contact, Convention, DhJoint, Obstacle, SpatialScene, Sphere};
    /// let link = DhJoint { a: 1.0, ..DhJoint::default() };
    /// let chain = Chain::new(Convention::Dh, [link; 2], [0.0; 3], None)?;
    /// let ball = Obstacle::Sphere(Sphere::new([1.0, 0.0, 0.0], 0.2));
    /// let scene = SpatialScene::<2, 1>::new(chain, [0.05; 2], None, [None; 2], &[ball], &[])?;
    /// let mut links = [false; 2];
    /// scene.for_each_contact(&[0.0, 0.0], |c| {
    ///     if let Contact::Obstacle { link, .. } = c { links[link] = true; }
    /// });
    /// assert_eq!(links, [true, true]); // the ball sits on the elbow
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn for_each_contact(&self, q: &[f32; N], mut f: impl FnMut(Contact)) {
        let _ = self.visit(q, |c| {
            f(c);
            ControlFlow::Continue(())
        });
    }

    /// The signed clearance of `q`: the smallest surface distance over every pair the test
    /// checks (negative when they overlap), `f32::NEG_INFINITY` when a joint is outside its
    /// limits or not finite, `f32::INFINITY` with nothing to check.
    ///
    /// A sphere or another link: the segments' distance minus both radii. A box: the
    /// segment's distance to it minus the link radius, and once the segment reaches the box,
    /// minus its depth inside and the radius (see [`Obstacle::capsule_clearance`]).
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Aabb, Chain, Convention, DhJoint, Obstacle, SpatialScene};
    /// let link = DhJoint { a: 1.0, ..DhJoint::default() };
    /// let chain = Chain::new(Convention::Dh, [link], [0.0; 3], None)?;
    /// let wall = Obstacle::Box(Aabb::new([2.0, 0.0, 0.0], [0.5; 3]));
    /// let scene = SpatialScene::<1, 1>::new(chain, [0.1], None, [Some([-1.0, 1.0])], &[wall], &[])?;
    /// assert!((scene.clearance(&[0.0]) - 0.4).abs() < 1e-6);
    /// assert_eq!(scene.clearance(&[2.0]), f32::NEG_INFINITY);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn clearance(&self, q: &[f32; N]) -> f32 {
        if self.limit_contact(q).is_some() {
            return f32::NEG_INFINITY;
        }
        let points = self.chain.points(q);
        let mut best = f32::INFINITY;
        for (seg, &r) in points.as_slice().windows(2).zip(&self.radii) {
            let &[a, b] = seg else { continue };
            for o in &self.obstacles {
                best = best.min(o.capsule_clearance(a, b, r));
            }
        }
        for pair in &self.pairs {
            let (Some((a0, a1)), Some((b0, b1))) =
                (segment(&points, pair.a), segment(&points, pair.b))
            else {
                continue;
            };
            let reach = self.radius(pair.a.into()) + self.radius(pair.b.into());
            best = best.min(libm::sqrtf(segment_segment_sq(a0, a1, b0, b1)) - reach);
        }
        best
    }

    /// A configuration uniform over the joint ranges: a limited joint uniform in `[lo, hi]`
    /// (never outside, whatever the rounding), a periodic one in `[-pi, pi)` exactly as
    /// [`uniform_config`](crate::rng::uniform_config) draws it. One 32-bit draw per joint, in
    /// order, so a scene without limits gives `uniform_config`'s configuration.
    ///
    /// # Example
    /// ```
    /// use armflow_core::rng::{Prng, SeedableRng};
    /// use armflow_core::spatial::{Chain, Convention, DhJoint, SpatialScene};
    /// let chain = Chain::new(Convention::Dh, [DhJoint::default(); 2], [0.0; 3], None)?;
    /// let scene = SpatialScene::<2, 0>::new(chain, [0.0; 2], None, [Some([0.5, 0.6]), None], &[], &[])?;
    /// let q = scene.uniform(&mut Prng::seed_from_u64(1));
    /// assert!((0.5..=0.6).contains(&q[0]) && (-3.1416..3.1416).contains(&q[1]));
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> [f32; N] {
        let mut q = [0.0; N];
        for (a, lim) in q.iter_mut().zip(&self.limits) {
            *a = match *lim {
                Some([lo, hi]) => crate::rng::uniform(rng, lo, hi).max(lo).min(hi),
                None => crate::angle::wrap(crate::rng::uniform(rng, -PI, PI)),
            };
        }
        q
    }

    /// The first joint outside its limits or at a non-finite angle.
    fn limit_contact(&self, q: &[f32; N]) -> Option<usize> {
        q.iter().zip(&self.limits).position(|(&a, lim)| match *lim {
            Some([lo, hi]) => !(a >= lo && a <= hi),
            None => !a.is_finite(),
        })
    }

    /// Runs the test in its fixed order, handing each contact to `f` until it breaks.
    #[inline]
    fn visit(
        &self,
        q: &[f32; N],
        mut f: impl FnMut(Contact) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        for (joint, (&a, lim)) in q.iter().zip(&self.limits).enumerate() {
            let inside = match *lim {
                Some([lo, hi]) => a >= lo && a <= hi,
                None => a.is_finite(),
            };
            if !inside {
                f(Contact::Limit { joint })?;
            }
        }
        let points = self.chain.points(q);
        for (link, (seg, &r)) in points.as_slice().windows(2).zip(&self.radii).enumerate() {
            let &[a, b] = seg else { continue };
            for (obstacle, o) in self.obstacles.iter().enumerate() {
                if o.hits_capsule(a, b, r) {
                    f(Contact::Obstacle { link, obstacle })?;
                }
            }
        }
        if self.pairs.is_empty() {
            return ControlFlow::Continue(());
        }
        // Each link's bounding box: the gap between two of them is a lower bound on the links'
        // distance that settles most pairs without the exact distance.
        let mut boxes = [([0.0f32; 3], [0.0f32; 3]); MAX_LINKS];
        for (slot, seg) in boxes.iter_mut().zip(points.as_slice().windows(2)) {
            if let &[a, b] = seg {
                *slot = bounds(a, b);
            }
        }
        let pts = points.as_slice();
        for pair in &self.pairs {
            let (i, j) = (usize::from(pair.a), usize::from(pair.b));
            let (Some(&(lo_a, hi_a)), Some(&(lo_b, hi_b))) = (boxes.get(i), boxes.get(j)) else {
                continue;
            };
            if box_gap_sq(lo_a, hi_a, lo_b, hi_b) >= pair.reach_sq {
                continue;
            }
            // Element by element: copying the segments out as pairs of arrays made the
            // compiler shuffle them through the stack in pieces that stall on reload.
            let (Some(&a0), Some(&a1), Some(&b0), Some(&b1)) =
                (pts.get(i), pts.get(i + 1), pts.get(j), pts.get(j + 1))
            else {
                continue;
            };
            if closer(segment_segment_sq(a0, a1, b0, b1), pair.reach_sq) {
                f(Contact::SelfPair {
                    a: pair.a.into(),
                    b: pair.b.into(),
                })?;
            }
        }
        ControlFlow::Continue(())
    }
}

/// The ends of `link`'s segment.
#[inline]
fn segment(points: &Points, link: u8) -> Option<([f32; 3], [f32; 3])> {
    let i = usize::from(link);
    match points.as_slice().get(i..i + 2)? {
        &[a, b] => Some((a, b)),
        _ => None,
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
