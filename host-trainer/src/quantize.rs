//! Post-training quantisation: an `f32` model into the core's integer model (format version 2;
//! [`crate::model`] loads such files like any other).
//!
//! The recipe (what TensorFlow Lite's converter does for a fully connected network):
//!
//! 1. **Fold** the first hidden block into the input layer: with no nonlinearity between them,
//!    `W_0 (W_in [f, c] + b_in + T_p) + b_0` is `W' f + U_p + V_k`: one `C x 2D` map of the
//!    features, a row per time point and a column per component (in `f64`). This takes a
//!    `C x C` product out of every evaluation.
//! 2. **Calibrate** on the model's own evaluations: the `f32` sampler draws
//!    [`Options::calibration`] samples and every network input it evaluates (configuration,
//!    component code, time) is run through the folded network in `f64`; each activation
//!    tensor's scale is its largest value times [`Options::headroom`] over the grid's top. A
//!    goal-conditioned model draws each sample for a goal of its own
//!    ([`calibration_goals`]: the tool goals of fresh free configurations).
//! 3. **Round**: weights per output channel symmetric onto `[-127, 127]`, biases, time rows
//!    and conditioning columns (the component code's, a goal encoding's) onto the `i32`
//!    accumulator grid of their channel, output bias in `f32`.

use crate::error::input;
use crate::model::HostModel;
use crate::weights::LoadedWeights;
use anyhow::Result;
use armflow_core::mixture::Components;
use armflow_core::quant::{self, QuantArch, QuantParams};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_core::{
    Activation, Arch, Features, Sampler, Tensor, TimeConditioning, Velocity, VelocityField, format,
};
use nalgebra::SVector;
use std::cell::RefCell;

/// How to quantise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Activation width: 8 or 16 bits.
    pub act_bits: u8,
    /// Fold the first hidden block into the input layer.
    pub fold: bool,
    /// Samples whose evaluations calibrate the activation scales.
    pub calibration: usize,
    /// Seed of the calibration draws.
    pub seed: u64,
    /// Each activation tensor's scale maps its largest calibrated value times this factor to
    /// the top of its grid (1: the largest value seen is the top; above 1 leaves room).
    pub headroom: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            act_bits: 16,
            fold: true,
            calibration: 2_000,
            seed: 1,
            headroom: 1.25,
        }
    }
}

/// What a quantisation run measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Report {
    /// Bytes of the quantised file.
    pub bytes: usize,
    /// Bytes of the `f32` file it came from.
    pub f32_bytes: usize,
    /// Activation width.
    pub act_bits: u8,
    /// Whether the first block was folded into the input layer.
    pub folded: bool,
    /// Multiply-accumulates per evaluation, quantised.
    pub macs_per_eval: usize,
    /// Multiply-accumulates per evaluation of the `f32` model.
    pub f32_macs_per_eval: usize,
    /// Network evaluations the calibration ran.
    pub calibration_evals: usize,
    /// Each activation tensor's scale (`act.scale`).
    pub act_scales: Vec<f32>,
    /// RMS over the calibration evaluations of `v_q - v_f32`, per velocity component.
    pub velocity_rms_error: f64,
    /// RMS of the `f32` velocity on the same evaluations.
    pub velocity_rms: f64,
    /// Largest `|v_q - v_f32|` on a calibration evaluation.
    pub velocity_max_error: f64,
}

/// One network evaluation the sampler made: the state, the whole conditioning input, the time.
#[derive(Clone, Debug)]
struct Eval {
    x: Vec<f32>,
    cond: Vec<f32>,
    t: f32,
}

/// A field that records every evaluation the sampler asks of the model it wraps.
struct Recorder<'a, const D: usize> {
    model: &'a dyn HostModel,
    log: RefCell<Vec<Eval>>,
}

impl<const D: usize> VelocityField<D> for Recorder<'_, D> {
    fn velocity(&self, x: &SVector<f32, D>, cond: &[f32], t: f32) -> Velocity<D> {
        self.log.borrow_mut().push(Eval {
            x: x.as_slice().to_vec(),
            cond: cond.to_vec(),
            t,
        });
        let v = self.model.velocity(x.as_slice(), cond, t)?;
        Ok(SVector::from_fn(|i, _| v[i]))
    }
    fn components(&self) -> Option<Components<'_>> {
        self.model.components()
    }
    fn limits(&self) -> armflow_core::Limits {
        self.model.arch().limits
    }
}

