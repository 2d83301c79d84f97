//! The screen file (weight format version 3): the weight file's envelope (magic, version,
//! length, CRC-32) around a screen's header and tensors. `core/FORMAT.md` gives the layout.
//!
//! # Example
//! ```
//! use armflow_core::screen::{format, Screen, ScreenArch, ScreenFeatures};
//! use armflow_core::Activation;
//! # #[cfg(feature = "alloc")] {
//! let arch = ScreenArch { joints: 3, channels: 8, blocks: 2, features: ScreenFeatures::Chain,
//!     activation: Activation::Relu, threshold: 0.5, candidates: 8 };
//! let bytes = format::encode(&arch, &vec![0.25; arch.param_count()]).unwrap();
//! let mut storage = vec![0.0f32; format::read_header(&bytes)?.arch.param_count()];
//! let screen: Screen<_, 3> = format::decode(&bytes, &mut storage[..])?;
//! assert_eq!(screen.arch(), &arch);
//! # }
//! # Ok::<(), armflow_core::DecodeError>(())
//! ```

use super::{Screen, ScreenArch, ScreenFeatures};
use crate::arch::Activation;
use crate::error::DecodeError;
use crate::format::{OPTIONAL_EXTENSION_TAGS, Reader, check_envelope, read_tensors};

/// The format version of a screen file.
pub const SCREEN_VERSION: u16 = 3;

/// What [`read_header`] finds in front of a screen's tensors, checked against the CRC.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenHeader {
    /// The architecture the file declares.
    pub arch: ScreenArch,
    /// Length of the whole file in bytes.
    pub file_len: usize,
    /// The CRC-32 stored (and verified) in the trailer.
    pub crc: u32,
    /// Optional extensions that were present and skipped.
    pub skipped_extensions: u32,
    /// Byte offset of the first tensor.
    pub tensors_at: usize,
}

/// Reads and checks the envelope (the CRC first) and the screen's header.
///
/// A weight file of another version is [`DecodeError::UnsupportedVersion`].
pub fn read_header(bytes: &[u8]) -> Result<ScreenHeader, DecodeError> {
    let envelope = check_envelope(bytes, SCREEN_VERSION)?;
    let mut r = Reader {
        bytes: envelope.body,
        at: envelope.header_at,
    };
    let arch = ScreenArch {
        joints: r.varint32("screen joint count")?,
        channels: r.varint32("screen channel count")?,
        blocks: r.varint32("screen block count")?,
        features: r.code("screen features", ScreenFeatures::from_code)?,
        activation: r.code("screen activation", Activation::from_code)?,
        threshold: r.float("screen threshold")?,
        candidates: r.varint32("screen candidate count")?,
    };
    let mut skipped = 0;
    for _ in 0..r.varint32("extension count")? {
        let tag = r.varint32("extension tag")?;
        let len = r.varint32("extension length")? as usize;
        let Some(end) = r.at.checked_add(len).filter(|&e| e <= envelope.body.len()) else {
            return Err(DecodeError::Malformed {
                offset: r.at,
                what: "extension length",
            });
        };
        if tag < OPTIONAL_EXTENSION_TAGS {
            return Err(DecodeError::Unsupported {
                field: "extension tag",
                value: tag,
            });
        }
        skipped += 1;
        r.at = end;
    }
    arch.validate()?;
    Ok(ScreenHeader {
        arch,
        file_len: envelope.file_len,
        crc: envelope.crc,
        skipped_extensions: skipped,
        tensors_at: r.at,
    })
}

/// Decodes a screen file into `storage` (exactly [`ScreenArch::param_count`] values) and
/// returns the screen over it, for configurations of `D` joints. No heap; the stack frame does
/// not depend on the screen's size.
pub fn decode<S, const D: usize>(bytes: &[u8], mut storage: S) -> Result<Screen<S, D>, DecodeError>
where
    S: AsRef<[f32]> + AsMut<[f32]>,
{
    let header = read_header(bytes)?;
    let arch = header.arch;
    if arch.joints as usize != D {
        return Err(DecodeError::ShapeMismatch {
            field: "screen joint count",
            expected: D as u32,
            found: arch.joints,
        });
    }
    read_params(bytes, &header, storage.as_mut())?;
    Screen::new(arch, storage)
}

/// Reads every tensor of a screen file whose header `header` came from [`read_header`] on the
/// same `bytes` into `dst` (exactly [`ScreenArch::param_count`] values), in
/// [`ScreenArch::tensors`] order, with no screen type: what [`decode`] does before checking
/// the values.
pub fn read_params(
    bytes: &[u8],
    header: &ScreenHeader,
    dst: &mut [f32],
) -> Result<(), DecodeError> {
    let arch = header.arch;
    if dst.len() != arch.param_count() {
        return Err(DecodeError::StorageSize {
            expected: arch.param_count(),
            found: dst.len(),
        });
    }
    read_tensors(
        bytes,
        header.file_len,
        header.tensors_at,
        arch.tensors().map(|(_, len)| len),
        dst,
    )
}

/// Encodes a screen's architecture and parameters (in [`ScreenArch::tensors`] order).
///
/// Refuses an architecture that does not validate, parameters of the wrong length and
/// non-finite values, as decoding such a file would.
#[cfg(feature = "alloc")]
pub fn encode(
    arch: &ScreenArch,
    params: &[f32],
) -> Result<alloc::vec::Vec<u8>, crate::error::ArchError> {
    use crate::format::{MAGIC, Writer};
    arch.validate()?;
    arch.check_params(params)?;
    let mut w = Writer(alloc::vec::Vec::with_capacity(64 + 4 * params.len()));
    w.0.extend_from_slice(&MAGIC);
    w.varint16(SCREEN_VERSION);
    let len_at = w.0.len();
    w.0.extend_from_slice(&[0; 4]);
    w.varint32(arch.joints);
    w.varint32(arch.channels);
    w.varint32(arch.blocks);
    w.byte(arch.features.code());
    w.byte(arch.activation.code());
    w.float(arch.threshold);
    w.varint32(arch.candidates);
    w.varint32(0);
    Ok(w.finish(len_at, arch.tensors().map(|(_, len)| len), params))
}
