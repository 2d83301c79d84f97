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
//! | [`capacity`] | the capacity sweep's curve (`bench/capacity.sh`; not part of `armflow plot`) |
//! | [`pose_loss`] | the pose loss's trade-off (`bench/pose-loss.sh`; not part of `armflow plot`) |
//! | [`sweep`] | reading a bench sweep's points, and the `main` of its figure examples |
//! | [`spatial`] figures | spatial arms: poses in 3-D from two views; joint-pair marginals, model against reference |
//!
//! For arms of more than two joints the C-space panels show joints 1 and 2; the free/obstacle
//! background is the slice with every other joint at 0.

mod canvas;
pub mod capacity;
mod figures;
mod loss;
pub mod pose_loss;
pub mod spatial;
pub mod sweep;

pub use figures::{FIELD_TIMES, SNAPSHOT_TIMES, nearest_snapshots};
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
    /// The caller's conditioning inputs the samples were drawn with.
    pub cond: &'a [f32],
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
    if let Some(spec) = f.scene.spatial() {
        return render_spatial(f, spec, dir);
    }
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

/// The reach figure (`armflow plot --goal`): a spatial arm's solutions for one goal drawn in
/// 3-D among the obstacles, the target marked (its frame's axes for a pose goal). Solutions
/// past eight are not drawn.
///
/// Errors when `scene` is not spatial, or on a drawing failure.
pub fn reach_figure(
    scene: &LoadedScene,
    goal: &armflow_core::reach::Goal,
    solutions: &[Vec<f32>],
    title: &str,
    path: &Path,
) -> Result<()> {
    let spec = scene.require_spatial("the reach figure")?;
    let poses: Vec<spatial::Pose> = solutions
        .iter()
        .map(|q| spatial::Pose::of(&*scene.check, q))
        .collect();
    let target = spatial::Target::of(goal);
    spatial::arm_poses(path, title, &poses, &spec.obstacles, Some(&target))
}

/// Rejection samples the pair-marginal figure compares the model's with.
const SPATIAL_REFERENCE: usize = 20_000;
/// Model samples the 3-D pose figure picks its poses from, in draw order.
const POSE_CANDIDATES: usize = 200;

/// The figures of a spatial arm: poses in 3-D, pair marginals, loss, free rate.
fn render_spatial(
    f: &Figures<'_>,
    spec: &armflow_scene_file::SpatialSpec,
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    use armflow_core::rng::{Prng, SeedableRng};
    let d = f.scene.joints();
    let check = &*f.scene.check;
    let mut written = Vec::new();
    let mut out = |name: &str| {
        let p = dir.join(name);
        written.push(p.clone());
        p
    };
    let solids = &spec.obstacles;
    // The first free and colliding samples, in draw order: what the model gives, unpicked.
    let (mut free, mut colliding) = (Vec::new(), Vec::new());
    for q in f.samples.chunks_exact(d).take(POSE_CANDIDATES) {
        let pose = spatial::Pose::of(check, q);
        if !pose.colliding {
            if free.len() < 6 {
                free.push(pose);
            }
        } else if colliding.len() < 2 {
            colliding.push(pose);
        }
    }
    free.extend(colliding);
    spatial::arm_poses(
        &out("1-arm-poses.png"),
        &format!("{}: model samples (blue free, red colliding)", f.scene.name),
        &free,
        solids,
        None,
    )?;
    let pb = crate::progress::bar(SPATIAL_REFERENCE as u64, "reference");
    let mut rng = Prng::seed_from_u64(crate::seeds::derive(
        f.seed,
        crate::seeds::Stream::Reference,
    ));
    let reference = crate::data::rejection_sample(
        check,
        SPATIAL_REFERENCE,
        &mut rng,
        crate::data::Rejection::default(),
        |i| pb.set_position(i as u64),
    )?;
    pb.finish_and_clear();
    spatial::pair_marginals(
        &out("2-pair-marginals.png"),
        &format!(
            "{}: pair marginals, model (upper) vs {} rejection samples (lower)",
            f.scene.name, SPATIAL_REFERENCE
        ),
        f.samples,
        &reference,
        d,
        &crate::evaluation::ranges(f.scene),
    )?;
    match f.loss {
        Some((l, source)) => loss::loss_curve(l, source, &out("4-loss.png"))?,
        None => eprintln!(
            "note: no loss CSV (give --loss, or put <weights>.loss.csv beside --weights); 4-loss.png skipped"
        ),
    }
    figures::free_rate_bars(f, &out("6-free-rate.png"))?;
    for p in &written {
        eprintln!("wrote {}", p.display());
    }
    Ok(written)
}
