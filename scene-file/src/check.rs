//! The core's spatial check built from a [`SpatialSpec`], and the parse-time check that a
//! spatial scene has free configurations at all.
//!
//! [`SpatialSpec::build`] gives the core's `SpatialScene<N, M>` for a joint count known at
//! compile time; [`SpatialSpec::build_check`] picks `N` at run time (2 to 8) and hands back a
//! [`SpatialCheck`] over slices, with `M` = [`MAX_OBSTACLES`].
//!
//! ```
//! use armflow_scene_file::{parse_spatial, FREE_CHECK_DRAWS};
//! let text = "[arm]\nconvention = \"dh\"\n\
//!             [[arm.joints]]\na = 0.5\nalpha = 0.0\nd = 0.0\nradius = 0.05\n\
//!             [[arm.joints]]\na = 0.5\nalpha = 0.0\nd = 0.0\nradius = 0.05\n\
//!             [[obstacles]]\ntype = \"sphere\"\ncenter = [1.0, 0.0, 0.0]\nradius = 0.1\n";
//! let spec = parse_spatial(text, "two.toml")?;
//! let scene = spec.build::<2, 4>()?;
//! assert!(!scene.is_free(&[0.0, 0.0]) && scene.is_free(&[1.0, 0.0]));
//! let census = spec.census(10_000, 0)?;
//! assert!(census.free > 5_000 && census.free < 10_000);
//!
//! // An arm inside a box: not one of the parse-time draws is free.
//! let boxed = format!("{text}[[obstacles]]\ntype = \"box\"\ncenter = [0, 0, 0]\nhalf_extents = [2, 2, 2]\n");
//! let err = parse_spatial(&boxed, "boxed.toml").unwrap_err();
//! assert_eq!(
//!     err.to_string(),
//!     format!("boxed.toml: obstacles[1]: no configuration is collision-free in {FREE_CHECK_DRAWS} \
//!              uniform draws; this collides in 100.0% of them"),
//! );
//! # Ok::<(), armflow_scene_file::SceneError>(())
//! ```

use crate::error::{Problem, SceneError};
use crate::limits::{MAX_LINKS, MAX_OBSTACLES, MIN_LINKS};
use crate::spec::{Convention, Obstacle, SpatialSpec};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::spatial::{self, Aabb, Chain, Contact, DhJoint, SpatialScene, Sphere};
use std::collections::BTreeMap;

/// Uniform draws [`SpatialSpec::check_free`] makes before refusing a scene.
pub const FREE_CHECK_DRAWS: u32 = 100_000;

/// The generator seed of [`SpatialSpec::check_free`]'s draws, so a scene is accepted or
/// refused the same way on every run.
pub const FREE_CHECK_SEED: u64 = 0;

impl SpatialSpec {
    /// The core's check for this scene, with `N` joints and room for `M` obstacles.
    ///
    /// # Errors
    /// [`SceneError::JointMismatch`] when the scene does not have `N` joints;
    /// [`SceneError::Core`] when the core refuses it (more than `M` obstacles).
    ///
    /// ```
    /// use armflow_scene_file::{parse_spatial, SceneError};
    /// let text = "[arm]\nconvention = \"mdh\"\n\
    ///             [[arm.joints]]\na = 0\nalpha = 0\nd = 0.3\n\
    ///             [[arm.joints]]\na = 0.4\nalpha = 1.5707964\nd = 0\n";
    /// let spec = parse_spatial(text, "two.toml")?;
    /// assert_eq!(spec.build::<2, 0>()?.links(), 2);
    /// let err = spec.build::<3, 0>().unwrap_err();
    /// assert_eq!(err.to_string(), "the scene has 2 joints but the check is built for 3");
    /// # Ok::<(), SceneError>(())
    /// ```
    pub fn build<const N: usize, const M: usize>(&self) -> Result<SpatialScene<N, M>, SceneError> {
        if self.joints.len() != N {
            return Err(SceneError::JointMismatch {
                found: self.joints.len(),
                expected: N,
            });
        }
        let convention = match self.convention {
            Convention::Dh => spatial::Convention::Dh,
            Convention::Mdh => spatial::Convention::Mdh,
        };
        let rows = core::array::from_fn(|i| {
            let j = &self.joints[i];
            DhJoint {
                a: j.a,
                alpha: j.alpha,
                d: j.d,
                offset: j.offset,
            }
        });
        let chain = Chain::new(convention, rows, self.base, self.tool.map(|t| t.point))
            .map_err(SceneError::Core)?;
        let radii = core::array::from_fn(|i| self.joints[i].radius);
        let limits = core::array::from_fn(|i| self.joints[i].limits);
        let obstacles: Vec<spatial::Obstacle> = self
            .obstacles
            .iter()
            .map(|o| match *o {
                Obstacle::Sphere { center, radius } => {
                    spatial::Obstacle::Sphere(Sphere::new(center, radius))
                }
                Obstacle::Box {
                    center,
                    half_extents,
                } => spatial::Obstacle::Box(Aabb::new(center, half_extents)),
            })
            .collect();
        let tool_radius = self.tool.map(|t| t.radius);
        SpatialScene::new(chain, radii, tool_radius, limits, &obstacles, &self.skip)
            .map_err(SceneError::Core)
    }

