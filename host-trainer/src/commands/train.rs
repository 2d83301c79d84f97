//! `armflow train`: rejection-sample data, train, bake the time table, export.

use crate::cli::{AUTO_COMPONENTS, AUTO_METHOD, ComponentCount, TrainArgs};
use crate::components;
use crate::data::{self, Rejection};
use crate::error::input;
use crate::progress;
use crate::scene::LoadedScene;
use crate::seeds::{Stream, derive};
use crate::solver_choice;
use crate::train::{self, Preset, Recipe};
use crate::train::{GoalData, Mixture};
use anyhow::{Context, Result};
use armflow_core::reach::{Goal, GoalEncoding, GoalKind, ReachError};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{Solver, format};
use std::path::PathBuf;
use std::time::Instant;

/// What a training run reports (the `--json` object).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Report {
    /// Optimiser steps run.
    pub steps: usize,
    /// Mean loss over the last logged stretch of steps.
    pub final_loss: f32,
    /// Wall time of the whole command.
    pub wall_seconds: f64,
    /// Training configurations.
    pub data: usize,
    /// Parameters in the exported file.
    pub params: usize,
    /// Bytes of the exported file.
    pub weight_bytes: usize,
    /// Where the weights went.
    pub out: PathBuf,
    /// Where the loss curve went.
    pub loss_csv: PathBuf,
    /// Components in the exported table (0: none).
    pub components: usize,
    /// How they were found.
    pub component_method: Option<&'static str>,
    /// Connected pieces the neighbourhood graph showed.
    pub pieces: Option<usize>,
    /// Where the quantised model went (`--int8`).
    pub int8: Option<PathBuf>,
    /// The clearance margin of the training data.
    pub margin: f32,
    /// The measurement the margin was chosen by (absent when `--margin` named it).
    pub margin_choice: Option<crate::margin_choice::MarginChoice>,
    /// The measurement the baked solver was chosen by (absent when the arguments named it).
    pub solver_choice: Option<solver_choice::Choice>,
    /// The loss on configurations training never saw, beside the training loss (`--held-out`).
    pub held_out: Option<train::HeldOut>,
    /// The coupling the model trained on (`--reflow`).
    pub reflow: Option<crate::reflow::Report>,
    /// The pose loss's weight and its rotation weight (`--pose-loss`, `--pose-rotation`;
    /// absent without one).
    pub pose_loss: Option<[f32; 2]>,
}

/// Refuses `--goal` where it cannot apply: a planar scene, or explicit components.
fn check_goal_args(args: &TrainArgs, scene: &LoadedScene, kind: GoalKind) -> Result<()> {
    scene.require_spatial(&format!("--goal {}", kind.name()))?;
    if args.components != ComponentCount::Auto {
        return Err(input(
            "--components with --goal: a goal-conditioned model starts from one Gaussian",
        ));
    }
    Ok(())
}

/// Refuses `--reflow` before any work where it cannot apply: explicit components (the
/// coupling starts from the teacher's one Gaussian), a teacher of another goal kind or with a
/// component table, one whose solver cannot take `--reflow-steps` Euler steps.
fn check_reflow_args(args: &TrainArgs, teacher: &crate::weights::LoadedWeights) -> Result<()> {
    if let ComponentCount::Count(k) = args.components
        && k > 1
    {
        return Err(input(format!(
            "--components {k} with --reflow: a reflowed model starts from one Gaussian, as its teacher"
        )));
    }
    let arch = teacher.arch();
    let kind = |k: Option<GoalKind>| k.map_or("no goal", GoalKind::name);
    let (has, wants) = (arch.goal.map(|g| g.kind), args.goal);
    if has != wants {
        return Err(input(format!(
            "--reflow {}: the teacher is conditioned on {} but the student on {}",
            teacher.name,
            kind(has),
            kind(wants)
        )));
    }
    if arch.components > 0 {
        return Err(input(format!(
            "--reflow {}: the teacher has a component table; reflow takes a one-Gaussian teacher",
            teacher.name
        )));
    }
    teacher.sampler(Some(Solver::Euler), Some(args.reflow_steps))?;
    Ok(())
}

