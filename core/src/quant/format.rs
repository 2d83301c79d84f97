//! The quantised weight file (format version 2): the version-1 header, a quantisation section and
//! integer tensors, each aligned to 4 bytes so a model can run from the file's bytes in place.
//!
//! The byte layout is specified in `core/FORMAT.md` ("Version 2"). [`validate`] checks a file
//! completely with no heap and returns its [`Layout`]: where each tensor starts. Encoding needs
//! the `alloc` feature.

use super::kernel::{MAX_TABLE, MAX_WIDTH};
use crate::arch::{Activation, Arch, Features, TimeConditioning};
use crate::error::DecodeError;
use crate::format::{self, Header};

/// What a [`QuantArch`]'s tensors hold, one `f32`, `i32` or `i8` each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Elem {
    /// IEEE 754 binary32, little-endian.
    F32,
    /// Two's complement, 4 bytes little-endian.
    I32,
    /// One signed byte.
    I8,
}

impl Elem {
    /// Bytes per value.
    pub const fn size(self) -> usize {
        match self {
            Self::F32 | Self::I32 => 4,
            Self::I8 => 1,
        }
    }
}

/// The tensors of a quantised file, in file order (see `core/FORMAT.md`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum QTensor {
    /// `time_table.t`, `P` `f32`: the time points, exact bits, as in version 1.
    TableTimes,
    /// `input.scale`, `F` `f32`: the grid step of each quantised feature.
    InputScale,
    /// `input.weight`, `C x F` `i8`: the input layer, per quantised feature.
    InputWeight,
    /// `input.weight_scale`, `C` `f32`: the real value of one accumulator unit of each channel.
    InputWeightScale,
    /// `input.table`, `P x C` `i32`: each time point's term (biases folded in), accumulator units.
    InputTable,
    /// `input.components`, `N x C` `i32`: the column of each conditioning input (`N` =
    /// [`Arch::cond`]: the component code's `K`, then a goal's encoding), accumulator units.
    InputComponents,
    /// `hidden.weight`, `H x C x C` `i8`: the hidden layers, layer 0 first.
    HiddenWeight,
    /// `hidden.weight_scale`, `H x C` `f32`: per output channel.
    HiddenWeightScale,
    /// `hidden.bias`, `H x C` `i32`: accumulator units.
    HiddenBias,
    /// `act.scale`, `H + 1` `f32`: the input layer's output, then each hidden layer's.
    ActScale,
    /// `output.weight`, `D x C` `i8`.
    OutWeight,
    /// `output.weight_scale`, `D` `f32`.
    OutWeightScale,
    /// `output.bias`, `D` `f32`: real units (a velocity).
    OutBias,
    /// `components.weight`, `K` `f32`, as in version 1.
    ComponentWeights,
    /// `components.mean`, `K x D` `f32`.
    ComponentMeans,
    /// `components.scale`, `K x D` `f32`.
    ComponentScales,
}

/// Number of tensors a quantised file holds (some may be empty).
pub const QTENSORS: usize = 16;

impl QTensor {
    /// Every tensor, in file order.
    pub const ALL: [Self; QTENSORS] = [
        Self::TableTimes,
        Self::InputScale,
        Self::InputWeight,
        Self::InputWeightScale,
        Self::InputTable,
        Self::InputComponents,
        Self::HiddenWeight,
        Self::HiddenWeightScale,
        Self::HiddenBias,
        Self::ActScale,
        Self::OutWeight,
        Self::OutWeightScale,
        Self::OutBias,
        Self::ComponentWeights,
        Self::ComponentMeans,
        Self::ComponentScales,
    ];

