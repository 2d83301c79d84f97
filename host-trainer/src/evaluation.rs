//! How well a model's samples match a scene's free space: the free rate with its interval, the
//! distance to uniform-on-free-space samples and the coverage, each beside its noise floor.
//!
//! The expensive part that depends only on the scene and the seed, the uniform baseline and the
//! large rejection sample, is a [`Baseline`] computed once and shared by every evaluation and
//! figure of one run.

use crate::data::{Rejection, rejection_sample, uniform_free_share};
use crate::metrics::{Histogram2, Z95, wilson};
use crate::pairs::{PairHistograms, PairSummary, Range, summarize};
use crate::scene::LoadedScene;
use crate::seeds::{Stream, derive};
use crate::weights::LoadedWeights;
use anyhow::Result;
use armflow_core::Sampler;
use armflow_core::rng::{Prng, SeedableRng};
use serde::Serialize;
use std::io::Write;

/// Uniform draws for the baseline free rate.
pub const UNIFORM_DRAWS: usize = 200_000;
/// Size of the rejection sample of the free space the model is compared with.
pub const REFERENCE_SAMPLES: usize = 200_000;

/// Everything `eval` measures; serialised as the `--json` object.
#[derive(Clone, Debug, Serialize)]
pub struct EvalReport {
    /// Share of model samples that are collision-free.
    pub free_rate: f64,
    /// Its 95% Wilson interval `[lo, hi]`.
    pub free_rate_ci95: [f64; 2],
    /// Share of uniform draws that are collision-free.
    pub uniform_free_rate: f64,
    /// Network evaluations per sample.
    pub nfe: u32,
    /// TV distance between the model's and the reference's 32x32 histograms of joints 1-2.
    pub tv: f64,
    /// The same for an independent rejection sample of `n` (the noise floor of `tv`).
    pub tv_floor: f64,
    /// Share of the reference's occupied cells the model's samples reach.
    pub coverage: f64,
    /// The same for the independent rejection sample.
    pub coverage_floor: f64,
    /// Wall time of drawing the model's samples.
    pub sample_seconds: f64,
    /// Number of model samples.
    pub n: usize,
    /// Joints of the arm.
    pub joints: usize,
    /// The solver used.
    pub solver: String,
    /// The step count used.
    pub steps: u32,
    /// The seed.
    pub seed: u64,
    /// The scene's name.
    pub scene: String,
    /// The weights' name.
    pub weights: String,
    /// Uniform draws behind `uniform_free_rate`.
    pub uniform_draws: usize,
    /// Size of the reference sample.
    pub reference_samples: usize,
    /// Samples outside a joint limit (0 by construction: the sampler maps limited joints
    /// through `tanh`).
    pub outside_limits: usize,
    /// The pair-histogram figures, for arms of more than two joints.
    pub pairs: Option<PairReport>,
    /// What the colliding samples hit first, for arms whose check names it (spatial arms).
    pub contacts: Option<Vec<ContactCount>>,
    /// How the samples were screened, when they were.
    pub screen: Option<ScreenUse>,
}

/// How a screened evaluation's samples were drawn.
#[derive(Clone, Debug, Serialize)]
pub struct ScreenUse {
    /// The screen file.
    pub file: String,
    /// The probability threshold.
    pub threshold: f64,
    /// The candidate cap.
    pub cap: u32,
    /// Candidates drawn (and integrated) per sample handed out.
    pub candidates_per_sample: f64,
    /// Share of the samples the screen passed (the rest hit the cap).
    pub passed: f64,
    /// Multiply-accumulates of one score, beside the model's of one evaluation.
    pub macs: usize,
    /// The model's multiply-accumulates of one network evaluation.
    pub model_macs: usize,
}

/// The 16 x 16 pair-histogram figures of `eval` (each joint over its own range), each beside its
/// floor: the same figure for a fresh rejection sample of the model's sample count.
#[derive(Clone, Debug, Serialize)]
pub struct PairReport {
    /// The model's samples against the reference.
    pub model: PairSummary,
    /// A fresh exact sample of the same size against the reference.
    pub floor: PairSummary,
}

/// How many colliding samples hit one thing first.
#[derive(Clone, Debug, Serialize)]
pub struct ContactCount {
    /// What was hit: `limit q3`, `obstacle 2 (box)`, `self links 1-4`.
    pub what: String,
    /// Samples that hit it first.
    pub count: usize,
}

