//! The PNG figures of `armflow plot`, drawn with plotters' bitmap backend and a `DejaVu` Sans font
//! shipped in the `dejavu` crate (no system fonts needed).
//!
//! | file | shows |
//! |---|---|
//! | `1-workspace-cspace.png` | the arm among its obstacles with sample poses, beside the C-space |
//! | `2-transport.png` | samples along the ODE at t = 0, 0.1, 0.25, 0.5, 0.75, 1 |
//! | `3-velocity.png` | the learned velocity field at t = 0, 0.25, 0.5, 0.75 (or the nearest table times) |
//! | `4-loss.png` | the training loss (when a loss CSV is found) |
//! | `5-collisions.png` | free and colliding samples in C-space, colliding poses in the workspace |
//! | `6-free-rate.png` | uniform versus model free rate, beside the seed's published figures |
//!
//! For arms of more than two joints the C-space panels show joints 1 and 2; the free/obstacle
//! background is the slice with every other joint at 0.

mod canvas;
mod figures;
mod loss;

pub use figures::{FIELD_TIMES, SNAPSHOT_TIMES};
pub use loss::{parse_loss, read_loss};

use crate::error::input;
use crate::scene::LoadedScene;
use crate::weights::LoadedWeights;
use anyhow::Result;
use armflow_core::Sampler;
use std::path::{Path, PathBuf};

/// Everything the figures are drawn from, loaded and computed by the caller once.
pub struct Figures<'a> {
    /// The scene.
    pub scene: &'a LoadedScene,
    /// The model.
    pub weights: &'a LoadedWeights,
    /// The sampler the samples were drawn with.
    pub sampler: &'a Sampler,
    /// The model's samples, flat (`n * D`).
    pub samples: &'a [f32],
    /// The seed the samples were drawn with (the transport figure draws its own from it).
    pub seed: u64,
    /// The uniform sampler's free rate on the scene (an evaluation baseline's).
    pub uniform_free_rate: f64,
    /// The training loss curve and where it came from, when there is one.
    pub loss: Option<(&'a [(f64, f64)], &'a str)>,
}

/// Cells per axis of the C-space background grid.
const GRID: usize = 256;

/// Renders every figure into `dir` (created if missing); returns the files written.
pub fn render_all(f: &Figures<'_>, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)
        .map_err(|e| input(format!("{}: cannot create directory: {e}", dir.display())))?;
    let grid = cspace_grid(f.scene, GRID);
    let bg = Background {
        grid: &grid,
        res: GRID,
    };
    let mut written = Vec::new();
    let mut out = |name: &str| {
        let p = dir.join(name);
        written.push(p.clone());
        p
    };
    figures::workspace_and_cspace(f, &bg, &out("1-workspace-cspace.png"))?;
    figures::transport(f, &bg, &out("2-transport.png"))?;
    figures::velocity(f, &bg, &out("3-velocity.png"))?;
    match f.loss {
        Some((l, source)) => loss::loss_curve(l, source, &out("4-loss.png"))?,
        None => eprintln!(
            "note: no loss CSV (give --loss, or put <weights>.loss.csv beside --weights); 4-loss.png skipped"
        ),
    }
    figures::collisions(f, &bg, &out("5-collisions.png"))?;
    figures::free_rate_bars(f, &out("6-free-rate.png"))?;
    for p in &written {
        eprintln!("wrote {}", p.display());
    }
    Ok(written)
}

use canvas::{Background, cspace_grid};
