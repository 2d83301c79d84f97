//! `armflow import-urdf`: a robot's URDF as a spatial scene (the `armflow-urdf` crate does the
//! work), written atomically, with a one-line summary.

use crate::cli::ImportUrdfArgs;
use crate::error::input;
use anyhow::Result;
use armflow_urdf::{Import, Options, import};
use std::io::Write;

/// The import `args` ask for.
pub fn options(args: &ImportUrdfArgs) -> Options {
    Options {
        packages: args.packages.iter().cloned().collect(),
        srdf: args.srdf.clone(),
        tool: args.tool,
        capsules_per_link: usize::from(args.capsules_per_link),
        ..Options::new(&args.urdf, &args.base_link, &args.tip_link)
    }
}

/// One line about an import: joints, links, capsules, their volume against the hulls.
pub fn summary(imported: &Import, out: &std::path::Path, seconds: f64) -> String {
    let caps: usize = imported.bodies.iter().map(|b| b.capsules.len()).sum();
    let volume: f64 = imported.bodies.iter().map(|b| b.volume()).sum();
    let hull: f64 = imported
        .bodies
        .iter()
        .map(|b| b.hull_volume + b.primitive_volume)
        .sum();
    format!(
        "wrote {}: {} joints, {} links, {caps} capsules, {:.2}x the convex hulls' volume, {} skipped pairs ({seconds:.2} s)",
        out.display(),
        imported.spec.joints(),
        imported.spec.links(),
        volume / hull.max(f64::MIN_POSITIVE),
        imported.spec.skip.len(),
    )
}

/// Runs `armflow import-urdf`: nothing is written unless the whole import succeeds.
pub fn run(args: &ImportUrdfArgs) -> Result<()> {
    let start = std::time::Instant::now();
    let imported = import(&options(args)).map_err(|e| input(e.to_string()))?;
    crate::io::write_atomic(&args.out, imported.scene.as_bytes())?;
    let line = summary(&imported, &args.out, start.elapsed().as_secs_f64());
    writeln!(std::io::stderr(), "{line}")?;
    Ok(())
}
