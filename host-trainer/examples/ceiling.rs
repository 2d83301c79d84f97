//! Where a model's collisions are: how deep they go, and how far in C-space they lie from the
//! free space, against uniform draws' collisions and against the spacing of free samples.
//!
//! `cargo run --release -p armflow-trainer --example ceiling -- SCENE.toml W.postcard [K]`
//! samples `W` with Euler x `K` (default 8) on sampling seeds 0, 1 and 2 (10,000 samples each,
//! the samples `armflow eval --solver euler --steps K --seed S` measures), and prints one JSON
//! object: per seed and as the mean over the seeds,
//!
//! - `free_rate`: the model's collision-free share;
//! - `model_depth` and `uniform_depth`: the median and 90th percentile of how deep the
//!   colliding samples go (the negated signed clearance of the exact check, metres or scene
//!   units), the model's and those of 10,000 uniform draws;
//! - `model_gap`, `uniform_gap`: the median and 90th percentile of the C-space distance
//!   (radians; periodic joints wrapped) from each colliding sample to its nearest neighbour
//!   among 50,000 rejection samples of the free space;
//! - `free_spacing`: the same distance for 10,000 fresh rejection samples, the resolution at
//!   which that reference sees the free space;
//! - `within_spacing`: the share of the model's colliding samples whose gap is under the
//!   median free spacing, collisions a sampler of that resolution cannot tell from the
//!   boundary.
//!
//! A model whose collisions sit within the free samples' spacing of free space, and are shallow
//! against uniform draws', leaks across boundaries and thin walls (a blur of the free space's
//! edges); one whose collisions lie deep and far puts mass where there is none.

use anyhow::{Context, Result, anyhow};
use armflow_core::Solver;
use armflow_core::rng::{Prng, SeedableRng};
use armflow_trainer::data::{Rejection, rejection_sample};
use armflow_trainer::evaluation::ranges;
use armflow_trainer::pairs::Range;
use armflow_trainer::scene::LoadedScene;
use armflow_trainer::seeds::{Stream, derive};
use armflow_trainer::weights::LoadedWeights;
use serde::Serialize;
use std::path::PathBuf;
use std::process::ExitCode;

/// Samples per seed, as `armflow eval` draws by default.
const SAMPLES: usize = 10_000;
/// Rejection samples the gaps are measured against.
const REFERENCE: usize = 50_000;
/// Uniform draws whose collisions are the comparison.
const UNIFORM: usize = 10_000;
/// Fresh rejection samples whose nearest-reference distance is the free space's spacing.
const SPACING: usize = 10_000;
/// The sampling seeds.
const SEEDS: [u64; 3] = [0, 1, 2];

/// The median and the 90th percentile of a set of distances.
#[derive(Clone, Copy, Debug, Default, Serialize)]
struct Quantiles {
    median: f64,
    p90: f64,
}

impl Quantiles {
    fn of(mut v: Vec<f64>) -> Self {
        if v.is_empty() {
            return Self::default();
        }
        v.sort_by(f64::total_cmp);
        let at = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        Self {
            median: at(0.5),
            p90: at(0.9),
        }
    }

    fn mean(all: &[Self]) -> Self {
        let n = all.len().max(1) as f64;
        Self {
            median: all.iter().map(|q| q.median).sum::<f64>() / n,
            p90: all.iter().map(|q| q.p90).sum::<f64>() / n,
        }
    }
}

/// The figures, of one seed or as the mean over the seeds.
#[derive(Clone, Copy, Debug, Serialize)]
struct Figures {
    free_rate: f64,
    model_depth: Quantiles,
    uniform_depth: Quantiles,
    model_gap: Quantiles,
    uniform_gap: Quantiles,
    free_spacing: Quantiles,
    within_spacing: f64,
}

/// What one seed shows.
#[derive(Clone, Debug, Serialize)]
struct Seed {
    seed: u64,
    colliding: usize,
    #[serde(flatten)]
    figures: Figures,
}

/// The whole report: the mean over the seeds, then each seed.
#[derive(Clone, Debug, Serialize)]
struct Report {
    scene: String,
    weights: String,
    euler_steps: u32,
    samples_per_seed: usize,
    #[serde(flatten)]
    mean: Figures,
    seeds: Vec<Seed>,
}

/// The C-space distance of two configurations: periodic joints on the circle, limited ones on
/// the line.
fn distance(a: &[f32], b: &[f32], periodic: &[bool]) -> f32 {
    let mut sum = 0.0f32;
    for ((&x, &y), &p) in a.iter().zip(b).zip(periodic) {
        let mut d = (x - y).abs();
        if p {
            d %= std::f32::consts::TAU;
            d = d.min(std::f32::consts::TAU - d);
        }
        sum += d * d;
    }
    sum.sqrt()
}

