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
use armflow_core::spatial::{Contact, Obstacle, SpatialScene};
use armflow_core::{Arm, Circle, Limits, Point, Scene};
use armflow_scene_file::{PlanarSpec, SpatialSpec};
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
    /// A configuration drawn uniformly from [-pi, pi)^N with the core's draw, into `out`
    /// (limited joints uniformly over their limits).
    fn uniform(&self, rng: &mut Prng, out: &mut [f32]);
    /// The arm's joint limits ([`Limits::NONE`] for a planar arm).
    fn limits(&self) -> Limits {
        Limits::NONE
    }
    /// The clearance a training margin is measured with (the signed clearance, unless a check
    /// says otherwise): data keeps configurations whose figure exceeds the margin.
    fn margin_clearance(&self, q: &[f32]) -> f32 {
        self.clearance(q)
    }
    /// What `q` hits first in the check's order, for checks that name it (`None` when free,
    /// and always for the planar check).
    fn contact(&self, _q: &[f32]) -> Option<Hit> {
        None
    }
    /// The arm's points in 3-D, base first: the base, each frame origin, the tool point (a
    /// planar arm lies in z = 0).
    fn points3(&self, q: &[f32]) -> Vec<[f32; 3]> {
        std::iter::once([0.0; 3])
            .chain(self.forward(q).iter().map(|p| [p.x, p.y, 0.0]))
            .collect()
    }
}

/// What a colliding configuration hits first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hit {
    /// Joint `0` (0-based) is outside its limits.
    Limit(usize),
    /// A link reaches obstacle `index`, of the given kind.
    Obstacle {
        /// Index of the obstacle in the scene file.
        index: usize,
        /// `sphere` or `box`.
        kind: &'static str,
    },
    /// Two links reach each other.
    SelfPair(usize, usize),
}

impl std::fmt::Display for Hit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Limit(j) => write!(f, "limit q{}", j + 1),
            Self::Obstacle { index, kind } => write!(f, "obstacle {index} ({kind})"),
            Self::SelfPair(a, b) => write!(f, "self links {a}-{b}"),
        }
    }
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

/// A spatial scene's check: the core's [`SpatialScene`] for its joint count, built by
/// [`armflow_scene_file`] from the validated description.
pub fn build_spatial(spec: &SpatialSpec) -> Result<Box<dyn SceneCheck>> {
    macro_rules! dispatch {
        ($($n:literal)*) => {
            match spec.joints() {
                $($n => {
                    let s: SpatialScene<$n, MAX_OBSTACLES> =
                        spec.build().map_err(|e| input(e.to_string()))?;
                    Ok(Box::new(SpatialCheck::new(s)) as Box<dyn SceneCheck>)
                })*
                n => Err(input(format!("a scene needs {MIN_LINKS} to {MAX_LINKS} joints, got {n}"))),
            }
        };
    }
    dispatch!(2 3 4 5 6 7 8)
}

/// The core's spatial scene, and which of its links move: a link whose two ends stay put
/// whatever the joints do (the one from the base to the first frame, as a rule) keeps the same
/// distance to every obstacle, so a clearance margin must not count it.
pub struct SpatialCheck<const N: usize> {
    scene: SpatialScene<N, MAX_OBSTACLES>,
    moving: Vec<bool>,
}

impl<const N: usize> SpatialCheck<N> {
    /// Wraps `scene`, finding its moving links by comparing their end points over a few
    /// configurations (a link is fixed when no end moves by more than 1e-6).
    pub fn new(scene: SpatialScene<N, MAX_OBSTACLES>) -> Self {
        let links = scene.links();
        let probes: Vec<[f32; N]> = (0..8)
            .map(|k| core::array::from_fn(|j| (0.37 * (k * N + j + 1) as f32).sin() * 2.5))
            .collect();
        let rest = scene.chain().points(&[0.0; N]);
        let mut moving = vec![false; links];
        for q in &probes {
            let p = scene.chain().points(q);
            for (link, m) in moving.iter_mut().enumerate() {
                let end_moved = |i: usize| {
                    let (a, b) = (p.as_slice()[i], rest.as_slice()[i]);
                    (0..3).any(|c| (a[c] - b[c]).abs() > 1e-6)
                };
                *m |= end_moved(link) || end_moved(link + 1);
            }
        }
        Self { scene, moving }
    }
}

