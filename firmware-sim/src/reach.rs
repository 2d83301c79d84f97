//! Reach requests: a tool goal in, up to `K` checked solutions or a typed failure out, in
//! bounded time. Candidates come from the goal-conditioned model (or uniformly from inside the
//! limits, the random-restart baseline), and each is refined and checked by the core's
//! [`Request`]: the host's `armflow reach` runs the same code, so the same weights, goal and
//! seed give the same solutions bit for bit.

use armflow_core::reach::{Goal, GoalEncoding, ReachError, Request, Solutions};
use armflow_core::{Condition, Sampler, SpatialScene};
use core::fmt;
use rand_core::Rng;

/// Where a request's candidates come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Starts {
    /// The goal-conditioned model, conditioned on the request's goal.
    Model,
    /// Uniform draws inside the limits (the baseline).
    Uniform,
}

/// Why a request returned no solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReachFailure {
    /// Every draw of the budget was spent without a valid solution.
    Unsolved {
        /// Candidates drawn.
        draws: u32,
        /// Refinement steps taken.
        iterations: u32,
    },
    /// The request could not be carried out (a goal of the wrong kind, a model error).
    Refused(ReachError),
}

impl fmt::Display for ReachFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unsolved { draws, iterations } => write!(
                f,
                "no valid solution in {draws} draws ({iterations} refinement steps)"
            ),
            Self::Refused(e) => write!(f, "request refused: {e}"),
        }
    }
}

impl core::error::Error for ReachFailure {}

/// Serves reach requests on one arm with one goal-conditioned model.
///
/// A request costs at most `request.draws` model draws (each `sampler.nfe()` network
/// evaluations) and `request.draws * (request.refine.iterations + 1)` Jacobians, plus one
/// collision check per candidate that meets the tolerance; no heap.
pub struct Reacher<'a, V: ?Sized, const N: usize, const M: usize> {
    field: &'a V,
    scene: &'a SpatialScene<N, M>,
    sampler: Sampler,
    encoding: Option<GoalEncoding>,
    request: Request,
}

impl<'a, V, const N: usize, const M: usize> Reacher<'a, V, N, M>
where
    V: Condition<N> + ?Sized,
{
    /// A server drawing from `field` with `sampler`, which takes its goals as `encoding`
    /// says (the weight file's, `Arch::goal`; `None` serves only [`Starts::Uniform`]).
    pub const fn new(
        field: &'a V,
        scene: &'a SpatialScene<N, M>,
        sampler: Sampler,
        encoding: Option<GoalEncoding>,
        request: Request,
    ) -> Self {
        Self {
            field,
            scene,
            sampler,
            encoding,
            request,
        }
    }

    /// Serves one request: up to `min(request.solutions, K)` valid, distinct solutions for
    /// `goal`, candidates drawn from `rng`.
    ///
    /// # Errors
    /// [`ReachFailure::Unsolved`] when no candidate ended valid; [`ReachFailure::Refused`]
    /// for a model start without a goal encoding, a goal of the other kind, or a model error.
    pub fn serve<R: Rng, const K: usize>(
        &self,
        goal: &Goal,
        rng: &mut R,
        starts: Starts,
    ) -> Result<Solutions<N, K>, ReachFailure> {
        let mut cond = [0.0f32; 9];
        let width = goal.kind().encoded_width();
        if starts == Starts::Model {
            let enc = self
                .encoding
                .ok_or(ReachFailure::Refused(ReachError::CondLength {
                    expected: width,
                    found: 0,
                }))?;
            enc.encode(goal, &mut cond[..width])
                .map_err(ReachFailure::Refused)?;
        }
        let (sampler, scene) = (&self.sampler, self.scene);
        let found = match starts {
            Starts::Model => {
                // The goal's terms are summed once for all of the request's evaluations.
                let fixed = self
                    .field
                    .condition(&cond[..width])
                    .map_err(|e| ReachFailure::Refused(e.into()))?;
                self.request
                    .solve::<N, M, K>(scene, goal, || Ok(sampler.sample(&fixed, rng, &[])?))
            }
            Starts::Uniform => self.request.solve::<N, M, K>(scene, goal, || {
                Ok(armflow_core::CollisionCheck::uniform(scene, rng))
            }),
        }
        .map_err(ReachFailure::Refused)?;
        if found.kept.is_empty() {
            return Err(ReachFailure::Unsolved {
                draws: found.draws,
                iterations: found.iterations,
            });
        }
        Ok(found)
    }
}