    /// Its name, as `armflow info` and decode errors print it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::TableTimes => "time_table.t",
            Self::InputScale => "input.scale",
            Self::InputWeight => "input.weight",
            Self::InputWeightScale => "input.weight_scale",
            Self::InputTable => "input.table",
            Self::InputComponents => "input.components",
            Self::HiddenWeight => "hidden.weight",
            Self::HiddenWeightScale => "hidden.weight_scale",
            Self::HiddenBias => "hidden.bias",
            Self::ActScale => "act.scale",
            Self::OutWeight => "output.weight",
            Self::OutWeightScale => "output.weight_scale",
            Self::OutBias => "output.bias",
            Self::ComponentWeights => "components.weight",
            Self::ComponentMeans => "components.mean",
            Self::ComponentScales => "components.scale",
        }
    }

    /// What it holds.
    pub const fn elem(self) -> Elem {
        match self {
            Self::InputWeight | Self::HiddenWeight | Self::OutWeight => Elem::I8,
            Self::InputTable | Self::InputComponents | Self::HiddenBias => Elem::I32,
            _ => Elem::F32,
        }
    }

    /// Its position in [`ALL`](Self::ALL).
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// The architecture of a quantised file: the `f32` architecture it was quantised from (the
/// header, as in version 1) and the quantisation section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuantArch {
    /// The header's architecture: the `f32` network the file was quantised from.
    pub arch: Arch,
    /// Activation width: 8 (symmetric `i8`: features in `[-127, 127]`, `ReLU` outputs in
    /// `[0, 127]`, the input layer's signed output in `[-128, 127]`) or 16 (`[-32767, 32767]`,
    /// `[0, 32767]`, `[-32768, 32767]`). Activations are stored as `i16` either way.
    pub act_bits: u8,
    /// Whether the first hidden block is folded into the input layer: then the input layer's
    /// output goes through the `ReLU` and `H = L - 1` hidden layers follow; otherwise it is
    /// linear and `H = L`.
    pub folded: bool,
}

/// The weight width every quantised file uses.
pub const WEIGHT_BITS: u8 = 8;

impl QuantArch {
    /// Hidden `C x C` layers the file holds, `H`.
    pub const fn hidden(&self) -> u32 {
        self.arch.blocks - self.folded as u32
    }

    /// Quantised features `F`: `2 D` (periodic).
    pub const fn features(&self) -> u32 {
        self.arch.features.width(self.arch.joints)
    }

    /// Time points `P` of the table.
    pub const fn points(&self) -> u32 {
        match self.arch.time {
            TimeConditioning::Table { points } => points,
            TimeConditioning::Embedding { .. } => 0,
        }
    }

    /// The largest magnitude of a quantised feature: `2^(b-1) - 1`.
    pub const fn feature_max(&self) -> i32 {
        (1 << (self.act_bits - 1)) - 1
    }

    /// The grid step of a periodic joint's features (and of a limited joint's `tanh`): one over
    /// [`feature_max`](Self::feature_max).
    pub fn feature_step(&self) -> f32 {
        1.0 / self.feature_max() as f32
    }

    /// The range `[lo, hi]` of a `ReLU` output.
    pub const fn relu_range(&self) -> (i32, i32) {
        if self.act_bits == 8 {
            (0, 127)
        } else {
            (0, 32767)
        }
    }

    /// The range of a signed activation (the input layer's output when it is not folded).
    pub const fn signed_range(&self) -> (i32, i32) {
        let h = 1 << (self.act_bits - 1);
        (-h, h - 1)
    }

    /// The tensors and their lengths, in file order.
    pub fn tensors(&self) -> [(QTensor, usize); QTENSORS] {
        let (d, f, c, h, p, k, n) = (
            self.arch.joints as usize,
            self.features() as usize,
            self.arch.channels as usize,
            self.hidden() as usize,
            self.points() as usize,
            self.arch.components as usize,
            self.arch.cond as usize,
        );
        QTensor::ALL.map(|t| {
            let len = match t {
                QTensor::TableTimes => p,
                QTensor::InputScale => f,
                QTensor::InputWeight => c * f,
                QTensor::InputWeightScale => c,
                QTensor::InputTable => p * c,
                QTensor::InputComponents => n * c,
                QTensor::HiddenWeight => h * c * c,
                QTensor::HiddenWeightScale | QTensor::HiddenBias => h * c,
                QTensor::ActScale => h + 1,
                QTensor::OutWeight => d * c,
                QTensor::OutWeightScale | QTensor::OutBias => d,
                QTensor::ComponentWeights => k,
                QTensor::ComponentMeans | QTensor::ComponentScales => k * d,
            };
            (t, len)
        })
    }