/// What every evaluation on one scene with one seed compares against: the uniform sampler's
/// free rate and the histogram of a large rejection sample of the free space.
#[derive(Clone, Debug)]
pub struct Baseline {
    /// Share of [`UNIFORM_DRAWS`] uniform draws that are collision-free.
    pub uniform_free_rate: f64,
    /// Histogram of [`REFERENCE_SAMPLES`] rejection samples.
    reference: Histogram2,
    /// Their pair histograms, for arms of more than two joints.
    reference_pairs: Option<PairHistograms>,
    /// The axis range of each joint: its limits, or [-pi, pi).
    pub ranges: Vec<Range>,
    /// The seed it was drawn with.
    seed: u64,
}

/// The share of [`UNIFORM_DRAWS`] uniform draws on `scene` that are collision-free, from the
/// seed's uniform stream (with a progress bar).
pub fn uniform_free_rate(scene: &LoadedScene, seed: u64) -> f64 {
    let pb = crate::progress::bar(UNIFORM_DRAWS as u64, "uniform");
    let mut rng = Prng::seed_from_u64(derive(seed, Stream::Uniform));
    let share = uniform_free_share(&*scene.check, UNIFORM_DRAWS, &mut rng, |i| {
        pb.set_position(i as u64)
    });
    pb.finish_and_clear();
    share
}

impl Baseline {
    /// Draws the baseline of `scene` for `seed` (with progress bars: a few seconds).
    pub fn compute(scene: &LoadedScene, seed: u64) -> Result<Self> {
        let uniform_free_rate = uniform_free_rate(scene, seed);

        let pb = crate::progress::bar(REFERENCE_SAMPLES as u64, "reference");
        let mut rng = Prng::seed_from_u64(derive(seed, Stream::Reference));
        let reference = rejection_sample(
            &*scene.check,
            REFERENCE_SAMPLES,
            &mut rng,
            Rejection::default(),
            |i| pb.set_position(i as u64),
        )?;
        pb.finish_and_clear();
        let d = scene.joints();
        let ranges = ranges(scene);
        Ok(Self {
            uniform_free_rate,
            reference: Histogram2::of(&reference, d),
            reference_pairs: (d > 2).then(|| PairHistograms::of(&reference, d, &ranges)),
            ranges,
            seed,
        })
    }
}

impl Baseline {
    /// The TV distance and the coverage of `samples` (flat, `D` values each) against the
    /// reference: of the joints 1-2 histogram on a two-joint arm, the mean pair TV and the
    /// pooled pair coverage on more joints (the figures the solver and margin choices compare).
    pub fn fidelity(&self, samples: &[f32], d: usize) -> (f64, f64) {
        match &self.reference_pairs {
            Some(reference) => {
                let s = summarize(&PairHistograms::of(samples, d, &self.ranges), reference);
                (s.mean_tv, s.coverage)
            }
            None => {
                let h = Histogram2::of(samples, d);
                (h.tv(&self.reference), h.coverage_of(&self.reference))
            }
        }
    }
}

/// A model's samples on a scene, measured against `baseline` (drawn for the same scene).
///
/// `samples` are flat (`n * D`), drawn from the model named `weights` with `sampler` in
/// `sample_seconds`; the noise floors come from an independent rejection sample of the same
/// size, seeded from the baseline's seed.
pub fn evaluate(
    scene: &LoadedScene,
    weights: &str,
    sampler: &Sampler,
    samples: &[f32],
    sample_seconds: f64,
    baseline: &Baseline,
) -> Result<EvalReport> {
    let d = scene.joints();
    let n = samples.len() / d;
    if n == 0 {
        return Err(crate::error::input("--n must be at least 1"));
    }
    let free = samples
        .chunks_exact(d)
        .filter(|q| scene.check.is_free(q))
        .count();
    let (lo, hi) = wilson(free as u64, n as u64, Z95);
    let seed = baseline.seed;
    let mut rng = Prng::seed_from_u64(derive(seed, Stream::Floor));
    let floor = rejection_sample(&*scene.check, n, &mut rng, Rejection::default(), |_| {})?;
    let h_ref = &baseline.reference;
    let h_model = Histogram2::of(samples, d);
    let h_floor = Histogram2::of(&floor, d);
    let pairs = baseline
        .reference_pairs
        .as_ref()
        .map(|reference| PairReport {
            model: summarize(&PairHistograms::of(samples, d, &baseline.ranges), reference),
            floor: summarize(&PairHistograms::of(&floor, d, &baseline.ranges), reference),
        });
    let limits = scene.check.limits();
    let outside_limits = samples
        .chunks_exact(d)
        .filter(|q| !limits.contains(q))
        .count();
    let contacts = contact_counts(scene, samples);
    Ok(EvalReport {
        free_rate: free as f64 / n as f64,
        free_rate_ci95: [lo, hi],
        uniform_free_rate: baseline.uniform_free_rate,
        nfe: sampler.nfe(),
        tv: h_model.tv(h_ref),
        tv_floor: h_floor.tv(h_ref),
        coverage: h_model.coverage_of(h_ref),
        coverage_floor: h_floor.coverage_of(h_ref),
        sample_seconds,
        n,
        joints: d,
        solver: sampler.solver().name().to_string(),
        steps: sampler.steps(),
        seed,
        scene: scene.name.clone(),
        weights: weights.to_string(),
        uniform_draws: UNIFORM_DRAWS,
        reference_samples: REFERENCE_SAMPLES,
        outside_limits,
        pairs,
        contacts,
        screen: None,
    })
}

