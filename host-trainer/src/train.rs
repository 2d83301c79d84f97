//! Training the velocity field with conditional flow matching, on candle's CPU backend.
//!
//! The loss, interpolant and target are the seed's: `x_t = (1 - t) x0 + t x1`, regress
//! `v(x_t, t)` on `x1 - x0` with a mean squared error, `AdamW`. What this adds, each measured in
//! the closing notes and `BENCHMARKS.md`:
//!
//! - a **torus-aware path**: `x1` is replaced by its periodic image nearest to `x0`
//!   (`x0 + wrap(x1 - x0)`), so no path crosses the long way round, with periodic input features;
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

use anyhow::{Result, ensure};
use armflow_core::rng::{Prng, SeedableRng, uniform01};
use armflow_core::{Activation, Arch, Features, Solver, TimeConditioning, angle};
use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{AdamW, Optimizer, ParamsAdamW};
use pathfinding::kuhn_munkres::kuhn_munkres_min;
use pathfinding::matrix::Matrix;
use rand_core::Rng;

/// Everything that decides a training run, with the shipped defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Recipe {
    /// Hidden width.
    pub channels: u32,
    /// Hidden blocks.
    pub blocks: u32,
    /// Time-embedding width used in training (baked into a table at export).
    pub embedding: u32,
    /// Hidden nonlinearity.
    pub activation: Activation,
    /// Residual blocks.
    pub residual: bool,
    /// Optimiser steps.
    pub steps: usize,
    /// Pairs per step.
    pub batch: usize,
    /// Peak learning rate.
    pub lr: f64,
    /// Linear warm-up steps before the cosine decay.
    pub warmup: usize,
    /// The learning rate decays to `lr * min_lr_frac`.
    pub min_lr_frac: f64,
    /// `AdamW` weight decay.
    pub weight_decay: f64,
    /// EMA decay of the exported weights (0 disables the EMA).
    pub ema: f64,
    /// Exact OT assignment within chunks of this many pairs (0 or 1: independent pairing).
    pub ot_chunk: usize,
    /// Pair noise with the nearest periodic image of each configuration.
    pub torus: bool,
    /// Solver the exported time table is baked for.
    pub solver: Solver,
    /// Steps the exported time table is baked for.
    pub solver_steps: u32,
    /// Seed of every random draw.
    pub seed: u64,
    /// Steps between two points of the loss curve.
    pub log_every: usize,
}

/// The component table a mixture model is trained with: every configuration's component and
/// the table (padded with zero-weight components up to `k`, the conditioning width).
#[derive(Clone, Debug, PartialEq)]
pub struct Mixture {
    /// Components in the exported table (the one-hot width).
    pub k: usize,
    /// The component of each training configuration.
    pub labels: Vec<u32>,
    /// `k` weights, summing to 1.
    pub weights: Vec<f32>,
    /// `k x D` centres.
    pub means: Vec<f32>,
    /// `k x D` noise scales.
    pub scales: Vec<f32>,
}

impl Mixture {
    /// The table of `p`, padded to `k` components with zero-weight ones (centre 0, scale 1)
    /// that the sampler never draws.
    pub fn padded(p: &crate::components::Partition, d: usize, k: usize) -> Self {
        let (mut weights, mut means, mut scales) =
            (p.weights.clone(), p.means.clone(), p.scales.clone());
        weights.resize(k.max(p.k), 0.0);
        means.resize(k.max(p.k) * d, 0.0);
        scales.resize(k.max(p.k) * d, 1.0);
        Self {
            k: k.max(p.k),
            labels: p.labels.clone(),
            weights,
            means,
            scales,
        }
    }
}

impl Default for Recipe {
    /// The recipe of the shipped weights (see the README for the command that made them).
    fn default() -> Self {
        Self {
            channels: crate::shapes::PRESET_CHANNELS as u32,
            blocks: crate::shapes::PRESET_BLOCKS as u32,
            embedding: crate::shapes::PRESET_EMBEDDING as u32,
            activation: Activation::Relu,
            residual: false,
            steps: 100_000,
            batch: 256,
            lr: 3e-3,
            warmup: 500,
            min_lr_frac: 0.01,
            weight_decay: 1e-4,
            ema: 0.0,
            ot_chunk: 512,
            torus: true,
            solver: Solver::Midpoint,
            solver_steps: 4,
            seed: 0,
            log_every: 100,
        }
    }
}

