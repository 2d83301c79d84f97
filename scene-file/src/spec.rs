//! The validated scene: plain numbers, already rounded to `f32` and checked.

/// A scene as read and checked by [`parse`](crate::parse()), for each arm schema the crate
/// knows: the planar arm and the spatial one.
///
/// The enum is `#[non_exhaustive]` so that another schema can be added beside these without a
/// second parser. Tools that drive one kind of arm call [`parse_planar`](crate::parse_planar)
/// or [`parse_spatial`](crate::parse_spatial) and get its spec directly.
///
/// ```
/// use armflow_scene_file::{parse, SceneSpec};
/// let SceneSpec::Planar(arm) = parse("[arm]\nlinks = [1.0, 1.0]\n", "two.toml")? else {
///     unreachable!("`arm.links` makes a planar scene")
/// };
/// assert_eq!(arm.joints(), 2);
/// # Ok::<(), armflow_scene_file::SceneFileError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SceneSpec {
    /// `[arm] links = [...]` among circles: the planar serial arm the core drives.
    Planar(PlanarSpec),
    /// `[arm] convention = ...` with `[[arm.joints]]`, among spheres and boxes: a spatial arm
    /// of revolute joints with capsule links.
    Spatial(SpatialSpec),
}

/// A planar arm among circles: every link positive and finite, every circle finite with a
/// positive radius, at most [`MAX_OBSTACLES`](crate::MAX_OBSTACLES) of them.
///
/// ```
/// let s = armflow_scene_file::parse_planar("[arm]\nlinks = [1.5, 1.0]\n", "seed.toml")?;
/// assert_eq!((s.joints(), s.reach()), (2, 2.5));
/// assert!(s.obstacles.is_empty());
/// # Ok::<(), armflow_scene_file::SceneFileError>(())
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
    /// # Ok::<(), armflow_scene_file::SceneFileError>(())
    /// ```
    pub fn joints(&self) -> usize {
        self.links.len()
    }

    /// The reach of the arm: the sum of its links.
    ///
    /// ```
    /// let s = armflow_scene_file::parse_planar("[arm]\nlinks = [1.5, 1.0]\n", "seed.toml")?;
    /// assert_eq!(s.reach(), 2.5);
    /// # Ok::<(), armflow_scene_file::SceneFileError>(())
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
/// # Ok::<(), armflow_scene_file::SceneFileError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre, `[x, y]`.
    pub center: [f32; 2],
    /// Radius; positive.
    pub radius: f32,
}

/// How a spatial arm's joint parameters chain its frames: the core's own type, which a scene
/// file names `"dh"`, `"mdh"` or `"urdf"`.
pub use armflow_core::spatial::Convention;

/// One revolute joint of a spatial arm: a Denavit-Hartenberg row and the capsule of the link
/// it ends, or (in a URDF scene) its origin and axis; and its limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// Link length, along x (DH; 0 in a URDF scene).
    pub a: f32,
    /// Link twist, about x (DH; 0 in a URDF scene).
    pub alpha: f32,
    /// Link offset, along z (DH; 0 in a URDF scene).
    pub d: f32,
    /// Added to the joint angle (DH; 0 when absent and in a URDF scene).
    pub offset: f32,
    /// Radius of the link's capsule; zero or more (DH; 0 when absent and in a URDF scene,
    /// whose [`Link`]s carry capsules).
    pub radius: f32,
    /// `Some([lo, hi])` under the core's one rule ([`check_interval`](armflow_core::limits::check_interval):
    /// `lo < hi`, both within four pi of zero); `None` for a periodic joint, wrapped into
    /// [-pi, pi).
    pub limits: Option<[f32; 2]>,
    /// In a URDF scene, the joint's origin and unit axis; `None` in a DH scene.
    pub urdf: Option<armflow_core::spatial::UrdfJoint>,
}

/// One link of a URDF scene: its name and its capsules, in its own frame.
///
/// ```
/// use armflow_scene_file::{Link, LinkCapsule};
/// let l = Link { name: Some("panda_link1".into()), capsules: vec![LinkCapsule { a: [0.0; 3], b: [0.0, 0.0, 0.2], radius: 0.07 }] };
/// assert_eq!(l.capsules.len(), 1);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// The URDF link's name, when the file gives it.
    pub name: Option<String>,
    /// The capsules, in file order.
    pub capsules: Vec<LinkCapsule>,
}

/// A capsule of a URDF link: the segment `a -> b` in the link's frame and a radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkCapsule {
    /// One end.
    pub a: [f32; 3],
    /// The other end.
    pub b: [f32; 3],
    /// The radius; zero or more.
    pub radius: f32,
}

/// The tool: a point in the tip frame (a DH chain's last frame), and, for a DH chain, the
/// capsule from that frame's origin to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tool {
    /// The point, in the tip frame.
    pub point: [f32; 3],
    /// The capsule's radius: `arm.radius_tool`, or the last joint's radius when absent (DH;
    /// 0 in a URDF scene, whose tool point has no capsule).
    pub radius: f32,
}

/// An obstacle of a spatial scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Obstacle {
    /// `type = "sphere"`.
    Sphere {
        /// Centre, `[x, y, z]`.
        center: [f32; 3],
        /// Radius; positive.
        radius: f32,
    },
    /// `type = "box"`, axis-aligned.
    Box {
        /// Centre, `[x, y, z]`.
        center: [f32; 3],
        /// Half the box's size along each axis; zero or more.
        half_extents: [f32; 3],
    },
}

