//! `armflow reach`: collision-free IK solutions for tool goals. Candidates come from a
//! goal-conditioned model (or, with `--baseline`, uniformly from inside the limits), each is
//! refined by the core's damped least squares and checked exactly, and up to `--solutions`
//! different valid ones are kept per goal (the core's `reach::Request`).
//!
//! Also `armflow goals`: goal files from the tool poses of fresh free configurations.

use crate::cli::{GoalsArgs, ReachArgs};
use crate::data::{Rejection, rejection_sample};
use crate::error::input;
use crate::scene::LoadedScene;
use crate::seeds::{Stream, derive};
use crate::weights::LoadedWeights;
use anyhow::Result;
use armflow_core::reach::{
    Goal, GoalKind, Outcome, Refine, Request, Tolerance, distance, request_seed,
};
use armflow_core::rng::{Prng, SeedableRng};
use serde::Serialize;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// The header of a pose-goal file.
pub const POSE_HEADER: &str = "x,y,z,qx,qy,qz,qw";
/// The header of a position-goal file.
pub const POSITION_HEADER: &str = "x,y,z";

/// What `reach --json` prints.
#[derive(Clone, Debug, Serialize)]
pub struct ReachReport {
    /// Goals in the file.
    pub goals: usize,
    /// Goals with at least one valid solution.
    pub solved: usize,
    /// Candidates drawn.
    pub draws: u64,
    /// Candidates that ended valid (within tolerance, inside the limits, collision-free).
    pub valid_draws: u64,
    /// Candidates that met the tolerance in collision.
    pub collided: u64,
    /// Refinement iterations in total.
    pub iterations: u64,
    /// `valid_draws / draws`.
    pub valid_per_draw: f64,
    /// Solutions kept (written to `--out`).
    pub kept: usize,
    /// Median distance of the drawn candidates' tool points from their goals, before
    /// refinement (absent for the baseline).
    pub raw_position_error_median_m: Option<f64>,
    /// Median rotation angle of the drawn candidates from their goals, before refinement
    /// (absent for the baseline and for position goals).
    pub raw_rotation_error_median_rad: Option<f64>,
    /// Mean over goals with two or more kept solutions of their mean pairwise joint distance
    /// (periodic joints wrapped), radians.
    pub mean_pairwise_distance_rad: Option<f64>,
    /// Wall time of drawing, refining and checking, per valid draw, microseconds.
    pub us_per_valid_solution: Option<f64>,
    /// Wall time of drawing, refining and checking, seconds.
    pub seconds: f64,
    /// `model` or `baseline`.
    pub starts: &'static str,
    /// `pose` or `position`.
    pub goal_kind: &'static str,
    /// The request: draws, solutions and refinement cap per goal.
    pub budget: [u32; 3],
}

/// Reads a goal file: the header `x,y,z,qx,qy,qz,qw` (pose goals) or `x,y,z` (position
/// goals), then one goal per line; blank lines are skipped. Errors name the file and the
/// goal's 0-based row (the `goal` column of `reach --out`).
pub fn read_goals(path: &Path) -> Result<Vec<Goal>> {
    let name = path.display().to_string();
    let text = String::from_utf8(crate::io::read(path)?)
        .map_err(|_| input(format!("{name}: not UTF-8 text")))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let head = lines.next().map(|l| l.replace(' ', "")).unwrap_or_default();
    let kind = match head.as_str() {
        POSE_HEADER => GoalKind::Pose,
        POSITION_HEADER => GoalKind::Position,
        _ => {
            return Err(input(format!(
                "{name}: the header must be `{POSE_HEADER}` (pose goals) or `{POSITION_HEADER}` (position goals)"
            )));
        }
    };
    let width = if kind == GoalKind::Pose { 7 } else { 3 };
    let mut goals = Vec::new();
    for (row, line) in lines.enumerate() {
        let v: Vec<f32> = line
            .split(',')
            .map(|f| f.trim().parse::<f32>())
            .collect::<Result<_, _>>()
            .map_err(|_| input(format!("{name}: row {row}: not a list of numbers")))?;
        if v.len() != width {
            return Err(input(format!(
                "{name}: row {row}: expected {width} numbers, found {}",
                v.len()
            )));
        }
        let goal = match kind {
            GoalKind::Pose => Goal::pose([v[0], v[1], v[2]], [v[3], v[4], v[5], v[6]]),
            GoalKind::Position => Goal::position([v[0], v[1], v[2]]),
        };
        goals.push(goal.map_err(|e| input(format!("{name}: row {row}: {e}")))?);
    }
    if goals.is_empty() {
        return Err(input(format!("{name}: no goals after the header")));
    }
    Ok(goals)
}

