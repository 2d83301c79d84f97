//! Training a collision screen ([`armflow_core::screen`]): a classifier of configurations,
//! free or colliding, by logistic regression (binary cross-entropy on its logit) with `AdamW`.
//!
//! The network is the core's screen, held as plain `f32` tensors in the core's order: the
//! periodic features (computed by the core's own function), a linear map and `ReLU`, `L`
//! blocks of a `C x C` linear map and `ReLU`, one linear output. Its gradient is written out
//! over ndarray's matrix products, as the flow's is ([`super::net`]);
//! `screen_gradient_matches_finite_differences` (in `host-trainer/tests/unit/screen.rs`) checks
//! it, and `tests/screen.rs` checks the trained network's scores against the core's.

use super::adamw::AdamW;
use super::net::{column_sums, gemm};
use super::pairing::index;
use anyhow::{Result, ensure};
use armflow_core::Activation;
use armflow_core::rng::{Prng, SeedableRng, uniform01};
use armflow_core::screen::{ScreenArch, ScreenFeatures, ScreenTensor};

/// How a screen is trained.
#[derive(Clone, Debug, PartialEq)]
pub struct ScreenRecipe {
    /// Channels of every hidden layer.
    pub channels: usize,
    /// Hidden `C x C` blocks after the input layer.
    pub blocks: usize,
    /// What the input layer sees.
    pub features: ScreenFeatures,
    /// Optimiser steps.
    pub steps: usize,
    /// Configurations per step.
    pub batch: usize,
    /// Peak learning rate (linear warm-up over [`warmup`](Self::warmup) steps, then cosine
    /// decay to a tenth of it).
    pub lr: f64,
    /// Warm-up steps.
    pub warmup: usize,
    /// `AdamW`'s decoupled weight decay.
    pub weight_decay: f64,
    /// The seed of the initialisation and the batches.
    pub seed: u64,
}

impl Default for ScreenRecipe {
    /// 64 channels, 2 blocks, 10,000 steps of 512: the measured defaults (`BENCHMARKS.md`,
    /// "Screening").
    fn default() -> Self {
        Self {
            channels: 64,
            blocks: 2,
            features: ScreenFeatures::Periodic,
            steps: 10_000,
            batch: 512,
            lr: 2e-3,
            warmup: 200,
            weight_decay: 1e-4,
            seed: 0,
        }
    }
}

impl ScreenRecipe {
    /// The learning rate at `step`.
    fn lr_at(&self, step: usize) -> f64 {
        if step < self.warmup {
            return self.lr * (step + 1) as f64 / self.warmup as f64;
        }
        let span = self.steps.saturating_sub(self.warmup).max(1) as f64;
        let p = (step - self.warmup) as f64 / span;
        self.lr * (0.1 + 0.9 * 0.5 * (1.0 + (std::f64::consts::PI * p).cos()))
    }

    /// The architecture this recipe trains for `joints` joints, with the sampler's
    /// `threshold` (a logit) and candidate cap.
    pub fn arch(&self, joints: usize, threshold: f32, candidates: u32) -> ScreenArch {
        ScreenArch {
            joints: joints as u32,
            channels: self.channels as u32,
            blocks: self.blocks as u32,
            features: self.features,
            activation: Activation::Relu,
            threshold,
            candidates,
        }
    }
}

/// Configurations with their labels: `q` flat (`joints` values each), `free[i]` whether the
/// exact check found configuration `i` collision-free.
#[derive(Clone, Debug, Default)]
pub struct Labelled {
    /// The configurations, flat.
    pub q: Vec<f32>,
    /// Their labels.
    pub free: Vec<bool>,
    /// Joints per configuration.
    pub joints: usize,
}

impl Labelled {
    /// How many configurations it holds.
    pub fn len(&self) -> usize {
        self.free.len()
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.free.is_empty()
    }
}

/// The `kind` features of every configuration of `q` (flat, `joints` each), as the core's
/// screen computes them.
pub fn features(kind: ScreenFeatures, q: &[f32], joints: usize) -> Vec<f32> {
    let width = kind.width(joints as u32) as usize;
    let mut out = vec![0.0f32; q.len() / joints.max(1) * width];
    for (x, f) in q
        .chunks_exact(joints.max(1))
        .zip(out.chunks_exact_mut(width.max(1)))
    {
        kind.write(x, f);
    }
    out
}

