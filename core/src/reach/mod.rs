//! Reaching a pose: collision-free inverse-kinematics solutions for a tool goal, drawn by a
//! goal-conditioned model (or uniformly, for the baseline), refined by damped least squares and
//! checked exactly.
//!
//! | module | holds |
//! |---|---|
//! | [`goal`] | the goal (pose or position), its tolerance, its error and its encoding |
//! | [`jacobian`] | the geometric Jacobian of a chain's tool point |
//! | [`refine`] | the bounded damped-least-squares refinement inside the joint limits |
//! | [`solve`] | draw, refine, check: one candidate, and a request for several |
//!
//! The same refinement serves the model and the baseline: started from a uniform draw inside
//! the limits instead of a model sample, a [`Request`] is random-restart damped least squares.
//!
//! ## Example
//! ```
//! use armflow_core::{reach::{Attempt, Goal, GoalKind, Outcome, Refine}, spatial::{Chain,
//!     Convention, DhJoint, SpatialScene}};
//! let row = DhJoint { a: 0.5, ..DhJoint::default() };
//! let chain = Chain::new(Convention::Dh, [row; 3], [0.0; 3], None)?;
//! let scene = SpatialScene::<3, 0>::new(chain, [0.05; 3], None, [None; 3], &[], &[])?;
//! let goal = Goal::of_frame(&scene.chain().tool_frame(&[0.3, 0.8, -0.4]), GoalKind::Position);
//! let a = Attempt::run(&scene, &goal, [0.25, 0.9, -0.5], &Refine::default())?;
//! assert_eq!(a.outcome, Outcome::Valid);
//! # Ok::<(), Box<dyn core::error::Error>>(())
//! ```

pub mod goal;
pub mod jacobian;
pub mod refine;
pub mod solve;

pub use crate::error::ReachError;
pub use goal::{Goal, GoalEncoding, GoalKind, PoseError, Tolerance};
pub use jacobian::Jacobian;
pub use refine::{Refine, Refined};
pub use solve::{Attempt, Outcome, Request, Solutions, distance, request_seed};