/// `n` samples of `weights` with `sampler` (and the conditioning inputs `cond`) for each of
/// `seeds`, each timed and evaluated against its own seed's [`Baseline`]; with the first
/// seed's samples (empty without seeds), for figures of the same draw. With a `screen`, the
/// samples are screened ([`crate::screen::draw_screened`]) and the time includes the screen.
pub fn evaluate_seeds(
    scene: &LoadedScene,
    weights: &LoadedWeights,
    sampler: &Sampler,
    cond: &[f32],
    n: usize,
    seeds: &[u64],
    screen: Option<&crate::screen::LoadedScreen>,
) -> Result<(Vec<EvalReport>, Vec<f32>)> {
    let mut runs = Vec::with_capacity(seeds.len());
    let mut first = None;
    for &seed in seeds {
        let start = std::time::Instant::now();
        let (samples, used) = match screen {
            None => (
                crate::sampling::draw(weights, sampler, cond, n, seed)?,
                None,
            ),
            Some(s) => {
                let drawn = crate::screen::draw_screened(weights, sampler, cond, s, n, seed)?;
                let used = ScreenUse {
                    file: s.name.clone(),
                    threshold: crate::train::screen::probability(s.arch().threshold),
                    cap: s.arch().candidates,
                    candidates_per_sample: drawn.candidates as f64 / n.max(1) as f64,
                    passed: drawn.passed as f64 / n.max(1) as f64,
                    macs: s.arch().macs(),
                    model_macs: weights.arch().macs_per_eval(),
                };
                (drawn.q, Some(used))
            }
        };
        let seconds = start.elapsed().as_secs_f64();
        let baseline = Baseline::compute(scene, seed)?;
        let mut report = evaluate(scene, &weights.name, sampler, &samples, seconds, &baseline)?;
        report.screen = used;
        runs.push(report);
        first.get_or_insert(samples);
    }
    Ok((runs, first.unwrap_or_default()))
}

/// The axis range of each of the scene's joints: its limits, or [-pi, pi) when periodic.
pub fn ranges(scene: &LoadedScene) -> Vec<Range> {
    let limits = scene.check.limits();
    (0..scene.joints())
        .map(|j| match limits.get(j) {
            Some([lo, hi]) => Range::new(lo, hi),
            None => Range::PERIODIC,
        })
        .collect()
}

/// What the colliding samples hit first, most frequent first; `None` when the scene's check
/// does not name contacts.
fn contact_counts(scene: &LoadedScene, samples: &[f32]) -> Option<Vec<ContactCount>> {
    let d = scene.joints();
    let mut counts: std::collections::BTreeMap<String, usize> = Default::default();
    let mut named = false;
    for q in samples.chunks_exact(d) {
        if let Some(hit) = scene.check.contact(q) {
            named = true;
            *counts.entry(hit.to_string()).or_default() += 1;
        }
    }
    if !named && samples.chunks_exact(d).any(|q| !scene.check.is_free(q)) {
        return None;
    }
    let mut list: Vec<ContactCount> = counts
        .into_iter()
        .map(|(what, count)| ContactCount { what, count })
        .collect();
    list.sort_by(|a, b| b.count.cmp(&a.count).then(a.what.cmp(&b.what)));
    Some(list)
}

/// A figure measured once per sampling seed: its mean and its range over the seeds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Spread {
    /// The mean over the seeds.
    pub mean: f64,
    /// The smallest value.
    pub min: f64,
    /// The largest value.
    pub max: f64,
}

