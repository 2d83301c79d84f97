//! The core's check behind a slice interface, its joint count and kind chosen at run time:
//! [`DynCheck`], built by [`SceneSpec::build_dyn`].
//!
//! ```
//! use armflow_scene_file::parse;
//! let text = "[arm]\nlinks = [1.5, 1.0]\n[[obstacles]]\ncenter = [2.0, 0.0]\nradius = 0.3\n";
//! let check = parse(text, "seed.toml")?.build_dyn()?;
//! assert_eq!((check.kind(), check.joints()), ("planar", 2));
//! assert!(!check.is_free(&[0.0, 0.0]) && check.is_free(&[1.0, 0.0]));
//! # Ok::<(), armflow_scene_file::SceneFileError>(())
//! ```

use crate::error::SceneFileError;
use crate::limits::{MAX_JOINTS, MAX_OBSTACLES, MIN_JOINTS};
use crate::spec::{PlanarSpec, SceneSpec, SpatialSpec};
use armflow_core::collision::{ArmScene, CollisionCheck};
use armflow_core::reach::{Goal, Jacobian, Outcome, PoseError, ReachError, Request};
use armflow_core::rng::Prng;
use armflow_core::spatial::{Contact, Obstacle, WorldCapsule};
use armflow_core::{Limits, Point};

/// The core's check of a planar or spatial arm behind a slice interface, for any joint count.
///
/// Every method takes a configuration of exactly [`joints`](Self::joints) angles (a shorter
/// slice panics): callers check lengths where the input comes in. A planar arm names no
/// contacts and lies in the plane z = 0.
pub trait DynCheck: Send + Sync {
    /// `"planar"` or `"spatial"`.
    fn kind(&self) -> &'static str;
    /// Number of joints.
    fn joints(&self) -> usize;
    /// Number of links: a planar arm's joints; a spatial arm's (see
    /// [`SpatialScene::links`](armflow_core::SpatialScene::links)).
    fn links(&self) -> usize;
    /// The core's exact collision test.
    fn is_free(&self, q: &[f32]) -> bool;
    /// The core's signed clearance.
    fn clearance(&self, q: &[f32]) -> f32;
    /// The clearance a training margin is measured with: for a spatial arm, the smallest gap
    /// between a moving capsule and an obstacle (self-contacts, and capsules that never move
    /// whatever the joints do, are left to the exact test); for a planar arm, the clearance.
    fn margin_clearance(&self, q: &[f32]) -> f32;
    /// The first contact in the core's order, `None` when free (and always for a planar arm).
    fn first_contact(&self, q: &[f32]) -> Option<Contact>;
    /// Every contact, in the core's order (none for a planar arm).
    fn for_each_contact(&self, q: &[f32], f: &mut dyn FnMut(Contact));
    /// What `q` hits first, named as reports name it (`None` when free, and always for a
    /// planar arm).
    fn contact(&self, q: &[f32]) -> Option<Hit>;
    /// A configuration drawn uniformly over the joint ranges with the core's draw, into `out`.
    fn uniform(&self, rng: &mut Prng, out: &mut [f32]);
    /// The joint limits ([`Limits::NONE`] for a planar arm).
    fn limits(&self) -> Limits;
    /// The frame origins in the world, base first, then the tool point (a planar arm: the
    /// origin and each link's end, in z = 0).
    fn points(&self, q: &[f32]) -> Vec<[f32; 3]>;
    /// Every capsule in the world, link by link (a planar arm: its links as segments of radius
    /// 0 in z = 0).
    fn capsules(&self, q: &[f32]) -> Vec<WorldCapsule>;
    /// The tool frame: the tool point (the tip frame's origin without a tool) and the tip
    /// frame's orientation as a unit quaternion `[x, y, z, w]` (a planar arm: its last link's
    /// end, turned about z by the joint angles' sum).
    fn tool_pose(&self, q: &[f32]) -> ([f32; 3], [f32; 4]);
    /// Carries out a reach request on a spatial arm, the core's
    /// [`Request::solve_observed`](armflow_core::reach::Request::solve_observed): candidates
    /// come from `draw` (which writes one into its slice), and `observe` sees each attempt's
    /// drawn error and outcome in draw order. At most [`MAX_SOLUTIONS`] are kept. `None` for a
    /// planar arm, which has no tool orientation to reach.
    fn reach(
        &self,
        goal: &Goal,
        request: &Request,
        draw: &mut dyn FnMut(&mut [f32]) -> Result<(), ReachError>,
        observe: &mut dyn FnMut(&PoseError, Outcome),
    ) -> Option<Result<Found, ReachError>>;
    /// The weighted squared pose error of `q` against `goal`, `wp |e_p|^2 + wr |e_r|^2` with
    /// `[wp, wr] = weights` (`e_p` the tool point's error in metres, `e_r` the orientation's in
    /// radians, as [`Goal::error`] gives them; a position goal has no `e_r`), and its gradient
    /// with respect to the joint angles written into `grad` (one value a joint): through the
    /// geometric Jacobian, `-2 (wp J_p^T e_p + wr J_r^T e_r)`. `None` for a planar arm.
    fn pose_loss(&self, goal: &Goal, q: &[f32], weights: [f32; 2], grad: &mut [f32])
    -> Option<f32>;
}

