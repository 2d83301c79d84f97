//! `armflow plot`: parses, loads the scene and the model once, draws the samples, renders.

use crate::cli::PlotArgs;
use crate::error::input;
use crate::plot::{Figures, parse_loss, read_loss, render_all};
use crate::scene::LoadedScene;
use crate::weights::{DEFAULT_LOSS, LoadedWeights, loss_path};
use anyhow::Result;
use std::path::{Path, PathBuf};

/// A training loss curve (`(step, loss)` points) and where it came from.
pub type LossCurve = (Vec<(f64, f64)>, String);

/// The loss curve to draw and its source: `--loss` when given, else `<weights>.loss.csv` when
/// it exists, else the built-in curve of the built-in weights.
pub fn loss_for(loss: Option<&Path>, weights: Option<&Path>) -> Result<Option<LossCurve>> {
    Ok(match (loss, weights) {
        (Some(p), _) => Some((read_loss(p)?, p.display().to_string())),
        (None, Some(w)) => {
            let p = loss_path(w);
            match p.exists() {
                true => Some((read_loss(&p)?, p.display().to_string())),
                false => None,
            }
        }
        (None, None) => {
            let name = "the shipped weights' training";
            Some((parse_loss(DEFAULT_LOSS, name)?, name.to_string()))
        }
    })
}

/// Renders the figures the arguments ask for; returns the files written.
pub fn render(args: &PlotArgs) -> Result<Vec<PathBuf>> {
    let scene = LoadedScene::load(args.scene.as_deref())?;
    let weights = LoadedWeights::load(args.model.weights.as_deref())?;
    weights.check_scene(&scene)?;
    if args.n == 0 {
        return Err(input("--n must be at least 1"));
    }
    let sampler = weights.sampler(args.model.solver, args.model.steps)?;
    let loss = loss_for(args.loss.as_deref(), args.model.weights.as_deref())?;
    let seed = args.model.seed;
    let cond = match &args.goal {
        Some(goal) => {
            scene.require_spatial("--goal")?;
            crate::commands::reach::takes_goals(&weights, goal.kind(), "--goal")?;
            crate::commands::reach::goal_cond(&weights, goal)?
        }
        None => weights.cond(crate::cli::Cond::values(&args.model.cond))?,
    };
    let samples = crate::sampling::draw(&weights, &sampler, &cond, args.n, seed)?;
    let figures = Figures {
        scene: &scene,
        weights: &weights,
        sampler: &sampler,
        cond: &cond,
        samples: &samples,
        seed,
        uniform_free_rate: crate::evaluation::uniform_free_rate(&scene, seed),
        loss: loss.as_ref().map(|(l, s)| (&l[..], s.as_str())),
    };
    let mut written = render_all(&figures, &args.out_dir)?;
    if let Some(goal) = &args.goal {
        let (r, kept) = crate::commands::reach::reach_one(&scene, &weights, sampler, goal, seed)?;
        let solutions: Vec<Vec<f32>> = kept.into_iter().map(|(_, q)| q).collect();
        let [x, y, z] = goal.point();
        let title = format!(
            "{}: {} solutions from {} model draws for the {} goal ({x:.2}, {y:.2}, {z:.2}) m, each refined and collision-free",
            scene.name,
            solutions.len(),
            r.draws,
            goal.kind().name(),
        );
        let path = args.out_dir.join("7-reach.png");
        crate::plot::reach_figure(&scene, goal, &solutions, &title, &path)?;
        eprintln!("wrote {}", path.display());
        written.push(path);
    }
    Ok(written)
}

/// Runs `armflow plot`.
pub fn run(args: &PlotArgs) -> Result<()> {
    render(args).map(|_| ())
}
