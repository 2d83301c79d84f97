//! The error types, one per boundary: decoding weights, building a scene, running the model.

use core::fmt;

/// Why a weight file was refused by [`decode`](crate::format::decode).
///
/// Every way a byte string can fail to be a usable model for the requested type has its own
/// variant, so firmware can report a precise error code (see [`DecodeError::code`]).
///
/// # Example
/// ```
/// use armflow_core::{format, DecodeError};
/// let mut params = [0.0f32; 16];
/// let err = format::decode::<_, 2, armflow_core::model::Fixed<4, 8, 0, 1>>(b"nope", &mut params[..]).unwrap_err();
/// assert!(matches!(err, DecodeError::Truncated { .. } | DecodeError::BadMagic { .. }));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum DecodeError {
    /// The first four bytes are not `ARMF`.
    BadMagic {
        /// The bytes found (zero-padded when the input is shorter than four bytes).
        found: [u8; 4],
    },
    /// The format version is not one this build reads.
    UnsupportedVersion {
        /// Version found in the file.
        found: u16,
        /// The version this build reads.
        supported: u16,
    },
    /// The input ends before the length the file declares (or before its fixed preamble).
    Truncated {
        /// Bytes the file says it has.
        expected: usize,
        /// Bytes actually given.
        found: usize,
    },
    /// The input is longer than the length the file declares.
    TrailingBytes {
        /// Bytes the file says it has.
        expected: usize,
        /// Bytes actually given.
        found: usize,
    },
    /// The CRC-32 at the end does not match the bytes before it.
    ChecksumMismatch {
        /// The checksum stored in the file.
        stored: u32,
        /// The checksum of the bytes as read.
        computed: u32,
    },
    /// A field could not be parsed (a bad varint, a length running past the end).
    Malformed {
        /// Byte offset at which parsing failed.
        offset: usize,
        /// What was being read.
        what: &'static str,
    },
    /// A field holds a code or value this build does not know (an activation, a solver, ...).
    Unsupported {
        /// The field.
        field: &'static str,
        /// The value found.
        value: u32,
    },
    /// The architecture in the file does not fit the const-generic model type it is decoded into.
    ShapeMismatch {
        /// The dimension that differs.
        field: &'static str,
        /// The value the Rust type fixes.
        expected: u32,
        /// The value in the file.
        found: u32,
    },
    /// The caller's parameter storage does not have exactly the length the architecture needs.
    StorageSize {
        /// Number of `f32` the architecture needs.
        expected: usize,
        /// Number of `f32` the storage holds.
        found: usize,
    },
    /// A weight is NaN or infinite.
    NonFinite {
        /// The tensor that holds it.
        tensor: &'static str,
        /// Its index inside that tensor.
        index: usize,
    },
    /// The component table is not a probability distribution over usable components: a
    /// negative weight, weights that do not sum to 1 within `1e-5`, a scale that is not
    /// positive, a centre outside `[-pi, pi]`, or an empty table.
    BadComponents {
        /// What is wrong.
        what: &'static str,
        /// The component concerned (0 for the table as a whole).
        index: usize,
    },
    /// The joint-limit table is invalid: a bound that is not finite, a lower bound not below
    /// the upper, a bound outside `[-4 pi, 4 pi]`, or a limit for a joint the arch lacks.
    BadLimits {
        /// What is wrong.
        what: &'static str,
        /// The joint concerned.
        joint: usize,
    },
    /// A quantised file's scale is not positive, a periodic feature's scale is off its fixed
    /// grid, or a layer's scales make a requantisation multiplier of 1/2 or more.
    BadScale {
        /// The tensor that holds it.
        tensor: &'static str,
        /// Its index inside that tensor.
        index: usize,
    },
    /// A quantised file's integer value lies outside what its kernels accept: a weight of -128,
    /// or a bias or table entry beyond `2^28` in magnitude.
    OutOfRange {
        /// The tensor that holds it.
        tensor: &'static str,
        /// Its index inside that tensor.
        index: usize,
    },
}

