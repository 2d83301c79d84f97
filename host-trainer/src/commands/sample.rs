//! `armflow sample`: configurations from the core's sampler, as CSV.

use crate::cli::SampleArgs;
use crate::sampling::draw;
use crate::weights::LoadedWeights;
use anyhow::Result;
use std::io::Write;

/// Writes the samples the arguments ask for to `out` (CSV with a `theta1,...` header).
pub fn run_to(args: &SampleArgs, out: &mut dyn Write) -> Result<()> {
    let w = LoadedWeights::load(args.model.weights.as_deref())?;
    let sampler = w.sampler(args.model.solver, args.model.steps)?;
    let cond = w.cond(crate::cli::Cond::values(&args.model.cond))?;
    let flat = match &args.screen {
        None => draw(&w, &sampler, &cond, args.n, args.model.seed)?,
        Some(path) => {
            let screen = crate::screen::LoadedScreen::load(path)?;
            screen.check_weights(&w)?;
            crate::screen::draw_screened(&w, &sampler, &cond, &screen, args.n, args.model.seed)?.q
        }
    };
    let d = w.joints();
    crate::csv::write_rows(out, &crate::csv::header("theta", d), &flat, d)
}

/// Runs `armflow sample`: to `--out` atomically, or to stdout.
pub fn run(args: &SampleArgs) -> Result<()> {
    match &args.out {
        Some(path) => crate::io::write_atomic_with(path, |w| run_to(args, w)),
        None => {
            let stdout = std::io::stdout();
            let mut lock = std::io::BufWriter::new(stdout.lock());
            run_to(args, &mut lock)?;
            lock.flush()?;
            Ok(())
        }
    }
}
