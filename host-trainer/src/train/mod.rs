//! Training the velocity field with conditional flow matching: the network, its gradient and
//! `AdamW` on the CPU, single-threaded.
//!
//! The loss, interpolant and target are the seed's: `x_t = (1 - t) x0 + t x1`, regress
//! `v(x_t, t)` on `x1 - x0` with a mean squared error, `AdamW`. What this adds, each measured in
//! the closing notes and `BENCHMARKS.md`:
//!
//! - a **torus-aware path**: `x1` is replaced by its periodic image nearest to `x0`
//!   (`x0 + wrap(x1 - x0)`), so no path crosses the long way round, with periodic input features;
//!   a limited joint instead runs on the unbounded latent of `q = mid + half tanh(y)` with a
//!   straight path (see [`armflow_core::limits`]), so no sample can leave its limits;
//! - **minibatch optimal-transport pairing**, computed once: the data set is shuffled, cut into
//!   chunks, and each chunk is matched to fresh noise by an exact assignment on the torus
//!   distance; training then draws these fixed pairs, whose straighter paths need fewer steps;
//! - a **cosine learning-rate schedule** with warm-up, and an optional **EMA** of the weights
//!   (measured neutral, so off by default);
//! - **more data** (rejection sampling is cheap) with a small **clearance margin**, chosen by the
//!   caller (see [`crate::commands::train`]).
//!
//! Every random draw comes from the core's [`Prng`], and the network's inputs (features, time
//! embedding) are computed by the core's own functions, so a seed gives the same bytes on every
//! run and the trained network is the one the core evaluates.

pub mod adamw;
mod field;
pub mod net;
mod pairing;
mod recipe;
pub mod screen;

pub use field::Field;
pub use net::forward_batch;
pub use pairing::{distance_sq, joint_diff, ot_pairs, ot_pairs_by_component};
pub use recipe::{
    MIXTURE_CHANNELS, Mixture, PRESET_BLOCKS, PRESET_CHANNELS, PRESET_EMBEDDING, Preset, Recipe,
    WIDE_CHANNELS,
};

use adamw::AdamW;
use anyhow::{Result, ensure};
use armflow_core::reach::Goal;
use armflow_core::rng::{Prng, SeedableRng, uniform01};
use armflow_core::{Arch, TimeConditioning};
use net::{Net, Tape};
use pairing::{index, normals};

/// A trained model: the architecture (time embedded), its parameters in the core's tensor order,
/// and the loss curve.
#[derive(Clone, Debug)]
pub struct Trained {
    /// The architecture, with the embedding it was trained with.
    pub arch: Arch,
    /// Parameters in [`Arch::tensors`] order.
    pub params: Vec<f32>,
    /// `(step, mean loss over the steps since the previous point)`.
    pub loss: Vec<(usize, f32)>,
    /// The trained network's loss on held-out configurations and on training ones, when the
    /// recipe held some out.
    pub held_out: Option<HeldOut>,
}

/// The flow-matching loss of the trained network on configurations it never trained on,
/// beside the same measurement on as many it did train on: equal losses say the network
/// generalises and is limited by what it can represent; a held-out loss above the training one
/// says it memorises.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct HeldOut {
    /// Configurations in each of the two sets.
    pub configurations: usize,
    /// Mean loss on the held-out configurations.
    pub held_out_loss: f32,
    /// Mean loss on as many training configurations, spread evenly over the training data,
    /// with the same noise and times.
    pub training_loss: f32,
}