/// The goals the configurations `data` (flat angles) reach, encoded for `kind`: positions from
/// the arm's base, divided by the farthest tool point's distance from it.
pub fn goal_data(scene: &LoadedScene, data: &[f32], kind: GoalKind) -> Result<GoalData> {
    let d = scene.joints();
    let base = scene.check.points(&vec![0.0; d])[0];
    let poses: Vec<_> = data
        .chunks_exact(d)
        .map(|q| scene.check.tool_pose(q))
        .collect();
    let dist = |p: [f32; 3]| {
        let v: f32 = (0..3).map(|i| (p[i] - base[i]).powi(2)).sum();
        v.sqrt()
    };
    let reach = poses
        .iter()
        .map(|(p, _)| dist(*p))
        .fold(f32::MIN_POSITIVE, f32::max);
    let encoding = GoalEncoding { kind, base, reach };
    let bad = |e: ReachError| {
        input(format!(
            "{}: a training configuration's goal: {e}",
            scene.name
        ))
    };
    let goals = goals_of(&poses, kind).map_err(bad)?;
    let cond = encode_goals(&goals, &encoding).map_err(bad)?;
    Ok(GoalData {
        encoding,
        cond,
        goals,
    })
}

/// The tool goals `poses` (a tool point and an orientation each, as
/// [`DynCheck::tool_pose`](crate::scene::DynCheck::tool_pose) gives them) encoded as `encoding`
/// says: one row of [`GoalKind::encoded_width`] values per pose, flat (a position goal takes
/// the point alone). What training pairs its configurations with and what quantisation
/// calibrates on.
///
/// # Errors
/// The core's [`ReachError`] for a pose that is not a goal (a non-finite value, a quaternion
/// off unit length).
pub fn encode_poses(
    poses: &[([f32; 3], [f32; 4])],
    encoding: &GoalEncoding,
) -> Result<Vec<f32>, ReachError> {
    encode_goals(&goals_of(poses, encoding.kind)?, encoding)
}

/// The goals of `kind` at the tool poses `poses`.
fn goals_of(poses: &[([f32; 3], [f32; 4])], kind: GoalKind) -> Result<Vec<Goal>, ReachError> {
    poses
        .iter()
        .map(|(p, r)| match kind {
            GoalKind::Pose => Goal::pose(*p, *r),
            GoalKind::Position => Goal::position(*p),
        })
        .collect()
}

/// `goals` encoded as `encoding` says, one row each, flat.
fn encode_goals(goals: &[Goal], encoding: &GoalEncoding) -> Result<Vec<f32>, ReachError> {
    let w = encoding.kind.encoded_width();
    let mut cond = vec![0.0f32; goals.len() * w];
    for (goal, row) in goals.iter().zip(cond.chunks_exact_mut(w)) {
        encoding.encode(goal, row)?;
    }
    Ok(cond)
}

/// The default solver of a goal-conditioned model (its table is baked on [`DEFAULT_SOLVER`]'s
/// grid, which holds this one's times).
pub const GOAL_DEFAULT_SOLVER: (Solver, u32) = (Solver::Euler, 2);

/// Whether the arguments name the solver or its steps (`--one-step` names Euler x 1).
fn measure_given(args: &TrainArgs) -> bool {
    args.solver.is_some() || args.sample_steps.is_some() || args.one_step
}

/// The solver a table is baked for when only one of `--solver` and `--sample-steps` is given.
pub const DEFAULT_SOLVER: (Solver, u32) = (Solver::Midpoint, 4);

