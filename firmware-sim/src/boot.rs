//! Boot: decode the weight blob once and check it against the arm the firmware drives: its
//! joint count and its joint limits.

use armflow_core::decimal::Decimal;
use armflow_core::format::Header;
use armflow_core::quant::{self, QuantModel};
use armflow_core::{DecodeError, InferenceError, Limits, Model, Sampler, format};
use core::fmt;

/// Why the firmware refused to start sampling.
#[derive(Clone, Copy, Debug, PartialEq)]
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
    /// The weights were trained for other joint limits than the arm's (a limited joint where
    /// the arm's is periodic, or another interval): their samples would be mapped into the
    /// wrong ranges.
    LimitsMismatch {
        /// The first joint whose limits differ.
        joint: u32,
        /// Its limits in the weights, `None` for a periodic joint.
        weights: Option<[f32; 2]>,
        /// Its limits on the arm the firmware drives, `None` for a periodic joint.
        arm: Option<[f32; 2]>,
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
    /// joint mismatch, 33 for bad solver settings, 34 for build-time parameters that do not
    /// belong to the blob and 35 for a joint-limits mismatch.
    pub const fn code(&self) -> u8 {
        match self {
            Self::Decode(e) => e.code(),
            Self::JointMismatch { .. } => 32,
            Self::Sampler(_) => 33,
            Self::PrebuiltMismatch { .. } => 34,
            Self::LimitsMismatch { .. } => 35,
        }
    }
}

/// Equality is reflexive: the only floats are joint limits, finite in every weight file that
/// decodes and in every scene that builds.
impl Eq for BootError {}

/// Writes joint limits as `[lo, hi]`, or `none (periodic)`.
fn write_range(f: &mut fmt::Formatter<'_>, r: Option<[f32; 2]>) -> fmt::Result {
    match r {
        Some([lo, hi]) => write!(f, "[{}, {}]", Decimal(lo), Decimal(hi)),
        None => f.write_str("none (periodic)"),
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
            Self::LimitsMismatch {
                joint,
                weights,
                arm,
            } => {
                write!(f, "joint {joint} limits differ: the weights have ")?;
                write_range(f, *weights)?;
                f.write_str(", the arm ")?;
                write_range(f, *arm)
            }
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

/// Checks the header's arch against the arm the firmware drives: `N` joints with `limits`. The
/// joint count comes first, so a blob for another arm is reported as such.
fn fits_arm<const N: usize>(arch: &armflow_core::Arch, limits: &Limits) -> Result<(), BootError> {
    if arch.joints as usize != N {
        return Err(BootError::JointMismatch {
            weights: arch.joints,
            arm: N as u32,
        });
    }
    if arch.limits != *limits {
        let joint = (0..N)
            .find(|&j| arch.limits.get(j) != limits.get(j))
            .unwrap_or(0);
        return Err(BootError::LimitsMismatch {
            joint: joint as u32,
            weights: arch.limits.get(joint),
            arm: limits.get(joint),
        });
    }
    Ok(())
}

/// The model's default sampler, after checking that the firmware can run it as it is: every
/// time of its grid is in a baked table, and it wants no conditioning inputs besides its own
/// component code (the loop passes none) unless they are a goal's encoding (a goal-conditioned
/// model, which serves reach requests: [`crate::reach`]).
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
    if arch.cond != arch.components && arch.goal.is_none() {
        return Err(BootError::Sampler(InferenceError::CondLength {
            expected: (arch.cond - arch.components) as usize,
            found: 0,
        }));
    }
    Ok(sampler)
}

/// Decodes `blob` into `storage`, checks that it drives `N` joints with the arm's joint
/// `limits` (those of its collision check,
/// [`CollisionCheck::joint_limits`](armflow_core::CollisionCheck::joint_limits)), and returns
/// the model with the sampler its header names.
///
/// The joint count and the limits are checked before the const-generic shape, so a blob for
/// another arm is reported as such rather than as a shape mismatch.
///
/// # Example
/// ```
/// use armflow_core::Limits;
/// use armflow_firmware_sim::boot::{boot, BootError};
/// let mut storage = [0.0f32; 8];
/// let err = boot::<_, 2, 4, 8, 0, 1>(b"not weights", &mut storage[..], &Limits::NONE).unwrap_err();
/// assert_eq!(err.code(), 1); // bad magic
/// ```
#[allow(clippy::type_complexity)]
pub fn boot<S, const N: usize, const F: usize, const C: usize, const E: usize, const L: usize>(
    blob: &[u8],
    storage: S,
    limits: &Limits,
) -> Result<(Model<S, N, F, C, E, L>, Sampler), BootError>
where
    S: AsRef<[f32]> + AsMut<[f32]>,
{
    let header = format::read_header(blob)?;
    fits_arm::<N>(&header.arch, limits)?;
    let model = format::decode(blob, storage)?;
    let sampler = runnable(&model)?;
    Ok((model, sampler))
}

/// Boots from parameters already decoded (at build time, into flash) without copying them:
/// checks `blob`'s header and CRC, its joint count and limits exactly as [`boot`] does, then that
/// the parameters were decoded from this very blob (`prebuilt` is the CRC-32 of the blob the build
/// decoded), then builds the model over `params`, which checks the shape, the length and that every
/// weight is finite.
///
/// # Example
/// ```
/// use armflow_core::Limits;
/// use armflow_firmware_sim::boot::boot_prebuilt;
/// let params: &[f32] = &[];
/// let err = boot_prebuilt::<_, 2, 4, 8, 0, 1>(b"not weights", params, 0, &Limits::NONE)
///     .unwrap_err();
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
    prebuilt: u32,
    limits: &Limits,
) -> Result<(Model<S, N, F, C, E, L>, Sampler), BootError>
where
    S: AsRef<[f32]>,
{
    let header = format::read_header(blob)?;
    fits_arm::<N>(&header.arch, limits)?;
    if prebuilt != header.crc {
        return Err(BootError::PrebuiltMismatch {
            prebuilt,
            blob: header.crc,
        });
    }
    let model = Model::new(header.arch, params)?;
    let sampler = runnable(&model)?;
    Ok((model, sampler))
}

