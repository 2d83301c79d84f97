//! The network the trainer optimises: the core's architecture as plain `f32` tensors (one per
//! Linear weight and bias), its forward pass and its gradient written out over ndarray's matrix
//! products, and the one mapping between its layers and the core's tensor roles.
//!
//! The gradient is the chain rule through the four layer kinds the architecture has (a Linear,
//! the activation, the residual sum, the mean squared error), so no automatic differentiation
//! is needed; `tests/trainer_core.rs` checks the forward pass against the core and
//! `gradient_matches_finite_differences` (in `host-trainer/tests/unit/train_net.rs`) checks the
//! backward pass.

use super::inputs;
use anyhow::{Result, bail, ensure};
use armflow_core::rng::{Prng, uniform01};
use armflow_core::{Activation, Arch, Tensor as Role};
use ndarray::linalg::general_mat_mul;
use ndarray::{ArrayView2, ArrayViewMut2};

/// `PyTorch`'s default initialisation of a Linear: uniform in `+-1/sqrt(fan_in)`.
fn init(rng: &mut Prng, len: usize, fan_in: usize) -> Vec<f32> {
    let b = 1.0 / (fan_in as f32).sqrt();
    (0..len).map(|_| (2.0 * uniform01(rng) - 1.0) * b).collect()
}

/// A Linear layer of the network, in the order its tensors are created and initialised.
#[derive(Clone, Copy)]
enum Layer {
    /// The input projection of `[features, conditioning]`.
    In,
    /// The projection of the time embedding.
    Time,
    /// Hidden block `l`.
    Block(usize),
    /// The output projection.
    Out,
    /// Block `l`'s FiLM projection of the time embedding (a [`Variant`] with `film` only):
    /// `2C` outputs, the scale then the shift.
    Film(usize),
}

/// Where a layer's weight sits in [`Net::tensors`] (its bias is the next one), for `blocks`
/// blocks. A variant's FiLM layers come after the core's layers, so those keep their slots.
const fn slot(layer: Layer, blocks: usize) -> usize {
    match layer {
        Layer::In => 0,
        Layer::Time => 2,
        Layer::Block(l) => 4 + 2 * l,
        Layer::Out => 4 + 2 * blocks,
        Layer::Film(l) => 6 + 2 * blocks + 2 * l,
    }
}

/// A change of the hidden blocks that the core's weight format does not hold, trained and
/// sampled on the host only to measure whether it would earn a place there (BENCHMARKS.md,
/// "Architecture"; the `architecture` example). The default is the core's own network.
///
/// With both off, the blocks are the core's: block `l` maps `h` to `act(W_l h + b_l)` (plus
/// `h` when residual) and the time embedding's projection is added to the input projection
/// once. With `film`, the time embedding
/// conditions every block instead (feature-wise linear modulation): `u = n (1 + gamma_l(t)) +
/// beta_l(t)`, `[gamma_l, beta_l] = F_l e(t) + f_l` (zero-initialised, so training starts
/// from the plain block), and the input projection gets no time term. With `norm`, `n` is the
/// block input normalised per row (zero mean, unit variance, no learned affine: `W_l` and
/// FiLM carry the scale), else `n = h`. Both need a residual network.
///
/// # Example
/// ```
/// use armflow_trainer::train::net::Variant;
/// assert!(Variant::default().is_plain());
/// assert_eq!(Variant { film: true, norm: true }.name(), "film+norm");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Variant {
    /// Time conditioning by FiLM in every block instead of one addition at the input.
    pub film: bool,
    /// Each block's input normalised per row.
    pub norm: bool,
}

impl Variant {
    /// Every variant, the core's network first.
    pub const ALL: [Self; 4] = [
        Self {
            film: false,
            norm: false,
        },
        Self {
            film: true,
            norm: false,
        },
        Self {
            film: false,
            norm: true,
        },
        Self {
            film: true,
            norm: true,
        },
    ];

    /// Whether this is the core's network.
    pub const fn is_plain(self) -> bool {
        !self.film && !self.norm
    }

    /// `plain`, `film`, `norm` or `film+norm`.
    pub const fn name(self) -> &'static str {
        match (self.film, self.norm) {
            (false, false) => "plain",
            (true, false) => "film",
            (false, true) => "norm",
            (true, true) => "film+norm",
        }
    }
}

