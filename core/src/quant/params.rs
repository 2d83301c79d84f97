//! The parameters of a quantised model in memory (feature `alloc`): what the trainer's
//! quantiser builds, [`encode`] writes as a version-2 file and [`QuantParams::read`] reads back.
//!
//! # Example
//! ```
//! use armflow_core::quant::{self, QuantParams};
//! let bytes = include_bytes!("../../../weights/two-link.int8.postcard");
//! let params = QuantParams::read(bytes)?;
//! assert_eq!(quant::encode(&params)?, bytes.to_vec());
//! # Ok::<(), armflow_core::DecodeError>(())
//! ```

use super::format::{Elem, QTensor, QuantArch, WEIGHT_BITS, validate};
use crate::error::DecodeError;
use crate::format;
use alloc::vec::Vec;

/// The parameters of a quantised model, owned, in the order and units `core/FORMAT.md` gives
/// (feature `alloc`): what the trainer's quantiser builds and [`encode`] writes.
#[derive(Clone, Debug, PartialEq)]
pub struct QuantParams {
    /// The architecture.
    pub quant: QuantArch,
    /// `time_table.t`.
    pub times: Vec<f32>,
    /// `input.scale`.
    pub input_scale: Vec<f32>,
    /// `input.weight`.
    pub input_weight: Vec<i8>,
    /// `input.weight_scale`.
    pub input_weight_scale: Vec<f32>,
    /// `input.table`.
    pub input_table: Vec<i32>,
    /// `input.components`.
    pub input_components: Vec<i32>,
    /// `hidden.weight`.
    pub hidden_weight: Vec<i8>,
    /// `hidden.weight_scale`.
    pub hidden_weight_scale: Vec<f32>,
    /// `hidden.bias`.
    pub hidden_bias: Vec<i32>,
    /// `act.scale`.
    pub act_scale: Vec<f32>,
    /// `output.weight`.
    pub output_weight: Vec<i8>,
    /// `output.weight_scale`.
    pub output_weight_scale: Vec<f32>,
    /// `output.bias`.
    pub output_bias: Vec<f32>,
    /// `components.weight`.
    pub component_weights: Vec<f32>,
    /// `components.mean`.
    pub component_means: Vec<f32>,
    /// `components.scale`.
    pub component_scales: Vec<f32>,
}

impl QuantParams {
    /// Reads every tensor of a checked file back (the inverse of [`encode`]).
    pub fn read(bytes: &[u8]) -> Result<Self, DecodeError> {
        let l = validate(bytes)?;
        let f = |t: QTensor| -> Vec<f32> {
            (0..l.lens[t.index()])
                .map(|i| l.f32_at(bytes, t, i))
                .collect()
        };
        let i = |t: QTensor| -> Vec<i32> {
            (0..l.lens[t.index()])
                .map(|k| l.i32_at(bytes, t, k))
                .collect()
        };
        let b = |t: QTensor| -> Vec<i8> { l.bytes(bytes, t).iter().map(|&v| v as i8).collect() };
        Ok(Self {
            quant: l.quant,
            times: f(QTensor::TableTimes),
            input_scale: f(QTensor::InputScale),
            input_weight: b(QTensor::InputWeight),
            input_weight_scale: f(QTensor::InputWeightScale),
            input_table: i(QTensor::InputTable),
            input_components: i(QTensor::InputComponents),
            hidden_weight: b(QTensor::HiddenWeight),
            hidden_weight_scale: f(QTensor::HiddenWeightScale),
            hidden_bias: i(QTensor::HiddenBias),
            act_scale: f(QTensor::ActScale),
            output_weight: b(QTensor::OutWeight),
            output_weight_scale: f(QTensor::OutWeightScale),
            output_bias: f(QTensor::OutBias),
            component_weights: f(QTensor::ComponentWeights),
            component_means: f(QTensor::ComponentMeans),
            component_scales: f(QTensor::ComponentScales),
        })
    }
}

