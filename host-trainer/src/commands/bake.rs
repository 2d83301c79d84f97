//! `armflow bake`: replace a model's time embedding by a table for one solver grid.

use crate::cli::BakeArgs;
use crate::error::input;
use crate::weights::LoadedWeights;
use anyhow::Result;
use armflow_core::{TimeConditioning, format};

/// Bakes `args.weights` for `args.solver` and `args.steps` and writes the result atomically;
/// returns the bytes written.
pub fn bake(args: &BakeArgs) -> Result<Vec<u8>> {
    let w = LoadedWeights::load(Some(&args.weights))?;
    if let TimeConditioning::Table { .. } = w.arch().time {
        return Err(input(format!(
            "{}: already baked; bake a model that embeds time (armflow train --no-bake)",
            w.name
        )));
    }
    if args.steps == 0 {
        return Err(input("--steps must be at least 1"));
    }
    let (arch, params) = w
        .field
        .bake(args.solver, args.steps)
        .map_err(|e| input(format!("{}: {e}", w.name)))?;
    let bytes = format::encode(&arch, &params)?;
    crate::io::write_atomic(&args.out, &bytes)?;
    Ok(bytes)
}

/// Runs `armflow bake`.
pub fn run(args: &BakeArgs) -> Result<()> {
    let bytes = bake(args)?;
    println!("wrote {} ({} bytes)", args.out.display(), bytes.len());
    Ok(())
}
