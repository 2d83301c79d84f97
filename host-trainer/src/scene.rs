//! `SCENE.toml` for the trainer: read, checked and built by [`armflow_scene_file`] (the one
//! owner of the schema, its limits, its one-line messages and the conversion into the core's
//! check), held as the description the figures draw and the check every command runs.
//!
//! ```toml
//! [arm]
//! links = [1.5, 1.0]          # 2 to 8 positive lengths, base first
//!
//! [[obstacles]]               # any number up to MAX_OBSTACLES
//! center = [-0.8, 1.6]
//! radius = 0.45
//! ```

use crate::error::input;
use anyhow::Result;
use armflow_scene_file::{PlanarSpec, SceneSpec, SpatialSpec};
use std::path::Path;

/// How many joints and obstacles a scene may have, from the scene-file crate that reads and
/// checks every `SCENE.toml`; [`MAX_OBSTACLES`] is also the capacity `M` of the core's checks
/// here.
pub use armflow_scene_file::{MAX_JOINTS, MAX_OBSTACLES, MIN_JOINTS};

/// The core's check behind a slice interface, and what a colliding configuration hits first
/// (the scene-file crate's, where the check is built).
pub use armflow_scene_file::{DynCheck, Hit};

/// The seed scene, built into the binary (used when `--scene` is absent).
pub const SEED_SCENE: &str = include_str!("../../scenes/seed.toml");

/// What a scene file describes: a planar arm among circles or a spatial arm among spheres and
/// boxes.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A planar arm; the 2-D figures draw it.
    Planar(PlanarSpec),
    /// A spatial arm; the 3-D figures draw it.
    Spatial(SpatialSpec),
}

/// A scene ready for use: its description, its display name and the core's check.
pub struct LoadedScene {
    /// The file name (or `seed (built in)`).
    pub name: String,
    /// The validated description.
    pub geometry: Geometry,
    /// The core's check, built by [`SceneSpec::build_dyn`].
    pub check: Box<dyn DynCheck>,
}

impl LoadedScene {
    /// Parses a scene from text.
    ///
    /// ```
    /// let scene = armflow_trainer::scene::LoadedScene::from_text(armflow_trainer::scene::SEED_SCENE, "seed")?;
    /// assert_eq!(scene.joints(), 2);
    /// assert!(scene.check.is_free(&[core::f32::consts::FRAC_PI_2, 0.0]));
    /// # Ok::<(), anyhow::Error>(())
    /// ```
    pub fn from_text(text: &str, name: &str) -> Result<Self> {
        let spec = armflow_scene_file::parse(text, name).map_err(|e| input(e.to_string()))?;
        Self::new(name.to_string(), spec)
    }

    /// Loads the scene at `path`, or the built-in seed scene when `path` is `None`.
    pub fn load(path: Option<&Path>) -> Result<Self> {
        match path {
            None => Self::from_text(SEED_SCENE, "seed scene (built in)"),
            Some(p) => {
                let spec = armflow_scene_file::read(p).map_err(|e| input(e.to_string()))?;
                Self::new(p.display().to_string(), spec)
            }
        }
    }

    /// The core's check for `spec`, under `name`.
    fn new(name: String, spec: SceneSpec) -> Result<Self> {
        let check = spec
            .build_dyn()
            .map_err(|e| input(format!("{name}: {e}")))?;
        let geometry = match spec {
            SceneSpec::Planar(p) => Geometry::Planar(p),
            SceneSpec::Spatial(s) => Geometry::Spatial(s),
            _ => return Err(input(format!("{name}: this arm schema is not supported"))),
        };
        Ok(Self {
            name,
            geometry,
            check,
        })
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.check.joints()
    }

    /// The planar description, for the 2-D figures; `None` for a spatial scene.
    pub fn planar(&self) -> Option<&PlanarSpec> {
        match &self.geometry {
            Geometry::Planar(p) => Some(p),
            Geometry::Spatial(_) => None,
        }
    }

    /// The spatial description, for the 3-D figures; `None` for a planar scene.
    pub fn spatial(&self) -> Option<&SpatialSpec> {
        match &self.geometry {
            Geometry::Spatial(s) => Some(s),
            Geometry::Planar(_) => None,
        }
    }

    /// The spatial scene, or for a planar one the one-line input error every goal command
    /// gives (`what`, a tool goal, needs a spatial arm).
    pub fn require_spatial(&self, what: &str) -> anyhow::Result<&SpatialSpec> {
        match self.spatial() {
            Some(spec) => Ok(spec),
            None => Err(crate::error::input(format!(
                "{}: {what} needs a spatial arm (a planar arm's tool has no pose to reach)",
                self.name
            ))),
        }
    }
}
