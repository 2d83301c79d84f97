//! `armflow import-torch`: the seed's `PyTorch` model into the core's weight format.

use crate::cli::ImportTorchArgs;
use crate::shapes::{self, Shape};
use anyhow::Result;

/// Runs `armflow import-torch`: reads, converts, writes atomically, reports on stderr.
pub fn run(args: &ImportTorchArgs) -> Result<()> {
    let name = args.safetensors.display().to_string();
    let bytes = crate::io::read(&args.safetensors)?;
    let (arch, out) = crate::torch::import_to_weights(&bytes, &name)?;
    crate::io::write_atomic(&args.out, &out)?;
    let shape = Shape::of(&arch);
    eprintln!(
        "wrote {}: {} parameters, shape {shape}, {} bytes",
        args.out.display(),
        arch.param_count(),
        out.len()
    );
    if !shapes::is_supported(shape) {
        eprintln!(
            "note: shape {shape} is not in this build's supported list ({}); add it in host-trainer/src/shapes.rs to sample with it",
            shapes::supported_list()
        );
    }
    Ok(())
}
