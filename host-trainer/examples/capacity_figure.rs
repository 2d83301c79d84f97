//! Draws the capacity curve from the results of `bench/capacity.sh`.
//!
//! `cargo run --release -p armflow-trainer --example capacity_figure -- [DIR] [OUT.png]`
//! (defaults: `target/capacity`, `bench/capacity.png`): free rate and TV above its floor at 8
//! network evaluations against parameters, for every complete point under `DIR`.

use armflow_trainer::plot::capacity::{read_points, render_capacity};
use armflow_trainer::plot::sweep::figure_main;
use std::process::ExitCode;

/// The sweep's base setting off which the width series runs: 3 blocks, 200k
/// configurations, 20k steps.
const BASE: [u64; 3] = [3, 200_000, 20_000];

fn main() -> ExitCode {
    figure_main("target/capacity", "bench/capacity.png", |dir, out| {
        let points = read_points(dir)?;
        render_capacity(&points, 8, BASE, out)?;
        Ok(points.len())
    })
}