/// The network's inputs for a batch, computed by the core: features followed by the
/// conditioning inputs (`cond`, `arch.cond` per row), and time embeddings.
pub(crate) fn inputs(
    arch: &Arch,
    x: &[f32],
    cond: &[f32],
    t: &[f32],
) -> Result<(Vec<f32>, Vec<f32>)> {
    let (d, f, k) = (
        arch.joints as usize,
        arch.input_width() as usize,
        arch.cond as usize,
    );
    ensure!(
        cond.len() == t.len() * k,
        "conditioning inputs do not fit the batch"
    );
    let TimeConditioning::Embedding { dim, scale } = arch.time else {
        anyhow::bail!("training needs a time embedding");
    };
    let e = dim as usize;
    let mut freqs = vec![0.0f32; e];
    armflow_core::time::frequencies(e, scale, &mut freqs);
    let (mut feat, mut emb) = (vec![0.0f32; t.len() * f], vec![0.0f32; t.len() * e]);
    for (i, &ti) in t.iter().enumerate() {
        let row = &mut feat[i * f..(i + 1) * f];
        let width = arch.write_features(&x[i * d..(i + 1) * d], row);
        row[width..].copy_from_slice(&cond[i * k..(i + 1) * k]);
        armflow_core::time::embed(ti, scale, &freqs, &mut emb[i * e..(i + 1) * e]);
    }
    Ok((feat, emb))
}

/// The goal each training configuration reaches, for a goal-conditioned model: the encoding
/// the weight file records, and each configuration's own goal encoded (`width` values a row,
/// in data order).
#[derive(Clone, Debug)]
pub struct GoalData {
    /// How goals are encoded.
    pub encoding: armflow_core::reach::GoalEncoding,
    /// The encoded goals, flat, one row per training configuration.
    pub cond: Vec<f32>,
    /// The goals themselves, one per training configuration (what a pose loss measures
    /// against).
    pub goals: Vec<Goal>,
}

/// What a training run is given beside its configurations, each optional: the mixture its
/// sampler starts from, each configuration's goal, and each configuration's start (a reflow's
/// coupling, [`crate::reflow`]), which replaces fresh noise for the whole run.
///
/// # Example
/// ```
/// use armflow_trainer::train::Given;
/// let given = Given::default();
/// assert!(given.mixture.is_none() && given.goal.is_none() && given.starts.is_none());
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct Given<'a> {
    /// The mixture components, with each configuration's label.
    pub mixture: Option<&'a Mixture>,
    /// Each configuration's encoded goal.
    pub goal: Option<&'a GoalData>,
    /// Each configuration's start, flat (as many values as the configurations): training
    /// regresses the straight path from it to its configuration instead of pairing fresh
    /// noise. Neither a mixture nor OT pairing goes with it.
    pub starts: Option<&'a [f32]>,
    /// Each configuration's goal itself and the arm, for the recipe's pose loss
    /// ([`Recipe::pose_loss`]).
    pub poses: Option<Poses<'a>>,
}

/// What a pose loss measures a sample's landing against: the arm whose tool it moves and
/// each training configuration's goal (in data order, held-out configurations included).
#[derive(Clone, Copy)]
pub struct Poses<'a> {
    /// The arm, through the core's check ([`DynCheck::pose_loss`]).
    ///
    /// [`DynCheck::pose_loss`]: crate::scene::DynCheck::pose_loss
    pub check: &'a dyn crate::scene::DynCheck,
    /// One goal per configuration.
    pub goals: &'a [Goal],
}

impl core::fmt::Debug for Poses<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Poses")
            .field("arm", &self.check.kind())
            .field("goals", &self.goals.len())
            .finish()
    }
}

/// The one-hot codes of `labels` for `k` components, flat (`k` per row; empty when `k` is 0).
fn one_hot(labels: &[u32], k: usize) -> Vec<f32> {
    let mut out = vec![0.0f32; labels.len() * k];
    if k > 0 {
        for (row, &l) in out.chunks_exact_mut(k).zip(labels) {
            row[l as usize] = 1.0;
        }
    }
    out
}