impl Spread {
    /// The spread of `values` (all zero for none).
    ///
    /// ```
    /// use armflow_trainer::evaluation::Spread;
    /// let s = Spread::of([0.9955, 0.9938, 0.9935]);
    /// assert_eq!((s.min, s.max), (0.9935, 0.9955));
    /// assert!((s.mean - 0.9942667).abs() < 1e-6);
    /// ```
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        let (mut sum, mut n) = (0.0, 0usize);
        let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values {
            sum += v;
            n += 1;
            min = min.min(v);
            max = max.max(v);
        }
        if n == 0 {
            return Self {
                mean: 0.0,
                min: 0.0,
                max: 0.0,
            };
        }
        Self {
            mean: sum / n as f64,
            min,
            max,
        }
    }

    /// As a percentage with its range: `99.43% (99.35-99.55)`.
    pub fn percent(&self) -> String {
        format!(
            "{:.2}% ({:.2}-{:.2})",
            100.0 * self.mean,
            100.0 * self.min,
            100.0 * self.max
        )
    }

    /// As a signed difference with its range: `+0.0150 (+0.0120 to +0.0180)`.
    pub fn signed(&self) -> String {
        format!("{:+.4} ({:+.4} to {:+.4})", self.mean, self.min, self.max)
    }

    /// As a plain number with its range: `1.153 (1.149-1.158)`.
    pub fn plain(&self) -> String {
        format!("{:.3} ({:.3}-{:.3})", self.mean, self.min, self.max)
    }
}

/// One model evaluated with several sampling seeds: each seed's report, and the figures people
/// compare as their mean and range (one seed overstates or understates a free rate by a few
/// tenths of a point).
#[derive(Clone, Debug, Serialize)]
pub struct SeedSummary {
    /// The sampling seeds, in the order of `runs`.
    pub seeds: Vec<u64>,
    /// Share of the model's samples that are collision-free.
    pub free_rate: Spread,
    /// Share of uniform draws that are collision-free.
    pub uniform_free_rate: Spread,
    /// The TV distance minus its noise floor: of joints 1-2 on a two-joint arm, the mean pair
    /// TV on more joints.
    pub tv_above_floor: Spread,
    /// The coverage minus its floor (pair coverage on more than two joints).
    pub coverage_above_floor: Spread,
    /// Candidates drawn per sample, for screened runs.
    pub candidates_per_sample: Option<Spread>,
    /// The report of each seed.
    pub runs: Vec<EvalReport>,
}

impl SeedSummary {
    /// The summary of `runs` (one per seed, the same model, scene and sample count).
    pub fn of(runs: Vec<EvalReport>) -> Self {
        let tv = |r: &EvalReport| match &r.pairs {
            Some(p) => p.model.mean_tv - p.floor.mean_tv,
            None => r.tv - r.tv_floor,
        };
        let coverage = |r: &EvalReport| match &r.pairs {
            Some(p) => p.model.coverage - p.floor.coverage,
            None => r.coverage - r.coverage_floor,
        };
        Self {
            seeds: runs.iter().map(|r| r.seed).collect(),
            free_rate: Spread::of(runs.iter().map(|r| r.free_rate)),
            uniform_free_rate: Spread::of(runs.iter().map(|r| r.uniform_free_rate)),
            tv_above_floor: Spread::of(runs.iter().map(tv)),
            coverage_above_floor: Spread::of(runs.iter().map(coverage)),
            candidates_per_sample: runs
                .iter()
                .map(|r| r.screen.as_ref().map(|s| s.candidates_per_sample))
                .collect::<Option<Vec<f64>>>()
                .map(Spread::of),
            runs,
        }
    }
}

/// Writes a summary over seeds as a table (the figures' mean and range, then a line per seed),
/// or as one JSON object.
pub fn write_seed_summary(s: &SeedSummary, json: bool, out: &mut dyn Write) -> Result<()> {
    if json {
        writeln!(out, "{}", serde_json::to_string(s)?)?;
        return Ok(());
    }
    let Some(first) = s.runs.first() else {
        return Ok(());
    };
    let seeds: Vec<String> = s.seeds.iter().map(u64::to_string).collect();
    let (tv, cov) = if first.pairs.is_some() {
        ("pair TV - floor", "pair cov. - floor")
    } else {
        ("TV - floor", "coverage - floor")
    };
    write_what(first, out)?;
    writeln!(
        out,
        "samples            {} per seed, seeds {}",
        first.n,
        seeds.join(", ")
    )?;
    writeln!(
        out,
        "free rate          {}  (mean and range over the seeds)",
        s.free_rate.percent()
    )?;
    writeln!(out, "uniform free rate  {}", s.uniform_free_rate.percent())?;
    writeln!(out, "{tv:<19}{}", s.tv_above_floor.signed())?;
    writeln!(out, "{cov:<19}{}", s.coverage_above_floor.signed())?;
    if let (Some(c), Some(screen)) = (&s.candidates_per_sample, &first.screen) {
        write_screen(screen, out)?;
        writeln!(out, "candidates/sample  {}", c.plain())?;
    }
    for r in &s.runs {
        writeln!(
            out,
            "  seed {:<12} {:.2}% free (95% CI {:.2}-{:.2}), TV {:.4} (floor {:.4}), coverage {:.2}% (floor {:.2}%), {:.1} us per sample",
            r.seed,
            100.0 * r.free_rate,
            100.0 * r.free_rate_ci95[0],
            100.0 * r.free_rate_ci95[1],
            r.tv,
            r.tv_floor,
            100.0 * r.coverage,
            100.0 * r.coverage_floor,
            1e6 * r.sample_seconds / r.n.max(1) as f64
        )?;
    }
    Ok(())
}

