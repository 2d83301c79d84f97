//! # armflow-trainer
//!
//! The host side of armflow: the `armflow` command line and the library behind it. Every
//! subcommand is a function in [`commands`] that a test can call; `main.rs` only parses.
//!
//! | module | holds |
//! |---|---|
//! | [`cli`] | the clap argument types of every subcommand |
//! | [`commands`] | one module per subcommand, each with a `run` function |
//! | [`error`] | the input-error marker that selects exit code 2 |
//! | [`scene`] | `SCENE.toml` parsing, validation and dispatch onto the core's `Scene<N, M>` |
//! | [`shapes`] | the supported model shapes: the one list to edit, and weight loading |
//! | [`weights`] | the shipped default weights, the placeholder generator, weight-file reading |
//! | [`data`] | rejection sampling of free configurations (for evaluation and training) |
//! | [`metrics`] | Wilson interval, 2-D histograms, total-variation distance, coverage |
//! | [`csv`] | reading and writing configuration CSV files |
//! | [`io`] | atomic file writes |
//! | [`progress`] | progress bars on stderr |
//! | [`torch`] | converting the seed's PyTorch `safetensors` into the core's format |
//! | [`plot`] | the PNG figures |
//! | [`seeds`] | deriving independent seeds from one user seed |
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::use_self, clippy::doc_markdown)]

pub mod cli;
pub mod commands;
pub mod csv;
pub mod data;
pub mod error;
pub mod io;
pub mod metrics;
pub mod plot;
pub mod progress;
pub mod scene;
pub mod seeds;
pub mod shapes;
pub mod torch;
pub mod weights;
