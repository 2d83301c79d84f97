//! The weight file: a postcard-encoded header and tensors behind a magic and a CRC-32.
//!
//! The byte layout is specified in `core/FORMAT.md`. Decoding needs no heap and reads the
//! weights one `f32` at a time into storage the caller owns, so a model of any size decodes with
//! a small, fixed stack frame; encoding needs the `alloc` feature.

use crate::arch::{Activation, Arch, Features, MAX_JOINTS, TimeConditioning};
use crate::error::DecodeError;
use crate::limits::Limits;
use crate::model::{ModelInner, Shape};
use crate::solver::Solver;

/// The four bytes every weight file starts with.
pub const MAGIC: [u8; 4] = *b"ARMF";
/// The format version this build reads and writes.
pub const VERSION: u16 = 1;
/// The format version of a quantised model's file: the same header, then a quantisation
/// section and integer tensors (see [`crate::quant::format`]). [`read_quantized_header`] reads
/// its header; [`read_header`], [`read_params`] and [`decode`] refuse it as they refuse any
/// version but 1.
pub const QUANTIZED_VERSION: u16 = 2;
/// Extension tags at or above this value may be skipped by a reader that does not know them;
/// unknown tags below it make the file unreadable.
pub const OPTIONAL_EXTENSION_TAGS: u32 = 128;
/// The extension that declares a component table: its payload is the component count `K`
/// (a `u32` varint, 1 to [`crate::arch::MAX_COMPONENTS`]); the table's three tensors follow
/// the network's eight. A reader that does not know it must refuse the file (tag below 128),
/// since sampling such a model from one standard Gaussian would be wrong.
pub const COMPONENTS_EXTENSION: u32 = 1;
/// The extension that declares joint limits: its payload is the mask of limited joints (a
/// `u32` varint, bit `j` for joint `j`), then `lo` and `hi` (`f32`) of each limited joint in
/// joint order. A reader that does not know it must refuse the file (tag below 128): it would
/// wrap limited joints instead of mapping them into their limits.
pub const LIMITS_EXTENSION: u32 = 2;
/// The extension that declares a goal-conditioned model's goal encoding: its payload is the
/// kind (`u8`: 0 pose, 1 position), the base point (three `f32`) and the reach (`f32`). A
/// reader that does not know it may skip it (tag 128): it then sees a model whose caller's
/// conditioning inputs it must be given, which is what the file is.
pub const GOAL_EXTENSION: u32 = 128;

/// What [`read_header`] finds at the front of a weight file, checked against its CRC.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Header {
    /// Format version.
    pub version: u16,
    /// The architecture the file declares.
    pub arch: Arch,
    /// Length of the whole file in bytes.
    pub file_len: usize,
    /// The CRC-32 stored (and verified) in the trailer.
    pub crc: u32,
    /// Optional extensions that were present and skipped.
    pub skipped_extensions: u32,
    /// Byte offset of the first tensor.
    pub tensors_at: usize,
}

/// A cursor over the file's bytes that turns postcard errors into [`DecodeError::Malformed`].
pub(crate) struct Reader<'a> {
    pub(crate) bytes: &'a [u8],
    pub(crate) at: usize,
}

/// The bytes of `v`'s shortest varint: seven bits a byte.
pub(crate) const fn varint_len(v: u32) -> usize {
    match v {
        0..=0x7f => 1,
        0x80..=0x3fff => 2,
        0x4000..=0x1f_ffff => 3,
        0x20_0000..=0x0fff_ffff => 4,
        _ => 5,
    }
}

/// One typed read per postcard primitive the format uses; the types are named here so the core
/// needs no direct serde dependency.
macro_rules! reads {
    ($($name:ident -> $t:ty),* $(,)?) => {
        $(
            pub(crate) fn $name(&mut self, what: &'static str) -> Result<$t, DecodeError> {
                let rest = self.bytes.get(self.at..).unwrap_or(&[]);
                match postcard::take_from_bytes::<$t>(rest) {
                    Ok((v, tail)) => {
                        self.at = self.bytes.len() - tail.len();
                        Ok(v)
                    }
                    Err(_) => Err(DecodeError::Malformed { offset: self.at, what }),
                }
            }
        )*
    };
}

