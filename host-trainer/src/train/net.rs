//! The candle network the trainer optimises: the core's architecture, one `Var` per Linear
//! weight and bias, and the one mapping between its layers and the core's tensor roles.

use super::inputs;
use anyhow::{Result, bail, ensure};
use armflow_core::rng::{Prng, uniform01};
use armflow_core::{Activation, Arch, Tensor as Role};
use candle_core::{Device, Tensor, Var};

/// `PyTorch`'s default initialisation of a Linear: uniform in `+-1/sqrt(fan_in)`.
fn init(rng: &mut Prng, len: usize, fan_in: usize) -> Vec<f32> {
    let b = 1.0 / (fan_in as f32).sqrt();
    (0..len).map(|_| (2.0 * uniform01(rng) - 1.0) * b).collect()
}

/// A Linear layer of the network, in the order its `Var`s are created and initialised.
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
}

/// Where a layer's weight sits in [`Net::vars`] (its bias is the next one), for `blocks` blocks.
const fn slot(layer: Layer, blocks: usize) -> usize {
    match layer {
        Layer::In => 0,
        Layer::Time => 2,
        Layer::Block(l) => 4 + 2 * l,
        Layer::Out => 4 + 2 * blocks,
    }
}

/// The candle network: the core's architecture, one `Var` per tensor, Linear weights `[out, in]`.
pub(crate) struct Net {
    pub(crate) vars: Vec<Var>,
    blocks: usize,
    activation: Activation,
    residual: bool,
}

impl Net {
    /// A freshly initialised network (`PyTorch`'s Linear initialisation, from `rng`).
    pub(crate) fn new(arch: &Arch, rng: &mut Prng, dev: &Device) -> Result<Self> {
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
        Ok(Self::shaped(arch, vars))
    }

    fn shaped(arch: &Arch, vars: Vec<Var>) -> Self {
        Self {
            vars,
            blocks: arch.blocks as usize,
            activation: arch.activation,
            residual: arch.residual,
        }
    }

    /// The velocities of a batch, with the layers' tensors `p` in [`Net::vars`] order.
    pub(crate) fn forward(&self, p: &[Tensor], feat: &Tensor, emb: &Tensor) -> Result<Tensor> {
        let lin = |x: &Tensor, layer: Layer| -> Result<Tensor> {
            let i = slot(layer, self.blocks);
            Ok(x.matmul(&p[i].t()?)?.broadcast_add(&p[i + 1])?)
        };
        let mut h = (lin(feat, Layer::In)? + lin(emb, Layer::Time)?)?;
        for l in 0..self.blocks {
            let z = lin(&h, Layer::Block(l))?;
            let a = match self.activation {
                Activation::Relu => z.relu()?,
                Activation::Silu | Activation::SiluFast => candle_nn::ops::silu(&z)?,
            };
            h = if self.residual { (h + a)? } else { a };
        }
        lin(&h, Layer::Out)
    }
}

/// The tensors of a network (`tensors` in [`Net::vars`] order) as the core's parameters, in
/// [`Arch::tensors`] order, with `table` (weights, centres, scales) for a component table.
pub(crate) fn export(
    arch: &Arch,
    tensors: &[Tensor],
    table: Option<[&[f32]; 3]>,
) -> Result<Vec<f32>> {
    let blocks = arch.blocks as usize;
    let flat = |layer: Layer, bias: usize| -> Result<Vec<f32>> {
        Ok(tensors[slot(layer, blocks) + bias]
            .flatten_all()?
            .to_vec1::<f32>()?)
    };
    let mut params = Vec::with_capacity(arch.param_count());
    for (role, _) in arch.tensors() {
        match role {
            Role::InWeight => params.extend(flat(Layer::In, 0)?),
            Role::InBias => params.extend(flat(Layer::In, 1)?),
            Role::TimeWeight => params.extend(flat(Layer::Time, 0)?),
            Role::TimeBias => params.extend(flat(Layer::Time, 1)?),
            // Candle holds one Var per Linear; the core stores all block weights, then all biases.
            Role::BlockWeights => {
                for l in 0..blocks {
                    params.extend(flat(Layer::Block(l), 0)?);
                }
            }
            Role::BlockBiases => {
                for l in 0..blocks {
                    params.extend(flat(Layer::Block(l), 1)?);
                }
            }
            Role::OutWeight => params.extend(flat(Layer::Out, 0)?),
            Role::OutBias => params.extend(flat(Layer::Out, 1)?),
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
    let blocks = arch.blocks as usize;
    let part = |role: Role| arch.tensor_range(role).map_or(&[][..], |r| &params[r]);
    let tensor = |v: &[f32], shape: &[usize]| Tensor::from_slice(v, shape, &dev);
    let mut tensors = vec![
        tensor(part(Role::InWeight), &[c, f])?,
        tensor(part(Role::InBias), &[c])?,
        tensor(part(Role::TimeWeight), &[c, e])?,
        tensor(part(Role::TimeBias), &[c])?,
    ];
    let (ws, bs) = (part(Role::BlockWeights), part(Role::BlockBiases));
    for l in 0..blocks {
        tensors.push(tensor(&ws[l * c * c..(l + 1) * c * c], &[c, c])?);
        tensors.push(tensor(&bs[l * c..(l + 1) * c], &[c])?);
    }
    tensors.push(tensor(part(Role::OutWeight), &[d, c])?);
    tensors.push(tensor(part(Role::OutBias), &[d])?);
    let net = Net::shaped(arch, Vec::new());
    let n = t.len();
    let (feat, emb) = inputs(arch, x, cond, t)?;
    let feat = Tensor::from_vec(feat, (n, f), &dev)?;
    let emb = Tensor::from_vec(emb, (n, e), &dev)?;
    Ok(net
        .forward(&tensors, &feat, &emb)?
        .flatten_all()?
        .to_vec1()?)
}
