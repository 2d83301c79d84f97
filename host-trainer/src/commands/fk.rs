//! `armflow fk`: the core's forward kinematics for configurations from a CSV, to cross-check
//! armflow against another stack.
//!
//! Without `--capsules`: `x,y,z,qx,qy,qz,qw`, the tool frame (the tip frame moved to the
//! scene's tool point) of each configuration. With it: `row,link,x0,y0,z0,x1,y1,z1,radius`,
//! every capsule in the world frame, `link` the URDF link's name in an imported scene and the
//! link index otherwise. Numbers are printed so they read back to the same `f32`.

use crate::cli::FkArgs;
use crate::scene::LoadedScene;
use anyhow::Result;
use std::io::Write;

/// Writes the tool frames (or, with `capsules`, every capsule) of the configurations `flat`.
pub fn write_fk(
    scene: &LoadedScene,
    flat: &[f32],
    capsules: bool,
    out: &mut dyn Write,
) -> Result<()> {
    let d = scene.joints();
    if capsules {
        writeln!(out, "row,link,x0,y0,z0,x1,y1,z1,radius")?;
    } else {
        writeln!(out, "x,y,z,qx,qy,qz,qw")?;
    }
    let name = |link: usize| match scene.spatial() {
        Some(s) => s.link_name(link),
        None => link.to_string(),
    };
    for (row, q) in flat.chunks_exact(d).enumerate() {
        if capsules {
            for c in scene.check.capsules(q) {
                let [x0, y0, z0] = c.a;
                let [x1, y1, z1] = c.b;
                writeln!(
                    out,
                    "{row},{},{x0:?},{y0:?},{z0:?},{x1:?},{y1:?},{z1:?},{:?}",
                    name(c.link),
                    c.radius
                )?;
            }
        } else {
            let ([x, y, z], [qx, qy, qz, qw]) = scene.check.tool_pose(q);
            writeln!(out, "{x:?},{y:?},{z:?},{qx:?},{qy:?},{qz:?},{qw:?}")?;
        }
    }
    Ok(())
}

/// Runs `armflow fk` with output to `out`.
pub fn run_to(args: &FkArgs, out: &mut dyn Write) -> Result<()> {
    let scene = LoadedScene::load(args.scene.as_deref())?;
    let flat = crate::csv::read_configs_from(args.input.as_deref(), scene.joints())?;
    write_fk(&scene, &flat, args.capsules, out)
}

/// Runs `armflow fk` to stdout.
pub fn run(args: &FkArgs) -> Result<()> {
    crate::io::to_stdout(|out| run_to(args, out))
}
