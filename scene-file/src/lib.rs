//! # armflow-scene-file
//!
//! `SCENE.toml`, the format of `scenes/*.toml`, read in one place: the trainer, the firmware's
//! host runner and the firmware's build script all parse and check a scene with this crate, so
//! a file is accepted or refused, and its numbers rounded, the same way everywhere.
//!
//! ```toml
//! [arm]
//! links = [1.5, 1.0]          # MIN_LINKS to MAX_LINKS positive lengths, base first
//!
//! [[obstacles]]               # any number up to MAX_OBSTACLES
//! center = [-0.8, 1.6]
//! radius = 0.45
//! ```
//!
//! Numbers are read as `f64` and rounded once to `f32`; a value that is finite in the file but
//! not as an `f32` (`1e300`) is refused. Every error is one line, `FILE: FIELD: PROBLEM` or
//! `FILE: line N: PROBLEM`.
//!
//! | module | holds |
//! |---|---|
//! | [`spec`] | the validated scene: [`SceneSpec`], [`PlanarSpec`], [`Circle`] |
//! | [`limits`] | how many links and obstacles a scene may have |
//! | [`error`] | [`SceneError`] and its one-line messages |
//! | [`parse`](mod@parse) | reading text or a file into a [`SceneSpec`] |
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
//! # Ok::<(), armflow_scene_file::SceneError>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::use_self, clippy::doc_markdown)]

pub mod error;
pub mod limits;
pub mod parse;
mod raw;
pub mod spec;
mod validate;

pub use error::{Problem, SceneError};
pub use limits::{MAX_LINKS, MAX_OBSTACLES, MIN_LINKS};
pub use parse::{parse, parse_planar, read_planar};
pub use spec::{Circle, PlanarSpec, SceneSpec};
