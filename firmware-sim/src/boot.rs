//! Boot: decode the weight blob once and check it against the arm the firmware drives.

use armflow_core::{DecodeError, InferenceError, Model, Sampler, format};
use core::fmt;

/// Why the firmware refused to start sampling.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum BootError {
    /// The weight blob did not decode.
    Decode(DecodeError),
    /// The weights are for an arm with another number of joints.
    JointMismatch {
        /// Joints the weights were trained for.
        weights: u32,
        /// Joints the firmware drives.
        arm: u32,
    },
    /// The header's default solver settings are unusable.
    Sampler(InferenceError),
    /// The parameters decoded at build time are not those of the blob checked at boot.
    PrebuiltMismatch {
        /// CRC-32 of the blob the parameters were decoded from.
        prebuilt: u32,
        /// CRC-32 of the blob found at boot.
        blob: u32,
    },
}

impl BootError {
    /// A one-byte error code for telemetry: 1 to 15 are [`DecodeError::code`], then 32 for a
    /// joint mismatch, 33 for bad solver settings and 34 for build-time parameters that do not
    /// belong to the blob.
    pub const fn code(&self) -> u8 {
        match self {
            Self::Decode(e) => e.code(),
            Self::JointMismatch { .. } => 32,
            Self::Sampler(_) => 33,
            Self::PrebuiltMismatch { .. } => 34,
        }
    }
}

impl fmt::Display for BootError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Decode(e) => write!(f, "weights refused: {e}"),
            Self::JointMismatch { weights, arm } => write!(
                f,
                "weights are for a {weights}-joint arm but this firmware drives {arm} joints"
            ),
            Self::Sampler(e) => write!(f, "weights name unusable solver settings: {e}"),
            Self::PrebuiltMismatch { prebuilt, blob } => write!(
                f,
                "flash parameters were decoded from a blob with CRC-32 {prebuilt:#010x}, but the \
                 blob checked at boot has {blob:#010x}: rebuild the image"
            ),
        }
    }
}

impl core::error::Error for BootError {}

impl From<DecodeError> for BootError {
    fn from(e: DecodeError) -> Self {
        Self::Decode(e)
    }
}

/// The model's default sampler, after checking that the firmware can run it as it is: every
/// time of its grid is in a baked table, and it wants no conditioning inputs besides its own
/// component code (the loop passes none).
fn runnable<S, const N: usize, const F: usize, const C: usize, const E: usize, const L: usize>(
    model: &Model<S, N, F, C, E, L>,
) -> Result<Sampler, BootError>
where
    S: AsRef<[f32]>,
{
    let arch = model.arch();
    let sampler = Sampler::for_model(arch).map_err(BootError::Sampler)?;
    model
        .check_grid(sampler.solver(), sampler.steps())
        .map_err(BootError::Sampler)?;
    if arch.cond != arch.components {
        return Err(BootError::Sampler(InferenceError::CondLength {
            expected: (arch.cond - arch.components) as usize,
            found: 0,
        }));
    }
    Ok(sampler)
}

/// Decodes `blob` into `storage`, checks that it drives `N` joints, and returns the model with
/// the sampler its header names.
///
/// The joint count is checked before the const-generic shape, so a blob for another arm is
/// reported as such rather than as a shape mismatch.
///
/// # Example
/// ```
/// use armflow_firmware_sim::boot::{boot, BootError};
/// let mut storage = [0.0f32; 8];
/// let err = boot::<_, 2, 4, 8, 0, 1>(b"not weights", &mut storage[..]).unwrap_err();
/// assert_eq!(err.code(), 1); // bad magic
/// ```
#[allow(clippy::type_complexity)]
pub fn boot<S, const N: usize, const F: usize, const C: usize, const E: usize, const L: usize>(
    blob: &[u8],
    storage: S,
) -> Result<(Model<S, N, F, C, E, L>, Sampler), BootError>
where
    S: AsRef<[f32]> + AsMut<[f32]>,
{
    let header = format::read_header(blob)?;
    if header.arch.joints as usize != N {
        return Err(BootError::JointMismatch {
            weights: header.arch.joints,
            arm: N as u32,
        });
    }
    let model = format::decode(blob, storage)?;
    let sampler = runnable(&model)?;
    Ok((model, sampler))
}

/// Boots from parameters already decoded (at build time, into flash) without copying them:
/// checks `blob`'s header and CRC and its joint count exactly as [`boot`] does, then that the
/// build-time decode of the same blob succeeded (`prebuilt` holds its CRC-32 or its error),
/// then builds the model over `params`, which checks the shape, the length and that every
/// weight is finite.
///
/// # Example
/// ```
/// use armflow_firmware_sim::boot::boot_prebuilt;
/// let params: &[f32] = &[];
/// let err = boot_prebuilt::<_, 2, 4, 8, 0, 1>(b"not weights", params, Ok(0)).unwrap_err();
/// assert_eq!(err.code(), 1); // bad magic, found before anything else
/// ```
#[allow(clippy::type_complexity)]
pub fn boot_prebuilt<
    S,
    const N: usize,
    const F: usize,
    const C: usize,
    const E: usize,
    const L: usize,