impl Reader<'_> {
    reads! {
        byte -> u8,
        flag -> bool,
        float -> f32,
        quad -> [u8; 4],
    }

    /// A `u16` varint in its shortest form (see [`varint32`](Self::varint32)).
    fn varint16(&mut self, what: &'static str) -> Result<u16, DecodeError> {
        let at = self.at;
        let v = self.varint32(what)?;
        u16::try_from(v).map_err(|_| DecodeError::Malformed { offset: at, what })
    }

    /// A `u32` varint in its shortest form: postcard reads a varint padded with `0x80`
    /// bytes as the same number, which would give one file two encodings; the encoder writes
    /// the shortest, so the decoder refuses any other.
    pub(crate) fn varint32(&mut self, what: &'static str) -> Result<u32, DecodeError> {
        let at = self.at;
        let rest = self.bytes.get(at..).unwrap_or(&[]);
        match postcard::take_from_bytes::<u32>(rest) {
            Ok((v, tail)) if rest.len() - tail.len() == varint_len(v) => {
                self.at = self.bytes.len() - tail.len();
                Ok(v)
            }
            _ => Err(DecodeError::Malformed { offset: at, what }),
        }
    }

    pub(crate) fn code<T>(
        &mut self,
        field: &'static str,
        parse: impl Fn(u8) -> Option<T>,
    ) -> Result<T, DecodeError> {
        let c = self.byte(field)?;
        parse(c).ok_or(DecodeError::Unsupported {
            field,
            value: c as u32,
        })
    }

    /// Refuses a payload the reads have not consumed to its end, naming `what` is off.
    #[inline(always)]
    pub(crate) fn expect_end(&self, what: &'static str) -> Result<(), DecodeError> {
        if self.at != self.bytes.len() {
            return Err(DecodeError::Malformed {
                offset: self.at,
                what,
            });
        }
        Ok(())
    }
}

/// Reads and checks everything in front of the tensors: magic, version, length, CRC, header.
///
/// The CRC is verified over the whole file before any header field is trusted, so a corrupt
/// byte anywhere is reported as [`DecodeError::ChecksumMismatch`].
///
/// # Example
/// ```
/// use armflow_core::{format, DecodeError};
/// assert!(matches!(format::read_header(b"ARMF"), Err(DecodeError::Truncated { .. })));
/// assert!(matches!(format::read_header(b"\x7fELF...."), Err(DecodeError::BadMagic { .. })));
/// ```
pub fn read_header(bytes: &[u8]) -> Result<Header, DecodeError> {
    read_header_of(bytes, VERSION)
}

/// [`read_header`] for a quantised file (format version 2): the same checks and header fields.
/// A file of any other version is refused as [`DecodeError::UnsupportedVersion`].
pub fn read_quantized_header(bytes: &[u8]) -> Result<Header, DecodeError> {
    read_header_of(bytes, QUANTIZED_VERSION)
}

/// [`read_header`] for files of format version `expected`.
///
/// Its pieces below are `#[inline(always)]`: each has this one caller, and written out in one
/// function they keep the firmware image's flash size as it was.
fn read_header_of(bytes: &[u8], expected: u16) -> Result<Header, DecodeError> {
    let envelope = check_envelope(bytes, expected)?;
    let mut r = Reader {
        bytes: envelope.body,
        at: envelope.header_at,
    };
    let mut arch = read_arch(&mut r)?;
    let skipped_extensions = read_extensions(&mut r, &mut arch)?;
    arch.validate()?;
    Ok(Header {
        version: envelope.version,
        arch,
        file_len: envelope.file_len,
        crc: envelope.crc,
        skipped_extensions,
        tensors_at: r.at,
    })
}

/// What [`check_envelope`] finds around the header: the preamble's fields and the CRC-checked
/// body (the file without its four-byte trailer).
pub(crate) struct Envelope<'a> {
    pub(crate) version: u16,
    pub(crate) file_len: usize,
    pub(crate) crc: u32,
    pub(crate) body: &'a [u8],
    /// Byte offset of the header's first field, just past the preamble.
    pub(crate) header_at: usize,
}

