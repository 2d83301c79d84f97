//! Draws the pose loss's trade-off from the results of `bench/pose-loss.sh`.
//!
//! `cargo run --release -p armflow-trainer --example pose_loss_figure -- [DIR] [OUT.png]`
//! (defaults: `target/pose-loss`, `bench/pose-loss.png`): valid draws against the kept
//! solutions' spread, and the drawn candidates' errors, for every complete point under `DIR`.

use armflow_trainer::plot::pose_loss::{read_loss_points, render_pose_loss};
use armflow_trainer::plot::sweep::figure_main;
use std::process::ExitCode;

/// The rotation weight of the sweep's main series (the CLI's default).
const SERIES: f64 = 0.05;

fn main() -> ExitCode {
    figure_main("target/pose-loss", "bench/pose-loss.png", |dir, out| {
        let points = read_loss_points(dir)?;
        render_pose_loss(&points, SERIES, out)?;
        Ok(points.len())
    })
}
