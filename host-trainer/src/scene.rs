//! `SCENE.toml` for the trainer: read and checked by [`armflow_scene_file`] (the one owner of
//! the schema, its limits and its one-line messages), then dispatched onto the core's
//! const-generic [`Scene<N, M>`](armflow_core::Scene).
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
use armflow_core::rng::Prng;
use armflow_core::{Arm, Circle, Point, Scene};
use armflow_scene_file::PlanarSpec;
use std::path::Path;

/// How many links and obstacles a scene may have, from the scene-file crate that reads and
/// checks every `SCENE.toml`; [`MAX_OBSTACLES`] is also the capacity `M` of the core's
/// `Scene<N, M>` here.
pub use armflow_scene_file::{MAX_LINKS, MAX_OBSTACLES, MIN_LINKS};

/// The seed scene, built into the binary (used when `--scene` is absent).
pub const SEED_SCENE: &str = include_str!("../../scenes/seed.toml");

/// A validated scene description: link lengths and circles, as read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneSpec {
    /// Link lengths, base first.
    pub links: Vec<f32>,
    /// The obstacles.
    pub obstacles: Vec<Circle>,
}

impl From<PlanarSpec> for SceneSpec {
    fn from(spec: PlanarSpec) -> Self {
        let obstacles = spec
            .obstacles
            .iter()
            .map(|c| Circle::new(c.center[0], c.center[1], c.radius))
            .collect();
        Self {
            links: spec.links,
            obstacles,
        }
    }
}

impl SceneSpec {
    /// Parses and validates a scene with [`armflow_scene_file`]; `name` (the file) starts every
    /// error message, which has the form `NAME: FIELD: PROBLEM` on one line.
    pub fn parse(text: &str, name: &str) -> Result<Self> {
        armflow_scene_file::parse_planar(text, name)
            .map(Self::from)
            .map_err(|e| input(e.to_string()))
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.links.len()
    }

    /// The reach of the arm: the sum of its links.
    pub fn reach(&self) -> f32 {
        self.links.iter().sum()
    }

    /// Builds the core's scene for this description, as a [`SceneCheck`].
    pub fn build(&self) -> Result<Box<dyn SceneCheck>> {
        macro_rules! dispatch {
            ($($n:literal)*) => {
                match self.links.len() {
                    $($n => {
                        let links: [f32; $n] = core::array::from_fn(|i| self.links[i]);
                        let arm = Arm::new(links).map_err(|e| input(e.to_string()))?;
                        let s: Scene<$n, MAX_OBSTACLES> =
                            Scene::new(arm, &self.obstacles).map_err(|e| input(e.to_string()))?;
                        Ok(Box::new(s) as Box<dyn SceneCheck>)
                    })*
                    n => Err(input(format!("a scene needs {MIN_LINKS} to {MAX_LINKS} links, got {n}"))),
                }
            };
        }
        dispatch!(2 3 4 5 6 7 8)
    }
}

/// The core's collision test behind a slice interface, for any joint count.
///
/// Every method takes a configuration of exactly [`joints`](Self::joints) angles; callers check
/// lengths at their input boundary (a shorter slice panics).
pub trait SceneCheck: Send + Sync {
    /// Number of joints.
    fn joints(&self) -> usize;
    /// The core's exact collision test.
    fn is_free(&self, q: &[f32]) -> bool;
    /// The core's signed clearance.
    fn clearance(&self, q: &[f32]) -> f32;
    /// Forward kinematics: every link's end point, tip last.
    fn forward(&self, q: &[f32]) -> Vec<Point>;
    /// A configuration drawn uniformly from [-pi, pi)^N with the core's draw, into `out`.
    fn uniform(&self, rng: &mut Prng, out: &mut [f32]);
}

