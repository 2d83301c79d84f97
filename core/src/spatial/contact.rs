//! The exact collision test of a [`SpatialScene`]: where its capsules are at a configuration,
//! what they touch, and the signed clearance.

use super::capsule::{MAX_CAPSULES, WorldCapsule, WorldCapsules};
use super::chain::{BodyFrames, MAX_LINKS};
use super::check::SpatialScene;
use super::distance::{bounds, box_gap_sq, segment_segment_sq};
use super::frame::{self, IDENTITY};
use super::obstacle::closer;
use super::vec3::V3;
use core::ops::ControlFlow;
use rand_core::Rng;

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

impl<const N: usize, const M: usize> SpatialScene<N, M> {
    /// Where every capsule is at configuration `q`, link by link: a DH link's segment between
    /// its frame origins ([`Chain::points`](super::Chain::points)), a URDF link's capsules
    /// carried by its frame.
    ///
    /// # Example
    /// ```
    /// use armflow_core::spatial::{Capsule, Chain, Origin, SpatialScene, UrdfJoint};
    /// let chain = Chain::urdf([UrdfJoint::z(Origin::IDENTITY); 2], Origin::IDENTITY, [0.0; 3], None)?;
    /// let arm = Capsule { link: 1, a: [0.0; 3], b: [1.0, 0.0, 0.0], radius: 0.1 };
    /// let scene = SpatialScene::<2, 0>::with_capsules(chain, &[arm], [None; 2], &[], &[])?;
    /// let c = scene.world_capsules(&[core::f32::consts::FRAC_PI_2, 0.0]).as_slice()[0];
    /// assert!(c.b[0].abs() < 1e-6 && (c.b[1] - 1.0).abs() < 1e-6);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn world_capsules(&self, q: &[f32; N]) -> WorldCapsules {
        let mut out = WorldCapsules::EMPTY;
        if self.chain.convention().is_dh() {
            let points = self.chain.points(q);
            for (seg, c) in points.as_slice().windows(2).zip(&self.capsules) {
                if let &[a, b] = seg {
                    out.push(usize::from(c.link), a, b, c.radius);
                }
            }
        } else {
            let mut frames: BodyFrames = [(IDENTITY, [0.0; 3]); MAX_LINKS];
            self.chain.urdf_frames(q, &mut frames);
            for c in &self.capsules {
                let (m, p) = frames
                    .get(usize::from(c.link))
                    .copied()
                    .unwrap_or((IDENTITY, [0.0; 3]));
                let (a, b) = (frame::place(p, &m, c.a), frame::place(p, &m, c.b));
                out.push(usize::from(c.link), a, b, c.radius);
            }
        }
        out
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
    /// [`first_contact`](Self::first_contact), each link and obstacle or link pair once
    /// however many of their capsules touch: for reports of which collisions remain.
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
    /// A sphere or another link's capsule: the segments' distance minus both radii. A box: the
    /// segment's distance to it minus the capsule's radius, and once the segment reaches the
    /// box, minus its depth inside and the radius (see
    /// [`Obstacle::capsule_clearance`](super::Obstacle::capsule_clearance)).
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
        if self.limits.first_outside(q).is_some() {
            return f32::NEG_INFINITY;
        }
        let world = self.world_capsules(q);
        let mut best = f32::INFINITY;
        for c in world.as_slice() {
            for o in &self.obstacles {
                best = best.min(o.capsule_clearance(c.a, c.b, c.radius));
            }
        }
        for pair in &self.pairs {
            let (caps_a, caps_b) = (
                self.span(&world, pair.a.into()),
                self.span(&world, pair.b.into()),
            );
            for a in caps_a {
                for b in caps_b {
                    let reach = a.radius + b.radius;
                    best = best.min(libm::sqrtf(segment_segment_sq(a.a, a.b, b.a, b.b)) - reach);
                }
            }
        }
        best
    }

    /// A configuration uniform over the joint ranges ([`Limits::uniform`](crate::Limits::uniform)):
    /// a limited joint uniform in `[lo, hi]`, a periodic one in `[-pi, pi)` exactly as
    /// [`uniform_config`](crate::rng::uniform_config) draws it.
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
        self.limits.uniform(rng, &mut q);
        q
    }

    /// The world capsules of `link`.
    #[inline]
    fn span<'w>(&self, world: &'w WorldCapsules, link: usize) -> &'w [WorldCapsule] {
        let [a, b] = self.spans.get(link).copied().unwrap_or([0, 0]);
        world
            .as_slice()
            .get(usize::from(a)..usize::from(b))
            .unwrap_or(&[])
    }

    /// Runs the test in its fixed order, handing each contact to `f` until it breaks.
    #[inline]
    fn visit(
        &self,
        q: &[f32; N],
        mut f: impl FnMut(Contact) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        for (joint, &a) in q.iter().enumerate() {
            if !self.limits.admits(joint, a) {
                f(Contact::Limit { joint })?;
            }
        }
        let world = self.world_capsules(q);
        for link in 0..self.links() {
            let caps = self.span(&world, link);
            for (obstacle, o) in self.obstacles.iter().enumerate() {
                if caps.iter().any(|c| o.hits_capsule(c.a, c.b, c.radius)) {
                    f(Contact::Obstacle { link, obstacle })?;
                }
            }
        }
        if self.pairs.is_empty() {
            return ControlFlow::Continue(());
        }
        // Each capsule's bounding box: the gap between two of them is a lower bound on the
        // capsules' distance that settles most pairs without the exact distance.
        let mut boxes = [([0.0f32; 3], [0.0f32; 3]); MAX_CAPSULES];
        for (slot, c) in boxes.iter_mut().zip(world.as_slice()) {
            *slot = bounds(c.a, c.b);
        }
        for pair in &self.pairs {
            let (a, b) = (usize::from(pair.a), usize::from(pair.b));
            if self.pair_touches(&world, &boxes, a, b) {
                f(Contact::SelfPair { a, b })?;
            }
        }
        ControlFlow::Continue(())
    }

    /// Whether a capsule of link `a` comes closer to one of link `b` than their radii summed.
    #[inline]
    fn pair_touches(
        &self,
        world: &WorldCapsules,
        boxes: &[(V3, V3); MAX_CAPSULES],
        a: usize,
        b: usize,
    ) -> bool {
        let ([a0, a1], [b0, b1]) = (
            self.spans.get(a).copied().unwrap_or([0, 0]),
            self.spans.get(b).copied().unwrap_or([0, 0]),
        );
        let caps = world.as_slice();
        for i in usize::from(a0)..usize::from(a1) {
            for j in usize::from(b0)..usize::from(b1) {
                let (Some(ci), Some(cj), Some(&(lo_i, hi_i)), Some(&(lo_j, hi_j))) =
                    (caps.get(i), caps.get(j), boxes.get(i), boxes.get(j))
                else {
                    continue;
                };
                let reach = ci.radius + cj.radius;
                let reach_sq = reach * reach;
                if box_gap_sq(lo_i, hi_i, lo_j, hi_j) >= reach_sq {
                    continue;
                }
                if closer(segment_segment_sq(ci.a, ci.b, cj.a, cj.b), reach_sq) {
                    return true;
                }
            }
        }
        false
    }
}
