//! `SCENE.toml`: parsing, validation with one-line messages, and dispatch onto the core's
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
use serde::Deserialize;
use std::path::Path;

/// Most obstacles a scene may hold (the capacity `M` of the core's `Scene<N, M>`).
pub const MAX_OBSTACLES: usize = 32;
/// Fewest links a scene's arm may have.
pub const MIN_LINKS: usize = 2;
/// Most links a scene's arm may have.
pub const MAX_LINKS: usize = 8;

/// The seed scene, built into the binary (used when `--scene` is absent).
pub const SEED_SCENE: &str = include_str!("../../scenes/seed.toml");

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    arm: RawArm,
    #[serde(default)]
    obstacles: Vec<RawObstacle>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawArm {
    links: Vec<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObstacle {
    center: [f64; 2],
    radius: f64,
}

/// A validated scene description: link lengths and circles, as read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneSpec {
    /// Link lengths, base first.
    pub links: Vec<f32>,
    /// The obstacles.
    pub obstacles: Vec<Circle>,
}

/// A number as a person would write it: `-1`, `0.45`, `1e300`, `NaN`.
fn num(v: f64) -> String {
    let s = format!("{v}");
    if s.len() > 12 { format!("{v:e}") } else { s }
}

/// 1-based line of byte offset `at` in `text`.
fn line_of(text: &str, at: usize) -> usize {
    text[..at.min(text.len())].matches('\n').count() + 1
}

impl SceneSpec {
    /// Parses and validates a scene; `name` (the file) starts every error message, which has
    /// the form `NAME: FIELD: PROBLEM` on one line.
    pub fn parse(text: &str, name: &str) -> Result<Self> {
        let raw: RawScene = toml::from_str(text).map_err(|e| {
            let msg = e.message().trim().replace('\n', " ");
            match e.span() {
                Some(s) => input(format!("{name}: line {}: {msg}", line_of(text, s.start))),
                None => input(format!("{name}: {msg}")),
            }
        })?;
        let bad = |field: String, problem: String| input(format!("{name}: {field}: {problem}"));
        let n = raw.arm.links.len();
        if !(MIN_LINKS..=MAX_LINKS).contains(&n) {
            return Err(bad(
                "arm.links".into(),
                format!("needs {MIN_LINKS} to {MAX_LINKS} links, got {n}"),
            ));
        }
        let mut links = Vec::with_capacity(n);
        for (i, &l) in raw.arm.links.iter().enumerate() {
            let f = l as f32;
            if !f.is_finite() {
                return Err(bad(
                    format!("arm.links[{i}]"),
                    format!("must be finite, got {}", num(l)),
                ));
            }
            if f <= 0.0 {
                return Err(bad(
                    format!("arm.links[{i}]"),
                    format!("must be positive, got {}", num(l)),
                ));
            }
            links.push(f);
        }
        if raw.obstacles.len() > MAX_OBSTACLES {
            return Err(bad(
                "obstacles".into(),
                format!(
                    "at most {MAX_OBSTACLES} obstacles are supported, got {}",
                    raw.obstacles.len()
                ),
            ));
        }
        let mut obstacles = Vec::with_capacity(raw.obstacles.len());
        for (i, o) in raw.obstacles.iter().enumerate() {
            for (k, &c) in o.center.iter().enumerate() {
                if !(c as f32).is_finite() {
                    return Err(bad(
                        format!("obstacles[{i}].center[{k}]"),
                        format!("must be finite, got {}", num(c)),
                    ));
                }
            }
            let r = o.radius as f32;
            if !r.is_finite() {
                return Err(bad(
                    format!("obstacles[{i}].radius"),
                    format!("must be finite, got {}", num(o.radius)),
                ));
            }
            if r <= 0.0 {
                return Err(bad(
                    format!("obstacles[{i}].radius"),
                    format!("must be positive, got {}", num(o.radius)),
                ));
            }
            obstacles.push(Circle::new(o.center[0] as f32, o.center[1] as f32, r));
        }
        Ok(Self { links, obstacles })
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
        let spec = SceneSpec::parse(text, name)?;
        let check = spec.build()?;
        Ok(Self {
            name: name.to_string(),
            spec,
            check,
        })
    }

