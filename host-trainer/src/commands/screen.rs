//! `armflow screen`: trains a collision screen for a scene and a model, judges it on fresh
//! labelled configurations, writes the screen file (atomically) and reports.
//!
//! The training data: `--data` configurations, a `--model-share` of them the model's own
//! samples (where its mistakes are: configurations near the free space, some across a thin
//! wall) and the rest uniform in the joint ranges (the whole space, so that the screen also
//! refuses what the model rarely draws), each labelled by the scene's exact check.

use crate::cli::ScreenArgs;
use crate::evaluation::{Baseline, evaluate};
use crate::scene::LoadedScene;
use crate::screen::LoadedScreen;
use crate::seeds::{Stream, derive};
use crate::train::screen::{Labelled, ScreenRecipe, logit, train_screen};
use crate::weights::LoadedWeights;
use anyhow::Result;
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::screen::ScreenFeatures;
use serde::Serialize;
use std::io::Write;

/// Fresh uniform configurations the screen's accuracy is judged on.
pub const CHECK_SAMPLES: usize = 20_000;

/// Fresh model samples the screen is judged and its threshold chosen on.
pub const MODEL_CHECK_SAMPLES: usize = 40_000;

/// Passed samples in each set a threshold's TV and coverage are measured on: `armflow eval`'s
/// default sample count, whose floors are the ones the bound is judged against. The passed
/// fresh model samples are cut into up to three such sets and the worst of them counts, so
/// that one set's luck does not choose the threshold.
pub const FIDELITY_SAMPLES: usize = 10_000;

/// The probability thresholds the report tabulates.
pub const THRESHOLDS: [f64; 8] = [0.1, 0.2, 0.3, 0.5, 0.6, 0.7, 0.8, 0.9];

/// How the screen sorts fresh model samples at one threshold.
#[derive(Clone, Debug, Serialize)]
pub struct ThresholdRow {
    /// The probability threshold.
    pub threshold: f64,
    /// Share of the model's samples it passes.
    pub kept: f64,
    /// Share of the passed samples that are collision-free.
    pub kept_free: f64,
    /// Share of the model's free samples it refuses.
    pub free_refused: f64,
    /// The passed samples' TV above its floor (mean pair TV on more than two joints).
    pub tv_above_floor: f64,
    /// Their coverage below its floor (pair coverage on more than two joints).
    pub coverage_below_floor: f64,
}

/// What `armflow screen` reports (the `--json` object).
#[derive(Clone, Debug, Serialize)]
pub struct ScreenReport {
    /// The file written.
    pub out: String,
    /// The scene.
    pub scene: String,
    /// The model.
    pub weights: String,
    /// Channels and blocks.
    pub channels: u32,
    /// Hidden blocks.
    pub blocks: u32,
    /// The input features (`periodic` or `chain`).
    pub features: &'static str,
    /// Parameters.
    pub params: usize,
    /// Multiply-accumulates a score costs.
    pub macs: usize,
    /// Training configurations, and the share of them that were free.
    pub data: usize,
    /// The share of the training configurations that were free.
    pub data_free: f64,
    /// The mean loss over the last tenth of training.
    pub final_loss: f32,
    /// Accuracy at the chosen threshold on fresh uniform configurations.
    pub uniform_accuracy: f64,
    /// Accuracy at the chosen threshold on fresh model samples.
    pub model_accuracy: f64,
    /// Share of fresh model samples that are free (unscreened).
    pub model_free: f64,
    /// The probability threshold: given, or chosen.
    pub threshold: f64,
    /// Whether it was chosen by the measurement (not given).
    pub threshold_chosen: bool,
    /// Whether the screened samples keep the TV and coverage within the bound at it ([`within`],
    /// against the checked samples').
    pub fidelity_kept: bool,
    /// The unscreened samples' TV above its floor and coverage below it.
    pub unscreened_tv_above_floor: f64,
    /// The unscreened samples' coverage below its floor.
    pub unscreened_coverage_below_floor: f64,
    /// The TV above its floor of the unscreened samples that pass the exact check: what a
    /// controller that checks every sample returns without a screen.
    pub checked_tv_above_floor: f64,
    /// Their coverage below its floor.
    pub checked_coverage_below_floor: f64,
    /// The candidate cap.
    pub candidates: u32,
    /// Fresh model samples sorted at each of [`THRESHOLDS`].
    pub thresholds: Vec<ThresholdRow>,
    /// Wall time of training.
    pub train_seconds: f64,
}

