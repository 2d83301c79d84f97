//! `armflow eval`: parses, loads the scene and the model once, evaluates (with one sampling
//! seed, or with each of `--seeds` and their summary), prints.

use crate::cli::EvalArgs;
use crate::evaluation::{self, EvalReport, SeedSummary, write_report, write_seed_summary};
use crate::scene::LoadedScene;
use crate::weights::LoadedWeights;
use anyhow::Result;

/// The evaluation the arguments describe, with `--seed`.
pub fn evaluate(args: &EvalArgs) -> Result<EvalReport> {
    let mut runs = evaluate_seeds(args, &[args.model.seed])?;
    Ok(runs.remove(0))
}

/// The evaluation the arguments describe, once with each of `seeds` (the scene and the model
/// loaded once).
pub fn evaluate_seeds(args: &EvalArgs, seeds: &[u64]) -> Result<Vec<EvalReport>> {
    let scene = LoadedScene::load(args.scene.as_deref())?;
    let w = LoadedWeights::load(args.model.weights.as_deref())?;
    w.check_scene(&scene)?;
    if args.n == 0 {
        return Err(crate::error::input("--n must be at least 1"));
    }
    let sampler = w.sampler(args.model.solver, args.model.steps)?;
    let cond = w.cond(crate::cli::Cond::values(&args.model.cond))?;
    let screen = match &args.screen {
        None => None,
        Some(path) => {
            let mut s = crate::screen::LoadedScreen::load(path)?;
            s.check_weights(&w)?;
            if let Some(p) = args.threshold {
                s = s.with_threshold(p)?;
            }
            Some(s)
        }
    };
    let (runs, _) =
        evaluation::evaluate_seeds(&scene, &w, &sampler, &cond, args.n, seeds, screen.as_ref())?;
    Ok(runs)
}

/// Runs `armflow eval` to stdout.
pub fn run(args: &EvalArgs) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match &args.seeds {
        Some(seeds) => {
            let summary = SeedSummary::of(evaluate_seeds(args, seeds)?);
            write_seed_summary(&summary, args.json, &mut out)
        }
        None => write_report(&evaluate(args)?, args.json, &mut out),
    }
}