/// The lines naming what a report measured: the scene, the weights and the sampler.
fn write_what(r: &EvalReport, out: &mut dyn Write) -> Result<()> {
    writeln!(out, "scene              {}", r.scene)?;
    writeln!(out, "weights            {}", r.weights)?;
    writeln!(
        out,
        "sampler            {}, {} steps, {} network evaluations per sample",
        r.solver, r.steps, r.nfe
    )?;
    Ok(())
}

/// Writes a report as a table, or as one JSON object.
pub fn write_report(r: &EvalReport, json: bool, out: &mut dyn Write) -> Result<()> {
    if json {
        writeln!(out, "{}", serde_json::to_string(r)?)?;
        return Ok(());
    }
    write_what(r, out)?;
    writeln!(out, "samples            {} (seed {})", r.n, r.seed)?;
    writeln!(
        out,
        "free rate          {:.2}%  (95% CI {:.2}% to {:.2}%)",
        100.0 * r.free_rate,
        100.0 * r.free_rate_ci95[0],
        100.0 * r.free_rate_ci95[1]
    )?;
    writeln!(
        out,
        "uniform free rate  {:.2}%  ({} draws)",
        100.0 * r.uniform_free_rate,
        r.uniform_draws
    )?;
    writeln!(
        out,
        "TV (joints 1-2)    {:.4}  (floor {:.4}: {} rejection samples vs {} reference)",
        r.tv, r.tv_floor, r.n, r.reference_samples
    )?;
    writeln!(
        out,
        "coverage           {:.2}%  (floor {:.2}%)",
        100.0 * r.coverage,
        100.0 * r.coverage_floor
    )?;
    if let Some(p) = &r.pairs {
        writeln!(
            out,
            "pair TV, mean      {:.4}  (floor {:.4}; 16x16 histograms of all {} joint pairs)",
            p.model.mean_tv,
            p.floor.mean_tv,
            r.joints * (r.joints - 1) / 2
        )?;
        writeln!(
            out,
            "pair TV, worst     {:.4}  (q{}-q{}; floor {:.4})",
            p.model.worst_tv,
            p.model.worst_pair[0] + 1,
            p.model.worst_pair[1] + 1,
            p.floor.worst_tv
        )?;
        writeln!(
            out,
            "pair coverage      {:.2}%  (floor {:.2}%)",
            100.0 * p.model.coverage,
            100.0 * p.floor.coverage
        )?;
    }
    if r.outside_limits > 0 {
        writeln!(out, "outside limits     {} samples", r.outside_limits)?;
    }
    if let Some(c) = r.contacts.as_ref().filter(|c| !c.is_empty()) {
        let list: Vec<String> = c
            .iter()
            .map(|c| {
                format!(
                    "{} {:.2}%",
                    c.what,
                    100.0 * c.count as f64 / r.n.max(1) as f64
                )
            })
            .collect();
        writeln!(out, "collisions         {}", list.join(", "))?;
    }
    if let Some(s) = &r.screen {
        write_screen(s, out)?;
    }
    let per = 1e6 * r.sample_seconds / r.n.max(1) as f64;
    writeln!(
        out,
        "sampling time      {:.3} s  ({per:.1} us per sample)",
        r.sample_seconds
    )?;
    Ok(())
}

/// The line describing a screened draw.
fn write_screen(s: &ScreenUse, out: &mut dyn Write) -> Result<()> {
    writeln!(
        out,
        "screen             {} (p >= {:.3}, cap {}): {:.3} candidates per sample, {:.2}% passed; a score {} MACs against {} a network evaluation",
        s.file,
        s.threshold,
        s.cap,
        s.candidates_per_sample,
        100.0 * s.passed,
        s.macs,
        s.model_macs
    )?;
    Ok(())
}
