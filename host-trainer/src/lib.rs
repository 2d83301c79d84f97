//! # armflow-trainer
//!
//! The host side of armflow: the `armflow` command line and the library behind it. Every
//! subcommand is a function in [`commands`] that a test can call; `main.rs` only parses.
//!
//! | module | holds |
//! |---|---|
//! | [`batch`] | batched sampling: the core's block integrator on the CPU's widest vectors |
//! | [`cli`] | the clap argument types of every subcommand |
//! | [`commands`] | one module per subcommand, each with a `run` function |
//! | [`error`] | the input-error marker that selects exit code 2 |
//! | [`evaluation`] | free rate, TV and coverage against a baseline computed once per scene |
//! | [`scene`] | `SCENE.toml` parsing, validation and dispatch onto the core's `Scene<N, M>` |
//! | [`model`] | a loaded model of any shape behind one trait, chosen by its joint count |
//! | [`weights`] | the shipped default weights, the placeholder generator, weight-file reading |
//! | [`data`] | rejection sampling of free configurations (for evaluation and training) |
//! | [`margin_choice`] | the training data's clearance margin, chosen on held-out data |
//! | [`metrics`] | Wilson interval, 2-D histograms, total-variation distance, coverage |
//! | [`components`] | finding the mixture components of the free space: pieces, k-means |
//! | [`csv`] | reading and writing configuration CSV files |
//! | [`io`] | atomic file writes |
//! | [`progress`] | progress bars on stderr |
//! | [`published`] | the seed write-up's published figures, quoted beside armflow's |
//! | [`reflow`] | a training coupling made by a trained teacher model, for few-step students |
//! | [`quantize`] | post-training quantisation into the core's integer model, and loading it |
//! | [`sampling`] | drawing many configurations through the core's sampler, on every core |
//! | [`screen`] | collision screens: loading a screen file, screened draws in batches |
//! | [`torch`] | converting the seed's `PyTorch` `safetensors` into the core's format |
//! | [`train`] | conditional flow matching: the recipe, OT pairing, the network and its gradient (and the block variants measured before the core holds them), `AdamW`, the training loop, a trained network sampled as it is |
//! | [`plot`] | the PNG figures |
//! | [`seeds`] | deriving independent seeds from one user seed |
//! | [`solver_choice`] | a model's default solver, chosen by measuring every candidate |
//!
//! Adding a subcommand takes one variant in [`cli::Command`] with its `Args`
//! struct, one module with a `run` function, and one arm in `main.rs`.
//!
//! ## Example
//! ```
//! use armflow_core::rng::{Prng, SeedableRng};
//! use armflow_trainer::{data, scene::LoadedScene};
//! let text = "[arm]\nlinks = [1.5, 1.0]\n[[obstacles]]\ncenter = [2.0, 0.0]\nradius = 0.3\n";
//! let scene = LoadedScene::from_text(text, "doc.toml")?;
//! assert!(!scene.check.is_free(&[0.0, 0.0])); // straight along +x, through the circle
//! let free = data::rejection_sample(&*scene.check, 100, &mut Prng::seed_from_u64(1),
//!     data::Rejection::default(), |_| {})?;
//! assert!(free.chunks(2).all(|q| scene.check.is_free(q)));
//! # Ok::<(), anyhow::Error>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::use_self, clippy::doc_markdown)]

pub mod batch;
pub mod cli;
pub mod commands;
pub mod components;
pub mod csv;
pub mod data;
pub mod error;
pub mod evaluation;
pub mod io;
pub mod margin_choice;
pub mod metrics;
pub mod model;
pub mod pairs;
pub mod plot;
pub mod progress;
pub mod published;
pub mod quantize;
pub mod reflow;
pub mod sampling;
pub mod scene;
pub mod screen;
pub mod seeds;
pub mod solver_choice;
pub mod torch;
pub mod train;
pub mod weights;
