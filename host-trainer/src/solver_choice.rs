//! Choosing a model's default solver by measurement: the cheapest one whose samples are as good
//! as the best one's.
//!
//! Every candidate in [`CANDIDATES`] draws [`CHOICE_SAMPLES`] fresh samples (a seed stream of its
//! own, so no later `eval` sees them) and is measured as `eval` measures: the free rate with its
//! 95% interval, the TV distance and the coverage (the pair figures on arms of more than two
//! joints). The best free rate sets the bar: a candidate qualifies when its free rate lies
//! inside the best's 95% interval and its TV and coverage are within [`QUALITY_SLACK`] of the
//! best of each. The chosen one is the qualifying candidate with the fewest network
//! evaluations (the first in the list among equals).
//!
//! When none qualifies, fidelity is not traded for free rate: among the *faithful* candidates
//! (TV and coverage within the slack of the best of each) the same rule runs against the best
//! free rate among them; when no candidate is faithful on both, the one that misses the best
//! TV or coverage by least wins (ties: the better free rate). Measured 2026-12-18 on the UR5
//! cell at 96 channels: Euler x 1 had the best free rate (93.3%) with a pair TV 0.036 above
//! the best; the rule takes midpoint x 2 (88.8%, within 0.001 of the best TV and coverage).
//!
//! ## Example
//! ```
//! use armflow_core::Solver;
//! use armflow_trainer::solver_choice::{Measured, pick};
//! let m = |solver, steps, nfe, free: f64, tv| Measured {
//!     solver, steps, nfe, free_rate: free, free_rate_ci95: [free - 0.002, free + 0.002],
//!     tv, coverage: 1.0,
//! };
//! let all = [m(Solver::Euler, 1, 1, 0.97, 0.05), m(Solver::Euler, 2, 2, 0.995, 0.051),
//!            m(Solver::Euler, 4, 4, 0.996, 0.05)];
//! assert_eq!(pick(&all), 1); // Euler x 2: inside the best's interval, TV within 0.005
//! ```

use crate::evaluation::{Baseline, EvalReport, evaluate};
use crate::scene::LoadedScene;
use crate::seeds::{Stream, derive};
use crate::weights::LoadedWeights;
use anyhow::Result;
use armflow_core::Solver;
use serde::Serialize;

/// The solvers a choice considers, cheapest first: Euler with 1, 2, 4 and 8 steps, the
/// midpoint rule with 2 and 4 (each midpoint step is two evaluations).
pub const CANDIDATES: [(Solver, u32); 6] = [
    (Solver::Euler, 1),
    (Solver::Euler, 2),
    (Solver::Euler, 4),
    (Solver::Midpoint, 2),
    (Solver::Euler, 8),
    (Solver::Midpoint, 4),
];

/// Fresh samples each candidate draws.
pub const CHOICE_SAMPLES: usize = 20_000;

/// How far a qualifying candidate's TV and coverage may be from the best of each.
pub const QUALITY_SLACK: f64 = 0.005;

/// One candidate's measurement.
#[derive(Clone, Debug, Serialize)]
pub struct Measured {
    /// The solver.
    #[serde(serialize_with = "solver_name")]
    pub solver: Solver,
    /// Its steps.
    pub steps: u32,
    /// Network evaluations per sample.
    pub nfe: u32,
    /// Share of its samples that are collision-free.
    pub free_rate: f64,
    /// The 95% Wilson interval of that share.
    pub free_rate_ci95: [f64; 2],
    /// TV distance to the reference (the mean pair TV on arms of more than two joints).
    pub tv: f64,
    /// Coverage of the reference (of the pair histograms on arms of more than two joints).
    pub coverage: f64,
}

/// A solver as its name (`euler`, `midpoint`), as the command line spells it.
fn solver_name<S: serde::Serializer>(s: &Solver, ser: S) -> Result<S::Ok, S::Error> {
    ser.serialize_str(s.name())
}

impl Measured {
    /// The figures of an `eval` report.
    pub fn of(r: &EvalReport, solver: Solver, steps: u32) -> Self {
        let (tv, coverage) = r
            .pairs
            .as_ref()
            .map_or((r.tv, r.coverage), |p| (p.model.mean_tv, p.model.coverage));
        Self {
            solver,
            steps,
            nfe: r.nfe,
            free_rate: r.free_rate,
            free_rate_ci95: r.free_rate_ci95,
            tv,
            coverage,
        }
    }
}