/// A kept solution: the goal's row and the configuration.
pub type Kept = (usize, Vec<f32>);

/// Where a request's candidates come from.
enum Starts<'a> {
    /// A goal-conditioned model and its sampler.
    Model(&'a LoadedWeights, armflow_core::Sampler),
    /// Uniform draws inside the limits.
    Uniform,
}

/// Runs the request of `args` on every goal; returns the report and the kept solutions
/// (`(goal row, configuration)`).
pub fn reach(args: &ReachArgs) -> Result<(ReachReport, Vec<Kept>)> {
    let scene = LoadedScene::load(args.scene.as_deref())?;
    scene.require_spatial("reach")?;
    let goals = read_goals(&args.goals)?;
    let kind = goals[0].kind();
    let weights = match (&args.weights, args.baseline) {
        (None, false) => {
            return Err(input(
                "--weights: a goal-conditioned model is needed (armflow train --goal), or --baseline",
            ));
        }
        (Some(path), _) => Some(LoadedWeights::load(Some(path))?),
        (None, true) => None,
    };
    if let Some(w) = &weights {
        w.check_scene(&scene)?;
        takes_goals(w, kind, &args.goals.display().to_string())?;
    }
    let starts = match (&weights, args.baseline) {
        (Some(w), false) => Starts::Model(w, w.sampler(args.solver, args.steps)?),
        _ => Starts::Uniform,
    };
    let request = Request {
        draws: args.draws,
        solutions: args.solutions,
        distinct: 0.05,
        refine: Refine {
            iterations: args.iterations,
            tolerance: Tolerance {
                position: args.position_tolerance,
                rotation: args.rotation_tolerance.to_radians(),
            },
            damping: args.damping,
            max_step: args.max_step,
        },
    };
    run_request(&scene, &goals, &starts, &request, args.seed)
}

/// `Ok` when `w` is a goal-conditioned model of `kind` goals, else an input error naming
/// `source`, where the goals come from.
pub(crate) fn takes_goals(w: &LoadedWeights, kind: GoalKind, source: &str) -> Result<()> {
    match w.arch().goal {
        None => Err(input(format!(
            "{}: not a goal-conditioned model (train one with armflow train --goal)",
            w.name
        ))),
        Some(g) if g.kind != kind => Err(input(format!(
            "{}: the model takes {} goals but {source} holds {} goals",
            w.name,
            g.kind.name(),
            kind.name()
        ))),
        Some(_) => Ok(()),
    }
}

/// The model's conditioning input for `goal` (the weights' goal encoding of it).
pub(crate) fn goal_cond(w: &LoadedWeights, goal: &Goal) -> Result<Vec<f32>> {
    let mut cond = vec![0.0f32; goal.kind().encoded_width()];
    if let Some(enc) = w.arch().goal {
        enc.encode(goal, &mut cond)
            .map_err(|e| input(e.to_string()))?;
    }
    Ok(cond)
}

/// One goal's request with candidates from `w` (what `plot --goal` draws): the report and
/// the kept solutions.
pub(crate) fn reach_one(
    scene: &LoadedScene,
    w: &LoadedWeights,
    sampler: armflow_core::Sampler,
    goal: &Goal,
    seed: u64,
) -> Result<(ReachReport, Vec<Kept>)> {
    let starts = Starts::Model(w, sampler);
    run_request(
        scene,
        std::slice::from_ref(goal),
        &starts,
        &Request::default(),
        seed,
    )
}

/// Model candidates drawn a block at a time: the model's batched integrator (the host's
/// vector instructions) gives each candidate the bits one-at-a-time sampling would, from the
/// same generator in the same order, at a fraction of the cost; a request that stops early
/// leaves at most a block's remainder unused (its cost is in the timing).
#[derive(Default)]
struct Pool {
    /// The last block integrated, `D` values a candidate.
    block: Vec<f32>,
    /// Candidates of it handed out.
    used: usize,
    /// Candidates integrated for this request so far.
    drawn: u32,
}

