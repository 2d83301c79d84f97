//! # armflow-urdf
//!
//! A robot's URDF as an armflow scene: the chain of revolute joints from a base link to a tip
//! link (fixed joints folded into the next origin), capsules fitted to every link's collision
//! geometry (enclosing every vertex), the SRDF's disabled pairs, written as a `SCENE.toml` of
//! convention `"urdf"` that every armflow tool reads (`armflow import-urdf` is this crate's
//! command).
//!
//! | module | holds |
//! |---|---|
//! | [`chain`] | the joints and bodies from the base link to the tip link |
//! | [`geometry`] | each body's collision geometry: mesh and box vertices, primitives |
//! | [`hull`] | convex hulls: the volume capsules are measured against, sections |
//! | [`fit`] | capsules fitted to points: the smallest volume found, one or two |
//! | [`capsules`] | a body's capsules, rounded to `f32` without letting a point out |
//! | [`pairs`] | SRDF pairs, and pairs touching in every uniform draw |
//! | [`write`] | the scene file and its comments |
//! | [`pose`] | rigid transforms in `f64` |
//! | [`error`] | [`ImportError`], one line naming the file and the element |
//!
//! ## Example
//! ```
//! use armflow_urdf::{import, Options};
//! let urdf = "<robot name='two'>\
//!   <link name='base'/>\
//!   <link name='upper'><collision><geometry><cylinder radius='0.05' length='0.4'/></geometry>\
//!     <origin xyz='0 0 0.2'/></collision></link>\
//!   <link name='fore'/>\
//!   <joint name='shoulder' type='revolute'><parent link='base'/><child link='upper'/>\
//!     <origin xyz='0 0 0.1'/><axis xyz='0 0 1'/><limit lower='-2' upper='2' effort='1' velocity='1'/></joint>\
//!   <joint name='elbow' type='continuous'><parent link='upper'/><child link='fore'/>\
//!     <origin xyz='0 0 0.4'/><axis xyz='0 1 0'/></joint>\
//! </robot>";
//! let dir = std::env::temp_dir().join(format!("armflow-urdf-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! let path = dir.join("two.urdf");
//! std::fs::write(&path, urdf)?;
//! let imported = import(&Options::new(&path, "base", "fore"))?;
//! assert_eq!(imported.spec.joints(), 2);
//! assert_eq!(imported.spec.joints[0].limits, Some([-2.0, 2.0]));
//! assert!(imported.scene.contains("convention = \"urdf\""));
//! # std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::use_self, clippy::doc_markdown)]

pub mod capsules;
pub mod chain;
pub mod error;
pub mod fit;
pub mod geometry;
pub mod hull;
pub mod numbers;
pub mod pairs;
pub mod pose;
pub mod write;

mod assemble;

pub use assemble::{Import, Options, import, import_text};
pub use error::ImportError;