/// The measurement behind a choice, and the choice (serialised into `train --json`).
#[derive(Clone, Debug, Serialize)]
pub struct Choice {
    /// Every candidate the weights can run, in [`CANDIDATES`] order.
    pub candidates: Vec<Measured>,
    /// Index of the chosen one in `candidates`.
    pub chosen: usize,
    /// Fresh samples per candidate.
    pub samples: usize,
}

impl Choice {
    /// The chosen solver and its steps.
    pub fn solver(&self) -> (Solver, u32) {
        let c = &self.candidates[self.chosen];
        (c.solver, c.steps)
    }

    /// One line per candidate, the chosen one marked, for a command's summary.
    pub fn table(&self) -> String {
        let mut s = format!(
            "solver choice ({} fresh samples each; the cheapest inside the best free rate's 95% interval, TV and coverage within {QUALITY_SLACK} of the best):\n",
            self.samples
        );
        for (i, c) in self.candidates.iter().enumerate() {
            s.push_str(&format!(
                "  {} {:<8} x {:<2} {:>2} evaluations  free {:.2}% [{:.2}, {:.2}]  tv {:.4}  coverage {:.4}\n",
                if i == self.chosen { "->" } else { "  " },
                c.solver.name(),
                c.steps,
                c.nfe,
                100.0 * c.free_rate,
                100.0 * c.free_rate_ci95[0],
                100.0 * c.free_rate_ci95[1],
                c.tv,
                c.coverage,
            ));
        }
        s
    }
}

/// Index of the cheapest candidate in `all` that qualifies, else of the cheapest faithful one
/// that matches the best faithful free rate, else of the one that misses the best TV or
/// coverage by least (see the module text); 0 when `all` is empty.
pub fn pick(all: &[Measured]) -> usize {
    let tv = all.iter().map(|c| c.tv).fold(f64::INFINITY, f64::min);
    let coverage = all.iter().map(|c| c.coverage).fold(0.0, f64::max);
    // How far a candidate is from the best TV or the best coverage, whichever is further.
    let miss = |c: &Measured| (c.tv - tv).max(coverage - c.coverage);
    let faithful: Vec<usize> = (0..all.len())
        .filter(|&i| miss(&all[i]) <= QUALITY_SLACK)
        .collect();
    let everyone: Vec<usize> = (0..all.len()).collect();
    for pool in [&everyone, &faithful] {
        if let Some(i) = cheapest_matching_best(all, pool, &faithful) {
            return i;
        }
    }
    (0..all.len())
        .min_by(|&a, &b| {
            let (ca, cb) = (&all[a], &all[b]);
            miss(ca)
                .total_cmp(&miss(cb))
                .then(cb.free_rate.total_cmp(&ca.free_rate))
        })
        .unwrap_or(0)
}

/// The cheapest candidate of `eligible` (the first listed among equals) whose free rate lies
/// inside the 95% interval of the best free rate in `pool`; `None` when there is none.
fn cheapest_matching_best(all: &[Measured], pool: &[usize], eligible: &[usize]) -> Option<usize> {
    let best = pool
        .iter()
        .map(|&i| &all[i])
        .max_by(|a, b| a.free_rate.total_cmp(&b.free_rate))?;
    let floor = best.free_rate_ci95[0];
    eligible
        .iter()
        .copied()
        .filter(|&i| all[i].free_rate >= floor)
        .min_by_key(|&i| (all[i].nfe, i))
}

/// Measures every candidate the weights' time conditioning can run (an embedding runs all; a
/// baked table those whose times it holds) on `samples` fresh samples per candidate, and picks.
///
/// # Errors
/// When the weights do not fit the scene, or none of the candidates fits their table.
pub fn choose(scene: &LoadedScene, w: &LoadedWeights, seed: u64, samples: usize) -> Result<Choice> {
    w.check_scene(scene)?;
    let seed = derive(seed, Stream::Choice);
    let baseline = Baseline::compute(scene, seed)?;
    let cond = w.cond(None)?;
    let mut candidates = Vec::new();
    for (solver, steps) in CANDIDATES {
        if w.field.check_grid(solver, steps).is_err() {
            continue;
        }
        let sampler = w.sampler(Some(solver), Some(steps))?;
        let x = crate::sampling::draw(w, &sampler, &cond, samples, seed)?;
        let r = evaluate(scene, &w.name, &sampler, &x, 0.0, &baseline)?;
        candidates.push(Measured::of(&r, solver, steps));
    }
    if candidates.is_empty() {
        return Err(crate::error::input(format!(
            "{}: its time table fits none of the candidate solvers",
            w.name
        )));
    }
    let chosen = pick(&candidates);
    Ok(Choice {
        candidates,
        chosen,
        samples,
    })
}
