//! Choosing the training data's clearance margin by measurement on held-out data.
//!
//! A margin keeps only configurations at least that far from every obstacle: the flow learns a
//! distribution that stays off the walls, so fewer of its samples cross them, but the
//! distribution it learns is no longer the free space's. The model cannot be more faithful
//! than its data, so the margin is chosen on the data alone, before training: for each margin
//! of the scene's ladder ([`PLANAR_LADDER`], [`SPATIAL_LADDER`], largest first), a held-out
//! sample of [`HELD_OUT`] configurations kept by that margin is measured against the large
//! reference sample of the free space, as `eval` measures a model (TV and coverage, the pair
//! figures on arms of more than two joints), beside an unfiltered sample of the same size (the
//! floor). The chosen margin is the largest whose TV is at most [`DATA_SLACK`] above the floor
//! and whose coverage at most [`DATA_SLACK`] below it: half of the 0.02 a trained model may be
//! off its floors, leaving the other half to the network. Zero always qualifies.
//!
//! ## Example
//! ```
//! use armflow_trainer::margin_choice::{MarginMeasured, pick};
//! let m = |margin, tv_excess| MarginMeasured { margin, kept_share: 1.0, tv_excess, coverage_deficit: 0.0 };
//! assert_eq!(pick(&[m(0.02, 0.03), m(0.01, 0.008), m(0.0, 0.0)]), 1);
//! ```

use crate::data::{Rejection, rejection_sample};
use crate::evaluation::Baseline;
use crate::scene::LoadedScene;
use crate::seeds::{Stream, derive};
use anyhow::Result;
use armflow_core::rng::{Prng, SeedableRng};
use serde::Serialize;

/// The margins tried on a planar scene (the link-to-obstacle distance, scene units).
pub const PLANAR_LADDER: [f32; 4] = [0.02, 0.01, 0.005, 0.0];
/// The margins tried on a spatial scene (metres between a moving link and an obstacle).
pub const SPATIAL_LADDER: [f32; 4] = [0.05, 0.02, 0.01, 0.0];
/// Held-out configurations measured for each margin.
pub const HELD_OUT: usize = 20_000;
/// How far above its floor the kept data's TV, and below it their coverage, may be.
pub const DATA_SLACK: f64 = 0.01;
/// Uniform draws behind each margin's kept share.
const SHARE_DRAWS: usize = 20_000;

/// One margin's measurement.
#[derive(Clone, Debug, Serialize)]
pub struct MarginMeasured {
    /// The margin.
    pub margin: f32,
    /// Share of uniform draws it keeps, against the free share at margin 0.
    pub kept_share: f64,
    /// TV of the kept held-out data against the reference, minus the floor's.
    pub tv_excess: f64,
    /// Coverage of the floor minus that of the kept held-out data.
    pub coverage_deficit: f64,
}

/// The measurement behind a margin choice, and the choice (serialised into `train --json`).
#[derive(Clone, Debug, Serialize)]
pub struct MarginChoice {
    /// Every margin of the ladder, largest first.
    pub candidates: Vec<MarginMeasured>,
    /// Index of the chosen one.
    pub chosen: usize,
}

impl MarginChoice {
    /// The chosen margin.
    pub fn margin(&self) -> f32 {
        self.candidates[self.chosen].margin
    }

    /// One line per margin, the chosen one marked, for `train`'s summary.
    pub fn table(&self) -> String {
        let mut s = format!(
            "margin choice ({HELD_OUT} held-out configurations each; the largest whose TV and coverage are within {DATA_SLACK} of the floor):\n"
        );
        for (i, c) in self.candidates.iter().enumerate() {
            s.push_str(&format!(
                "  {} margin {:<6} keeps {:>5.1}% of the free draws  tv +{:.4}  coverage -{:.4}\n",
                if i == self.chosen { "->" } else { "  " },
                c.margin,
                100.0 * c.kept_share,
                c.tv_excess,
                c.coverage_deficit,
            ));
        }
        s
    }
}

/// Index of the first (largest) margin in `all` within [`DATA_SLACK`] of the floor on both
/// figures; the last (zero) when none is.
pub fn pick(all: &[MarginMeasured]) -> usize {
    all.iter()
        .position(|c| c.tv_excess <= DATA_SLACK && c.coverage_deficit <= DATA_SLACK)
        .unwrap_or(all.len().saturating_sub(1))
}

/// Measures the scene's ladder on held-out data drawn from `seed`'s own streams, and picks.
///
/// # Errors
/// When rejection sampling gives up (a scene with almost no free space at some margin: that
/// margin is then skipped, but the reference itself must be drawable).
pub fn choose(scene: &LoadedScene, seed: u64) -> Result<MarginChoice> {
    let ladder = match scene.spatial() {
        Some(_) => SPATIAL_LADDER,
        None => PLANAR_LADDER,
    };
    let seed = derive(seed, Stream::Margin);
    let baseline = Baseline::compute(scene, seed)?;
    let d = scene.joints();
    let mut rng = Prng::seed_from_u64(seed);
    let floor = rejection_sample(
        &*scene.check,
        HELD_OUT,
        &mut rng,
        Rejection::default(),
        |_| {},
    )?;
    let (floor_tv, floor_coverage) = baseline.fidelity(&floor, d);
    let free_share = baseline.uniform_free_rate.max(f64::MIN_POSITIVE);
    let mut candidates = Vec::new();
    for margin in ladder {
        let opts = Rejection {
            margin: (margin > 0.0).then_some(margin),
        };
        let Ok(kept) = rejection_sample(&*scene.check, HELD_OUT, &mut rng, opts, |_| {}) else {
            continue;
        };
        let (tv, coverage) = baseline.fidelity(&kept, d);
        let share = kept_share(scene, opts, &mut rng) / free_share;
        candidates.push(MarginMeasured {
            margin,
            kept_share: share.min(1.0),
            tv_excess: tv - floor_tv,
            coverage_deficit: floor_coverage - coverage,
        });
    }
    let chosen = pick(&candidates);
    Ok(MarginChoice { candidates, chosen })
}

/// The share of [`SHARE_DRAWS`] uniform draws that `opts` keeps.
fn kept_share(scene: &LoadedScene, opts: Rejection, rng: &mut Prng) -> f64 {
    let mut q = vec![0.0f32; scene.joints()];
    let kept = (0..SHARE_DRAWS)
        .filter(|_| {
            scene.check.uniform(rng, &mut q);
            opts.keeps(&*scene.check, &q)
        })
        .count();
    kept as f64 / SHARE_DRAWS as f64
}
