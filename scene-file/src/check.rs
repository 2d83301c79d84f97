//! The parse-time check that a spatial scene has free configurations at all, and the
//! [`Census`] of uniform draws.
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
//! # Ok::<(), armflow_scene_file::SceneFileError>(())
//! ```

use crate::error::{Problem, SceneFileError};
use crate::limits::MAX_JOINTS;
use crate::spec::{Convention, SpatialSpec};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::spatial::Contact;
use std::collections::BTreeMap;

/// Uniform draws [`SpatialSpec::check_free`] makes before refusing a scene.
pub const FREE_CHECK_DRAWS: u32 = 100_000;

/// The generator seed of [`SpatialSpec::check_free`]'s draws, so a scene is accepted or
/// refused the same way on every run.
pub const FREE_CHECK_SEED: u64 = 0;

impl SpatialSpec {
    /// Refuses the scene when none of [`FREE_CHECK_DRAWS`] uniform draws (seed
    /// [`FREE_CHECK_SEED`]) is free; stops at the first free one, so a usable scene costs a
    /// few checks. `file` starts the error, whose field is what collides in the most draws:
    /// `obstacles[k]` (with any link), `self_collision (links a and b)` or
    /// `arm.joints[j].limits`. Every contact counts, not only the first in the core's order,
    /// so a self pair that always collides is named even when an obstacle comes first.
    ///
    /// [`parse`](crate::parse()) and the other readers call it on every spatial scene.
    pub fn check_free(&self, file: &str) -> Result<(), SceneFileError> {
        let check = self.build_dyn()?;
        let mut rng = Prng::seed_from_u64(FREE_CHECK_SEED);
        let mut q = [0.0; MAX_JOINTS];
        let q = &mut q[..check.joints()];
        let mut draws_hit: BTreeMap<String, u32> = BTreeMap::new();
        let mut this_draw: Vec<String> = Vec::new();
        for _ in 0..FREE_CHECK_DRAWS {
            check.uniform(&mut rng, q);
            if check.is_free(q) {
                return Ok(());
            }
            this_draw.clear();
            check.for_each_contact(q, &mut |c| this_draw.push(culprit(c, self)));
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
        Err(SceneFileError::Invalid {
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
    /// As [`build_dyn`](Self::build_dyn).
    pub fn census(&self, draws: u32, seed: u64) -> Result<Census, SceneFileError> {
        let check = self.build_dyn()?;
        let mut rng = Prng::seed_from_u64(seed);
        let mut q = [0.0; MAX_JOINTS];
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
fn culprit(c: Contact, spec: &SpatialSpec) -> String {
    let link = |i: usize| {
        if spec.convention == Convention::Urdf {
            spec.link_name(i)
        } else if i < spec.joints() {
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