/// The header of a weight blob of either kind, `f32` (format version 1) or quantised
/// (version 2), checked against its CRC: what boot reports (`Booted` telemetry) of any blob.
pub fn read_any_header(blob: &[u8]) -> Result<Header, DecodeError> {
    match format::read_header(blob) {
        Err(DecodeError::UnsupportedVersion { found, .. })
            if found == format::QUANTIZED_VERSION =>
        {
            format::read_quantized_header(blob)
        }
        other => other,
    }
}

/// Boots a quantised model (format version 2) from the blob's own bytes, without copying them:
/// checks the header and the CRC over those very bytes, the joint count and the limits as
/// [`boot`] does, then every tensor ([`quant::decode`]), and returns the model over the bytes
/// with the sampler its header names.
///
/// # Example
/// ```
/// use armflow_core::Limits;
/// use armflow_firmware_sim::boot::boot_quantized;
/// let blob = include_bytes!("../../weights/two-link.int8.postcard");
/// let (model, sampler) = boot_quantized::<_, 2, 4, 40, 2, 4>(&blob[..], &Limits::NONE)?;
/// assert_eq!(sampler.nfe(), 8);
/// assert!(boot_quantized::<_, 2, 4, 40, 2, 4>(&blob[1..], &Limits::NONE).is_err());
/// # Ok::<(), armflow_firmware_sim::boot::BootError>(())
/// ```
#[allow(clippy::type_complexity)]
pub fn boot_quantized<
    S,
    const N: usize,
    const F: usize,
    const C: usize,
    const H: usize,
    const K: usize,
>(
    blob: S,
    limits: &Limits,
) -> Result<(QuantModel<S, N, F, C, H, K>, Sampler), BootError>
where
    S: AsRef<[u8]>,
{
    let header = format::read_quantized_header(blob.as_ref())?;
    fits_arm::<N>(&header.arch, limits)?;
    let model = quant::decode(blob)?;
    let sampler = Sampler::for_model(model.arch()).map_err(BootError::Sampler)?;
    model
        .check_grid(sampler.solver(), sampler.steps())
        .map_err(BootError::Sampler)?;
    // A quantised file's conditioning is its component code and nothing else (the decoder
    // refuses any other), so the loop, which passes none, can run it.
    Ok((model, sampler))
}