fn record<const D: usize>(
    model: &dyn HostModel,
    sampler: &Sampler,
    n: usize,
    seed: u64,
    goals: &[Vec<f32>],
) -> Result<Vec<Eval>> {
    let rec = Recorder::<D> {
        model,
        log: RefCell::new(Vec::new()),
    };
    let mut rng = Prng::seed_from_u64(seed);
    for i in 0..n {
        let cond = goals
            .get(i % goals.len().max(1))
            .map_or(&[][..], Vec::as_slice);
        let _: [f32; D] = sampler.sample(&rec, &mut rng, cond)?;
    }
    Ok(rec.log.into_inner())
}

/// The evaluations `n` samples of `model` make with its default sampler, sample `i` for the
/// conditioning input `goals[i]` (cycled; none when `goals` is empty).
fn calibration_evals(
    model: &dyn HostModel,
    n: usize,
    seed: u64,
    goals: &[Vec<f32>],
) -> Result<Vec<Eval>> {
    let arch = model.arch();
    let sampler = Sampler::for_model(arch)?;
    crate::with_joints!(arch.joints, D => record::<D>(model, &sampler, n, seed, goals))
}

/// The conditioning inputs a goal-conditioned model of `arch` is calibrated on: the tool goals
/// of `n` fresh free configurations of `scene` (drawn as `armflow goals` draws, on a stream of
/// their own), encoded as the model encodes its goals. Empty for a model without goals.
///
/// # Errors
/// An input error for a planar scene or one of another joint count than the model's; a scene
/// whose free space the rejection sampler cannot find.
pub fn calibration_goals(
    scene: &crate::scene::LoadedScene,
    arch: &Arch,
    n: usize,
    seed: u64,
) -> Result<Vec<Vec<f32>>> {
    let Some(enc) = arch.goal else {
        return Ok(Vec::new());
    };
    scene.require_spatial("quantising a goal-conditioned model")?;
    if scene.joints() != arch.joints as usize {
        return Err(input(format!(
            "{}: the scene's arm has {} joints but the model {}",
            scene.name,
            scene.joints(),
            arch.joints
        )));
    }
    let mut rng = Prng::seed_from_u64(crate::seeds::derive(
        seed,
        crate::seeds::Stream::Calibration,
    ));
    let q = crate::data::rejection_sample(
        &*scene.check,
        n,
        &mut rng,
        crate::data::Rejection::default(),
        |_| {},
    )?;
    let poses: Vec<_> = q
        .chunks_exact(scene.joints())
        .map(|c| scene.check.tool_pose(c))
        .collect();
    let cond = crate::commands::train::encode_poses(&poses, &enc)
        .map_err(|e| anyhow::anyhow!("{}: a calibration goal: {e}", scene.name))?;
    Ok(cond
        .chunks_exact(enc.kind.encoded_width())
        .map(<[f32]>::to_vec)
        .collect())
}

/// The network a quantised file describes, in `f64` before rounding.
struct RealNet {
    /// `C x F`: the input layer per real feature.
    input: Vec<f64>,
    /// `P x C`.
    table: Vec<f64>,
    /// `N x C`: the column of each conditioning input (the component code, then a goal's
    /// encoding).
    columns: Vec<f64>,
    /// Each hidden layer: `C x C` weights and `C` biases.
    hidden: Vec<(Vec<f64>, Vec<f64>)>,
    /// `D x C`, `D`.
    output: (Vec<f64>, Vec<f64>),
    /// The time points.
    times: Vec<f32>,
}

/// Refuses a model the quantised core cannot run, naming why.
pub fn check_quantizable(arch: &Arch) -> Result<()> {
    let why = if arch.features != Features::Periodic {
        Some("raw angle features (quantised models need periodic features)")
    } else if arch.activation != Activation::Relu {
        Some("a SiLU activation (quantised models need ReLU)")
    } else if arch.residual {
        Some("residual blocks")
    } else if !matches!(arch.time, TimeConditioning::Table { .. }) {
        Some("a time embedding (bake it first: armflow bake)")
    } else if arch.cond != arch.components && arch.goal.is_none() {
        Some("conditioning inputs beyond the component code that are not a goal")
    } else {
        None
    };
    match why {
        Some(w) => Err(input(format!("cannot quantise a model with {w}"))),
        None => Ok(()),
    }
}

