//! # armflow-scene-file
//!
//! `SCENE.toml`, the format of `scenes/*.toml`, read in one place: the trainer, the firmware's
//! host runner and the firmware's build script all parse and check a scene with this crate, so
//! a file is accepted or refused, and its numbers rounded, the same way everywhere.
//!
//! A scene is one of two schemas, told apart by the keys of `[arm]`. A planar arm among
//! circles ([`PlanarSpec`]):
//!
//! ```toml
//! [arm]
//! links = [1.5, 1.0]          # MIN_JOINTS to MAX_JOINTS positive lengths, base first
//!
//! [[obstacles]]               # any number up to MAX_OBSTACLES
//! center = [-0.8, 1.6]
//! radius = 0.45
//! ```
//!
//! A spatial arm of revolute joints with capsule links among spheres and boxes
//! ([`SpatialSpec`]):
//!
//! ```toml
//! [arm]
//! convention = "dh"            # "dh": standard Denavit-Hartenberg,
//!                              #   T_i = Rz(q_i + offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i)
//!                              # "mdh": modified (Craig),
//!                              #   T_i = Rx(alpha_i) Tx(a_i) Rz(q_i + offset_i) Tz(d_i)
//! base = [0.0, 0.0, 0.0]       # optional translation of the base frame
//! tool = [0.0, 0.0, 0.107]     # optional tool point in the last frame
//! radius_tool = 0.04           # optional (needs `tool`), default the last joint's radius
//!
//! [[arm.joints]]               # MIN_JOINTS to MAX_JOINTS revolute joints, base first
//! a = 0.0
//! alpha = 1.5707963267948966
//! d = 0.089159
//! offset = 0.0                 # optional, default 0
//! radius = 0.06                # capsule radius of this link, zero or more, default 0
//! limits = [-2.8973, 2.8973]   # optional, lo < hi within [-4pi, 4pi];
//!                              #   absent means periodic, wrapped into [-pi, pi)
//!
//! [[obstacles]]                # any number up to MAX_OBSTACLES
//! type = "sphere"
//! center = [0.5, 0.0, 0.3]
//! radius = 0.1                 # positive
//!
//! [[obstacles]]
//! type = "box"                 # axis-aligned
//! center = [0.0, 0.0, -0.2]
//! half_extents = [0.5, 0.5, 0.2]   # zero or more
//!
//! [self_collision]
//! skip = [[0, 2], [2, 4]]      # link pairs not checked (adjacent pairs never are)
//! ```
//!
//! Link `i` (from 0) runs from frame origin `o_i` to `o_{i+1}` (`o_0` is the base); with a tool
//! there is one more link, `n`, from `o_n` to the tool point, so a skipped pair names links
//! below `n` (`n + 1` with a tool).
//!
//! A URDF chain (`convention = "urdf"`, as `armflow import-urdf` writes it) gives each joint a
//! fixed origin and a unit axis instead of a DH row, and its links (the base link, then one
//! per joint) carry capsules in their own frames:
//!
//! ```toml
//! [arm]
//! convention = "urdf"          # T_j = T_origin_j Rot(axis_j, q_j), origin = xyz then rpy
//! tip = { xyz = [0, 0, 0.107], rpy = [0, 0, 0] }   # optional: the fixed joints after the last
//! tool = [0.0, 0.0, 0.1]       # optional tool point in the tip frame (no capsule)
//!
//! [[arm.joints]]               # revolute joints, base first; fixed ones folded into the next
//! name = "panda_joint1"        # optional
//! xyz = [0.0, 0.0, 0.333]      # optional, default 0
//! rpy = [0.0, 0.0, 0.0]        # optional, default 0
//! axis = [0.0, 0.0, 1.0]       # unit length
//! limits = [-2.8973, 2.8973]   # optional, as above
//!
//! [[arm.links]]                # exactly one more than the joints: the base link first
//! name = "panda_link0"         # optional; self_collision.skip may name it
//! [[arm.links.capsules]]       # any number, MAX_CAPSULES in all
//! a = [0.0, 0.0, 0.05]         # segment ends in the link's frame
//! b = [0.0, 0.0, 0.1]
//! radius = 0.11
//! ```
//!
//! A spatial scene is also refused when none of [`FREE_CHECK_DRAWS`] seeded uniform draws is
//! collision-free ([`SpatialSpec::check_free`]).
//!
//! Numbers are read as `f64` and rounded once to `f32`; a value that is finite in the file but
//! not as an `f32` (`1e300`) is refused. Every error is one line, `FILE: FIELD: PROBLEM` or
//! `FILE: line N: PROBLEM`.
//!
//! | module | holds |
//! |---|---|
//! | [`spec`] | the validated scene: [`SceneSpec`]; [`PlanarSpec`], [`Circle`]; [`SpatialSpec`], [`Convention`], [`Joint`], [`Tool`], [`Obstacle`] |
//! | [`limits`] | how many links, joints and obstacles a scene may have |
//! | [`error`] | [`SceneFileError`], [`Problem`] and their one-line messages |
//! | [`parse`](mod@parse) | reading text or a file into a [`SceneSpec`], a [`PlanarSpec`] or a [`SpatialSpec`] |
//! | [`check`] | the core's spatial check built from a [`SpatialSpec`] ([`SpatialSpec::build`], [`SpatialCheck`]), the parse-time free check, [`Census`] of uniform draws |
//!
//! The TOML schema itself (`raw`) and the checks that turn it into a spec (`validate`) are
//! private: a new arm schema is a new [`SceneSpec`] variant read by the same parser.
//!
//! ## Example
//! ```
//! use armflow_scene_file::{Circle, parse_planar};
//! let text = "[arm]\nlinks = [1.5, 1.0]\n[[obstacles]]\ncenter = [2.0, 0.0]\nradius = 0.3\n";
//! let scene = parse_planar(text, "doc.toml")?;
//! assert_eq!(scene.links, [1.5, 1.0]);
//! assert_eq!(scene.obstacles, [Circle { center: [2.0, 0.0], radius: 0.3 }]);
//!
//! let err = parse_planar("[arm]\nlinks = [1.0, -2]\n", "bad.toml").unwrap_err();
//! assert_eq!(err.to_string(), "bad.toml: arm.links[1]: must be positive, got -2");
//!
//! let text = "[arm]\nconvention = \"dh\"\n\
//!     [[arm.joints]]\na = 0.5\nalpha = 0.0\nd = 0.0\nlimits = [1.0, 0.5]\n\
//!     [[arm.joints]]\na = 0.5\nalpha = 0.0\nd = 0.0\n";
//! let err = armflow_scene_file::parse(text, "bad.toml").unwrap_err();
//! assert_eq!(
//!     err.to_string(),
//!     "bad.toml: arm.joints[0].limits: lower bound must be below the upper, got [1, 0.5]"
//! );
//! # Ok::<(), armflow_scene_file::SceneFileError>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::use_self, clippy::doc_markdown)]

/// The core's spatial types a [`DynCheck`] reports in ([`Contact`](spatial::Contact)) and
/// [`SpatialSpec::build`] hands back ([`SpatialScene`](spatial::SpatialScene)).
pub use armflow_core::spatial;

pub mod build;
pub mod check;
pub mod dyn_check;
pub mod error;
pub mod limits;
pub mod parse;
mod raw;
pub mod spec;
mod validate;

pub use build::CoreParts;
pub use check::{Census, FREE_CHECK_DRAWS, FREE_CHECK_SEED};
pub use dyn_check::{DynCheck, Found, Hit, MAX_SOLUTIONS};
pub use error::{Problem, SceneFileError};
pub use limits::{MAX_JOINTS, MAX_OBSTACLES, MIN_JOINTS};
pub use parse::{parse, parse_planar, parse_spatial, read, read_planar, read_spatial};
pub use spec::{
    Circle, Convention, Joint, Link, LinkCapsule, Obstacle, PlanarSpec, SceneSpec, SpatialSpec,
    Tool,
};