impl Recipe {
    /// The architecture this recipe trains for `joints` joints and `components` mixture
    /// components (0: one Gaussian), time still embedded.
    pub fn arch(&self, joints: usize, components: usize) -> Arch {
        Arch {
            joints: joints as u32,
            cond: components as u32,
            components: components as u32,
            features: Features::Periodic,
            channels: self.channels,
            blocks: self.blocks,
            activation: self.activation,
            residual: self.residual,
            time: TimeConditioning::Embedding {
                dim: self.embedding,
                scale: 10_000.0,
            },
            solver: self.solver,
            steps: self.solver_steps,
        }
    }

    /// The learning rate at `step`: linear warm-up, then cosine decay.
    pub fn lr_at(&self, step: usize) -> f64 {
        if step < self.warmup {
            return self.lr * (step + 1) as f64 / self.warmup as f64;
        }
        let span = self.steps.saturating_sub(self.warmup).max(1) as f64;
        let p = (step - self.warmup) as f64 / span;
        let cos = 0.5 * (1.0 + (std::f64::consts::PI * p).cos());
        self.lr * (self.min_lr_frac + (1.0 - self.min_lr_frac) * cos)
    }
}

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
}

/// A uniform index below `n` from 32 random bits (multiply-shift).
fn index(rng: &mut Prng, n: usize) -> usize {
    ((rng.next_u32() as u64 * n as u64) >> 32) as usize
}

fn normals(rng: &mut Prng, out: &mut [f32]) {
    armflow_core::rng::fill_normal(rng, out);
}

/// Squared torus (or plain) distance between two configurations.
fn distance_sq(a: &[f32], b: &[f32], torus: bool) -> f64 {
    a.iter()
        .zip(b)
        .map(|(&x, &y)| {
            let d = if torus { angle::diff(x, y) } else { y - x };
            (d as f64) * (d as f64)
        })
        .sum()
}

/// Pairs every configuration of `data` with fresh noise: shuffled, then matched by an exact
/// minimum-cost assignment within chunks of `chunk`. Returns `(noise, data)` flat, pair by pair.
/// With `shift = Some((mu, sigma))` the noise is `mu + sigma z` (a component's), before matching.
pub fn ot_pairs(
    data: &[f32],
    d: usize,
    chunk: usize,
    torus: bool,
    shift: Option<(&[f32], &[f32])>,
    rng: &mut Prng,
    mut progress: impl FnMut(usize),
) -> (Vec<f32>, Vec<f32>) {
    let n = data.len() / d;
    let mut order: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        order.swap(i, index(rng, i + 1));
    }
    let (mut x0, mut x1) = (vec![0.0f32; n * d], vec![0.0f32; n * d]);
    normals(rng, &mut x0);
    if let Some((mu, sigma)) = shift {
        for z in x0.chunks_exact_mut(d) {
            for ((v, &m), &s) in z.iter_mut().zip(mu).zip(sigma) {
                *v = m + s * *v;
            }
        }
    }
    let chunk = chunk.max(1);
    for (c, idx) in order.chunks(chunk).enumerate() {
        let start = c * chunk;
        let m = idx.len();
        let noise = &x0[start * d..(start + m) * d];
        // Integer costs (micro-units of squared radians) for the assignment solver.
        let costs: Vec<i64> = (0..m * m)
            .map(|k| {
                let (i, j) = (k / m, k % m);
                let q = &data[idx[j] * d..(idx[j] + 1) * d];
                (distance_sq(&noise[i * d..(i + 1) * d], q, torus) * 1e6).round() as i64
            })
            .collect();
        let assignment = if m > 1 {
            match Matrix::from_vec(m, m, costs) {
                Ok(matrix) => kuhn_munkres_min(&matrix).1,
                Err(_) => (0..m).collect(),
            }
        } else {
            vec![0]
        };
        for (i, &j) in assignment.iter().enumerate() {
            let dst = &mut x1[(start + i) * d..(start + i + 1) * d];
            dst.copy_from_slice(&data[idx[j] * d..(idx[j] + 1) * d]);
        }
        progress(start + m);
    }
    (x0, x1)
}