#[cfg(test)]
mod tests {
    use super::*;
    use armflow_core::{Activation, Arch, Features, Solver, TimeConditioning};

    const NONE: Limits = Limits::NONE;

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
        limits: armflow_core::Limits::NONE,
        goal: None,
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
        let e = boot::<_, 2, 4, 8, 0, 1>(&blob, vec![0.0; p.len()], &NONE).unwrap_err();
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
        let (m, s) = boot_prebuilt::<_, 2, 4, 8, 0, 1>(&blob, &p[..], crc, &NONE).unwrap();
        let (d, t) = boot::<_, 2, 4, 8, 0, 1>(&blob, vec![0.0; p.len()], &NONE).unwrap();
        assert_eq!(m.params(), d.params());
        assert_eq!((m.arch(), s), (d.arch(), t));
        assert_eq!(
            boot_prebuilt::<_, 2, 4, 8, 0, 1>(&blob, &p[..], crc ^ 1, &NONE).unwrap_err(),
            BootError::PrebuiltMismatch {
                prebuilt: crc ^ 1,
                blob: crc
            }
        );
    }

    #[test]
    fn corrupt_and_foreign_blobs_are_refused_with_codes() {
        let p = params();
        let mut blob = format::encode(&ARCH, &p).unwrap();
        let mid = blob.len() / 2;
        blob[mid] ^= 0x40;
        let e = boot::<_, 2, 4, 8, 0, 1>(&blob, vec![0.0; p.len()], &NONE).unwrap_err();
        assert_eq!(e.code(), 5);
        let e = boot_prebuilt::<_, 2, 4, 8, 0, 1>(&blob, &p[..], 0, &NONE).unwrap_err();
        assert_eq!(e.code(), 5);
        let three = Arch { joints: 3, ..ARCH };
        let blob = format::encode(&three, &vec![0.0; three.param_count()]).unwrap();
        let e = boot::<_, 2, 4, 8, 0, 1>(&blob, vec![0.0; p.len()], &NONE).unwrap_err();
        assert_eq!(e, BootError::JointMismatch { weights: 3, arm: 2 });
        assert_eq!(e.code(), 32);
    }

    #[test]
    fn weights_for_other_limits_are_refused() {
        let p = params();
        let elbow = Limits::new(&[None, Some([-1.5, 2.0])]).unwrap();
        let limited = Arch {
            limits: elbow,
            ..ARCH
        };
        let blob = format::encode(&limited, &p).unwrap();
        let crc = format::read_header(&blob).unwrap().crc;
        assert!(boot::<_, 2, 4, 8, 0, 1>(&blob, vec![0.0; p.len()], &elbow).is_ok());
        assert!(boot_prebuilt::<_, 2, 4, 8, 0, 1>(&blob, &p[..], crc, &elbow).is_ok());
        let e = boot::<_, 2, 4, 8, 0, 1>(&blob, vec![0.0; p.len()], &NONE).unwrap_err();
        assert_eq!(
            e,
            BootError::LimitsMismatch {
                joint: 1,
                weights: Some([-1.5, 2.0]),
                arm: None
            }
        );
        assert_eq!(e.code(), 35);
        assert_eq!(
            e.to_string(),
            "joint 1 limits differ: the weights have [-1.5, 2], the arm none (periodic)"
        );
        let other = Limits::new(&[Some([0.0, 1.0]), Some([-1.5, 2.0])]).unwrap();
        let e = boot_prebuilt::<_, 2, 4, 8, 0, 1>(&blob, &p[..], crc, &other).unwrap_err();
        assert_eq!(
            e.to_string(),
            "joint 0 limits differ: the weights have none (periodic), the arm [0, 1]"
        );
        // A planar model on a limited arm is refused the same way.
        let blob = format::encode(&ARCH, &p).unwrap();
        let e = boot::<_, 2, 4, 8, 0, 1>(&blob, vec![0.0; p.len()], &elbow).unwrap_err();
        assert_eq!(e.code(), 35);
    }
}
