//! Why a scene file was refused, as one line that names the file and the place.

use crate::limits::{MAX_JOINTS, MAX_OBSTACLES, MIN_JOINTS};
use std::fmt;

/// Why a scene file was refused. `Display` gives the one line every tool prints.
///
/// ```
/// use armflow_scene_file::{parse_planar, Problem, SceneFileError};
/// let err = parse_planar("[arm]\nlinks = [1.0]\n", "one.toml").unwrap_err();
/// assert_eq!(err.to_string(), "one.toml: arm.links: needs 2 to 8 links, got 1");
/// assert!(matches!(err, SceneFileError::Invalid { problem: Problem::LinkCount { found: 1 }, .. }));
/// ```
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SceneFileError {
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
    /// [`SpatialSpec::build`](crate::SpatialSpec::build) was asked for a check of another
    /// joint count than the scene's.
    JointMismatch {
        /// Joints in the scene.
        found: usize,
        /// Joints the check was asked for.
        expected: usize,
    },
    /// The core refused to build the check of a scene this crate accepted: more obstacles
    /// than the check's capacity, or a disagreement between the two crates' rules.
    Core(armflow_core::SceneError),
}

impl fmt::Display for SceneFileError {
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
            Self::JointMismatch { found, expected } => write!(
                f,
                "the scene has {found} joints but the check is built for {expected}"
            ),
            Self::Core(e) => write!(f, "the core refused the scene: {e}"),
        }
    }
}

impl std::error::Error for SceneFileError {}

