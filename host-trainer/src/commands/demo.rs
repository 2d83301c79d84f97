//! `armflow demo`: the main job on the shipped defaults. Samples the model through the core,
//! validates every sample with the core's exact check, prints the figures beside the seed's
//! published ones, and writes the PNG figures and a JSON report.

use crate::cli::DemoArgs;
use crate::evaluation::{Baseline, EvalReport, evaluate, write_report};
use crate::plot::{Figures, render_all};
use crate::published;
use crate::scene::LoadedScene;
use crate::weights::LoadedWeights;
use anyhow::Result;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// What `demo` reports, also written as `report.json`.
#[derive(Clone, Debug, Serialize)]
pub struct DemoReport {
    /// The evaluation of the model.
    pub eval: EvalReport,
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
    let sampler = w.sampler(None, None)?;
    let start = Instant::now();
    let cond = w.cond(None)?;
    let samples = crate::sampling::draw(&w, &sampler, &cond, args.n, args.seed)?;
    let seconds = start.elapsed().as_secs_f64();
    let baseline = Baseline::compute(&scene, args.seed)?;
    let eval = evaluate(&scene, &w, &sampler, &samples, seconds, &baseline)?;
    // The figures show the first PLOT_SAMPLES of the same stream (drawn again only when the
    // evaluation took fewer).
    let d = scene.joints();
    let few;
    let shown: &[f32] = if args.n >= PLOT_SAMPLES {
        &samples[..PLOT_SAMPLES * d]
    } else {
        few = crate::sampling::draw(&w, &sampler, &cond, PLOT_SAMPLES, args.seed)?;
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
            seed: args.seed,
            uniform_free_rate: baseline.uniform_free_rate,
            loss: loss.as_ref().map(|(l, s)| (&l[..], s.as_str())),
        },
        &args.out_dir,
    )?;
    let report = DemoReport {
        params: arch.param_count(),
        weight_bytes,
        macs_per_sample: arch.macs_per_eval() * eval.nfe as usize,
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
    write_report(&report.eval, false, out)?;
    writeln!(out)?;
    writeln!(out, "figures written to {}:", args.out_dir.display())?;
    for f in &report.figures {
        writeln!(out, "  {}", f.display())?;
    }
    writeln!(out, "report written to {}", json_path.display())?;
    Ok(report)
}

/// The side-by-side table.
fn write_comparison(r: &DemoReport, out: &mut dyn Write) -> Result<()> {
    let e = &r.eval;
    let pct = |x: f64| format!("{:.1}%", 100.0 * x);
    writeln!(
        out,
        "{:<34}{:>22}{:>18}",
        "", "armflow (shipped)", "seed (published)"
    )?;
    let rows = [
        (
            "collision-free samples".to_string(),
            format!(
                "{} [{:.1}-{:.1}]",
                pct(e.free_rate),
                100.0 * e.free_rate_ci95[0],
                100.0 * e.free_rate_ci95[1]
            ),
            pct(r.seed_free_rate),
        ),
        (
            "uniform sampling, same check".to_string(),
            pct(e.uniform_free_rate),
            pct(r.seed_uniform_free_rate),
        ),
        (
            "network evaluations per sample".to_string(),
            e.nfe.to_string(),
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
            format!("{:.3} ({:.3})", e.tv, e.tv_floor),
            "not published".to_string(),
        ),
        (
            "coverage of free space (floor)".to_string(),
            format!("{} ({})", pct(e.coverage), pct(e.coverage_floor)),
            "not published".to_string(),
        ),
    ];
    for (what, ours, theirs) in rows {
        writeln!(out, "{what:<34}{ours:>22}{theirs:>18}")?;
    }
    Ok(())
}

/// Runs `armflow demo` to stdout.
pub fn run(args: &DemoArgs) -> Result<()> {
    let mut out = std::io::stdout().lock();
    demo(args, &mut out).map(|_| ())
}
