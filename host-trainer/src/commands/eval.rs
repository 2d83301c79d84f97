//! `armflow eval`: parses, loads the scene and the model once, evaluates, prints.

use crate::cli::EvalArgs;
use crate::evaluation::{Baseline, EvalReport, write_report};
use crate::scene::LoadedScene;
use crate::weights::LoadedWeights;
use anyhow::Result;
use std::time::Instant;

/// The evaluation the arguments describe.
pub fn evaluate(args: &EvalArgs) -> Result<EvalReport> {
    let scene = LoadedScene::load(args.scene.as_deref())?;
    let w = LoadedWeights::load(args.model.weights.as_deref())?;
    w.check_scene(&scene)?;
    if args.n == 0 {
        return Err(crate::error::input("--n must be at least 1"));
    }
    let sampler = w.sampler(args.model.solver, args.model.steps)?;
    let start = Instant::now();
    let cond = w.cond(crate::cli::Cond::values(&args.model.cond))?;
    let samples = crate::sampling::draw(&w, &sampler, &cond, args.n, args.model.seed)?;
    let seconds = start.elapsed().as_secs_f64();
    let baseline = Baseline::compute(&scene, args.model.seed)?;
    crate::evaluation::evaluate(&scene, &w, &sampler, &samples, seconds, &baseline)
}

/// Runs `armflow eval` to stdout.
pub fn run(args: &EvalArgs) -> Result<()> {
    let r = evaluate(args)?;
    let mut out = std::io::stdout().lock();
    write_report(&r, args.json, &mut out)
}
