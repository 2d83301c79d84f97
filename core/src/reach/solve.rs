//! The whole reach step: draw a candidate, refine it, check it; and a request that repeats it
//! until enough different valid solutions are kept or the draw budget is spent.

use super::goal::{Goal, PoseError};
use super::refine::{Refine, Refined};
use crate::error::ReachError;
use crate::spatial::SpatialScene;
use heapless::Vec;

/// What became of one candidate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Within the tolerance, inside the limits, collision-free: a solution.
    Valid,
    /// The refinement ran to its cap without meeting the tolerance.
    NotReached,
    /// It met the tolerance, but the arm collides there (with an obstacle or itself).
    Collides,
}

/// One candidate drawn, refined and checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attempt<const N: usize> {
    /// Where it started (the drawn configuration).
    pub start: [f32; N],
    /// The refinement.
    pub refined: Refined<N>,
    /// What became of it.
    pub outcome: Outcome,
}

impl<const N: usize> Attempt<N> {
    /// Refines `start` towards `goal` on `scene`'s chain within its limits and checks the end
    /// with the exact collision test.
    ///
    /// # Errors
    /// [`ReachError::NonFinite`] for a non-finite start.
    pub fn run<const M: usize>(
        scene: &SpatialScene<N, M>,
        goal: &Goal,
        start: [f32; N],
        refine: &Refine,
    ) -> Result<Self, ReachError> {
        let refined = refine.run(scene.chain(), &scene.limits(), goal, start)?;
        let outcome = if !refined.reached {
            Outcome::NotReached
        } else if scene.is_free(&refined.q) {
            Outcome::Valid
        } else {
            Outcome::Collides
        };
        Ok(Self {
            start,
            refined,
            outcome,
        })
    }

    /// The error of the drawn candidate before refinement.
    pub const fn raw_error(&self) -> PoseError {
        self.refined.start_error
    }
}

/// How a reach request is carried out.
///
/// # Example
/// ```
/// use armflow_core::reach::Request;
/// let r = Request::default();
/// assert_eq!((r.draws, r.solutions, r.refine.iterations), (16, 8, 10));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Request {
    /// Candidates drawn at most.
    pub draws: u32,
    /// Valid solutions wanted (the request stops when it has them; at most the output's
    /// capacity).
    pub solutions: usize,
    /// How far (Euclidean joint distance, periodic joints wrapped) a kept solution must be
    /// from every other kept one, radians.
    pub distinct: f32,
    /// The refinement of each candidate.
    pub refine: Refine,
}

impl Default for Request {
    fn default() -> Self {
        Self {
            draws: 16,
            solutions: 8,
            distinct: 0.05,
            refine: Refine::default(),
        }
    }
}

/// What a request returned: the kept solutions and what it spent.
#[derive(Clone, Debug, PartialEq)]
pub struct Solutions<const N: usize, const K: usize> {
    /// Valid, pairwise distinct solutions, in the order found.
    pub kept: Vec<[f32; N], K>,
    /// Candidates drawn.
    pub draws: u32,
    /// Candidates that ended valid (kept or not).
    pub valid_draws: u32,
    /// Candidates that met the tolerance in collision.
    pub collided: u32,
    /// Refinement steps in total.
    pub iterations: u32,
}

