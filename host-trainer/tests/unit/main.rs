//! The unit tests of `armflow-trainer`: one module per library module, named after it
//! (`train_net` tests `train::net`), each exercising the library through its public API.
//!
//! They live here, in one integration-test crate, rather than in `#[cfg(test)]` modules inside
//! `src/`, so that `cargo test` compiles the library once (the build every integration test,
//! the `armflow` binary and this crate link) instead of a second time as its own unit-test
//! harness; `Cargo.toml` sets `test = false` on the library and the binary for that reason.
//! One crate rather than one per module links the library, and compiles the shared test
//! helpers, once.

/// The scratch folders the command-line suites use (`scratch`); running the binary is theirs.
#[path = "../common/mod.rs"]
#[allow(dead_code)]
mod common;

mod batch;
mod commands_check;
mod commands_fk;
mod components;
mod csv;
mod data;
mod error;
mod io;
mod margin_choice;
mod metrics;
mod pairs;
mod plot_figures;
mod plot_loss;
mod plot_pose_loss;
mod plot_spatial;
mod reflow;
mod sampling;
mod scene;
mod screen;
mod seeds;
mod solver_choice;
mod torch;
mod train;
mod train_adamw;
mod train_field;
mod train_net;
mod train_pairing;
mod train_pose_loss;
mod train_recipe;
mod weights;