impl<const N: usize> SceneCheck for Scene<N, MAX_OBSTACLES> {
    fn joints(&self) -> usize {
        N
    }
    fn is_free(&self, q: &[f32]) -> bool {
        Self::is_free(self, &core::array::from_fn(|i| q[i]))
    }
    fn clearance(&self, q: &[f32]) -> f32 {
        Self::clearance(self, &core::array::from_fn(|i| q[i]))
    }
    fn forward(&self, q: &[f32]) -> Vec<Point> {
        self.arm().forward(&core::array::from_fn(|i| q[i])).to_vec()
    }
    fn uniform(&self, rng: &mut Prng, out: &mut [f32]) {
        let q: [f32; N] = armflow_core::rng::uniform_config(rng);
        out[..N].copy_from_slice(&q);
    }
}

/// A scene ready for use: its description, its display name and the core's check.
pub struct LoadedScene {
    /// The file name (or `seed (built in)`).
    pub name: String,
    /// The validated description.
    pub spec: SceneSpec,
    /// The core's scene.
    pub check: Box<dyn SceneCheck>,
}

impl LoadedScene {
    /// Parses a scene from text.
    pub fn from_text(text: &str, name: &str) -> Result<Self> {
        Self::new(name.to_string(), SceneSpec::parse(text, name)?)
    }

    /// Loads the scene at `path`, or the built-in seed scene when `path` is `None`.
    pub fn load(path: Option<&Path>) -> Result<Self> {
        match path {
            None => Self::from_text(SEED_SCENE, "seed scene (built in)"),
            Some(p) => {
                let spec = armflow_scene_file::read_planar(p).map_err(|e| input(e.to_string()))?;
                Self::new(p.display().to_string(), spec.into())
            }
        }
    }

    /// The core's check for `spec`, under `name`.
    fn new(name: String, spec: SceneSpec) -> Result<Self> {
        let check = spec.build()?;
        Ok(Self { name, spec, check })
    }

    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.spec.joints()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        let e = SceneSpec::parse(text, "scenes/bad.toml").unwrap_err();
        assert_eq!(crate::error::exit_code(&e), 2);
        crate::error::one_line(&e)
    }

    const ARM: &str = "[arm]\nlinks = [1.0, 1.0]\n";

    #[test]
    fn parses_the_seed_scene() {
        let s = SceneSpec::parse(SEED_SCENE, "seed").unwrap();
        assert_eq!(s.links, vec![1.5, 1.0]);
        assert_eq!(s.obstacles.len(), 3);
        assert_eq!(s.obstacles[1], Circle::new(1.5, 1.0, 0.5));
        let sc = s.build().unwrap();
        assert_eq!(sc.joints(), 2);
        assert!(sc.is_free(&[core::f32::consts::FRAC_PI_2, 0.0]));
        assert!(!sc.is_free(&[0.0, core::f32::consts::FRAC_PI_2]));
        let no_obstacles = SceneSpec::parse(ARM, "x").unwrap();
        assert!(no_obstacles.obstacles.is_empty());
    }

    /// The messages are the scene-file crate's (tested there); here they are input errors.
    #[test]
    fn refusals_are_input_errors_with_the_scene_file_message() {
        for text in [
            format!("{ARM}[[obstacles]]\ncenter = [1.0, 1.0]\nradius = -1.0\n"),
            "[arm]\nlinks = [1.0]\n".to_string(),
            "[arm]\nlinks = [1.0, 1.0]\ncolour = 3\n".to_string(),
        ] {
            let want = armflow_scene_file::parse_planar(&text, "scenes/bad.toml")
                .unwrap_err()
                .to_string();
            assert_eq!(err(&text), want);
        }
        assert_eq!(
            err(&format!(
                "{ARM}[[obstacles]]\ncenter = [1.0, 1.0]\nradius = -1.0\n"
            )),
            "scenes/bad.toml: obstacles[0].radius: must be positive, got -1"
        );
        let e = LoadedScene::load(Some(Path::new("/no/such/scene.toml")))
            .err()
            .unwrap();
        assert_eq!(crate::error::exit_code(&e), 2);
        assert!(
            crate::error::one_line(&e).starts_with("/no/such/scene.toml: cannot read: "),
            "{e}"
        );
    }
}
