//! Damped least squares on the pose error: a bounded number of Newton-like steps that pull a
//! candidate configuration onto a goal, inside the joint limits.

use super::goal::{Goal, PoseError, Tolerance};
use super::jacobian::Jacobian;
use crate::error::ReachError;
use crate::limits::Limits;
use crate::spatial::Chain;
use nalgebra::{Matrix6, Vector6};

/// The refinement's settings.
///
/// # Example
/// ```
/// use armflow_core::reach::Refine;
/// let r = Refine { iterations: 5, ..Refine::default() };
/// assert_eq!(r.iterations, 5);
/// assert_eq!(Refine::default().iterations, 10);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Refine {
    /// The most steps taken (0: only measure the start).
    pub iterations: u32,
    /// The damping `lambda` of `dq = J^T (J J^T + lambda^2 I)^-1 e` (metres, or radians on the
    /// rotation rows): it keeps steps bounded near singular configurations.
    pub damping: f32,
    /// The largest change of any joint in one step, radians (a longer step is scaled down).
    pub max_step: f32,
    /// When to stop early.
    pub tolerance: Tolerance,
}

impl Default for Refine {
    fn default() -> Self {
        Self {
            iterations: 10,
            // Measured on 200 pose goals each of panda-shelf and ur5-cell, 10 iterations, over
            // damping 0.005 to 0.1 and steps 0.25 to 3 rad: the best for random restarts
            // (24.1% and 43.9% of draws valid, against 17.4% and 29.1% at 0.02 and 0.5) and
            // within a point of the best for the goal-conditioned models.
            damping: 0.01,
            max_step: 1.0,
            tolerance: Tolerance::default(),
        }
    }
}

/// Where a refinement ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Refined<const N: usize> {
    /// The configuration it ended at (inside the limits; periodic joints in `[-pi, pi)`).
    pub q: [f32; N],
    /// Steps taken.
    pub iterations: u32,
    /// The error of the tool frame at the start against the goal (before any step).
    pub start_error: PoseError,
    /// The error of the tool frame at `q` against the goal.
    pub error: PoseError,
    /// Whether `error` is within the tolerance.
    pub reached: bool,
}

impl Refine {
    /// Refines `q` towards `goal` on `chain`, clamping limited joints into `limits` after every
    /// step and wrapping periodic ones; stops at the tolerance or after
    /// [`iterations`](Self::iterations) steps.
    ///
    /// A limited joint that sits on a bound and that a step would push further out is left out
    /// of that step, which is solved again with the other joints (repeatedly, while another
    /// one is found): the clamp would have undone its part of the motion and left the pose
    /// error where it was. On 1,000 Panda pose goals this raised the valid draws at 10
    /// iterations from 63.5% to 76.8% for the goal-conditioned model and from 23.5% to 33.2%
    /// for random restarts; on the UR5, whose limits are two turns wide, nothing changed.
    ///
    /// # Errors
    /// [`ReachError::NonFinite`] when `q` is not finite (or a step produced a non-finite
    /// number).
    ///
    /// # Example
    /// ```
    /// use armflow_core::{Limits, reach::{Goal, GoalKind, Refine}, spatial::{Chain, Convention, DhJoint}};
    /// let row = DhJoint { a: 1.0, ..DhJoint::default() };
    /// let chain = Chain::new(Convention::Dh, [row; 2], [0.0; 3], None)?;
    /// let goal = Goal::of_frame(&chain.tool_frame(&[0.5, 1.0]), GoalKind::Position);
    /// let r = Refine::default().run(&chain, &Limits::NONE, &goal, [0.3, 1.3]).unwrap();
    /// assert!(r.reached && r.iterations <= 10);
    /// # Ok::<(), armflow_core::SceneError>(())
    /// ```
    pub fn run<const N: usize>(
        &self,
        chain: &Chain<N>,
        limits: &Limits,
        goal: &Goal,
        mut q: [f32; N],
    ) -> Result<Refined<N>, ReachError> {
        if q.iter().any(|v| !v.is_finite()) {
            return Err(ReachError::NonFinite);
        }
        let pose = matches!(goal, Goal::Pose { .. });
        let mut k = 0;
        let mut start_error = None;
        loop {
            let j = Jacobian::at(chain, &q);
            let error = goal.error(&j.frame);
            let start_error = *start_error.get_or_insert(error);
            let reached = error.within(&self.tolerance);
            if reached || k >= self.iterations {
                return Ok(Refined {
                    q,
                    iterations: k,
                    start_error,
                    error,
                    reached,
                });
            }
            // A limited joint on its bound that the step would push further out takes no part
            // in the step: it is solved again without it (and so on, at most once per joint),
            // so the other joints do the work instead of a motion the clamp would undo.
            let mut free = [true; N];
            let mut dq = self
                .step(&j, &error, pose, &free)
                .ok_or(ReachError::NonFinite)?;
            for _ in 0..N {
                let mut blocked = false;
                for (i, (qi, d)) in q.iter().zip(&dq).enumerate() {
                    if let Some([lo, hi]) = limits.get(i)
                        && free[i]
                        && ((*qi <= lo && *d < 0.0) || (*qi >= hi && *d > 0.0))
                    {
                        free[i] = false;
                        blocked = true;
                    }
                }
                if !blocked {
                    break;
                }
                dq = self
                    .step(&j, &error, pose, &free)
                    .ok_or(ReachError::NonFinite)?;
            }
            for (i, (qi, d)) in q.iter_mut().zip(dq).enumerate() {
                *qi = match limits.get(i) {
                    Some([lo, hi]) => (*qi + d).max(lo).min(hi),
                    None => crate::angle::wrap(*qi + d),
                };
            }
            k += 1;
        }
    }

    /// One damped least-squares step; `None` when the system could not be solved (only for
    /// non-finite input: the damping keeps it positive definite).
    fn step<const N: usize>(
        &self,
        j: &Jacobian<N>,
        error: &PoseError,
        pose: bool,
        free: &[bool; N],
    ) -> Option<[f32; N]> {
        // A position goal uses the three linear rows only.
        let rows = if pose { 6 } else { 3 };
        let mut a = Matrix6::<f32>::zeros();
        for c in j
            .columns
            .iter()
            .zip(free)
            .filter(|(_, f)| **f)
            .map(|(c, _)| c)
        {
            for r in 0..rows {
                for s in 0..rows {
                    a[(r, s)] += c[r] * c[s];
                }
            }
        }
        let l2 = self.damping * self.damping;
        for r in 0..6 {
            a[(r, r)] += if r < rows { l2 } else { 1.0 };
        }
        let e = Vector6::new(
            error.position.x,
            error.position.y,
            error.position.z,
            if pose { error.rotation.x } else { 0.0 },
            if pose { error.rotation.y } else { 0.0 },
            if pose { error.rotation.z } else { 0.0 },
        );
        let y = a.cholesky()?.solve(&e);
        let mut dq = [0.0f32; N];
        let mut largest = 0.0f32;
        for ((d, c), f) in dq.iter_mut().zip(&j.columns).zip(free) {
            if !*f {
                continue;
            }
            *d = (0..rows).map(|r| c[r] * y[r]).sum();
            largest = largest.max(d.abs());
        }
        if !largest.is_finite() {
            return None;
        }
        if largest > self.max_step {
            let s = self.max_step / largest;
            for d in &mut dq {
                *d *= s;
            }
        }
        Some(dq)
    }
}