/// `n` configurations drawn uniformly over the scene's joint ranges and `m` of the model's
/// samples, each labelled by the exact check.
fn labelled(
    scene: &LoadedScene,
    w: &LoadedWeights,
    uniform: usize,
    model: usize,
    seed: u64,
) -> Result<Labelled> {
    let d = scene.joints();
    let mut q = vec![0.0f32; uniform * d];
    let mut rng = Prng::seed_from_u64(seed);
    for x in q.chunks_exact_mut(d) {
        scene.check.uniform(&mut rng, x);
    }
    if model > 0 {
        let sampler = w.sampler(None, None)?;
        let cond = w.cond(None)?;
        q.extend(crate::sampling::draw(
            w,
            &sampler,
            &cond,
            model,
            derive(seed, Stream::Data),
        )?);
    }
    let free = label(scene, &q);
    Ok(Labelled { q, free, joints: d })
}

/// The exact check's verdict on every configuration of `q` (flat), on every core.
pub fn label(scene: &LoadedScene, q: &[f32]) -> Vec<bool> {
    let d = scene.joints();
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
    let per = (q.len() / d).div_ceil(threads).max(1) * d;
    let check = &*scene.check;
    std::thread::scope(|s| {
        let handles: Vec<_> = q
            .chunks(per)
            .map(|c| s.spawn(move || c.chunks_exact(d).map(|x| check.is_free(x)).collect()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|_| Vec::new()))
            .collect()
    })
}

/// Share of `scores` on the right side of `threshold` (a logit) for their labels.
fn accuracy(scores: &[f32], free: &[bool], threshold: f32) -> f64 {
    let right = scores
        .iter()
        .zip(free)
        .filter(|&(&s, &f)| (s >= threshold) == f)
        .count();
    right as f64 / scores.len().max(1) as f64
}

/// How far above its floor a screened sample's TV (and below its floor its coverage) may go:
/// the bound `armflow train`'s margin choice keeps.
pub const FIDELITY_BOUND: f64 = 0.02;

/// Whether a threshold's row keeps the TV above its floor and the coverage below it within
/// [`FIDELITY_BOUND`], or within 0.005 of the reference's (`tv0`, `cov0`) when those are
/// further off already. The reference is the model's samples that pass the exact check (what
/// a controller that checks every sample returns without a screen), not all of them: the
/// colliding samples sit in cells next to the obstacles that free samples must reach, so
/// counting them credits the unscreened model with coverage that no checked output has.
pub fn within(row: &ThresholdRow, tv0: f64, cov0: f64) -> bool {
    row.tv_above_floor <= FIDELITY_BOUND.max(tv0 + 0.005)
        && row.coverage_below_floor <= FIDELITY_BOUND.max(cov0 + 0.005)
}

/// The threshold the measurement chooses: the highest of `rows` that is [`within`] the bound;
/// none when no row is.
pub fn choose(rows: &[ThresholdRow], tv0: f64, cov0: f64) -> Option<f64> {
    rows.iter()
        .filter(|r| within(r, tv0, cov0))
        .map(|r| r.threshold)
        .reduce(f64::max)
}