/// The recipe `args` ask for, on an arm whose defaults are `preset`.
pub fn recipe(args: &TrainArgs, preset: Preset) -> Result<Recipe> {
    if !(args.lr.is_finite() && args.lr > 0.0) {
        return Err(input(format!(
            "--lr must be positive and finite, got {}",
            args.lr
        )));
    }
    if let Some(m) = args.margin.filter(|m| !(m.is_finite() && *m >= 0.0)) {
        return Err(input(format!("--margin must be zero or positive, got {m}")));
    }
    if !(args.spread.is_finite() && args.spread > 0.0) {
        return Err(input(format!(
            "--spread must be positive and finite, got {}",
            args.spread
        )));
    }
    if args.data == Some(0) {
        return Err(input("--data must be at least 1"));
    }
    if args.sample_steps == Some(0) {
        return Err(input("--sample-steps must be at least 1"));
    }
    if args.one_step
        && (args.solver.is_some_and(|s| s != Solver::Euler)
            || args.sample_steps.is_some_and(|k| k != 1))
    {
        return Err(input(
            "--one-step trains for one Euler step: --solver euler --sample-steps 1 or neither",
        ));
    }
    if args.one_step && args.no_bake {
        return Err(input(
            "--one-step with --no-bake: a one-step model is baked for Euler x 1",
        ));
    }
    Ok(Recipe {
        channels: args.channels.unwrap_or(preset.channels),
        mixture_channels: args.channels.unwrap_or(preset.mixture_channels),
        blocks: args.blocks,
        steps: args.steps.unwrap_or(preset.steps),
        batch: args.batch,
        lr: args.lr,
        ot_chunk: args.ot_chunk,
        solver: match args.one_step {
            true => Solver::Euler,
            false => args.solver.unwrap_or(DEFAULT_SOLVER.0),
        },
        solver_steps: match args.one_step {
            true => 1,
            false => args.sample_steps.unwrap_or(DEFAULT_SOLVER.1),
        },
        seed: derive(args.seed, Stream::Train),
        held_out: args.held_out,
        one_step: args.one_step,
        pose_loss: args.pose_loss,
        pose_rotation: args.pose_rotation,
        ..Recipe::default()
    })
}

/// Everything a training run of `args` trains on, made before the network is trained: the
/// scene, the recipe, the data (and their latent), the component table, the goals, a reflow's
/// coupling.
pub struct Prepared {
    /// The scene trained on.
    pub scene: LoadedScene,
    /// The recipe, the scene's limits in it.
    pub recipe: Recipe,
    /// The configurations in training coordinates (a reflow's coupled ends, when one is
    /// asked for).
    pub latent: Vec<f32>,
    /// The clearance margin the data keep, and how it was chosen.
    pub margin: (f32, Option<crate::margin_choice::MarginChoice>),
    /// The component method and the partition it found (when more than one was asked for).
    pub partition: (components::Method, Option<components::Partition>),
    /// The mixture table trained with (none for one Gaussian).
    pub mixture: Option<Mixture>,
    /// Each configuration's goal, for a goal-conditioned model.
    pub goal: Option<GoalData>,
    /// A reflow's coupling.
    pub coupling: Option<crate::reflow::Coupling>,
}

impl Prepared {
    /// Configurations trained on (the latent's rows beside those held out).
    pub fn n_data(&self) -> usize {
        self.latent.len() / self.scene.joints() - self.recipe.held_out
    }

    /// What [`train::train`] is given.
    pub fn given(&self) -> train::Given<'_> {
        train::Given {
            mixture: self.mixture.as_ref(),
            goal: self.goal.as_ref(),
            starts: self.coupling.as_ref().map(|c| c.starts.as_slice()),
            poses: self.goal.as_ref().map(|g| train::Poses {
                check: &*self.scene.check,
                goals: &g.goals,
            }),
        }
    }
}