/// Pairs every configuration with noise from its own component, `mu_k + sigma_k z`: within each
/// component (in order) the rows are shuffled, given fresh noise and matched by an exact
/// assignment within chunks of `chunk`. Returns `(noise, data, labels)`, pair by pair.
pub fn ot_pairs_by_component(
    data: &[f32],
    d: usize,
    mix: &Mixture,
    chunk: usize,
    torus: bool,
    rng: &mut Prng,
    mut progress: impl FnMut(usize),
) -> (Vec<f32>, Vec<f32>, Vec<u32>) {
    let n = data.len() / d;
    let (mut x0, mut x1, mut labels) = (
        Vec::with_capacity(n * d),
        Vec::with_capacity(n * d),
        Vec::with_capacity(n),
    );
    for c in 0..mix.k {
        let rows: Vec<usize> = (0..n).filter(|&i| mix.labels[i] as usize == c).collect();
        if rows.is_empty() {
            continue;
        }
        let mut own = Vec::with_capacity(rows.len() * d);
        for &r in &rows {
            own.extend_from_slice(&data[r * d..(r + 1) * d]);
        }
        let done = labels.len();
        let shift = (
            &mix.means[c * d..(c + 1) * d],
            &mix.scales[c * d..(c + 1) * d],
        );
        let (noise, matched) = ot_pairs(&own, d, chunk, torus, Some(shift), rng, |k| {
            progress(done + k)
        });
        x0.extend(noise);
        x1.extend(matched);
        labels.extend(std::iter::repeat_n(c as u32, rows.len()));
    }
    (x0, x1, labels)
}

/// `PyTorch`'s default initialisation of a Linear: uniform in `+-1/sqrt(fan_in)`.
fn init(rng: &mut Prng, len: usize, fan_in: usize) -> Vec<f32> {
    let b = 1.0 / (fan_in as f32).sqrt();
    (0..len).map(|_| (2.0 * uniform01(rng) - 1.0) * b).collect()
}

/// The candle network: the core's architecture, one `Var` per tensor, Linear weights `[out, in]`.
struct Net {
    vars: Vec<Var>,
    blocks: usize,
    activation: Activation,
    residual: bool,
}

impl Net {
    fn new(arch: &Arch, rng: &mut Prng, dev: &Device) -> Result<Self> {
        let (c, f, e, d) = (
            arch.channels as usize,
            arch.input_width() as usize,
            arch.time_dim() as usize,
            arch.joints as usize,
        );
        let mut shapes = vec![(c, f), (c, e)];
        shapes.extend((0..arch.blocks).map(|_| (c, c)));
        shapes.push((d, c));
        let mut vars = Vec::new();
        for (o, i) in shapes {
            let w = Tensor::from_vec(init(rng, o * i, i), (o, i), dev)?;
            let b = Tensor::from_vec(init(rng, o, i), o, dev)?;
            vars.push(Var::from_tensor(&w)?);
            vars.push(Var::from_tensor(&b)?);
        }
        Ok(Self {
            vars,
            blocks: arch.blocks as usize,
            activation: arch.activation,
            residual: arch.residual,
        })
    }

    fn forward(&self, p: &[Tensor], feat: &Tensor, emb: &Tensor) -> Result<Tensor> {
        let lin = |x: &Tensor, i: usize| -> Result<Tensor> {
            Ok(x.matmul(&p[i].t()?)?.broadcast_add(&p[i + 1])?)
        };
        let mut h = (lin(feat, 0)? + lin(emb, 2)?)?;
        for l in 0..self.blocks {
            let z = lin(&h, 4 + 2 * l)?;
            let a = match self.activation {
                Activation::Relu => z.relu()?,
                Activation::Silu | Activation::SiluFast => candle_nn::ops::silu(&z)?,
            };
            h = if self.residual { (h + a)? } else { a };
        }
        lin(&h, 4 + 2 * self.blocks)
    }
}

/// Evaluates the candle network of trained parameters on a batch, for cross-checks against the
/// core: `x` flat (`n * D`), `cond` flat (`n * arch.cond`: component codes), one `t` per row;
/// returns the velocities flat.
pub fn forward_batch(
    arch: &Arch,
    params: &[f32],
    x: &[f32],
    cond: &[f32],
    t: &[f32],
) -> Result<Vec<f32>> {
    ensure!(
        arch.param_count() == params.len(),
        "parameters do not fit the architecture"
    );
    let dev = Device::Cpu;
    let (c, f, e, d) = (
        arch.channels as usize,
        arch.input_width() as usize,
        arch.time_dim() as usize,
        arch.joints as usize,
    );
    ensure!(e > 0, "forward_batch needs a model that embeds time");
    let mut tensors = Vec::new();
    let mut at = 0;
    let mut take = |shape: &[usize]| -> Result<Tensor> {
        let len: usize = shape.iter().product();
        let t = Tensor::from_slice(&params[at..at + len], shape, &dev)?;
        at += len;
        Ok(t)
    };
    tensors.push(take(&[c, f])?);
    tensors.push(take(&[c])?);
    tensors.push(take(&[c, e])?);
    tensors.push(take(&[c])?);
    let blocks = arch.blocks as usize;
    let (mut ws, mut bs) = (Vec::new(), Vec::new());
    for _ in 0..blocks {
        ws.push(take(&[c, c])?);
    }
    for _ in 0..blocks {
        bs.push(take(&[c])?);
    }
    for (w, b) in ws.into_iter().zip(bs) {
        tensors.push(w);
        tensors.push(b);
    }
    tensors.push(take(&[d, c])?);
    tensors.push(take(&[d])?);
    let net = Net {
        vars: Vec::new(),
        blocks,
        activation: arch.activation,
        residual: arch.residual,
    };
    let n = t.len();
    let (feat, emb) = inputs(arch, x, cond, t)?;
    let feat = Tensor::from_vec(feat, (n, f), &dev)?;
    let emb = Tensor::from_vec(emb, (n, e), &dev)?;
    Ok(net
        .forward(&tensors, &feat, &emb)?
        .flatten_all()?
        .to_vec1()?)
}