/// Most solutions [`DynCheck::reach`] keeps for one goal.
pub const MAX_SOLUTIONS: usize = 64;

/// What [`DynCheck::reach`] found for one goal (the core's
/// [`Solutions`](armflow_core::reach::Solutions), its solutions as slices).
#[derive(Clone, Debug, PartialEq)]
pub struct Found {
    /// Valid, pairwise distinct solutions in the order found.
    pub kept: Vec<Vec<f32>>,
    /// Candidates drawn.
    pub draws: u32,
    /// Candidates that ended valid.
    pub valid_draws: u32,
    /// Candidates that met the tolerance in collision.
    pub collided: u32,
    /// Refinement steps in total.
    pub iterations: u32,
}

/// What a colliding configuration hits first, as `armflow check` and `armflow eval` name it.
///
/// ```
/// use armflow_scene_file::Hit;
/// assert_eq!(Hit::Obstacle { index: 3, kind: "box" }.to_string(), "obstacle 3 (box)");
/// assert_eq!(Hit::Limit(0).to_string(), "limit q1");
/// assert_eq!(Hit::SelfPair(2, 5).to_string(), "self links 2-5");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hit {
    /// Joint `0` (0-based) is outside its limits.
    Limit(usize),
    /// A link reaches obstacle `index`, of the given kind.
    Obstacle {
        /// Index of the obstacle in the scene file.
        index: usize,
        /// `sphere` or `box`.
        kind: &'static str,
    },
    /// Two links reach each other.
    SelfPair(usize, usize),
}

impl std::fmt::Display for Hit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Limit(j) => write!(f, "limit q{}", j + 1),
            Self::Obstacle { index, kind } => write!(f, "obstacle {index} ({kind})"),
            Self::SelfPair(a, b) => write!(f, "self links {a}-{b}"),
        }
    }
}

/// A `Box<dyn DynCheck>` of `$spec.build::<N, MAX_OBSTACLES>()` for its joint count.
macro_rules! boxed {
    ($spec:expr, $($n:literal)*) => {
        match $spec.joints() {
            $($n => Ok(Box::new(Built::new(ArmScene::from($spec.build::<$n, MAX_OBSTACLES>()?))) as Box<dyn DynCheck>),)*
            found => Err(SceneFileError::JointMismatch {
                found,
                expected: if found < MIN_JOINTS { MIN_JOINTS } else { MAX_JOINTS },
            }),
        }
    };
}

impl SceneSpec {
    /// The core's check of this scene behind [`DynCheck`], its joint count chosen at run time
    /// (2 to 8), with room for [`MAX_OBSTACLES`] obstacles.
    ///
    /// # Errors
    /// As [`SceneSpec::build`]; [`SceneFileError::JointMismatch`] for a joint count outside
    /// [`MIN_JOINTS`] to [`MAX_JOINTS`] (which a parsed scene never has).
    pub fn build_dyn(&self) -> Result<Box<dyn DynCheck>, SceneFileError> {
        match self {
            Self::Planar(p) => p.build_dyn(),
            Self::Spatial(s) => s.build_dyn(),
        }
    }
}

