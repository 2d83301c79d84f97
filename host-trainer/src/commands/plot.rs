//! `armflow plot`: the PNG figures.

use crate::cli::PlotArgs;
use anyhow::Result;

/// Runs `armflow plot`.
pub fn run(args: &PlotArgs) -> Result<()> {
    crate::plot::render_all(args).map(|_| ())
}