/// Trains on `data` (flat, `joints` values per configuration: the angle of a periodic joint, the
/// latent [`Limits::to_latent`](armflow_core::Limits::to_latent) of a limited one, for the
/// recipe's [`limits`](Recipe::limits)), with what [`Given`] holds: a mixture of components,
/// each configuration's goal (then with neither a mixture nor OT pairing, which would pair
/// across goals), each configuration's start (a reflow's coupling; no mixture, no OT), calling
/// `progress(step, loss)` every `log_every` steps and `pairing(done)` while the OT pairs are
/// computed.
///
/// # Errors
/// Bad data, labels or goals that do not fit them, and a recipe with a block
/// [`variant`](Recipe::variant), which has no weight format ([`train_field`] trains one).
pub fn train(
    data: &[f32],
    joints: usize,
    recipe: &Recipe,
    given: Given<'_>,
    pairing: impl FnMut(usize),
    progress: impl FnMut(usize, f32),
) -> Result<Trained> {
    ensure!(
        recipe.variant.is_plain(),
        "a block variant ({}) has no weight format",
        recipe.variant.name()
    );
    let mixture = given.mixture;
    let fit = fit(data, joints, recipe, given, pairing, progress)?;
    let table = mixture.map(|m| [&m.weights[..], &m.means[..], &m.scales[..]]);
    let params = net::export(&fit.arch, &fit.net.tensors, table)?;
    Ok(Trained {
        arch: fit.arch,
        params,
        loss: fit.loss,
        held_out: fit.held_out,
    })
}

/// As [`train`], for any block [`variant`](Recipe::variant): the trained network itself, to be
/// sampled on the host ([`Field`]), for measuring a variant before the core holds it.
///
/// # Errors
/// As [`train`], but a variant is trained.
pub fn train_field(
    data: &[f32],
    joints: usize,
    recipe: &Recipe,
    given: Given<'_>,
    pairing: impl FnMut(usize),
    progress: impl FnMut(usize, f32),
) -> Result<Field> {
    let mixture = given.mixture.cloned();
    let fit = fit(data, joints, recipe, given, pairing, progress)?;
    Field::new(fit.arch, fit.net, mixture, recipe.limits)
}

/// What a training run leaves before export.
struct Fit {
    arch: Arch,
    net: Net,
    loss: Vec<(usize, f32)>,
    held_out: Option<HeldOut>,
}