impl PlanarSpec {
    /// As [`SceneSpec::build_dyn`], for a planar scene.
    ///
    /// # Errors
    /// As [`SceneSpec::build_dyn`].
    pub fn build_dyn(&self) -> Result<Box<dyn DynCheck>, SceneFileError> {
        boxed!(self, 2 3 4 5 6 7 8)
    }
}

impl SpatialSpec {
    /// As [`SceneSpec::build_dyn`], for a spatial scene.
    ///
    /// # Errors
    /// As [`SceneSpec::build_dyn`].
    pub fn build_dyn(&self) -> Result<Box<dyn DynCheck>, SceneFileError> {
        boxed!(self, 2 3 4 5 6 7 8)
    }
}

/// A built scene and which of its capsules move.
struct Built<const N: usize> {
    scene: ArmScene<N, MAX_OBSTACLES>,
    /// Per capsule of a spatial scene: whether an end moves with the joints.
    moving: Vec<bool>,
}

impl<const N: usize> Built<N> {
    /// Wraps `scene`, finding its moving capsules by comparing their ends over a few
    /// configurations (a capsule is fixed when no end moves by more than 1e-6).
    fn new(scene: ArmScene<N, MAX_OBSTACLES>) -> Self {
        let moving = match &scene {
            ArmScene::Planar(_) => Vec::new(),
            ArmScene::Spatial(s) => {
                let rest = s.world_capsules(&[0.0; N]);
                let mut moving = vec![false; rest.len()];
                for k in 0..8 {
                    let q: [f32; N] =
                        core::array::from_fn(|j| (0.37 * (k * N + j + 1) as f32).sin() * 2.5);
                    let now = s.world_capsules(&q);
                    for ((m, a), b) in moving.iter_mut().zip(now.as_slice()).zip(rest.as_slice()) {
                        let moved =
                            |u: [f32; 3], v: [f32; 3]| (0..3).any(|c| (u[c] - v[c]).abs() > 1e-6);
                        *m |= moved(a.a, b.a) || moved(a.b, b.b);
                    }
                }
                moving
            }
        };
        Self { scene, moving }
    }
}

/// `q` as an array (panics on a slice shorter than `N`, as [`DynCheck`] says).
fn arr<const N: usize>(q: &[f32]) -> [f32; N] {
    core::array::from_fn(|i| q[i])
}