impl DecodeError {
    /// A small stable number for each variant, for firmware that reports errors as codes.
    ///
    /// # Example
    /// ```
    /// use armflow_core::DecodeError;
    /// assert_eq!(DecodeError::BadMagic { found: *b"ELF\0" }.code(), 1);
    /// ```
    pub const fn code(&self) -> u8 {
        match self {
            Self::BadMagic { .. } => 1,
            Self::UnsupportedVersion { .. } => 2,
            Self::Truncated { .. } => 3,
            Self::TrailingBytes { .. } => 4,
            Self::ChecksumMismatch { .. } => 5,
            Self::Malformed { .. } => 6,
            Self::Unsupported { .. } => 7,
            Self::ShapeMismatch { .. } => 8,
            Self::StorageSize { .. } => 9,
            Self::NonFinite { .. } => 10,
            Self::BadComponents { .. } => 11,
            Self::BadLimits { .. } => 12,
            Self::BadScale { .. } => 13,
            Self::OutOfRange { .. } => 14,
        }
    }
}

impl fmt::Display for DecodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BadMagic { found } => write!(
                f,
                "not an armflow weight file: magic bytes are {found:02x?}, expected \"ARMF\""
            ),
            Self::UnsupportedVersion { found, supported } => write!(
                f,
                "weight format version {found} is not supported (this build reads version {supported})"
            ),
            Self::Truncated { expected, found } => write!(
                f,
                "weight file is truncated: it declares {expected} bytes but only {found} are present"
            ),
            Self::TrailingBytes { expected, found } => write!(
                f,
                "weight file has trailing bytes: it declares {expected} bytes but {found} are present"
            ),
            Self::ChecksumMismatch { stored, computed } => write!(
                f,
                "weight file is corrupt: CRC-32 stored {stored:#010x}, computed {computed:#010x}"
            ),
            Self::Malformed { offset, what } => {
                write!(f, "weight file is malformed at byte {offset}: bad {what}")
            }
            Self::Unsupported { field, value } => {
                write!(f, "weight file uses unsupported {field} code {value}")
            }
            Self::ShapeMismatch {
                field,
                expected,
                found,
            } => write!(
                f,
                "weight file shape does not fit this model type: {field} is {found}, the type expects {expected}"
            ),
            Self::StorageSize { expected, found } => write!(
                f,
                "parameter storage holds {found} f32 but the architecture needs exactly {expected}"
            ),
            Self::NonFinite { tensor, index } => {
                write!(
                    f,
                    "weight file holds a non-finite value in {tensor}[{index}]"
                )
            }
            Self::BadComponents { what, index } => {
                write!(
                    f,
                    "weight file's component table is invalid: {what} (component {index})"
                )
            }
            Self::BadLimits { what, joint } => {
                write!(
                    f,
                    "weight file's joint limits are invalid: {what} (joint {joint})"
                )
            }
            Self::BadScale { tensor, index } => write!(
                f,
                "weight file's quantisation scale {tensor}[{index}] is not positive, off its \
                 fixed grid, or makes a requantisation multiplier of 1/2 or more"
            ),
            Self::OutOfRange { tensor, index } => write!(
                f,
                "weight file's integer value {tensor}[{index}] is out of range (a weight of \
                 -128, or a bias or table entry beyond 2^28)"
            ),
        }
    }
}

impl core::error::Error for DecodeError {}

/// Why an architecture and its parameters do not make a model: the checks that
/// [`Arch::validate`](crate::Arch::validate), [`Arch::check_params`](crate::Arch::check_params),
/// the component table and `format::encode` (feature `alloc`) make before any file exists.
/// Decoding reports each as the [`DecodeError`] variant of the same name.
///
/// # Example
/// ```
/// use armflow_core::{Arch, ArchError, DecodeError};
/// let wide = Arch { joints: 9, ..Arch::published() };
/// let e = wide.validate().unwrap_err();
/// assert_eq!(e, ArchError::Unsupported { field: "joint count", value: 9 });
/// assert_eq!(DecodeError::from(e).code(), 7);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ArchError {
    /// A field holds a value outside what the core supports.
    Unsupported {
        /// The field.
        field: &'static str,
        /// The value found.
        value: u32,
    },
    /// The parameters do not have exactly the length the architecture needs.
    StorageSize {
        /// Number of `f32` the architecture needs.
        expected: usize,
        /// Number given.
        found: usize,
    },
    /// A parameter is NaN or infinite.
    NonFinite {
        /// The tensor that holds it.
        tensor: &'static str,
        /// Its index inside that tensor.
        index: usize,
    },
    /// The component table is not a probability distribution over usable components.
    BadComponents {
        /// What is wrong.
        what: &'static str,
        /// The component concerned (0 for the table as a whole).
        index: usize,
    },
    /// The joint-limit table is invalid (see [`Limits::new`](crate::limits::Limits::new)).
    BadLimits {
        /// What is wrong.
        what: &'static str,
        /// The joint concerned.
        joint: usize,
    },
}