/// The normalisation's `epsilon`, added to each row's variance.
const NORM_EPS: f32 = 1e-5;

/// `c = a b + beta c` for row-major `a` (`m x k`, or `k x m` read transposed when `ta`), `b`
/// (`k x n`, or `n x k` when `tb`) and `c` (`m x n`).
pub(super) fn gemm(
    (m, k, n): (usize, usize, usize),
    a: &[f32],
    ta: bool,
    b: &[f32],
    tb: bool,
    beta: f32,
    c: &mut [f32],
) {
    let view = |v, rows, cols, t| {
        let shape = if t { (cols, rows) } else { (rows, cols) };
        let x = ArrayView2::from_shape(shape, v).expect("internal: a matrix's length");
        if t { x.reversed_axes() } else { x }
    };
    let (a, b) = (view(a, m, k, ta), view(b, k, n, tb));
    let mut c = ArrayViewMut2::from_shape((m, n), c).expect("internal: a matrix's length");
    general_mat_mul(1.0, &a, &b, beta, &mut c);
}

/// Adds each column of `g` (`rows x cols`, row-major) into `out` (`cols`).
pub(super) fn column_sums(g: &[f32], cols: usize, out: &mut [f32]) {
    out.fill(0.0);
    for row in g.chunks_exact(cols) {
        for (o, x) in out.iter_mut().zip(row) {
            *o += x;
        }
    }
}

/// The logistic function `s(x) = 1 / (1 + e^-x)`; `SiLU` is `x s(x)`.
pub(crate) fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

/// Normalises `row` in place to zero mean and unit variance (plus [`NORM_EPS`]) and returns
/// the inverse standard deviation it divided by.
fn normalise(row: &mut [f32]) -> f32 {
    let n = row.len() as f32;
    let mean = row.iter().sum::<f32>() / n;
    let var = row.iter().map(|x| (x - mean) * (x - mean)).sum::<f32>() / n;
    let inv = 1.0 / (var + NORM_EPS).sqrt();
    for x in row.iter_mut() {
        *x = (*x - mean) * inv;
    }
    inv
}

/// The activations and gradients of one batch: every buffer the forward and backward passes
/// write, kept between steps so that the passes allocate nothing.
#[derive(Default)]
pub struct Tape {
    /// Rows of the batch the buffers are sized for.
    rows: usize,
    /// The hidden state entering each block, then the last block's output (`blocks + 1`).
    hidden: Vec<Vec<f32>>,
    /// Each block's pre-activation.
    pre: Vec<Vec<f32>>,
    /// A variant's block input after the normalisation (`n`), after FiLM (`u`), the rows'
    /// inverse standard deviations and the FiLM scales and shifts, per block (empty for the
    /// plain network).
    normed: Vec<Vec<f32>>,
    modulated: Vec<Vec<f32>>,
    inv_std: Vec<Vec<f32>>,
    film: Vec<Vec<f32>>,
    /// The gradients with respect to `u` and to the FiLM outputs.
    grad_u: Vec<f32>,
    grad_film: Vec<f32>,
    /// The velocities.
    pub(crate) out: Vec<f32>,
    /// The gradient of the loss with respect to the velocities, then to the hidden state.
    grad_out: Vec<f32>,
    grad_hidden: Vec<f32>,
    grad_pre: Vec<f32>,
    grad_in: Vec<f32>,
}

/// The network: the core's architecture, one tensor per Linear weight (`[out, in]`, row-major)
/// and bias, each weight followed by its bias: the input projection, the time embedding's
/// projection, the hidden blocks in order, the output projection.
pub struct Net {
    /// The weights and biases, in that order.
    pub tensors: Vec<Vec<f32>>,
    /// `(out, in)` of each Linear, in order.
    shapes: Vec<(usize, usize)>,
    blocks: usize,
    activation: Activation,
    residual: bool,
    variant: Variant,
}

impl Net {
    /// A freshly initialised network (`PyTorch`'s Linear initialisation, from `rng`).
    pub fn new(arch: &Arch, rng: &mut Prng) -> Self {
        Self::with_variant(arch, Variant::default(), rng)
    }

