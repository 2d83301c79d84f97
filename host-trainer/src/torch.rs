//! Converting the seed's `PyTorch` model, saved with
//! `safetensors.torch.save_file(model.state_dict(), F)`, into the core's weight format.
//!
//! Expected keys (torch `Linear` weights are `[out, in]` row-major, the core's layout):
//! `in_proj.weight [C, D]`, `in_proj.bias [C]`, `t_proj.weight [C, dim_t]`, `t_proj.bias [C]`,
//! `blocks.<i>.<name>.weight [C, C]` and `.bias [C]` (exactly one linear map per block, any
//! `<name>`), `out_proj.weight [D, C]`, `out_proj.bias [D]`; `f32`, `f16`, `bf16` or `f64`.

use crate::error::input;
use anyhow::Result;
use armflow_core::Tensor;
use armflow_core::{Activation, Arch, Features, Solver, TimeConditioning, format};
use safetensors::{Dtype, SafeTensors};
use std::collections::BTreeMap;

/// The seed's time scale (`max_positions`).
pub const SEED_TIME_SCALE: f32 = 10_000.0;
/// The seed's step count.
pub const SEED_STEPS: u32 = 100;

fn shape_str(s: &[usize]) -> String {
    let v: Vec<String> = s.iter().map(usize::to_string).collect();
    format!("[{}]", v.join(", "))
}

/// The IEEE 754 half-precision number with bits `h` as `f32` (exact: every half is an `f32`),
/// as `F16` tensors are read.
pub fn f16_to_f32(h: u16) -> f32 {
    let negative = h & 0x8000 != 0;
    let exp = u32::from((h >> 10) & 0x1f);
    let man = u32::from(h & 0x3ff);
    let v = if exp == 0 {
        man as f32 * (1.0 / 16_777_216.0)
    } else if exp == 31 {
        f32::from_bits(0x7f80_0000 | (man << 13))
    } else {
        f32::from_bits(((exp + 112) << 23) | (man << 13))
    };
    if negative { -v } else { v }
}

/// The tensors of one file, read as `f32` with their shapes.
struct Tensors<'a> {
    st: SafeTensors<'a>,
    name: &'a str,
}

impl Tensors<'_> {
    fn get(&self, key: &str, expected: &[usize], what: &str) -> Result<Vec<f32>> {
        let view = self
            .st
            .tensor(key)
            .map_err(|_| input(format!("{}: missing tensor `{key}` ({what})", self.name)))?;
        if view.shape() != expected {
            return Err(input(format!(
                "{}: tensor `{key}` has shape {}, expected {} ({what})",
                self.name,
                shape_str(view.shape()),
                shape_str(expected)
            )));
        }
        let data = view.data();
        let out = match view.dtype() {
            Dtype::F32 => data
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect(),
            Dtype::F64 => data
                .chunks_exact(8)
                .map(|b| f64::from_le_bytes(core::array::from_fn(|i| b[i])) as f32)
                .collect(),
            Dtype::F16 => data
                .chunks_exact(2)
                .map(|b| f16_to_f32(u16::from_le_bytes([b[0], b[1]])))
                .collect(),
            Dtype::BF16 => data
                .chunks_exact(2)
                .map(|b| f32::from_bits(u32::from(u16::from_le_bytes([b[0], b[1]])) << 16))
                .collect(),
            other => {
                return Err(input(format!(
                    "{}: tensor `{key}` has dtype {other:?}; expected F32, F16, BF16 or F64",
                    self.name
                )));
            }
        };
        Ok(out)
    }

    fn shape(&self, key: &str, rank: usize, what: &str) -> Result<Vec<usize>> {
        let view = self
            .st
            .tensor(key)
            .map_err(|_| input(format!("{}: missing tensor `{key}` ({what})", self.name)))?;
        if view.shape().len() != rank {
            return Err(input(format!(
                "{}: tensor `{key}` has shape {}, expected a rank-{rank} tensor ({what})",
                self.name,
                shape_str(view.shape())
            )));
        }
        Ok(view.shape().to_vec())
    }
}