    /// Loads the scene at `path`, or the built-in seed scene when `path` is `None`.
    pub fn load(path: Option<&Path>) -> Result<Self> {
        match path {
            None => Self::from_text(SEED_SCENE, "seed scene (built in)"),
            Some(p) => {
                let name = p.display().to_string();
                let text = std::fs::read_to_string(p)
                    .map_err(|e| input(format!("{name}: cannot read: {e}")))?;
                Self::from_text(&text, &name)
            }
        }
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

    #[test]
    fn each_error_names_file_field_and_problem() {
        let obstacles = "[[obstacles]]\ncenter = [0.0, 1.0]\nradius = 0.5\n".repeat(2);
        let neg = format!("{ARM}{obstacles}[[obstacles]]\ncenter = [1.0, 1.0]\nradius = -1.0\n");
        assert_eq!(
            err(&neg),
            "scenes/bad.toml: obstacles[2].radius: must be positive, got -1"
        );
        let zero = format!("{ARM}[[obstacles]]\ncenter = [1.0, 1.0]\nradius = 0.0\n");
        assert_eq!(
            err(&zero),
            "scenes/bad.toml: obstacles[0].radius: must be positive, got 0"
        );
        let inf = format!("{ARM}[[obstacles]]\ncenter = [1.0, inf]\nradius = 1.0\n");
        assert_eq!(
            err(&inf),
            "scenes/bad.toml: obstacles[0].center[1]: must be finite, got inf"
        );
        let huge = format!("{ARM}[[obstacles]]\ncenter = [1.0, 1.0]\nradius = 1e300\n");
        assert_eq!(
            err(&huge),
            "scenes/bad.toml: obstacles[0].radius: must be finite, got 1e300"
        );
        assert_eq!(
            err("[arm]\nlinks = [1.0, -0.5]\n"),
            "scenes/bad.toml: arm.links[1]: must be positive, got -0.5"
        );
        assert_eq!(
            err("[arm]\nlinks = [1.0, nan]\n"),
            "scenes/bad.toml: arm.links[1]: must be finite, got NaN"
        );
        assert_eq!(
            err("[arm]\nlinks = [1.0]\n"),
            "scenes/bad.toml: arm.links: needs 2 to 8 links, got 1"
        );
        assert_eq!(
            err(&format!("[arm]\nlinks = [{}]\n", ["1.0"; 9].join(", "))),
            "scenes/bad.toml: arm.links: needs 2 to 8 links, got 9"
        );
        let many = format!(
            "{ARM}{}",
            "[[obstacles]]\ncenter = [3.0, 3.0]\nradius = 0.1\n".repeat(MAX_OBSTACLES + 1)
        );
        assert_eq!(
            err(&many),
            "scenes/bad.toml: obstacles: at most 32 obstacles are supported, got 33"
        );
    }

    #[test]
    fn syntax_and_schema_errors_are_one_line_with_a_line_number() {
        let e = err("[arm]\nlinks = [1.0, 1.0]\ncolour = 3\n");
        assert!(e.starts_with("scenes/bad.toml: line "), "{e}");
        assert!(e.contains("colour"), "{e}");
        let e = err("[arm]\nlinks = [1.0, 1.0\n");
        assert!(e.starts_with("scenes/bad.toml: line 2"), "{e}");
        let e = err("[[obstacles]]\ncenter = [1.0, 1.0]\nradius = 1.0\n");
        assert!(e.contains("missing field `arm`"), "{e}");
        let e = err(&format!(
            "{ARM}[[obstacles]]\ncenter = [1.0]\nradius = 1.0\n"
        ));
        assert!(e.starts_with("scenes/bad.toml: line 4"), "{e}");
        let e = err(&format!(
            "{ARM}[[obstacles]]\ncentre = [1.0, 2.0]\nradius = 1.0\n"
        ));
        assert!(e.contains("centre"), "{e}");
        // Integers are accepted where lengths are expected.
        assert!(SceneSpec::parse("[arm]\nlinks = [1, 2]\n", "x").is_ok());
    }
}