impl RealNet {
    fn of(arch: &Arch, params: &[f32], fold: bool) -> Self {
        let part = |role| -> Vec<f64> {
            arch.tensor_range(role).map_or(Vec::new(), |r| {
                params[r].iter().map(|&v| v as f64).collect()
            })
        };
        let (c, l, k) = (
            arch.channels as usize,
            arch.blocks as usize,
            arch.cond as usize,
        );
        let f = arch.features.width(arch.joints) as usize;
        let fin = arch.input_width() as usize;
        let w_in = part(Tensor::InWeight);
        let b_in = part(Tensor::InBias);
        let rows = part(Tensor::TableRows);
        let blocks = part(Tensor::BlockWeights);
        let biases = part(Tensor::BlockBiases);
        let times: Vec<f32> = arch
            .tensor_range(Tensor::TableTimes)
            .map_or(Vec::new(), |r| params[r].to_vec());
        let p = times.len();
        // The linear input layer: features, time rows (with the bias), conditioning columns.
        let mut input = vec![0.0; c * f];
        let mut table = vec![0.0; p * c];
        let mut columns = vec![0.0; k * c];
        for r in 0..c {
            for i in 0..f {
                input[r * f + i] = w_in[r * fin + i];
            }
            for pi in 0..p {
                table[pi * c + r] = b_in[r] + rows[pi * c + r];
            }
            for ki in 0..k {
                columns[ki * c + r] = w_in[r * fin + f + ki];
            }
        }
        let layer = |i: usize| {
            (
                blocks[i * c * c..(i + 1) * c * c].to_vec(),
                biases[i * c..(i + 1) * c].to_vec(),
            )
        };
        let fold = fold && l >= 1;
        if fold {
            let (w0, b0) = layer(0);
            let compose = |v: &[f64], stride: usize, count: usize, bias: Option<&[f64]>| {
                // out[n][r] = sum_j w0[r][j] v[n][j] (+ b0[r])
                let mut out = vec![0.0; count * c];
                for n in 0..count {
                    for r in 0..c {
                        let mut s: f64 = (0..c).map(|j| w0[r * c + j] * v[n * stride + j]).sum();
                        if let Some(b) = bias {
                            s += b[r];
                        }
                        out[n * c + r] = s;
                    }
                }
                out
            };
            // The input layer is stored [r][i]: transpose to columns, compose, transpose back.
            let mut cols = vec![0.0; f * c];
            for r in 0..c {
                for i in 0..f {
                    cols[i * c + r] = input[r * f + i];
                }
            }
            let composed = compose(&cols, c, f, None);
            for r in 0..c {
                for i in 0..f {
                    input[r * f + i] = composed[i * c + r];
                }
            }
            table = compose(&table, c, p, Some(&b0));
            columns = compose(&columns, c, k, None);
        }
        let hidden = (usize::from(fold)..l).map(layer).collect();
        Self {
            input,
            table,
            columns,
            hidden,
            output: (part(Tensor::OutWeight), part(Tensor::OutBias)),
            times,
        }
    }

    /// The real features of `x` (periodic `sin`, `cos`; limited `tanh y`, `y`), in `f64`.
    fn features(arch: &Arch, x: &[f32]) -> Vec<f64> {
        let d = x.len();
        let mut f = vec![0.0; 2 * d];
        for (j, &a) in x.iter().enumerate() {
            let a = a as f64;
            if arch.limits.is_limited(j) {
                f[j] = a.tanh();
                f[d + j] = a;
            } else {
                f[j] = a.sin();
                f[d + j] = a.cos();
            }
        }
        f
    }