/// The network's inputs for a batch, computed by the core: features followed by the
/// conditioning inputs (`cond`, `arch.cond` per row), and time embeddings.
fn inputs(arch: &Arch, x: &[f32], cond: &[f32], t: &[f32]) -> Result<(Vec<f32>, Vec<f32>)> {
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
        let width = arch.features.write(&x[i * d..(i + 1) * d], row);
        row[width..].copy_from_slice(&cond[i * k..(i + 1) * k]);
        armflow_core::time::embed(ti, scale, &freqs, &mut emb[i * e..(i + 1) * e]);
    }
    Ok((feat, emb))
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

/// Trains on `data` (flat, `joints` angles per configuration), with a mixture of components
/// when `mixture` is given, calling `progress(step, loss)` every `log_every` steps and
/// `pairing(done)` while the OT pairs are computed.
pub fn train(
    data: &[f32],
    joints: usize,
    recipe: &Recipe,
    mixture: Option<&Mixture>,
    mut pairing: impl FnMut(usize),
    mut progress: impl FnMut(usize, f32),
) -> Result<Trained> {
    let d = joints;
    ensure!(
        d > 0 && data.len().is_multiple_of(d) && !data.is_empty(),
        "no training data"
    );
    ensure!(
        recipe.batch > 0 && recipe.steps > 0,
        "batch and steps must be positive"
    );
    if let Some(m) = mixture {
        ensure!(
            m.labels.len() * d == data.len(),
            "one component label per configuration"
        );
    }
    let k = mixture.map_or(0, |m| m.k);
    let arch = recipe.arch(d, k);
    let dev = Device::Cpu;
    let mut rng = Prng::seed_from_u64(recipe.seed);
    let net = Net::new(&arch, &mut rng, &dev)?;
    let mut opt = AdamW::new(
        net.vars.clone(),
        ParamsAdamW {
            lr: recipe.lr,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            weight_decay: recipe.weight_decay,
        },
    )?;
    let mut ema: Vec<Tensor> = net
        .vars
        .iter()
        .map(|v| v.as_tensor().copy())
        .collect::<candle_core::Result<_>>()?;

    // (noise, data, component) for every pair, fixed for the whole run; `None`: fresh noise.
    let pairs: Option<(Vec<f32>, Vec<f32>, Vec<u32>)> = match mixture {
        Some(m) => Some(ot_pairs_by_component(
            data,
            d,
            m,
            recipe.ot_chunk.max(1),
            recipe.torus,
            &mut rng,
            &mut pairing,
        )),
        None if recipe.ot_chunk > 1 => {
            let (x0, x1) = ot_pairs(
                data,
                d,
                recipe.ot_chunk,
                recipe.torus,
                None,
                &mut rng,
                &mut pairing,
            );
            Some((x0, x1, Vec::new()))
        }
        None => None,
    };
    let n = data.len() / d;
    let b = recipe.batch;
    let (mut x0, mut x1) = (vec![0.0f32; b * d], vec![0.0f32; b * d]);
    let (mut xt, mut target, mut t) = (vec![0.0f32; b * d], vec![0.0f32; b * d], vec![0.0f32; b]);
    let mut batch_labels = vec![0u32; if k > 0 { b } else { 0 }];
    let mut loss = Vec::new();
    let mut running = 0.0f64;
    for step in 0..recipe.steps {
        opt.set_learning_rate(recipe.lr_at(step));
        for i in 0..b {
            let kidx = index(&mut rng, n);
            let row = kidx * d..(kidx + 1) * d;
            match &pairs {
                Some((p0, p1, labels)) => {
                    x0[i * d..(i + 1) * d].copy_from_slice(&p0[row.clone()]);
                    x1[i * d..(i + 1) * d].copy_from_slice(&p1[row]);
                    if let Some(l) = batch_labels.get_mut(i) {
                        *l = labels[kidx];
                    }
                }
                None => {
                    x1[i * d..(i + 1) * d].copy_from_slice(&data[row]);
                    normals(&mut rng, &mut x0[i * d..(i + 1) * d]);
                }
            }
            t[i] = uniform01(&mut rng);
        }
        for i in 0..b {
            for j in 0..d {
                let (a, mut z) = (x0[i * d + j], x1[i * d + j]);
                if recipe.torus {
                    z = a + angle::diff(a, z);
                }
                xt[i * d + j] = (1.0 - t[i]) * a + t[i] * z;
                target[i * d + j] = z - a;
            }
        }
        let (feat, emb) = inputs(&arch, &xt, &one_hot(&batch_labels, k), &t)?;
        let feat = Tensor::from_vec(feat, (b, arch.input_width() as usize), &dev)?;
        let emb = Tensor::from_vec(emb, (b, arch.time_dim() as usize), &dev)?;
        let target_t = Tensor::from_slice(&target, (b, d), &dev)?;
        let p: Vec<Tensor> = net.vars.iter().map(|v| v.as_tensor().clone()).collect();
        let out = net.forward(&p, &feat, &emb)?;
        let l = (out - target_t)?.sqr()?.mean_all()?;
        opt.backward_step(&l)?;
        if recipe.ema > 0.0 {
            for (e, v) in ema.iter_mut().zip(&net.vars) {
                *e = ((&*e * recipe.ema)? + (v.as_tensor().detach() * (1.0 - recipe.ema))?)?;
            }
        }
        running += l.to_scalar::<f32>()? as f64;
        let every = recipe.log_every.max(1);
        if (step + 1) % every == 0 || step + 1 == recipe.steps {
            let count = (step % every + 1) as f64;
            let mean = (running / count) as f32;
            loss.push((step + 1, mean));
            progress(step + 1, mean);
            running = 0.0;
        }
    }
    let finals: Vec<Tensor> = if recipe.ema > 0.0 {
        ema
    } else {
        net.vars.iter().map(|v| v.as_tensor().clone()).collect()
    };
    let flat = |t: &Tensor| -> Result<Vec<f32>> { Ok(t.flatten_all()?.to_vec1::<f32>()?) };
    // Candle holds one Var per Linear; the core stores all block weights, then all biases.
    let mut params = Vec::with_capacity(arch.param_count());
    for t in &finals[..4] {
        params.extend(flat(t)?);
    }
    let l = arch.blocks as usize;
    for i in 0..l {
        params.extend(flat(&finals[4 + 2 * i])?);
    }
    for i in 0..l {
        params.extend(flat(&finals[5 + 2 * i])?);
    }
    params.extend(flat(&finals[4 + 2 * l])?);
    params.extend(flat(&finals[5 + 2 * l])?);
    if let Some(m) = mixture {
        params.extend_from_slice(&m.weights);
        params.extend_from_slice(&m.means);
        params.extend_from_slice(&m.scales);
    }
    ensure!(
        params.len() == arch.param_count(),
        "internal: exported parameter count"
    );
    Ok(Trained { arch, params, loss })
}

