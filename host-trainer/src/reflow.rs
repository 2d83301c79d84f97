//! Reflow: a training coupling made by a trained model (the teacher), so that the model trained
//! on it (the student) needs few solver steps.
//!
//! Flow matching on independent pairs of noise and data learns a field whose paths bend: its
//! samples are good only after many steps. Integrating a trained teacher from each start with
//! many steps gives a coupling of starts and ends that a field can follow on straight lines, so
//! a student trained on these fixed pairs lands near the teacher's many-step samples in one or
//! two. Each end is checked before it is kept, and a pair whose end fails keeps its own training
//! configuration instead (so every goal, and every part of the data, stays in the coupling):
//!
//! - a goal-conditioned teacher's end is refined onto the goal by the core's damped least
//!   squares (the same request as `armflow reach`: one draw, one solution) and kept when it is
//!   valid there (within the tolerance, inside the limits, collision-free), so the student learns
//!   to draw solutions, not the teacher's near-misses;
//! - an unconditioned teacher's end is kept when it is collision-free;
//! - either only when it is as clear of the obstacles as the training data (their margin).
//!
//! Every start comes from one generator stream in row order and each end needs no randomness,
//! so the coupling is the same on any number of threads.

use crate::data::Rejection;
use crate::scene::LoadedScene;
use crate::train::GoalData;
use crate::weights::LoadedWeights;
use anyhow::{Context, Result, ensure};
use armflow_core::Sampler;
use armflow_core::reach::{Goal, GoalKind, Request};
use armflow_core::rng::{Prng, SeedableRng};
use std::sync::atomic::{AtomicU64, Ordering};

/// What a reflow made: the start of every configuration and the end it is paired with, in
/// the training coordinates (a limited joint's latent, a periodic joint's angle).
#[derive(Clone, Debug)]
pub struct Coupling {
    /// One start per configuration, flat.
    pub starts: Vec<f32>,
    /// One end per configuration, flat: the teacher's (refined, for a goal model) or, where
    /// that failed its check, the configuration's own.
    pub ends: Vec<f32>,
    /// What was kept.
    pub report: Report,
}

/// The counts of a reflow (the `reflow` object of `train --json`).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Report {
    /// The teacher's file.
    pub teacher: String,
    /// The teacher's solver.
    pub solver: &'static str,
    /// The teacher's steps.
    pub steps: u32,
    /// Pairs made (one per configuration).
    pub pairs: usize,
    /// Pairs whose end is the teacher's (refined onto its goal, for a goal model).
    pub teacher_ends: usize,
    /// Wall time of the integration, refinement and checks, seconds.
    pub seconds: f64,
}

