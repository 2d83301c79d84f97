//! `armflow check`: the core's collision test and clearance for configurations from a CSV.

use crate::cli::CheckArgs;
use crate::scene::LoadedScene;
use anyhow::Result;
use std::io::Write;

/// Writes `free,clearance` and one line per configuration of `flat`; a spatial scene adds a
/// `contact` column naming what a colliding configuration hits first (empty when free).
pub fn write_checks(scene: &LoadedScene, flat: &[f32], out: &mut dyn Write) -> Result<()> {
    let spatial = scene.spatial().is_some();
    writeln!(
        out,
        "free,clearance{}",
        if spatial { ",contact" } else { "" }
    )?;
    for q in flat.chunks_exact(scene.joints()) {
        let free = u8::from(scene.check.is_free(q));
        write!(out, "{free},{:e}", scene.check.clearance(q))?;
        if spatial {
            let hit = scene.check.contact(q).map(|h| h.to_string());
            write!(out, ",{}", hit.unwrap_or_default())?;
        }
        writeln!(out)?;
    }
    Ok(())
}

/// Runs `armflow check` with output to `out`.
pub fn run_to(args: &CheckArgs, out: &mut dyn Write) -> Result<()> {
    let scene = LoadedScene::load(args.scene.as_deref())?;
    let flat = crate::csv::read_configs_from(args.input.as_deref(), scene.joints())?;
    write_checks(&scene, &flat, out)
}

/// Runs `armflow check` to stdout.
pub fn run(args: &CheckArgs) -> Result<()> {
    crate::io::to_stdout(|out| run_to(args, out))
}