    /// A freshly initialised network of a [`Variant`]: the core's layers initialised as
    /// [`Net::new`] does them (the same draws from `rng`, so the plain variant is the same
    /// network), the FiLM layers at zero.
    ///
    /// # Panics
    /// When the variant is not plain and `arch` is not residual (an internal misuse: the
    /// recipe refuses it first).
    pub fn with_variant(arch: &Arch, variant: Variant, rng: &mut Prng) -> Self {
        assert!(
            variant.is_plain() || arch.residual,
            "internal: a block variant needs a residual network"
        );
        let mut net = Self::shaped(arch, Vec::new());
        for &(o, i) in &net.shapes {
            net.tensors.push(init(rng, o * i, i));
            net.tensors.push(init(rng, o, i));
        }
        if variant.film {
            let (c, e) = (arch.channels as usize, arch.time_dim() as usize);
            for _ in 0..net.blocks {
                net.shapes.push((2 * c, e));
                net.tensors.push(vec![0.0; 2 * c * e]);
                net.tensors.push(vec![0.0; 2 * c]);
            }
        }
        net.variant = variant;
        net
    }

    /// The block variant.
    pub const fn variant(&self) -> Variant {
        self.variant
    }

    /// A network of `arch` holding `tensors` (empty, to be filled in [`slot`] order).
    fn shaped(arch: &Arch, tensors: Vec<Vec<f32>>) -> Self {
        let (c, f, e, d) = (
            arch.channels as usize,
            arch.input_width() as usize,
            arch.time_dim() as usize,
            arch.joints as usize,
        );
        let mut shapes = vec![(c, f), (c, e)];
        shapes.extend((0..arch.blocks).map(|_| (c, c)));
        shapes.push((d, c));
        Self {
            tensors,
            shapes,
            blocks: arch.blocks as usize,
            activation: arch.activation,
            residual: arch.residual,
            variant: Variant::default(),
        }
    }

    /// Zeroed tensors of the network's shapes (gradients, optimiser moments).
    pub fn zeros(&self) -> Vec<Vec<f32>> {
        self.tensors.iter().map(|t| vec![0.0; t.len()]).collect()
    }

    /// `out = x W^T + b` for the Linear `layer` on `rows` rows, added to `out` when
    /// `add`.
    fn linear(&self, layer: Layer, x: &[f32], rows: usize, add: bool, out: &mut [f32]) {
        let i = slot(layer, self.blocks);
        let (o, inp) = self.shapes[i / 2];
        if !add {
            for row in out.chunks_exact_mut(o) {
                row.copy_from_slice(&self.tensors[i + 1]);
            }
        } else {
            for row in out.chunks_exact_mut(o) {
                for (y, b) in row.iter_mut().zip(&self.tensors[i + 1]) {
                    *y += b;
                }
            }
        }
        gemm((rows, inp, o), x, false, &self.tensors[i], true, 1.0, out);
    }

    /// The gradients of the Linear `layer`'s weight (`g^T x`) and bias (the column sums of `g`)
    /// into `grads`, for the gradient `g` of its output on `rows` rows of input `x`.
    fn linear_grads(
        &self,
        layer: Layer,
        g: &[f32],
        x: &[f32],
        rows: usize,
        grads: &mut [Vec<f32>],
    ) {
        let i = slot(layer, self.blocks);
        let (o, inp) = self.shapes[i / 2];
        let (w, b) = grads[i..].split_at_mut(1);
        gemm((o, rows, inp), g, true, x, false, 0.0, &mut w[0]);
        column_sums(g, o, &mut b[0]);
    }

    /// The gradient with respect to the Linear `layer`'s input, `g W`, for the gradient `g` of
    /// its output on `rows` rows: into `out`, or added to it when `add`.
    fn input_grad(&self, layer: Layer, g: &[f32], rows: usize, add: bool, out: &mut [f32]) {
        let i = slot(layer, self.blocks);
        let (o, inp) = self.shapes[i / 2];
        let beta = if add { 1.0 } else { 0.0 };
        gemm((rows, o, inp), g, false, &self.tensors[i], false, beta, out);
    }

