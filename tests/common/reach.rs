//! The host side of the reach cross-checks (`tests/reach.rs`, `tests/firmware.rs`): pose and
//! position goals for the Panda at the shelf, and the solutions `armflow reach` keeps for them.

use armflow_core::reach::{GoalKind, Refine};
use armflow_trainer::cli::{GoalsArgs, ReachArgs};
use armflow_trainer::commands::reach::{reach, run_goals};
use std::path::{Path, PathBuf};

/// The Panda's scene.
pub const PANDA: &str = "scenes/panda-shelf.toml";
/// Its shipped goal-conditioned model (`tests/reach.rs` uses it; `tests/firmware.rs`, which
/// includes this file too, runs only the quantised copy).
#[allow(dead_code)]
pub const PANDA_POSE: &str = "weights/panda-shelf.pose.postcard";
/// The same model quantised (`armflow quantize --scene`): what the firmware links by default.
pub const PANDA_POSE_INT8: &str = "weights/panda-shelf.pose.int8.postcard";
/// Its shipped model conditioned on position goals (`tests/reach.rs`).
#[allow(dead_code)]
pub const PANDA_POSITION: &str = "weights/panda-shelf.position.postcard";
/// The same quantised.
pub const PANDA_POSITION_INT8: &str = "weights/panda-shelf.position.int8.postcard";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Writes `n` goals of `kind` for the Panda (`armflow goals --kind K --seed 9`) to `path`.
pub fn panda_goals(path: &Path, n: usize, kind: GoalKind) {
    run_goals(&GoalsArgs {
        scene: Some(root().join(PANDA)),
        n,
        kind,
        seed: 9,
        out: Some(path.to_path_buf()),
    })
    .unwrap();
}

/// The solutions `armflow reach` keeps for `goals` with the Panda model `weights` (or, with
/// `baseline`, from uniform starts) and the default budget: `(goal row, bits of each angle)`.
pub fn host_solutions(
    goals: &Path,
    weights: &str,
    baseline: bool,
    seed: u64,
) -> Vec<(usize, Vec<u32>)> {
    let args = ReachArgs {
        scene: Some(root().join(PANDA)),
        weights: Some(root().join(weights)),
        goals: goals.to_path_buf(),
        solutions: 8,
        draws: 16,
        iterations: 10,
        position_tolerance: 1e-3,
        rotation_tolerance: 1.0,
        damping: Refine::default().damping,
        max_step: Refine::default().max_step,
        baseline,
        out: None,
        seed,
        solver: None,
        steps: None,
        json: true,
    };
    let (_, kept) = reach(&args).unwrap();
    kept.into_iter()
        .map(|(row, q)| (row, q.iter().map(|v| v.to_bits()).collect()))
        .collect()
}