/// Zero-sized check that the tensor type used is f32 throughout.
const _: DType = DType::F32;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ot_pairing_is_a_permutation_that_shortens_paths() {
        let mut rng = Prng::seed_from_u64(1);
        let d = 2;
        let data: Vec<f32> = (0..200)
            .map(|i| ((i * 37) % 100) as f32 * 0.06 - 3.0)
            .collect();
        let (x0, x1) = ot_pairs(&data, d, 50, true, None, &mut rng, |_| {});
        let mut a: Vec<u32> = data.iter().map(|v| v.to_bits()).collect();
        let mut b: Vec<u32> = x1.iter().map(|v| v.to_bits()).collect();
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b, "every configuration is used once");
        let cost = |x: &[f32]| -> f64 {
            (0..100)
                .map(|i| distance_sq(&x0[i * d..(i + 1) * d], &x[i * d..(i + 1) * d], true))
                .sum()
        };
        assert!(cost(&x1) < cost(&data) * 0.8);
    }

    #[test]
    fn schedule_warms_up_then_decays() {
        let r = Recipe {
            steps: 1000,
            warmup: 100,
            ..Recipe::default()
        };
        assert!(r.lr_at(0) < r.lr_at(99));
        assert!((r.lr_at(100) - r.lr).abs() < 1e-12);
        assert!(r.lr_at(999) < r.lr * 0.02);
    }
}