    /// The activations of every layer (the input layer's, then each hidden layer's) and the
    /// velocity for one evaluation; the input layer goes through the `ReLU` when `relu0`.
    fn forward(&self, arch: &Arch, e: &Eval, relu0: bool) -> (Vec<Vec<f64>>, Vec<f64>) {
        let c = arch.channels as usize;
        let feat = Self::features(arch, &e.x);
        let f = feat.len();
        let p = self
            .times
            .iter()
            .position(|s| s.to_bits() == e.t.to_bits())
            .unwrap_or(0);
        let mut h: Vec<f64> = (0..c)
            .map(|r| {
                let mut s = self.table[p * c + r];
                for (i, &v) in feat.iter().enumerate() {
                    s += self.input[r * f + i] * v;
                }
                for (k, &code) in e.cond.iter().enumerate() {
                    if code != 0.0 {
                        s += self.columns[k * c + r] * code as f64;
                    }
                }
                if relu0 { s.max(0.0) } else { s }
            })
            .collect();
        let mut layers = vec![h.clone()];
        for (w, b) in &self.hidden {
            h = (0..c)
                .map(|r| {
                    let s: f64 = b[r] + (0..c).map(|j| w[r * c + j] * h[j]).sum::<f64>();
                    s.max(0.0)
                })
                .collect();
            layers.push(h.clone());
        }
        let (w, b) = &self.output;
        let d = b.len();
        let v = (0..d)
            .map(|o| b[o] + (0..c).map(|j| w[o * c + j] * h[j]).sum::<f64>())
            .collect();
        (layers, v)
    }
}

/// Symmetric per-row rounding of `rows x cols` weights onto `[-127, 127]`: the weights and
/// each row's scale (the largest magnitude over 127, at least `floor`).
fn quantize_rows(w: &[f64], cols: usize, floor: &[f64]) -> (Vec<i8>, Vec<f32>) {
    let mut q = Vec::with_capacity(w.len());
    let mut scales = Vec::new();
    for (r, row) in w.chunks_exact(cols).enumerate() {
        let max = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut s = (max / 127.0).max(floor.get(r).copied().unwrap_or(0.0));
        if s == 0.0 {
            s = 1.0 / 127.0; // an all-zero row: any scale rounds it to zeros
        }
        let s32 = s as f32;
        let s = s32 as f64;
        scales.push(s32);
        q.extend(
            row.iter()
                .map(|v| (v / s).round().clamp(-127.0, 127.0) as i8),
        );
    }
    (q, scales)
}

/// Rounds `v` onto the grid `step` as an `i32`.
fn round_i32(v: f64, step: f64) -> i32 {
    (v / step).round().clamp(
        -(quant::kernel::MAX_TABLE as f64),
        quant::kernel::MAX_TABLE as f64,
    ) as i32
}

/// Quantises the model `w` (an `f32` file) as `opts` asks: the parameters and what the
/// calibration measured of the result. A goal-conditioned model is calibrated on `goals`
/// (its conditioning inputs, see [`calibration_goals`]), any other on none.
///
/// # Errors
/// An input error for a model the quantised core cannot run, options out of range, or a
/// goal-conditioned model without goals.
pub fn quantize(
    w: &LoadedWeights,
    opts: &Options,
    goals: &[Vec<f32>],
) -> Result<(QuantParams, Report)> {
    check_options(w, opts)?;
    let arch = *w.arch();
    check_quantizable(&arch)?;
    let width = (arch.cond - arch.components) as usize;
    if goals.is_empty() != (width == 0) || goals.iter().any(|g| g.len() != width) {
        return Err(input(format!(
            "{}: a goal-conditioned model is calibrated on goals of its own encoding (--scene names the scene they come from); a model without goals on none",
            w.name
        )));
    }
    let params = w.field.params();
    let fold = opts.fold && arch.blocks >= 1;
    let net = RealNet::of(&arch, params, fold);
    let evals = calibration_evals(&*w.field, opts.calibration, opts.seed, goals)?;

    let q = QuantArch {
        arch,
        act_bits: opts.act_bits,
        folded: fold,
    };
    let peaks = Peaks::of(&net, &arch, &evals, fold);
    let act_scale = peaks.act_scales(&q, opts.headroom);
    let input_scale = peaks.input_scales(&q, opts.headroom);
    let input = InputLayer::round(&net, &arch, &input_scale);
    let hidden = HiddenLayers::round(&net, &act_scale, arch.channels as usize);
    let (output_weight, output_weight_scale) =
        quantize_rows(&net.output.0, arch.channels as usize, &[]);
    let part = |role| {
        arch.tensor_range(role)
            .map_or(Vec::new(), |r| params[r].to_vec())
    };
    let qp = QuantParams {
        quant: q,
        times: net.times.clone(),
        input_scale,
        input_weight: input.weight,
        input_weight_scale: input.weight_scale,
        input_table: input.table,
        input_components: input.components,
        hidden_weight: hidden.weight,
        hidden_weight_scale: hidden.weight_scale,
        hidden_bias: hidden.bias,
        act_scale: act_scale.clone(),
        output_weight,
        output_weight_scale,
        output_bias: net.output.1.iter().map(|&v| v as f32).collect(),
        component_weights: part(Tensor::ComponentWeights),
        component_means: part(Tensor::ComponentMeans),
        component_scales: part(Tensor::ComponentScales),
    };
    let bytes = quant::encode(&qp).map_err(|e| {
        anyhow::anyhow!(
            "{}: the quantised parameters are refused: {e} (try another --headroom)",
            w.name
        )
    })?;

    let (_, qm) = crate::model::decode(&bytes)?;
    let error = VelocityError::measure(&*qm, &*w.field, &evals)?;
    let report = Report {
        bytes: bytes.len(),
        f32_bytes: w.header.file_len,
        act_bits: opts.act_bits,
        folded: fold,
        macs_per_eval: q.macs_per_eval(),
        f32_macs_per_eval: arch.macs_per_eval(),
        calibration_evals: evals.len(),
        act_scales: act_scale,
        velocity_rms_error: error.rms_error,
        velocity_rms: error.rms,
        velocity_max_error: error.max_error,
    };
    Ok((qp, report))
}