impl From<ArchError> for DecodeError {
    fn from(e: ArchError) -> Self {
        match e {
            ArchError::Unsupported { field, value } => Self::Unsupported { field, value },
            ArchError::StorageSize { expected, found } => Self::StorageSize { expected, found },
            ArchError::NonFinite { tensor, index } => Self::NonFinite { tensor, index },
            ArchError::BadComponents { what, index } => Self::BadComponents { what, index },
            ArchError::BadLimits { what, joint } => Self::BadLimits { what, joint },
        }
    }
}

impl fmt::Display for ArchError {
    /// The message decoding would give for the same problem.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&DecodeError::from(*self), f)
    }
}

impl core::error::Error for ArchError {}

/// Why a [`Scene`](crate::scene::Scene) or [`Arm`](crate::kinematics::Arm) could not be built.
///
/// # Example
/// ```
/// use armflow_core::{Arm, SceneError};
/// assert_eq!(Arm::new([1.0, -2.0]).unwrap_err(), SceneError::BadLink { index: 1 });
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum SceneError {
    /// A link length is not a positive finite number.
    BadLink {
        /// Index of the link (0 is the one at the base).
        index: usize,
    },
    /// An obstacle has a non-finite centre or a radius that is not positive and finite.
    BadObstacle {
        /// Index of the obstacle.
        index: usize,
    },
    /// More obstacles than the scene's fixed capacity.
    TooManyObstacles {
        /// The capacity of the scene type.
        capacity: usize,
    },
    /// A row of a spatial chain's Denavit-Hartenberg table holds a NaN or infinite number.
    BadJoint {
        /// Index of the joint (0 is the one at the base).
        index: usize,
    },
    /// A spatial chain's base position or tool point has a NaN or infinite coordinate.
    BadPoint {
        /// Which point: `"base"` or `"tool"`.
        what: &'static str,
    },
    /// A spatial link's capsule radius is negative or not finite.
    BadRadius {
        /// Index of the link (the joint count for the tool link).
        link: usize,
    },
    /// A joint's limits are not finite, not ordered `lo < hi`, or outside [-4 pi, 4 pi] (the
    /// rule of [`Limits::new`](crate::limits::Limits::new)).
    BadLimits {
        /// Index of the joint.
        joint: usize,
    },
    /// A box obstacle has a non-finite centre or a half extent that is negative or not finite.
    BadBox {
        /// Index of the obstacle.
        index: usize,
    },
    /// A link pair to skip in the self-collision test names a link the arm does not have.
    BadSkip {
        /// Index of the pair in the list given.
        index: usize,
    },
    /// A capsule has a non-finite end, a negative or non-finite radius, a link the chain does
    /// not have, or is one more than the scene holds.
    BadCapsule {
        /// Index of the capsule in the list given.
        index: usize,
    },
    /// A scene's parts were given in one convention and its chain in another (radii for a
    /// URDF chain, capsules for a Denavit-Hartenberg one).
    WrongConvention,
    /// A scene's parts do not have one entry per joint of the type they are built into.
    JointCount {
        /// Entries given.
        found: usize,
        /// Joints of the type.
        expected: usize,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BadLink { index } => {
                write!(f, "link {index} must have a positive, finite length")
            }
            Self::BadObstacle { index } => write!(
                f,
                "obstacle {index} must have a finite centre and a positive, finite radius"
            ),
            Self::TooManyObstacles { capacity } => {
                write!(f, "the scene holds at most {capacity} obstacles")
            }
            Self::BadJoint { index } => write!(
                f,
                "joint {index}'s Denavit-Hartenberg row must hold finite numbers"
            ),
            Self::BadPoint { what } => {
                write!(f, "the chain's {what} point must have finite coordinates")
            }
            Self::BadRadius { link } => write!(
                f,
                "link {link} must have a finite, non-negative capsule radius"
            ),
            Self::BadLimits { joint } => write!(
                f,
                "joint {joint}'s limits must be finite, with lo < hi, within [-4 pi, 4 pi]"
            ),
            Self::BadBox { index } => write!(
                f,
                "box {index} must have a finite centre and finite, non-negative half extents"
            ),
            Self::BadSkip { index } => {
                write!(f, "skipped pair {index} names a link the arm does not have")
            }
            Self::BadCapsule { index } => write!(
                f,
                "capsule {index} must have finite ends, a finite non-negative radius and a link \
                 the arm has, within the scene's capacity"
            ),
            Self::WrongConvention => f.write_str(
                "a Denavit-Hartenberg chain takes link radii, a URDF chain takes capsules",
            ),
            Self::JointCount { found, expected } => write!(
                f,
                "the scene has {found} joints but is built for {expected}"
            ),
        }
    }
}