/// A screen's tensors in the core's order (one `Vec` per [`ScreenArch::tensors`] entry).
#[derive(Clone, Debug)]
pub struct ScreenNet {
    /// The architecture (its threshold and cap are not used in training).
    pub arch: ScreenArch,
    /// The six tensors.
    pub tensors: Vec<Vec<f32>>,
}

/// What a forward pass keeps for the backward one: every layer's pre-activation and output.
struct Tape {
    /// Pre-activations of the input layer and each block, `rows x C` each.
    pre: Vec<Vec<f32>>,
    /// Their `ReLU`s.
    post: Vec<Vec<f32>>,
    /// The scores, `rows`.
    logits: Vec<f32>,
}

impl ScreenNet {
    /// `PyTorch`'s default initialisation of every linear map (uniform in `+-1/sqrt(fan_in)`).
    pub fn new(arch: ScreenArch, rng: &mut Prng) -> Self {
        let (c, f) = (arch.channels as usize, arch.input_width());
        let fans = [f, f, c, c, c, c];
        let tensors = arch
            .tensors()
            .iter()
            .zip(fans)
            .map(|(&(_, len), fan)| {
                let b = 1.0 / (fan as f32).sqrt();
                (0..len).map(|_| (2.0 * uniform01(rng) - 1.0) * b).collect()
            })
            .collect();
        Self { arch, tensors }
    }

    /// The parameters flat, in file order.
    pub fn params(&self) -> Vec<f32> {
        self.tensors.concat()
    }

    fn t(&self, role: ScreenTensor) -> &[f32] {
        let i = self
            .arch
            .tensors()
            .iter()
            .position(|&(r, _)| r == role)
            .unwrap_or(0);
        &self.tensors[i]
    }

    /// The scores of `rows` feature rows.
    pub fn scores(&self, feat: &[f32], rows: usize) -> Vec<f32> {
        self.forward(feat, rows).logits
    }

    fn forward(&self, feat: &[f32], rows: usize) -> Tape {
        let (c, f, l) = (
            self.arch.channels as usize,
            self.arch.input_width(),
            self.arch.blocks as usize,
        );
        let mut pre = Vec::with_capacity(l + 1);
        let mut post = Vec::with_capacity(l + 1);
        let affine = |x: &[f32], k: usize, w: &[f32], b: &[f32]| {
            let mut a: Vec<f32> = b.iter().copied().cycle().take(rows * c).collect();
            gemm((rows, k, c), x, false, w, true, 1.0, &mut a);
            a
        };
        let a = affine(
            feat,
            f,
            self.t(ScreenTensor::InWeight),
            self.t(ScreenTensor::InBias),
        );
        post.push(a.iter().map(|v| v.max(0.0)).collect::<Vec<f32>>());
        pre.push(a);
        let (bw, bb) = (
            self.t(ScreenTensor::BlockWeights),
            self.t(ScreenTensor::BlockBiases),
        );
        for b in 0..l {
            let a = affine(
                &post[b],
                c,
                &bw[b * c * c..(b + 1) * c * c],
                &bb[b * c..(b + 1) * c],
            );
            post.push(a.iter().map(|v| v.max(0.0)).collect());
            pre.push(a);
        }
        let (wo, bo) = (
            self.t(ScreenTensor::OutWeight),
            self.t(ScreenTensor::OutBias)[0],
        );
        let mut logits = vec![bo; rows];
        gemm((rows, c, 1), &post[l], false, wo, false, 1.0, &mut logits);
        Tape { pre, post, logits }
    }