impl Pool {
    /// Candidates integrated at once: one block of the batch path's lanes with AVX2. A request
    /// keeps its first valid solutions, so a larger block mostly integrates candidates it
    /// never refines. On 4,000 Panda pose goals at the default budget (8 solutions from at most
    /// 16 draws), whole runs took 1.33x as long with blocks of 1 (one at a time), 1.32x with
    /// 4 and 1.05x with 16 as with blocks of 8 (medians of 7 runs each, AVX2).
    const BLOCK: u32 = 8;

    /// The request's next candidate into `q`, integrating the next block (at most `budget`
    /// candidates in all) when this one is used up.
    fn next(
        &mut self,
        w: &LoadedWeights,
        sampler: &armflow_core::Sampler,
        rng: &mut Prng,
        cond: &[f32],
        budget: u32,
        q: &mut [f32],
    ) -> Result<(), armflow_core::InferenceError> {
        let d = q.len();
        if self.used * d == self.block.len() {
            let n = Self::BLOCK.min(budget.saturating_sub(self.drawn)).max(1) as usize;
            let mut x0 = vec![0.0f32; n * d];
            let components: Vec<_> = x0
                .chunks_exact_mut(d)
                .map(|x| w.field.start(rng, x))
                .collect();
            self.block = vec![0.0f32; n * d];
            w.field
                .integrate_batch(sampler, &x0, &components, cond, &mut self.block)?;
            self.used = 0;
            self.drawn += n as u32;
        }
        q.copy_from_slice(&self.block[self.used * d..(self.used + 1) * d]);
        self.used += 1;
        Ok(())
    }
}

/// Every goal's request, in order, timed as a whole.
fn run_request(
    scene: &LoadedScene,
    goals: &[Goal],
    starts: &Starts<'_>,
    request: &Request,
    seed: u64,
) -> Result<(ReachReport, Vec<Kept>)> {
    let limits = scene.check.limits();
    let mut kept = Vec::new();
    let (mut raw_p, mut raw_r) = (Vec::new(), Vec::new());
    let (mut draws, mut valid, mut collided, mut iterations, mut solved) =
        (0u64, 0u64, 0u64, 0u64, 0);
    let mut spreads = Vec::new();
    let pb = crate::progress::bar(goals.len() as u64, "goals");
    let start = Instant::now();
    for (row, goal) in goals.iter().enumerate() {
        let mut rng = Prng::seed_from_u64(request_seed(seed, row as u64));
        let cond = match starts {
            Starts::Model(w, _) => {
                goal_cond(w, goal).map_err(|e| input(format!("goal row {row}: {e}")))?
            }
            Starts::Uniform => Vec::new(),
        };
        let mut pool = Pool::default();
        let mut draw = |q: &mut [f32]| -> Result<(), armflow_core::reach::ReachError> {
            match starts {
                Starts::Model(w, sampler) => {
                    Ok(pool.next(w, sampler, &mut rng, &cond, request.draws, q)?)
                }
                Starts::Uniform => {
                    scene.check.uniform(&mut rng, q);
                    Ok(())
                }
            }
        };
        let mut observe = |e: &armflow_core::reach::PoseError, _: Outcome| {
            raw_p.push(e.position_norm() as f64);
            raw_r.push(e.rotation_norm() as f64);
        };
        let found = scene
            .check
            .reach(goal, request, &mut draw, &mut observe)
            .ok_or_else(|| input("reach needs a spatial arm"))?
            .map_err(|e| input(format!("goal row {row}: {e}")))?;
        draws += u64::from(found.draws);
        valid += u64::from(found.valid_draws);
        collided += u64::from(found.collided);
        iterations += u64::from(found.iterations);
        solved += usize::from(!found.kept.is_empty());
        if found.kept.len() >= 2 {
            let mut sum = 0.0f64;
            let mut pairs = 0usize;
            for (i, a) in found.kept.iter().enumerate() {
                for b in &found.kept[i + 1..] {
                    sum += f64::from(distance(&limits, a, b));
                    pairs += 1;
                }
            }
            spreads.push(sum / pairs as f64);
        }
        kept.extend(found.kept.into_iter().map(|q| (row, q)));
        pb.inc(1);
    }
    let seconds = start.elapsed().as_secs_f64();
    pb.finish_and_clear();
    let model = matches!(starts, Starts::Model(..));
    let pose = goals.first().is_some_and(|g| g.kind() == GoalKind::Pose);
    let report = ReachReport {
        goals: goals.len(),
        solved,
        draws,
        valid_draws: valid,
        collided,
        iterations,
        valid_per_draw: valid as f64 / draws.max(1) as f64,
        kept: kept.len(),
        raw_position_error_median_m: model.then(|| median(&mut raw_p)).flatten(),
        raw_rotation_error_median_rad: (model && pose).then(|| median(&mut raw_r)).flatten(),
        mean_pairwise_distance_rad: (!spreads.is_empty())
            .then(|| spreads.iter().sum::<f64>() / spreads.len() as f64),
        us_per_valid_solution: (valid > 0).then(|| seconds * 1e6 / valid as f64),
        seconds,
        starts: if model { "model" } else { "baseline" },
        goal_kind: goals.first().map_or("pose", |g| g.kind().name()),
        budget: [
            request.draws,
            request.solutions as u32,
            request.refine.iterations,
        ],
    };
    Ok((report, kept))
}