/// Converts a safetensors file of the seed's network into an architecture and parameters in
/// the core's tensor order; `name` (the file) starts every error, which names the key.
pub fn import(bytes: &[u8], name: &str) -> Result<(Arch, Vec<f32>)> {
    let st = SafeTensors::deserialize(bytes)
        .map_err(|e| input(format!("{name}: not a safetensors file: {e}")))?;
    let t = Tensors { st, name };
    let sizes = t.sizes()?;
    let block_keys = t.block_keys()?;
    let arch = seed_arch(&sizes, block_keys.len());
    arch.validate()
        .map_err(|e| input(format!("{name}: not a model the core can hold: {e}")))?;
    let params = t.params(&arch, &sizes, &block_keys)?;
    Ok((arch, params))
}

/// The seed network's sizes, read from its input and time layers.
struct Sizes {
    /// Channels.
    c: usize,
    /// Joints.
    d: usize,
    /// Width of the time embedding.
    dim_t: usize,
}

/// A block's tensors by block index: `(layer name, "weight" or "bias")` per tensor.
type BlockEntries = BTreeMap<usize, Vec<(String, String)>>;

/// The keys outside `blocks.<i>.*`.
const KNOWN_KEYS: [&str; 6] = [
    "in_proj.weight",
    "in_proj.bias",
    "t_proj.weight",
    "t_proj.bias",
    "out_proj.weight",
    "out_proj.bias",
];