/// Each point's distance to its nearest neighbour in `reference` (flat, `d` values each).
fn gaps(points: &[Vec<f32>], reference: &[f32], d: usize, periodic: &[bool]) -> Vec<f64> {
    points
        .iter()
        .map(|p| {
            reference
                .chunks_exact(d)
                .map(|r| distance(p, r, periodic))
                .fold(f32::INFINITY, f32::min) as f64
        })
        .collect()
}

fn measure(scene: &LoadedScene, w: &LoadedWeights, steps: u32, seed: u64) -> Result<Seed> {
    let d = scene.joints();
    let check = &*scene.check;
    let periodic: Vec<bool> = ranges(scene)
        .iter()
        .map(|r| *r == Range::PERIODIC)
        .collect();
    let sampler = w.sampler(Some(Solver::Euler), Some(steps))?;
    let cond = w.cond(None)?;
    let samples = armflow_trainer::sampling::draw(w, &sampler, &cond, SAMPLES, seed)?;
    let colliding: Vec<Vec<f32>> = samples
        .chunks_exact(d)
        .filter(|q| !check.is_free(q))
        .map(<[f32]>::to_vec)
        .collect();
    let mut rng = Prng::seed_from_u64(derive(seed, Stream::Uniform));
    let mut q = vec![0.0f32; d];
    let mut uniform = Vec::new();
    for _ in 0..UNIFORM {
        check.uniform(&mut rng, &mut q);
        if !check.is_free(&q) {
            uniform.push(q.clone());
        }
    }
    let mut rng = Prng::seed_from_u64(derive(seed, Stream::Reference));
    let reference = rejection_sample(check, REFERENCE, &mut rng, Rejection::default(), |_| {})?;
    let mut rng = Prng::seed_from_u64(derive(seed, Stream::Floor));
    let fresh = rejection_sample(check, SPACING, &mut rng, Rejection::default(), |_| {})?;
    let fresh: Vec<Vec<f32>> = fresh.chunks_exact(d).map(<[f32]>::to_vec).collect();
    let depth = |set: &[Vec<f32>]| {
        Quantiles::of(set.iter().map(|q| -f64::from(check.clearance(q))).collect())
    };
    let model_gaps = gaps(&colliding, &reference, d, &periodic);
    let free_spacing = Quantiles::of(gaps(&fresh, &reference, d, &periodic));
    let within = model_gaps
        .iter()
        .filter(|&&g| g < free_spacing.median)
        .count();
    Ok(Seed {
        seed,
        colliding: colliding.len(),
        figures: Figures {
            free_rate: 1.0 - colliding.len() as f64 / SAMPLES as f64,
            model_depth: depth(&colliding),
            uniform_depth: depth(&uniform),
            within_spacing: within as f64 / colliding.len().max(1) as f64,
            model_gap: Quantiles::of(model_gaps),
            uniform_gap: Quantiles::of(gaps(&uniform, &reference, d, &periodic)),
            free_spacing,
        },
    })
}

fn run() -> Result<Report> {
    let mut args = std::env::args_os().skip(1);
    let usage = "usage: ceiling SCENE.toml W.postcard [EULER_STEPS]";
    let scene_path = PathBuf::from(args.next().ok_or_else(|| anyhow!(usage))?);
    let weights_path = PathBuf::from(args.next().ok_or_else(|| anyhow!(usage))?);
    let steps: u32 = match args.next() {
        Some(k) => k
            .to_str()
            .and_then(|k| k.parse().ok())
            .filter(|&k| k > 0)
            .with_context(|| format!("{usage}: EULER_STEPS must be a positive count"))?,
        None => 8,
    };
    let scene = LoadedScene::load(Some(&scene_path))?;
    let w = LoadedWeights::load(Some(&weights_path))?;
    w.check_scene(&scene)?;
    let seeds = SEEDS
        .iter()
        .map(|&s| measure(&scene, &w, steps, s))
        .collect::<Result<Vec<_>>>()?;
    let all: Vec<Figures> = seeds.iter().map(|s| s.figures).collect();
    let mean = |f: fn(&Figures) -> f64| all.iter().map(f).sum::<f64>() / all.len() as f64;
    let quantiles =
        |f: fn(&Figures) -> Quantiles| Quantiles::mean(&all.iter().map(f).collect::<Vec<_>>());
    Ok(Report {
        scene: scene.name.clone(),
        weights: w.name.clone(),
        euler_steps: steps,
        samples_per_seed: SAMPLES,
        mean: Figures {
            free_rate: mean(|s| s.free_rate),
            model_depth: quantiles(|s| s.model_depth),
            uniform_depth: quantiles(|s| s.uniform_depth),
            model_gap: quantiles(|s| s.model_gap),
            uniform_gap: quantiles(|s| s.uniform_gap),
            free_spacing: quantiles(|s| s.free_spacing),
            within_spacing: mean(|s| s.within_spacing),
        },
        seeds,
    })
}

fn main() -> ExitCode {
    match run().and_then(|r| Ok(serde_json::to_string(&r)?)) {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