/// Checks the magic, version and length in front of the header and the CRC over the whole
/// file, so that no header field is trusted before the checksum is.
#[inline(always)]
pub(crate) fn check_envelope(bytes: &[u8], expected: u16) -> Result<Envelope<'_>, DecodeError> {
    const PREAMBLE: usize = 4 + 1 + 4; // magic, one-byte version varint, length
    check_magic(bytes)?;
    let truncated = DecodeError::Truncated {
        expected: PREAMBLE + 4,
        found: bytes.len(),
    };
    if bytes.len() < PREAMBLE {
        return Err(truncated);
    }
    let mut r = Reader { bytes, at: 4 };
    let version = r.varint16("version")?;
    if version != expected {
        return Err(DecodeError::UnsupportedVersion {
            found: version,
            supported: expected,
        });
    }
    let file_len = u32::from_le_bytes(r.quad("file length").map_err(|_| truncated)?) as usize;
    check_file_len(bytes.len(), file_len, r.at)?;
    let (body, trailer) = bytes.split_at(file_len - 4);
    let stored = u32::from_le_bytes([trailer[0], trailer[1], trailer[2], trailer[3]]);
    let computed = crate::crc::crc32(body);
    if stored != computed {
        return Err(DecodeError::ChecksumMismatch { stored, computed });
    }
    Ok(Envelope {
        version,
        file_len,
        crc: stored,
        body,
        header_at: r.at,
    })
}

/// Refuses bytes that do not start with [`MAGIC`] (as far as there are bytes).
#[inline(always)]
fn check_magic(bytes: &[u8]) -> Result<(), DecodeError> {
    let mut found = [0u8; 4];
    let n = bytes.len().min(4);
    found[..n].copy_from_slice(&bytes[..n]);
    if found[..n] != MAGIC[..n] {
        return Err(DecodeError::BadMagic { found });
    }
    Ok(())
}

/// Checks the declared `file_len` against the `actual` byte count and against the preamble
/// that ends at `header_at` (the file must at least hold its four-byte trailer after it).
#[inline(always)]
fn check_file_len(actual: usize, file_len: usize, header_at: usize) -> Result<(), DecodeError> {
    if actual < file_len {
        return Err(DecodeError::Truncated {
            expected: file_len,
            found: actual,
        });
    }
    if actual > file_len {
        return Err(DecodeError::TrailingBytes {
            expected: file_len,
            found: actual,
        });
    }
    if file_len < header_at + 4 {
        return Err(DecodeError::Malformed {
            offset: header_at - 4,
            what: "file length",
        });
    }
    Ok(())
}

/// The header's fixed fields, in file order; the extensions may add components and limits.
#[inline(always)]
fn read_arch(r: &mut Reader<'_>) -> Result<Arch, DecodeError> {
    let joints = r.varint32("joint count")?;
    let cond = r.varint32("conditioning width")?;
    let features = r.code("feature kind", Features::from_code)?;
    let channels = r.varint32("channel count")?;
    let blocks = r.varint32("block count")?;
    let activation = r.code("activation", Activation::from_code)?;
    let residual = r.flag("residual flag")?;
    let time = read_time(r)?;
    let solver = r.code("solver", Solver::from_code)?;
    let steps = r.varint32("default step count")?;
    Ok(Arch {
        joints,
        cond,
        components: 0,
        features,
        channels,
        blocks,
        activation,
        residual,
        time,
        solver,
        steps,
        limits: Limits::NONE,
        goal: None,
    })
}

/// The time conditioning: a kind byte, then that kind's fields.
#[inline(always)]
fn read_time(r: &mut Reader<'_>) -> Result<TimeConditioning, DecodeError> {
    match r.byte("time conditioning")? {
        0 => Ok(TimeConditioning::Embedding {
            dim: r.varint32("time embedding width")?,
            scale: r.float("time scale")?,
        }),
        1 => Ok(TimeConditioning::Table {
            points: r.varint32("time table size")?,
        }),
        other => Err(DecodeError::Unsupported {
            field: "time conditioning",
            value: other as u32,
        }),
    }
}

