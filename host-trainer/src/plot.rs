//! The PNG figures.

use crate::cli::PlotArgs;
use anyhow::Result;

/// Renders every figure for the arguments.
pub fn render_all(_args: &PlotArgs) -> Result<()> {
    Ok(())
}