impl Tensors<'_> {
    /// Channels and joints from `in_proj.weight`, the embedding width from `t_proj.weight`.
    fn sizes(&self) -> Result<Sizes> {
        let name = self.name;
        let s = self.shape("in_proj.weight", 2, "[channels, joints]")?;
        let (c, d) = (s[0], s[1]);
        if !(2..=8).contains(&d) {
            return Err(input(format!(
                "{name}: tensor `in_proj.weight` has shape {}: the joint count {d} must be 2 to 8",
                shape_str(&s)
            )));
        }
        let dim_t = self.shape("t_proj.weight", 2, "[channels, dim_t]")?[1];
        Ok(Sizes { c, d, dim_t })
    }

    /// Groups `blocks.<i>.<name>.<weight|bias>` by block index; refuses any other key that is
    /// not one of [`KNOWN_KEYS`].
    fn group_blocks(&self) -> Result<BlockEntries> {
        let name = self.name;
        let mut blocks = BlockEntries::new();
        for key in self.st.names() {
            if KNOWN_KEYS.contains(&key) {
                continue;
            }
            let parsed = key.strip_prefix("blocks.").and_then(|rest| {
                let (i, rest) = rest.split_once('.')?;
                let i: usize = i.parse().ok()?;
                let (layer, kind) = rest.rsplit_once('.')?;
                matches!(kind, "weight" | "bias").then(|| (i, layer.to_string(), kind.to_string()))
            });
            match parsed {
                Some((i, layer, kind)) => blocks.entry(i).or_default().push((layer, kind)),
                None => {
                    return Err(input(format!(
                        "{name}: unexpected tensor `{key}`; expected in_proj, t_proj, blocks.<i>.<name>.weight|bias and out_proj"
                    )));
                }
            }
        }
        Ok(blocks)
    }

    /// `blocks.<i>.<name>` of each block in order: the blocks must be numbered from 0 with no
    /// gap, and each must hold exactly one linear map.
    fn block_keys(&self) -> Result<Vec<String>> {
        let name = self.name;
        let blocks = self.group_blocks()?;
        let mut block_keys = Vec::with_capacity(blocks.len());
        for (expect, (i, entries)) in blocks.iter().enumerate() {
            if *i != expect {
                return Err(input(format!(
                    "{name}: missing tensors `blocks.{expect}.*` (found blocks up to {})",
                    blocks.keys().last().copied().unwrap_or(0)
                )));
            }
            let mut layers: Vec<&String> = entries.iter().map(|e| &e.0).collect();
            layers.sort();
            layers.dedup();
            let complete = entries.len() == 2 && layers.len() == 1;
            if !complete {
                let keys: Vec<String> = entries
                    .iter()
                    .map(|(n, k)| format!("`blocks.{i}.{n}.{k}`"))
                    .collect();
                return Err(input(format!(
                    "{name}: block {i} must hold exactly one linear map (one weight and one bias), found {}",
                    keys.join(", ")
                )));
            }
            block_keys.push(format!("blocks.{i}.{}", layers[0]));
        }
        Ok(block_keys)
    }

    /// The parameters of `arch` in the core's tensor order, each tensor read (and its shape
    /// checked) from its key; `block_keys` names each block's linear map.
    fn params(&self, arch: &Arch, sizes: &Sizes, block_keys: &[String]) -> Result<Vec<f32>> {
        let Sizes { c, d, dim_t } = *sizes;
        let mut params = Vec::with_capacity(arch.param_count());
        for (role, _) in arch.tensors() {
            match role {
                Tensor::InWeight => {
                    params.extend(self.get("in_proj.weight", &[c, d], "[channels, joints]")?);
                }
                Tensor::InBias => params.extend(self.get("in_proj.bias", &[c], "[channels]")?),
                Tensor::TimeWeight => {
                    params.extend(self.get("t_proj.weight", &[c, dim_t], "[channels, dim_t]")?);
                }
                Tensor::TimeBias => params.extend(self.get("t_proj.bias", &[c], "[channels]")?),
                Tensor::BlockWeights => {
                    for k in block_keys {
                        params.extend(self.get(
                            &format!("{k}.weight"),
                            &[c, c],
                            "[channels, channels]",
                        )?);
                    }
                }
                Tensor::BlockBiases => {
                    for k in block_keys {
                        params.extend(self.get(&format!("{k}.bias"), &[c], "[channels]")?);
                    }
                }
                Tensor::OutWeight => {
                    params.extend(self.get("out_proj.weight", &[d, c], "[joints, channels]")?);
                }
                Tensor::OutBias => params.extend(self.get("out_proj.bias", &[d], "[joints]")?),
                // The seed's network embeds time and has no component table.
                Tensor::TableTimes
                | Tensor::TableRows
                | Tensor::ComponentWeights
                | Tensor::ComponentMeans
                | Tensor::ComponentScales => {
                    anyhow::bail!(
                        "internal: the seed's architecture has no {} tensor",
                        role.name()
                    )
                }
            }
        }
        Ok(params)
    }
}

/// The seed's architecture at `sizes` with `blocks` hidden blocks: raw features, `ReLU`, no
/// residual, a sinusoidal time embedding, linspace Euler.
fn seed_arch(sizes: &Sizes, blocks: usize) -> Arch {
    Arch {
        joints: sizes.d as u32,
        cond: 0,
        components: 0,
        features: Features::Raw,
        channels: sizes.c as u32,
        blocks: blocks as u32,
        activation: Activation::Relu,
        residual: false,
        time: TimeConditioning::Embedding {
            dim: sizes.dim_t as u32,
            scale: SEED_TIME_SCALE,
        },
        solver: Solver::LinspaceEuler,
        steps: SEED_STEPS,
        limits: armflow_core::Limits::NONE,
        goal: None,
    }
}

/// [`import`], then the core's encoder: the bytes of the weight file.
pub fn import_to_weights(bytes: &[u8], name: &str) -> Result<(Arch, Vec<u8>)> {
    let (arch, params) = import(bytes, name)?;
    let out = format::encode(&arch, &params).map_err(|e| input(format!("{name}: {e}")))?;
    Ok((arch, out))
}