/// Reads the extension list into `arch` and returns how many optional extensions it skipped.
/// A second components or limits extension counts as an unknown one of its tag.
#[inline(always)]
fn read_extensions(r: &mut Reader<'_>, arch: &mut Arch) -> Result<u32, DecodeError> {
    let body = r.bytes;
    let mut skipped = 0;
    let mut has_components = false;
    let mut has_limits = false;
    let mut has_goal = false;
    for _ in 0..r.varint32("extension count")? {
        let tag = r.varint32("extension tag")?;
        let len = r.varint32("extension length")? as usize;
        let Some(end) = r.at.checked_add(len).filter(|&end| end <= body.len()) else {
            return Err(DecodeError::Malformed {
                offset: r.at,
                what: "extension length",
            });
        };
        let payload = Reader {
            bytes: &body[..end],
            at: r.at,
        };
        if tag == COMPONENTS_EXTENSION && !has_components {
            arch.components = read_components_extension(payload)?;
            has_components = true;
        } else if tag == LIMITS_EXTENSION && !has_limits {
            arch.limits = read_limits_extension(payload)?;
            has_limits = true;
        } else if tag == GOAL_EXTENSION && !has_goal {
            arch.goal = Some(read_goal_extension(payload)?);
            has_goal = true;
        } else if tag < OPTIONAL_EXTENSION_TAGS {
            return Err(DecodeError::Unsupported {
                field: "extension tag",
                value: tag,
            });
        } else {
            skipped += 1;
        }
        r.at = end;
    }
    Ok(skipped)
}

/// The payload of a [`COMPONENTS_EXTENSION`], which must be exactly a non-zero count.
#[inline(always)]
fn read_components_extension(mut payload: Reader<'_>) -> Result<u32, DecodeError> {
    let k = payload.varint32("component count")?;
    payload.expect_end("component extension length")?;
    if k == 0 {
        return Err(DecodeError::BadComponents {
            what: "the table has no components",
            index: 0,
        });
    }
    Ok(k)
}

/// The payload of a [`GOAL_EXTENSION`]: the kind, the base point, the reach, nothing after.
#[inline(always)]
fn read_goal_extension(mut payload: Reader<'_>) -> Result<crate::reach::GoalEncoding, DecodeError> {
    use crate::reach::GoalKind;
    let kind = match payload.byte("goal kind")? {
        0 => GoalKind::Pose,
        1 => GoalKind::Position,
        other => {
            return Err(DecodeError::Unsupported {
                field: "goal kind",
                value: u32::from(other),
            });
        }
    };
    let base = [
        payload.float("goal base x")?,
        payload.float("goal base y")?,
        payload.float("goal base z")?,
    ];
    let reach = payload.float("goal reach")?;
    payload.expect_end("goal extension length")?;
    Ok(crate::reach::GoalEncoding { kind, base, reach })
}

/// The payload of a [`LIMITS_EXTENSION`], which must hold the limits and nothing after them.
#[inline(always)]
fn read_limits_extension(mut payload: Reader<'_>) -> Result<Limits, DecodeError> {
    let limits = read_limits(&mut payload)?;
    payload.expect_end("limits extension length")?;
    Ok(limits)
}

/// The payload of a [`LIMITS_EXTENSION`]: the mask, then each limited joint's bounds.
fn read_limits(r: &mut Reader<'_>) -> Result<Limits, DecodeError> {
    let mask = r.varint32("limited-joint mask")?;
    if mask == 0 || mask >= 1 << MAX_JOINTS {
        return Err(DecodeError::BadLimits {
            what: "the limited-joint mask is empty or names joints past the core's capacity",
            joint: 0,
        });
    }
    let mut ranges = [None; MAX_JOINTS as usize];
    for (joint, range) in ranges.iter_mut().enumerate() {
        if mask & (1 << joint) != 0 {
            *range = Some([r.float("lower limit")?, r.float("upper limit")?]);
        }
    }
    Ok(Limits::new(&ranges)?)
}