impl core::error::Error for SceneError {}

/// Why an evaluation of the velocity field or a sampler call failed.
///
/// # Example
/// ```
/// use armflow_core::InferenceError;
/// let e = InferenceError::ZeroSteps;
/// assert_eq!(format!("{e}"), "a sampler needs at least one step");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum InferenceError {
    /// The conditioning slice does not have the length the model's header declares.
    CondLength {
        /// Inputs the model takes.
        expected: usize,
        /// Inputs given.
        found: usize,
    },
    /// The model carries a time-conditioning table and `t` is not one of its time points.
    TimeNotInTable {
        /// The bits of the time that was asked for.
        t_bits: u32,
    },
    /// A step count of zero was asked for.
    ZeroSteps,
    /// An input or a result was NaN or infinite.
    NonFinite,
}

impl fmt::Display for InferenceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::CondLength { expected, found } => write!(
                f,
                "the model takes {expected} conditioning inputs but {found} were given"
            ),
            Self::TimeNotInTable { t_bits } => write!(
                f,
                "t = {} is not on the step grid this model's time table was baked for",
                crate::decimal::Decimal(f32::from_bits(*t_bits))
            ),
            Self::ZeroSteps => write!(f, "a sampler needs at least one step"),
            Self::NonFinite => write!(f, "a non-finite number reached the model"),
        }
    }
}

impl core::error::Error for InferenceError {}

/// Why a reach request ([`reach`](crate::reach)) could not be carried out. A candidate that
/// does not reach its goal or collides is not an error: it is an
/// [`Attempt`](crate::reach::Attempt) outcome.
///
/// # Example
/// ```
/// use armflow_core::reach::{Goal, ReachError};
/// let e = Goal::pose([0.0; 3], [0.0, 0.0, 0.0, 0.5]).unwrap_err();
/// assert_eq!(e, ReachError::NotUnit);
/// assert_eq!(format!("{e}"), "the goal's quaternion is not of unit length");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ReachError {
    /// A goal or a configuration holds a NaN or an infinity.
    NonFinite,
    /// A goal's quaternion is further than 1e-3 from unit length.
    NotUnit,
    /// A goal encoding's slice, or the conditioning of a goal-conditioned model, does not have
    /// the width the goal kind takes.
    CondLength {
        /// Inputs the goal takes.
        expected: usize,
        /// Inputs given.
        found: usize,
    },
    /// The goal is of the other kind than the model was trained for.
    Kind {
        /// What the model takes.
        model: crate::reach::GoalKind,
        /// What was given.
        goal: crate::reach::GoalKind,
    },
    /// Drawing a candidate from the model failed.
    Inference(InferenceError),
}

impl fmt::Display for ReachError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite => write!(f, "a goal or a configuration is not finite"),
            Self::NotUnit => write!(f, "the goal's quaternion is not of unit length"),
            Self::CondLength { expected, found } => write!(
                f,
                "the goal takes {expected} conditioning inputs but {found} were given"
            ),
            Self::Kind { model, goal } => write!(
                f,
                "the model takes {} goals but a {} goal was given",
                model.name(),
                goal.name()
            ),
            Self::Inference(e) => write!(f, "drawing a candidate: {e}"),
        }
    }
}

impl core::error::Error for ReachError {}

impl From<InferenceError> for ReachError {
    fn from(e: InferenceError) -> Self {
        Self::Inference(e)
    }
}