/// Trains, writes the weights and the loss curve (each atomically), and returns the report.
pub fn train_to_files(args: &TrainArgs) -> Result<Report> {
    let start = Instant::now();
    let p = prepare(args)?;
    let recipe = &p.recipe;
    let pairing = progress::bar((p.latent.len() / p.scene.joints()) as u64, "OT pairing");
    let steps = progress::bar(recipe.steps as u64, "training");
    let trained = train::train(
        &p.latent,
        p.scene.joints(),
        recipe,
        p.given(),
        |k| pairing.set_position(k as u64),
        |step, loss| {
            steps.set_position(step as u64);
            steps.set_message(format!("loss {loss:.4}"));
        },
    )?;
    pairing.finish_and_clear();
    steps.finish_and_clear();

    let final_loss = trained.loss.last().map_or(f32::NAN, |l| l.1);
    let held_out = trained.held_out;
    let loss_csv = crate::weights::loss_path(&args.out);
    let mut curve = String::from("step,loss\n");
    for (s, l) in &trained.loss {
        curve.push_str(&format!("{s},{l}\n"));
    }
    let (arch, values, choice) = baked(args, &p.scene, recipe, trained)?;
    let bytes = format::encode(&arch, &values)?;
    crate::io::write_atomic(&loss_csv, curve.as_bytes())?;
    crate::io::write_atomic(&args.out, &bytes)?;
    let (method, partition) = &p.partition;
    Ok(Report {
        steps: recipe.steps,
        final_loss,
        wall_seconds: start.elapsed().as_secs_f64(),
        data: p.n_data(),
        params: arch.param_count(),
        weight_bytes: bytes.len(),
        out: args.out.clone(),
        loss_csv,
        components: p.mixture.as_ref().map_or(0, |m| m.k),
        component_method: partition.as_ref().map(|_| method.name()),
        pieces: partition.as_ref().map(|p| p.pieces),
        int8: write_int8(args, &p.scene, &bytes)?,
        margin: p.margin.0,
        margin_choice: p.margin.1,
        solver_choice: choice,
        held_out,
        reflow: p.coupling.map(|c| c.report),
        pose_loss: (recipe.pose_loss > 0.0).then_some([recipe.pose_loss, recipe.pose_rotation]),
    })
}

/// The scene, recipe, data, components, goals and coupling a run of `args` trains on.
///
/// # Errors
/// Bad arguments, a scene that does not load or has too little free space, a teacher that
/// does not fit.
pub fn prepare(args: &TrainArgs) -> Result<Prepared> {
    let scene = LoadedScene::load(args.scene.as_deref())?;
    let d = scene.joints();
    let preset = Preset::for_joints(d);
    let mut recipe = recipe(args, preset)?;
    let n_data = args.data.unwrap_or(preset.data);
    if let Some(kind) = args.goal {
        check_goal_args(args, &scene, kind)?;
        // Both would pair across goals: a goal model starts from one Gaussian, paired fresh.
        recipe.ot_chunk = 1;
    }
    let teacher = args
        .reflow
        .as_deref()
        .map(|p| crate::weights::LoadedWeights::load(Some(p)))
        .transpose()?;
    if let Some(t) = &teacher {
        t.check_scene(&scene)?;
        check_reflow_args(args, t)?;
        // The coupling is the teacher's: fixed starts from one Gaussian, no OT pairing.
        recipe.ot_chunk = 1;
    }
    let (data, margin, margin_choice) = training_data(args, &scene, n_data)?;
    let (k, method) = match (args.components, args.goal) {
        _ if teacher.is_some() => (1, args.component_method),
        (_, Some(_)) => (1, args.component_method),
        (ComponentCount::Auto, None) => (AUTO_COMPONENTS, AUTO_METHOD),
        (ComponentCount::Count(k), None) => (k, args.component_method),
    };
    let goal = args
        .goal
        .map(|kind| goal_data(&scene, &data, kind))
        .transpose()?;
    // Limited joints train on their latent; components are found on the angles and fitted on
    // what the flow sees.
    let limits = scene.check.limits();
    let recipe = Recipe { limits, ..recipe };
    let mut latent = data.clone();
    for q in latent.chunks_exact_mut(d) {
        limits.to_latent(q);
    }
    let partition = (k > 1).then(|| {
        let spinner = progress::spinner(format!("components ({})", method.name()));
        let mut rng = Prng::seed_from_u64(derive(args.seed, Stream::Components));
        let mut p = components::find(&data, d, k, method, &mut rng);
        if !limits.is_none() {
            let periodic = recipe.periodic(d);
            p = components::fit_on(&latent, d, p.labels, p.pieces, &periodic);
        }
        spinner.finish_and_clear();
        p
    });
    // One component found is no mixture: the model starts from one standard Gaussian. The
    // table holds exactly the components found (pieces may be fewer than asked for).
    let mut mixture = partition.as_ref().filter(|p| p.k > 1).map(Mixture::of);
    if let Some(m) = &mut mixture {
        let weights = &m.weights;
        for (i, s) in m.scales.iter_mut().enumerate() {
            if weights[i / d] > 0.0 {
                *s *= args.spread;
            }
        }
    }

    let coupling = teacher
        .as_ref()
        .map(|t| {
            let keep = Rejection {
                margin: (margin > 0.0).then_some(margin),
            };
            reflow(args, &scene, t, (&data, keep), goal.as_ref(), &mut latent)
        })
        .transpose()?;
    Ok(Prepared {
        scene,
        recipe,
        latent,
        margin: (margin, margin_choice),
        partition: (method, partition),
        mixture,
        goal,
        coupling,
    })
}

