//! Draws the capacity curve from the results of `bench/capacity.sh`.
//!
//! `cargo run --release -p armflow-trainer --example capacity_figure -- [DIR] [OUT.png]`
//! (defaults: `target/capacity`, `bench/capacity.png`): free rate and TV above its floor at 8
//! network evaluations against parameters, for every complete point under `DIR`.

use armflow_trainer::plot::capacity::{read_points, render_capacity};
use std::path::PathBuf;
use std::process::ExitCode;

/// The sweep's base setting off which the width series runs: 3 blocks, 200k
/// configurations, 20k steps.
const BASE: [u64; 3] = [3, 200_000, 20_000];

fn main() -> ExitCode {
    let mut args = std::env::args_os().skip(1);
    let dir = args
        .next()
        .map_or_else(|| PathBuf::from("target/capacity"), PathBuf::from);
    let out = args
        .next()
        .map_or_else(|| PathBuf::from("bench/capacity.png"), PathBuf::from);
    let result = read_points(&dir).and_then(|points| {
        render_capacity(&points, 8, BASE, &out)?;
        Ok(points.len())
    });
    match result {
        Ok(n) => {
            println!("wrote {} ({n} points)", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
