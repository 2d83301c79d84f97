//! # armflow-core
//!
//! A `no_std`, heap-free sampler of collision-free configurations for robot arms (planar, or
//! spatial chains written as Denavit-Hartenberg tables or URDF joints), learned by flow
//! matching: a small network `v(x, c, t)` is integrated from Gaussian noise (or from the
//! shifted noise of a mixture component, when the weight file carries a component table) with a
//! fixed number of steps, and the result lands in the arm's free configuration space without
//! any collision geometry at sampling time.
//!
//! The method follows a published write-up (a blog post on flow matching for robot
//! configurations); [`Arch::published`] and [`Solver::LinspaceEuler`] reproduce its network and
//! its integrator. In this crate "seed" means a generator's seed and nothing else.
//!
//! | module | holds |
//! |---|---|
//! | [`angle`] | wrapping joint angles into [-pi, pi) |
//! | [`kinematics`] | planar serial arms and forward kinematics |
//! | [`limits`] | joint limits and the bounded map that keeps samples inside them |
//! | [`scene`] | circular obstacles, the exact collision test, signed clearance |
//! | [`spatial`] | spatial arms: DH and URDF chains, capsule links, spheres and boxes, limits, self-collision |
//! | [`collision`] | the check a controller validates with, for the planar and the spatial arm |
//! | [`arch`] | the architecture a weight file declares |
//! | [`time`] | the write-up's sinusoidal time embedding |
//! | [`model`] | the velocity field, its sizes fixed at compile time or read at run time |
//! | [`mixture`] | the component table: drawing a component and its shifted noise |
//! | [`solver`] | fixed-step ODE schemes and their time grids |
//! | [`sampler`] | drawing configurations: one, or a batch into a slice |
//! | [`screen`] | the collision screen: a classifier that sends samples it predicts to collide back for another draw |
//! | [`format`] | the postcard weight file: decode (no heap), encode (`alloc`) |
//! | [`quant`] | the quantised model: `i8` weights, integer layers, run in place from its file (version 2) |
//! | [`crc`] | the weight file's CRC-32 |
//! | [`reach`] | reaching a tool pose: goals, the Jacobian, damped least squares, draw-refine-check |
//! | [`rng`] | the shipped PRNG, normal and uniform draws |
//! | [`error`] | one error enum per boundary |
//!
//! ## Example
//! ```
//! use armflow_core::{format, rng::{Prng, SeedableRng}, Arch, Activation, Features, Model,
//!     Sampler, Solver, TimeConditioning};
//! # #[cfg(feature = "alloc")] {
//! # let arch = Arch { joints: 2, cond: 0, components: 0, features: Features::Periodic, channels: 8, blocks: 1,
//! #     activation: Activation::Relu, residual: false,
//! #     time: TimeConditioning::Embedding { dim: 4, scale: 10_000.0 },
//! #     solver: Solver::Euler, steps: 4, limits: armflow_core::Limits::NONE, goal: None };
//! # let bytes = format::encode(&arch, &[0.01f32; 170]).unwrap();
//! // `bytes` is a weight file, e.g. `include_bytes!("two-link.postcard")`.
//! let mut storage = [0.0f32; 170];
//! let model: Model<_, 2, 4, 8, 4, 1> = format::decode(&bytes, &mut storage[..])?;
//! let sampler = Sampler::for_model(model.arch())?;
//! let q: [f32; 2] = sampler.sample(&model, &mut Prng::seed_from_u64(7), &[])?;
//! assert!(q.iter().all(|a| (-3.1416..3.1416).contains(a)));
//! # }
//! # Ok::<(), Box<dyn core::error::Error>>(())
//! ```
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::use_self, clippy::doc_markdown)]

#[cfg(feature = "alloc")]
extern crate alloc;

pub mod angle;
pub mod arch;
pub mod collision;
pub mod crc;
pub mod decimal;
pub mod error;
pub mod format;
pub mod kinematics;
pub mod limits;
pub mod mixture;
pub mod model;
pub mod quant;
pub mod reach;
pub mod rng;
pub mod sampler;
pub mod scene;
pub mod screen;
pub mod solver;
pub mod spatial;
pub mod time;

pub use arch::{Activation, Arch, Features, Tensor, TimeConditioning};
pub use collision::{ArmScene, CollisionCheck};
pub use error::{ArchError, DecodeError, InferenceError, ReachError, SceneError};
pub use kinematics::{Arm, Point};
pub use limits::Limits;
pub use model::{Condition, DynModel, Model, ModelInner, Velocity, VelocityField};
pub use sampler::{Sampler, Start};
pub use scene::{Circle, Scene};
pub use solver::Solver;
pub use spatial::{
    Aabb, Capsule, Chain, Contact, Convention, DhJoint, Obstacle, Origin, SpatialScene, Sphere,
    UrdfJoint,
};