/// The median of `v` (sorted in place), `None` when empty.
fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

/// Runs `armflow reach`: writes `--out` (atomically) and prints the report.
pub fn run(args: &ReachArgs) -> Result<()> {
    let (r, kept) = reach(args)?;
    if let Some(path) = &args.out {
        let d = kept.first().map_or(0, |(_, q)| q.len());
        crate::io::write_atomic_with(path, |w| {
            writeln!(w, "goal,{}", crate::csv::header("theta", d.max(1)))?;
            for (row, q) in &kept {
                let cols: Vec<String> = q.iter().map(|v| format!("{v:?}")).collect();
                writeln!(w, "{row},{}", cols.join(","))?;
            }
            Ok(())
        })?;
    }
    crate::io::report(&r, args.json, |out, r| {
        writeln!(
            out,
            "{} goals ({} starts, {} draws of up to {} iterations, up to {} solutions each): {} solved ({:.1}%), {} of {} draws valid ({:.1}%), {} collided, {} kept",
            r.goals,
            r.starts,
            r.budget[0],
            r.budget[2],
            r.budget[1],
            r.solved,
            100.0 * r.solved as f64 / r.goals as f64,
            r.valid_draws,
            r.draws,
            100.0 * r.valid_per_draw,
            r.collided,
            r.kept
        )?;
        if let Some(p) = r.raw_position_error_median_m {
            write!(
                out,
                "drawn candidates before refinement: median {:.1} mm",
                p * 1e3
            )?;
            if let Some(a) = r.raw_rotation_error_median_rad {
                write!(out, ", {:.1} degrees", a.to_degrees())?;
            }
            writeln!(out)?;
        }
        if let Some(us) = r.us_per_valid_solution {
            writeln!(
                out,
                "{us:.1} us per valid solution ({:.3} s in all)",
                r.seconds
            )?;
        }
        Ok(())
    })
}

/// Runs `armflow goals`: the tool goals of `--n` fresh free configurations.
pub fn run_goals(args: &GoalsArgs) -> Result<()> {
    let scene = LoadedScene::load(args.scene.as_deref())?;
    scene.require_spatial("goals")?;
    let mut rng = Prng::seed_from_u64(derive(args.seed, Stream::Goals));
    let q = rejection_sample(
        &*scene.check,
        args.n,
        &mut rng,
        Rejection::default(),
        |_| {},
    )?;
    let write = |w: &mut dyn Write| -> Result<()> {
        let pose = args.kind == GoalKind::Pose;
        writeln!(w, "{}", if pose { POSE_HEADER } else { POSITION_HEADER })?;
        for c in q.chunks_exact(scene.joints()) {
            let ([x, y, z], [qx, qy, qz, qw]) = scene.check.tool_pose(c);
            if pose {
                writeln!(w, "{x:?},{y:?},{z:?},{qx:?},{qy:?},{qz:?},{qw:?}")?;
            } else {
                writeln!(w, "{x:?},{y:?},{z:?}")?;
            }
        }
        Ok(())
    };
    match &args.out {
        Some(path) => crate::io::write_atomic_with(path, write),
        None => crate::io::to_stdout(write),
    }
}