/// A spatial arm among spheres and boxes: every number finite as an `f32`, radii and half
/// extents not negative (sphere radii positive), limits ordered and within two pi, at most
/// [`MAX_OBSTACLES`](crate::MAX_OBSTACLES) obstacles, every skipped pair a pair of links the
/// arm has.
///
/// Links, for capsules and for [`skip`](Self::skip): link `i` (from 0) runs from frame origin
/// `o_i` to `o_{i+1}` (`o_0` is the base); with a tool there is one more, link `n`, from `o_n`
/// to the tool point. Adjacent links are never checked against each other.
///
/// ```
/// use armflow_scene_file::{parse_spatial, Convention};
/// let text = "[arm]\nconvention = \"dh\"\n\
///             [[arm.joints]]\na = 0.5\nalpha = 0.0\nd = 0.1\n\
///             [[arm.joints]]\na = 0.4\nalpha = 0.0\nd = 0.0\nlimits = [-1.0, 1.0]\n";
/// let s = parse_spatial(text, "two.toml")?;
/// assert_eq!((s.convention, s.joints(), s.links()), (Convention::Dh, 2, 2));
/// assert_eq!(s.joints[1].limits, Some([-1.0, 1.0]));
/// # Ok::<(), armflow_scene_file::SceneFileError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SpatialSpec {
    /// How the joint parameters chain the frames.
    pub convention: Convention,
    /// Translation of the base frame (`[0, 0, 0]` when absent).
    pub base: [f32; 3],
    /// The tool, if any.
    pub tool: Option<Tool>,
    /// The joints, base first.
    pub joints: Vec<Joint>,
    /// A URDF scene's links (the base link, then one per joint); empty in a DH scene, whose
    /// links are its joints' capsules.
    pub links: Vec<Link>,
    /// A URDF scene's fixed transform from the last joint's frame to the tip frame (identity
    /// when absent and in a DH scene).
    pub tip: armflow_core::spatial::Origin,
    /// The obstacles, in file order.
    pub obstacles: Vec<Obstacle>,
    /// Link pairs not checked against each other, in file order, each `[i, j]` with `i != j`.
    pub skip: Vec<[usize; 2]>,
}

impl SpatialSpec {
    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.joints.len()
    }

    /// Number of links: in a DH scene one per joint, plus one with a tool; in a URDF scene the
    /// base link and one per joint.
    pub fn links(&self) -> usize {
        match self.convention {
            Convention::Urdf => self.joints.len() + 1,
            Convention::Dh | Convention::Mdh => {
                self.joints.len() + usize::from(self.tool.is_some())
            }
        }
    }

    /// What reports call link `i`: its URDF name when the file gives one, else its index.
    ///
    /// ```
    /// let text = "[arm]\nconvention = \"dh\"\n\
    ///             [[arm.joints]]\na = 0.5\nalpha = 0.0\nd = 0.0\n\
    ///             [[arm.joints]]\na = 0.5\nalpha = 0.0\nd = 0.0\n";
    /// let s = armflow_scene_file::parse_spatial(text, "two.toml")?;
    /// assert_eq!(s.link_name(1), "1");
    /// # Ok::<(), armflow_scene_file::SceneFileError>(())
    /// ```
    pub fn link_name(&self, i: usize) -> String {
        self.links
            .get(i)
            .and_then(|l| l.name.clone())
            .unwrap_or_else(|| i.to_string())
    }

    /// The planar scene as a spatial one, for checking the spatial collision test against the
    /// planar one: the arm lies in the `z = 0` plane (convention `dh`, joint `i` with
    /// `a = links[i]` and `alpha = d = offset = 0`, radius 0, no limits, no tool, base at the
    /// origin), each circle becomes a sphere of the same radius centred at `z = 0`, and every
    /// pair of non-adjacent links is skipped: planar links are zero-width segments that may
    /// cross each other freely (the planar check has no self-collision), and adjacent pairs
    /// are never checked anyway.
    ///
    /// ```
    /// use armflow_scene_file::{parse_planar, Obstacle, SpatialSpec};
    /// let text = "[arm]\nlinks = [1, 1, 1]\n[[obstacles]]\ncenter = [2, 0]\nradius = 0.5\n";
    /// let s = SpatialSpec::from_planar(&parse_planar(text, "three.toml")?);
    /// assert_eq!(s.joints[2].a, 1.0);
    /// assert_eq!(s.obstacles, [Obstacle::Sphere { center: [2.0, 0.0, 0.0], radius: 0.5 }]);
    /// assert_eq!(s.skip, [[0, 2]]);
    /// # Ok::<(), armflow_scene_file::SceneFileError>(())
    /// ```
    pub fn from_planar(planar: &PlanarSpec) -> Self {
        let n = planar.links.len();
        let joints = planar
            .links
            .iter()
            .map(|&a| Joint {
                a,
                alpha: 0.0,
                d: 0.0,
                offset: 0.0,
                radius: 0.0,
                limits: None,
                urdf: None,
            })
            .collect();
        let obstacles = planar
            .obstacles
            .iter()
            .map(|c| Obstacle::Sphere {
                center: [c.center[0], c.center[1], 0.0],
                radius: c.radius,
            })
            .collect();
        let skip = (0..n)
            .flat_map(|i| (i + 2..n).map(move |j| [i, j]))
            .collect();
        Self {
            convention: Convention::Dh,
            base: [0.0; 3],
            tool: None,
            joints,
            links: Vec::new(),
            tip: armflow_core::spatial::Origin::IDENTITY,
            obstacles,
            skip,
        }
    }
}