    /// Multiply-accumulates of one network evaluation: the input layer over the features, the
    /// hidden layers and the output layer (the time row and the component column are adds).
    pub fn macs_per_eval(&self) -> usize {
        let (d, f, c, h) = (
            self.arch.joints as usize,
            self.features() as usize,
            self.arch.channels as usize,
            self.hidden() as usize,
        );
        c * f + h * c * c + d * c
    }

    /// Checks what a quantised model supports beyond [`Arch::validate`]: periodic features,
    /// `ReLU`, no residual, a baked time table, widths up to [`MAX_WIDTH`], 8- or 16-bit
    /// activations, and a block to fold when folded.
    pub fn validate(&self) -> Result<(), DecodeError> {
        let a = &self.arch;
        a.validate()?;
        let check = |ok: bool, field, value: u32| {
            if ok {
                Ok(())
            } else {
                Err(DecodeError::Unsupported { field, value })
            }
        };
        check(
            self.act_bits == 16 || (cfg!(feature = "act8") && self.act_bits == 8),
            "activation width (bits; 8 needs the act8 feature)",
            self.act_bits as u32,
        )?;
        check(
            a.features == Features::Periodic,
            "feature kind (quantised models need periodic)",
            a.features.code() as u32,
        )?;
        check(
            a.activation == Activation::Relu,
            "activation (quantised models need relu)",
            a.activation.code() as u32,
        )?;
        check(!a.residual, "residual flag (quantised)", 1)?;
        check(
            matches!(a.time, TimeConditioning::Table { .. }),
            "time conditioning (quantised models need a baked table)",
            0,
        )?;
        check(
            a.channels as usize <= MAX_WIDTH,
            "channel count (quantised)",
            a.channels,
        )?;
        check(
            self.features() as usize <= MAX_WIDTH,
            "feature count (quantised)",
            self.features(),
        )?;
        check(
            !self.folded || a.blocks >= 1,
            "folded flag without a block",
            1,
        )
    }
}

/// Where each tensor of a checked quantised file starts, and what it holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// The file's header (`version` 2).
    pub header: Header,
    /// The architecture.
    pub quant: QuantArch,
    /// Byte offset of each tensor's first value, by [`QTensor::index`].
    pub offsets: [usize; QTENSORS],
    /// Values in each tensor, by [`QTensor::index`].
    pub lens: [usize; QTENSORS],
}

impl Layout {
    /// The bytes of tensor `t` within `bytes` (the file this layout came from).
    pub fn bytes<'a>(&self, bytes: &'a [u8], t: QTensor) -> &'a [u8] {
        let i = t.index();
        let start = self.offsets[i];
        bytes
            .get(start..start + self.lens[i] * t.elem().size())
            .unwrap_or(&[])
    }

    /// Value `index` of an `f32` tensor (0 past its end).
    pub fn f32_at(&self, bytes: &[u8], t: QTensor, index: usize) -> f32 {
        f32::from_bits(word(self.bytes(bytes, t), index))
    }

    /// Value `index` of an `i32` tensor (0 past its end).
    pub fn i32_at(&self, bytes: &[u8], t: QTensor, index: usize) -> i32 {
        word(self.bytes(bytes, t), index) as i32
    }
}

/// Word `index` (little-endian) of `b` as raw bits, 0 past its end: the kernel's
/// [`word`](super::kernel::word), the one reader of a file's 4-byte values.
#[inline(always)]
fn word(b: &[u8], index: usize) -> u32 {
    super::kernel::word(b, index) as u32
}