/// What is wrong with a value in [`SceneFileError::Invalid`].
///
/// ```
/// use armflow_scene_file::Problem;
/// assert_eq!(Problem::NotFinite { value: 1e300 }.to_string(), "must be finite, got 1e300");
/// assert_eq!(Problem::NotPositive { value: -1.0 }.to_string(), "must be positive, got -1");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Problem {
    /// The arm has fewer than [`MIN_JOINTS`] or more than [`MAX_JOINTS`] links.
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
    /// A spatial arm has fewer than [`MIN_JOINTS`] or more than [`MAX_JOINTS`] joints.
    JointCount {
        /// Joints in the file.
        found: usize,
    },
    /// An array with the wrong number of values (a point needs 3, limits and a skipped pair
    /// 2).
    Length {
        /// Values the key takes.
        expected: usize,
        /// Values in the file.
        found: usize,
    },
    /// A key the schema needs is absent (`arm.convention`, a joint's `a`, `alpha` or `d`, an
    /// obstacle's `type` or the keys its shape needs).
    Missing,
    /// The name is none of the ones the schema knows (`arm.convention`, an obstacle's `type`).
    UnknownName {
        /// The names that are accepted.
        expected: &'static [&'static str],
    },
    /// The number is negative (a radius or half extent, where zero is allowed).
    Negative {
        /// The number as written.
        value: f64,
    },
    /// A joint's limits `[lo, hi]` do not have `lo < hi`.
    LimitsOrder {
        /// The lower bound as written.
        lo: f64,
        /// The upper bound as written.
        hi: f64,
    },
    /// A joint's limits reach past four pi (two turns) on either side: the core's one rule
    /// ([`check_interval`](armflow_core::limits::check_interval)), the weight file's too.
    LimitsRange {
        /// The lower bound as written.
        lo: f64,
        /// The upper bound as written.
        hi: f64,
    },
    /// A key of one arm schema beside a key of the other: a file is planar (`arm.links`) or
    /// spatial (`arm.convention`, `arm.joints`), not both.
    MixedSchema,
    /// A tool that drives planar arms was given a spatial one.
    NotPlanar,
    /// A tool that drives spatial arms was given a planar one.
    NotSpatial,
    /// A key that the obstacle's shape does not take (a sphere's `half_extents`, a box's
    /// `radius`).
    NotForShape {
        /// The obstacle's `type`.
        shape: &'static str,
    },
    /// `arm.radius_tool` without `arm.tool`.
    NeedsTool,
    /// A link index in `self_collision.skip` that the arm does not have.
    LinkIndex {
        /// The index as written.
        found: i64,
        /// Links (capsules) the arm has: its joints, plus one with a tool.
        links: usize,
    },
    /// A `self_collision.skip` pair naming the same link twice.
    SameLink {
        /// The link.
        link: usize,
    },
    /// A key the scene's convention does not take (a DH row's `a` in a URDF joint, a URDF
    /// joint's `axis` in a DH one, `arm.links` or `arm.tip` in a DH scene, `arm.radius_tool`
    /// in a URDF one).
    NotForConvention {
        /// The scene's `arm.convention`.
        convention: &'static str,
    },
    /// A URDF joint's axis is not a unit vector.
    NotUnit {
        /// Its length, as written.
        length: f64,
    },
    /// A URDF scene's `[[arm.links]]` does not hold one link more than it has joints.
    LinkTableCount {
        /// Links the joints need: the base link and one per joint.
        expected: usize,
        /// Links in the file.
        found: usize,
    },
    /// A link name in `self_collision.skip` that no `[[arm.links]]` table has.
    UnknownLink,
    /// More capsules than the core's scene holds.
    TooManyCapsules {
        /// Capsules in the file.
        found: usize,
    },
    /// Not one of the uniform draws the scene is checked with at parse time is free: no
    /// sampler could be trained or validated on it.
    NoFreeConfiguration {
        /// Uniform draws made (all of them in collision).
        draws: u32,
        /// The share of those draws in which what the error's field names collides.
        share: f32,
    },
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::LinkCount { found } => {
                write!(f, "needs {MIN_JOINTS} to {MAX_JOINTS} links, got {found}")
            }
            Self::TooManyObstacles { found } => write!(
                f,
                "at most {MAX_OBSTACLES} obstacles are supported, got {found}"
            ),
            Self::NotFinite { value } => write!(f, "must be finite, got {}", Num(*value)),
            Self::NotPositive { value } => write!(f, "must be positive, got {}", Num(*value)),
            Self::JointCount { found } => {
                write!(f, "needs {MIN_JOINTS} to {MAX_JOINTS} joints, got {found}")
            }
            Self::Length { expected, found } => {
                write!(f, "needs {expected} values, got {found}")
            }
            Self::Missing => f.write_str("is required"),
            Self::UnknownName { expected } => {
                f.write_str("must be ")?;
                for (i, name) in expected.iter().enumerate() {
                    match i {
                        0 => {}
                        _ if i + 1 == expected.len() => f.write_str(" or ")?,
                        _ => f.write_str(", ")?,
                    }
                    write!(f, "\"{name}\"")?;
                }
                Ok(())
            }
            Self::Negative { value } => write!(f, "must not be negative, got {}", Num(*value)),
            Self::LimitsOrder { lo, hi } => write!(
                f,
                "lower bound must be below the upper, got [{}, {}]",
                Num(*lo),
                Num(*hi)
            ),
            Self::LimitsRange { lo, hi } => write!(
                f,
                "must lie within [-4pi, 4pi], got [{}, {}]",
                Num(*lo),
                Num(*hi)
            ),
            Self::MixedSchema => f.write_str(
                "is a spatial-arm key beside arm.links; a scene is planar (arm.links) or \
                 spatial (arm.convention and arm.joints), not both",
            ),
            Self::NotPlanar => f.write_str(
                "is a spatial arm (arm.convention and arm.joints); this tool drives planar arms \
                 (arm.links)",
            ),
            Self::NotSpatial => f.write_str(
                "is a planar arm (arm.links); this tool drives spatial arms (arm.convention and \
                 arm.joints)",
            ),
            Self::NotForShape { shape } => write!(f, "a {shape} does not take this key"),
            Self::NeedsTool => f.write_str("needs arm.tool, the point whose link it sizes"),
            Self::LinkIndex { found, links } => write!(
                f,
                "link index must be 0 to {} (the arm has {links} links), got {found}",
                links.saturating_sub(1)
            ),
            Self::SameLink { link } => {
                write!(f, "a pair needs two different links, got [{link}, {link}]")
            }
            Self::NotForConvention { convention } => {
                write!(
                    f,
                    "a convention = \"{convention}\" scene does not take this key"
                )
            }
            Self::NotUnit { length } => {
                write!(f, "must be a unit vector, got length {}", Num(*length))
            }
            Self::LinkTableCount { expected, found } => write!(
                f,
                "needs {expected} links (the base link, then one per joint), got {found}"
            ),
            Self::UnknownLink => f.write_str("names a link that no [[arm.links]] table has"),
            Self::TooManyCapsules { found } => write!(
                f,
                "at most {} capsules are supported, got {found}",
                armflow_core::spatial::MAX_CAPSULES
            ),
            Self::NoFreeConfiguration { draws, share } => write!(
                f,
                "no configuration is collision-free in {draws} uniform draws; this collides in \
                 {:.1}% of them",
                100.0 * share
            ),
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
