//! The validated scene: plain numbers, already rounded to `f32` and checked.

/// A scene as read and checked by [`parse`](crate::parse()), for each arm schema the crate
/// knows.
///
/// Today that is the planar arm only; the enum is `#[non_exhaustive]` so that another schema
/// (a spatial arm, say) can be added beside it without a second parser. Tools that drive the
/// planar arm call [`parse_planar`](crate::parse_planar) and get a [`PlanarSpec`] directly.
///
/// ```
/// use armflow_scene_file::{parse, SceneSpec};
/// let SceneSpec::Planar(arm) = parse("[arm]\nlinks = [1.0, 1.0]\n", "two.toml")? else {
///     unreachable!("only planar scenes exist yet")
/// };
/// assert_eq!(arm.joints(), 2);
/// # Ok::<(), armflow_scene_file::SceneError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SceneSpec {
    /// `[arm] links = [...]` among circles: the planar serial arm the core drives.
    Planar(PlanarSpec),
}

/// A planar arm among circles: every link positive and finite, every circle finite with a
/// positive radius, at most [`MAX_OBSTACLES`](crate::MAX_OBSTACLES) of them.
///
/// ```
/// let s = armflow_scene_file::parse_planar("[arm]\nlinks = [1.5, 1.0]\n", "seed.toml")?;
/// assert_eq!((s.joints(), s.reach()), (2, 2.5));
/// assert!(s.obstacles.is_empty());
/// # Ok::<(), armflow_scene_file::SceneError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarSpec {
    /// Link lengths, base first.
    pub links: Vec<f32>,
    /// The obstacles, in file order.
    pub obstacles: Vec<Circle>,
}

impl PlanarSpec {
    /// Number of joints (one per link).
    ///
    /// ```
    /// let s = armflow_scene_file::parse_planar("[arm]\nlinks = [1, 1, 1]\n", "three.toml")?;
    /// assert_eq!(s.joints(), 3);
    /// # Ok::<(), armflow_scene_file::SceneError>(())
    /// ```
    pub fn joints(&self) -> usize {
        self.links.len()
    }

    /// The reach of the arm: the sum of its links.
    ///
    /// ```
    /// let s = armflow_scene_file::parse_planar("[arm]\nlinks = [1.5, 1.0]\n", "seed.toml")?;
    /// assert_eq!(s.reach(), 2.5);
    /// # Ok::<(), armflow_scene_file::SceneError>(())
    /// ```
    pub fn reach(&self) -> f32 {
        self.links.iter().sum()
    }
}

/// A circular obstacle of a planar scene.
///
/// ```
/// use armflow_scene_file::{parse_planar, Circle};
/// let text = "[arm]\nlinks = [1, 1]\n[[obstacles]]\ncenter = [0.6, -1.4]\nradius = 0.4\n";
/// let c = parse_planar(text, "one.toml")?.obstacles[0];
/// assert_eq!(c, Circle { center: [0.6, -1.4], radius: 0.4 });
/// # Ok::<(), armflow_scene_file::SceneError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre, `[x, y]`.
    pub center: [f32; 2],
    /// Radius; positive.
    pub radius: f32,
}
