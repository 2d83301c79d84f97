//! `armflow import-torch`: the seed's `PyTorch` model into the core's weight format.

use crate::cli::ImportTorchArgs;
use anyhow::Result;

/// Runs `armflow import-torch`: reads, converts, writes atomically, reports on stderr.
pub fn run(args: &ImportTorchArgs) -> Result<()> {
    let name = args.safetensors.display().to_string();
    let bytes = crate::io::read(&args.safetensors)?;
    let (arch, out) = crate::torch::import_to_weights(&bytes, &name)?;
    crate::io::write_atomic(&args.out, &out)?;
    eprintln!(
        "wrote {}: {} parameters, shape (D={}, F={}, C={}, E={}, L={}), {} bytes",
        args.out.display(),
        arch.param_count(),
        arch.joints,
        arch.input_width(),
        arch.channels,
        arch.time_dim(),
        arch.blocks,
        out.len()
    );
    Ok(())
}