impl Request {
    /// Draws candidates from `draw` (a model conditioned on the goal, or uniform starts for
    /// the random-restart baseline), refines and checks each, and keeps up to
    /// `min(solutions, K)` valid ones that are pairwise [`distinct`](Self::distinct). Bounded:
    /// at most [`draws`](Self::draws) candidates of at most `refine.iterations + 1` Jacobians
    /// each.
    ///
    /// # Errors
    /// The first error of `draw`, or [`ReachError::NonFinite`] for a non-finite candidate.
    ///
    /// # Example
    /// ```
    /// use armflow_core::{reach::{Goal, GoalKind, Request}, rng::{Prng, SeedableRng},
    ///     spatial::{Chain, Convention, DhJoint, SpatialScene}, CollisionCheck};
    /// let row = DhJoint { a: 0.5, ..DhJoint::default() };
    /// let chain = Chain::new(Convention::Dh, [row; 3], [0.0; 3], None)?;
    /// let scene = SpatialScene::<3, 0>::new(chain, [0.05; 3], None, [None; 3], &[], &[])?;
    /// let goal = Goal::of_frame(&scene.chain().tool_frame(&[0.3, 0.8, -0.4]), GoalKind::Position);
    /// let mut rng = Prng::seed_from_u64(1);
    /// let found = Request::default().solve::<3, 0, 8>(&scene, &goal, || Ok(scene.uniform(&mut rng)))?;
    /// assert!(!found.kept.is_empty() && found.draws <= 16);
    /// # Ok::<(), Box<dyn core::error::Error>>(())
    /// ```
    pub fn solve<const N: usize, const M: usize, const K: usize>(
        &self,
        scene: &SpatialScene<N, M>,
        goal: &Goal,
        draw: impl FnMut() -> Result<[f32; N], ReachError>,
    ) -> Result<Solutions<N, K>, ReachError> {
        self.solve_observed(scene, goal, draw, |_| {})
    }

    /// As [`solve`](Self::solve), calling `observe` with every attempt in draw order (for the
    /// errors of the drawn candidates, which a report gives as medians).
    ///
    /// # Errors
    /// As [`solve`](Self::solve).
    pub fn solve_observed<const N: usize, const M: usize, const K: usize>(
        &self,
        scene: &SpatialScene<N, M>,
        goal: &Goal,
        mut draw: impl FnMut() -> Result<[f32; N], ReachError>,
        mut observe: impl FnMut(&Attempt<N>),
    ) -> Result<Solutions<N, K>, ReachError> {
        let limits = scene.limits();
        let want = self.solutions.min(K);
        let mut out = Solutions {
            kept: Vec::new(),
            draws: 0,
            valid_draws: 0,
            collided: 0,
            iterations: 0,
        };
        while out.draws < self.draws && out.kept.len() < want {
            let a = Attempt::run(scene, goal, draw()?, &self.refine)?;
            observe(&a);
            out.draws += 1;
            out.iterations += a.refined.iterations;
            match a.outcome {
                Outcome::Valid => {
                    out.valid_draws += 1;
                    let q = a.refined.q;
                    let far = |k: &[f32; N]| distance(&limits, k, &q) >= self.distinct;
                    if out.kept.iter().all(far) {
                        // Capacity: `want <= K` keeps this from failing.
                        let _ = out.kept.push(q);
                    }
                }
                Outcome::Collides => out.collided += 1,
                Outcome::NotReached => {}
            }
        }
        Ok(out)
    }
}

/// The Euclidean distance between two configurations, periodic joints the short way round.
pub fn distance(limits: &crate::limits::Limits, a: &[f32], b: &[f32]) -> f32 {
    let s: f32 = a
        .iter()
        .zip(b)
        .enumerate()
        .map(|(i, (x, y))| {
            let d = if limits.is_limited(i) {
                x - y
            } else {
                crate::angle::diff(*x, *y)
            };
            d * d
        })
        .sum();
    libm::sqrtf(s)
}

/// The seed of the generator that draws the candidates of request number `index` (a goal's
/// row) in a run seeded `seed`: the CLI, the firmware loop and the tests draw each goal's
/// candidates from `Prng::seed_from_u64(request_seed(seed, index))`, so any one goal's
/// solutions can be reproduced alone.
///
/// # Example
/// ```
/// use armflow_core::reach::request_seed;
/// assert_ne!(request_seed(0, 0), request_seed(0, 1));
/// assert_eq!(request_seed(7, 3), request_seed(7, 3));
/// ```
pub const fn request_seed(seed: u64, index: u64) -> u64 {
    // SplitMix64's finaliser over the pair, the index first scattered by the golden ratio.
    let mut z = seed ^ index.wrapping_add(1).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}
