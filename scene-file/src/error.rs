//! Why a scene file was refused, as one line that names the file and the place.

use crate::limits::{MAX_LINKS, MAX_OBSTACLES, MIN_LINKS};
use std::fmt;

/// Why a scene file was refused. `Display` gives the one line every tool prints.
///
/// ```
/// use armflow_scene_file::{parse_planar, Problem, SceneError};
/// let err = parse_planar("[arm]\nlinks = [1.0]\n", "one.toml").unwrap_err();
/// assert_eq!(err.to_string(), "one.toml: arm.links: needs 2 to 8 links, got 1");
/// assert!(matches!(err, SceneError::Invalid { problem: Problem::LinkCount { found: 1 }, .. }));
/// ```
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SceneError {
    /// The file could not be read.
    Read {
        /// The file, as given.
        file: String,
        /// What the operating system said.
        reason: String,
    },
    /// The text is not TOML, or not the scene schema: an unknown or missing key, a wrong type.
    Syntax {
        /// The file, as given.
        file: String,
        /// The 1-based line the problem starts on, when the parser knows it.
        line: Option<usize>,
        /// The parser's message, on one line.
        message: String,
    },
    /// A value of the right type that no scene can use.
    Invalid {
        /// The file, as given.
        file: String,
        /// Where in the file: `arm.links[1]`, `obstacles[0].radius`, `obstacles`.
        field: String,
        /// What is wrong with it.
        problem: Problem,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Read { file, reason } => write!(f, "{file}: cannot read: {reason}"),
            Self::Syntax {
                file,
                line: Some(line),
                message,
            } => write!(f, "{file}: line {line}: {message}"),
            Self::Syntax {
                file,
                line: None,
                message,
            } => write!(f, "{file}: {message}"),
            Self::Invalid {
                file,
                field,
                problem,
            } => write!(f, "{file}: {field}: {problem}"),
        }
    }
}

impl std::error::Error for SceneError {}

/// What is wrong with a value in [`SceneError::Invalid`].
///
/// ```
/// use armflow_scene_file::Problem;
/// assert_eq!(Problem::NotFinite { value: 1e300 }.to_string(), "must be finite, got 1e300");
/// assert_eq!(Problem::NotPositive { value: -1.0 }.to_string(), "must be positive, got -1");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Problem {
    /// The arm has fewer than [`MIN_LINKS`] or more than [`MAX_LINKS`] links.
    LinkCount {
        /// Links in the file.
        found: usize,
    },
    /// The scene has more than [`MAX_OBSTACLES`] obstacles.
    TooManyObstacles {
        /// Obstacles in the file.
        found: usize,
    },
    /// The number is NaN or infinite, or too large for an `f32`.
    NotFinite {
        /// The number as written.
        value: f64,
    },
    /// The number is zero or negative, or too small for an `f32`.
    NotPositive {
        /// The number as written.
        value: f64,
    },
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::LinkCount { found } => {
                write!(f, "needs {MIN_LINKS} to {MAX_LINKS} links, got {found}")
            }
            Self::TooManyObstacles { found } => write!(
                f,
                "at most {MAX_OBSTACLES} obstacles are supported, got {found}"
            ),
            Self::NotFinite { value } => write!(f, "must be finite, got {}", Num(*value)),
            Self::NotPositive { value } => write!(f, "must be positive, got {}", Num(*value)),
        }
    }
}

/// A number as a person would write it: `-1`, `0.45`, `1e300`, `NaN`.
struct Num(f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = format!("{}", self.0);
        if s.len() > 12 {
            write!(f, "{:e}", self.0)
        } else {
            f.write_str(&s)
        }
    }
}