    /// The core's check for this scene behind a slice interface, its joint count chosen at run
    /// time, with room for [`MAX_OBSTACLES`] obstacles.
    ///
    /// # Errors
    /// As [`build`](Self::build); [`SceneError::JointMismatch`] for a joint count outside
    /// [`MIN_LINKS`] to [`MAX_LINKS`] (which a parsed scene never has).
    pub fn build_check(&self) -> Result<Box<dyn SpatialCheck>, SceneError> {
        macro_rules! dispatch {
            ($($n:literal)*) => {
                match self.joints.len() {
                    $($n => Ok(Box::new(self.build::<$n, MAX_OBSTACLES>()?) as Box<dyn SpatialCheck>),)*
                    found => Err(SceneError::JointMismatch {
                        found,
                        expected: if found < MIN_LINKS { MIN_LINKS } else { MAX_LINKS },
                    }),
                }
            };
        }
        dispatch!(2 3 4 5 6 7 8)
    }

    /// Refuses the scene when none of [`FREE_CHECK_DRAWS`] uniform draws (seed
    /// [`FREE_CHECK_SEED`]) is free; stops at the first free one, so a usable scene costs a
    /// few checks. `file` starts the error, whose field is what collides in the most draws:
    /// `obstacles[k]` (with any link), `self_collision (links a and b)` or
    /// `arm.joints[j].limits`. Every contact counts, not only the first in the core's order,
    /// so a self pair that always collides is named even when an obstacle comes first.
    ///
    /// [`parse`](crate::parse()) and the other readers call it on every spatial scene.
    pub fn check_free(&self, file: &str) -> Result<(), SceneError> {
        let check = self.build_check()?;
        let mut rng = Prng::seed_from_u64(FREE_CHECK_SEED);
        let mut q = [0.0; MAX_LINKS];
        let q = &mut q[..check.joints()];
        let mut draws_hit: BTreeMap<String, u32> = BTreeMap::new();
        let mut this_draw: Vec<String> = Vec::new();
        for _ in 0..FREE_CHECK_DRAWS {
            check.uniform(&mut rng, q);
            if check.is_free(q) {
                return Ok(());
            }
            this_draw.clear();
            check.for_each_contact(q, &mut |c| this_draw.push(culprit(c, check.joints())));
            this_draw.sort_unstable();
            this_draw.dedup();
            for field in this_draw.drain(..) {
                *draws_hit.entry(field).or_default() += 1;
            }
        }
        // The most draws; among equals, the first by name (limits, obstacles, self pairs).
        let (field, count) = draws_hit
            .into_iter()
            .rev()
            .max_by_key(|&(_, n)| n)
            .unwrap_or_else(|| ("obstacles".into(), 0));
        Err(SceneError::Invalid {
            file: file.to_string(),
            field,
            problem: Problem::NoFreeConfiguration {
                draws: FREE_CHECK_DRAWS,
                share: count as f32 / FREE_CHECK_DRAWS as f32,
            },
        })
    }

