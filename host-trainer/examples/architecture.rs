//! The architecture measurement: the core's network against the block variants that flow
//! matching in higher dimensions suggests (residual blocks, time conditioning by FiLM in every
//! block instead of one addition, a per-row normalisation of each block's input), trained on
//! the same data with the same recipe and sampled the same way.
//!
//! `cargo run --release -p armflow-trainer --example architecture -- OUT [SCENE:FORM ...]`
//!
//! FORM is `plain` (the core's network, what `armflow train` ships), `residual`, `film`,
//! `norm` or `film+norm` (the last three residual), or the plain network without one lever of
//! the recipe: `no-ot` (independent pairing, `--ot-chunk 1`) or `one-gaussian` (no component
//! table, `--components 1`). Without points it runs the grid below.
//! Each point trains as `armflow train --scene scenes/SCENE.toml --channels 96 --blocks 3
//! --data 200000 --steps 20000 --margin M` does (M 0.02 on a planar arm, 0.05 m on a spatial
//! one, as `bench/capacity.sh`: the default component table, OT pairing, the seed), then
//! samples the trained network on the host at 1, 2, 4 and 8 Euler steps with sampling seeds
//! 0, 1 and 2 (10,000 samples each, started from the same streams as `armflow eval --seed S`)
//! and measures them as `armflow eval` does. It writes what `bench/capacity.sh` writes for a
//! point (`OUT/NAME/train.json`, `f32-euler-K-seed-S.json`, then `done`), so
//! `bench/report.py --architecture OUT` renders it; a point with `done` is skipped. The 21
//! points of the grid take about 30 minutes together on a 2-core machine (a point 40-140 s);
//! `ARMFLOW_BENCH_ARCHITECTURE=1 bench/run.sh` runs it.
//!
//! The variants have no weight format: this measures whether one would earn a place in the
//! core (and its integer kernels) before it gets one.

use anyhow::{Context, Result, anyhow, bail};
use armflow_core::{Sampler, Solver};
use armflow_trainer::cli::{Cli, Command};
use armflow_trainer::commands::train::prepare;
use armflow_trainer::evaluation::{Baseline, evaluate};
use armflow_trainer::train::{net::Variant, train_field};
use clap::Parser;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// The grid: every form on two planar arms (four and eight joints) and one spatial one.
const GRID: [&str; 3] = ["four-link", "panda-shelf", "eight-link"];
/// Every form, the core's first, then the recipe's levers turned off one at a time on it.
const FORMS: [&str; 7] = [
    "plain",
    "residual",
    "film",
    "norm",
    "film+norm",
    "no-ot",
    "one-gaussian",
];
/// The sampling seeds.
const SEEDS: [u64; 3] = [0, 1, 2];
/// Samples per seed.
const SAMPLES: usize = 10_000;

/// Whether a form is residual, its block variant, and the `train` flags it adds.
fn form(name: &str) -> Result<(bool, Variant, &'static [&'static str])> {
    let v = |film, norm| Variant { film, norm };
    Ok(match name {
        "plain" => (false, v(false, false), &[]),
        "residual" => (true, v(false, false), &[]),
        "film" => (true, v(true, false), &[]),
        "norm" => (true, v(false, true), &[]),
        "film+norm" => (true, v(true, true), &[]),
        "no-ot" => (false, v(false, false), &["--ot-chunk", "1"]),
        "one-gaussian" => (false, v(false, false), &["--components", "1"]),
        other => bail!("unknown form {other:?} (one of {})", FORMS.join(", ")),
    })
}

/// Writes `text` to `path` through a temporary file.
fn write(path: &Path, text: &str) -> Result<()> {
    armflow_trainer::io::write_atomic(path, text.as_bytes())
}

fn run_point(out: &Path, scene: &str, name: &str) -> Result<()> {
    let (residual, variant, flags) = form(name)?;
    let dir = out.join(format!("{scene}-c96-b3-d200000-s20000-{name}"));
    if dir.join("done").is_file() {
        eprintln!("{}: done before, skipped", dir.display());
        return Ok(());
    }
    std::fs::create_dir_all(&dir).with_context(|| format!("{}", dir.display()))?;
    let path = format!("scenes/{scene}.toml");
    let text = std::fs::read_to_string(&path).with_context(|| path.clone())?;
    let spatial = text
        .lines()
        .any(|l| l.starts_with("convention") || l.starts_with("[[arm.joints]]"));
    let margin = if spatial { "0.05" } else { "0.02" };
    let mut argv = vec![
        "armflow",
        "train",
        "--scene",
        &path,
        "--channels",
        "96",
        "--blocks",
        "3",
        "--data",
        "200000",
        "--steps",
        "20000",
        "--margin",
        margin,
        "--out",
        "unused.postcard",
    ];
    argv.extend_from_slice(flags);
    let Command::Train(args) = Cli::try_parse_from(argv)?.command else {
        bail!("internal: not a train command");
    };
    let start = Instant::now();
    let mut p = prepare(&args)?;
    p.recipe.residual = residual;
    p.recipe.variant = variant;
    let bar = armflow_trainer::progress::bar(p.recipe.steps as u64, "training");
    let field = train_field(
        &p.latent,
        p.scene.joints(),
        &p.recipe,
        p.given(),
        |_| {},
        |step, loss| {
            bar.set_position(step as u64);
            bar.set_message(format!("loss {loss:.4}"));
        },
    )?;
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    let train = serde_json::json!({
        "scene": scene,
        "form": name,
        "params": field.param_count(),
        "wall_seconds": seconds,
        "components": p.mixture.as_ref().map_or(0, |m| m.k),
    });
    write(&dir.join("train.json"), &format!("{train}\n"))?;
    eprintln!("{scene} {name}: trained in {seconds:.0} s");
    for k in [1, 2, 4, 8] {
        let sampler = Sampler::new(Solver::Euler, k)?;
        for seed in SEEDS {
            let t0 = Instant::now();
            let q = field.sample(&sampler, SAMPLES, seed)?;
            let secs = t0.elapsed().as_secs_f64();
            let baseline = Baseline::compute(&p.scene, seed)?;
            let label = format!("{scene} {name}");
            let r = evaluate(&p.scene, &label, &sampler, &q, secs, &baseline)?;
            let json = serde_json::to_string(&r)?;
            write(
                &dir.join(format!("f32-euler-{k}-seed-{seed}.json")),
                &format!("{json}\n"),
            )?;
        }
    }
    write(&dir.join("done"), &format!("point={scene}:{name}\n"))?;
    eprintln!("{scene} {name}: {:.0} s", start.elapsed().as_secs_f64());
    Ok(())
}

fn run() -> Result<()> {
    let mut argv = std::env::args().skip(1);
    let out = PathBuf::from(
        argv.next()
            .ok_or_else(|| anyhow!("usage: architecture OUT [SCENE:FORM ...]"))?,
    );
    let mut points: Vec<(String, String)> = argv
        .map(|p| {
            p.split_once(':')
                .map(|(s, f)| (s.to_string(), f.to_string()))
                .ok_or_else(|| anyhow!("{p:?}: a point is SCENE:FORM"))
        })
        .collect::<Result<_>>()?;
    if points.is_empty() {
        points = GRID
            .iter()
            .flat_map(|s| FORMS.iter().map(|f| (s.to_string(), f.to_string())))
            .collect();
    }
    for (scene, name) in &points {
        form(name)?;
        run_point(&out, scene, name).with_context(|| format!("{scene}:{name}"))?;
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("architecture: {e:#}");
            ExitCode::FAILURE
        }
    }
}
