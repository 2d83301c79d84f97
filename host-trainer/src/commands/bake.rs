//! `armflow bake`: replace a model's time embedding by a table for one solver grid, given or
//! chosen by measurement ([`crate::solver_choice`]).

use crate::cli::BakeArgs;
use crate::error::input;
use crate::scene::LoadedScene;
use crate::solver_choice::{CHOICE_SAMPLES, Choice, choose};
use crate::weights::LoadedWeights;
use anyhow::Result;
use armflow_core::{TimeConditioning, format};

/// What `bake` wrote.
pub struct Baked {
    /// The bytes of the baked file.
    pub bytes: Vec<u8>,
    /// The measurement the solver was chosen by (`None` when the arguments named it).
    pub choice: Option<Choice>,
}

/// Bakes `args.weights` for `args.solver` and `args.steps`, or for the solver a measurement on
/// `args.scene` chooses when they are absent, and writes the result atomically.
pub fn bake(args: &BakeArgs) -> Result<Baked> {
    let w = LoadedWeights::load(Some(&args.weights))?;
    if let TimeConditioning::Table { .. } = w.arch().time {
        return Err(input(format!(
            "{}: already baked; bake a model that embeds time (armflow train --no-bake)",
            w.name
        )));
    }
    let (solver, steps, choice) = match (args.solver, args.steps) {
        (Some(_), Some(0)) => return Err(input("--steps must be at least 1")),
        (Some(solver), Some(steps)) => (solver, steps, None),
        _ => {
            let scene = LoadedScene::load(args.scene.as_deref())?;
            let c = choose(&scene, &w, args.seed, CHOICE_SAMPLES)?;
            let (solver, steps) = c.solver();
            (solver, steps, Some(c))
        }
    };
    let (arch, params) = w
        .field
        .bake(solver, steps)
        .map_err(|e| input(format!("{}: {e}", w.name)))?;
    let bytes = format::encode(&arch, &params)?;
    crate::io::write_atomic(&args.out, &bytes)?;
    Ok(Baked { bytes, choice })
}

/// Runs `armflow bake`.
pub fn run(args: &BakeArgs) -> Result<()> {
    let b = bake(args)?;
    if let Some(c) = &b.choice {
        print!("{}", c.table());
    }
    println!("wrote {} ({} bytes)", args.out.display(), b.bytes.len());
    Ok(())
}