/// Runs `armflow screen` and returns its report.
pub fn screen(args: &ScreenArgs) -> Result<ScreenReport> {
    let scene = LoadedScene::load(args.scene.as_deref())?;
    let w = LoadedWeights::load(args.weights.as_deref())?;
    w.check_scene(&scene)?;
    if w.arch().goal.is_some() {
        return Err(crate::error::input(format!(
            "{}: a goal-conditioned model's samples are refined before they are checked; screen an unconditioned model",
            w.name
        )));
    }
    let d = scene.joints();
    let from_model = (args.data as f64 * args.model_share).round() as usize;
    let data = labelled(
        &scene,
        &w,
        args.data - from_model,
        from_model,
        derive(args.seed, Stream::ScreenData),
    )?;
    let features = args.features.unwrap_or(if scene.planar().is_some() {
        ScreenFeatures::Chain
    } else {
        ScreenFeatures::Periodic
    });
    let recipe = ScreenRecipe {
        channels: args.channels as usize,
        blocks: args.blocks as usize,
        features,
        steps: args.steps,
        batch: args.batch,
        seed: derive(args.seed, Stream::Train),
        ..ScreenRecipe::default()
    };
    let pb = crate::progress::bar(args.steps as u64, "screen");
    let start = std::time::Instant::now();
    let trained = train_screen(&recipe, &data, |s| pb.set_position(s as u64))?;
    let train_seconds = start.elapsed().as_secs_f64();
    pb.finish_and_clear();
    let name = args.out.display().to_string();
    let probe = LoadedScreen::from_params(
        recipe.arch(d, 0.0, args.candidates),
        trained.net.params(),
        &name,
    )?;
    // Judged on fresh configurations of both kinds, through the core's screen.
    let fresh_uniform = labelled(
        &scene,
        &w,
        CHECK_SAMPLES,
        0,
        derive(args.seed, Stream::ScreenCheck),
    )?;
    let fresh_model = labelled(
        &scene,
        &w,
        0,
        MODEL_CHECK_SAMPLES,
        derive(args.seed, Stream::ScreenCheck) ^ 1,
    )?;
    let su = probe.scores(&fresh_uniform.q)?;
    let sm = probe.scores(&fresh_model.q)?;
    let baseline = Baseline::compute(&scene, derive(args.seed, Stream::ScreenCheck))?;
    let sampler = w.sampler(None, None)?;
    let one = |q: &[f32]| -> Result<(f64, f64)> {
        let r = evaluate(&scene, &w.name, &sampler, q, 0.0, &baseline)?;
        Ok(match &r.pairs {
            Some(p) => (
                p.model.mean_tv - p.floor.mean_tv,
                p.floor.coverage - p.model.coverage,
            ),
            None => (r.tv - r.tv_floor, r.coverage_floor - r.coverage),
        })
    };
    // The worst of up to three disjoint sets of FIDELITY_SAMPLES (one shorter set when there
    // are fewer).
    let fidelity = |q: &[f32]| -> Result<(f64, f64)> {
        let (mut tv, mut cov) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        let sets = (q.len() / d / FIDELITY_SAMPLES).clamp(1, 3);
        for set in q.chunks(FIDELITY_SAMPLES * d).take(sets) {
            let (t, c) = one(set)?;
            (tv, cov) = (tv.max(t), cov.max(c));
        }
        Ok((tv, cov))
    };
    let (tv0, cov0) = fidelity(&fresh_model.q)?;
    let checked: Vec<f32> = fresh_model
        .q
        .chunks_exact(d)
        .zip(&fresh_model.free)
        .filter(|(_, f)| **f)
        .flat_map(|(x, _)| x.iter().copied())
        .collect();
    let (tvc, covc) = fidelity(&checked)?;
    let free_all = fresh_model.free.iter().filter(|&&f| f).count();
    let model_free = free_all as f64 / MODEL_CHECK_SAMPLES as f64;
    let mut thresholds = Vec::with_capacity(THRESHOLDS.len());
    for &p in &THRESHOLDS {
        let t = logit(p);
        let (mut kept, mut kept_free) = (Vec::new(), 0usize);
        for ((x, &s), &f) in fresh_model
            .q
            .chunks_exact(d)
            .zip(&sm)
            .zip(&fresh_model.free)
        {
            if s >= t {
                kept.extend_from_slice(x);
                kept_free += usize::from(f);
            }
        }
        let n_kept = kept.len() / d;
        let (tv, cov) = if n_kept > 0 {
            fidelity(&kept)?
        } else {
            (1.0, 1.0)
        };
        thresholds.push(ThresholdRow {
            threshold: p,
            kept: n_kept as f64 / MODEL_CHECK_SAMPLES as f64,
            kept_free: kept_free as f64 / n_kept.max(1) as f64,
            free_refused: 1.0 - kept_free as f64 / free_all.max(1) as f64,
            tv_above_floor: tv,
            coverage_below_floor: cov,
        });
    }
    let choice = choose(&thresholds, tvc, covc);
    let fidelity_kept = match args.threshold {
        Some(p) => thresholds
            .iter()
            .find(|r| r.threshold == p)
            .is_none_or(|r| within(r, tvc, covc)),
        None => choice.is_some(),
    };
    let chosen = args
        .threshold
        .or(choice)
        .unwrap_or_else(|| thresholds.iter().map(|r| r.threshold).fold(1.0, f64::min));
    if !fidelity_kept {
        eprintln!(
            "warning: no threshold keeps the screened samples' TV and coverage within {FIDELITY_BOUND} of their floors (or of the checked samples') on this scene; the screen is written with p >= {chosen}, which costs fidelity (see its table)"
        );
    }
    let threshold = logit(chosen);
    let arch = recipe.arch(d, threshold, args.candidates);
    let bytes = armflow_core::screen::format::encode(&arch, &trained.net.params())
        .map_err(|e| crate::error::input(format!("{name}: {e}")))?;
    crate::io::write_atomic(&args.out, &bytes)?;
    let tail = (trained.loss.len() / 10).max(1);
    let final_loss = trained
        .loss
        .iter()
        .rev()
        .take(tail)
        .map(|l| l.1)
        .sum::<f32>()
        / tail as f32;
    Ok(ScreenReport {
        out: name,
        scene: scene.name.clone(),
        weights: w.name.clone(),
        channels: arch.channels,
        blocks: arch.blocks,
        features: arch.features.name(),
        params: arch.param_count(),
        macs: arch.macs(),
        data: data.len(),
        data_free: data.free.iter().filter(|&&f| f).count() as f64 / data.len().max(1) as f64,
        final_loss,
        uniform_accuracy: accuracy(&su, &fresh_uniform.free, threshold),
        model_accuracy: accuracy(&sm, &fresh_model.free, threshold),
        model_free,
        threshold: chosen,
        threshold_chosen: args.threshold.is_none(),
        fidelity_kept,
        unscreened_tv_above_floor: tv0,
        unscreened_coverage_below_floor: cov0,
        checked_tv_above_floor: tvc,
        checked_coverage_below_floor: covc,
        candidates: args.candidates,
        thresholds,
        train_seconds,
    })
}