/// The reflow coupling of `--reflow TEACHER`: the teacher's starts, with `latent` (the
/// training configurations in training coordinates) overwritten by the ends they are paired
/// with; teacher ends are kept by `keep`, the rule `data` were sampled by.
fn reflow(
    args: &TrainArgs,
    scene: &LoadedScene,
    teacher: &crate::weights::LoadedWeights,
    (data, keep): (&[f32], Rejection),
    goal: Option<&GoalData>,
    latent: &mut [f32],
) -> Result<crate::reflow::Coupling> {
    let sampler = teacher.sampler(Some(Solver::Euler), Some(args.reflow_steps))?;
    let c = crate::reflow::couple(
        scene,
        teacher,
        &sampler,
        data,
        goal,
        keep,
        derive(args.seed, Stream::Reflow),
    )
    .map_err(|e| input(format!("--reflow: {e:#}")))?;
    latent.copy_from_slice(&c.ends);
    Ok(c)
}

/// The training configurations: `n_data` free ones (`--data` or the preset's),
/// rejection-sampled clear of the obstacles by the margin (`--margin`, or the one chosen on
/// held-out data); with the margin and its choice.
fn training_data(
    args: &TrainArgs,
    scene: &LoadedScene,
    n_data: usize,
) -> Result<(Vec<f32>, f32, Option<crate::margin_choice::MarginChoice>)> {
    let total = n_data + args.held_out;
    let bar = progress::bar(total as u64, "data");
    let mut rng = Prng::seed_from_u64(derive(args.seed, Stream::Data));
    let margin_choice = match args.margin {
        Some(_) => None,
        None => {
            let spinner = progress::spinner("margin choice".to_string());
            let c = crate::margin_choice::choose(scene, args.seed)?;
            spinner.finish_and_clear();
            Some(c)
        }
    };
    let margin = args
        .margin
        .or(margin_choice.as_ref().map(|c| c.margin()))
        .unwrap_or(0.0);
    let opts = Rejection {
        margin: (margin > 0.0).then_some(margin),
    };
    let data = data::rejection_sample(&*scene.check, total, &mut rng, opts, |k| {
        bar.set_position(k as u64)
    })
    .map_err(|e| input(format!("{}: {e}", scene.name)))?;
    bar.finish_and_clear();
    Ok((data, margin, margin_choice))
}