/// Refuses an `f32` file that is quantised already and options out of range.
fn check_options(w: &LoadedWeights, opts: &Options) -> Result<()> {
    if w.header.version != format::VERSION {
        return Err(input(format!("{}: already quantised", w.name)));
    }
    if !matches!(opts.act_bits, 8 | 16) {
        return Err(input("--act-bits must be 8 or 16"));
    }
    if opts.calibration == 0 || !(opts.headroom.is_finite() && opts.headroom >= 1.0) {
        return Err(input(
            "--calibration must be at least 1 and --headroom at least 1",
        ));
    }
    Ok(())
}

/// The largest magnitudes the calibration evaluations reach.
struct Peaks {
    /// Of every activation tensor: the input layer's, then each hidden layer's.
    act: Vec<f64>,
    /// Of every joint's latent (the state the sampler evaluates at).
    latent: Vec<f64>,
}

impl Peaks {
    /// Runs every evaluation through `net` (the input layer through the `ReLU` when `fold`).
    fn of(net: &RealNet, arch: &Arch, evals: &[Eval], fold: bool) -> Self {
        let mut act = vec![0.0f64; net.hidden.len() + 1];
        let mut latent = vec![0.0f64; arch.joints as usize];
        for e in evals {
            let (layers, _) = net.forward(arch, e, fold);
            for (m, layer) in act.iter_mut().zip(&layers) {
                *m = layer.iter().fold(*m, |m, v| m.max(v.abs()));
            }
            for (m, &x) in latent.iter_mut().zip(&e.x) {
                *m = m.max((x as f64).abs());
            }
        }
        Self { act, latent }
    }

    /// Each activation tensor's scale: its peak times `headroom` over its grid's top (the
    /// signed grid for an unfolded input layer, else the `ReLU` one); 1 for a tensor that
    /// stays at zero.
    fn act_scales(&self, q: &QuantArch, headroom: f64) -> Vec<f32> {
        let relu_top = q.relu_range().1 as f64;
        let signed_top = q.signed_range().1 as f64;
        self.act
            .iter()
            .enumerate()
            .map(|(i, &m)| {
                let top = if i == 0 && !q.folded {
                    signed_top
                } else {
                    relu_top
                };
                let s = (m * headroom / top) as f32;
                if s > 0.0 { s } else { 1.0 }
            })
            .collect()
    }

    /// Each feature's scale: the fixed grid, or a limited joint's latent grid.
    fn input_scales(&self, q: &QuantArch, headroom: f64) -> Vec<f32> {
        let arch = &q.arch;
        let d = arch.joints as usize;
        let fmax = q.feature_max() as f64;
        let mut input_scale = vec![q.feature_step(); 2 * d];
        for j in 0..d {
            if arch.limits.is_limited(j) {
                let s = (self.latent[j] * headroom / fmax) as f32;
                input_scale[d + j] = if s > 0.0 { s } else { 1.0 };
            }
        }
        input_scale
    }
}

/// The rounded input layer: weights per quantised feature unit, and its time rows and
/// component columns on each channel's accumulator grid.
struct InputLayer {
    weight: Vec<i8>,
    weight_scale: Vec<f32>,
    table: Vec<i32>,
    components: Vec<i32>,
}

