//! # armflow-firmware-sim
//!
//! What a robot controller does with armflow's sampler, as a `no_std`, heap-free library: boot
//! from a weight blob, then tick by tick draw a configuration, validate it with forward
//! kinematics and the exact collision check, retry with fresh noise a bounded number of times,
//! fall back to a bounded uniform rejection search, hand the valid configuration on, keep
//! statistics and emit telemetry frames into a byte sink that stands for a UART.
//!
//! | module | holds |
//! |---|---|
//! | [`boot`] | decoding the weights and checking them against the arm the firmware drives |
//! | [`controller`] | the per-tick loop and its statistics |
//! | [`telemetry`] | postcard + COBS frames and the byte sink they go to |
//!
//! ## Example
//! ```
//! use armflow_core::{rng::{Prng, SeedableRng}, Arm, Circle, InferenceError, Scene, VelocityField};
//! use armflow_firmware_sim::controller::{Controller, Limits};
//! use nalgebra::SVector;
//! /// A stand-in field that leaves the noise where it is.
//! struct Still;
//! impl VelocityField<2> for Still {
//!     fn velocity(&self, _: &SVector<f32, 2>, _: &[f32], _: f32)
//!         -> Result<SVector<f32, 2>, InferenceError> { Ok(SVector::zeros()) }
//! }
//! let scene: Scene<2, 4> = Scene::new(Arm::new([1.5, 1.0])?, &[Circle::new(1.5, 1.0, 0.5)])?;
//! let sampler = armflow_core::Sampler::new(armflow_core::Solver::Euler, 2)?;
//! let mut c = Controller::new(&Still, &scene, sampler, Prng::seed_from_u64(7), Limits::default());
//! let out = c.tick()?;
//! assert!(scene.is_free(&out.q));
//! # Ok::<(), Box<dyn core::error::Error>>(())
//! ```
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod boot;
pub mod controller;
pub mod telemetry;