    /// The velocities of a batch (`feat`, `emb` flat, one row each) into `tape.out`; `tape` keeps what [`Net::backward`] needs.
    pub fn forward(&self, feat: &[f32], emb: &[f32], tape: &mut Tape) {
        let c = self.shapes[0].0;
        let d = self.shapes[self.blocks + 2].0;
        let rows = feat.len() / self.shapes[0].1.max(1);
        let fits = tape.rows == rows
            && tape.hidden.len() == self.blocks + 1
            && tape.grad_hidden.len() == rows * c
            && tape.out.len() == rows * d
            && tape.normed.len() == self.variant_blocks()
            && tape.film.len() == if self.variant.film { self.blocks } else { 0 }
            && tape.inv_std.len() == if self.variant.norm { self.blocks } else { 0 };
        if !fits {
            let per_block = |width: usize, on: bool| match on {
                true => vec![vec![0.0; rows * width]; self.blocks],
                false => Vec::new(),
            };
            let v = self.variant;
            *tape = Tape {
                rows,
                hidden: vec![vec![0.0; rows * c]; self.blocks + 1],
                pre: vec![vec![0.0; rows * c]; self.blocks],
                normed: per_block(c, !v.is_plain()),
                modulated: per_block(c, !v.is_plain()),
                inv_std: per_block(1, v.norm),
                film: per_block(2 * c, v.film),
                out: vec![0.0; rows * d],
                grad_out: vec![0.0; rows * d],
                grad_hidden: vec![0.0; rows * c],
                grad_pre: vec![0.0; rows * c],
                grad_in: vec![0.0; rows * c],
                grad_u: if v.is_plain() {
                    Vec::new()
                } else {
                    vec![0.0; rows * c]
                },
                grad_film: if v.film {
                    vec![0.0; rows * 2 * c]
                } else {
                    Vec::new()
                },
            };
        }
        self.linear(Layer::In, feat, rows, false, &mut tape.hidden[0]);
        if !self.variant.film {
            self.linear(Layer::Time, emb, rows, true, &mut tape.hidden[0]);
        }
        for l in 0..self.blocks {
            let (before, after) = tape.hidden.split_at_mut(l + 1);
            let (h, next) = (&before[l], &mut after[0]);
            let z = &mut tape.pre[l];
            if self.variant.is_plain() {
                self.linear(Layer::Block(l), h, rows, false, z);
            } else {
                let (n, u) = (&mut tape.normed[l], &mut tape.modulated[l]);
                n.copy_from_slice(h);
                if self.variant.norm {
                    for (row, inv) in n.chunks_exact_mut(c).zip(tape.inv_std[l].iter_mut()) {
                        *inv = normalise(row);
                    }
                }
                u.copy_from_slice(n);
                if self.variant.film {
                    let f = &mut tape.film[l];
                    self.linear(Layer::Film(l), emb, rows, false, f);
                    for ((u, n), f) in u
                        .chunks_exact_mut(c)
                        .zip(n.chunks_exact(c))
                        .zip(f.chunks_exact(2 * c))
                    {
                        let (gamma, beta) = f.split_at(c);
                        for (((u, &n), &g), &b) in u.iter_mut().zip(n).zip(gamma).zip(beta) {
                            *u = n * (1.0 + g) + b;
                        }
                    }
                }
                self.linear(Layer::Block(l), u, rows, false, z);
            }
            for ((y, &z), &h) in next.iter_mut().zip(z.iter()).zip(h) {
                let a = match self.activation {
                    Activation::Relu => z.max(0.0),
                    Activation::Silu | Activation::SiluFast => z * sigmoid(z),
                };
                *y = if self.residual { h + a } else { a };
            }
        }
        self.linear(
            Layer::Out,
            &tape.hidden[self.blocks],
            rows,
            false,
            &mut tape.out,
        );
    }

    /// Blocks whose variant state the tape keeps (none for the plain network).
    fn variant_blocks(&self) -> usize {
        if self.variant.is_plain() {
            0
        } else {
            self.blocks
        }
    }

    /// The mean squared error of the velocities the last [`Net::forward`] left in `tape`
    /// against `target`, with its gradient with respect to every tensor written into `grads`
    /// (shaped as [`Net::zeros`]).
    pub fn backward(
        &self,
        feat: &[f32],
        emb: &[f32],
        target: &[f32],
        tape: &mut Tape,
        grads: &mut [Vec<f32>],
    ) -> f32 {
        self.backward_with(feat, emb, target, None, tape, grads)
    }