impl InputLayer {
    /// Rounds the input layer of `net` for features of `input_scale`; each channel's scale is
    /// large enough that its tables fit the accumulator grid.
    fn round(net: &RealNet, arch: &Arch, input_scale: &[f32]) -> Self {
        let (d, c) = (arch.joints as usize, arch.channels as usize);
        let f = 2 * d;
        let (p, k) = (net.times.len(), arch.cond as usize);
        let per_unit: Vec<f64> = net
            .input
            .iter()
            .enumerate()
            .map(|(i, &v)| v * input_scale[i % f] as f64)
            .collect();
        let floor: Vec<f64> = (0..c)
            .map(|r| {
                let t = (0..p).map(|pi| net.table[pi * c + r].abs());
                let u = (0..k).map(|ki| net.columns[ki * c + r].abs());
                t.chain(u).fold(0.0, f64::max) / (quant::kernel::MAX_TABLE as f64 / 2.0)
            })
            .collect();
        let (weight, weight_scale) = quantize_rows(&per_unit, f, &floor);
        let acc_step = |r: usize| weight_scale[r] as f64;
        let table = (0..p * c)
            .map(|i| round_i32(net.table[i], acc_step(i % c)))
            .collect();
        let components = (0..k * c)
            .map(|i| round_i32(net.columns[i], acc_step(i % c)))
            .collect();
        Self {
            weight,
            weight_scale,
            table,
            components,
        }
    }
}

/// The rounded hidden layers, one after another.
struct HiddenLayers {
    weight: Vec<i8>,
    weight_scale: Vec<f32>,
    bias: Vec<i32>,
}

impl HiddenLayers {
    /// Rounds each hidden layer of `net` (`c` channels); a layer's biases go on the grid of its
    /// weight scale times the scale of the activation it reads (`act_scale`).
    fn round(net: &RealNet, act_scale: &[f32], c: usize) -> Self {
        let mut weight = Vec::new();
        let mut weight_scale = Vec::new();
        let mut bias = Vec::new();
        for (l, (wl, bl)) in net.hidden.iter().enumerate() {
            let (wq, ws) = quantize_rows(wl, c, &[]);
            let s_in = act_scale[l] as f64;
            bias.extend((0..c).map(|r| round_i32(bl[r], ws[r] as f64 * s_in)));
            weight.extend(wq);
            weight_scale.extend(ws);
        }
        Self {
            weight,
            weight_scale,
            bias,
        }
    }
}

/// How far the integer velocity is from the `f32` one on the calibration evaluations.
struct VelocityError {
    /// RMS of `v_q - v_f32` per velocity component.
    rms_error: f64,
    /// RMS of the `f32` velocity.
    rms: f64,
    /// Largest `|v_q - v_f32|`.
    max_error: f64,
}

impl VelocityError {
    /// Evaluates the quantised model `qm` and the `f32` one `f` on every evaluation.
    fn measure(qm: &dyn HostModel, f: &dyn HostModel, evals: &[Eval]) -> Result<Self> {
        let (mut se, mut sv, mut max_err, mut n) = (0.0f64, 0.0f64, 0.0f64, 0usize);
        for e in evals {
            let vq = qm.velocity(&e.x, &e.cond, e.t)?;
            let vf = f.velocity(&e.x, &e.cond, e.t)?;
            for (a, b) in vq.iter().zip(&vf) {
                let err = (*a as f64 - *b as f64).abs();
                se += err * err;
                sv += (*b as f64) * (*b as f64);
                max_err = max_err.max(err);
                n += 1;
            }
        }
        let n = n.max(1) as f64;
        Ok(Self {
            rms_error: (se / n).sqrt(),
            rms: (sv / n).sqrt(),
            max_error: max_err,
        })
    }
}

/// Where `armflow train --int8` writes the quantised model of `out`: `.int8` before the
/// extension (`w.postcard` gives `w.int8.postcard`).
pub fn int8_path(out: &std::path::Path) -> std::path::PathBuf {
    let stem = out
        .file_stem()
        .map_or_else(Default::default, |s| s.to_os_string());
    let mut name = stem;
    name.push(".int8");
    if let Some(ext) = out.extension() {
        name.push(".");
        name.push(ext);
    }
    out.with_file_name(name)
}