/// A cursor over a file's body for the quantisation section's few primitives.
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Cursor<'_> {
    fn malformed(&self, what: &'static str) -> DecodeError {
        DecodeError::Malformed {
            offset: self.at,
            what,
        }
    }

    fn byte(&mut self, what: &'static str) -> Result<u8, DecodeError> {
        let b = *self.bytes.get(self.at).ok_or(self.malformed(what))?;
        self.at += 1;
        Ok(b)
    }

    /// A `u32` varint in its shortest form (as the `f32` format's reader).
    fn varint32(&mut self, what: &'static str) -> Result<u32, DecodeError> {
        let rest = self.bytes.get(self.at..).unwrap_or(&[]);
        match postcard::take_from_bytes::<u32>(rest) {
            Ok((v, tail)) if rest.len() - tail.len() == crate::format::varint_len(v) => {
                self.at = self.bytes.len() - tail.len();
                Ok(v)
            }
            _ => Err(self.malformed(what)),
        }
    }
}

/// The quantisation section and tensor offsets of a version-2 file whose header `header` came
/// from [`format::read_quantized_header`] on the same `bytes`: reads and checks every byte, no values.
fn read_layout(bytes: &[u8], header: Header) -> Result<Layout, DecodeError> {
    let body = bytes.get(..header.file_len - 4).unwrap_or(&[]);
    let mut r = Cursor {
        bytes: body,
        at: header.tensors_at,
    };
    let act_bits = r.byte("activation width")?;
    let weight_bits = r.byte("weight width")?;
    if weight_bits != WEIGHT_BITS {
        return Err(DecodeError::Unsupported {
            field: "weight width (bits)",
            value: weight_bits as u32,
        });
    }
    let folded = match r.byte("folded flag")? {
        0 => false,
        1 => true,
        _ => return Err(r.malformed("folded flag")),
    };
    let quant = QuantArch {
        arch: header.arch,
        act_bits,
        folded,
    };
    quant.validate()?;
    let mut offsets = [0; QTENSORS];
    let mut lens = [0; QTENSORS];
    for (t, len) in quant.tensors() {
        if r.varint32("tensor length")? as usize != len {
            return Err(r.malformed("tensor length"));
        }
        while !r.at.is_multiple_of(4) {
            if r.byte("tensor padding")? != 0 {
                return Err(DecodeError::Malformed {
                    offset: r.at - 1,
                    what: "tensor padding",
                });
            }
        }
        let end = r.at + len * t.elem().size();
        if end > body.len() {
            return Err(r.malformed("tensor data"));
        }
        offsets[t.index()] = r.at;
        lens[t.index()] = len;
        r.at = end;
    }
    if r.at != body.len() {
        return Err(r.malformed("end of tensors"));
    }
    Ok(Layout {
        header,
        quant,
        offsets,
        lens,
    })
}

/// Reads and checks a whole quantised file with no heap: the header (magic, version 2, length,
/// CRC), the quantisation section, every tensor's length and padding, and every value: `f32`
/// tensors finite, scales positive (and a periodic feature's on its grid), requantisation
/// multipliers below one half (see [`multiplier`]), integer tables within
/// [`MAX_TABLE`], the component table a distribution.
///
/// A version-1 (`f32`) file is refused as [`DecodeError::UnsupportedVersion`].
///
/// # Example
/// ```
/// use armflow_core::{quant, DecodeError};
/// let f32_file = include_bytes!("../../../weights/two-link.postcard");
/// assert_eq!(quant::format::validate(f32_file).unwrap_err(),
///     DecodeError::UnsupportedVersion { found: 1, supported: 2 });
/// ```
pub fn validate(bytes: &[u8]) -> Result<Layout, DecodeError> {
    let layout = read_layout(bytes, format::read_quantized_header(bytes)?)?;
    check_values(bytes, &layout)?;
    Ok(layout)
}

/// The requantisation multiplier of a layer's output channel: `round(scale * 2^32)` for
/// `scale = (weight_scale * input_scale) / output_scale` in `f32`, left to right, or `None`
/// when `scale` is not in `[0, 1/2)`. The decoder derives every multiplier this way (and the
/// quantiser checks its scales with it), so they are the same on every target.
///
/// ```
/// use armflow_core::quant::format::multiplier;
/// assert_eq!(multiplier(0.25, 1.0, 1.0), Some(1 << 30));
/// assert_eq!(multiplier(1.0, 1.0, 2.0), None);
/// ```
pub fn multiplier(weight_scale: f32, input_scale: f32, output_scale: f32) -> Option<i32> {
    let m = weight_scale * input_scale / output_scale * 4_294_967_296.0;
    // Written so that NaN is refused too.
    if (0.0..2_147_483_648.0).contains(&m) {
        Some((libm::roundf(m) as i64).min(i32::MAX as i64) as i32)
    } else {
        None
    }
}

