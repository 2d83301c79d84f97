//! `AdamW`: Adam with decoupled weight decay (Loshchilov and Hutter), over the network's
//! tensors.
//!
//! The update of every parameter `theta` with gradient `g` at step `t` (from 1):
//! `m = b1 m + (1 - b1) g`, `v = b2 v + (1 - b2) g^2`,
//! `theta = theta (1 - lr wd) - lr (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps)`,
//! as `PyTorch`'s `AdamW` computes it, biases and weights alike.

/// The decay of the first moment.
pub const BETA1: f64 = 0.9;
/// The decay of the second moment.
pub const BETA2: f64 = 0.999;
/// Added to the second moment's root, against division by zero.
pub const EPS: f32 = 1e-8;

/// The optimiser's settings and state: both moments of every tensor, and the step count.
pub struct AdamW {
    /// The learning rate of the next step.
    pub lr: f64,
    weight_decay: f64,
    step: i32,
    m: Vec<Vec<f32>>,
    v: Vec<Vec<f32>>,
}

impl AdamW {
    /// An optimiser for tensors shaped as `zeros` (moments start at zero), with the usual
    /// [`BETA1`], [`BETA2`] and [`EPS`].
    pub fn new(zeros: Vec<Vec<f32>>, lr: f64, weight_decay: f64) -> Self {
        Self {
            lr,
            weight_decay,
            step: 0,
            v: zeros.clone(),
            m: zeros,
        }
    }

    /// One step: moves every tensor of `params` against its gradient in `grads`.
    pub fn step(&mut self, params: &mut [Vec<f32>], grads: &[Vec<f32>]) {
        self.step = self.step.saturating_add(1);
        let scale_m = (1.0 / (1.0 - BETA1.powi(self.step))) as f32;
        let scale_v = (1.0 / (1.0 - BETA2.powi(self.step))) as f32;
        let decay = (1.0 - self.lr * self.weight_decay) as f32;
        let (lr, eps) = (self.lr as f32, EPS);
        let (b1, b2) = (BETA1 as f32, BETA2 as f32);
        let tensors = params
            .iter_mut()
            .zip(grads)
            .zip(self.m.iter_mut().zip(&mut self.v));
        for ((theta, g), (m, v)) in tensors {
            for (((x, &g), m), v) in theta.iter_mut().zip(g).zip(m.iter_mut()).zip(v.iter_mut()) {
                *m = b1 * *m + (1.0 - b1) * g;
                *v = b2 * *v + (1.0 - b2) * g * g;
                let step = (*m * scale_m) / ((*v * scale_v).sqrt() + eps);
                *x = *x * decay - lr * step;
            }
        }
    }
}
