//! The process exit statuses of both runners, the host runner and the QEMU image.
//!
//! | status | meaning |
//! |---|---|
//! | 0 | a run |
//! | 1 to 35 | the weights were refused: [`BootError::code`](crate::boot::BootError::code) |
//! | 1 | the image panicked (`panic-semihosting` exits with QEMU's failure status) |
//! | [`UNUSABLE_INPUT`] | a scene or argument the firmware cannot use |
//! | [`TELEMETRY_MISMATCH`] | the telemetry decoded back disagrees with the loop |
//! | [`HARD_FAULT`] | the image took a hard fault |
//!
//! The statuses chosen here stay clear of the boot error codes, so a status says which of the
//! two went wrong.
//!
//! ```
//! use armflow_core::{DecodeError, InferenceError};
//! use armflow_firmware_sim::boot::BootError;
//! use armflow_firmware_sim::status::{HARD_FAULT, TELEMETRY_MISMATCH, UNUSABLE_INPUT};
//! assert_eq!((UNUSABLE_INPUT, TELEMETRY_MISMATCH, HARD_FAULT), (64, 70, 99));
//! // `BootError::code` gives 1 to 15 (`DecodeError::code`) and 32 to 35: no status is one.
//! let boot = [
//!     BootError::Decode(DecodeError::Truncated { expected: 1, found: 0 }),
//!     BootError::JointMismatch { weights: 3, arm: 2 },
//!     BootError::Sampler(InferenceError::ZeroSteps),
//!     BootError::PrebuiltMismatch { prebuilt: 0, blob: 1 },
//!     BootError::LimitsMismatch { joint: 0, weights: None, arm: Some([0.0, 1.0]) },
//! ];
//! for status in [UNUSABLE_INPUT, TELEMETRY_MISMATCH, HARD_FAULT] {
//!     assert!(status > 35 && boot.iter().all(|e| e.code() != status), "{status}");
//! }
//! ```

/// A scene or argument the firmware cannot use: an unreadable file, a scene the scene-file
/// crate refuses, an arm with another joint count (`EX_USAGE` of `sysexits.h`).
pub const UNUSABLE_INPUT: u8 = 64;

/// The telemetry decoded back from the byte stream disagrees with the loop's own statistics,
/// or lost frames (`EX_SOFTWARE` of `sysexits.h`).
pub const TELEMETRY_MISMATCH: u8 = 70;

/// The image's hard-fault handler printed the fault registers and stopped.
pub const HARD_FAULT: u8 = 99;