fn check_values(bytes: &[u8], l: &Layout) -> Result<(), DecodeError> {
    let q = &l.quant;
    for (t, len) in q.tensors() {
        let b = l.bytes(bytes, t);
        match t.elem() {
            Elem::F32 => {
                for index in 0..len {
                    if !f32::from_bits(word(b, index)).is_finite() {
                        return Err(DecodeError::NonFinite {
                            tensor: t.name(),
                            index,
                        });
                    }
                }
            }
            Elem::I32 => {
                for index in 0..len {
                    if (word(b, index) as i32).unsigned_abs() > MAX_TABLE as u32 {
                        return Err(DecodeError::OutOfRange {
                            tensor: t.name(),
                            index,
                        });
                    }
                }
            }
            Elem::I8 => {
                // -128 would let a dot product reach past the bound MAX_WIDTH is chosen for.
                if let Some(index) = b.iter().position(|&v| v == 0x80) {
                    return Err(DecodeError::OutOfRange {
                        tensor: t.name(),
                        index,
                    });
                }
            }
        }
    }
    let positive = |t: QTensor| -> Result<(), DecodeError> {
        for index in 0..l.lens[t.index()] {
            if l.f32_at(bytes, t, index) <= 0.0 {
                return Err(DecodeError::BadScale {
                    tensor: t.name(),
                    index,
                });
            }
        }
        Ok(())
    };
    for t in [
        QTensor::InputScale,
        QTensor::InputWeightScale,
        QTensor::HiddenWeightScale,
        QTensor::ActScale,
        QTensor::OutWeightScale,
    ] {
        positive(t)?;
    }
    // A periodic joint's sin and cos, and a limited joint's tanh, are on the fixed grid.
    let d = q.arch.joints as usize;
    let step = q.feature_step();
    for i in 0..q.features() as usize {
        let free = i < d || !q.arch.limits.is_limited(i - d);
        if free && l.f32_at(bytes, QTensor::InputScale, i).to_bits() != step.to_bits() {
            return Err(DecodeError::BadScale {
                tensor: QTensor::InputScale.name(),
                index: i,
            });
        }
    }
    let c = q.arch.channels as usize;
    let act = |i| l.f32_at(bytes, QTensor::ActScale, i);
    for r in 0..c {
        let s = l.f32_at(bytes, QTensor::InputWeightScale, r);
        if multiplier(s, 1.0, act(0)).is_none() {
            return Err(DecodeError::BadScale {
                tensor: QTensor::InputWeightScale.name(),
                index: r,
            });
        }
    }
    for index in 0..l.lens[QTensor::HiddenWeightScale.index()] {
        let s = l.f32_at(bytes, QTensor::HiddenWeightScale, index);
        let layer = index / c;
        if multiplier(s, act(layer), act(layer + 1)).is_none() {
            return Err(DecodeError::BadScale {
                tensor: QTensor::HiddenWeightScale.name(),
                index,
            });
        }
    }
    let k = q.arch.components as usize;
    if k > 0 {
        check_table(bytes, l, k, d)?;
    }
    Ok(())
}

/// The checks [`Components::new`](crate::mixture::Components::new) makes of a component table,
/// made on the file's bytes in place (no copy of the table on the stack, which a Cortex-M0's
/// 16 KiB of RAM would feel).
fn check_table(bytes: &[u8], l: &Layout, k: usize, d: usize) -> Result<(), DecodeError> {
    let at = |t| move |i| l.f32_at(bytes, t, i);
    crate::mixture::check_values(
        d,
        k,
        at(QTensor::ComponentWeights),
        at(QTensor::ComponentMeans),
        at(QTensor::ComponentScales),
    )?;
    Ok(())
}