/// The training run behind [`train`] and [`train_field`].
fn fit(
    data: &[f32],
    joints: usize,
    recipe: &Recipe,
    given: Given<'_>,
    mut pairing: impl FnMut(usize),
    mut progress: impl FnMut(usize, f32),
) -> Result<Fit> {
    let d = joints;
    let Given {
        mixture,
        goal,
        starts,
        poses,
    } = given;
    check_data(data, d, recipe, mixture)?;
    let pose_loss = match (recipe.pose_loss > 0.0, poses, goal) {
        (false, _, _) => None,
        (true, Some(p), Some(g)) => {
            ensure!(
                p.goals.len() * d == data.len(),
                "one goal per training configuration"
            );
            Some(PoseLoss {
                check: p.check,
                weight: recipe.pose_loss,
                // Positions in units of the arm's reach, as the encoded goal has them.
                weights: [
                    1.0 / (g.encoding.reach * g.encoding.reach),
                    recipe.pose_rotation,
                ],
                limits: recipe.limits,
            })
        }
        (true, _, _) => anyhow::bail!("a pose loss needs each configuration's goal and the arm"),
    };
    if let Some(s) = starts {
        ensure!(
            mixture.is_none() && recipe.ot_chunk <= 1,
            "a given coupling trains without components and OT pairing"
        );
        ensure!(
            s.len() == data.len(),
            "one start per training configuration"
        );
    }
    let k = mixture.map_or(0, |m| m.k);
    let mut arch = recipe.arch(d, k);
    let w = goal.map_or(0, |g| g.encoding.kind.encoded_width());
    if let Some(g) = goal {
        ensure!(
            mixture.is_none() && recipe.ot_chunk <= 1,
            "a goal-conditioned model trains without components and OT pairing"
        );
        ensure!(
            g.cond.len() * d == data.len() * w,
            "one encoded goal per training configuration"
        );
        arch.cond += w as u32;
        arch.goal = Some(g.encoding);
    }
    let periodic = recipe.periodic(d);
    let mut rng = Prng::seed_from_u64(recipe.seed);
    ensure!(
        recipe.variant.is_plain() || recipe.residual,
        "a block variant ({}) needs residual blocks",
        recipe.variant.name()
    );
    let mut net = Net::with_variant(&arch, recipe.variant, &mut rng);
    let mut opt = AdamW::new(net.zeros(), recipe.lr, recipe.weight_decay);
    let mut ema = net.tensors.clone();
    let mut grads = net.zeros();
    let mut tape = Tape::default();
    // The held-out configurations (the last ones) are paired apart from the training ones,
    // so that no training pair depends on them.
    let n_train = data.len() / d - recipe.held_out;
    let split = |m: &Mixture, rows: core::ops::Range<usize>| Mixture {
        k: m.k,
        labels: m.labels[rows].to_vec(),
        weights: m.weights.clone(),
        means: m.means.clone(),
        scales: m.scales.clone(),
    };
    let train_mixture = mixture.map(|m| split(m, 0..n_train));
    let train_data = &data[..n_train * d];
    let pairs = match starts {
        Some(s) => Some((s[..n_train * d].to_vec(), train_data.to_vec(), Vec::new())),
        None => fixed_pairs(
            train_data,
            d,
            recipe,
            train_mixture.as_ref(),
            &periodic,
            &mut rng,
            &mut pairing,
        ),
    };
    let mut batch = Batch::new(recipe.batch, d, k, w);
    batch.one_step = recipe.one_step;
    let mut log = LossLog::new(recipe);
    let goals = goal.map(|g| g.cond.as_slice());
    let trained_on = Sets {
        data: train_data,
        pairs: pairs.as_ref(),
        goals,
        poses: poses.map(|p| &p.goals[..n_train]),
    };
    for step in 0..recipe.steps {
        opt.lr = recipe.lr_at(step);
        batch.draw(&mut rng, &trained_on);
        batch.interpolate(&periodic);
        let l = batch.loss(&arch, &net, &mut tape, &mut grads, pose_loss.as_ref())?;
        opt.step(&mut net.tensors, &grads);
        if recipe.ema > 0.0 {
            let (keep, take) = (recipe.ema as f32, (1.0 - recipe.ema) as f32);
            for (e, v) in ema.iter_mut().zip(&net.tensors) {
                for (e, &v) in e.iter_mut().zip(v) {
                    *e = *e * keep + v * take;
                }
            }
        }
        log.add(step, l, &mut progress);
    }
    if recipe.ema > 0.0 {
        net.tensors = ema;
    }
    let held_out = (recipe.held_out > 0)
        .then(|| {
            let mut rng = Prng::seed_from_u64(recipe.seed ^ HELD_OUT_STREAM);
            let held_mixture = mixture.map(|m| split(m, n_train..data.len() / d));
            let held_data = &data[n_train * d..];
            let held_pairs = match starts {
                Some(s) => Some((s[n_train * d..].to_vec(), held_data.to_vec(), Vec::new())),
                None => fixed_pairs(
                    held_data,
                    d,
                    recipe,
                    held_mixture.as_ref(),
                    &periodic,
                    &mut rng,
                    &mut |_| {},
                ),
            };
            let unseen = Sets {
                data: held_data,
                pairs: held_pairs.as_ref(),
                goals: goals.map(|g| &g[n_train * w..]),
                poses: poses.map(|p| &p.goals[n_train..]),
            };
            held_out_losses(
                &arch,
                &net,
                [&trained_on, &unseen],
                (k, w),
                (recipe, pose_loss.as_ref()),
                &periodic,
            )
        })
        .transpose()?;
    Ok(Fit {
        arch,
        net,
        loss: log.points,
        held_out,
    })
}

/// Where a batch's rows come from: the data, the run's fixed pairs, the goals (encoded, and
/// themselves for a pose loss).
struct Sets<'a> {
    data: &'a [f32],
    pairs: Option<&'a Pairs>,
    goals: Option<&'a [f32]>,
    poses: Option<&'a [Goal]>,
}

/// The pose loss of a run ([`Recipe::pose_loss`]): where each row's one-step sample lands
/// against the row's goal, weighted.
struct PoseLoss<'a> {
    check: &'a dyn crate::scene::DynCheck,
    /// The term's weight.
    weight: f32,
    /// The squared position and rotation errors' weights.
    weights: [f32; 2],
    /// The latent's map onto the joints.
    limits: armflow_core::Limits,
}

