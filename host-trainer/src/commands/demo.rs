//! `armflow demo`: the main job on the shipped defaults. Samples the model through the core,
//! validates every sample with the core's exact check, prints the figures beside the seed's
//! published ones, and writes the PNG figures and a JSON report.

use crate::cli::DemoArgs;
use crate::evaluation::{SeedSummary, evaluate_seeds, write_seed_summary};
use crate::plot::{Figures, render_all};
use crate::published;
use crate::scene::LoadedScene;
use crate::weights::LoadedWeights;
use anyhow::Result;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// What `demo` reports, also written as `report.json`.
#[derive(Clone, Debug, Serialize)]
pub struct DemoReport {
    /// The evaluation of the model with each sampling seed, and their mean and range.
    pub eval: SeedSummary,
    /// Parameters of the model.
    pub params: usize,
    /// Bytes of its weight file.
    pub weight_bytes: usize,
    /// Multiply-accumulates per sample.
    pub macs_per_sample: usize,
    /// The seed's published collision-free rate.
    pub seed_free_rate: f64,
    /// The seed's published uniform baseline.
    pub seed_uniform_free_rate: f64,
    /// The seed's network evaluations per sample.
    pub seed_nfe: u32,
    /// The seed's parameter count.
    pub seed_params: usize,
    /// The PNG files written.
    pub figures: Vec<PathBuf>,
}

/// Samples the figures show.
const PLOT_SAMPLES: usize = 2000;

/// Runs the demo and returns its report (also written to `<out-dir>/report.json`).
pub fn demo(args: &DemoArgs, out: &mut dyn Write) -> Result<DemoReport> {
    let scene = LoadedScene::load(args.scene.as_deref())?;
    let w = LoadedWeights::load(args.weights.as_deref())?;
    w.check_scene(&scene)?;
    if args.n == 0 {
        return Err(crate::error::input("--n must be at least 1"));
    }
    let arch = *w.arch();
    let weight_bytes = w.header.file_len;
    if args.seeds.is_empty() {
        return Err(crate::error::input("--seeds needs at least one seed"));
    }
    let sampler = w.sampler(None, None)?;
    let cond = w.cond(None)?;
    let d = scene.joints();
    // Every seed's samples are evaluated; the figures show the first PLOT_SAMPLES of the first
    // seed's stream (drawn again only when the evaluation took fewer).
    let (runs, samples) = evaluate_seeds(&scene, &w, &sampler, &cond, args.n, &args.seeds, None)?;
    let uniform_free_rate = runs[0].uniform_free_rate;
    let eval = SeedSummary::of(runs);
    let seed = args.seeds[0];
    let few;
    let shown: &[f32] = if args.n >= PLOT_SAMPLES {
        &samples[..PLOT_SAMPLES * d]
    } else {
        few = crate::sampling::draw(&w, &sampler, &cond, PLOT_SAMPLES, seed)?;
        &few
    };
    let loss = super::plot::loss_for(None, args.weights.as_deref())?;
    let figures = render_all(
        &Figures {
            scene: &scene,
            weights: &w,
            sampler: &sampler,
            cond: &cond,
            samples: shown,
            seed,
            uniform_free_rate,
            loss: loss.as_ref().map(|(l, s)| (&l[..], s.as_str())),
        },
        &args.out_dir,
    )?;
    let report = DemoReport {
        params: arch.param_count(),
        weight_bytes,
        macs_per_sample: arch.macs_per_eval() * sampler.nfe() as usize,
        seed_free_rate: published::FREE_RATE,
        seed_uniform_free_rate: published::UNIFORM_FREE_RATE,
        seed_nfe: published::NFE,
        seed_params: published::PARAMS,
        figures,
        eval,
    };
    let json_path = args.out_dir.join("report.json");
    crate::io::write_atomic(
        &json_path,
        format!("{}\n", serde_json::to_string_pretty(&report)?).as_bytes(),
    )?;
    write_comparison(&report, out)?;
    writeln!(out)?;
    write_seed_summary(&report.eval, false, out)?;
    writeln!(out)?;
    writeln!(out, "figures written to {}:", args.out_dir.display())?;
    for f in &report.figures {
        writeln!(out, "  {}", f.display())?;
    }
    writeln!(out, "report written to {}", json_path.display())?;
    Ok(report)
}

/// The side-by-side table: armflow's figures as the mean and range over the sampling seeds.
fn write_comparison(r: &DemoReport, out: &mut dyn Write) -> Result<()> {
    let e = &r.eval;
    let pct = |x: f64| format!("{:.1}%", 100.0 * x);
    let nfe = e.runs.first().map_or(0, |r| r.nfe);
    let seeds: Vec<String> = e.seeds.iter().map(u64::to_string).collect();
    writeln!(
        out,
        "{:<34}{:>26}{:>18}",
        "", "armflow (shipped)", "seed (published)"
    )?;
    let mean = |f: fn(&crate::evaluation::EvalReport) -> f64| {
        e.runs.iter().map(f).sum::<f64>() / e.runs.len().max(1) as f64
    };
    let rows = [
        (
            "collision-free samples".to_string(),
            e.free_rate.percent(),
            pct(r.seed_free_rate),
        ),
        (
            "uniform sampling, same check".to_string(),
            pct(e.uniform_free_rate.mean),
            pct(r.seed_uniform_free_rate),
        ),
        (
            "network evaluations per sample".to_string(),
            nfe.to_string(),
            r.seed_nfe.to_string(),
        ),
        (
            "parameters".to_string(),
            r.params.to_string(),
            r.seed_params.to_string(),
        ),
        (
            "weights (bytes, f32)".to_string(),
            r.weight_bytes.to_string(),
            (4 * r.seed_params).to_string(),
        ),
        (
            "multiply-accumulates per sample".to_string(),
            r.macs_per_sample.to_string(),
            (r.seed_nfe as usize * armflow_core::Arch::published().macs_per_eval()).to_string(),
        ),
        (
            "TV to free space (floor)".to_string(),
            format!("{:.3} ({:.3})", mean(|r| r.tv), mean(|r| r.tv_floor)),
            "not published".to_string(),
        ),
        (
            "coverage of free space (floor)".to_string(),
            format!(
                "{} ({})",
                pct(mean(|r| r.coverage)),
                pct(mean(|r| r.coverage_floor))
            ),
            "not published".to_string(),
        ),
    ];
    for (what, ours, theirs) in rows {
        writeln!(out, "{what:<34}{ours:>26}{theirs:>18}")?;
    }
    writeln!(
        out,
        "(armflow: the mean over sampling seeds {}; the free rate with its range over them)",
        seeds.join(", ")
    )?;
    Ok(())
}

/// Runs `armflow demo` to stdout.
pub fn run(args: &DemoArgs) -> Result<()> {
    let mut out = std::io::stdout().lock();
    demo(args, &mut out).map(|_| ())
}