/// The trained model as it is written: its time term baked into a table (unless `--no-bake`)
/// for the solver given, measured (`solver_choice`) or, for a goal model, the default; with the
/// measured choice.
fn baked(
    args: &TrainArgs,
    scene: &LoadedScene,
    recipe: &Recipe,
    trained: train::Trained,
) -> Result<(armflow_core::Arch, Vec<f32>, Option<solver_choice::Choice>)> {
    if args.no_bake {
        return Ok((trained.arch, trained.params, None));
    }
    let mut choice = None;
    // A goal model's samples depend on the goal, so no goal-free measurement can choose its
    // solver: it is baked for the default grid, which reach runs at 1, 2, 4 or 8.
    let measure = args.goal.is_none() && !measure_given(args);
    let (solver, steps) = if measure {
        let embedded = format::encode(&trained.arch, &trained.params)?;
        let w = crate::weights::LoadedWeights::from_bytes(&embedded, "the trained model")?;
        let c = solver_choice::choose(scene, &w, args.seed, solver_choice::CHOICE_SAMPLES)?;
        let chosen = c.solver();
        choice = Some(c);
        chosen
    } else {
        (recipe.solver, recipe.solver_steps)
    };
    let model =
        crate::model::from_params(trained.arch, trained.params).context("the trained model")?;
    let (mut arch, values) = model.bake(solver, steps)?;
    if args.goal.is_some() && !measure_given(args) {
        // The table holds the midpoint-4 grid, on which Euler 1, 2, 4 and 8 all run; the
        // default is Euler x 2, the cheapest per valid solution on panda-shelf (README,
        // "Reaching a pose").
        (arch.solver, arch.steps) = GOAL_DEFAULT_SOLVER;
    }
    Ok((arch, values, choice))
}

/// With `--int8`: the quantised copy of the weight file `bytes`, written beside `--out` (a
/// goal-conditioned model calibrated on goals of `scene`); its path.
fn write_int8(args: &TrainArgs, scene: &LoadedScene, bytes: &[u8]) -> Result<Option<PathBuf>> {
    if !args.int8 {
        return Ok(None);
    }
    let name = args.out.display().to_string();
    let w = crate::weights::LoadedWeights::from_bytes(bytes, &name)?;
    let opts = crate::quantize::Options::default();
    let goals = crate::quantize::calibration_goals(scene, w.arch(), opts.calibration, opts.seed)?;
    let (q, _) = crate::quantize::quantize(&w, &opts, &goals)?;
    let path = crate::quantize::int8_path(&args.out);
    crate::io::write_atomic(&path, &armflow_core::quant::encode(&q)?)?;
    Ok(Some(path))
}

/// `armflow train`: trains and prints a summary (or one JSON object with `--json`).
pub fn run(args: &TrainArgs) -> Result<()> {
    let r = train_to_files(args)?;
    crate::io::report(&r, args.json, |out, r| {
        writeln!(
            out,
            "trained {} steps on {} configurations{} in {:.1} s: final loss {:.4}\nwrote {} ({} parameters, {} bytes) and {}",
            r.steps,
            r.data,
            match (r.component_method, r.pieces) {
                (Some(m), Some(p)) => format!(
                    " with {} components ({m}; {p} connected pieces)",
                    r.components
                ),
                _ => String::new(),
            },
            r.wall_seconds,
            r.final_loss,
            r.out.display(),
            r.params,
            r.weight_bytes,
            r.loss_csv.display()
        )?;
        if let Some(h) = &r.held_out {
            writeln!(
                out,
                "loss on {} held-out configurations {:.4}, on as many training ones {:.4}",
                h.configurations, h.held_out_loss, h.training_loss
            )?;
        }
        if let Some(c) = &r.reflow {
            writeln!(
                out,
                "reflow of {} ({} x {}): {} of {} pairs end at the teacher's (refined) sample, the rest at their own configuration; {:.1} s",
                c.teacher, c.solver, c.steps, c.teacher_ends, c.pairs, c.seconds
            )?;
        }
        if let Some([w, r]) = r.pose_loss {
            writeln!(
                out,
                "pose loss {w} beside the distillation's (rotation weighted {r})"
            )?;
        }
        if let Some(c) = &r.margin_choice {
            write!(out, "{}", c.table())?;
        }
        if let Some(c) = &r.solver_choice {
            write!(out, "{}", c.table())?;
        }
        if let Some(p) = &r.int8 {
            writeln!(out, "wrote {} (quantised)", p.display())?;
        }
        Ok(())
    })
}
