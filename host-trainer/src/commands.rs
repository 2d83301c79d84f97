//! One module per subcommand; each `run` takes the parsed arguments, writes its output and
//! returns errors for `main` to print.

pub mod bake;
pub mod check;
pub mod demo;
pub mod eval;
pub mod import_torch;
pub mod info;
pub mod plot;
pub mod sample;
pub mod train;
pub mod velocity;

use crate::error::input;
use crate::scene::LoadedScene;
use crate::weights::LoadedWeights;
use anyhow::Result;

/// Refuses a model and a scene whose joint counts differ.
pub fn check_joints(scene: &LoadedScene, weights: &LoadedWeights) -> Result<()> {
    if scene.joints() != weights.joints() {
        return Err(input(format!(
            "{} has {} joints but the model {} has {}",
            scene.name,
            scene.joints(),
            weights.name,
            weights.joints()
        )));
    }
    Ok(())
}