    /// As [`Net::backward`], with `extra` (one value per velocity) added to the gradient with
    /// respect to the velocities: the gradient of a further loss term the caller computed from
    /// them (its value is the caller's to add to the returned one).
    pub fn backward_with(
        &self,
        feat: &[f32],
        emb: &[f32],
        target: &[f32],
        extra: Option<&[f32]>,
        tape: &mut Tape,
        grads: &mut [Vec<f32>],
    ) -> f32 {
        let rows = tape.rows;
        let n = target.len() as f64;
        let mut sum = 0.0f64;
        for ((g, &y), &t) in tape.grad_out.iter_mut().zip(&tape.out).zip(target) {
            let r = y - t;
            sum += f64::from(r) * f64::from(r);
            *g = (2.0 / n) as f32 * r;
        }
        if let Some(extra) = extra {
            for (g, &e) in tape.grad_out.iter_mut().zip(extra) {
                *g += e;
            }
        }
        let last = &tape.hidden[self.blocks];
        self.linear_grads(Layer::Out, &tape.grad_out, last, rows, grads);
        self.input_grad(
            Layer::Out,
            &tape.grad_out,
            rows,
            false,
            &mut tape.grad_hidden,
        );
        for l in (0..self.blocks).rev() {
            for ((g, &h), &z) in tape
                .grad_pre
                .iter_mut()
                .zip(&tape.grad_hidden)
                .zip(&tape.pre[l])
            {
                let slope = match self.activation {
                    Activation::Relu => f32::from(u8::from(z > 0.0)),
                    Activation::Silu | Activation::SiluFast => {
                        let s = sigmoid(z);
                        s * (1.0 + z * (1.0 - s))
                    }
                };
                *g = h * slope;
            }
            let block = Layer::Block(l);
            if !self.variant.is_plain() {
                self.variant_block_grads(l, emb, tape, grads);
                core::mem::swap(&mut tape.grad_in, &mut tape.grad_hidden);
                continue;
            }
            self.linear_grads(block, &tape.grad_pre, &tape.hidden[l], rows, grads);
            // Through a residual block the gradient also flows past it, unchanged.
            if self.residual {
                tape.grad_in.copy_from_slice(&tape.grad_hidden);
            }
            self.input_grad(
                block,
                &tape.grad_pre,
                rows,
                self.residual,
                &mut tape.grad_in,
            );
            core::mem::swap(&mut tape.grad_in, &mut tape.grad_hidden);
        }
        self.linear_grads(Layer::In, &tape.grad_hidden, feat, rows, grads);
        if self.variant.film {
            for g in &mut grads[slot(Layer::Time, self.blocks)..][..2] {
                g.fill(0.0);
            }
        } else {
            self.linear_grads(Layer::Time, &tape.grad_hidden, emb, rows, grads);
        }
        (sum / n) as f32
    }

    /// A variant block `l`'s part of the backward pass, from the gradient with respect to its
    /// pre-activation (`tape.grad_pre`) and its output (`tape.grad_hidden`): its weights' and
    /// FiLM layer's gradients into `grads`, the gradient with respect to its input into
    /// `tape.grad_in`.
    fn variant_block_grads(&self, l: usize, emb: &[f32], tape: &mut Tape, grads: &mut [Vec<f32>]) {
        let (rows, c) = (tape.rows, self.shapes[0].0);
        let block = Layer::Block(l);
        self.linear_grads(block, &tape.grad_pre, &tape.modulated[l], rows, grads);
        self.input_grad(block, &tape.grad_pre, rows, false, &mut tape.grad_u);
        // Through FiLM: d gamma = g_u n, d beta = g_u, and g_n = g_u (1 + gamma), left in
        // grad_u.
        if self.variant.film {
            let rows_of = tape
                .grad_u
                .chunks_exact_mut(c)
                .zip(tape.normed[l].chunks_exact(c))
                .zip(tape.film[l].chunks_exact(c * 2))
                .zip(tape.grad_film.chunks_exact_mut(c * 2));
            for (((gu, n), f), gf) in rows_of {
                let (gamma, _) = f.split_at(c);
                let (g_gamma, g_beta) = gf.split_at_mut(c);
                for i in 0..c {
                    g_gamma[i] = gu[i] * n[i];
                    g_beta[i] = gu[i];
                    gu[i] *= 1.0 + gamma[i];
                }
            }
            self.linear_grads(Layer::Film(l), &tape.grad_film, emb, rows, grads);
        }
        // Through the normalisation, per row: g_h = s (g_n - mean(g_n) - n mean(g_n n)).
        if self.variant.norm {
            let rows_of = tape
                .grad_u
                .chunks_exact_mut(c)
                .zip(tape.normed[l].chunks_exact(c))
                .zip(&tape.inv_std[l]);
            for ((g, n), &s) in rows_of {
                let mean_g = g.iter().sum::<f32>() / c as f32;
                let mean_gn = g.iter().zip(n).map(|(g, n)| g * n).sum::<f32>() / c as f32;
                for (g, &n) in g.iter_mut().zip(n) {
                    *g = s * (*g - mean_g - n * mean_gn);
                }
            }
        }
        // The residual path adds the block's output gradient unchanged.
        for ((gi, &gh), &gu) in tape
            .grad_in
            .iter_mut()
            .zip(&tape.grad_hidden)
            .zip(&tape.grad_u)
        {
            *gi = gh + gu;
        }
    }
}