/// Encodes quantised parameters as a version-2 weight file and checks it with [`validate`]:
/// the error decoding it would give when it is not a model this core runs.
///
/// The header is byte for byte the one [`format::encode`] writes for `params.quant.arch`, with
/// version 2.
pub fn encode(params: &QuantParams) -> Result<Vec<u8>, DecodeError> {
    let q = &params.quant;
    q.validate()?;
    let arch = &q.arch;
    // The version-1 header of this arch, from the version-1 encoder itself: its tensors are
    // zeros but for the component table, which the encoder checks.
    let mut f32_params = alloc::vec![0.0f32; arch.param_count()];
    for (role, values) in [
        (crate::Tensor::ComponentWeights, &params.component_weights),
        (crate::Tensor::ComponentMeans, &params.component_means),
        (crate::Tensor::ComponentScales, &params.component_scales),
    ] {
        if let Some(range) = arch.tensor_range(role) {
            if values.len() != range.len() {
                return Err(DecodeError::Malformed {
                    offset: 0,
                    what: "component table length",
                });
            }
            f32_params[range].copy_from_slice(values);
        }
    }
    let plain = format::encode(arch, &f32_params)?;
    let header = format::read_header(&plain)?;
    let mut out: Vec<u8> = plain[..header.tensors_at].to_vec();
    // The version varint is the fifth byte (one byte for versions below 128).
    out[4] = format::QUANTIZED_VERSION as u8;
    out.extend_from_slice(&[q.act_bits, WEIGHT_BITS, q.folded as u8]);
    let words = |v: &[u32], out: &mut Vec<u8>| {
        for w in v {
            out.extend_from_slice(&w.to_le_bytes());
        }
    };
    for (t, len) in q.tensors() {
        let raw: Vec<u32> = match t {
            QTensor::TableTimes => bits(&params.times),
            QTensor::InputScale => bits(&params.input_scale),
            QTensor::InputWeightScale => bits(&params.input_weight_scale),
            QTensor::InputTable => ints(&params.input_table),
            QTensor::InputComponents => ints(&params.input_components),
            QTensor::HiddenWeightScale => bits(&params.hidden_weight_scale),
            QTensor::HiddenBias => ints(&params.hidden_bias),
            QTensor::ActScale => bits(&params.act_scale),
            QTensor::OutWeightScale => bits(&params.output_weight_scale),
            QTensor::OutBias => bits(&params.output_bias),
            QTensor::ComponentWeights => bits(&params.component_weights),
            QTensor::ComponentMeans => bits(&params.component_means),
            QTensor::ComponentScales => bits(&params.component_scales),
            QTensor::InputWeight | QTensor::HiddenWeight | QTensor::OutWeight => Vec::new(),
        };
        let bytes8: &[i8] = match t {
            QTensor::InputWeight => &params.input_weight,
            QTensor::HiddenWeight => &params.hidden_weight,
            QTensor::OutWeight => &params.output_weight,
            _ => &[],
        };
        let found = if t.elem() == Elem::I8 {
            bytes8.len()
        } else {
            raw.len()
        };
        if found != len {
            return Err(DecodeError::ShapeMismatch {
                field: t.name(),
                expected: len as u32,
                found: found as u32,
            });
        }
        out = postcard::to_extend(&(len as u32), out).map_err(|_| DecodeError::Malformed {
            offset: 0,
            what: "tensor length",
        })?;
        while !out.len().is_multiple_of(4) {
            out.push(0);
        }
        words(&raw, &mut out);
        out.extend(bytes8.iter().map(|&v| v as u8));
    }
    let file_len = (out.len() + 4) as u32;
    out[5..9].copy_from_slice(&file_len.to_le_bytes());
    let crc = crate::crc::crc32(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    validate(&out)?;
    Ok(out)
}

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn ints(v: &[i32]) -> Vec<u32> {
    v.iter().map(|&x| x as u32).collect()
}