    /// How many of `draws` uniform configurations (seed `seed`, the core's
    /// [`uniform`](SpatialScene::uniform) draw) are free, and what each other one hits first.
    ///
    /// # Errors
    /// As [`build_check`](Self::build_check).
    pub fn census(&self, draws: u32, seed: u64) -> Result<Census, SceneError> {
        let check = self.build_check()?;
        let mut rng = Prng::seed_from_u64(seed);
        let mut q = [0.0; MAX_LINKS];
        let q = &mut q[..check.joints()];
        let mut tally = Tally::default();
        let mut free = 0;
        for _ in 0..draws {
            check.uniform(&mut rng, q);
            match check.first_contact(q) {
                None => free += 1,
                Some(c) => tally.add(c),
            }
        }
        let mut first_contacts: Vec<(Contact, u32)> = tally.0.into_values().collect();
        first_contacts.sort_by_key(|&(_, n)| core::cmp::Reverse(n));
        Ok(Census {
            draws,
            free,
            first_contacts,
        })
    }
}

/// What [`SpatialSpec::census`] counted.
#[derive(Clone, Debug, PartialEq)]
pub struct Census {
    /// Configurations drawn.
    pub draws: u32,
    /// How many of them are free.
    pub free: u32,
    /// Every first contact of the others with its count, most frequent first.
    pub first_contacts: Vec<(Contact, u32)>,
}

impl Census {
    /// The share of draws that are free.
    pub fn free_fraction(&self) -> f64 {
        f64::from(self.free) / f64::from(self.draws.max(1))
    }
}

/// First contacts by kind, in the core's order (limits, obstacles, self pairs).
#[derive(Default)]
struct Tally(BTreeMap<(u8, usize, usize), (Contact, u32)>);

impl Tally {
    fn add(&mut self, c: Contact) {
        let key = match c {
            Contact::Limit { joint } => (0, joint, 0),
            Contact::Obstacle { link, obstacle } => (1, obstacle, link),
            Contact::SelfPair { a, b } => (2, a, b),
        };
        self.0.entry(key).or_insert((c, 0)).1 += 1;
    }
}

/// The field of the scene file a contact points at.
fn culprit(c: Contact, joints: usize) -> String {
    let link = |i: usize| {
        if i < joints {
            format!("{i}")
        } else {
            format!("{i} (the tool)")
        }
    };
    match c {
        Contact::Limit { joint } => format!("arm.joints[{joint}].limits"),
        Contact::Obstacle { obstacle, .. } => format!("obstacles[{obstacle}]"),
        Contact::SelfPair { a, b } => {
            format!("self_collision (links {} and {})", link(a), link(b))
        }
    }
}

/// The core's spatial check behind a slice interface, for any joint count.
///
/// Every method takes a configuration of exactly [`joints`](Self::joints) angles (a shorter
/// slice panics).
pub trait SpatialCheck: Send + Sync {
    /// Number of joints.
    fn joints(&self) -> usize;
    /// Number of links: the joints, plus one with a tool.
    fn links(&self) -> usize;
    /// The core's exact collision test.
    fn is_free(&self, q: &[f32]) -> bool;
    /// The first contact in the core's order, `None` when free.
    fn first_contact(&self, q: &[f32]) -> Option<Contact>;
    /// Every contact, in the core's order.
    fn for_each_contact(&self, q: &[f32], f: &mut dyn FnMut(Contact));
    /// The core's signed clearance.
    fn clearance(&self, q: &[f32]) -> f32;
    /// A configuration drawn uniformly over the joint ranges with the core's draw, into `out`.
    fn uniform(&self, rng: &mut Prng, out: &mut [f32]);
}

impl<const N: usize> SpatialCheck for SpatialScene<N, MAX_OBSTACLES> {
    fn joints(&self) -> usize {
        N
    }
    fn links(&self) -> usize {
        Self::links(self)
    }
    fn is_free(&self, q: &[f32]) -> bool {
        Self::is_free(self, &core::array::from_fn(|i| q[i]))
    }
    fn first_contact(&self, q: &[f32]) -> Option<Contact> {
        Self::first_contact(self, &core::array::from_fn(|i| q[i]))
    }
    fn for_each_contact(&self, q: &[f32], f: &mut dyn FnMut(Contact)) {
        Self::for_each_contact(self, &core::array::from_fn(|i| q[i]), f);
    }
    fn clearance(&self, q: &[f32]) -> f32 {
        Self::clearance(self, &core::array::from_fn(|i| q[i]))
    }
    fn uniform(&self, rng: &mut Prng, out: &mut [f32]) {
        out[..N].copy_from_slice(&Self::uniform(self, rng));
    }
}