/// The tensors of a network (`tensors` in [`slot`] order) as the core's parameters, in
/// [`Arch::tensors`] order, with `table` (weights, centres, scales) for a component table.
pub(crate) fn export(
    arch: &Arch,
    tensors: &[Vec<f32>],
    table: Option<[&[f32]; 3]>,
) -> Result<Vec<f32>> {
    let blocks = arch.blocks as usize;
    let flat = |layer: Layer, bias: usize| &tensors[slot(layer, blocks) + bias][..];
    let mut params = Vec::with_capacity(arch.param_count());
    for (role, _) in arch.tensors() {
        match role {
            Role::InWeight => params.extend_from_slice(flat(Layer::In, 0)),
            Role::InBias => params.extend_from_slice(flat(Layer::In, 1)),
            Role::TimeWeight => params.extend_from_slice(flat(Layer::Time, 0)),
            Role::TimeBias => params.extend_from_slice(flat(Layer::Time, 1)),
            // The network holds one tensor per Linear; the core stores all block weights, then all biases.
            Role::BlockWeights => {
                for l in 0..blocks {
                    params.extend_from_slice(flat(Layer::Block(l), 0));
                }
            }
            Role::BlockBiases => {
                for l in 0..blocks {
                    params.extend_from_slice(flat(Layer::Block(l), 1));
                }
            }
            Role::OutWeight => params.extend_from_slice(flat(Layer::Out, 0)),
            Role::OutBias => params.extend_from_slice(flat(Layer::Out, 1)),
            Role::ComponentWeights | Role::ComponentMeans | Role::ComponentScales => {
                let Some(t) = table else {
                    bail!("internal: a component tensor without a table");
                };
                params.extend_from_slice(t[role.slot() - Role::ComponentWeights.slot()]);
            }
            Role::TableTimes | Role::TableRows => bail!("training embeds time; bake afterwards"),
        }
    }
    ensure!(
        params.len() == arch.param_count(),
        "internal: exported parameter count"
    );
    Ok(params)
}

/// Evaluates the trainer's network of trained parameters on a batch, for cross-checks against
/// the core: `x` flat (`n * D`), `cond` flat (`n * arch.cond`: component codes), one `t` per
/// row; returns the velocities flat.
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
    let (c, d) = (arch.channels as usize, arch.joints as usize);
    ensure!(
        arch.time_dim() > 0,
        "forward_batch needs a model that embeds time"
    );
    let blocks = arch.blocks as usize;
    let part = |role: Role| arch.tensor_range(role).map_or(&[][..], |r| &params[r]);
    let mut tensors = vec![
        part(Role::InWeight).to_vec(),
        part(Role::InBias).to_vec(),
        part(Role::TimeWeight).to_vec(),
        part(Role::TimeBias).to_vec(),
    ];
    let (ws, bs) = (part(Role::BlockWeights), part(Role::BlockBiases));
    for l in 0..blocks {
        tensors.push(ws[l * c * c..(l + 1) * c * c].to_vec());
        tensors.push(bs[l * c..(l + 1) * c].to_vec());
    }
    tensors.push(part(Role::OutWeight).to_vec());
    tensors.push(part(Role::OutBias).to_vec());
    let net = Net::shaped(arch, tensors);
    let (feat, emb) = inputs(arch, x, cond, t)?;
    let mut tape = Tape::default();
    net.forward(&feat, &emb, &mut tape);
    ensure!(
        tape.out.len() == t.len() * d,
        "internal: velocities of the batch"
    );
    Ok(tape.out)
}