/// Decodes a weight file into `storage` and returns the model over it.
///
/// `storage` must hold exactly [`Arch::param_count`] values for the file's architecture; the
/// architecture must have `D` joints and fit the shape type `Z` (any architecture fits
/// [`Dyn`](crate::model::Dyn); a [`Fixed`](crate::model::Fixed) one only its own sizes, checked
/// before a weight is read). No heap is used and the stack frame does not depend on the model's
/// size, so a model of the published size (1.58 M parameters) decodes into a `Vec<f32>` on a
/// host as well as a small one into a `static` array on a device.
///
/// # Example
/// ```
/// use armflow_core::{format, Arch, Features, Activation, Model, Solver, TimeConditioning};
/// # #[cfg(feature = "alloc")] {
/// let arch = Arch {
///     joints: 2, cond: 0, components: 0, features: Features::Periodic, channels: 8, blocks: 1,
///     activation: Activation::Relu, residual: false,
///     time: TimeConditioning::Embedding { dim: 4, scale: 10_000.0 },
///     solver: Solver::Euler, steps: 4, limits: armflow_core::Limits::NONE, goal: None,
/// };
/// let bytes = format::encode(&arch, &[0.01f32; 170]).unwrap();
/// let mut storage = [0.0f32; 170];
/// let model: Model<_, 2, 4, 8, 4, 1> = format::decode(&bytes, &mut storage[..])?;
/// assert_eq!(model.arch(), &arch);
/// # }
/// # Ok::<(), armflow_core::DecodeError>(())
/// ```
pub fn decode<S, const D: usize, Z: Shape>(
    bytes: &[u8],
    mut storage: S,
) -> Result<ModelInner<S, D, Z>, DecodeError>
where
    S: AsRef<[f32]> + AsMut<[f32]>,
{
    let header = read_header(bytes)?;
    let arch = header.arch;
    ModelInner::<S, D, Z>::check_arch(&arch)?;
    read_params(bytes, &header, storage.as_mut())?;
    ModelInner::new(arch, storage)
}

/// Reads every tensor of a file whose header `header` came from [`read_header`] on the same
/// `bytes` into `dst`, in [`Arch::tensors`] order, with no heap and no model type: what
/// [`decode`] does before checking the values (host tools read tables and sizes with it).
///
/// `dst` must hold exactly [`Arch::param_count`] values.
///
/// # Example
/// ```
/// use armflow_core::{format, Arch, Tensor};
/// # #[cfg(feature = "alloc")] {
/// let arch = Arch { channels: 4, ..Arch::published() };
/// let bytes = format::encode(&arch, &vec![0.5; arch.param_count()]).unwrap();
/// let header = format::read_header(&bytes)?;
/// let mut params = vec![0.0; arch.param_count()];
/// format::read_params(&bytes, &header, &mut params)?;
/// let bias = arch.tensor_range(Tensor::InBias).unwrap();
/// assert_eq!(params[bias], [0.5; 4]);
/// # }
/// # Ok::<(), armflow_core::DecodeError>(())
/// ```
pub fn read_params(bytes: &[u8], header: &Header, dst: &mut [f32]) -> Result<(), DecodeError> {
    if header.version != VERSION {
        return Err(DecodeError::UnsupportedVersion {
            found: header.version,
            supported: VERSION,
        });
    }
    let arch = header.arch;
    arch.check_storage(dst.len())?;
    read_tensors(
        bytes,
        header.file_len,
        header.tensors_at,
        arch.tensors().map(|(_, len)| len),
        dst,
    )
}

/// Reads `seq<f32>` tensors of lengths `lens`, in order, into `dst`, from offset `tensors_at`
/// of a file of `file_len` bytes (its CRC trailer excluded), and requires the body to end
/// after the last: the tensor section of every `f32` file (a model's, a screen's). Each
/// declared length must be the one expected.
#[inline(always)]
pub(crate) fn read_tensors(
    bytes: &[u8],
    file_len: usize,
    tensors_at: usize,
    lens: impl IntoIterator<Item = usize>,
    dst: &mut [f32],
) -> Result<(), DecodeError> {
    let Some(body) = bytes.get(..file_len.saturating_sub(4)) else {
        return Err(DecodeError::Truncated {
            expected: file_len,
            found: bytes.len(),
        });
    };
    let r = &mut Reader {
        bytes: body,
        at: tensors_at,
    };
    let mut at = 0;
    for len in lens {
        if r.varint32("tensor length")? as usize != len {
            return Err(DecodeError::Malformed {
                offset: r.at,
                what: "tensor length",
            });
        }
        let Some(out) = dst.get_mut(at..at + len) else {
            return Err(DecodeError::StorageSize {
                expected: at + len,
                found: dst.len(),
            });
        };
        for v in out {
            *v = r.float("weight")?;
        }
        at += len;
    }
    r.expect_end("end of tensors")
}