>(
    blob: &[u8],
    params: S,
    prebuilt: Result<u32, DecodeError>,
) -> Result<(Model<S, N, F, C, E, L>, Sampler), BootError>
where
    S: AsRef<[f32]>,
{
    let header = format::read_header(blob)?;
    if header.arch.joints as usize != N {
        return Err(BootError::JointMismatch {
            weights: header.arch.joints,
            arm: N as u32,
        });
    }
    let crc = prebuilt?;
    if crc != header.crc {
        return Err(BootError::PrebuiltMismatch {
            prebuilt: crc,
            blob: header.crc,
        });
    }
    let model = Model::new(header.arch, params)?;
    let sampler = runnable(&model)?;
    Ok((model, sampler))
}

#[cfg(test)]
mod tests {
    use super::*;
    use armflow_core::{Activation, Arch, Features, Solver, TimeConditioning};

    const ARCH: Arch = Arch {
        joints: 2,
        cond: 0,
        components: 0,
        features: Features::Periodic,
        channels: 8,
        blocks: 1,
        activation: Activation::Relu,
        residual: false,
        time: TimeConditioning::Table { points: 4 },
        solver: Solver::Euler,
        steps: 4,
    };

    /// Small weights, and a time table on the Euler 4 grid the header names.
    fn params() -> Vec<f32> {
        let mut p: Vec<f32> = (0..ARCH.param_count())
            .map(|i| (i % 7) as f32 * 0.01)
            .collect();
        let times = ARCH.tensor_range(armflow_core::Tensor::TableTimes).unwrap();
        p[times].copy_from_slice(&[0.0, 0.25, 0.5, 0.75]);
        p
    }

    #[test]
    fn a_table_that_misses_its_own_grid_is_refused_at_boot() {
        let mut p = params();
        let times = ARCH.tensor_range(armflow_core::Tensor::TableTimes).unwrap();
        p[times.start + 3] = 0.7;
        let blob = format::encode(&ARCH, &p).unwrap();
        let e = boot::<_, 2, 4, 8, 0, 1>(&blob, vec![0.0; p.len()]).unwrap_err();
        assert_eq!(
            e,
            BootError::Sampler(InferenceError::TimeNotInTable {
                t_bits: 0.75f32.to_bits()
            })
        );
        assert_eq!(e.code(), 33);
    }

    #[test]
    fn prebuilt_boot_agrees_with_decoding_boot() {
        let p = params();
        let blob = format::encode(&ARCH, &p).unwrap();
        let crc = format::read_header(&blob).unwrap().crc;
        let (m, s) = boot_prebuilt::<_, 2, 4, 8, 0, 1>(&blob, &p[..], Ok(crc)).unwrap();
        let (d, t) = boot::<_, 2, 4, 8, 0, 1>(&blob, vec![0.0; p.len()]).unwrap();
        assert_eq!(m.params(), d.params());
        assert_eq!((m.arch(), s), (d.arch(), t));
        assert_eq!(
            boot_prebuilt::<_, 2, 4, 8, 0, 1>(&blob, &p[..], Ok(crc ^ 1)).unwrap_err(),
            BootError::PrebuiltMismatch {
                prebuilt: crc ^ 1,
                blob: crc
            }
        );
        let e = DecodeError::Truncated {
            expected: 9,
            found: 2,
        };
        assert_eq!(
            boot_prebuilt::<_, 2, 4, 8, 0, 1>(&blob, &p[..], Err(e)).unwrap_err(),
            BootError::Decode(e)
        );
    }

    #[test]
    fn corrupt_and_foreign_blobs_are_refused_with_codes() {
        let p = params();
        let mut blob = format::encode(&ARCH, &p).unwrap();
        let mid = blob.len() / 2;
        blob[mid] ^= 0x40;
        let e = boot::<_, 2, 4, 8, 0, 1>(&blob, vec![0.0; p.len()]).unwrap_err();
        assert_eq!(e.code(), 5);
        let e = boot_prebuilt::<_, 2, 4, 8, 0, 1>(&blob, &p[..], Ok(0)).unwrap_err();
        assert_eq!(e.code(), 5);
        let three = Arch { joints: 3, ..ARCH };
        let blob = format::encode(&three, &vec![0.0; three.param_count()]).unwrap();
        let e = boot::<_, 2, 4, 8, 0, 1>(&blob, vec![0.0; p.len()]).unwrap_err();
        assert_eq!(e, BootError::JointMismatch { weights: 3, arm: 2 });
        assert_eq!(e.code(), 32);
    }
}
