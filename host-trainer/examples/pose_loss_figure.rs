//! Draws the pose loss's trade-off from the results of `bench/pose-loss.sh`.
//!
//! `cargo run --release -p armflow-trainer --example pose_loss_figure -- [DIR] [OUT.png]`
//! (defaults: `target/pose-loss`, `bench/pose-loss.png`): valid draws against the kept
//! solutions' spread, and the drawn candidates' errors, for every complete point under `DIR`.

use armflow_trainer::plot::pose_loss::{read_loss_points, render_pose_loss};
use std::path::PathBuf;
use std::process::ExitCode;

/// The rotation weight of the sweep's main series (the CLI's default).
const SERIES: f64 = 0.05;

fn main() -> ExitCode {
    let mut args = std::env::args_os().skip(1);
    let dir = args
        .next()
        .map_or_else(|| PathBuf::from("target/pose-loss"), PathBuf::from);
    let out = args
        .next()
        .map_or_else(|| PathBuf::from("bench/pose-loss.png"), PathBuf::from);
    let result = read_loss_points(&dir).and_then(|points| {
        render_pose_loss(&points, SERIES, &out)?;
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