impl<const N: usize> SceneCheck for SpatialCheck<N> {
    fn joints(&self) -> usize {
        N
    }
    fn is_free(&self, q: &[f32]) -> bool {
        self.scene.is_free(&core::array::from_fn(|i| q[i]))
    }
    fn clearance(&self, q: &[f32]) -> f32 {
        self.scene.clearance(&core::array::from_fn(|i| q[i]))
    }
    /// The smallest gap between a moving link and an obstacle: the margin keeps training data
    /// away from the environment, while self-contacts (some links sit closer to each other
    /// than any margin by design, at the wrist) and links that never move are checked exactly.
    fn margin_clearance(&self, q: &[f32]) -> f32 {
        let points = self.scene.chain().points(&core::array::from_fn(|i| q[i]));
        let p = points.as_slice();
        let mut best = f32::INFINITY;
        for (link, _) in self.moving.iter().enumerate().filter(|(_, m)| **m) {
            for o in self.scene.obstacles() {
                best = best.min(o.capsule_clearance(p[link], p[link + 1], self.scene.radius(link)));
            }
        }
        best
    }
    /// The frame origins after the base, then the tool point, projected onto the x-y plane
    /// (the 3-D figures use [`points3`](SceneCheck::points3)).
    fn forward(&self, q: &[f32]) -> Vec<Point> {
        self.points3(q)
            .iter()
            .skip(1)
            .map(|p| Point::new(p[0], p[1]))
            .collect()
    }
    fn uniform(&self, rng: &mut Prng, out: &mut [f32]) {
        let q: [f32; N] = self.scene.uniform(rng);
        out[..N].copy_from_slice(&q);
    }
    fn limits(&self) -> Limits {
        armflow_core::CollisionCheck::joint_limits(&self.scene)
    }
    fn contact(&self, q: &[f32]) -> Option<Hit> {
        let hit = self.scene.first_contact(&core::array::from_fn(|i| q[i]))?;
        Some(match hit {
            Contact::Limit { joint } => Hit::Limit(joint),
            Contact::Obstacle { obstacle, .. } => Hit::Obstacle {
                index: obstacle,
                kind: match self.scene.obstacles().get(obstacle) {
                    Some(Obstacle::Sphere(_)) => "sphere",
                    _ => "box",
                },
            },
            Contact::SelfPair { a, b } => Hit::SelfPair(a, b),
        })
    }
    fn points3(&self, q: &[f32]) -> Vec<[f32; 3]> {
        self.scene
            .chain()
            .points(&core::array::from_fn(|i| q[i]))
            .as_slice()
            .to_vec()
    }
}

/// What a scene file describes: a planar arm among circles or a spatial arm among spheres and
/// boxes.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A planar arm; the 2-D figures draw it.
    Planar(SceneSpec),
    /// A spatial arm; the 3-D figures draw it.
    Spatial(SpatialSpec),
}

/// A scene ready for use: its description, its display name and the core's check.
pub struct LoadedScene {
    /// The file name (or `seed (built in)`).
    pub name: String,
    /// The validated description.
    pub geometry: Geometry,
    /// The core's scene.
    pub check: Box<dyn SceneCheck>,
}

impl LoadedScene {
    /// Parses a scene from text.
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
    fn new(name: String, spec: armflow_scene_file::SceneSpec) -> Result<Self> {
        let (geometry, check) = match spec {
            armflow_scene_file::SceneSpec::Planar(p) => {
                let planar = SceneSpec::from(p);
                let check = planar.build()?;
                (Geometry::Planar(planar), check)
            }
            armflow_scene_file::SceneSpec::Spatial(s) => {
                let check = build_spatial(&s)?;
                (Geometry::Spatial(s), check)
            }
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
    pub fn planar(&self) -> Option<&SceneSpec> {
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