/// Pairs every configuration of `data` (angles, `scene`'s joints per row) with a start drawn
/// from `teacher`'s noise and the teacher's end from it, integrated by `sampler` (conditioned
/// on the configuration's goal when `goal` is given), checked as the module says and kept
/// only where `keep` (the rule the data were sampled by, with its clearance margin) keeps it
/// too. Starts come from the stream seeded `seed`.
///
/// # Errors
/// A teacher of another joint count, with a component table, or conditioned otherwise than
/// `goal` says; a non-finite end.
pub fn couple(
    scene: &LoadedScene,
    teacher: &LoadedWeights,
    sampler: &Sampler,
    data: &[f32],
    goal: Option<&GoalData>,
    keep: Rejection,
    seed: u64,
) -> Result<Coupling> {
    let start_time = std::time::Instant::now();
    let d = scene.joints();
    teacher.check_scene(scene)?;
    let arch = teacher.arch();
    ensure!(
        arch.components == 0,
        "{}: a teacher with a component table cannot be reflowed (its starts come from its table)",
        teacher.name
    );
    ensure!(
        arch.goal.map(|g| g.kind) == goal.map(|g| g.encoding.kind),
        "{}: the teacher is conditioned on {} but the student on {}",
        teacher.name,
        goal_name(arch.goal.map(|g| g.kind)),
        goal_name(goal.map(|g| g.encoding.kind)),
    );
    ensure!(
        arch.cond as usize == goal.map_or(0, |g| g.encoding.kind.encoded_width()),
        "{}: the teacher takes conditioning inputs other than a goal",
        teacher.name
    );
    let n = data.len() / d;
    let w = goal.map_or(0, |g| g.encoding.kind.encoded_width());
    let mut starts = vec![0.0f32; n * d];
    let mut rng = Prng::seed_from_u64(seed);
    for x0 in starts.chunks_exact_mut(d) {
        teacher.field.start(&mut rng, x0);
    }
    let mut ends = vec![0.0f32; n * d];
    let threads = std::thread::available_parallelism()
        .map_or(1, |t| t.get())
        .clamp(1, 16);
    let per = n.div_ceil(threads).max(1);
    let pb = crate::progress::bar(n as u64, "reflow");
    let (done, kept) = (AtomicU64::new(0), AtomicU64::new(0));
    let limits = scene.check.limits();
    std::thread::scope(|scope| -> Result<()> {
        let handles: Vec<_> = ends
            .chunks_mut(per * d)
            .zip(starts.chunks(per * d))
            .zip(data.chunks(per * d))
            .enumerate()
            .map(|(c, ((ends, starts), data))| {
                let (pb, done, kept) = (&pb, &done, &kept);
                scope.spawn(move || -> Result<()> {
                    let mut q = vec![0.0f32; d];
                    for (i, ((end, x0), own)) in ends
                        .chunks_exact_mut(d)
                        .zip(starts.chunks_exact(d))
                        .zip(data.chunks_exact(d))
                        .enumerate()
                    {
                        let row = c * per + i;
                        let cond = goal.map_or(&[][..], |g| &g.cond[row * w..(row + 1) * w]);
                        teacher
                            .field
                            .integrate_start(
                                sampler,
                                (x0, None),
                                cond,
                                &mut |_, x| end.copy_from_slice(x),
                                &mut q,
                            )
                            .with_context(|| format!("the teacher's sample {row}"))?;
                        let good = match goal {
                            Some(g) => refined(scene, g.encoding.kind, own, &mut q)?,
                            None => true,
                        } && keep.keeps(&*scene.check, &q);
                        if good {
                            if goal.is_some() {
                                end.copy_from_slice(&q);
                                limits.to_latent(end);
                            }
                            kept.fetch_add(1, Ordering::Relaxed);
                        } else {
                            end.copy_from_slice(own);
                            limits.to_latent(end);
                        }
                        let k = done.fetch_add(1, Ordering::Relaxed);
                        if k % 1024 == 0 {
                            pb.set_position(k);
                        }
                    }
                    Ok(())
                })
            })
            .collect();
        crate::sampling::join_all(handles, "reflow").map(drop)
    })?;
    pb.finish_and_clear();
    Ok(Coupling {
        starts,
        ends,
        report: Report {
            teacher: teacher.name.clone(),
            solver: sampler.solver().name(),
            steps: sampler.steps(),
            pairs: n,
            teacher_ends: kept.load(Ordering::Relaxed) as usize,
            seconds: start_time.elapsed().as_secs_f64(),
        },
    })
}

/// Refines the teacher's sample `q` onto the goal of the configuration `own` (its own tool
/// pose, of `kind`) as one draw of `armflow reach`'s request; on success `q` holds the
/// solution.
fn refined(scene: &LoadedScene, kind: GoalKind, own: &[f32], q: &mut [f32]) -> Result<bool> {
    let (p, r) = scene.check.tool_pose(own);
    let goal = match kind {
        GoalKind::Pose => Goal::pose(p, r),
        GoalKind::Position => Goal::position(p),
    }
    .map_err(|e| anyhow::anyhow!("a training configuration's goal: {e}"))?;
    let request = Request {
        draws: 1,
        solutions: 1,
        ..Request::default()
    };
    let drawn = q.to_vec();
    let mut draw = |out: &mut [f32]| {
        out.copy_from_slice(&drawn);
        Ok(())
    };
    let found = scene
        .check
        .reach(&goal, &request, &mut draw, &mut |_, _| {})
        .context("a goal model needs a spatial arm")?
        .map_err(|e| anyhow::anyhow!("refining the teacher's sample: {e}"))?;
    match found.kept.first() {
        Some(s) => {
            q.copy_from_slice(s);
            Ok(true)
        }
        None => Ok(false),
    }
}

/// A goal kind's name for a message, `no goal` for none.
fn goal_name(kind: Option<GoalKind>) -> &'static str {
    kind.map_or("no goal", GoalKind::name)
}