    /// The mean binary cross-entropy of the scores of `rows` feature rows against `labels`
    /// (1 free, 0 colliding), and its gradient with respect to every tensor.
    pub fn loss_and_grad(&self, feat: &[f32], labels: &[f32], rows: usize) -> (f32, Vec<Vec<f32>>) {
        let (c, f, l) = (
            self.arch.channels as usize,
            self.arch.input_width(),
            self.arch.blocks as usize,
        );
        let tape = self.forward(feat, rows);
        let mut loss = 0.0f64;
        let mut dz = vec![0.0f32; rows];
        for ((d, &z), &y) in dz.iter_mut().zip(&tape.logits).zip(labels) {
            // log(1 + e^z) - y z, written to stay finite for large |z|.
            loss += f64::from(z.max(0.0) - y * z + (-z.abs()).exp().ln_1p());
            *d = (super::net::sigmoid(z) - y) / rows as f32;
        }
        let mut grads: Vec<Vec<f32>> = self.tensors.iter().map(|t| vec![0.0; t.len()]).collect();
        // Output layer.
        gemm(
            (c, rows, 1),
            &tape.post[l],
            true,
            &dz,
            false,
            0.0,
            &mut grads[4],
        );
        grads[5][0] = dz.iter().sum();
        let wo = self.t(ScreenTensor::OutWeight);
        let mut dh = vec![0.0f32; rows * c];
        gemm((rows, 1, c), &dz, false, wo, false, 0.0, &mut dh);
        let bw = self.t(ScreenTensor::BlockWeights);
        for b in (0..l).rev() {
            // Through block b's ReLU: its pre-activation is tape.pre[b + 1].
            for (g, &a) in dh.iter_mut().zip(&tape.pre[b + 1]) {
                if a <= 0.0 {
                    *g = 0.0;
                }
            }
            gemm(
                (c, rows, c),
                &dh,
                true,
                &tape.post[b],
                false,
                0.0,
                &mut grads[2][b * c * c..(b + 1) * c * c],
            );
            column_sums(&dh, c, &mut grads[3][b * c..(b + 1) * c]);
            let mut below = vec![0.0f32; rows * c];
            gemm(
                (rows, c, c),
                &dh,
                false,
                &bw[b * c * c..(b + 1) * c * c],
                false,
                0.0,
                &mut below,
            );
            dh = below;
        }
        for (g, &a) in dh.iter_mut().zip(&tape.pre[0]) {
            if a <= 0.0 {
                *g = 0.0;
            }
        }
        gemm((c, rows, f), &dh, true, feat, false, 0.0, &mut grads[0]);
        column_sums(&dh, c, &mut grads[1]);
        ((loss / rows as f64) as f32, grads)
    }
}

/// A trained screen: its network and the loss curve `(step, mean loss since the last point)`.
#[derive(Clone, Debug)]
pub struct TrainedScreen {
    /// The network.
    pub net: ScreenNet,
    /// The loss curve.
    pub loss: Vec<(usize, f32)>,
}

/// Trains a screen on `data` with `recipe`; `progress` is called with the steps done.
pub fn train_screen(
    recipe: &ScreenRecipe,
    data: &Labelled,
    mut progress: impl FnMut(usize),
) -> Result<TrainedScreen> {
    ensure!(!data.is_empty(), "a screen needs labelled configurations");
    ensure!(
        recipe.batch > 0 && recipe.steps > 0,
        "a screen needs steps and a batch"
    );
    let d = data.joints;
    let arch = recipe.arch(d, 0.0, 1);
    arch.validate()?;
    let mut rng = Prng::seed_from_u64(recipe.seed);
    let mut net = ScreenNet::new(arch, &mut rng);
    let feat = features(arch.features, &data.q, d);
    let width = arch.input_width();
    let labels: Vec<f32> = data.free.iter().map(|&f| f32::from(u8::from(f))).collect();
    let mut opt = AdamW::new(
        net.tensors.iter().map(|t| vec![0.0; t.len()]).collect(),
        recipe.lr,
        recipe.weight_decay,
    );
    let (mut xb, mut yb) = (
        vec![0.0f32; recipe.batch * width],
        vec![0.0f32; recipe.batch],
    );
    let every = (recipe.steps / 100).max(1);
    let (mut loss, mut since, mut acc) = (Vec::new(), 0usize, 0.0f64);
    for step in 0..recipe.steps {
        for (x, y) in xb.chunks_exact_mut(width).zip(yb.iter_mut()) {
            let i = index(&mut rng, data.len());
            x.copy_from_slice(&feat[i * width..(i + 1) * width]);
            *y = labels[i];
        }
        let (l, grads) = net.loss_and_grad(&xb, &yb, recipe.batch);
        ensure!(l.is_finite(), "the screen's loss diverged at step {step}");
        opt.lr = recipe.lr_at(step);
        opt.step(&mut net.tensors, &grads);
        acc += f64::from(l);
        since += 1;
        if (step + 1) % every == 0 || step + 1 == recipe.steps {
            loss.push((step + 1, (acc / since as f64) as f32));
            (acc, since) = (0.0, 0);
            progress(step + 1);
        }
    }
    Ok(TrainedScreen { net, loss })
}

/// The logit of probability `p` (the threshold a probability threshold stands for).
pub fn logit(p: f64) -> f32 {
    (p / (1.0 - p)).ln() as f32
}

/// The probability of logit `z`: the inverse of [`logit`].
pub fn probability(z: f32) -> f64 {
    1.0 / (1.0 + (-f64::from(z)).exp())
}