/// Encodes an architecture and its parameters (in [`Arch::tensors`] order) as a weight file.
///
/// Refuses an architecture that does not validate, parameters of the wrong length, non-finite
/// weights and a bad component table: the [`ArchError`](crate::ArchError) whose [`DecodeError`]
/// decoding such a file would give.
#[cfg(feature = "alloc")]
pub fn encode(arch: &Arch, params: &[f32]) -> Result<alloc::vec::Vec<u8>, crate::error::ArchError> {
    use alloc::vec::Vec;
    arch.validate()?;
    arch.check_params(params)?;
    let expected = arch.param_count();
    let mut w = Writer(Vec::with_capacity(64 + 4 * expected));
    w.0.extend_from_slice(&MAGIC);
    w.varint16(VERSION);
    let len_at = w.0.len();
    w.0.extend_from_slice(&[0; 4]);
    w.varint32(arch.joints);
    w.varint32(arch.cond);
    w.byte(arch.features.code());
    w.varint32(arch.channels);
    w.varint32(arch.blocks);
    w.byte(arch.activation.code());
    w.flag(arch.residual);
    match arch.time {
        TimeConditioning::Embedding { dim, scale } => {
            w.byte(0);
            w.varint32(dim);
            w.float(scale);
        }
        TimeConditioning::Table { points } => {
            w.byte(1);
            w.varint32(points);
        }
    }
    w.byte(arch.solver.code());
    w.varint32(arch.steps);
    // A file without a table or limits has no extensions: version-1 files as before.
    let mut extensions = Vec::new();
    if arch.components > 0 {
        let mut payload = Writer(Vec::new());
        payload.varint32(arch.components);
        extensions.push((COMPONENTS_EXTENSION, payload.0));
    }
    if !arch.limits.is_none() {
        let mut payload = Writer(Vec::new());
        payload.varint32(u32::from(arch.limits.mask()));
        for joint in 0..arch.joints as usize {
            if let Some([lo, hi]) = arch.limits.get(joint) {
                payload.float(lo);
                payload.float(hi);
            }
        }
        extensions.push((LIMITS_EXTENSION, payload.0));
    }
    if let Some(g) = &arch.goal {
        let mut payload = Writer(Vec::new());
        payload.byte(match g.kind {
            crate::reach::GoalKind::Pose => 0,
            crate::reach::GoalKind::Position => 1,
        });
        for v in g.base {
            payload.float(v);
        }
        payload.float(g.reach);
        extensions.push((GOAL_EXTENSION, payload.0));
    }
    w.varint32(extensions.len() as u32);
    for (tag, payload) in extensions {
        w.varint32(tag);
        w.varint32(payload.len() as u32);
        w.0.extend_from_slice(&payload);
    }
    Ok(w.finish(len_at, arch.tensors().map(|(_, len)| len), params))
}

/// Appends postcard encodings to a buffer, one concrete type per method (no serde bound named).
#[cfg(feature = "alloc")]
pub(crate) struct Writer(pub(crate) alloc::vec::Vec<u8>);

#[cfg(feature = "alloc")]
macro_rules! writes {
    ($($name:ident($t:ty)),* $(,)?) => {
        $(
            pub(crate) fn $name(&mut self, v: $t) {
                // Writing into a growable buffer cannot fail for these types.
                if let Ok(b) = postcard::to_extend(&v, core::mem::take(&mut self.0)) {
                    self.0 = b;
                }
            }
        )*
    };
}

#[cfg(feature = "alloc")]
impl Writer {
    writes! {
        byte(u8),
        varint16(u16),
        varint32(u32),
        flag(bool),
        float(f32),
        floats(&[f32]),
    }

    /// The tensor section and the trailer of an `f32` file whose header is written: `params`
    /// cut into tensors of lengths `lens`, in order, then the file's length at `len_at` and the
    /// CRC-32 after everything. Returns the finished file.
    pub(crate) fn finish(
        mut self,
        len_at: usize,
        lens: impl IntoIterator<Item = usize>,
        params: &[f32],
    ) -> alloc::vec::Vec<u8> {
        let mut at = 0;
        for len in lens {
            self.floats(params.get(at..at + len).unwrap_or(&[]));
            at += len;
        }
        let file_len = (self.0.len() + 4) as u32;
        if let Some(slot) = self.0.get_mut(len_at..len_at + 4) {
            slot.copy_from_slice(&file_len.to_le_bytes());
        }
        let crc = crate::crc::crc32(&self.0);
        self.0.extend_from_slice(&crc.to_le_bytes());
        self.0
    }
}