/// Runs `armflow screen`, printing its report.
pub fn run(args: &ScreenArgs) -> Result<()> {
    let r = screen(args)?;
    crate::io::report(&r, args.json, |out: &mut dyn Write, r| {
        writeln!(
            out,
            "screen {} ({} x {}, {} features, {} parameters, {} MACs a score), trained in {:.0} s on {} configurations ({:.1}% free); loss {:.4}",
            r.out,
            r.channels,
            r.blocks,
            r.features,
            r.params,
            r.macs,
            r.train_seconds,
            r.data,
            100.0 * r.data_free,
            r.final_loss
        )?;
        writeln!(
            out,
            "accuracy at p >= {} ({}): {:.2}% on fresh uniform draws, {:.2}% on fresh model samples ({:.2}% of them free)",
            r.threshold,
            if r.threshold_chosen {
                "chosen"
            } else {
                "given"
            },
            100.0 * r.uniform_accuracy,
            100.0 * r.model_accuracy,
            100.0 * r.model_free
        )?;
        writeln!(
            out,
            "unscreened: TV {:+.4} above its floor, coverage {:.4} below it; those that pass the exact check: {:+.4}, {:.4}",
            r.unscreened_tv_above_floor,
            r.unscreened_coverage_below_floor,
            r.checked_tv_above_floor,
            r.checked_coverage_below_floor
        )?;
        writeln!(
            out,
            "threshold  kept    kept free  free refused  TV - floor  floor - cov."
        )?;
        for t in &r.thresholds {
            writeln!(
                out,
                "{:>9}  {:>5.1}%  {:>8.2}%  {:>11.1}%  {:>+10.4}  {:>+12.4}",
                t.threshold,
                100.0 * t.kept,
                100.0 * t.kept_free,
                100.0 * t.free_refused,
                t.tv_above_floor,
                t.coverage_below_floor
            )?;
        }
        Ok(())
    })
}