impl<const N: usize> DynCheck for Built<N> {
    fn kind(&self) -> &'static str {
        self.scene.kind()
    }
    fn joints(&self) -> usize {
        N
    }
    fn links(&self) -> usize {
        match &self.scene {
            ArmScene::Planar(_) => N,
            ArmScene::Spatial(s) => s.links(),
        }
    }
    fn is_free(&self, q: &[f32]) -> bool {
        self.scene.is_free(&arr(q))
    }
    fn clearance(&self, q: &[f32]) -> f32 {
        match &self.scene {
            ArmScene::Planar(s) => s.clearance(&arr(q)),
            ArmScene::Spatial(s) => s.clearance(&arr(q)),
        }
    }
    fn margin_clearance(&self, q: &[f32]) -> f32 {
        let ArmScene::Spatial(s) = &self.scene else {
            return self.clearance(q);
        };
        let world = s.world_capsules(&arr(q));
        let mut best = f32::INFINITY;
        for (c, _) in world
            .as_slice()
            .iter()
            .zip(&self.moving)
            .filter(|(_, m)| **m)
        {
            for o in s.obstacles() {
                best = best.min(o.capsule_clearance(c.a, c.b, c.radius));
            }
        }
        best
    }
    fn first_contact(&self, q: &[f32]) -> Option<Contact> {
        self.scene.spatial()?.first_contact(&arr(q))
    }
    fn for_each_contact(&self, q: &[f32], f: &mut dyn FnMut(Contact)) {
        if let Some(s) = self.scene.spatial() {
            s.for_each_contact(&arr(q), f);
        }
    }
    fn contact(&self, q: &[f32]) -> Option<Hit> {
        let s = self.scene.spatial()?;
        Some(match s.first_contact(&arr(q))? {
            Contact::Limit { joint } => Hit::Limit(joint),
            Contact::Obstacle { obstacle, .. } => Hit::Obstacle {
                index: obstacle,
                kind: match s.obstacles().get(obstacle) {
                    Some(Obstacle::Sphere(_)) => "sphere",
                    _ => "box",
                },
            },
            Contact::SelfPair { a, b } => Hit::SelfPair(a, b),
        })
    }
    fn uniform(&self, rng: &mut Prng, out: &mut [f32]) {
        let q: [f32; N] = self.scene.uniform(rng);
        out[..N].copy_from_slice(&q);
    }
    fn limits(&self) -> Limits {
        self.scene.joint_limits()
    }
    fn points(&self, q: &[f32]) -> Vec<[f32; 3]> {
        match &self.scene {
            ArmScene::Planar(s) => std::iter::once([0.0; 3])
                .chain(s.arm().forward(&arr(q)).iter().map(|p| [p.x, p.y, 0.0]))
                .collect(),
            ArmScene::Spatial(s) => s.chain().points(&arr(q)).as_slice().to_vec(),
        }
    }
    fn capsules(&self, q: &[f32]) -> Vec<WorldCapsule> {
        match &self.scene {
            ArmScene::Planar(_) => self
                .points(q)
                .windows(2)
                .enumerate()
                .map(|(link, w)| WorldCapsule {
                    link,
                    a: w[0],
                    b: w[1],
                    radius: 0.0,
                })
                .collect(),
            ArmScene::Spatial(s) => s.world_capsules(&arr(q)).as_slice().to_vec(),
        }
    }
    fn tool_pose(&self, q: &[f32]) -> ([f32; 3], [f32; 4]) {
        match &self.scene {
            ArmScene::Planar(s) => {
                let q = arr::<N>(q);
                let end = s.arm().forward(&q).last().copied().unwrap_or(Point::ORIGIN);
                let (sin, cos) = (0.5 * q.iter().sum::<f32>()).sin_cos();
                ([end.x, end.y, 0.0], [0.0, 0.0, sin, cos])
            }
            ArmScene::Spatial(s) => {
                let f = s.chain().tool_frame(&arr::<N>(q));
                let (p, r) = (f.translation.vector, f.rotation);
                ([p.x, p.y, p.z], [r.i, r.j, r.k, r.w])
            }
        }
    }
    fn reach(
        &self,
        goal: &Goal,
        request: &Request,
        draw: &mut dyn FnMut(&mut [f32]) -> Result<(), ReachError>,
        observe: &mut dyn FnMut(&PoseError, Outcome),
    ) -> Option<Result<Found, ReachError>> {
        let s = self.scene.spatial()?;
        let candidate = || {
            let mut q = [0.0f32; N];
            draw(&mut q)?;
            Ok(q)
        };
        let found =
            request.solve_observed::<N, MAX_OBSTACLES, MAX_SOLUTIONS>(s, goal, candidate, |a| {
                observe(&a.raw_error(), a.outcome)
            });
        Some(found.map(|f| Found {
            kept: f.kept.iter().map(|q| q.to_vec()).collect(),
            draws: f.draws,
            valid_draws: f.valid_draws,
            collided: f.collided,
            iterations: f.iterations,
        }))
    }

    fn pose_loss(
        &self,
        goal: &Goal,
        q: &[f32],
        [wp, wr]: [f32; 2],
        grad: &mut [f32],
    ) -> Option<f32> {
        let s = self.scene.spatial()?;
        let j = Jacobian::at(s.chain(), &arr::<N>(q));
        let e = goal.error(&j.frame);
        for (g, c) in grad.iter_mut().zip(&j.columns) {
            let (p, r): (f32, f32) = (
                (0..3).map(|k| c[k] * e.position[k]).sum(),
                (0..3).map(|k| c[3 + k] * e.rotation[k]).sum(),
            );
            *g = -2.0 * (wp * p + wr * r);
        }
        Some(wp * e.position.norm_squared() + wr * e.rotation.norm_squared())
    }
}