/// The trained network's mean loss on every held-out configuration (`sets[1]`) and on as
/// many training rows (`sets[0]`, evenly spaced: the fixed pairs are grouped by component), each
/// row with the same noise (rows without fixed pairs) and time in both sets, drawn from a
/// stream of their own; `(k, w)` are the component count and goal width of the run's batches.
fn held_out_losses(
    arch: &Arch,
    net: &Net,
    sets: [&Sets<'_>; 2],
    (k, w): (usize, usize),
    (recipe, pose_loss): (&Recipe, Option<&PoseLoss<'_>>),
    periodic: &[bool],
) -> Result<HeldOut> {
    let d = arch.joints as usize;
    let [trained_on, unseen] = sets;
    let h = unseen.data.len() / d;
    let n_train = trained_on.data.len() / d;
    let mut tape = Tape::default();
    let mut grads = net.zeros();
    let mut mean = |set: &Sets<'_>, row: &dyn Fn(usize) -> usize| -> Result<f32> {
        let mut rng = Prng::seed_from_u64(recipe.seed ^ HELD_OUT_STREAM ^ 1);
        let b = recipe.batch.max(1);
        let (mut sum, mut rows) = (0.0f64, 0usize);
        for start in (0..h).step_by(b) {
            let end = (start + b).min(h);
            let mut batch = Batch::new(end - start, d, k, w);
            batch.one_step = recipe.one_step;
            for (i, r) in (start..end).enumerate() {
                batch.set_row(i, row(r), &mut rng, set);
            }
            batch.interpolate(periodic);
            let l = batch.loss(arch, net, &mut tape, &mut grads, pose_loss)?;
            sum += f64::from(l) * (end - start) as f64;
            rows += end - start;
        }
        Ok((sum / rows.max(1) as f64) as f32)
    };
    Ok(HeldOut {
        configurations: h,
        held_out_loss: mean(unseen, &|r| r)?,
        training_loss: mean(trained_on, &|r| r * n_train / h.max(1))?,
    })
}

/// Seeds the held-out measurement's noise and times, apart from the training run's.
const HELD_OUT_STREAM: u64 = 0x4845_4c44_4f55_5421;

/// Refuses empty data, a zero batch or step count, and labels that do not fit the data.
fn check_data(data: &[f32], d: usize, recipe: &Recipe, mixture: Option<&Mixture>) -> Result<()> {
    ensure!(
        d > 0 && data.len().is_multiple_of(d) && !data.is_empty(),
        "no training data"
    );
    ensure!(
        recipe.batch > 0 && recipe.steps > 0,
        "batch and steps must be positive"
    );
    ensure!(
        recipe.held_out < data.len() / d,
        "the held-out configurations must leave some to train on"
    );
    if let Some(m) = mixture {
        ensure!(
            m.labels.len() * d == data.len(),
            "one component label per configuration"
        );
    }
    Ok(())
}

/// `(noise, data, component)` for every pair, fixed for the whole run (no components: empty).
type Pairs = (Vec<f32>, Vec<f32>, Vec<u32>);

/// The OT pairs the run draws from: by component for a mixture, by chunk when the recipe's
/// chunk is above 1; `None` when training pairs fresh noise with each draw.
fn fixed_pairs(
    data: &[f32],
    d: usize,
    recipe: &Recipe,
    mixture: Option<&Mixture>,
    periodic: &[bool],
    rng: &mut Prng,
    pairing: &mut impl FnMut(usize),
) -> Option<Pairs> {
    match mixture {
        Some(m) => Some(ot_pairs_by_component(
            data,
            d,
            m,
            recipe.ot_chunk.max(1),
            periodic,
            rng,
            pairing,
        )),
        None if recipe.ot_chunk > 1 => {
            let (x0, x1) = ot_pairs(data, d, recipe.ot_chunk, periodic, None, rng, pairing);
            Some((x0, x1, Vec::new()))
        }
        None => None,
    }
}

/// One training batch: the endpoints drawn, the interpolated state, the target velocity.
struct Batch {
    /// Rows.
    b: usize,
    /// Joints.
    d: usize,
    /// Components (0: none).
    k: usize,
    /// Width of each row's encoded goal (0: none).
    w: usize,
    /// Each row's encoded goal (empty without goals).
    goals: Vec<f32>,
    x0: Vec<f32>,
    x1: Vec<f32>,
    xt: Vec<f32>,
    target: Vec<f32>,
    t: Vec<f32>,
    /// The component of each row (empty without components).
    labels: Vec<u32>,
    /// Every row at `t = 0` ([`Recipe::one_step`]).
    one_step: bool,
    /// Each row's goal, for a pose loss (empty without one).
    poses: Vec<Goal>,
}

impl Batch {
    /// Zeroed buffers for `b` rows of `d` joints, with `k` components and goals `w` wide.
    fn new(b: usize, d: usize, k: usize, w: usize) -> Self {
        Self {
            b,
            d,
            k,
            w,
            goals: vec![0.0; b * w],
            x0: vec![0.0; b * d],
            x1: vec![0.0; b * d],
            xt: vec![0.0; b * d],
            target: vec![0.0; b * d],
            t: vec![0.0; b],
            labels: vec![0; if k > 0 { b } else { 0 }],
            one_step: false,
            poses: Vec::new(),
        }
    }

    /// Draws each row's endpoints (a fixed pair, or a data point, its goal and fresh noise)
    /// and time.
    fn draw(&mut self, rng: &mut Prng, sets: &Sets<'_>) {
        let n = sets.data.len() / self.d;
        for i in 0..self.b {
            let kidx = index(rng, n);
            self.set_row(i, kidx, rng, sets);
        }
    }

    /// Row `i` from configuration `kidx` (its fixed pair, or it with its goal and fresh noise),
    /// at a time drawn from `rng`.
    fn set_row(&mut self, i: usize, kidx: usize, rng: &mut Prng, sets: &Sets<'_>) {
        let (d, w) = (self.d, self.w);
        let row = kidx * d..(kidx + 1) * d;
        match sets.pairs {
            Some((p0, p1, labels)) => {
                self.x0[i * d..(i + 1) * d].copy_from_slice(&p0[row.clone()]);
                self.x1[i * d..(i + 1) * d].copy_from_slice(&p1[row]);
                if let Some(l) = self.labels.get_mut(i) {
                    *l = labels[kidx];
                }
            }
            None => {
                self.x1[i * d..(i + 1) * d].copy_from_slice(&sets.data[row]);
                normals(rng, &mut self.x0[i * d..(i + 1) * d]);
            }
        }
        if let Some(g) = sets.goals {
            self.goals[i * w..(i + 1) * w].copy_from_slice(&g[kidx * w..(kidx + 1) * w]);
        }
        if let Some(p) = sets.poses {
            self.poses.resize(self.b, p[kidx]);
            self.poses[i] = p[kidx];
        }
        let t = uniform01(rng);
        self.t[i] = if self.one_step { 0.0 } else { t };
    }

    /// The state at each row's time on the path from `x0` to the image of `x1` nearest it
    /// (a straight path for a joint that is not `periodic`), and the path's velocity.
    fn interpolate(&mut self, periodic: &[bool]) {
        let d = self.d;
        for i in 0..self.b {
            for (j, &periodic) in periodic.iter().enumerate().take(d) {
                let a = self.x0[i * d + j];
                let z = a + pairing::joint_diff(a, self.x1[i * d + j], periodic);
                self.xt[i * d + j] = (1.0 - self.t[i]) * a + self.t[i] * z;
                self.target[i * d + j] = z - a;
            }
        }
    }

    /// The mean squared error of the network's velocity against the target (plus the pose
    /// loss, when the run has one), with its gradient written into `grads`.
    fn loss(
        &self,
        arch: &Arch,
        net: &Net,
        tape: &mut Tape,
        grads: &mut [Vec<f32>],
        pose_loss: Option<&PoseLoss<'_>>,
    ) -> Result<f32> {
        let cond = if self.w > 0 {
            self.goals.clone()
        } else {
            one_hot(&self.labels, self.k)
        };
        let (feat, emb) = inputs(arch, &self.xt, &cond, &self.t)?;
        net.forward(&feat, &emb, tape);
        let Some(p) = pose_loss else {
            return Ok(net.backward(&feat, &emb, &self.target, tape, grads));
        };
        let (term, extra) = self.pose_term(p, &tape.out)?;
        Ok(net.backward_with(&feat, &emb, &self.target, Some(&extra), tape, grads) + term)
    }

    /// The pose loss of the velocities `v` and its gradient with respect to them: each row's
    /// sample after one Euler step to `t = 1`, `x_t + (1 - t) v`, mapped onto the joints, its
    /// tool against the row's goal ([`DynCheck::pose_loss`](crate::scene::DynCheck::pose_loss)),
    /// averaged over the rows and weighted.
    fn pose_term(&self, p: &PoseLoss<'_>, v: &[f32]) -> Result<(f32, Vec<f32>)> {
        let d = self.d;
        ensure!(
            self.poses.len() == self.b,
            "a pose loss needs each row's goal"
        );
        let scale = p.weight / self.b as f32;
        let (mut q, mut grad, mut slope) = (vec![0.0f32; d], vec![0.0f32; d], vec![0.0f32; d]);
        let mut extra = vec![0.0f32; self.b * d];
        let mut sum = 0.0f64;
        for i in 0..self.b {
            let rows = i * d..(i + 1) * d;
            let step = 1.0 - self.t[i];
            for ((q, &x), &v) in q
                .iter_mut()
                .zip(&self.xt[rows.clone()])
                .zip(&v[rows.clone()])
            {
                *q = x + step * v;
            }
            // The slope of each joint's map: `half (1 - tanh^2)` on a limited joint, 1 on a
            // periodic one (whose angle the forward kinematics wraps by itself).
            p.limits.finish(&mut q);
            // The slope of each joint's map, from its image (no second tanh): `half (1 - u^2)`
            // with `u = (q - mid) / half` on a limited joint, 1 on a periodic one (whose angle
            // the forward kinematics wraps by itself).
            for (j, (s, q)) in slope.iter_mut().zip(&q).enumerate() {
                *s = match p.limits.get(j) {
                    Some([lo, hi]) => {
                        let half = 0.5 * (hi - lo);
                        let u = (q - 0.5 * (hi + lo)) / half;
                        half * (1.0 - u * u)
                    }
                    None => 1.0,
                };
            }
            let l = p
                .check
                .pose_loss(&self.poses[i], &q, p.weights, &mut grad)
                .ok_or_else(|| anyhow::anyhow!("a pose loss needs a spatial arm"))?;
            sum += f64::from(l);
            for ((e, g), s) in extra[rows].iter_mut().zip(&grad).zip(&slope) {
                *e = scale * g * s * step;
            }
        }
        Ok(((sum * f64::from(scale)) as f32, extra))
    }
}

/// The loss curve: the mean loss over every `log_every` steps (and the last).
struct LossLog {
    every: usize,
    steps: usize,
    running: f64,
    points: Vec<(usize, f32)>,
}

impl LossLog {
    fn new(recipe: &Recipe) -> Self {
        Self {
            every: recipe.log_every.max(1),
            steps: recipe.steps,
            running: 0.0,
            points: Vec::new(),
        }
    }

    /// Adds step `step`'s loss; at the end of a stretch records its mean and reports it.
    fn add(&mut self, step: usize, l: f32, progress: &mut impl FnMut(usize, f32)) {
        self.running += l as f64;
        if (step + 1).is_multiple_of(self.every) || step + 1 == self.steps {
            let count = (step % self.every + 1) as f64;
            let mean = (self.running / count) as f32;
            self.points.push((step + 1, mean));
            progress(step + 1, mean);
            self.running = 0.0;
        }
    }
}
